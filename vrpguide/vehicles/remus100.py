"""The Remus 100 AUV of Fossen's MSS toolbox as CasADi symbolic expressions.

Specification: MSS ``CRAFT/AUV/models/remus100.m`` and the helpers it calls
(``spheroid``, ``imlay61``, ``m2c``, ``Dmtrx``, ``forceLiftDrag``,
``coeffLiftDrag``, ``crossFlowDrag``, ``cylinderDrag``, ``gRvect``,
``gravity``, ``eulerang``, ``quatern``), github.com/cybergalactic/MSS at commit
736a3d1.  The physics is ported; the reference cases in ``tests/data``
(computed by MSS itself) are reproduced to ``rtol = 1e-10``.

Equations of motion (BODY frame for ``nu``, NED for ``eta``; paper eq. 1)::

    M nu_dot = tau_act(ui, nu_r, U) + tau_liftdrag(nu_r) + tau_crossflow(nu_r)
               - C(nu, nu_r) nu_r - D(nu) nu_r - g(eta)        ( + dnu_c )
    eta_dot  = J(eta) nu

with the relative velocity ``nu_r = nu - nu_c``.  At zero current this is
``M nu_dot = tau_act(ui, nu) - n(nu, eta)`` with ``n`` of eq. (12).

Modelling choices of the reference, kept and documented:

* **One deliberate deviation from MSS.**  MSS computes the surge-damping speed
  as ``U_g = sqrt(u^1 + v^2)`` (a typo that makes ``xdot`` complex whenever
  ``u + v^2 < 0``).  Here ``U_g = sqrt(u^2 + v^2)``; the reference cases were
  generated with the same correction.  ``vehicle(mss_as_published=True)``
  reproduces the printed formula (and MSS's cases computed with it); its
  :attr:`~vrpguide.vehicles.Vehicle.domain_valid` is 0 where ``u + v^2 < 0``, and the
  simulator reports such a state instead of propagating NaN.
* Densities differ between helpers: 1026 kg/m^3 in the main model, the added
  mass and the lift/drag; 1025 kg/m^3 in the rigid-body spheroid and the
  cross-flow drag.  Weight equals buoyancy exactly.
* The Coriolis matrix ``C = C_RB(omega) + C_A(nu_r)`` multiplies ``nu_r`` (as
  MSS does), and eight added-mass Coriolis entries (the Munk moments) are zero.
* Currents ``(V_c, beta_c)`` are horizontal in NED and rotated into BODY by the
  yaw angle only; ``w_c`` is added to the BODY heave velocity; the current's
  time derivative contributes ``[r v_c, -r u_c, 0, 0, 0, 0]`` to ``nu_dot``.
* The propeller's forward-thrust formula (with the advance-speed term, the
  advance speed taken from the speed ``U = |nu1|`` over ground) applies only
  for ``n > 0``; the roll moment is the propeller torque divided by 10.
* Cross-flow drag: strip theory over 21 stations; the 2-D drag coefficient of
  a cylinder is interpolated linearly in the Reynolds number, held at the
  table's end values outside it (clamped before a linear
  ``casadi.interpolant``, which would extrapolate), times an aspect-ratio
  factor that jumps at ``Re = 2e5`` (cross-flow speed 0.125 m/s).
* Positive rudder gives positive yaw acceleration; positive stern plane
  pitches the nose down (``M = -x_s Z_s`` with ``x_s = -a``).

Inputs ``ui = [delta_r, delta_s, n]`` (rad, rad, rpm) are saturated by the model
at +-20 deg and +-1525 rpm.  State ``x = [u v w p q r x y z phi theta psi]``
(Euler) or ``[u v w p q r x y z eta_q eps1 eps2 eps3]`` (unit quaternion).

Actuated DOFs ``h_O_B = [1, 0, 0, 0, 1, 1]`` (surge, pitch, yaw; paper Sec. II).
The allocation (:func:`allocate`) inverts the model's own actuator map at zero
current: with the fin arm ``a`` (``x_r = x_s = -a``), ``M = a Z_s = -a k_s
delta_s`` and ``N = -a Y_r = a k_r delta_r`` (``k = 1/2 rho U^2 A CL``; the two
signs differ).  The fins are solved first and saturated at +-20 deg; the
propeller then supplies ``X_prop = (X - X_r - X_s) / (1 - t)`` with the fin
drag of the saturated angles, from the model's thrust law with its advance
speed term, saturated at +-1525 rpm.  The fin gain vanishes with ``U^2``: at
zero speed any non-zero moment demand saturates the fin, and nothing divides
by zero.  The paper's simplified formulas (Section VI) are
:func:`allocate_paper`, for comparison only: they omit the fin arm ``a``, the
fin drag and the advance speed, and their ``delta_s`` has the wrong sign for
this model (a positive stern-plane angle pitches the Remus 100 nose down;
MSS's own simulation passes ``-delta_s``).
"""

import dataclasses
import math

import casadi as ca

from vrpguide import kinematics
from vrpguide.layouts import Field, Layout
from vrpguide.vehicles import NOMINAL, Allocation, Vehicle, allocation, float_matrices, saturation, state_layout

