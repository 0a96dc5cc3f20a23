"""The on-board part: one sampling period of the VRP autopilot (guidance, inner loop, allocation, path state).

Discrete-time controller ``(x_ctrl, y, p, leg) -> (ui, x_ctrl_next, status, reached, log)``:

* ``x_ctrl = [varpi, z_int (3)]`` (m, m s): the particle's arclength from the
  active leg's start and the integral state
  (:func:`vrpguide.guidance.vrp.controller_layout`).
* ``y`` the measured vehicle state (the vehicle's state layout, Euler angles).
* ``p`` the parameter vector of :func:`vrpguide.loop.settings.parameter_layout`.
* ``leg`` the active leg (:data:`vrpguide.guidance.path.LEG_LAYOUT`), fed by the
  mission manager (:mod:`vrpguide.guidance.mission`).

Per period, from the measurement at its start: the guidance law (eqs. 11,
14-15, 27-29) on the active leg, ``nu_c_dot`` by forward-mode AD, the inner
loop (eq. 13, exact on the actuated DOFs) and the allocation; then the
discrete state update: ``varpi += h varpi_dot``, ``z_int += h eps`` with
anti-windup, and the end-of-leg test of :mod:`vrpguide.guidance.mission`: the
VRP in the sphere of acceptance (eq. 30), or past the plane through the leg's
end normal to it (a missed sphere).  ``reached`` is 0 (no), 1 (sphere) or 2
(plane).  On a leg that is not the last, reaching its end is a switch: the
particle keeps its progress (``varpi -= L``) and ``z_int`` stays as it is, each
axis keeping its meaning; the mission manager then feeds the next leg.  On
the last leg it completes the mission.

With sideslip compensation (:mod:`vrpguide.guidance.sideslip`, beyond the
paper) the guidance law solves for the actuated velocities given the measured
unactuated ones, and the inner loop solves for the forces and the unactuated
accelerations together (:func:`vrpguide.loop.inner_loop.compensated_force`);
the logged ``nu_c_dot`` is then the whole derivative, ``D nu_dot_U`` included.

Anti-windup (conditional integration plus a bound): an axis of ``z_int``
stops integrating while the actuator that mainly acts on it is saturated
(the vehicle's ``axis_actuators``; for the Remus 100 along-track: propeller,
cross-track: rudder, vertical-track: stern plane), and each axis is clamped
to ``+-integral_limit``.  ``nu_c_dot`` uses the nominal ``z_int_dot = eps``; the
saturation flags come from the allocation, which depends on ``nu_c_dot``, so
using them there would be an algebraic loop.

Status output (:mod:`vrpguide.status`): running, complete (the last leg's end
reached), or invalid_input: a non-finite measurement, controller state or
leg, a non-finite or out-of-range parameter that the step uses (NaN anywhere;
infinity only where it means "no limit": the integral and rate limits; a
non-positive step, acceptance radius, particle speed, K_p entry or eps_x), or
a degenerate leg (zero length or vertical).  On invalid input the commands are
NaN, ``reached`` is 0 and the controller state is returned unchanged, so bad
input never turns into finite actuator commands.
"""

import functools

import casadi as ca

from vrpguide import kinematics
from vrpguide import status as statuses
from vrpguide.guidance import curves, mission, path, sideslip, vrp
from vrpguide.layouts import Field, Layout
from vrpguide.loop import inner_loop
from vrpguide.vehicles import saturation

UNLIMITED_FIELDS = ("integral_limit", "rate_limits")  # fields of p where +inf means "no limit"
POSITIVE_FIELDS = ("step", "acceptance_radius", "particle_speed", "k_p")  # fields of p that must be > 0


