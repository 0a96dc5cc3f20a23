"""The VRP kinematic guidance law (paper Section IV, eqs. 14-15, 27-28).

``nu_c = H T_E^-1 J(eta)^-1 lambda`` with ``lambda = [lambda_1; 0]`` and the PI
virtual control with feed-forward ``lambda_1 = R_p (v_d - K_p eps - K_i z_int)``,
``v_d = [u_d, 0, 0]`` (path frame).  Because the rotational part of
``lambda`` is zero only ``J_1^T lambda_1`` is needed, so the same law serves
Euler-angle and unit-quaternion attitude (``J`` of a quaternion is 7x6 and has
no inverse, but ``J^-1 lambda = [R^T lambda_1; 0]`` is all that is used).

Path following: ``u_p = u_d`` (eq. 27).  Path tracking: ``u_d = u_p - k_x x_e``
(eq. 28).  Both are ``u_d = u_p - k_x x_e``; ``k_x = 0`` is path following.

With ``sideslip_compensation`` (beyond the paper, :mod:`vrpguide.guidance.sideslip`)
the command is solved for the measured unactuated velocities instead of
``H T_E^-1 J^-1 lambda``, so that ``p_dot = lambda_1`` holds whenever the
actuated DOFs track.
"""

import dataclasses

import casadi as ca

from vrpguide import kinematics
from vrpguide.guidance import curves, handy, path, sideslip
from vrpguide.layouts import Field, Layout


def gain_matrix(gain):
    """A 3x3 gain from a 3-vector (diagonal) or a 3x3 matrix."""
    gain = ca.SX(gain) if not isinstance(gain, ca.SX) else gain
    return ca.diag(gain) if gain.shape == (3, 1) else gain


def desired_surge_speed(particle_speed, tracking_gain, along_track):
    """``u_d = u_p - k_x x_e`` (eq. 28; ``k_x = 0`` gives path following, eq. 27), m/s."""
    return particle_speed - tracking_gain * along_track


def virtual_control(errors, integral, path_rotation, desired_speed, k_p, k_i):
    """``lambda_1 = R_p (v_d - K_p eps - K_i z_int)`` (eq. 15b), the desired NED velocity of the VRP (m/s).

    ``k_p``, ``k_i``: 3-vectors (diagonal gains) or 3x3 matrices (1/s, 1/s^2).
    """
    v_d = ca.vertcat(desired_speed, 0, 0)
    return path_rotation @ (v_d - gain_matrix(k_p) @ errors - gain_matrix(k_i) @ integral)


def commanded_velocity(rotation, lambda1, vrp, handy_matrix):
    """``nu_c = H T_E^-1 J^-1 [lambda_1; 0]`` (eq. 14), BODY velocity command (6).

    ``J^-1 [lambda_1; 0] = [R^T lambda_1; 0]`` for either attitude kind.
    """
    j_inverse_lambda = ca.vertcat(rotation.T @ lambda1, ca.SX.zeros(3))
    return handy_matrix @ (kinematics.vrp_transform_inverse(vrp) @ j_inverse_lambda)


@dataclasses.dataclass(frozen=True)
class Guidance:
    """Everything the guidance law computes at one instant (CasADi expressions, SI units).

    ``vrp_position`` p (NED), ``point`` the path geometry at the particle,
    ``errors`` eps = [x_e, y_e, z_e] (path frame), ``desired_speed`` u_d,
    ``lambda1`` (NED), ``velocity`` nu_c (BODY), ``varpi_rate`` (eq. 29).
    """

    vrp_position: ca.SX
    point: path.PathPoint
    errors: ca.SX
    desired_speed: ca.SX
    lambda1: ca.SX
    velocity: ca.SX
    varpi_rate: ca.SX


