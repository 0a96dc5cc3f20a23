"""The inner loop: feedback linearization (eq. 13), exact on the actuated DOFs of any vehicle.

The paper's inner loop (BODY frame)::

    tau = M (nu_c_dot + K (nu_c - nu)) + n(nu, eta)          (eq. 13)

with ``n`` of eq. (12) (zero current: the controller does not know it).  Only
the actuated DOFs ``A`` of ``h_O_B`` can be applied; the actuators also make
forces in unactuated DOFs ``U`` (a rudder's side force, a stern plane's heave
force).  Write ``a = nu_c_dot + K (nu_c - nu)`` for the desired acceleration.
Then ``M nu_dot = tau_act - n`` splits into

    M_AA nu_dot_A + M_AU nu_dot_U = tau_A - n_A
    M_UA nu_dot_A + M_UU nu_dot_U = tau_U - n_U

and ``nu_dot_A = a_A`` holds exactly when

    (I - G S) tau_A = n_A + (M_AA - G M_UA) a_A + G (s_0 - n_U),   G = M_AU M_UU^-1,

where ``tau_U = S tau_A + s_0`` are the unactuated forces the actuators make
with ``tau_A`` (:func:`side_force_map`, taken from the vehicle's own actuator
map and allocation).  They are affine in ``tau_A`` only piecewise and up to
terms such as a propeller-wake factor that follows the propeller speed, so the
map is linearized first at eq. (13)'s ``tau_A`` and then once more at the
solution (a Newton step: the error after it is quadratic in the first one's,
1e-13 relative on the NPS AUV).  When the mass matrix does not couple ``A`` with ``U``
(``M_AU = 0``, as for the Remus 100, whose couplings are surge-pitch and
sway-roll) this is eq. (13) itself, ``tau_A = (M a + n)_A``, whatever the side
forces; for a vehicle whose mass matrix couples them (the NPS AUV: heave-pitch
and sway-yaw added mass) eq. (13) as printed misses ``nu_dot_A = a_A``, and
this form is what makes the actuated error dynamics ``e_dot = -K e``.

``nu_c_dot`` is exact: forward-mode AD of ``nu_c(eta, varpi, z_int)`` along
``eta_dot = J(eta) nu``, ``varpi_dot`` (eq. 29) and ``z_int_dot = eps``
(:func:`vrpguide.guidance.vrp.guidance_function`).  ``nu_c`` depends on the body pose,
the path parameter and the integral only, so there is no algebraic loop.

With sideslip compensation (:mod:`vrpguide.guidance.sideslip`) ``nu_c`` also
depends on the measured unactuated velocities, so ``nu_c_dot,A = g + D nu_dot_U``
and the unactuated accelerations enter the actuated ones.
:func:`compensated_force` solves the dynamics' unactuated rows and the
actuated targets as one linear system (exact on the nominal model, zero current).
"""

import casadi as ca

from vrpguide import kinematics
from vrpguide.vehicles import float_matrices

SIDE_FORCE_PASSES = 2  # linearizations of the side forces: the second is taken at the first solution
# With sideslip compensation eq. (13)'s forces are a poorer first point (the unactuated accelerations move the
# target), so one more pass: on the NPS AUV two passes leave up to 3e-8 m/s^2, three reach rounding.
COMPENSATED_PASSES = 3


def desired_acceleration(nu, velocity, velocity_rate, inner_gains):
    """``a = nu_c_dot + K (nu_c - nu)`` (eq. 13), BODY (6); ``inner_gains`` is the diagonal of ``K`` (1/s)."""
    return velocity_rate + ca.diag(inner_gains) @ (velocity - nu)


def _partition(vehicle):
    actuated = list(vehicle.applied_dofs)
    unactuated = [k for k in range(6) if k not in actuated]
    return actuated, unactuated


def is_decoupled(vehicle):
    """Whether the mass matrix has no entry coupling the actuated DOFs with the unactuated ones (``M_AU = 0``)."""
    actuated, unactuated = _partition(vehicle)
    m = vehicle.mass_matrix()
    return all(float(m[i, j]) == 0.0 for i in actuated for j in unactuated)


