"""The NPS AUV of Fossen's MSS toolbox as CasADi symbolic expressions.

Specification: MSS ``CRAFT/AUV/models/npsauv.m`` and the helpers it calls
(``sat``, ``Smtrx``, ``gvect``, ``eulerang``), github.com/cybergalactic/MSS at
commit 736a3d1, after Healey and Lienard (1993), "Multivariable Sliding Mode
Control for Autonomous Diving and Steering of Unmanned Underwater Vehicles",
IEEE J. Oceanic Eng. 18(3).  The physics is ported; the 185 reference cases in
``tests/data/npsauv`` (computed by MSS itself) are reproduced to
``rtol = 1e-10, atol = 1e-12``.

The vehicle: 5.3 m, 5443 kg, neutrally buoyant (``W = B``), CG 6.1 cm below the
CB; rudder, stern plane, port and starboard bow planes, one propeller.

State and equations of motion (BODY frame for ``nu``, NED for ``eta``)::

    x = [u v w p q r | x y z phi theta psi | delta_r delta_s delta_bp delta_bs n]
    M nu_dot = tau_act(a, nu_r, u) + tau_hydro(nu, nu_r) + tau_crossflow(nu_r) - g(eta)   ( + dnu_c )
    eta_dot  = J(eta) nu
    a_dot    = (ui - a) / T                        (a: the actuator states, saturated)

with the relative velocity ``nu_r = nu - nu_c`` and the first-order actuator
dynamics (``T = 0.1 s``) inside the model.  At zero current this is
``M nu_dot = actuator_forces(a, nu) - n_vector(nu, eta)``.

Modelling choices of the reference, kept and documented:

* Derivatives are nondimensional in the prime system (Fossen 2021, App. D.2):
  a force term ``X_ab a b`` is scaled by ``1/2 rho L^k`` with ``k`` such that
  the product has the unit of force (moment), e.g. ``r2 X_vv v^2``,
  ``r3 X_vr v r``, ``r4 X_qq q^2``, ``r5 K_pq p q`` for moments.
* The actuator states (entries 12..16) are saturated at +-20 deg and
  +-1500 rpm before use; the commands ``ui`` are not, so
  ``a_dot = (ui - sat(a)) / T`` may drive a state beyond its limit.
* MSS's propeller term ``X_prop = Cd0 (|prop| prop - 1)`` with
  ``prop = 0.012 n_p / (u + 1e-10)`` (``n_p`` in rad/s) contains the hull's
  surge resistance (the ``-1``): at ``n = 0`` the actuator map still gives
  ``X = -r2 Cd0 u_r^2``, and ``n_vector`` holds no surge drag.  The advance
  ratio uses the surge velocity over ground ``u``, the force scale ``u_r^2``.
* The propeller-wake factor
  ``epsilon = -1 + sign(n_p)/sign(u + 1e-10) (sqrt(Ct + 1) - 1) / (sqrt(Ct1 + 1) - 1 + 1e-10)``
  with ``Ct = 0.004 L^2 |prop| prop``, ``Ct1 = 0.004 L^2``, multiplies the
  ``*n`` derivatives.  It is real only for ``Ct + 1 >= 0``, i.e.
  ``prop >= -2.98``: a propeller turning against the surge velocity at low
  speed (e.g. reverse propeller below ``|u| = 0.63 m/s`` at -1500 rpm) makes
  MSS's ``xdot`` complex; ``u = -1e-10`` exactly divides by ``sign(0)``.
  :func:`domain_valid` flags both; :func:`explain_domain` says which, and the
  vehicle's checked ``evaluate_xdot`` raises with that sentence.
  ``epsilon >= -1`` wherever it is real; ``epsilon ~ 0`` at ``prop = 1``,
  the straight-line cruise (``X_prop = 0``, ``n = u / 0.012`` rad/s).
* Cross-flow drag by strip theory over the 11 stations ``x_L = -L/2 : L/10 :
  L/2`` (the last one clipped to ``L/2`` as the range of the reference
  produces it).  The pitch integral uses ``(w_r + x_L q)`` where the heave
  integral uses ``(w_r - x_L q)``; MSS as published is reproduced, asymmetry
  and all (a consistent strip theory would use one sign in both).
* Currents ``(V_c, beta_c)`` are horizontal in NED and rotated into BODY by the
  yaw angle only; ``w_c`` is added to the BODY heave velocity; the current's
  time derivative contributes ``[r v_c, -r u_c, 0, 0, 0, 0]`` to ``nu_dot``.
  The rigid-body Coriolis terms are written in the relative velocity, as MSS does.
* MSS's fourth output ``B_delta`` (a 2x4 input matrix of the zero state) is
  not ported; :func:`actuator_forces` is the full map.

Allocation (:func:`allocate`): the vehicle is treated as actuated in surge,
pitch and yaw (``X, M, N``), at zero current, from the measured state:

* ``epsilon`` of every term is that of the MEASURED propeller state ``x[16]``
  (saturated) and surge velocity ``x[0]``: the commanded propeller speed is
  only known at the end, and the epsilon terms are small corrections.
* Yaw: the rudder alone, ``N = r3 u^2 (N_prop + N_dr delta_r)``.
* Pitch: stern plane and both bow planes, ``delta_bp = delta_bs = delta_b``
  (``K_db2 = 0``: the bow planes make no roll moment, so there is nothing to
  gain from a differential use).  While the bow planes are within their
  limit, ``delta_b = -k delta_s`` with ``k = (Z_ds + Z_dsn epsilon) /
  (2 Z_db2)`` (``k = 2.81`` at ``epsilon = 0``, ``k >= 2.42`` for every
  ``epsilon >= -1``), so that the fins' heave force is zero and the fins' pitch
  gain is ``r3 u^2 (M_ds + M_dsn epsilon - 2 M_db2 k)`` (``-0.0607 r3 u^2`` per
  rad of ``delta_s`` at ``epsilon = 0``).  The bow planes reach +-20 deg at
  ``|delta_s| = 20 deg / k = 7.12 deg`` (``epsilon = 0``; 6.62 deg at
  1.5 m/s and 1500 rpm, ``epsilon = 0.56``).  Beyond that, the bow planes are
  held at their limit and the stern plane alone supplies the rest of ``M``
  (heave force then no longer zero), saturating at +-20 deg.  At 1.5 m/s
  (``epsilon = 0``) the zero-heave pitch moment reaches 1.29 kN m; all fins at
  their limits give 2.88 kN m (with a heave force of 531 N).
* Why heave is not treated as actuated: with zero pitch moment, bow planes at
  20 deg and the stern plane at ``delta_s = -2 M_db2 delta_b / (M_ds +
  M_dsn epsilon) = 3.41 deg`` (``epsilon = 0``), the fins make
  ``|Z| = 435 N`` at 1.5 m/s (436 N at 1500 rpm, ``epsilon = 0.56``), 0.81 %
  of the weight ``W = 53400 N``: far too little to steer depth by heave force.
* Surge: the propeller, from the exact inverse of MSS's thrust law after the
  fins' surge terms at the allocated angles are subtracted.  With
  ``c = 0.012 n_p u / (u + 1e-10) = u prop`` the law reads
  ``X_prop = r2 Cd0 (|c| c - u^2)``, so ``|c| c = X_prop / (r2 Cd0) + u^2`` and
  ``n_p = c / (0.012 u / (u + 1e-10))``, continuous through zero thrust
  (``c = 0``).  The largest straight-line speed at 1500 rpm is
  ``0.012 * 157.08 = 1.885 m/s`` (``prop = 1``); above it only negative surge
  demands are reachable.
* Every gain vanishes with ``u^2``: at zero speed a non-zero demand saturates
  its actuator (in the direction of the demand) and nothing divides by zero.
  Commands are saturated at +-20 deg and +-1500 rpm, with flags.  A measured
  state outside MSS's domain (reverse propeller at low forward speed) is
  flagged (``Allocation.valid = 0``) and allocated with ``epsilon = 0``, so
  that the commands stay finite.

Inputs ``ui = [delta_r, delta_s, delta_bp, delta_bs, n]`` (rad, rad, rad, rad,
rpm) are the actuator commands.
"""

