"""The closed loop: one sampling period of autopilot and vehicle, and the Lyapunov function along it.

Generic over the guidance law (``law``: ``"vrp"``, the VRP autopilot of
:mod:`vrpguide.loop.autopilot`; ``"vrp_sideslip"``, the same with sideslip
compensation (:mod:`vrpguide.guidance.sideslip`); ``"alos3d"`` or ``"ilos"``,
the LOS autopilots of :mod:`vrpguide.loop.los_step`): the same model, current, noise, rate
limiter, integrator and leg switching, so that runs of different laws differ
only in their laws.

State ``x`` (:func:`state_layout`): the vehicle state (its own layout, Euler
angles), the law's controller state (VRP: ``[varpi, z_int (3)]``), and the
actuator values applied during the previous period (the state of the optional
rate limiter).

Per-step input ``u = [position noise (3), attitude noise (3), current (3)]``:
the measurement errors added to ``[x, y, z]`` (m) and ``[phi, theta, psi]``
(rad), and ``[V_c, beta_c, w_c]`` (m/s, rad, m/s) held over the period.

One period: the autopilot samples the noisy measurement at its start; its
command passes the optional rate limiter; the plant is integrated by one
classical RK4 step of length ``h`` under zero-order hold of the actuators and
the current.  Logged with each step, from the *true* state at its start: VRP
and particle positions, the track errors of the VRP and of the body origin
relative to the active leg, and for the VRP law ``V`` and its derivatives
(formula of eq. 26/28, along ``nu = nu_c``, along the actual motion: the true
``nu`` and the rate at which the controller actually moves ``z_int`` over the
period, measured errors, anti-windup and bound included).  The
LOS laws have no particle: their "particle" is the projection of the VRP on
the leg, so that the along-track error is zero and the cross- and
vertical-track errors of the VRP are its distances to the leg, as for the VRP
law (``p`` holds the VRP ``E`` for every law; the LOS laws only log it).

Status (:mod:`vrpguide.status`, with its precedence): the autopilot's
(running, complete, invalid_input), diverged when ``|eps| > divergence_limit``
(for the LOS laws: the body origin's distance to the leg),
and model_domain when the vehicle's equations are not defined at the state at
the start or at the end of the period (e.g. the propeller term of MSS's NPS
AUV; a state that leaves the domain within the period ends as NaN, which fails
the test too).

Beyond the paper's waypoint legs with Euler angles (``attitude``, ``structure``
of :func:`step_function`; the VRP laws only): with ``attitude =
"quaternion"`` the plant integrates the unit-quaternion kinematics ``q_dot =
T(q) omega`` and the quaternion is renormalized after every RK4 step (as MSS's
SIMremus100 normalizes its quaternion after every step; RK4 keeps ``|q| = 1``
only to its truncation error); the measurement noise stays defined on the
Euler angles (the paper's 0.01 rad on the orientations): the autopilot
measures the quaternion of the noisy Euler angles of the true attitude
(:func:`measured_quaternion`) and works on that quaternion (eq. 14 needs only
``R(q)``; ``nu_c_dot`` follows ``eta_dot = J(q) nu``), so that runs agree with
Euler runs away from the singularity and pass +-90 deg of pitch where Euler
angles cannot.  With ``structure = "curves"`` the active leg is a curved piece
(:mod:`vrpguide.guidance.curves`) and, with Euler angles, the step stops with
status model_domain once the pitch passes :data:`EULER_PITCH_LIMIT` (the
Euler-angle rates of eq. 2b grow as ``1 / cos theta``).
"""

import functools
import math

import casadi as ca

from vrpguide import kinematics
from vrpguide import status as statuses
from vrpguide.guidance import curves, lyapunov, path, vrp
from vrpguide.layouts import Field, Layout
from vrpguide.loop import autopilot, los_step
from vrpguide.vehicles import CURRENT_LAYOUT, saturation

LAWS = ("vrp", "vrp_sideslip", "alos3d", "ilos")
EULER_PITCH_LIMIT = math.radians(89.0)  # |theta| beyond which an Euler-angle step on curves reports model_domain
VRP_LAWS = ("vrp", "vrp_sideslip")  # the paper's law and its sideslip-compensated form: particle, z_int, V