EULER, QUATERNION = kinematics.EULER, kinematics.QUATERNION


@dataclasses.dataclass(frozen=True)
class Remus100Parameters:
    """Every constant of the Remus 100 model, with unit and source.

    Source for all values: MSS ``remus100.m`` and its helpers (commit 736a3d1),
    which cite Allen et al. (2000) and Fossen (2027, Ch. 8).
    """

    length: float = 1.6  # L_auv, hull length (m); remus100.m
    mss_as_published: bool = (
        False  # True: U_g = sqrt(u + v^2) exactly as remus100.m prints it (see the module docstring)
    )
    diameter: float = 0.19  # D_auv, hull diameter (m); remus100.m
    rho: float = 1026.0  # water density (kg/m^3): remus100.m, imlay61.m, forceLiftDrag.m
    rho_hull: float = 1025.0  # water density (kg/m^3): spheroid.m, crossFlowDrag.m
    latitude: float = math.radians(63.446827)  # mu, for WGS-84 gravity (rad); remus100.m
    spheroid_scale: float = 1.0096  # semi-axes a, b = scale * (L/2, D/2), gives m = 31.9 kg (-)
    roll_added_inertia_ratio: float = 0.3  # r44: A44 = r44 * Ix (-); remus100.m
    cg_below_origin: float = 0.02  # z of the CG in BODY (m); CB at the origin; remus100.m
    hull_drag_coefficient: float = 0.42  # Cd of the hull (Allen et al. 2000) (-)
    planform_fraction: float = 0.7  # planform area S = fraction * L * D (-)
    oswald_efficiency: float = 0.3  # e in CD = CD_0 + CL^2 / (pi e AR) (-); coeffLiftDrag.m
    propeller_diameter: float = 0.14  # D_prop (m)
    thrust_deduction: float = 0.1  # t_prop (-)
    advance_speed_ratio: float = 0.944  # Va = ratio * U, i.e. 1 - w (-)
    advance_number_max: float = 0.6632  # Ja_max (-)
    thrust_coefficient_0: float = 0.4566  # KT at Ja = 0 (-)
    torque_coefficient_0: float = 0.0700  # KQ at Ja = 0 (-)
    thrust_coefficient_max: float = 0.1798  # KT at Ja_max (-)
    torque_coefficient_max: float = 0.0312  # KQ at Ja_max (-)
    propeller_roll_scale: float = 0.1  # roll moment = scale * propeller torque (-)
    fin_area: float = 0.00665  # S_fin (m^2); rudder and stern-plane areas are 2 * S_fin
    rudder_lift_slope: float = 0.5  # CL_delta_r (1/rad)
    stern_plane_lift_slope: float = 0.7  # CL_delta_s (1/rad)
    surge_time_constant: float = 20.0  # T1 (s)
    sway_time_constant: float = 20.0  # T2, also used for heave (s)
    yaw_time_constant: float = 1.0  # T6 (s)
    roll_damping_ratio: float = 0.3  # zeta4 (-)
    pitch_damping_ratio: float = 0.8  # zeta5 (-)
    surge_damping_decay: float = 3.0  # D11 scaled by exp(-decay * U_g) (s/m)
    fin_angle_max: float = math.radians(20.0)  # rudder and stern-plane limit (rad)
    propeller_speed_max: float = 1525.0  # propeller limit (rpm)
    crossflow_strips: int = 20  # strips of width L/20, 21 stations (-)
    # Cylinder 2-D drag coefficient vs Reynolds number (DNV-RP-C205, cylinderDrag.m).
    cylinder_reynolds: tuple = (
        10211.0405297256,
        15543.5423211490,
        24434.8681540938,
        35719.8807222993,
        60880.7508493947,
        86174.7436190610,
        118086.431856986,
        149262.255516420,
        214708.876786124,
        230940.445891927,
        271581.385758833,
        297098.185911873,
        325252.018159382,
        361942.848517458,
        409798.156149477,
        475302.392082697,
        524734.960427919,
        578921.928291835,
        638292.879987135,
        744046.366191920,
        853237.628592033,
        1068685.70450627,
        1393381.37138896,
        1831850.38455424,
        2258395.50114555,
        2899011.91287642,
        3663279.03082383,
        4937305.49552761,
    )
    cylinder_drag: tuple = (
        1.20769,
        1.20369,
        1.20823,
        1.21060,
        1.21093,
        1.20901,
        1.21134,
        1.21148,
        1.21171,
        1.20109,
        1.16918,
        1.11163,
        1.00926,
        0.89411,
        0.70855,
        0.53155,
        0.40785,
        0.32683,
        0.28422,
        0.29711,
        0.32280,
        0.38909,
        0.47033,
        0.53878,
        0.58372,
        0.62868,
        0.64803,
        0.67808,
    )
    reynolds_per_speed_length: float = 1e6  # Re = U_cf * L * 1e6 (s/m^2), cylinderDrag.m
    critical_reynolds: float = 2e5  # kappa switches tables at this Re (-)
    # Aspect-ratio drag reduction kappa(L/D), sub- and super-critical (cylinderDrag.m).
    kappa_aspect_ratio: tuple = (2.0, 5.0, 10.0, 20.0, 40.0, 50.0, 100.0)
    kappa_subcritical: tuple = (0.58, 0.62, 0.68, 0.74, 0.82, 0.87, 0.98)
    kappa_supercritical: tuple = (0.80, 0.80, 0.82, 0.90, 0.98, 0.99, 1.00)

    # --- derived quantities (Python floats, deterministic) -------------------
    @property
    def semi_axes(self):
        """Spheroid semi-axes ``(a, b)`` (m)."""
        return self.spheroid_scale * self.length / 2, self.spheroid_scale * self.diameter / 2

    @property
    def fin_arm(self):
        """Lever arm ``a`` of rudder and stern plane, ``x_r = x_s = -a`` (m)."""
        return self.semi_axes[0]

    @property
    def gravity(self):
        """WGS-84 gravity at ``latitude`` (m/s^2); MSS gravity.m."""
        s2 = math.sin(self.latitude) ** 2
        return 9.7803253359 * (1 + 0.001931850400 * s2) / math.sqrt(1 - 0.006694384442 * s2)

    @property
    def mass(self):
        """Rigid-body mass ``m = 4/3 pi rho_hull a b^2`` (kg)."""
        a, b = self.semi_axes
        return 4 / 3 * math.pi * self.rho_hull * a * b**2

    @property
    def weight(self):
        """``W = m g = B`` (N)."""
        return self.mass * self.gravity

    @property
    def planform_area(self):
        """``S = fraction * L * D`` (m^2)."""
        return self.planform_fraction * self.length * self.diameter

    @property
    def zero_lift_drag_coefficient(self):
        """``CD_0 = Cd pi b^2 / S`` (-)."""
        return self.hull_drag_coefficient * math.pi * self.semi_axes[1] ** 2 / self.planform_area

    @property
    def crossflow_kappa(self):
        """Aspect-ratio factors ``(kappa_sub, kappa_super)`` at ``L / D`` (-)."""
        ratio = self.length / self.diameter
        return (
            _interpolate_held(self.kappa_aspect_ratio, self.kappa_subcritical, ratio),
            _interpolate_held(self.kappa_aspect_ratio, self.kappa_supercritical, ratio),
        )