import dataclasses
import functools
import math

import casadi as ca

from vrpguide import kinematics
from vrpguide.layouts import Field, Layout
from vrpguide.vehicles import NOMINAL, Allocation, Vehicle, float_matrices, saturation, state_layout

STATE_LABELS = (
    "u", "v", "w", "p", "q", "r", "x", "y", "z", "phi", "theta", "psi",
    "delta_r", "delta_s", "delta_bp", "delta_bs", "n",
)  # fmt: skip
STATE_UNITS = (
    "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s", "m", "m", "m", "rad", "rad", "rad",
    "rad", "rad", "rad", "rad", "rpm",
)  # fmt: skip
INPUT_LABELS = ("delta_r", "delta_s", "delta_bp", "delta_bs", "n")
INPUT_UNITS = ("rad", "rad", "rad", "rad", "rpm")
CURRENT_LABELS = ("V_c", "beta_c", "w_c")
STATE_SIZE = 17
INPUT_SIZE = 5
ACTUATOR_SLICE = slice(12, 17)  # the actuator states in x
PROPELLER_STATE = 16  # index of n (rpm) in x
DEMAND_LABELS = ("X", "M", "N")  # surge force (N), pitch and yaw moments (N m)


@dataclasses.dataclass(frozen=True)
class NpsAuvParameters:
    """Every constant of the NPS AUV model, with unit and source.

    Source for all values: MSS ``npsauv.m`` (commit 736a3d1), which takes the
    vehicle data and the hydrodynamic derivatives from Healey and Lienard
    (1993).  Derivatives are nondimensional (prime system, Fossen 2021,
    App. D.2; unit ``-``); the subscript names the motion variables, ``d``
    stands for delta (``ds`` stern plane, ``dr`` rudder, ``db2`` one bow
    plane) and ``n`` for the propeller-wake factor epsilon.
    """

    # --- vehicle --------------------------------------------------------------
    length: float = 5.3  # L, hull length (m); npsauv.m
    gravity: float = 9.81  # g (m/s^2); npsauv.m
    weight: float = 53400.0  # W (N); npsauv.m
    buoyancy: float = 53400.0  # B (N); npsauv.m
    rho: float = 1025.0  # water density (kg/m^3); npsauv.m
    cg: tuple = (0.0, 0.0, 0.061)  # r_bg = (xG, yG, zG), CG in BODY (m); npsauv.m
    cb: tuple = (0.0, 0.0, 0.0)  # r_bb = (xB, yB, zB), CB in BODY (m); npsauv.m
    inertia_x: float = 2038.0  # Ix (kg m^2); npsauv.m
    inertia_y: float = 13587.0  # Iy (kg m^2); npsauv.m
    inertia_z: float = 13587.0  # Iz (kg m^2); npsauv.m
    product_xy: float = -13.58  # Ixy, enters I_g as -Ixy (kg m^2); npsauv.m
    product_yz: float = -13.58  # Iyz, enters I_g as -Iyz (kg m^2); npsauv.m
    product_xz: float = -13.58  # Ixz, enters I_g as -Ixz (kg m^2); npsauv.m
    drag_coefficient_y: float = 0.5  # Cdy, cross-flow drag in sway (-); npsauv.m
    drag_coefficient_z: float = 0.6  # Cdz, cross-flow drag in heave (-); npsauv.m

    # --- surge derivatives (-); npsauv.m, Healey and Lienard (1993) -----------
    X_pp: float = 7.0e-3
    X_qq: float = -1.5e-2
    X_rr: float = 4.0e-3
    X_pr: float = 7.5e-4
    X_udot: float = -7.6e-3
    X_wq: float = -2.0e-1
    X_vp: float = -3.0e-3
    X_vr: float = 2.0e-2
    X_qds: float = 2.5e-2
    X_qdb2: float = -1.3e-3
    X_rdr: float = -1.0e-3
    X_vv: float = 5.3e-2
    X_ww: float = 1.7e-1
    X_vdr: float = 1.7e-3
    X_wds: float = 4.6e-2
    X_wdb2: float = 0.5e-2
    X_dsds: float = -1.0e-2
    X_drdr: float = -1.0e-2
    X_qdsn: float = 2.0e-3
    X_wdsn: float = 3.5e-3
    X_dsdsn: float = -1.6e-3

    # --- sway derivatives (-); npsauv.m -----------------------------------------
    Y_pdot: float = 1.2e-4
    Y_rdot: float = 1.2e-3
    Y_pq: float = 4.0e-3
    Y_qr: float = -6.5e-3
    Y_vdot: float = -5.5e-2
    Y_p: float = 3.0e-3
    Y_r: float = 3.0e-2
    Y_vq: float = 2.4e-2
    Y_wp: float = 2.3e-1
    Y_wr: float = -1.9e-2
    Y_v: float = -1.0e-1
    Y_vw: float = 6.8e-2
    Y_dr: float = 2.7e-2

    # --- heave derivatives (-); npsauv.m ----------------------------------------
    Z_qdot: float = -6.8e-3
    Z_pp: float = 1.3e-4
    Z_pr: float = 6.7e-3
    Z_rr: float = -7.4e-3
    Z_wdot: float = -2.4e-1
    Z_q: float = -1.4e-1
    Z_vp: float = -4.8e-2
    Z_vr: float = 4.5e-2
    Z_w: float = -3.0e-1
    Z_vv: float = -6.8e-2
    Z_ds: float = -7.3e-2
    Z_db2: float = -1.3e-2
    Z_qn: float = -2.9e-3
    Z_wn: float = -5.1e-3
    Z_dsn: float = -1.0e-2

    # --- roll derivatives (-); npsauv.m -----------------------------------------
    K_pdot: float = -1.0e-3
    K_rdot: float = -3.4e-5
    K_pq: float = -6.9e-5
    K_qr: float = 1.7e-2
    K_vdot: float = 1.2e-4
    K_p: float = -1.1e-2
    K_r: float = -8.4e-4
    K_vq: float = -5.1e-3
    K_wp: float = -1.3e-4
    K_wr: float = 1.4e-2
    K_v: float = 3.1e-3
    K_vw: float = -1.9e-1
    K_db2: float = 0.0
    K_pn: float = -5.7e-4
    K_prop: float = 0.0

    # --- pitch derivatives (-); npsauv.m ----------------------------------------
    M_qdot: float = -1.7e-2
    M_pp: float = 5.3e-5
    M_pr: float = 5.0e-3
    M_rr: float = 2.9e-3
    M_wdot: float = -6.8e-3
    M_uq: float = -6.8e-2
    M_vp: float = 1.2e-3
    M_vr: float = 1.7e-2
    M_uw: float = 1.0e-1
    M_vv: float = -2.6e-2
    M_ds: float = -4.1e-2
    M_db2: float = 3.5e-3
    M_qn: float = -1.6e-3
    M_wn: float = -2.9e-3
    M_dsn: float = -5.2e-3

    # --- yaw derivatives (-); npsauv.m ------------------------------------------
    N_pdot: float = -3.4e-5
    N_rdot: float = -3.4e-3
    N_pq: float = -2.1e-2
    N_qr: float = 2.7e-3
    N_vdot: float = 1.2e-3
    N_p: float = -8.4e-4
    N_r: float = -1.6e-2
    N_vq: float = -1.0e-2
    N_wp: float = -1.7e-2
    N_wr: float = 7.4e-3
    N_v: float = -7.4e-3
    N_vw: float = -2.7e-2
    N_dr: float = -1.3e-2
    N_prop: float = 0.0

    # --- propeller; npsauv.m ------------------------------------------------------
    propeller_drag_coefficient: float = 0.00385  # Cd0 in X_prop = Cd0 (|prop| prop - 1) (-)
    propeller_advance_factor: float = 0.012  # prop = factor * n_p / (u + guard), n_p in rad/s (m/rad)
    propeller_thrust_factor: float = 0.008  # Ct = factor * L^2 |prop| prop / 2 (1/m^2)
    propeller_guard: float = 1e-10  # eps_prop: added to u and to the epsilon denominator (m/s, -)

    # --- cross-flow drag; npsauv.m -----------------------------------------------
    crossflow_sections: int = 10  # strips of width L/10, stations -L/2 : L/10 : L/2 (11) (-)
    crossflow_height: float = 0.53  # Hx, average height of the submerged body (m)
    crossflow_width: float = 0.53  # Bx, average width of the submerged body (m)
    crossflow_guard: float = 1e-6  # epsilon_drag, added to the cross-flow speed (m/s)

    # --- actuators; npsauv.m -----------------------------------------------------
    fin_angle_max: float = math.radians(20.0)  # rudder, stern and bow plane limit (rad)
    propeller_speed_max: float = 1500.0  # propeller limit (rpm)
    actuator_time_constant: float = 0.1  # T_actuator of all five actuators (s)

    # --- derived quantities (Python floats, deterministic) -------------------
    @property
    def mass(self):
        """``m = W / g`` (kg)."""
        return self.weight / self.gravity

    def prime_scale(self, power):
        """``1/2 rho L^power``, the prime-system scale ``r_power`` (kg/m^(3 - power))."""
        return (1 / 2) * self.rho * self.length**power

    @property
    def actuator_limits(self):
        """Magnitude limits of ``[delta_r, delta_s, delta_bp, delta_bs, n]`` (rad x4, rpm)."""
        fin = self.fin_angle_max
        return (fin, fin, fin, fin, self.propeller_speed_max)

    @property
    def crossflow_stations(self):
        """The strip positions ``x_L`` (m) of the range ``-L/2 : L/10 : L/2``, last one clipped to ``L/2``."""
        half, step = self.length / 2, self.length / self.crossflow_sections
        stations = [-half + k * step for k in range(self.crossflow_sections)]
        return tuple(stations) + (min(-half + self.crossflow_sections * step, half),)