INPUT_LAYOUT = Layout(
    "per-step input",
    (
        Field(
            "position_noise", 3, "m", "measurement error added to the NED position", ("noise_x", "noise_y", "noise_z")
        ),
        Field(
            "attitude_noise",
            3,
            "rad",
            "measurement error added to the Euler angles",
            ("noise_phi", "noise_theta", "noise_psi"),
        ),
        Field(
            "current",
            3,
            CURRENT_LAYOUT.units,
            "ocean current [V_c, beta_c, w_c] held over the period",
            CURRENT_LAYOUT.labels,
        ),
    ),
)


def check_law(law):
    """Raise unless ``law`` is one of :data:`LAWS`."""
    if law not in LAWS:
        raise ValueError(f"law must be one of {', '.join(LAWS)}, got {law!r}")


def is_vrp_law(law):
    """Whether ``law`` is a form of the VRP law (:data:`VRP_LAWS`): a particle, ``z_int`` and ``V``."""
    check_law(law)
    return law in VRP_LAWS


def controller_layout(vehicle, law="vrp"):
    """The controller state of ``law``'s autopilot."""
    check_law(law)
    return vrp.controller_layout() if is_vrp_law(law) else los_step.controller_layout(vehicle, law)


def autopilot_log_layout(vehicle, law="vrp"):
    """The log row of ``law``'s autopilot."""
    check_law(law)
    return autopilot.log_layout(vehicle) if is_vrp_law(law) else los_step.log_layout(vehicle, law)


@functools.cache
def state_layout(vehicle, law="vrp", attitude=kinematics.EULER):
    """The closed-loop state: vehicle (its layout for ``attitude``), controller, applied actuators."""
    inputs = vehicle.input_layout
    controller = controller_layout(vehicle, law)
    prefix = "" if law == "vrp" else f"{law} "
    suffix = "" if attitude == kinematics.EULER else f" ({attitude})"
    vehicle_layout = vehicle.layout(attitude)
    return Layout(
        f"{vehicle.name} {prefix}closed-loop state{suffix}",
        (
            Field(
                "vehicle",
                vehicle_layout.size,
                vehicle_layout.units,
                "vehicle state",
                vehicle_layout.labels,
            ),
            Field("controller", controller.size, controller.units, "controller state", controller.labels),
            Field(
                "applied",
                inputs.size,
                inputs.units,
                "actuator values applied in the previous period",
                tuple(f"applied_{n}" for n in inputs.labels),
            ),
        ),
    )


@functools.cache
def log_layout(vehicle, law="vrp"):
    """A row of the closed-loop log, from the true state at the start of the period."""
    inputs = vehicle.input_layout
    pilot = autopilot_log_layout(vehicle, law)
    prefix = "" if law == "vrp" else f"{law} "
    lyapunov_field = Field("lyapunov", 4, ("m^2", "m^2/s", "m^2/s", "m^2/s"), "V and its derivatives", lyapunov.OUTPUTS)
    vrp_law = is_vrp_law(law)
    particle_meaning = "particle (NED)" if vrp_law else "the VRP's projection on the leg (NED; no particle)"
    errors_meaning = "true eps = [x_e, y_e, z_e] of the VRP" + ("" if vrp_law else " (x_e = 0: no particle)")
    return Layout(
        f"{vehicle.name} {prefix}closed-loop log",
        (
            Field("status", 1, "-", "status code of vrpguide.status (0 running, 1 complete, 2 diverged, ...)"),
            Field("reached", 1, "-", "the active leg's end reached: 0 no, 1 in the sphere, 2 past the plane"),
            Field("speed", 1, "m/s", "U = |nu1|"),
            Field("vrp_position", 3, "m", "true VRP (NED)"),
            Field("particle_position", 3, "m", particle_meaning),
            Field("errors", 3, "m", errors_meaning, ("x_e", "y_e", "z_e")),
            Field(
                "body_errors",
                3,
                "m",
                "the true body origin relative to the leg: arclength from its start, cross- and vertical-track",
                ("body_along", "body_cross", "body_vertical"),
            ),
        )
        + ((lyapunov_field,) if vrp_law else ())
        + (
            Field(
                "commanded",
                inputs.size,
                inputs.units,
                "autopilot output",
                tuple(f"commanded_{n}" for n in inputs.labels),
            ),
            Field(
                "applied",
                inputs.size,
                inputs.units,
                "after the rate limiter",
                tuple(f"applied_{n}" for n in inputs.labels),
            ),
            Field(
                "autopilot",
                pilot.size,
                pilot.units,
                "the autopilot's log",
                tuple(f"autopilot.{n}" for n in pilot.labels),
            ),
        ),
    )