def side_force_map(vehicle, estimate, measurement):
    """``(S, s_0)`` with ``tau_U = S tau_A + s_0``: the unactuated forces the allocated actuators make (SX).

    Linearized by AD at the demand ``estimate`` (exact wherever the actuator map
    is affine in the demand between ``estimate`` and the solution, e.g. while
    no actuator saturates).  Zero current, as the rest of the inner loop.
    """
    actuated, unactuated = _partition(vehicle)
    demand = ca.SX.sym("demand", len(actuated))
    nu = measurement[vehicle.state_layout.slice("nu")]
    forces = vehicle.actuator_forces(vehicle.allocate(demand, measurement).commands, nu)
    side = ca.vertcat(*[forces[k] for k in unactuated])
    jacobian = ca.jacobian(side, demand)
    s = ca.substitute(jacobian, demand, estimate)
    s_0 = ca.substitute(side, demand, estimate) - s @ estimate
    return s, s_0


def feedback_linearizing_force(vehicle, measurement, velocity, velocity_rate, inner_gains, attitude=kinematics.EULER):
    """``tau_A``: the forces of the actuated DOFs that give ``nu_dot_A = a_A`` (eq. 13 made exact), BODY.

    Parameters
    ----------
    vehicle : the :class:`~vrpguide.vehicles.Vehicle`.
    measurement : the measured vehicle state (of the vehicle's layout for ``attitude``), SX.
    velocity, velocity_rate : ``nu_c`` and ``nu_c_dot`` (6 each, BODY).
    inner_gains : the diagonal of ``K`` (6, 1/s).
    attitude : the attitude kind of ``measurement`` (Euler angles or a unit quaternion).

    Returns
    -------
    casadi.SX : ``tau`` at :attr:`~vrpguide.vehicles.Vehicle.applied_dofs` (e.g. ``[X, M, N]``).
    """
    layout = vehicle.layout(attitude)
    nu, pose = measurement[layout.slice("nu")], measurement[layout.slice("eta")]
    accel = desired_acceleration(nu, velocity, velocity_rate, inner_gains)
    full = vehicle.mass_matrix() @ accel + vehicle.n_vector(nu, pose, attitude)
    actuated, unactuated = _partition(vehicle)
    estimate = ca.vertcat(*[full[k] for k in actuated])
    if is_decoupled(vehicle):
        return estimate
    m = [[float(v) for v in row] for row in vehicle.mass_matrix().full()]
    m_uu_inverse = float_matrices.inverse([[m[i][j] for j in unactuated] for i in unactuated])
    m_au = [[m[i][j] for j in unactuated] for i in actuated]
    g = float_matrices.matmul(m_au, m_uu_inverse)
    m_ua = [[m[i][j] for j in actuated] for i in unactuated]
    g_m_ua = float_matrices.matmul(g, m_ua)
    schur = ca.DM([[m[i][j] - g_m_ua[r][c] for c, j in enumerate(actuated)] for r, i in enumerate(actuated)])
    n = vehicle.n_vector(nu, pose, attitude)
    n_a = ca.vertcat(*[n[k] for k in actuated])
    n_u = ca.vertcat(*[n[k] for k in unactuated])
    a_a = ca.vertcat(*[accel[k] for k in actuated])
    g = ca.DM(g)
    forces = estimate
    for _ in range(SIDE_FORCE_PASSES):  # Newton passes: the side forces are affine in tau_A only piecewise
        s, s_0 = side_force_map(vehicle, forces, measurement)
        candidate = ca.solve(ca.DM.eye(len(actuated)) - g @ s, n_a + schur @ a_a + g @ (s_0 - n_u))
        # Where the actuator map is not defined at the linearization point (e.g. a commanded propeller speed
        # outside the model's domain) the pass is skipped: the previous forces stay, never a NaN.
        forces = ca.if_else(_all_finite(candidate), candidate, forces)
    return forces