DEFAULT_PARAMETERS = NpsAuvParameters()
INPUT_LIMITS = DEFAULT_PARAMETERS.actuator_limits  # |ui[k]| <= INPUT_LIMITS[k] (rad x4, rpm)


# --- small deterministic float helpers --------------------------------------
def _skew(a):
    """MSS ``Smtrx(a)``: the cross-product matrix, ``S(a) b = a x b`` (Python floats)."""
    return [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]]


# --- mass -------------------------------------------------------------------
def rigid_body_mass_matrix_values(params=DEFAULT_PARAMETERS):
    """``M_RB = [[m I, -m S(r_bg)], [m S(r_bg), I_g]]`` about the BODY origin (Fossen 2021, Ch. 3), 6x6 floats."""
    p = params
    m = p.mass
    skew = _skew(p.cg)
    inertia = [
        [p.inertia_x, -p.product_xy, -p.product_xz],
        [-p.product_xy, p.inertia_y, -p.product_yz],
        [-p.product_xz, -p.product_yz, p.inertia_z],
    ]
    rows = [[m if i == j else 0.0 for j in range(3)] + [-m * skew[i][j] for j in range(3)] for i in range(3)]
    rows += [[m * skew[i][j] for j in range(3)] + inertia[i] for i in range(3)]
    return rows


def added_mass_matrix_values(params=DEFAULT_PARAMETERS):
    """``M_A = -r3 T^-1 [acceleration derivatives] T^-1``, ``T^-1 = diag(1, 1, 1, L, L, L)``, 6x6 floats.

    The acceleration derivatives (npsauv.m): ``X_udot``; ``Y_vdot, Y_pdot,
    Y_rdot``; ``Z_wdot, Z_qdot``; ``K_vdot, K_pdot, K_rdot``; ``M_wdot,
    M_qdot``; ``N_vdot, N_pdot, N_rdot``; all others zero.
    """
    p = params
    derivatives = [[0.0] * 6 for _ in range(6)]
    derivatives[0][0] = p.X_udot
    derivatives[1][1], derivatives[1][3], derivatives[1][5] = p.Y_vdot, p.Y_pdot, p.Y_rdot
    derivatives[2][2], derivatives[2][4] = p.Z_wdot, p.Z_qdot
    derivatives[3][1], derivatives[3][3], derivatives[3][5] = p.K_vdot, p.K_pdot, p.K_rdot
    derivatives[4][2], derivatives[4][4] = p.M_wdot, p.M_qdot
    derivatives[5][1], derivatives[5][3], derivatives[5][5] = p.N_vdot, p.N_pdot, p.N_rdot
    r3 = p.prime_scale(3)
    scale = [1.0, 1.0, 1.0, p.length, p.length, p.length]
    return [[(r3 * scale[i]) * -derivatives[i][j] * scale[j] for j in range(6)] for i in range(6)]