def rk4_step(f, x, h):
    """One classical Runge-Kutta step of ``x_dot = f(x)`` (order 4)."""
    k1 = f(x)
    k2 = f(x + h / 2 * k1)
    k3 = f(x + h / 2 * k2)
    k4 = f(x + h * k3)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def measured_quaternion(quaternion, attitude_noise):
    """The measured unit quaternion: that of the Euler angles of ``quaternion`` plus ``attitude_noise`` (rad, SX).

    The noise is the same as on an Euler-angle state (eq. 2a's angles), so that
    a quaternion run sees the measurement an Euler run sees.  Near +-90 deg of
    pitch roll and yaw are ill-determined separately, but the rotation their
    sum represents is not.
    """
    angles = kinematics.quaternion_to_euler(quaternion) + attitude_noise
    return kinematics.euler_to_quaternion(angles[0], angles[1], angles[2])


def step_function(
    vehicle,
    parameters,
    handy_method="exact",
    name="vrpguide_closed_loop_step",
    law="vrp",
    attitude=kinematics.EULER,
    structure=curves.STRAIGHT_LEGS,
):
    """``casadi.Function`` ``name(x, u, p, leg, plant) -> (x_next, log)``: one period of the closed loop.

    ``x`` of :func:`state_layout`, ``u`` of :data:`INPUT_LAYOUT`, ``p`` of the
    layout ``parameters`` (the law's), ``leg`` the active leg
    (:data:`vrpguide.guidance.path.LEG_LAYOUT`), held over the period, and
    ``plant`` the plant's physical parameters (the vehicle's ``plant_layout``:
    model uncertainty acts on the plant only; the autopilot keeps its nominal
    model, so a sweep over them measures robustness).  ``law`` selects the
    autopilot (:data:`LAWS`); ``handy_method`` serves the VRP law only.
    ``attitude`` and ``structure`` (VRP laws only): the module docstring.
    """
    vrp_law = is_vrp_law(law)
    compensated = law == "vrp_sideslip"
    quaternion = attitude == kinematics.QUATERNION
    curved = structure == curves.CURVES
    if not vrp_law and (quaternion or curved):
        raise ValueError(f"the {law} law runs on straight legs with Euler angles only; use a VRP law ({VRP_LAWS})")
    options = {"attitude": attitude, "structure": structure}
    if vrp_law:
        pilot = autopilot.autopilot_function(
            vehicle, parameters, handy_method, sideslip_compensation=compensated, **options
        )
    else:
        pilot = los_step.autopilot_function(vehicle, law)
    plant = vehicle.xdot_function(attitude, uncertain=True)
    if vrp_law:
        law_function = vrp.guidance_function(
            vehicle, parameters, handy_method, sideslip_compensation=compensated, **options
        )
        lyap = lyapunov.state_function(vehicle, parameters, handy_method, sideslip_compensation=compensated, **options)
    layout = state_layout(vehicle, law, attitude)
    x = layout.symbol("x")
    u = INPUT_LAYOUT.symbol("u")
    p = parameters.symbol("p")
    leg = vrp.leg_layout(structure).symbol("leg")
    theta = vehicle.plant_layout.symbol("plant")
    values = parameters.split(p)
    parts = layout.split(x)
    vehicle_state, controller, previous = parts["vehicle"], parts["controller"], parts["applied"]
    inputs = INPUT_LAYOUT.split(u)
    vehicle_layout = vehicle.layout(attitude)
    pose = vehicle_layout.slice("eta")
    if quaternion:
        where = vehicle_layout.index("eta_q")
        measured = ca.vertcat(
            vehicle_state[: pose.start],
            vehicle_state[pose.start : pose.start + 3] + inputs["position_noise"],
            measured_quaternion(vehicle_state[where : where + 4], inputs["attitude_noise"]),
            vehicle_state[pose.stop :],
        )
    else:
        noise = ca.SX.zeros(vehicle.state_layout.size)
        noise[pose.start : pose.start + 6] = ca.vertcat(inputs["position_noise"], inputs["attitude_noise"])
        measured = vehicle_state + noise
    current = inputs["current"]
    step = values["step"]

    commanded, controller_next, complete, reached, pilot_log = pilot(controller, measured, p, leg)
    rate = values["rate_limits"] * step
    applied = saturation.clip(commanded, previous - rate, previous + rate)  # NaN passes through, in C and VM
    vehicle_next = rk4_step(lambda s: plant(s, applied, current, theta)[0], vehicle_state, step)
    if quaternion:  # back onto the unit sphere, as MSS normalizes after every step
        q_next = vehicle_next[where : where + 4]
        vehicle_next = ca.vertcat(vehicle_next[:where], q_next / ca.norm_2(q_next), vehicle_next[where + 4 :])

    # True quantities at the start of the period, for the log.
    if vrp_law:
        true_state = ca.vertcat(vehicle_state, controller)
        g = law_function(x=true_state, p=p, leg=leg)
        errors = g["errors"]
        vrp_position, particle_position, body_errors = g["vrp_position"], g["particle_position"], g["body_errors"]
        diverged = ca.sqrt(ca.dot(errors, errors)) > values["divergence_limit"]
    else:
        vrp_position, particle_position, errors, body_errors = leg_relative_points(
            vehicle_state[pose], values["vrp"], path.leg_of(leg)
        )
        diverged = ca.sqrt(body_errors[1] ** 2 + body_errors[2] ** 2) > values["divergence_limit"]
    # The shared precedence: invalid input > model domain > diverged > complete > running.
    status = ca.if_else(diverged, statuses.DIVERGED, complete)
    if vehicle.domain_of is not None:  # at the start of the period and at its end (NaN there fails the test too)
        defined = ca.logic_and(
            vehicle.domain_valid(vehicle_state, applied, current), vehicle.domain_valid(vehicle_next, applied, current)
        )
        status = ca.if_else(defined, status, statuses.MODEL_DOMAIN)
    if curved and not quaternion:  # the Euler-angle kinematics near +-90 deg of pitch, at the start and the end
        pitch = vehicle_layout.index("theta")
        bound = math.cos(EULER_PITCH_LIMIT)
        regular = ca.logic_and(ca.cos(vehicle_state[pitch]) > bound, ca.cos(vehicle_next[pitch]) > bound)
        status = ca.if_else(regular, status, statuses.MODEL_DOMAIN)
    finite_inputs = [ca.fabs(v) < ca.inf for v in ca.vertsplit(ca.vertcat(x, u, theta))]
    finite_inputs += [scale > 0 for scale in ca.vertsplit(vehicle.plant_layout.split(theta)["scales"])]
    invalid = ca.logic_or(complete == statuses.INVALID_INPUT, ca.logic_not(autopilot.all_of(finite_inputs)))
    status = ca.if_else(invalid, statuses.INVALID_INPUT, status)
    nu = vehicle_state[vehicle.state_layout.slice("nu")]
    speed = ca.sqrt(ca.dot(nu[0:3], nu[0:3]))
    rows = [status, reached, speed, vrp_position, particle_position, errors, body_errors]
    if vrp_law:
        value, formula, kinematic, along = lyap(true_state, p, leg)
        integral = controller[vrp.controller_layout().slice("z_int")]
        integral_next = controller_next[vrp.controller_layout().slice("z_int")]
        actual = along + lyapunov.integral_rate_correction(integral, values["k_i"], errors, integral_next, step)
        rows.append(ca.vertcat(value, formula, kinematic, actual))
    log = ca.vertcat(*rows, commanded, applied, pilot_log)
    return ca.Function(
        name,
        [x, u, p, leg, theta],
        [ca.vertcat(vehicle_next, controller_next, applied), log],
        ["x", "u", "p", "leg", "plant"],
        ["x_next", "log"],
        {"cse": True},
    )


def leg_relative_points(pose, vrp_offset, leg):
    """``(vrp_position, projection, vrp_errors, body_errors)`` of the pose ``[x, y, z, phi, theta, psi]`` (NED).

    ``vrp_position = p_b + R E``; ``body_errors`` and the VRP's leg-relative
    position are ``R_p^T (point - start)`` (arclength, cross-, vertical-track;
    m, path frame); ``vrp_errors`` is that of the VRP with its along-track
    entry zero (the error from its own projection, ``projection``, on the
    leg's line).
    """
    position = pose[0:3]
    rotation = kinematics.euler_rotation(pose[3], pose[4], pose[5])
    vrp_position = kinematics.vrp_position(position, rotation, vrp_offset)
    frame = leg.frame
    body_errors = path.track_errors(position, leg.start, frame.rotation)
    relative = path.track_errors(vrp_position, leg.start, frame.rotation)
    projection = leg.start + relative[0] * frame.tangent
    return vrp_position, projection, ca.vertcat(0, relative[1], relative[2]), body_errors