def _mass_blocks(vehicle):
    """``(M_AA, M_AU, M_UA, M_UU)`` of the nominal mass matrix (DM), ``A`` the applied DOFs, ``U`` the others."""
    actuated, unactuated = _partition(vehicle)
    m = vehicle.mass_matrix()
    return tuple(ca.DM(m[rows, cols]) for rows, cols in ((actuated, actuated), (actuated, unactuated),
                                                         (unactuated, actuated), (unactuated, unactuated)))  # fmt: skip


def compensated_force(
    vehicle, measurement, velocity, velocity_rate, inner_gains, sensitivity, attitude=kinematics.EULER
):
    """``(tau_A, nu_dot_U)``: actuated forces and unactuated accelerations with ``nu_dot_A = g_A + D nu_dot_U``.

    The inner loop of the sideslip-compensated law (BODY).  ``velocity_rate``
    is ``nu_c_dot`` with the unactuated velocities held, so the actuated target
    is ``g_A = (velocity_rate + K (nu_c - nu))_A`` plus ``D nu_dot_U``
    (``sensitivity`` ``D``, :func:`vrpguide.guidance.sideslip.unactuated_sensitivity`).
    With the dynamics' rows ``M_AA nu_dot_A + M_AU nu_dot_U = tau_A - n_A`` and
    ``M_UA nu_dot_A + M_UU nu_dot_U = S tau_A + s_0 - n_U`` (the side forces of
    :func:`side_force_map`)::

        [M_UA D + M_UU - S (M_AA D + M_AU)] nu_dot_U = S (n_A + M_AA g_A) + s_0 - n_U - M_UA g_A
        tau_A = n_A + M_AA g_A + (M_AA D + M_AU) nu_dot_U

    linearized at eq. (13)'s forces, then at each solution (:data:`COMPENSATED_PASSES`
    passes, Newton steps as in :func:`feedback_linearizing_force`); a pass whose
    result is not finite is skipped.  ``D = 0`` gives :func:`feedback_linearizing_force`'s forces.
    ``attitude``: the attitude kind of ``measurement``.
    """
    layout = vehicle.layout(attitude)
    nu, pose = measurement[layout.slice("nu")], measurement[layout.slice("eta")]
    actuated, unactuated = _partition(vehicle)
    accel = desired_acceleration(nu, velocity, velocity_rate, inner_gains)
    n = vehicle.n_vector(nu, pose, attitude)
    g_a = ca.vertcat(*[accel[k] for k in actuated])
    n_a = ca.vertcat(*[n[k] for k in actuated])
    n_u = ca.vertcat(*[n[k] for k in unactuated])
    m_aa, m_au, m_ua, m_uu = _mass_blocks(vehicle)
    coupling = m_aa @ sensitivity + m_au  # d tau_A / d nu_dot_U
    unactuated_rows = m_ua @ sensitivity + m_uu
    base = n_a + m_aa @ g_a
    full = vehicle.mass_matrix() @ accel + n
    forces = ca.vertcat(*[full[k] for k in actuated])  # eq. (13): the first linearization point
    rates = ca.SX.zeros(len(unactuated))
    for _ in range(COMPENSATED_PASSES):
        s, s_0 = side_force_map(vehicle, forces, measurement)
        candidate_rates = ca.solve(unactuated_rows - s @ coupling, s @ base + s_0 - n_u - m_ua @ g_a)
        candidate = base + coupling @ candidate_rates
        defined = _all_finite(ca.vertcat(candidate, candidate_rates))
        forces = ca.if_else(defined, candidate, forces)
        rates = ca.if_else(defined, candidate_rates, rates)
    return forces, rates


def _all_finite(values):
    """1 when every entry of ``values`` is finite (SX)."""
    entries = ca.vertsplit(values)
    result = ca.fabs(entries[0]) < ca.inf
    for entry in entries[1:]:
        result = ca.logic_and(result, ca.fabs(entry) < ca.inf)
    return result