def mass_matrix_values(params=DEFAULT_PARAMETERS):
    """``M = M_RB + M_A`` as 6x6 Python floats (kg, kg m, kg m^2)."""
    mrb = rigid_body_mass_matrix_values(params)
    ma = added_mass_matrix_values(params)
    return [[mrb[i][j] + ma[i][j] for j in range(6)] for i in range(6)]


def mass_matrix(params=DEFAULT_PARAMETERS) -> ca.DM:
    """``M = M_RB + M_A`` (BODY, about the body origin; npsauv.m) as a 6x6 ``casadi.DM``."""
    return ca.DM(mass_matrix_values(params))


def mass_matrix_inverse(params=DEFAULT_PARAMETERS) -> ca.DM:
    """``M^-1`` as a 6x6 ``casadi.DM`` (inverted on Python floats)."""
    return ca.DM(float_matrices.inverse(mass_matrix_values(params)))


# --- kinematics and current ---------------------------------------------------
def saturate_actuators(actuators, params=DEFAULT_PARAMETERS) -> ca.SX:
    """The actuator states ``[delta_r, delta_s, delta_bp, delta_bs, n]`` clipped to the limits (npsauv.m), 5 SX."""
    return ca.vertcat(*[saturation.symmetric(actuators[k], limit) for k, limit in enumerate(params.actuator_limits)])


def current_velocity(current, psi) -> ca.SX:
    """BODY current velocity ``nu_c`` (6) from ``current = [V_c, beta_c, w_c]`` (m/s, rad, m/s).

    ``u_c = V_c cos(beta_c - psi)``, ``v_c = V_c sin(beta_c - psi)``: the
    horizontal NED current rotated by the yaw angle ``psi`` only; ``w_c`` is the
    BODY heave current (npsauv.m).
    """
    speed, direction, heave = current[0], current[1], current[2]
    return ca.vertcat(speed * ca.cos(direction - psi), speed * ca.sin(direction - psi), heave, 0, 0, 0)


# --- forces -----------------------------------------------------------------
def _advance_terms(n_rpm, u, params):
    """``(n_p, u + 1e-10, prop, Ct)`` of MSS's propeller term (rad/s, m/s, -, -)."""
    p = params
    n_p = n_rpm / 60 * 2 * math.pi
    advance = u + p.propeller_guard
    prop = p.propeller_advance_factor * n_p / advance
    thrust_coefficient = p.propeller_thrust_factor * p.length**2 * ca.fabs(prop) * prop / 2
    return n_p, advance, prop, thrust_coefficient


def propeller(n_rpm, u, params=DEFAULT_PARAMETERS, plant=NOMINAL):
    """MSS's propeller term at the propeller speed ``n_rpm`` and the surge velocity ``u`` (BODY, m/s).

    ``n_p = n / 60 * 2 pi`` (rad/s), ``prop = 0.012 n_p / (u + 1e-10)``,
    ``X_prop = Cd0 (|prop| prop - 1)`` (nondimensional: the surge force is
    ``r2 u_r^2 X_prop``), ``Ct = 0.008 L^2 |prop| prop / 2``,
    ``Ct1 = 0.008 L^2 / 2`` and
    ``epsilon = -1 + sign(n_p)/sign(u + 1e-10) (sqrt(Ct + 1) - 1) / (sqrt(Ct1 + 1) - 1 + 1e-10)``
    (npsauv.m).  MSS passes the surge velocity over ground ``u`` here, not ``u_r``.

    Returns
    -------
    (x_prop, epsilon, domain_ok) : SX; ``domain_ok`` is 1.0 where MSS's formula is
        real and defined (``Ct + 1 >= 0`` and ``u + 1e-10 != 0``), else 0.0
        (there ``epsilon`` is NaN or infinite).
    """
    p = params
    n_p, advance, prop, thrust_coefficient = _advance_terms(n_rpm, u, p)
    x_prop = p.propeller_drag_coefficient * (plant.scale("thrust") * (ca.fabs(prop) * prop) - plant.scale("drag") * 1)
    design_coefficient = p.propeller_thrust_factor * p.length**2 / 2
    direction = ca.sign(n_p) / ca.sign(advance)
    epsilon = -1 + direction * (ca.sqrt(thrust_coefficient + 1) - 1) / (
        math.sqrt(design_coefficient + 1) - 1 + p.propeller_guard
    )
    domain_ok = ca.logic_and(thrust_coefficient + 1 >= 0, advance != 0)
    return x_prop, epsilon, domain_ok


def propeller_terms_of_state(x, params=DEFAULT_PARAMETERS):
    """``(Ct + 1, u + 1e-10)`` of the state ``x`` (17), the two quantities that bound MSS's domain (SX)."""
    n_rpm = saturation.symmetric(x[PROPELLER_STATE], params.propeller_speed_max)
    _, advance, _, thrust_coefficient = _advance_terms(n_rpm, x[0], params)
    return thrust_coefficient + 1, advance


def fin_forces(fins, nu_r, epsilon, params=DEFAULT_PARAMETERS, plant=NOMINAL) -> ca.SX:
    """The terms of MSS's ``tau_control`` that contain a fin angle, BODY (6 SX).

    ``fins = [delta_r, delta_s, delta_bp, delta_bs]`` (rad, already saturated),
    ``nu_r`` the relative velocity (6), ``epsilon`` the propeller-wake factor of
    :func:`propeller`.  Surge: fin-rate couplings (``X_rdr, X_qds, X_qdb2``),
    fin-velocity couplings (``X_vdr, X_wds, X_wdb2``), fin drag (``X_dsds,
    X_drdr``) and their wake parts (``X_qdsn, X_wdsn, X_dsdsn``); sway and yaw
    from the rudder; heave and pitch from the stern plane (with its wake part)
    and the bow planes; roll from the bow planes (``K_db2 = 0``).  npsauv.m.
    """
    p = params
    r2, r3 = p.prime_scale(2), p.prime_scale(3)
    delta_r, delta_s, delta_bp, delta_bs = fins[0], fins[1], fins[2], fins[3]
    u, v, w, q, r = nu_r[0], nu_r[1], nu_r[2], nu_r[4], nu_r[5]
    bow = delta_bp + delta_bs
    surge = (
        r3 * (p.X_rdr * u * r * delta_r + (p.X_qds * delta_s + p.X_qdb2 * bow) * u * q)
        + r2 * (p.X_vdr * u * v * delta_r + (p.X_wds * delta_s + p.X_wdb2 * bow) * u * w)
        + r2 * (p.X_dsds * delta_s**2 + p.X_drdr * delta_r**2) * u**2
        + r3 * p.X_qdsn * u * q * delta_s * epsilon
        + r2 * (p.X_wdsn * u * w * delta_s + p.X_dsdsn * u**2 * delta_s**2) * epsilon
    )
    sway = r2 * p.Y_dr * u**2 * delta_r
    heave = r2 * u**2 * ((p.Z_ds + p.Z_dsn * epsilon) * delta_s + p.Z_db2 * bow)
    roll = r3 * u**2 * p.K_db2 * bow
    pitch = r3 * u**2 * ((p.M_ds + p.M_dsn * epsilon) * delta_s + p.M_db2 * bow)
    yaw = r3 * u**2 * p.N_dr * delta_r
    return plant.scale("fin_lift") * ca.vertcat(surge, sway, heave, roll, pitch, yaw)