DEFAULT_PARAMETERS = Remus100Parameters()


# --- small deterministic float helpers (no numpy: last-digit stability) ------
def _interpolate_held(grid, values, x):
    """Linear interpolation in a table, held at the end values outside it."""
    if x <= grid[0]:
        return values[0]
    if x >= grid[-1]:
        return values[-1]
    for k in range(len(grid) - 1):
        if grid[k] <= x <= grid[k + 1]:
            weight = (x - grid[k]) / (grid[k + 1] - grid[k])
            return values[k] + weight * (values[k + 1] - values[k])
    raise AssertionError("unreachable: grid is not increasing")


def _origin_transform(r):
    """MSS ``Hmtrx(r)``: ``[[I, S(r)^T], [0, I]]`` with ``S`` the cross-product matrix."""
    s_t = [[0.0, r[2], -r[1]], [-r[2], 0.0, r[0]], [r[1], -r[0], 0.0]]
    rows = [[1.0 if i == j else 0.0 for j in range(3)] + s_t[i] for i in range(3)]
    rows += [[0.0] * 3 + [1.0 if i == j else 0.0 for j in range(3)] for i in range(3)]
    return rows


def _cg_vector(params):
    return [0.0, 0.0, params.cg_below_origin]


# --- mass -------------------------------------------------------------------
def _spheroid_inertia(params, rho):
    """Mass and principal inertias ``(m, Ix, Iy)`` of the spheroid of density ``rho``."""
    a, b = params.semi_axes
    m = 4 / 3 * math.pi * rho * a * b**2
    return m, 2 / 5 * m * b**2, 1 / 5 * m * (a**2 + b**2)


def rigid_body_mass_matrix(params=DEFAULT_PARAMETERS):
    """``M_RB = H^T diag(m, m, m, Ix, Iy, Iz) H`` about the BODY origin (MSS spheroid.m), 6x6 floats."""
    m, ix, iy = _spheroid_inertia(params, params.rho_hull)
    h = _origin_transform(_cg_vector(params))
    return float_matrices.matmul(
        float_matrices.matmul(float_matrices.transpose(h), float_matrices.diagonal([m, m, m, ix, iy, iy])), h
    )


def added_mass_diagonal(params=DEFAULT_PARAMETERS):
    """Diagonal of ``M_A`` of a prolate spheroid (Imlay 1961; MSS imlay61.m), 6 floats."""
    a, b = params.semi_axes
    m, ix, iy = _spheroid_inertia(params, params.rho)
    e = math.sqrt(1 - (b / a) ** 2)
    log_term = math.log((1 + e) / (1 - e))
    alpha_0 = (2 * (1 - e**2) / e**3) * (0.5 * log_term - e)
    beta_0 = 1 / e**2 - (1 - e**2) / (2 * e**3) * log_term
    k1 = alpha_0 / (2 - alpha_0)
    k2 = beta_0 / (2 - beta_0)
    k_prime = e**4 * (beta_0 - alpha_0) / ((2 - e**2) * (2 * e**2 - (2 - e**2) * (beta_0 - alpha_0)))
    return [m * k1, m * k2, m * k2, params.roll_added_inertia_ratio * ix, k_prime * iy, k_prime * iy]