@functools.cache
def log_layout(vehicle):
    """The autopilot's log row."""
    inputs = vehicle.input_layout
    forces = tuple(("X", "Y", "Z", "K", "M", "N")[k] for k in vehicle.applied_dofs)
    return Layout(
        f"{vehicle.name} autopilot log",
        (
            Field("errors", 3, "m", "measured eps = [x_e, y_e, z_e] (path frame)", ("x_e", "y_e", "z_e")),
            Field("velocity_command", 6, ("m/s",) * 3 + ("rad/s",) * 3, "nu_c (BODY)"),
            Field("velocity_command_rate", 6, ("m/s^2",) * 3 + ("rad/s^2",) * 3, "nu_c_dot (BODY)"),
            Field("force_command", len(forces), "N or N m", "tau of the actuated DOFs (eq. 13)", forces),
            Field("saturated", inputs.size, "-", "allocation flags per input (1: saturated)", inputs.labels),
            Field("vrp_position", 3, "m", "measured VRP (NED)"),
            Field("particle_position", 3, "m", "p_p (NED)"),
            Field("path_angles", 2, "rad", "[chi_p, nu_p]", ("chi_p", "nu_p")),
            Field("desired_speed", 1, "m/s", "u_d"),
        ),
    )


def all_of(conditions):
    result = conditions[0]
    for condition in conditions[1:]:
        result = ca.logic_and(result, condition)
    return result


def parameters_valid(parameters, p):
    """1.0 when every entry of ``p`` the step uses is valid (see the module docstring), else 0.0 (SX)."""
    conditions = []
    for name, values in parameters.split(p).items():
        for value in ca.vertsplit(values):
            if name in UNLIMITED_FIELDS:
                conditions.append(value > 0)  # NaN fails every comparison; +inf passes
            else:
                conditions.append(ca.fabs(value) < ca.inf)
            if name in POSITIVE_FIELDS:
                conditions.append(value > 0)
    conditions.append(parameters.split(p)["vrp"][0] > 0)  # eps_x > 0: the Handy Matrix divides by it
    return all_of(conditions)


def leg_end_reached(leg, position, radius):
    """``(inside, passed)``: ``position`` in the sphere of acceptance of the leg's end (eq. 30), or past the
    plane through the end normal to the leg (NED, SX flags)."""
    offset = position - leg.end
    inside = ca.dot(offset, offset) <= radius**2
    passed = ca.dot(leg.frame.tangent, offset) >= 0
    return inside, passed


def curve_end_reached(piece, varpi_next):
    """``reached`` on a curved piece: :data:`vrpguide.guidance.curves.END_REACHED` when the particle's next
    arclength ``varpi_next`` (m) reaches the piece's length, else 0 (SX)."""
    return ca.if_else(varpi_next >= piece.length, curves.END_REACHED, mission.NO_SWITCH)


