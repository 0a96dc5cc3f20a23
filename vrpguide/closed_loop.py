"""The closed loop: one sampling period of autopilot and Remus 100, and the Lyapunov function along it.

State ``x = [vehicle (12), x_ctrl (5), applied actuators (3)]``:

* vehicle ``[u v w p q r x y z phi theta psi]`` (BODY velocities, NED pose, ZYX Euler angles);
* ``x_ctrl = [varpi, z_int (3), segment]`` of :mod:`vrpguide.autopilot`;
* the actuator values applied during the previous period ``[delta_r, delta_s, n]``
  (the state of the optional rate limiter).

Per-step input ``u = [position noise (3), attitude noise (3), current (3)]``:
the measurement errors added to ``[x, y, z]`` (m) and ``[phi, theta, psi]``
(rad), and ``[V_c, beta_c, w_c]`` (m/s, rad, m/s) held over the period.

One period: the autopilot samples the noisy measurement at its start; its
command passes the optional rate limiter; the plant is integrated by one
classical RK4 step of length ``h`` under zero-order hold of the actuators and
the current.  Logged with each step, from the *true* state at its start: VRP
and particle positions, the track errors, ``V`` and its derivatives (formula
of eq. 26/28, along ``nu = nu_c``, along the actual motion).

Status: 0 running, 1 path complete, 2 diverged (``|eps| > divergence_limit``).
"""

import casadi as ca

from vrpguide import autopilot, guidance, kinematics, lyapunov, parameters, path, remus100

VEHICLE_SIZE = 12
STATE_SIZE = VEHICLE_SIZE + len(autopilot.CONTROLLER_STATE) + 3
INPUT_SIZE = 9
STATUS_RUNNING, STATUS_COMPLETE, STATUS_DIVERGED = 0, 1, 2
LYAPUNOV_OUTPUTS = ("V", "V_dot_formula", "V_dot_kinematic", "V_dot_closed_loop")
LOG = (
    ("status", 1),
    ("speed", 1),  # U = |nu1| (m/s)
    ("vrp_position", 3),  # true VRP (NED, m)
    ("particle_position", 3),
    ("errors", 3),  # true eps (m)
    ("lyapunov", 4),  # LYAPUNOV_OUTPUTS
    ("commanded", 3),  # autopilot output [delta_r, delta_s, n]
    ("applied", 3),  # after the rate limiter
    ("autopilot", sum(size for _, size in autopilot.LOG)),
)


def log_slices(entries=LOG):
    """``{name: slice}`` into a log row."""
    result, start = {}, 0
    for name, size in entries:
        result[name] = slice(start, start + size)
        start += size
    return result


def rk4_step(f, x, h):
    """One classical Runge-Kutta step of ``x_dot = f(x)`` (order 4)."""
    k1 = f(x)
    k2 = f(x + h / 2 * k1)
    k3 = f(x + h / 2 * k2)
    k4 = f(x + h * k3)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def lyapunov_function_of_state(layout=parameters.ParameterLayout(), handy_method="exact", name="vrpguide_lyapunov"):
    """``casadi.Function`` ``name(x, p) -> (V, V_dot_formula, V_dot_kinematic, V_dot_closed_loop)``.

    ``x = [vehicle (12), x_ctrl (5)]`` (true state).  ``V`` of eq. (20);
    ``V_dot_formula`` of eq. (26) with ``u_d`` of eq. (28); the two others
    differentiate ``V`` exactly along ``eta_dot = J(eta) nu_c`` (the paper's
    kinematic closed loop) and along ``eta_dot = J(eta) nu`` (the actual motion),
    both with ``varpi_dot`` of eq. (29) and ``z_int_dot = eps``.
    """
    attitude = remus100.EULER
    x = ca.SX.sym("x", VEHICLE_SIZE + len(autopilot.CONTROLLER_STATE))
    p = layout.symbol()
    values = layout.split(p)
    nu, pose = x[0:6], x[6:12]
    varpi, integral, segment = x[12], x[13:16], x[16]
    start, end, _ = autopilot.segment_geometry(segment, values, layout)
    law = guidance.guidance_law(
        pose,
        varpi,
        integral,
        path.segment_position(start, end),
        values["vrp"],
        values["k_p"],
        values["k_i"],
        values["particle_speed"],
        values["tracking_gain"],
        attitude,
        handy_method,
    )
    value = lyapunov.lyapunov_function(law.errors, integral, values["k_i"])
    variables = ca.vertcat(pose, varpi, integral)

    def along(velocity):
        rates = ca.vertcat(remus100.pose_rate(pose, velocity, attitude), law.varpi_rate, law.errors)
        return lyapunov.lyapunov_rate_along(value, variables, rates)

    formula = lyapunov.lyapunov_rate_formula(law.errors, values["k_p"], law.desired_speed, values["particle_speed"])
    return ca.Function(
        name,
        [x, p],
        [value, formula, along(law.velocity), along(nu)],
        ["x", "p"],
        list(LYAPUNOV_OUTPUTS),
        {"cse": True},
    )


