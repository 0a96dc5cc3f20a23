"""Numeric sample points for the randomized checks, built from the layouts by field name.

Every vector handed to a registry Function is packed here, by field name, from
the layouts that define it (:func:`vrpguide.loop.settings.parameter_layout`,
:func:`vrpguide.loop.los_settings.parameter_layout`,
:func:`vrpguide.guidance.vrp.guidance_input_layout`, the vehicle's
``state_layout`` and ``plant_layout``, :func:`vrpguide.guidance.vrp.controller_layout`,
:func:`vrpguide.loop.los_step.controller_layout`,
:func:`vrpguide.loop.closed_loop.state_layout` and its input layout, and the
leg of :data:`vrpguide.guidance.path.LEG_LAYOUT`, built by the mission manager
:meth:`vrpguide.guidance.mission.WaypointPath.leg`), and the inputs of each
registry Function are named here (:func:`guidance_inputs`,
:func:`autopilot_inputs`, :func:`model_inputs`, :func:`step_inputs`), so that
a change of a layout or of a Function's inputs is a change of one function
here.

A point lies on the active leg of a random mission (NED), with the VRP placed
relative to the particle in the path frame, so that the track errors have a
chosen size.  A share of the points pitches within ``1e-6 .. 1e-3`` rad of
the Euler singularity ``theta = +-pi/2`` (:func:`near_singular_pitch`).
"""

import dataclasses
import functools
import math

import casadi as ca
import numpy as np

from vrpguide.guidance import mission, path, vrp
from vrpguide.loop import closed_loop, los_settings, los_step, settings

SINGULAR_SHARE = 0.25  # share of the points drawn near theta = +-pi/2 where a check asks for them
SINGULAR_DISTANCE = (1e-6, 1e-3)  # rad: a near-singular pitch lies this close to +-pi/2