def fin_heave_force(fins, nu_r, epsilon, params=DEFAULT_PARAMETERS) -> ca.SX:
    """The fins' heave force ``r2 u_r^2 ((Z_ds + Z_dsn epsilon) delta_s + Z_db2 (delta_bp + delta_bs))`` (N, BODY)."""
    return fin_forces(fins, nu_r, epsilon, params)[2]


def propeller_wake_forces(nu_r, epsilon, params=DEFAULT_PARAMETERS) -> ca.SX:
    """The terms of MSS's ``tau_control`` in the propeller wake that contain no fin angle, BODY (6 SX).

    ``Z_qn, Z_wn`` (heave), ``K_pn`` and the propeller roll ``K_prop u_r^3``,
    ``M_qn, M_wn`` (pitch), the propeller yaw ``N_prop u_r^2`` (npsauv.m;
    ``K_prop = N_prop = 0``).
    """
    p = params
    r2, r3, r4 = p.prime_scale(2), p.prime_scale(3), p.prime_scale(4)
    u, w, pr, q = nu_r[0], nu_r[2], nu_r[3], nu_r[4]
    heave = r3 * p.Z_qn * u * q * epsilon + r2 * p.Z_wn * u * w * epsilon
    roll = r4 * p.K_pn * u * pr * epsilon + r3 * u**3 * p.K_prop
    pitch = r4 * p.M_qn * u * q * epsilon + r3 * p.M_wn * w * u * epsilon
    yaw = r3 * u**2 * p.N_prop
    return ca.vertcat(0, 0, heave, roll, pitch, yaw)


def actuator_forces(actuators, nu_r, params=DEFAULT_PARAMETERS, surge_velocity=None, plant=NOMINAL) -> ca.SX:
    """``tau_act``: MSS's ``tau_control`` (npsauv.m) in BODY, 6 SX.

    Parameters
    ----------
    actuators : 5 SX, the ACTUAL (already saturated) ``[delta_r, delta_s,
        delta_bp, delta_bs, n]`` (rad x4, rpm).
    nu_r : 6 SX, the relative velocity ``nu - nu_c`` (BODY).
    surge_velocity : SX, the surge velocity over ground ``u`` that MSS uses in
        the propeller's advance ratio; ``None`` (zero current) takes ``nu_r[0]``.

    The sum of :func:`fin_forces`, :func:`propeller_wake_forces` and the
    propeller surge force ``r2 u_r^2 X_prop`` (which includes the hull's surge
    resistance; see the module docstring).
    """
    u = nu_r[0] if surge_velocity is None else surge_velocity
    x_prop, epsilon, _ = propeller(actuators[4], u, params, plant)
    propeller_surge = params.prime_scale(2) * nu_r[0] ** 2 * x_prop
    return (
        fin_forces(actuators[0:4], nu_r, epsilon, params, plant)
        + propeller_wake_forces(nu_r, epsilon, params)
        + ca.vertcat(propeller_surge, 0, 0, 0, 0, 0)
    )


def rigid_body_coriolis_forces(nu, nu_r, params=DEFAULT_PARAMETERS, plant=NOMINAL) -> ca.SX:
    """``-C_RB nu_r``: the rigid-body Coriolis and centripetal terms of MSS's ``tau_hydrodynamic``, BODY (6 SX).

    Linear velocities relative (``nu_r``), angular rates from ``nu`` (the same
    in both), CG ``r_bg`` and the inertia matrix with its products (npsauv.m;
    Fossen 2021, Ch. 3).
    """
    p = params
    scale = plant.scale("mass")
    m = scale * p.mass
    x_g, y_g, z_g = p.cg
    ix, iy, iz = scale * p.inertia_x, scale * p.inertia_y, scale * p.inertia_z
    ixy, iyz, ixz = scale * p.product_xy, scale * p.product_yz, scale * p.product_xz
    u, v, w = nu_r[0], nu_r[1], nu_r[2]
    pr, q, r = nu[3], nu[4], nu[5]
    surge = m * (v * r - w * q + x_g * (q**2 + r**2) - y_g * pr * q - z_g * pr * r)
    sway = -m * (u * r - w * pr + x_g * pr * q - y_g * (pr**2 + r**2) + z_g * q * r)
    heave = m * (v * pr - u * q + x_g * pr * r + y_g * q * r - z_g * (pr**2 + q**2))
    roll = (
        (iy - iz) * q * r - ixy * pr * r - (r**2 - q**2) * iyz + ixz * pr * q
        - m * (y_g * (v * pr - u * q) - z_g * (u * r - w * pr))
    )  # fmt: skip
    pitch = (
        -(iz - ix) * pr * r + ixy * q * r - iyz * pr * q - (pr**2 - r**2) * ixz
        + m * (x_g * (v * pr - u * q) - z_g * (w * q - v * r))
    )  # fmt: skip
    yaw = (
        (ix - iy) * pr * q + (pr**2 - q**2) * ixy + iyz * pr * r - ixz * q * r
        - m * (x_g * (u * r - w * pr) - y_g * (w * q - v * r))
    )  # fmt: skip
    return ca.vertcat(surge, sway, heave, roll, pitch, yaw)