def guidance_law(
    pose,
    point,
    integral,
    vrp,
    k_p,
    k_i,
    particle_speed,
    tracking_gain,
    attitude=kinematics.EULER,
    handy_method="exact",
    actuated_dofs=handy.SURGE_PITCH_YAW,
    measured_velocity=None,
):
    """The guidance law at the body pose ``pose`` (6 Euler or 7 quaternion, NED).

    Parameters
    ----------
    pose : ``[x, y, z, phi, theta, psi]`` or ``[x, y, z, eta_q, eps1, eps2, eps3]``.
    point : the :class:`~vrpguide.path.PathPoint` of the particle, e.g.
        ``path.path_point(position_of, varpi)`` for any path given as an
        expression, or ``Segment.point(varpi)`` on a waypoint segment.
    integral : ``z_int`` (3, m s).
    vrp : ``E`` (3, m, BODY).
    k_p, k_i : gains of eq. (15b).
    particle_speed : ``u_p`` (m/s).
    tracking_gain : ``k_x`` (1/s) of eq. (28); 0 for path following.
    handy_method : see :func:`vrpguide.guidance.handy.handy_matrix`.
    actuated_dofs : ``h_O_B`` of the vehicle (paper Appendix).
    measured_velocity : ``nu`` (6, BODY) for sideslip compensation
        (:func:`vrpguide.guidance.sideslip.compensated_velocity`; ``handy_method``
        is then unused), or None for the paper's eq. (14).

    Returns
    -------
    Guidance
    """
    rotation = kinematics.rotation_of(pose, attitude)
    position = kinematics.vrp_position(pose[0:3], rotation, vrp)
    errors = path.track_errors(position, point.position, point.rotation)
    desired = desired_surge_speed(particle_speed, tracking_gain, path.along_track_error(errors))
    lambda1 = virtual_control(errors, integral, point.rotation, desired, k_p, k_i)
    if measured_velocity is None:
        h = handy.handy_matrix(vrp, actuated_dofs=actuated_dofs, method=handy_method)
        velocity = commanded_velocity(rotation, lambda1, vrp, h)
    else:
        velocity = sideslip.compensated_velocity(rotation, lambda1, vrp, measured_velocity, actuated_dofs)
    return Guidance(
        vrp_position=position,
        point=point,
        errors=errors,
        desired_speed=desired,
        lambda1=lambda1,
        velocity=velocity,
        varpi_rate=path.particle_rate(particle_speed, point.tangent),
    )


def controller_layout():
    """The discrete state of the guidance law (and of the autopilot), updated once per period."""
    return Layout(
        "controller state",
        (
            Field("varpi", 1, "m", "path parameter: the particle's arclength from the active leg's start"),
            Field("z_int", 3, "m s", "integral of the track errors (eq. 15b)", ("z_int_x", "z_int_y", "z_int_z")),
        ),
    )


def guidance_input_layout(vehicle, attitude=kinematics.EULER):
    """The input ``x`` of the guidance and Lyapunov Functions: the vehicle state, then the controller state."""
    name = f"{vehicle.name} guidance input" + ("" if attitude == kinematics.EULER else f" ({attitude})")
    return Layout(name, vehicle.layout(attitude).fields + controller_layout().fields)


def leg_layout(structure=curves.STRAIGHT_LEGS):
    """The layout of the ``leg`` input for the path ``structure`` (:data:`vrpguide.guidance.curves.STRUCTURES`):
    a straight leg (:data:`vrpguide.guidance.path.LEG_LAYOUT`) or a curved piece
    (:data:`vrpguide.guidance.curves.PIECE_LAYOUT`)."""
    if structure not in curves.STRUCTURES:
        raise ValueError(f"path structure must be one of {curves.STRUCTURES}, got {structure!r}")
    return path.LEG_LAYOUT if structure == curves.STRAIGHT_LEGS else curves.PIECE_LAYOUT


def path_at(leg_vector, varpi, position, structure=curves.STRAIGHT_LEGS):
    """``(point, body_errors)``: the particle's :class:`~vrpguide.guidance.path.PathPoint` at ``varpi`` on the
    active leg or piece, and the body origin at ``position`` (NED) relative to it (along, cross, vertical; m)."""
    if structure == curves.CURVES:
        piece = curves.piece_of(leg_vector)
        return piece.point(varpi), piece.body_errors(position, varpi)
    leg = path.leg_of(leg_vector)
    point = leg.point(varpi)
    return point, path.track_errors(position, leg.start, point.rotation)