def step_function(
    layout=parameters.ParameterLayout(),
    handy_method="exact",
    allocation="exact",
    model=remus100.DEFAULT_PARAMETERS,
    name="vrpguide_closed_loop_step",
):
    """``casadi.Function`` ``name(x, u, p) -> (x_next, log)``: one period of the closed loop."""
    pilot = autopilot.autopilot_function(layout, handy_method, allocation, model)
    plant = remus100.xdot_function(remus100.EULER, model)
    lyap = lyapunov_function_of_state(layout, handy_method)
    x = ca.SX.sym("x", STATE_SIZE)
    u = ca.SX.sym("u", INPUT_SIZE)
    p = layout.symbol()
    values = layout.split(p)
    vehicle = x[0:VEHICLE_SIZE]
    controller = x[VEHICLE_SIZE : VEHICLE_SIZE + len(autopilot.CONTROLLER_STATE)]
    previous = x[VEHICLE_SIZE + len(autopilot.CONTROLLER_STATE) :]
    noise = ca.vertcat(ca.SX.zeros(6), u[0:6])
    current = u[6:9]
    step = values["step"]

    commanded, controller_next, complete, pilot_log = pilot(controller, vehicle + noise, p)
    rate = values["rate_limits"] * step
    applied = ca.fmin(ca.fmax(commanded, previous - rate), previous + rate)
    vehicle_next = rk4_step(lambda s: plant(s, applied, current)[0], vehicle, step)

    # True quantities at the start of the period, for the log.
    segment, varpi = controller[4], controller[0]
    start, end, _ = autopilot.segment_geometry(segment, values, layout)
    particle = path.segment_position(start, end)(varpi)
    rotation = remus100.rotation_of(vehicle[6:12], remus100.EULER)
    vrp = kinematics.vrp_position(vehicle[6:9], rotation, values["vrp"])
    chi_p, nu_p = path_angles_of_segment(start, end)
    errors = path.track_errors(vrp, particle, path.path_frame(chi_p, nu_p))
    diverged = ca.sqrt(ca.dot(errors, errors)) > values["divergence_limit"]
    status = ca.if_else(diverged, STATUS_DIVERGED, complete)
    speed = ca.sqrt(ca.dot(vehicle[0:3], vehicle[0:3]))
    lyapunov_values = ca.vertcat(*lyap(ca.vertcat(vehicle, controller), p))
    log = ca.vertcat(status, speed, vrp, particle, errors, lyapunov_values, commanded, applied, pilot_log)
    return ca.Function(
        name,
        [x, u, p],
        [ca.vertcat(vehicle_next, controller_next, applied), log],
        ["x", "u", "p"],
        ["x_next", "log"],
        {"cse": True},
    )


def path_angles_of_segment(start, end):
    """``(chi_p, nu_p)`` of the straight segment ``start -> end`` (eq. 8)."""
    return path.path_angles(end - start)