def hydrodynamic_derivative_forces(nu, nu_r, params=DEFAULT_PARAMETERS, plant=NOMINAL) -> ca.SX:
    """The velocity-derivative terms of MSS's ``tau_hydrodynamic`` (Healey and Lienard 1993), BODY (6 SX).

    Linear velocities relative (``nu_r``), angular rates from ``nu``; each
    group is scaled by its prime-system factor ``r_k = 1/2 rho L^k``.
    """
    p = params
    r2, r3, r4, r5 = (p.prime_scale(k) for k in (2, 3, 4, 5))
    u, v, w = nu_r[0], nu_r[1], nu_r[2]
    pr, q, r = nu[3], nu[4], nu[5]
    surge = (
        r2 * (p.X_vv * v**2 + p.X_ww * w**2)
        + r3 * (p.X_vr * v * r + p.X_wq * w * q + p.X_vp * v * pr)
        + r4 * (p.X_qq * q**2 + p.X_rr * r**2 + p.X_pr * pr * r + p.X_pp * pr**2)
    )
    sway = (
        r2 * (p.Y_v * u * v + p.Y_vw * v * w)
        + r3 * (p.Y_p * u * pr + p.Y_r * u * r + p.Y_vq * v * q + p.Y_wp * w * pr + p.Y_wr * w * r)
        + r4 * (p.Y_pq * pr * q + p.Y_qr * q * r)
    )
    heave = (
        r2 * (p.Z_w * w * u + p.Z_vv * v**2)
        + r3 * (p.Z_q * u * q + p.Z_vp * v * pr + p.Z_vr * v * r)
        + r4 * (p.Z_pp * pr**2 + p.Z_pr * pr * r + p.Z_rr * r**2)
    )
    roll = (
        r3 * (p.K_v * u * v + p.K_vw * v * w)
        + r4 * (p.K_p * u * pr + p.K_r * u * r + p.K_vq * v * q + p.K_wp * w * pr + p.K_wr * w * r)
        + r5 * (p.K_pq * pr * q + p.K_qr * q * r)
    )
    pitch = (
        r3 * (p.M_uw * u * w + p.M_vv * v**2)
        + r4 * (p.M_uq * u * q + p.M_vp * v * pr + p.M_vr * v * r)
        + r5 * (p.M_pp * pr**2 + p.M_pr * pr * r + p.M_rr * r**2)
    )
    yaw = (
        r3 * (p.N_v * u * v + p.N_vw * v * w)
        + r4 * (p.N_p * u * pr + p.N_r * u * r + p.N_vq * v * q + p.N_wp * w * pr + p.N_wr * w * r)
        + r5 * (p.N_pq * pr * q + p.N_qr * q * r)
    )
    return plant.scale("hydrodynamic") * ca.vertcat(surge, sway, heave, roll, pitch, yaw)


def hydrodynamic_forces(nu, nu_r, params=DEFAULT_PARAMETERS, plant=NOMINAL) -> ca.SX:
    """MSS's ``tau_hydrodynamic``: derivative terms plus rigid-body Coriolis terms, BODY (6 SX).

    ``nu`` gives the angular rates, ``nu_r`` the relative linear velocities
    (npsauv.m writes every term in ``u_r, v_r, w_r, p, q, r``).
    """
    return hydrodynamic_derivative_forces(nu, nu_r, params, plant) + rigid_body_coriolis_forces(nu, nu_r, params, plant)


def crossflow_drag(nu_r, params=DEFAULT_PARAMETERS, plant=NOMINAL) -> ca.SX:
    """Cross-flow drag of a block-shaped body by strip theory (npsauv.m), BODY (6 SX).

    At each station ``x_L`` (:attr:`NpsAuvParameters.crossflow_stations`), with
    ``v_L = v_r + x_L r``, ``w_L = w_r - x_L q``,
    ``U_cf = sqrt(v_L^2 + w_L^2) + 1e-6`` and
    ``d = Cdy Hx v_L^2 + Cdz Bx w_L^2``, the sums
    ``C_y = sum dx d v_L / U_cf``, ``C_z = sum dx d w_L / U_cf``,
    ``C_m = sum dx d (w_r + x_L q) / U_cf x_L`` and
    ``C_n = sum dx d v_L / U_cf x_L`` give ``tau = rho/2 [0, -C_y, -C_z, 0, -C_m, -C_n]``.
    The pitch sum's ``(w_r + x_L q)`` differs in sign from the heave sum's
    ``w_L = (w_r - x_L q)``: MSS as published, reproduced (a consistent strip
    theory would use ``w_L`` in both).
    """
    p = params
    dx = p.length / p.crossflow_sections
    v_r, w_r, q, r = nu_r[1], nu_r[2], nu_r[4], nu_r[5]
    c_y = c_z = c_m = c_n = 0
    for x_l in p.crossflow_stations:
        v_l = v_r + x_l * r
        w_l = w_r - x_l * q
        speed = ca.sqrt(v_l**2 + w_l**2) + p.crossflow_guard
        drag = p.drag_coefficient_y * p.crossflow_height * v_l**2 + p.drag_coefficient_z * p.crossflow_width * w_l**2
        c_y += dx * drag * v_l / speed
        c_z += dx * drag * w_l / speed
        c_m += dx * drag * (w_r + x_l * q) / speed * x_l
        c_n += dx * drag * v_l / speed * x_l
    return plant.scale("drag") * ((p.rho / 2) * ca.vertcat(0, -c_y, -c_z, 0, -c_m, -c_n))


def restoring_forces(phi, theta, params=DEFAULT_PARAMETERS) -> ca.SX:
    """The restoring vector ``g(eta)`` of gravity and buoyancy (MSS gvect.m), BODY (6 SX).

    It enters the equations of motion as ``-g(eta)``
    (``M nu_dot = ... - g(eta)``), from the weight ``W``, buoyancy ``B``, CG
    ``r_bg`` and CB ``r_bb``.
    """
    p = params
    w, b = p.weight, p.buoyancy
    xg, yg, zg = p.cg
    xb, yb, zb = p.cb
    sth, cth = ca.sin(theta), ca.cos(theta)
    sphi, cphi = ca.sin(phi), ca.cos(phi)
    moment_x = xg * w - xb * b
    moment_y = yg * w - yb * b
    moment_z = zg * w - zb * b
    return ca.vertcat(
        (w - b) * sth,
        -(w - b) * cth * sphi,
        -(w - b) * cth * cphi,
        -moment_y * cth * cphi + moment_z * cth * sphi,
        moment_z * sth + moment_x * cth * cphi,
        -moment_x * cth * sphi - moment_y * sth,
    )


def _non_actuator_forces(nu, nu_r, phi, theta, params, plant=NOMINAL):
    """``tau_hydro + tau_crossflow - g(eta)``: the right-hand side without the actuators (BODY, 6 SX)."""
    hydro = hydrodynamic_forces(nu, nu_r, params, plant) + crossflow_drag(nu_r, params, plant)
    return hydro - restoring_forces(phi, theta, params)


def n_vector(nu, pose, params=DEFAULT_PARAMETERS) -> ca.SX:
    """``n(nu, eta)`` at zero current: ``M nu_dot = actuator_forces(a, nu) - n(nu, eta)`` (BODY, 6 SX).

    ``n = g(eta) - tau_hydro(nu, nu) - tau_crossflow(nu)``; ``pose = eta =
    [x, y, z, phi, theta, psi]`` (NED, rad).  The hull's surge resistance and
    the propeller-wake terms belong to MSS's ``tau_control`` and so to
    :func:`actuator_forces`, not here.
    """
    return -_non_actuator_forces(nu, nu, pose[3], pose[4], params)