def mass_matrix_values(params=DEFAULT_PARAMETERS):
    """``M = M_RB + M_A`` (eq. 1b) as 6x6 Python floats (kg, kg m, kg m^2)."""
    mrb = rigid_body_mass_matrix(params)
    ma = added_mass_diagonal(params)
    return [[mrb[i][j] + (ma[i] if i == j else 0.0) for j in range(6)] for i in range(6)]


def mass_matrix(params=DEFAULT_PARAMETERS):
    """``M = M_RB + M_A`` (eq. 1b) as a 6x6 ``casadi.DM``."""
    return ca.DM(mass_matrix_values(params))


def mass_matrix_parts(params=DEFAULT_PARAMETERS):
    """``(M_RB, M_A)`` as 6x6 Python floats (the parts that the mass and added-mass scales multiply)."""
    return rigid_body_mass_matrix(params), float_matrices.diagonal(added_mass_diagonal(params))


def mass_matrix_inverse(params=DEFAULT_PARAMETERS):
    """``M^-1`` as a 6x6 ``casadi.DM`` (inverted on Python floats)."""
    return ca.DM(float_matrices.inverse(mass_matrix_values(params)))


# --- forces -----------------------------------------------------------------
def current_velocity(current, psi):
    """BODY current velocity ``nu_c`` (6) from ``current = [V_c, beta_c, w_c]`` (m/s, rad, m/s).

    The horizontal current is given in NED by its speed and direction and is
    rotated by the yaw angle ``psi`` only; ``w_c`` is added to BODY heave.
    """
    speed, direction, heave = current[0], current[1], current[2]
    # cos(beta - psi), sin(beta - psi) by the difference formulas: cos(psi), sin(psi) are shared
    # with the rotation matrix and cos(beta), sin(beta) with the other stages of an integrator step.
    cos_b, sin_b, cos_p, sin_p = ca.cos(direction), ca.sin(direction), ca.cos(psi), ca.sin(psi)
    return ca.vertcat(speed * (cos_b * cos_p + sin_b * sin_p), speed * (sin_b * cos_p - cos_b * sin_p), heave, 0, 0, 0)


def rigid_body_coriolis(omega, params=DEFAULT_PARAMETERS, plant=NOMINAL):
    """``C_RB(omega) = H^T [[m S(omega), 0], [0, -S(I_g omega)]] H`` (MSS spheroid.m), 6x6 SX; ``m, I`` scaled."""
    m, ix, iy = (plant.scale("mass") * v for v in _spheroid_inertia(params, params.rho_hull))
    inertia_omega = ca.vertcat(ix * omega[0], iy * omega[1], iy * omega[2])
    c_cg = ca.diagcat(m * kinematics.cross_product_matrix(omega), -kinematics.cross_product_matrix(inertia_omega))
    h = ca.DM(_origin_transform(_cg_vector(params)))
    return h.T @ c_cg @ h


def added_mass_coriolis(nu_r, params=DEFAULT_PARAMETERS, plant=NOMINAL):
    """``C_A(nu_r)`` of the diagonal added mass (MSS m2c.m) with the Munk terms zeroed, 6x6 SX; ``M_A`` scaled."""
    ma = [plant.scale("added_mass") * v for v in added_mass_diagonal(params)]
    linear = ca.vertcat(ma[0] * nu_r[0], ma[1] * nu_r[1], ma[2] * nu_r[2])
    angular = ca.vertcat(ma[3] * nu_r[3], ma[4] * nu_r[4], ma[5] * nu_r[5])
    s_lin = kinematics.cross_product_matrix(linear)
    c = ca.vertcat(
        ca.horzcat(ca.SX.zeros(3, 3), -s_lin),
        ca.horzcat(-s_lin, -kinematics.cross_product_matrix(angular)),
    )
    # Munk moments removed as in MSS: entries (5,3), (3,5), (5,1), (1,5), (6,1), (1,6), (6,2), (2,6).
    for i, j in ((4, 2), (2, 4), (4, 0), (0, 4), (5, 0), (0, 5), (5, 1), (1, 5)):
        c[i, j] = 0
    return c


