"""The inner loop (eq. 13) and the control allocation to rudder, stern plane and propeller.

Inner loop, feedback linearization (BODY frame)::

    tau = M (nu_c_dot + K (nu_c - nu)) + n(nu, eta)          (eq. 13)

with ``n`` of eq. (12) (zero current: the controller does not know it).  Only
``X``, ``M``, ``N`` (surge force, pitch and yaw moments) can be applied.
Dropping ``Y, Z, K`` keeps the ``u, q, r`` error dynamics exactly
``e_dot = -K e`` because this model's ``M`` has no entry coupling ``{u, q, r}``
with ``{v, w, p}`` (its couplings are surge-pitch and sway-roll); a vehicle
model with such entries would need them accounted for.
``nu_c_dot`` is exact: forward-mode AD of ``nu_c(eta, varpi, z_int)`` along
``eta_dot = J(eta) nu``, ``varpi_dot`` (eq. 29) and ``z_int_dot = eps``
(:func:`commanded_velocity_rate`).  ``nu_c`` depends on the body pose, the
path parameter and the integral only, so there is no algebraic loop.

Allocation (:func:`allocate`) inverts the model's own actuator map at zero
current: with the fin arm ``a`` (``x_r = x_s = -a``), ``M = a Z_s = -a k_s
delta_s`` and ``N = -a Y_r = a k_r delta_r`` (``k = 1/2 rho U^2 A CL``; the two
signs differ).  The fins are solved first and saturated at +-20 deg; the
propeller then supplies ``X_prop = (X - X_r - X_s) / (1 - t)`` with the fin
drag of the saturated angles, from the model's thrust law with its advance
speed term, saturated at +-1525 rpm.  The fin gain vanishes with ``U^2``: at
zero speed any non-zero moment demand saturates the fin, and nothing divides
by zero.

The paper's simplified formulas (Section VI) are :func:`allocate_paper`, for
comparison only: they omit the fin arm ``a``, the fin drag and the advance
speed, and their ``delta_s`` has the wrong sign for this model (a positive
stern-plane angle pitches the Remus 100 nose down; MSS's own simulation passes
``-delta_s``).
"""

import dataclasses

import casadi as ca

from vrpguide import remus100

APPLIED_DOFS = (0, 4, 5)  # X, M, N of tau (eq. 3)


def commanded_velocity_rate(velocity, variables, rates):
    """``nu_c_dot``: forward-mode AD (``jtimes``) of ``velocity(variables)`` along ``rates``.

    ``variables`` must be symbolic primitives, e.g. ``vertcat(pose, varpi, z_int)``
    with ``rates = vertcat(J(eta) nu, varpi_dot, eps)``.
    """
    return ca.jtimes(velocity, variables, rates)


def feedback_linearizing_force(
    nu, velocity, velocity_rate, pose, inner_gains, attitude=remus100.EULER, model=remus100.DEFAULT_PARAMETERS
):
    """``tau = M (nu_c_dot + K (nu_c - nu)) + n(nu, eta)`` (eq. 13), BODY (6).

    ``inner_gains`` is the diagonal of ``K`` (6, 1/s).  Only ``tau[APPLIED_DOFS]``
    can be produced by the actuators.
    """
    desired_acceleration = velocity_rate + ca.diag(inner_gains) @ (velocity - nu)
    return remus100.mass_matrix(model) @ desired_acceleration + remus100.n_vector(nu, pose, attitude, model)


@dataclasses.dataclass(frozen=True)
class Allocation:
    """Actuator commands ``ui = [delta_r, delta_s, n]`` (rad, rad, rpm) within the limits,
    and flags (1.0 / 0.0) telling which demand exceeded its limit."""

    commands: ca.SX
    saturated: ca.SX


def _inverse_gain(demand, gain, limit):
    """``demand / gain`` saturated at ``+-limit``; ``gain >= 0``; no division when ``gain = 0``.

    Returns the value and a flag (1.0 when ``|demand| > limit * gain``).
    """
    saturated = ca.fabs(demand) > limit * gain
    safe_gain = ca.if_else(gain > 0, gain, 1.0)
    value = ca.if_else(saturated, ca.sign(demand) * limit, demand / safe_gain)
    return value, saturated


def _saturated(value, limit):
    return ca.fmin(ca.fmax(value, -limit), limit), ca.fabs(value) > limit


def propeller_speed_for_thrust(thrust, speed_over_ground, model=remus100.DEFAULT_PARAMETERS):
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
    forward = (-b + ca.sqrt(ca.fmax(b**2 + 4 * a * thrust, 0))) / (2 * a)
    reverse = -ca.sqrt(ca.fmax(-thrust / a, 0))
    use_forward = ca.logic_or(thrust > 0, ca.logic_and(thrust >= least, b < 0))
    return ca.if_else(use_forward, forward, reverse)


def allocate(force_x, moment_m, moment_n, nu, model=remus100.DEFAULT_PARAMETERS):
    """Invert the model's actuator map for ``(X, M, N)`` at the velocity ``nu`` (zero current).

    Returns
    -------
    Allocation : saturated ``[delta_r, delta_s, n]`` and saturation flags.
    """
    k_r, k_s = remus100.fin_gains(nu, model)
    arm = model.fin_arm
    delta_max = model.fin_angle_max
    delta_r, rudder_saturated = _inverse_gain(moment_n, arm * k_r, delta_max)
    minus_delta_s, stern_saturated = _inverse_gain(moment_m, arm * k_s, delta_max)
    delta_s = -minus_delta_s
    fin_drag = -k_r * delta_r**2 - k_s * delta_s**2
    thrust = (force_x - fin_drag) / (1 - model.thrust_deduction)
    speed = ca.sqrt(nu[0] ** 2 + nu[1] ** 2 + nu[2] ** 2)
    rpm, propeller_saturated = _saturated(
        60 * propeller_speed_for_thrust(thrust, speed, model), model.propeller_speed_max
    )
    return Allocation(
        commands=ca.vertcat(delta_r, delta_s, rpm),
        saturated=ca.vertcat(rudder_saturated, stern_saturated, propeller_saturated),
    )


def allocate_paper(force_x, moment_m, moment_n, nu, model=remus100.DEFAULT_PARAMETERS):
    """The paper's allocation formulas of Section VI, saturated (for comparison; see the module docstring).

    ``n = sign(X) sqrt(|X| / (rho D^4 KT(0)))``, ``delta_s = M / (1/2 rho U_v^2 A_s CL_s)``,
    ``delta_r = N / (1/2 rho U_h^2 A_r CL_r)``; guarded so that zero speed saturates.
    """
    k_r, k_s = remus100.fin_gains(nu, model)
    delta_max = model.fin_angle_max
    delta_r, rudder_saturated = _inverse_gain(moment_n, k_r, delta_max)
    delta_s, stern_saturated = _inverse_gain(moment_m, k_s, delta_max)
    a = model.rho * model.propeller_diameter**4 * model.thrust_coefficient_0
    rpm, propeller_saturated = _saturated(
        60 * ca.sign(force_x) * ca.sqrt(ca.fabs(force_x) / a), model.propeller_speed_max
    )
    return Allocation(
        commands=ca.vertcat(delta_r, delta_s, rpm),
        saturated=ca.vertcat(rudder_saturated, stern_saturated, propeller_saturated),
    )


ALLOCATIONS = {"exact": allocate, "paper": allocate_paper}