def state_derivative(x, ui, current, params=DEFAULT_PARAMETERS, plant=NOMINAL):
    """``xdot`` of the NPS AUV (npsauv.m) and the speed ``U = sqrt(u^2 + v^2 + w^2)`` (m/s).

    Parameters
    ----------
    x : 17 SX, ``[nu (BODY); eta (NED, ZYX Euler); actuator states]``
        (see ``STATE_LABELS``, ``STATE_UNITS``); the actuator states are
        saturated before use.
    ui : 5 SX, commands ``[delta_r, delta_s, delta_bp, delta_bs, n]`` (rad x4, rpm), not saturated.
    current : 3 SX, ``[V_c, beta_c, w_c]`` (m/s, rad NED, m/s BODY heave).

    Returns
    -------
    (xdot, U) : 17 SX and SX.
    """
    p = params
    nu = x[0:6]
    phi, theta, psi = x[9], x[10], x[11]
    nu_c = current_velocity(current, psi)
    nu_r = nu - nu_c
    current_rate = ca.vertcat(nu_c[1] * nu[5], -nu_c[0] * nu[5], 0, 0, 0, 0)
    actuators = saturate_actuators(x[ACTUATOR_SLICE], p)
    actuator_rate = (ui - actuators) / p.actuator_time_constant
    forces = actuator_forces(actuators, nu_r, p, surge_velocity=nu[0], plant=plant) + _non_actuator_forces(
        nu, nu_r, phi, theta, p, plant
    )
    inverse = mass_matrix_inverse(p) if plant.mass_matrix_inverse is None else plant.mass_matrix_inverse
    nu_dot = current_rate + inverse @ forces
    eta_dot = kinematics.euler_transformation(x[6:12]) @ nu
    speed = ca.sqrt(nu[0] ** 2 + nu[1] ** 2 + nu[2] ** 2)
    return ca.vertcat(nu_dot, eta_dot, actuator_rate), speed


def domain_valid(x, current=(0.0, 0.0, 0.0), params=DEFAULT_PARAMETERS) -> ca.SX:
    """1.0 where MSS's ``xdot`` is real and finite at the state ``x`` (17), else 0.0 (SX).

    The propeller term must be real (``Ct + 1 >= 0``, see :func:`propeller`)
    with its sign guard defined (``u + 1e-10 != 0``), and ``cos(theta) != 0``
    (Euler-angle rates).  The current does not enter: MSS's propeller term uses
    the surge velocity over ground.
    """
    ct_plus_one, advance = propeller_terms_of_state(x, params)
    propeller_ok = ca.logic_and(ct_plus_one >= 0, advance != 0)
    return ca.logic_and(propeller_ok, ca.cos(x[10]) != 0)


# --- allocation ---------------------------------------------------------------
def _inverse_gain(demand, gain, gain_sign, limit):
    """``demand / gain`` saturated at ``+-limit``, no division where ``gain = 0``.

    ``gain_sign`` is the sign the gain has when it is not zero (so that a
    vanishing gain saturates in the direction of the demand).  Returns the
    value and a flag (1.0 when ``|demand| > |gain| limit``).
    """
    reachable = ca.fabs(demand) <= ca.fabs(gain) * limit
    safe_gain = ca.if_else(ca.logic_and(reachable, gain != 0), gain, 1.0)
    value = ca.if_else(reachable, demand / safe_gain, limit * ca.sign(demand) * gain_sign)
    return saturation.symmetric(value, limit), ca.logic_not(reachable)


def propeller_speed_for_surge_force(force, u, params=DEFAULT_PARAMETERS):
    """The propeller speed (rpm) whose MSS surge force ``r2 u^2 X_prop`` equals ``force`` (N), zero current.

    Exact inverse without a division by ``u``: with ``c = 0.012 n_p u / (u +
    1e-10)``, ``r2 u^2 Cd0 (|prop| prop - 1) = r2 Cd0 (|c| c - u^2)``, so
    ``c = sign(s) sqrt(|s|)`` with ``s = force / (r2 Cd0) + u^2`` (continuous
    through zero thrust, ``s = 0``), and ``n_p = c / g`` with
    ``g = 0.012 u / (u + 1e-10)``, saturated at +-1500 rpm.  At ``u = 0``
    (``g = 0``) a non-zero ``c`` saturates.

    Returns
    -------
    (n_rpm, saturated) : SX, SX flag.
    """
    p = params
    r2 = p.prime_scale(2)
    s = force / (r2 * p.propeller_drag_coefficient) + u**2
    c = ca.sign(s) * ca.sqrt(ca.fabs(s))
    gain = p.propeller_advance_factor * u / (u + p.propeller_guard)
    n_max = p.propeller_speed_max / 60 * 2 * math.pi
    n_p, saturated = _inverse_gain(c, gain, ca.if_else(gain < 0, -1.0, 1.0), n_max)
    return saturation.symmetric(n_p * 60 / (2 * math.pi), p.propeller_speed_max), saturated


def zero_heave_bow_ratio(epsilon, params=DEFAULT_PARAMETERS):
    """``k = (Z_ds + Z_dsn epsilon) / (2 Z_db2)``: ``delta_bp = delta_bs = -k delta_s`` zeroes the fins' heave force."""
    return (params.Z_ds + params.Z_dsn * epsilon) / (2 * params.Z_db2)


def allocate(demand, measurement, params=DEFAULT_PARAMETERS) -> Allocation:
    """Invert the actuator map for ``demand = [X, M, N]`` (N, N m, N m; BODY) at zero current.

    ``measurement`` is the measured state (17, incl. the actuator states);
    ``epsilon`` comes from its propeller state ``x[16]`` (saturated) and surge
    velocity.  Rudder from ``N``; stern and bow planes from ``M`` with zero
    fin heave force while the bow planes are within their limit; propeller
    from ``X`` minus the fins' surge terms (see the module docstring).

    Returns
    -------
    Allocation : saturated ``[delta_r, delta_s, delta_bp, delta_bs, n]``, flags, validity.
    """
    p = params
    fin_max = p.fin_angle_max
    nu = measurement[0:6]
    u = nu[0]
    u2 = u**2
    n_measured = saturation.symmetric(measurement[PROPELLER_STATE], p.propeller_speed_max)
    _, epsilon_measured, valid = propeller(n_measured, u, p)
    epsilon = ca.if_else(valid, epsilon_measured, 0.0)
    r3 = p.prime_scale(3)
    wake = propeller_wake_forces(nu, epsilon, p)

    # Yaw: N = N_wake + r3 u^2 N_dr delta_r.
    rudder_gain = r3 * p.N_dr
    delta_r, rudder_saturated = _inverse_gain(demand[2] - wake[5], u2 * rudder_gain, math.copysign(1, p.N_dr), fin_max)

    # Pitch: M = M_wake + u^2 (stern_gain delta_s + 2 bow_gain delta_b).
    pitch_demand = demand[1] - wake[4]
    stern_gain = r3 * (p.M_ds + p.M_dsn * epsilon)
    bow_gain = r3 * p.M_db2
    ratio = zero_heave_bow_ratio(epsilon, p)
    combined_gain = stern_gain - 2 * bow_gain * ratio  # per rad of delta_s with delta_b = -k delta_s
    stern_at_bow_limit = fin_max / ca.fabs(ratio)
    zero_heave = ca.fabs(pitch_demand) <= u2 * ca.fabs(combined_gain) * stern_at_bow_limit
    safe_gain = ca.if_else(ca.logic_and(zero_heave, combined_gain * u2 != 0), combined_gain * u2, 1.0)
    delta_s_zero_heave = pitch_demand / safe_gain
    stern_direction = ca.sign(pitch_demand) * ca.sign(combined_gain)
    delta_b_held = -ca.sign(ratio) * stern_direction * fin_max
    delta_s_rest, stern_saturated = _inverse_gain(
        pitch_demand - 2 * u2 * bow_gain * delta_b_held, u2 * stern_gain, ca.sign(stern_gain), fin_max
    )
    delta_s = saturation.symmetric(ca.if_else(zero_heave, delta_s_zero_heave, delta_s_rest), fin_max)
    delta_b = saturation.symmetric(ca.if_else(zero_heave, -ratio * delta_s_zero_heave, delta_b_held), fin_max)
    stern_saturated = ca.if_else(zero_heave, 0.0, stern_saturated)
    bow_saturated = ca.logic_not(zero_heave)

    # Surge: X = X_fins(allocated angles) + r2 u^2 X_prop(n).
    fins = ca.vertcat(delta_r, delta_s, delta_b, delta_b)
    surge_fins = fin_forces(fins, nu, epsilon, p)[0] + wake[0]
    n_rpm, propeller_saturated = propeller_speed_for_surge_force(demand[0] - surge_fins, u, p)

    return Allocation(
        commands=ca.vertcat(fins, n_rpm),
        saturated=ca.vertcat(rudder_saturated, stern_saturated, bow_saturated, bow_saturated, propeller_saturated),
        valid=valid,
    )