GUIDANCE_OUTPUTS = Layout(
    "guidance outputs",
    (
        Field("velocity", 6, ("m/s",) * 3 + ("rad/s",) * 3, "nu_c, the commanded BODY velocity (eq. 14)"),
        Field("velocity_rate", 6, ("m/s^2",) * 3 + ("rad/s^2",) * 3, "nu_c_dot (BODY), by forward-mode AD"),
        Field("errors", 3, "m", "eps = [x_e, y_e, z_e] of the VRP, path frame (eq. 11)", ("x_e", "y_e", "z_e")),
        Field("lambda1", 3, "m/s", "lambda_1, desired VRP velocity, NED (eq. 15b)"),
        Field("varpi_rate", 1, "m/s", "varpi_dot (eq. 29)"),
        Field("vrp_position", 3, "m", "VRP position p, NED"),
        Field("particle_position", 3, "m", "particle position p_p, NED"),
        Field("path_angles", 2, "rad", "[chi_p, nu_p] (eq. 8)", ("chi_p", "nu_p")),
        Field("desired_speed", 1, "m/s", "u_d (eqs. 27-28)"),
        Field(
            "body_errors",
            3,
            "m",
            "the body origin relative to the leg: arclength from its start, cross- and vertical-track distance",
            ("body_along", "body_cross", "body_vertical"),
        ),
    ),
)


def guidance_function(
    vehicle,
    parameters,
    handy_method="exact",
    name="vrpguide_guidance",
    sideslip_compensation=False,
    attitude=kinematics.EULER,
    structure=curves.STRAIGHT_LEGS,
):
    """``casadi.Function`` ``name(x, p, leg)`` of the guidance law on the active leg.

    ``x`` as :func:`guidance_input_layout` (the vehicle state with Euler
    angles, then ``varpi`` and ``z_int``; BODY, NED, m, m s), ``p`` of the
    layout ``parameters`` (:func:`vrpguide.loop.settings.parameter_layout`)
    and ``leg`` of :data:`vrpguide.guidance.path.LEG_LAYOUT`.  Outputs
    :data:`GUIDANCE_OUTPUTS`: ``nu_c`` (eq. 14) and its exact time derivative
    by forward-mode AD along ``eta_dot = J(eta) nu``, ``varpi_dot`` (eq. 29)
    and ``z_int_dot = eps`` (the leg is constant over the period); the track
    errors (eq. 11), ``lambda_1`` (eq. 15b), ``varpi_dot``, the VRP and
    particle positions, ``chi_p, nu_p``, ``u_d`` and the body origin's
    position relative to the leg.

    With ``sideslip_compensation`` ``nu_c`` is
    :func:`vrpguide.guidance.sideslip.compensated_velocity` of the measured
    ``nu`` in ``x``, and ``velocity_rate`` is its derivative with the
    unactuated velocities held: the whole ``nu_c_dot`` adds
    ``D nu_dot_U`` (:func:`vrpguide.guidance.sideslip.unactuated_sensitivity`),
    which the inner loop solves for with the forces.

    ``attitude`` (:data:`vrpguide.kinematics.ATTITUDES`): the pose in ``x`` has
    Euler angles (the default) or a unit quaternion (then ``nu_c_dot`` follows
    ``eta_dot = J(q) nu``, defined at every attitude).  ``structure``: the
    active ``leg`` is a straight leg (the default) or a curved piece of
    :mod:`vrpguide.guidance.curves` (:func:`leg_layout`); then the body errors
    are relative to the piece near the particle
    (:meth:`vrpguide.guidance.curves.Piece.body_errors`).
    """
    inputs = guidance_input_layout(vehicle, attitude)
    x = inputs.symbol("x")
    p = parameters.symbol("p")
    leg_vector = leg_layout(structure).symbol("leg")
    values = parameters.split(p)
    state = inputs.split(x)
    nu, pose, varpi, integral = state["nu"], state["eta"], state["varpi"], state["z_int"]
    point, body_errors = path_at(leg_vector, varpi, pose[0:3], structure)
    law = guidance_law(
        pose,
        point,
        integral,
        values["vrp"],
        values["k_p"],
        values["k_i"],
        values["particle_speed"],
        values["tracking_gain"],
        attitude,
        handy_method,
        vehicle.actuated_dofs,
        nu if sideslip_compensation else None,
    )
    variables = ca.vertcat(pose, varpi, integral)
    rates = ca.vertcat(kinematics.pose_rate(pose, nu, attitude), law.varpi_rate, law.errors)
    outputs = [
        law.velocity,
        ca.jtimes(law.velocity, variables, rates),
        law.errors,
        law.lambda1,
        law.varpi_rate,
        law.vrp_position,
        law.point.position,
        ca.vertcat(law.point.azimuth, law.point.elevation),
        law.desired_speed,
        body_errors,
    ]
    return ca.Function(
        name, [x, p, leg_vector], outputs, ["x", "p", "leg"], list(GUIDANCE_OUTPUTS.names), {"cse": True}
    )