def linear_damping(nu, params=DEFAULT_PARAMETERS, plant=NOMINAL):
    """Diagonal linear damping ``D(nu)`` (MSS Dmtrx.m), surge term vanishing with speed, 6x6 SX.

    ``D11`` is scaled by ``exp(-3 U_g)`` with ``U_g = sqrt(u^2 + v^2)`` (the
    corrected MSS formula; see the module docstring), or ``sqrt(u + v^2)``
    with ``mss_as_published``, real only where ``u + v^2 >= 0``.
    """
    mv = mass_matrix_values(params)
    w = params.weight
    metacentric = w * params.cg_below_origin
    w4 = math.sqrt(metacentric / mv[3][3])
    w5 = math.sqrt(metacentric / mv[4][4])
    diagonal = [
        plant.scale("damping") * v
        for v in (
            mv[0][0] / params.surge_time_constant,
            mv[1][1] / params.sway_time_constant,
            mv[2][2] / params.sway_time_constant,
            mv[3][3] * 2 * params.roll_damping_ratio * w4,
            mv[4][4] * 2 * params.pitch_damping_ratio * w5,
            mv[5][5] / params.yaw_time_constant,
        )
    ]
    ground_speed = ca.sqrt((nu[0] if params.mss_as_published else nu[0] ** 2) + nu[1] ** 2)
    return ca.diag(ca.vertcat(diagonal[0] * ca.exp(-params.surge_damping_decay * ground_speed), *diagonal[1:]))


def lift_drag_force(nu_r, params=DEFAULT_PARAMETERS, plant=NOMINAL):
    """Hull lift and drag in BODY (MSS forceLiftDrag.m, coeffLiftDrag.m with sigma = 0), 6 SX; both scaled."""
    span = params.diameter
    area = params.planform_area
    aspect = span**2 / area
    lift_slope = math.pi * aspect / (1 + math.sqrt(1 + (aspect / 2) ** 2))
    alpha = ca.atan2(nu_r[2], nu_r[0])
    # cos(alpha), sin(alpha) from the velocity itself (atan2(0, 0) = 0 gives cos = 1, sin = 0).
    in_plane = ca.sqrt(nu_r[0] ** 2 + nu_r[2] ** 2)
    moving = in_plane > 0
    safe = ca.if_else(moving, in_plane, 1.0)
    cos_alpha = ca.if_else(moving, nu_r[0] / safe, 1.0)
    sin_alpha = nu_r[2] / safe
    lift_coefficient = lift_slope * alpha
    drag_coefficient = params.zero_lift_drag_coefficient + lift_coefficient**2 / (
        math.pi * params.oswald_efficiency * aspect
    )
    dynamic = 0.5 * params.rho * (nu_r[0] ** 2 + nu_r[1] ** 2 + nu_r[2] ** 2) * area
    drag = plant.scale("drag") * (dynamic * drag_coefficient)
    lift = plant.scale("lift") * (dynamic * lift_coefficient)
    return ca.vertcat(-cos_alpha * drag + sin_alpha * lift, 0, -sin_alpha * drag - cos_alpha * lift, 0, 0, 0)


def cylinder_drag_table(params=DEFAULT_PARAMETERS):
    """The cylinder drag table as a linear ``casadi.interpolant`` in the Reynolds number."""
    return ca.interpolant(
        "vrpguide_cylinder_drag", "linear", [list(params.cylinder_reynolds)], list(params.cylinder_drag)
    )


def crossflow_drag(nu_r, params=DEFAULT_PARAMETERS, plant=NOMINAL):
    """Cross-flow drag by strip theory (MSS crossFlowDrag.m, 'cylinder'), 6 SX in BODY; scaled as ``"drag"``.

    The 2-D coefficient ``Cd(Re) kappa`` uses the cross-flow speed
    ``sqrt(v_r^2 + w_r^2)``; ``Re`` is clamped to the table before the linear
    interpolant so that the end values are held, not extrapolated.
    """
    length = params.length
    draft = params.diameter  # B = T = D for the cylinder
    speed = ca.sqrt(nu_r[1] ** 2 + nu_r[2] ** 2)
    reynolds = speed * length * params.reynolds_per_speed_length
    grid = params.cylinder_reynolds
    clamped = saturation.clip(reynolds, grid[0], grid[-1])  # a NaN speed stays NaN, never the table's end
    kappa_sub, kappa_super = params.crossflow_kappa
    kappa = ca.if_else(reynolds < params.critical_reynolds, kappa_sub, kappa_super)
    cd_2d = cylinder_drag_table(params)(clamped) * kappa
    dx = length / params.crossflow_strips
    v_r, w_r, q, r = nu_r[1], nu_r[2], nu_r[4], nu_r[5]
    sway = heave = pitch = yaw = 0
    for k in range(params.crossflow_strips + 1):
        x_l = -length / 2 + k * dx
        horizontal = ca.fabs(v_r + x_l * r) * (v_r + x_l * r)
        vertical = ca.fabs(w_r + x_l * q) * (w_r + x_l * q)
        sway += horizontal
        heave += vertical
        pitch += x_l * vertical
        yaw += x_l * horizontal
    factor = plant.scale("drag") * (-0.5 * params.rho_hull * draft * dx * cd_2d)
    return ca.vertcat(0, factor * sway, factor * heave, 0, factor * pitch, factor * yaw)


def restoring_force(rotation, params=DEFAULT_PARAMETERS):
    """Gravity and buoyancy ``g(eta)`` (MSS gRvect.m) with ``W = B``, CG below the CB, 6 SX.

    ``rotation`` is the BODY-to-NED rotation ``R``; only its third row enters.
    """
    w = params.weight
    zg = params.cg_below_origin
    return ca.vertcat(0, 0, 0, zg * w * rotation[2, 1], -zg * w * rotation[2, 0], 0)


