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

from vrpguide import autopilot, guidance, lyapunov, parameters, remus100

VEHICLE_SIZE = 12
STATE_SIZE = VEHICLE_SIZE + len(autopilot.CONTROLLER_STATE) + 3
INPUT_SIZE = 9
STATUS_RUNNING, STATUS_COMPLETE, STATUS_DIVERGED = 0, 1, 2
LOG = (
    ("status", 1),
    ("speed", 1),  # U = |nu1| (m/s)
    ("vrp_position", 3),  # true VRP (NED, m)
    ("particle_position", 3),
    ("errors", 3),  # true eps (m)
    ("lyapunov", 4),  # lyapunov.OUTPUTS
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
    law = guidance.guidance_function(layout, handy_method)
    lyap = lyapunov.state_function(layout, handy_method)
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
    true_state = ca.vertcat(vehicle, controller)
    g = law(x=true_state, p=p)
    errors = g["errors"]
    diverged = ca.sqrt(ca.dot(errors, errors)) > values["divergence_limit"]
    status = ca.if_else(diverged, STATUS_DIVERGED, complete)
    speed = ca.sqrt(ca.dot(vehicle[0:3], vehicle[0:3]))
    lyapunov_values = ca.vertcat(*lyap(true_state, p))
    log = ca.vertcat(
        status, speed, g["vrp_position"], g["particle_position"], errors, lyapunov_values, commanded, applied, pilot_log
    )
    return ca.Function(
        name,
        [x, u, p],
        [ca.vertcat(vehicle_next, controller_next, applied), log],
        ["x", "u", "p"],
        ["x_next", "log"],
        {"cse": True},
    )