def autopilot_function(
    vehicle,
    parameters,
    handy_method="exact",
    name="vrpguide_autopilot",
    sideslip_compensation=False,
    attitude=kinematics.EULER,
    structure=curves.STRAIGHT_LEGS,
):
    """``casadi.Function`` ``name(x, y, p, leg) -> (ui, x_next, status, reached, log)`` of one sampling period.

    ``vehicle``: the :class:`~vrpguide.vehicles.Vehicle` (its allocation is
    used); ``parameters``: the layout of ``p``; ``handy_method``: see
    :func:`vrpguide.guidance.handy.handy_matrix`; ``sideslip_compensation``:
    the compensated law of :mod:`vrpguide.guidance.sideslip`; ``attitude``: the
    measurement ``y`` has Euler angles (the default) or a unit quaternion;
    ``structure``: ``leg`` is a straight leg (the default) or a curved piece of
    :mod:`vrpguide.guidance.curves`, which ends when the particle reaches its
    length (:func:`curve_end_reached`; ``p``'s acceptance radius is then unused).
    """
    law = vrp.guidance_function(
        vehicle, parameters, handy_method, sideslip_compensation=sideslip_compensation, attitude=attitude,
        structure=structure,
    )  # fmt: skip
    controller = vrp.controller_layout()
    measured = vehicle.layout(attitude)
    x = controller.symbol("x")
    y = measured.symbol("y")
    p = parameters.symbol("p")
    leg_vector = vrp.leg_layout(structure).symbol("leg")
    values = parameters.split(p)
    state = controller.split(x)
    varpi, integral = state["varpi"], state["z_int"]
    step = values["step"]
    curved = structure == curves.CURVES
    leg = curves.piece_of(leg_vector) if curved else path.leg_of(leg_vector)
    g = law(x=ca.vertcat(y, x), p=p, leg=leg_vector)

    velocity_rate = g["velocity_rate"]
    if sideslip_compensation:
        sensitivity = sideslip.unactuated_sensitivity(values["vrp"], vehicle.actuated_dofs)
        applied, unactuated_rate = inner_loop.compensated_force(
            vehicle, y, g["velocity"], velocity_rate, values["inner_gains"], sensitivity, attitude
        )
        whole = ca.SX(velocity_rate)  # the logged nu_c_dot: D nu_dot_U added to the actuated rows
        actuated, unactuated = list(vehicle.applied_dofs), sideslip.unactuated_dofs(vehicle.actuated_dofs)
        whole[actuated] = whole[actuated] + sensitivity @ unactuated_rate
        whole[unactuated] = unactuated_rate
        velocity_rate = whole
    else:
        applied = inner_loop.feedback_linearizing_force(
            vehicle, y, g["velocity"], velocity_rate, values["inner_gains"], attitude
        )
    allocated = vehicle.allocate(applied, y)

    # Discrete update of the path state (once per period).
    frozen = ca.vertcat(*[allocated.saturated[k] for k in vehicle.axis_actuators])
    limit = values["integral_limit"]
    integral_next = saturation.clip(integral + step * g["errors"] * (1 - frozen), -limit, limit)
    varpi_next = varpi + step * g["varpi_rate"]
    if curved:
        reached = curve_end_reached(leg, varpi_next)
        length = leg.length
    else:
        inside, passed = leg_end_reached(leg, g["vrp_position"], values["acceptance_radius"])
        reached = ca.if_else(inside, mission.SPHERE_SWITCH, ca.if_else(passed, mission.PLANE_SWITCH, mission.NO_SWITCH))
        length = leg.frame.length
    switch = ca.logic_and(reached > 0, leg.last == 0)
    x_next = ca.vertcat(ca.if_else(switch, varpi_next - length, varpi_next), integral_next)

    # Bad input never becomes finite commands: invalid input gives the status invalid_input, NaN commands,
    # no switch and an unchanged controller state.
    finite = [ca.fabs(v) < ca.inf for v in ca.vertsplit(ca.vertcat(x, y, leg_vector))]
    if curved:
        regular_leg = leg.regular()
    else:
        regular_leg = [leg.frame.length > 0, leg.frame.horizontal > 0, (leg.last == 0) + (leg.last == 1) > 0]
    valid = all_of(finite + regular_leg + [parameters_valid(parameters, p)])
    commands = ca.if_else(valid, allocated.commands, ca.DM.nan(vehicle.input_size))
    x_next = ca.if_else(valid, x_next, x)
    complete = ca.if_else(ca.logic_and(reached > 0, leg.last == 1), statuses.COMPLETE, statuses.RUNNING)
    status = ca.if_else(valid, complete, statuses.INVALID_INPUT)
    reached = ca.if_else(valid, reached, mission.NO_SWITCH)
    log = ca.vertcat(
        g["errors"],
        g["velocity"],
        velocity_rate,
        applied,
        allocated.saturated,
        g["vrp_position"],
        g["particle_position"],
        g["path_angles"],
        g["desired_speed"],
    )
    return ca.Function(
        name,
        [x, y, p, leg_vector],
        [commands, x_next, status, reached, log],
        ["x", "y", "p", "leg"],
        ["ui", "x_next", "status", "reached", "log"],
        {"cse": True},
    )