def propeller_force(speed_rps, speed_over_ground, params=DEFAULT_PARAMETERS, plant=NOMINAL):
    """Propeller thrust ``X_prop`` (N) and torque ``K_prop`` (N m) for ``speed_rps`` (rev/s).

    Forward branch (``n > 0``) with the linear ``KT(Ja)``, ``KQ(Ja)`` fit and the
    advance speed ``Va = 0.944 U``; reverse branch (``n <= 0``) with the
    zero-advance coefficients.
    """
    p = params
    n = speed_rps
    advance = p.advance_speed_ratio * speed_over_ground
    kt_slope = (p.thrust_coefficient_max - p.thrust_coefficient_0) / p.advance_number_max
    kq_slope = (p.torque_coefficient_max - p.torque_coefficient_0) / p.advance_number_max
    d4 = p.rho * p.propeller_diameter**4
    d5 = p.rho * p.propeller_diameter**5
    abs_n = ca.fabs(n)
    forward_thrust = d4 * (p.thrust_coefficient_0 * abs_n * n + kt_slope * (advance / p.propeller_diameter) * abs_n)
    forward_torque = d5 * (p.torque_coefficient_0 * abs_n * n + kq_slope * (advance / p.propeller_diameter) * abs_n)
    reverse_thrust = d4 * p.thrust_coefficient_0 * abs_n * n
    reverse_torque = d5 * p.torque_coefficient_0 * abs_n * n
    forward = n > 0
    scale = plant.scale("thrust")
    thrust = scale * ca.if_else(forward, forward_thrust, reverse_thrust)
    return thrust, scale * ca.if_else(forward, forward_torque, reverse_torque)


def fin_gains(nu_r, params=DEFAULT_PARAMETERS, plant=NOMINAL):
    """``(k_r, k_s) = (1/2 rho U_rh^2 A_r CL_r, 1/2 rho U_rv^2 A_s CL_s)`` (N/rad).

    ``U_rh^2 = u_r^2 + v_r^2`` and ``U_rv^2 = u_r^2 + w_r^2``.  Rudder sway force
    ``Y_r = -k_r delta_r`` and drag ``X_r = -k_r delta_r^2``; stern-plane heave
    force ``Z_s = -k_s delta_s`` and drag ``X_s = -k_s delta_s^2``.
    """
    area = 2 * params.fin_area
    k_r = 0.5 * params.rho * (nu_r[0] ** 2 + nu_r[1] ** 2) * area * params.rudder_lift_slope
    k_s = 0.5 * params.rho * (nu_r[0] ** 2 + nu_r[2] ** 2) * area * params.stern_plane_lift_slope
    return plant.scale("fin_lift") * k_r, plant.scale("fin_lift") * k_s


def actuator_forces(ui, nu_r, speed_over_ground, params=DEFAULT_PARAMETERS, plant=NOMINAL):
    """``tau_act(ui, nu_r, U)``: propeller, rudder and stern plane forces in BODY, 6 SX.

    ``ui = [delta_r, delta_s, n]`` (rad, rad, rpm) is saturated first.  With the
    fin arm ``a`` (``x_r = x_s = -a``): ``M = a Z_s``, ``N = -a Y_r``.
    """
    delta_r = saturation.symmetric(ui[0], params.fin_angle_max)
    delta_s = saturation.symmetric(ui[1], params.fin_angle_max)
    n_rps = saturation.symmetric(ui[2], params.propeller_speed_max) / 60
    thrust, torque = propeller_force(n_rps, speed_over_ground, params, plant)
    k_r, k_s = fin_gains(nu_r, params, plant)
    y_r = -k_r * delta_r
    z_s = -k_s * delta_s
    x_fins = -k_r * delta_r**2 - k_s * delta_s**2
    arm = params.fin_arm
    return ca.vertcat(
        (1 - params.thrust_deduction) * thrust + x_fins,
        y_r,
        z_s,
        params.propeller_roll_scale * torque,
        arm * z_s,
        -arm * y_r,
    )


def hydrodynamic_and_restoring(nu, nu_r, rotation, params=DEFAULT_PARAMETERS, plant=NOMINAL):
    """``C(nu, nu_r) nu_r + D(nu) nu_r + g(eta) - tau_liftdrag(nu_r) - tau_crossflow(nu_r)``, 6 SX.

    At zero current (``nu_r = nu``) this is ``n(nu, eta)`` of eq. (12).
    """
    coriolis = rigid_body_coriolis(nu[3:6], params, plant) + added_mass_coriolis(nu_r, params, plant)
    return (
        coriolis @ nu_r
        + linear_damping(nu, params, plant) @ nu_r
        + restoring_force(rotation, params)
        - lift_drag_force(nu_r, params, plant)
        - crossflow_drag(nu_r, params, plant)
    )


def n_vector(nu, pose, attitude=EULER, params=DEFAULT_PARAMETERS):
    """``n(nu, eta) = C(nu) nu + D(nu) nu + g(eta)`` incl. lift/drag and cross-flow, zero current (eq. 12)."""
    return hydrodynamic_and_restoring(nu, nu, kinematics.rotation_of(pose, attitude), params)