# --- the Vehicle value ---------------------------------------------------------
@functools.cache
def _domain_terms(params):
    """``casadi.Function`` ``(x) -> (valid, Ct + 1, u + 1e-10)``: :func:`domain_valid` and its two terms."""
    x = ca.SX.sym("x", STATE_SIZE)
    ct_plus_one, advance = propeller_terms_of_state(x, params)
    return ca.Function("npsauv_domain", [x], [domain_valid(x, (0, 0, 0), params), ct_plus_one, advance])


def explain_domain(x, params=DEFAULT_PARAMETERS):
    """Why MSS's ``xdot`` is complex or undefined at the numeric state ``x`` (17): a sentence naming the entries."""
    valid, ct_plus_one, advance = (float(v) for v in _domain_terms(params)(x))
    if valid:
        return "the model is defined at this state"
    n_rpm = min(max(float(x[PROPELLER_STATE]), -params.propeller_speed_max), params.propeller_speed_max)
    if advance == 0.0:
        return (
            f"x[0] (u) = {float(x[0])!r} m/s makes u + {params.propeller_guard} zero: the propeller term of MSS "
            "npsauv.m divides by sign(u + 1e-10) and by u + 1e-10 there, so xdot is not finite"
        )
    if not ct_plus_one >= 0:
        prop = params.propeller_advance_factor * (n_rpm / 60 * 2 * math.pi) / advance
        prop_limit = math.sqrt(2 / (params.propeller_thrust_factor * params.length**2))
        return (
            f"the propeller term sqrt(Ct + 1) of MSS npsauv.m is complex: Ct + 1 = {ct_plus_one:.6g} < 0 because the "
            f"propeller x[16] (n = {n_rpm:.6g} rpm after saturation) turns against the surge velocity x[0] "
            f"(u = {float(x[0]):.6g} m/s) too fast for that speed (0.012 n_p / (u + 1e-10) = {prop:.4g}, below "
            f"-{prop_limit:.4g}), e.g. a reverse propeller at low forward speed (or a forward-turning one while "
            "slowly going astern); MSS's xdot is complex there"
        )
    return f"x[10] (theta) = {float(x[10])!r} rad makes cos(theta) zero, where the Euler-angle rates are singular"


def _state_derivative(x, ui, current, attitude, params, plant=NOMINAL):
    kinematics.check_attitude(attitude)
    return state_derivative(x, ui, current, params, plant)


# The groups of terms a plant model can scale (model uncertainty): rigid-body mass and inertia, added mass, the
# velocity-derivative (hydrodynamic) terms, cross-flow drag and hull resistance, fin lift, propeller thrust.
SCALE_NAMES = ("mass", "added_mass", "hydrodynamic", "drag", "fin_lift", "thrust")


def mass_matrix_parts(params=DEFAULT_PARAMETERS):
    """``(M_RB, M_A)`` as 6x6 Python floats (the parts that the mass and added-mass scales multiply)."""
    return rigid_body_mass_matrix_values(params), added_mass_matrix_values(params)


def _n_vector(nu, pose, attitude, params):
    return n_vector(nu, pose, params)


def _actuator_forces(actuators, nu, params):
    """``tau_act`` at zero current of the actuator values, saturated as the model saturates its states."""
    return actuator_forces(saturate_actuators(actuators, params), nu, params)


def _domain(x, ui, current, params):
    return domain_valid(x, current, params)


def _explain(x):
    return explain_domain(x)


def _input_field(name, unit, description, limit):
    return Field(name, 1, unit, description, (), (-limit,), (limit,))


def vehicle():
    """The NPS AUV as a :class:`~vrpguide.vehicles.Vehicle` (Euler attitude; 17 states with the actuators)."""
    params = DEFAULT_PARAMETERS
    limits = params.actuator_limits
    descriptions = (
        "rudder angle command",
        "stern-plane angle command",
        "port bow-plane angle command",
        "starboard bow-plane angle command",
        "propeller speed command",
    )
    inputs = Layout(
        "npsauv inputs",
        tuple(_input_field(*row) for row in zip(INPUT_LABELS, INPUT_UNITS, descriptions, limits)),
    )
    actuators = Field(
        "actuators", 5, INPUT_UNITS, "actuator states (first-order, T = 0.1 s; saturated before use)", STATE_LABELS[12:]
    )
    return Vehicle(
        name="npsauv",
        title="NPS AUV",
        model=params,
        state_layout=state_layout("npsauv", kinematics.EULER, actuators),
        quaternion_state_layout=None,
        input_layout=inputs,
        actuated_dofs=(1, 0, 0, 0, 1, 1),
        axis_actuators=(4, 0, 1),  # x_e <-> propeller, y_e <-> rudder, z_e <-> stern plane
        rudder_index=0,
        stern_plane_index=1,
        propeller_index=4,
        actuator_states=True,
        state_derivative_of=_state_derivative,
        mass_matrix_of=mass_matrix,
        n_vector_of=_n_vector,
        actuator_forces_of=_actuator_forces,
        allocate_of=allocate,
        domain_of=_domain,
        domain_summary="MSS's propeller term sqrt(Ct + 1) is real only for Ct >= -1: not with the propeller turning "
        "fast against the surge velocity, e.g. in reverse at low forward speed",
        domain_message=_explain,
        scale_names=SCALE_NAMES,
        mass_matrix_parts_of=mass_matrix_parts,
    )
