"""The on-board part: one sampling period of the VRP autopilot (guidance, inner loop, allocation, path state).

Discrete-time controller ``(x_ctrl, y, p) -> (ui, x_ctrl_next, status, log)``:

* ``x_ctrl = [varpi, z_int (3), segment]`` (m, m s, -): the particle's
  arclength on the active segment, the integral state, the active segment
  ``k`` (from waypoint ``k`` to ``k + 1``, an integer held as a float).
* ``y`` the measured vehicle state ``[nu; eta]`` (12, Euler angles).
* ``p`` the parameter vector of :mod:`vrpguide.parameters`.

Per period, from the measurement at its start: the guidance law (eqs. 11,
14-15, 27-29) on the active segment, ``nu_c_dot`` by forward-mode AD, the
inner loop (eq. 13) and the allocation; then the discrete state update:
``varpi += h varpi_dot``, ``z_int += h eps`` with anti-windup, the switch test
(eq. 30) and the switching rule of :mod:`vrpguide.path`.

Anti-windup (conditional integration plus a bound): an axis of ``z_int``
stops integrating while the actuator that mainly acts on it is saturated
(along-track: propeller; cross-track: rudder; vertical-track: stern plane),
and each axis is clamped to ``+-integral_limit`` (after a switch too).  ``nu_c_dot`` uses the
nominal ``z_int_dot = eps``; the saturation flags come from the allocation,
which depends on ``nu_c_dot``, so using them there would be an algebraic loop.

Status output: 0 running, 1 the VRP entered the sphere of acceptance of the
last waypoint (path complete), 3 invalid input: a non-finite measurement or
path state, or a segment index outside the path.  On invalid input the
commands are NaN and the path state is returned unchanged, so bad input never
turns into finite actuator commands.
"""

import casadi as ca

from vrpguide import control, guidance, parameters, path, remus100

CONTROLLER_STATE = ("varpi", "z_int_x", "z_int_y", "z_int_z", "segment")
LOG = (
    ("errors", 3),  # measured eps = [x_e, y_e, z_e] (m)
    ("velocity_command", 6),  # nu_c (BODY)
    ("velocity_command_rate", 6),  # nu_c_dot (BODY)
    ("force_command", 3),  # [X, M, N] of eq. 13 (N, N m, N m)
    ("saturated", 3),  # allocation flags [delta_r, delta_s, n]
    ("vrp_position", 3),  # measured VRP (NED, m)
    ("particle_position", 3),  # p_p (NED, m)
    ("path_angles", 2),  # [chi_p, nu_p] (rad)
    ("desired_speed", 1),  # u_d (m/s)
)
INTEGRAL_ACTUATOR = (2, 0, 1)  # x_e <-> propeller, y_e <-> rudder, z_e <-> stern plane (indices into ui)
STATUS_RUNNING, STATUS_COMPLETE, STATUS_INVALID = 0, 1, 3


def _all(conditions):
    result = conditions[0]
    for condition in conditions[1:]:
        result = ca.logic_and(result, condition)
    return result


def autopilot_function(
    layout=parameters.ParameterLayout(),
    handy_method="exact",
    allocation="exact",
    model=remus100.DEFAULT_PARAMETERS,
    name="vrpguide_autopilot",
):
    """``casadi.Function`` ``name(x, y, p) -> (ui, x_next, status, log)`` of one sampling period.

    ``handy_method``: see :func:`vrpguide.handy.handy_matrix`; ``allocation``:
    ``"exact"`` (:func:`vrpguide.control.allocate`) or ``"paper"``.
    """
    attitude = remus100.EULER
    law = guidance.guidance_function(layout, handy_method)
    x = ca.SX.sym("x", len(CONTROLLER_STATE))
    y = ca.SX.sym("y", 12)
    p = layout.symbol()
    values = layout.split(p)
    varpi, integral, segment = x[0], x[1:4], x[4]
    nu, pose = y[0:6], y[6:12]
    step = values["step"]
    g = law(x=ca.vertcat(y, x), p=p)

    force = control.feedback_linearizing_force(
        nu, g["velocity"], g["velocity_rate"], pose, values["inner_gains"], attitude, model
    )
    applied = [force[k] for k in control.APPLIED_DOFS]
    allocated = control.ALLOCATIONS[allocation](*applied, nu, model)

    # Discrete update of the path state (once per period).
    frozen = ca.vertcat(*[allocated.saturated[k] for k in INTEGRAL_ACTUATOR])
    integral_raw = integral + step * g["errors"] * (1 - frozen)
    varpi_next = varpi + step * g["varpi_rate"]
    count = values["waypoint_count"]
    active = path.waypoint_segment(segment, values["segments"], layout.max_waypoints)
    offset = g["vrp_position"] - active.end
    inside = ca.dot(offset, offset) <= values["acceptance_radius"] ** 2
    last = segment + 2 >= count
    switch = ca.logic_and(inside, ca.logic_not(last))
    next_rotation = path.frame_from_trig(*ca.vertsplit(active.next_trig))
    old_rotation = path.frame_from_trig(*ca.vertsplit(active.trig))
    # The NED velocity correction K_i z_int carries over a switch (see vrpguide.path).
    turn = next_rotation.T @ old_rotation
    k_i = values["k_i"]
    correction = turn @ (k_i * integral_raw)
    rotated = ca.if_else(k_i > 0, correction / ca.if_else(k_i > 0, k_i, 1.0), turn @ integral_raw)
    limit = values["integral_limit"]
    integral_next = ca.fmin(ca.fmax(ca.if_else(switch, rotated, integral_raw), -limit), limit)
    x_next = ca.vertcat(
        ca.if_else(switch, ca.dot(next_rotation[:, 0], offset), varpi_next), integral_next, segment + switch
    )

    # Bad input never becomes finite commands: a non-finite measurement or path state, or a segment
    # outside the path, gives STATUS_INVALID, NaN commands and an unchanged path state.
    finite = [ca.fabs(v) < ca.inf for v in ca.vertsplit(ca.vertcat(x, y))]
    in_range = [segment >= 0, segment + 2 <= count, ca.floor(segment) == segment]
    valid = _all(finite + in_range)
    commands = ca.if_else(valid, allocated.commands, ca.DM.nan(3))
    x_next = ca.if_else(valid, x_next, x)
    status = ca.if_else(valid, ca.if_else(ca.logic_and(inside, last), STATUS_COMPLETE, STATUS_RUNNING), STATUS_INVALID)
    log = ca.vertcat(
        g["errors"],
        g["velocity"],
        g["velocity_rate"],
        ca.vertcat(*applied),
        allocated.saturated,
        g["vrp_position"],
        g["particle_position"],
        g["path_angles"],
        g["desired_speed"],
    )
    return ca.Function(
        name,
        [x, y, p],
        [commands, x_next, status, log],
        ["x", "y", "p"],
        ["ui", "x_next", "status", "log"],
        {"cse": True},
    )