def state_derivative(x, ui, current, attitude=EULER, params=DEFAULT_PARAMETERS, plant=NOMINAL):
    """``xdot`` of the Remus 100 (eq. 1) and the speed ``U = |nu1|`` (m/s), of the plant ``plant``.

    Parameters
    ----------
    x : 12 (Euler) or 13 (quaternion) SX, ``[nu; eta]``.
    ui : ``[delta_r, delta_s, n]`` (rad, rad, rpm), saturated inside.
    current : ``[V_c, beta_c, w_c]`` (m/s, rad NED, m/s BODY heave).
    """
    kinematics.check_attitude(attitude)
    nu = x[0:6]
    pose = x[6:]
    psi = kinematics.yaw_of(pose, attitude)
    nu_c = current_velocity(current, psi)
    nu_r = nu - nu_c
    current_rate = ca.vertcat(nu[5] * nu_c[1], -nu[5] * nu_c[0], 0, 0, 0, 0)
    speed = ca.sqrt(nu[0] ** 2 + nu[1] ** 2 + nu[2] ** 2)
    forces = actuator_forces(ui, nu_r, speed, params, plant) - hydrodynamic_and_restoring(
        nu, nu_r, kinematics.rotation_of(pose, attitude), params, plant
    )
    inverse = mass_matrix_inverse(params) if plant.mass_matrix_inverse is None else plant.mass_matrix_inverse
    nu_dot = current_rate + inverse @ forces
    return ca.vertcat(nu_dot, kinematics.pose_rate(pose, nu, attitude)), speed


# --- allocation ----------------------------------------------------------------
def propeller_speed_for_thrust(thrust, speed_over_ground, model=DEFAULT_PARAMETERS):
    """The propeller speed (rev/s) that gives ``X_prop = thrust`` (N) in the model's thrust law.

    The model's forward law ``X = A n^2 + B n`` (``n > 0``, ``A = rho D^4 KT_0``,
    ``B = rho D^4 (KT_max - KT_0)/Ja_max Va/D <= 0``) dips below zero for
    ``0 < n < -B/A`` down to ``X_min = -B^2 / (4 A)``; the reverse law is
    ``X = A n |n|`` (``n <= 0``).  Every demand ``X >= X_min`` takes the larger
    forward root ``(-B + sqrt(B^2 + 4 A X)) / (2 A)``, continuous through
    ``X = 0`` (where it is the zero-thrust speed ``-B/A``); a demand below
    ``X_min`` takes the reverse root ``-sqrt(-X / A)``.  The one jump, at
    ``X_min``, is where the model itself has no continuous inverse.  At zero
    speed ``B = X_min = 0``: ``n = sign(X) sqrt(|X| / A)``.
    """
    p = model
    a = p.rho * p.propeller_diameter**4 * p.thrust_coefficient_0
    slope = (p.thrust_coefficient_max - p.thrust_coefficient_0) / p.advance_number_max
    advance = p.advance_speed_ratio * speed_over_ground
    b = p.rho * p.propeller_diameter**4 * slope * advance / p.propeller_diameter
    least = -(b**2) / (4 * a)
    # The bounds keep sqrt real on the root not taken; a NaN demand stays NaN (never 0 rpm).
    forward = (-b + ca.sqrt(saturation.clip(b**2 + 4 * a * thrust, 0, ca.inf))) / (2 * a)
    reverse = -ca.sqrt(saturation.clip(-thrust / a, 0, ca.inf))
    use_forward = ca.logic_or(thrust > 0, ca.logic_and(thrust >= least, b < 0))
    return ca.if_else(use_forward, forward, reverse)


def allocate(force_x, moment_m, moment_n, nu, model=DEFAULT_PARAMETERS):
    """Invert the model's actuator map for ``(X, M, N)`` at the velocity ``nu`` (zero current).

    Returns
    -------
    Allocation : saturated ``[delta_r, delta_s, n]`` and saturation flags.
    """
    k_r, k_s = fin_gains(nu, model)
    arm = model.fin_arm
    delta_max = model.fin_angle_max
    delta_r, rudder_saturated = allocation.inverse_gain(moment_n, arm * k_r, delta_max)
    minus_delta_s, stern_saturated = allocation.inverse_gain(moment_m, arm * k_s, delta_max)
    delta_s = -minus_delta_s
    fin_drag = -k_r * delta_r**2 - k_s * delta_s**2
    thrust = (force_x - fin_drag) / (1 - model.thrust_deduction)
    speed = ca.sqrt(nu[0] ** 2 + nu[1] ** 2 + nu[2] ** 2)
    rpm, propeller_saturated = allocation.saturate(
        60 * propeller_speed_for_thrust(thrust, speed, model), model.propeller_speed_max
    )
    return Allocation(
        commands=ca.vertcat(delta_r, delta_s, rpm),
        saturated=ca.vertcat(rudder_saturated, stern_saturated, propeller_saturated),
    )


