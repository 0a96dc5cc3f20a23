"""The Lyapunov function candidate and its derivatives (paper Section V, eqs. 20-28).

``V = 1/2 eps^T eps + 1/2 z_int^T K_i z_int`` (eq. 20).  Along the kinematic
closed loop (``nu = nu_c``, so ``p_dot = lambda_1`` by eq. 19) the paper
derives ``V_dot = -eps^T K_p eps + (u_d - u_p) x_e`` (eq. 26), which with the
path-tracking law ``u_d = u_p - k_x x_e`` (eq. 28) is ``-eps^T K_p eps -
k_x x_e^2``.  Eq. (23) uses ``z_int^T K_i eps = eps^T K_i z_int``, which needs a
symmetric ``K_i``.  With ``K_i > 0`` this ``V_dot`` is only negative
semi-definite in ``[eps; z_int]``: the paper shows global convergence
(Barbalat), not the global exponential stability its abstract claims.

Besides the formula, :func:`lyapunov_rate_along` differentiates ``V`` exactly
along any motion (forward-mode AD), so that ``vrpguide verify`` and the
simulator can compare the formula with ``V_dot`` along ``nu = nu_c`` and along
the actual closed loop (there with the integral's actual rate,
:func:`integral_rate_correction`).
"""

import casadi as ca

from vrpguide import kinematics
from vrpguide.guidance import curves, vrp

OUTPUTS = ("V", "V_dot_formula", "V_dot_kinematic", "V_dot_closed_loop")


def lyapunov_function(errors, integral, k_i):
    """``V = 1/2 eps^T eps + 1/2 z_int^T K_i z_int`` (eq. 20), m^2."""
    return 0.5 * ca.dot(errors, errors) + 0.5 * ca.dot(integral, vrp.gain_matrix(k_i) @ integral)


def lyapunov_rate_formula(errors, k_p, desired_speed, particle_speed):
    """``V_dot = -eps^T K_p eps + (u_d - u_p) x_e`` (eq. 26), m^2/s.

    With ``u_d = u_p - k_x x_e`` (eq. 28) this is ``-eps^T K_p eps - k_x x_e^2``.
    """
    return -ca.dot(errors, vrp.gain_matrix(k_p) @ errors) + (desired_speed - particle_speed) * errors[0]


def lyapunov_rate_along(value, variables, rates):
    """``d/dt V`` along ``variables_dot = rates`` (forward-mode AD; ``variables`` symbolic primitives)."""
    return ca.jtimes(value, variables, rates)


def integral_rate_correction(integral, k_i, errors, integral_next, step):
    """``dV/dz_int (z_int_dot - eps)``: the change of ``V_dot`` when ``z_int`` moves as the controller moves it.

    :func:`state_function` differentiates along ``z_int_dot = eps`` (the true
    errors, eq. 15b); the discrete controller integrates the measured errors,
    holds an axis while its actuator saturates and bounds it, so over a period
    ``z_int_dot = (z_int_next - z_int) / h``.  ``dV/dz_int = (K_i + K_i^T) z_int / 2``.
    """
    gain = vrp.gain_matrix(k_i)
    gradient = 0.5 * (gain + gain.T) @ integral
    return ca.dot(gradient, (integral_next - integral) / step - errors)


def state_function(
    vehicle,
    parameters,
    handy_method="exact",
    name="vrpguide_lyapunov",
    sideslip_compensation=False,
    attitude=kinematics.EULER,
    structure=curves.STRAIGHT_LEGS,
):
    """``casadi.Function`` ``name(x, p, leg) -> (V, V_dot_formula, V_dot_kinematic, V_dot_closed_loop)``.

    The inputs of :func:`vrpguide.guidance.vrp.guidance_function`.  ``V`` of
    eq. (20); ``V_dot_formula`` of eq. (26) with ``u_d`` of eq. (28); the other
    two differentiate ``V`` exactly along ``eta_dot = J(eta) nu_c`` (the
    paper's kinematic closed loop) and along ``eta_dot = J(eta) nu`` (the
    actual motion), both with ``varpi_dot`` of eq. (29) and ``z_int_dot = eps``;
    ``nu_c`` with or without ``sideslip_compensation``, for the ``attitude``
    and the path ``structure`` (:func:`vrpguide.guidance.vrp.guidance_function`).
    """
    law = vrp.guidance_function(
        vehicle, parameters, handy_method, sideslip_compensation=sideslip_compensation, attitude=attitude,
        structure=structure,
    )  # fmt: skip
    inputs = vrp.guidance_input_layout(vehicle, attitude)
    x = inputs.symbol("x")
    p = parameters.symbol("p")
    leg = vrp.leg_layout(structure).symbol("leg")
    values = parameters.split(p)
    state = inputs.split(x)
    nu, pose, integral = state["nu"], state["eta"], state["z_int"]
    g = law(x=x, p=p, leg=leg)
    value = lyapunov_function(g["errors"], integral, values["k_i"])
    variables = ca.vertcat(pose, state["varpi"], integral)

    def along(velocity):
        rates = ca.vertcat(kinematics.pose_rate(pose, velocity, attitude), g["varpi_rate"], g["errors"])
        return lyapunov_rate_along(value, variables, rates)

    formula = lyapunov_rate_formula(g["errors"], values["k_p"], g["desired_speed"], values["particle_speed"])
    outputs = [value, formula, along(g["velocity"]), along(nu)]
    return ca.Function(name, [x, p, leg], outputs, ["x", "p", "leg"], list(OUTPUTS), {"cse": True})