# --- reference formulas in numpy (independent of the product's CasADi code) --------------------------------------
def rotation_x(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rotation_y(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rotation_z(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation_zyx(phi, theta, psi):
    """``Rz(psi) Ry(theta) Rx(phi)``, BODY to NED."""
    return rotation_z(psi) @ rotation_y(theta) @ rotation_x(phi)


def path_rotation(chi, nu):
    """``R_p = Rz(chi_p) Ry(nu_p)`` (eqs. 9-10), path frame to NED."""
    return rotation_z(chi) @ rotation_y(nu)


def vrp_transform(vrp_offset):
    """``T_E`` of eq. (4) with the paper's ``S_E`` of eq. (5)."""
    ex, ey, ez = vrp_offset
    s_e = np.array([[0.0, ez, -ey], [-ez, 0.0, ex], [ey, -ex, 0.0]])
    return np.block([[np.eye(3), s_e], [np.zeros((3, 3)), np.eye(3)]])


# --- attitudes ---------------------------------------------------------------------------------------------------
def near_singular_pitch(rng, distance=SINGULAR_DISTANCE):
    """A pitch angle within ``distance`` (rad, ``(closest, farthest)``) of ``+pi/2`` or ``-pi/2``, log-uniform."""
    low, high = (math.log10(d) for d in distance)
    distance = 10.0 ** rng.uniform(low, high)
    return float(rng.choice([-1.0, 1.0]) * (math.pi / 2 - distance))


# --- parameters ----------------------------------------------------------------------------------------------------
def random_waypoints(rng, count=4):
    """``count`` NED waypoints: legs of 60-150 m turning up to 80 deg, climbing or diving up to 25 deg."""
    points = [np.zeros(3)]
    azimuth = rng.uniform(-math.pi, math.pi)
    for _ in range(count - 1):
        azimuth += rng.uniform(-1.4, 1.4)
        elevation = rng.uniform(-0.45, 0.45)
        length = rng.uniform(60.0, 150.0)
        step = length * np.array(
            [math.cos(elevation) * math.cos(azimuth), math.cos(elevation) * math.sin(azimuth), -math.sin(elevation)]
        )
        points.append(points[-1] + step)
    return np.array(points)


def random_tunables(rng, vehicle, k_i_positive=True):
    """Random values of the tunable fields of ``p`` (everything but the path), by field name."""
    return {
        "vrp": [rng.uniform(0.5, 6.0), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)],
        "inner_gains": rng.uniform(0.5, 2.0, 6),
        "k_p": rng.uniform(0.05, 1.0, 3),
        "k_i": rng.uniform(0.001, 0.05, 3) if k_i_positive else np.zeros(3),
        "particle_speed": rng.uniform(0.5, 2.5),
        "tracking_gain": rng.uniform(0.0, 0.5),
        "integral_limit": np.full(3, math.inf),
        "step": rng.uniform(0.02, 0.1),
        "rate_limits": np.full(vehicle.input_size, math.inf),
        "divergence_limit": 1e6,
    }


@functools.cache
def vehicle_scenarios(vehicle_name):
    """The built-in scenarios on waypoint legs flown by the vehicle ``vehicle_name`` (their tuned settings are
    sample centres; the registry's functions are those of waypoint legs)."""
    from vrpguide.simulation import scenario

    cases = [scenario.builtin(name) for name in scenario.builtin_names()]
    return tuple(case for case in cases if case.vehicle.name == vehicle_name and case.is_committed_structure)


def scenario_tunables(rng, vehicle, spread=0.3):
    """Tunables around one of the vehicle's built-in scenarios: VRP, gains and speed within ``+-spread`` (relative).

    The inner loop of a heavy vehicle saturates its actuators at most random
    gains; near the tuned values it does not.
    """
    choices = vehicle_scenarios(vehicle.name)
    if not choices:
        return random_tunables(rng, vehicle)
    chosen = choices[int(rng.integers(0, len(choices)))].settings

    def near(values):
        values = np.asarray(values, dtype=float)
        return values * rng.uniform(1 - spread, 1 + spread, values.shape)

    tunables = random_tunables(rng, vehicle)
    vrp_offset = near(chosen.vrp)
    vrp_offset[1:] = rng.uniform(-0.1, 0.1, 2) * vrp_offset[0]
    tunables.update(
        vrp=vrp_offset,
        inner_gains=near(chosen.inner_gains),
        k_p=near(chosen.k_p),
        k_i=near(chosen.k_i) + rng.uniform(0.0, 0.1) * near(chosen.k_p) ** 2 / 4,
        particle_speed=float(near(chosen.particle_speed)),
        tracking_gain=float(rng.uniform(0.0, 0.2)),
        step=chosen.step,
    )
    return tunables


def parameter_vector(vehicle, tunables, acceptance_radius):
    """``p`` of the registry's layout for ``vehicle``: the ``tunables`` fields and the acceptance radius (m)."""
    return settings.parameter_layout(vehicle).pack({**tunables, "acceptance_radius": acceptance_radius})


def random_route(rng, finish="stop", count=4):
    """A :class:`~vrpguide.guidance.mission.WaypointPath` of :func:`random_waypoints`, ``R`` in 2 .. 10 m."""
    return mission.WaypointPath(random_waypoints(rng, count), rng.uniform(2.0, 10.0), finish)


def with_fields(vehicle, p, **fields):
    """A copy of ``p`` with some fields replaced, by name."""
    layout = settings.parameter_layout(vehicle)
    p = np.array(p, dtype=float)
    for name, value in fields.items():
        p[layout.slice(name)] = value
    return p


def fields_of(vehicle, p):
    """``{field name: values}`` of ``p``."""
    return settings.parameter_layout(vehicle).split(np.asarray(p, dtype=float))


# --- states ------------------------------------------------------------------------------------------------------
@functools.cache
def _domain_function(vehicle):
    x = ca.SX.sym("x", vehicle.state_layout.size)
    ui = ca.SX.sym("ui", vehicle.input_size)
    current = ca.SX.sym("current", 3)
    return ca.Function("domain", [x, ui, current], [vehicle.domain_valid(x, ui, current)])


def in_domain(vehicle, state):
    """Whether the model's equations are defined at ``state`` (zero inputs and current)."""
    value = _domain_function(vehicle)(state, np.zeros(vehicle.input_size), np.zeros(3))
    return float(value) == 1.0


def actuator_values(rng, vehicle, span):
    """Every input drawn uniformly in ``span`` times its limits; a propeller turning ahead (domain of the models)."""
    values = []
    for k, field in enumerate(vehicle.input_layout.fields):
        if k == vehicle.propeller_index:
            values.append(rng.uniform(0.2, 1.0) * span * field.high[0])
        else:
            values.append(rng.uniform(span * field.low[0], span * field.high[0]))
    return np.array(values)


def vehicle_state(vehicle, nu, pose, actuators=None):
    """The vehicle state packed by field name (``nu``, ``eta`` and, if the model has them, ``actuators``)."""
    values = {"nu": nu, "eta": pose}
    if vehicle.actuator_states:
        values["actuators"] = np.zeros(vehicle.input_size) if actuators is None else actuators
    return vehicle.state_layout.pack(values)


def controller_state(varpi, integral):
    """``[varpi, z_int]`` packed by field name."""
    return vrp.controller_layout().pack({"varpi": varpi, "z_int": integral})


def guidance_input(vehicle, state, controller):
    """The input ``x`` of the guidance and Lyapunov Functions: the vehicle's fields, then the controller's."""
    values = {**vehicle.state_layout.split(np.asarray(state)), **vrp.controller_layout().split(np.asarray(controller))}
    return vrp.guidance_input_layout(vehicle).pack(values)


def closed_loop_state(vehicle, state, controller, applied, law="vrp"):
    """The closed-loop state of ``law`` packed by field name."""
    layout = closed_loop.state_layout(vehicle, law)
    return layout.pack({"vehicle": state, "controller": controller, "applied": applied})


def step_input(position_noise, attitude_noise, current):
    """The per-step input of the closed-loop step, by field name."""
    return closed_loop.INPUT_LAYOUT.pack(
        {"position_noise": position_noise, "attitude_noise": attitude_noise, "current": current}
    )


def velocity(rng, surge=(0.8, 2.2), transverse=0.3, rates=0.2):
    """A BODY velocity ``[u, v, w, p, q, r]``: surge in ``surge`` (m/s), the rest uniform in the spans."""
    return np.concatenate(
        [[rng.uniform(*surge)], rng.uniform(-transverse, transverse, 2), rng.uniform(-rates, rates, 3)]
    )


def leg_geometry(leg):
    """``(start, end, unit tangent, length, chi_p, nu_p)`` of the leg vector ``leg`` (NED, numpy)."""
    fields = path.LEG_LAYOUT.split(np.asarray(leg, dtype=float))
    start, end = fields["start"], fields["end"]
    direction = end - start
    length = float(np.linalg.norm(direction))
    chi = math.atan2(direction[1], direction[0])
    nu = math.atan2(-direction[2], math.hypot(direction[0], direction[1]))
    return start, end, direction / length, length, chi, nu


def pose_for_vrp(vrp_position, vrp_offset, angles):
    """The body pose ``[x, y, z, phi, theta, psi]`` whose VRP ``E`` lies at ``vrp_position`` (NED)."""
    rotation = rotation_zyx(*angles)
    return np.concatenate([np.asarray(vrp_position) - rotation @ np.asarray(vrp_offset), angles])


def operating_point(
    rng,
    vehicle,
    errors_scale=(2.0, 2.0, 1.0),
    integral_scale=2.0,
    singular_share=0.0,
    singular_distance=SINGULAR_DISTANCE,
    surge=(0.8, 2.2),
    attitude_span=(0.3, 0.5),
    k_i_positive=True,
    leg=None,
    varpi=None,
    vrp_position=None,
    tunables=None,
    transverse=0.3,
    rates=0.2,
    finish="stop",
):
    """A random point of the guidance law on the active leg of a random mission.

    The mission (:func:`random_route`, ``finish`` "stop" or "continue") has 4
    waypoints; the active leg is leg ``leg`` (default: one of its legs between
    waypoints, drawn), as the mission manager builds it.  The VRP sits at
    ``errors_scale`` (std, path frame, m) from the particle, the particle
    anywhere on the leg (or at ``varpi``), ``z_int`` with std
    ``integral_scale``.  ``vrp_position(leg, radius)`` (the leg vector and
    ``R``) and ``varpi(vrp_position, start, tangent)`` may be callables that
    place them.  The heading follows the path within ``attitude_span[1]``
    rad, roll within ``attitude_span[0]``, the pitch the path's elevation
    within ``attitude_span[1]`` or, with probability ``singular_share``,
    within ``singular_distance`` of ``+-pi/2``.  Returns a dict of named
    arrays: ``y`` (vehicle state), ``controller``, ``x`` (guidance input),
    ``p``, ``leg``; and ``_route``, ``_leg`` (the mission and the leg's index:
    metadata, not inputs).
    """
    route = random_route(rng, finish)
    radius = route.acceptance_radius
    tunables = tunables(rng, vehicle) if callable(tunables) else tunables or random_tunables(rng, vehicle, k_i_positive)
    k = int(rng.integers(0, route.count - 1)) if leg is None else leg
    leg_vector = route.leg(k)
    start, _, tangent, length, chi, nu_p = leg_geometry(leg_vector)
    if callable(vrp_position):
        vrp_position = vrp_position(leg_vector, radius)
    if callable(varpi):
        varpi = varpi(vrp_position, start, tangent)
    if varpi is None:
        varpi = rng.uniform(-5.0, min(length, 200.0) + 5.0)
    if vrp_position is None:
        offset = rng.normal(size=3) * np.asarray(errors_scale)
        vrp_position = start + varpi * tangent + path_rotation(chi, nu_p) @ offset
    angles = np.array(
        [
            rng.uniform(-attitude_span[0], attitude_span[0]),
            near_singular_pitch(rng, singular_distance)
            if rng.random() < singular_share
            else nu_p + rng.uniform(-attitude_span[1], attitude_span[1]),
            chi + rng.uniform(-attitude_span[1], attitude_span[1]),
        ]
    )
    pose = pose_for_vrp(vrp_position, tunables["vrp"], angles)
    actuators = actuator_values(rng, vehicle, 0.5) if vehicle.actuator_states else None
    if surge is None:  # about the particle's speed
        speed = float(np.ravel(tunables["particle_speed"])[0])
        surge = (0.95 * speed, 1.05 * speed)
    state = vehicle_state(vehicle, velocity(rng, surge, transverse, rates), pose, actuators)
    controller = controller_state(varpi, rng.normal(size=3) * integral_scale)
    return {
        "y": state,
        "controller": controller,
        "x": guidance_input(vehicle, state, controller),
        "p": parameter_vector(vehicle, tunables, radius),
        "leg": leg_vector,
        "_route": route,
        "_leg": k,
    }


def with_leg(vehicle, point, leg, controller=None):
    """``point`` with another active leg (and optionally controller state): what the mission manager feeds next."""
    controller = point["controller"] if controller is None else np.asarray(controller, dtype=float)
    x = guidance_input(vehicle, point["y"], controller)
    return {**point, "leg": np.asarray(leg, dtype=float), "controller": controller, "x": x}


# --- the baseline laws (ALOS3D, ILOS): controller state and parameters -------------------------------------------
def los_controller_state(rng, vehicle, law, attitude=(0.0, 0.0, 0.0)):
    """A controller state of ``law``'s autopilot near the attitude ``(phi, theta, psi)``, packed by field name."""
    memory = rng.uniform(-0.3, 0.3, 2) if law == "alos3d" else rng.uniform(-30.0, 30.0, 2)
    heading = [attitude[2] + rng.uniform(-0.3, 0.3), rng.uniform(-0.05, 0.05), rng.uniform(-1.0, 1.0)]
    pitch = [attitude[1] + rng.uniform(-0.2, 0.2), rng.uniform(-0.05, 0.05), rng.uniform(-0.5, 0.5)]
    field = vehicle.input_layout.fields[vehicle.propeller_index]
    return los_step.controller_layout(vehicle, law).pack(
        {
            los_step.memory_field(law).name: memory,
            "heading": heading,
            "pitch": pitch,
            "propeller": rng.uniform(0.3, 0.9) * field.high[0],
        }
    )


def _varied(rng, record, spread):
    """``record`` (a :class:`~vrpguide.tunable.Tunable`) with each finite value scaled within ``+-spread``, in range.

    A flag is drawn 0 or 1; a value that leaves its declared range keeps its default.
    """
    changes = {}
    for field in dataclasses.fields(record):
        value = float(getattr(record, field.name))
        if field.metadata.get("flag"):
            changes[field.name] = float(rng.integers(0, 2))
        elif math.isfinite(value) and value != 0.0:
            candidate = value * rng.uniform(1 - spread, 1 + spread)
            try:
                record.replace(**{field.name: candidate})
            except ValueError:
                continue
            changes[field.name] = candidate
    return record.replace(**changes)


def los_parameter_vector(rng, vehicle, law, acceptance_radius, tunables=None, spread=0.3):
    """``p`` of the LOS law ``law``: the design's defaults (law, autopilots, propeller) varied within ``+-spread``.

    The shared entries (VRP, step, rate limits, divergence limit) come from
    ``tunables`` (:func:`random_tunables` when None), packed by field name.
    """
    tunables = tunables or random_tunables(rng, vehicle)
    values = {
        "vrp": tunables["vrp"],
        "acceptance_radius": acceptance_radius,
        "step": tunables["step"],
        "rate_limits": tunables["rate_limits"],
        "divergence_limit": tunables["divergence_limit"],
    }
    speed = float(np.ravel(tunables["particle_speed"])[0])
    for group, record in los_settings.LosSettings().records(vehicle, law, speed).items():
        values.update(_varied(rng, record, spread).values(los_settings.PREFIXES.get(group, "")))
    return los_settings.parameter_layout(vehicle, law).pack(values)


# --- the inputs of the registry's Functions, by input name -------------------------------------------------------
def guidance_inputs(point, x=None, p=None, leg=None):
    """The inputs of the guidance and Lyapunov Functions at ``point`` (``x``, ``p``, ``leg`` replaceable), by name."""
    return {
        "x": point["x"] if x is None else x,
        "p": point["p"] if p is None else p,
        "leg": point["leg"] if leg is None else leg,
    }


def autopilot_inputs(point, controller=None, p=None, leg=None):
    """The inputs of the autopilot Function at ``point`` (its ``x`` is the controller state), by name."""
    return {
        "x": point["controller"] if controller is None else controller,
        "y": point["y"],
        "p": point["p"] if p is None else p,
        "leg": point["leg"] if leg is None else leg,
    }


def model_inputs(state, ui, current=(0.0, 0.0, 0.0)):
    """The inputs of the model Function ``xdot``, by name."""
    return {"x": state, "ui": ui, "current": np.asarray(current, dtype=float)}


def step_inputs(vehicle, point, applied, step_input_vector, plant=None, law="vrp"):
    """The inputs of the closed-loop step of ``law`` at ``point``, by name; ``plant`` nominal by default.

    For an LOS law ``point["controller"]`` and ``point["p"]`` are that law's.
    """
    return {
        "x": closed_loop_state(vehicle, point["y"], point["controller"], applied, law),
        "u": step_input_vector,
        "p": point["p"],
        "leg": point["leg"],
        "plant": vehicle.plant_vector() if plant is None else np.asarray(plant, dtype=float),
    }