def allocate_paper(force_x, moment_m, moment_n, nu, model=DEFAULT_PARAMETERS):
    """The paper's allocation formulas of Section VI, saturated (for comparison; see the module docstring).

    ``n = sign(X) sqrt(|X| / (rho D^4 KT(0)))``, ``delta_s = M / (1/2 rho U_v^2 A_s CL_s)``,
    ``delta_r = N / (1/2 rho U_h^2 A_r CL_r)``; guarded so that zero speed saturates.
    """
    k_r, k_s = fin_gains(nu, model)
    delta_max = model.fin_angle_max
    delta_r, rudder_saturated = allocation.inverse_gain(moment_n, k_r, delta_max)
    delta_s, stern_saturated = allocation.inverse_gain(moment_m, k_s, delta_max)
    a = model.rho * model.propeller_diameter**4 * model.thrust_coefficient_0
    rpm, propeller_saturated = allocation.saturate(
        60 * ca.sign(force_x) * ca.sqrt(ca.fabs(force_x) / a), model.propeller_speed_max
    )
    return Allocation(
        commands=ca.vertcat(delta_r, delta_s, rpm),
        saturated=ca.vertcat(rudder_saturated, stern_saturated, propeller_saturated),
    )


ALLOCATIONS = {"exact": allocate, "paper": allocate_paper}


def _allocate_exact(demand, measurement, params):
    return allocate(demand[0], demand[1], demand[2], measurement[0:6], params)


def _allocate_paper(demand, measurement, params):
    return allocate_paper(demand[0], demand[1], demand[2], measurement[0:6], params)


def _actuator_forces(actuators, nu, params):
    """``tau_act`` at zero current, the advance speed from ``|nu1|`` (as in the model)."""
    return actuator_forces(actuators, nu, ca.sqrt(nu[0] ** 2 + nu[1] ** 2 + nu[2] ** 2), params)


def _published_domain(x, ui, current, params):
    """1.0 where ``U_g = sqrt(u + v^2)`` of remus100.m as printed is real (``u + v^2 >= 0``)."""
    return x[0] + x[1] ** 2 >= 0


# The groups of terms a plant model can scale (model uncertainty): rigid-body mass and inertia, added mass,
# linear damping, hull and cross-flow drag, hull lift, fin lift, propeller thrust and torque.
SCALE_NAMES = ("mass", "added_mass", "damping", "drag", "lift", "fin_lift", "thrust")

INPUT_LAYOUT = Layout(
    "remus100 inputs",
    (
        Field(
            "delta_r",
            1,
            "rad",
            "rudder angle; positive gives a positive yaw acceleration",
            (),
            (-0.3490658503988659,),
            (0.3490658503988659,),
        ),
        Field(
            "delta_s",
            1,
            "rad",
            "stern-plane angle; positive pitches the nose down",
            (),
            (-0.3490658503988659,),
            (0.3490658503988659,),
        ),
        Field("n", 1, "rpm", "propeller speed", (), (-1525.0,), (1525.0,)),
    ),
)


def vehicle(mss_as_published=False, allocation="exact"):
    """The Remus 100 as a :class:`~vrpguide.vehicles.Vehicle`.

    Parameters
    ----------
    mss_as_published : reproduce ``remus100.m`` exactly as printed, with its
        ``U_g = sqrt(u + v^2)`` (default: the corrected ``sqrt(u^2 + v^2)``).
    allocation : ``"exact"`` (:func:`allocate`, the default) or ``"paper"``
        (:func:`allocate_paper`, the formulas of the paper's Section VI, for comparison).
    """
    if allocation not in ALLOCATIONS:
        raise ValueError(f"allocation must be one of {tuple(ALLOCATIONS)}, got {allocation!r}")
    params = Remus100Parameters(mss_as_published=bool(mss_as_published))
    limit = params.fin_angle_max
    if INPUT_LAYOUT.field("delta_r").high != (limit,) or INPUT_LAYOUT.field("n").high != (params.propeller_speed_max,):
        raise AssertionError("the input layout's limits differ from the model's")
    name = "remus100" + ("_as_published" if mss_as_published else "") + ("" if allocation == "exact" else "_paper")
    return Vehicle(
        name=name,
        title="Remus 100" + (" (MSS remus100.m as published)" if mss_as_published else ""),
        model=params,
        state_layout=state_layout("remus100", EULER),
        quaternion_state_layout=state_layout("remus100", QUATERNION),
        input_layout=INPUT_LAYOUT,
        actuated_dofs=(1, 0, 0, 0, 1, 1),
        axis_actuators=(2, 0, 1),  # x_e <-> propeller, y_e <-> rudder, z_e <-> stern plane
        rudder_index=0,
        stern_plane_index=1,
        propeller_index=2,
        actuator_states=False,
        state_derivative_of=state_derivative,
        mass_matrix_of=mass_matrix,
        n_vector_of=n_vector,
        actuator_forces_of=_actuator_forces,
        allocate_of=_allocate_exact if allocation == "exact" else _allocate_paper,
        domain_of=_published_domain if mss_as_published else None,
        domain_summary="remus100.m as published computes U_g = sqrt(u + v^2), which is not real where u + v^2 < 0",
        scale_names=SCALE_NAMES,
        mass_matrix_parts_of=mass_matrix_parts,
    )
