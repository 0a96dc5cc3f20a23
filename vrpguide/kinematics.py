"""Rigid-body kinematics: rotations, Euler-angle rates, unit quaternions, the VRP transform.

All functions take and return ``casadi.SX`` (they also accept ``casadi.DM`` and
Python floats).  Conventions (see README):

* ``eta = [x, y, z, phi, theta, psi]``: position of the body origin in NED and
  ZYX Euler angles, ``R = Rz(psi) Ry(theta) Rx(phi)`` (body to NED).  Eq. (2a)
  of the paper prints the product in the other order; the matrix of eq. (2a)
  as used in the paper's reference model is this ZYX one.
* A unit quaternion is ``q = [eta_q, eps1, eps2, eps3]`` (scalar first).
* ``nu = [u, v, w, p, q, r]`` in BODY.

A pose ``eta`` has :data:`POSE_SIZE` entries per attitude kind: 6 with Euler
angles, 7 with a unit quaternion; :func:`rotation_of`, :func:`yaw_of` and
:func:`pose_rate` accept either.
"""

import casadi as ca

EULER = "euler"
QUATERNION = "quaternion"
ATTITUDES = (EULER, QUATERNION)
POSE_SIZE = {EULER: 6, QUATERNION: 7}


def _as_sx(value):
    """Return ``value`` as a casadi.SX column (floats, lists, DM and SX accepted)."""
    if isinstance(value, ca.SX):
        return value
    return ca.SX(ca.DM(value))


def cross_product_matrix(a) -> ca.SX:
    """The usual cross-product matrix ``[a]x``: ``[a]x b = a x b``.

    Parameters
    ----------
    a : 3-vector (any frame).

    Returns
    -------
    casadi.SX 3x3, skew-symmetric.
    """
    a = _as_sx(a)
    return ca.vertcat(
        ca.horzcat(0, -a[2], a[1]),
        ca.horzcat(a[2], 0, -a[0]),
        ca.horzcat(-a[1], a[0], 0),
    )


def paper_skew_matrix(a) -> ca.SX:
    """The paper's skew matrix ``S(a)`` of eq. (31) (and ``S_E`` of eq. 5).

    ``S(a) = [[0, a3, -a2], [-a3, 0, a1], [a2, -a1, 0]]`` is the *transpose*
    of the usual cross-product matrix, so ``S(a) b = b x a = -(a x b)``.
    In particular the velocity of the VRP ``E`` is ``nu1 + S(E) omega =
    nu1 + omega x E`` (BODY frame).

    Parameters
    ----------
    a : 3-vector.

    Returns
    -------
    casadi.SX 3x3, skew-symmetric.
    """
    return cross_product_matrix(a).T


def rotation_x(angle) -> ca.SX:
    """Elementary rotation about x by ``angle`` (rad)."""
    c, s = ca.cos(angle), ca.sin(angle)
    return ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, c, -s), ca.horzcat(0, s, c))


def rotation_y(angle) -> ca.SX:
    """Elementary rotation about y by ``angle`` (rad); eq. (9b) with ``angle = nu_p``."""
    c, s = ca.cos(angle), ca.sin(angle)
    return ca.vertcat(ca.horzcat(c, 0, s), ca.horzcat(0, 1, 0), ca.horzcat(-s, 0, c))


def rotation_z(angle) -> ca.SX:
    """Elementary rotation about z by ``angle`` (rad); eq. (9a) with ``angle = chi_p``."""
    c, s = ca.cos(angle), ca.sin(angle)
    return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))


def euler_rotation(phi, theta, psi) -> ca.SX:
    """``J1(eta) = Rz(psi) Ry(theta) Rx(phi)``, BODY to NED (eq. 2a, ZYX order).

    Parameters
    ----------
    phi, theta, psi : roll, pitch, yaw (rad).

    Returns
    -------
    casadi.SX 3x3 rotation matrix.
    """
    cphi, sphi = ca.cos(phi), ca.sin(phi)
    cth, sth = ca.cos(theta), ca.sin(theta)
    cpsi, spsi = ca.cos(psi), ca.sin(psi)
    return ca.vertcat(
        ca.horzcat(cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth),
        ca.horzcat(spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi),
        ca.horzcat(-sth, cth * sphi, cth * cphi),
    )


def euler_rate_matrix(phi, theta) -> ca.SX:
    """``J2(eta)``: BODY angular rates to ZYX Euler-angle rates (eq. 2b).

    Singular at ``theta = +-pi/2``; the numeric wrappers reject such pitch.

    Parameters
    ----------
    phi, theta : roll, pitch (rad).

    Returns
    -------
    casadi.SX 3x3.
    """
    cphi, sphi = ca.cos(phi), ca.sin(phi)
    cth, sth = ca.cos(theta), ca.sin(theta)
    return ca.vertcat(
        ca.horzcat(1, sphi * sth / cth, cphi * sth / cth),
        ca.horzcat(0, cphi, -sphi),
        ca.horzcat(0, sphi / cth, cphi / cth),
    )


def euler_rate_matrix_inverse(phi, theta) -> ca.SX:
    """Closed-form inverse of ``J2`` (eq. 2b): Euler-angle rates to BODY rates.

    Defined for every attitude (it is the singular direction of ``J2`` that
    collapses at ``theta = +-pi/2``, not this matrix).
    """
    cphi, sphi = ca.cos(phi), ca.sin(phi)
    cth, sth = ca.cos(theta), ca.sin(theta)
    return ca.vertcat(
        ca.horzcat(1, 0, -sth),
        ca.horzcat(0, cphi, cth * sphi),
        ca.horzcat(0, -sphi, cth * cphi),
    )


def euler_transformation(eta) -> ca.SX:
    """``J(eta) = diag(J1, J2)`` (eqs. 1a, 2): ``eta_dot = J(eta) nu`` (6x6)."""
    eta = _as_sx(eta)
    return ca.diagcat(euler_rotation(eta[3], eta[4], eta[5]), euler_rate_matrix(eta[3], eta[4]))


def quaternion_rotation(quaternion) -> ca.SX:
    """``R(q) = I + 2 eta_q S(eps) + 2 S(eps)^2``, BODY to NED, for a unit quaternion.

    ``S`` here is the usual cross-product matrix.  Equal to ``euler_rotation``
    for the quaternion of the same attitude, and to ``R(-q)``.
    """
    q = _as_sx(quaternion)
    s = cross_product_matrix(q[1:4])
    return ca.SX.eye(3) + 2 * q[0] * s + 2 * s @ s


def quaternion_rate_matrix(quaternion) -> ca.SX:
    """``T(q)`` (4x3): BODY angular rates to unit-quaternion rates, ``q_dot = T(q) omega``."""
    q = _as_sx(quaternion)
    eta, e1, e2, e3 = q[0], q[1], q[2], q[3]
    return 0.5 * ca.vertcat(
        ca.horzcat(-e1, -e2, -e3),
        ca.horzcat(eta, -e3, e2),
        ca.horzcat(e3, eta, -e1),
        ca.horzcat(-e2, e1, eta),
    )


def quaternion_transformation(pose) -> ca.SX:
    """``J(q) = diag(R(q), T(q))`` (7x6) for ``pose = [x, y, z, eta_q, eps1, eps2, eps3]``."""
    pose = _as_sx(pose)
    q = pose[3:7]
    return ca.diagcat(quaternion_rotation(q), quaternion_rate_matrix(q))


def quaternion_yaw(quaternion) -> ca.SX:
    """Yaw angle ``psi`` (rad, in [-pi, pi]) of the attitude of a unit quaternion (ZYX)."""
    q = _as_sx(quaternion)
    return ca.atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] ** 2 + q[3] ** 2))


GIMBAL_LOCK = 1e-8  # cos(theta) below which roll is set to 0 and yaw carries psi -+ phi (quaternion_to_euler)


def quaternion_to_euler(quaternion) -> ca.SX:
    """ZYX Euler angles ``[phi, theta, psi]`` (rad) of a unit quaternion, ``|theta| <= pi/2`` (the canonical branch).

    From ``R(q)`` (:func:`quaternion_rotation`): ``theta = atan2(-R_31, sqrt(R_11^2
    + R_21^2))`` (accurate up to +-pi/2, where ``asin`` is not), ``phi =
    atan2(R_32, R_33)``, ``psi = atan2(R_21, R_11)``.  Within :data:`GIMBAL_LOCK`
    of +-pi/2 only ``psi -+ phi`` is determined: there ``phi = 0`` and ``psi =
    atan2(-R_12, R_22)``, so that the angles always give ``R(q)`` (to about
    1e-8 next to the lock).
    """
    q = _as_sx(quaternion)
    eta, e1, e2, e3 = q[0], q[1], q[2], q[3]
    r11, r21 = 1 - 2 * (e2**2 + e3**2), 2 * (e1 * e2 + eta * e3)
    r12, r22 = 2 * (e1 * e2 - eta * e3), 1 - 2 * (e1**2 + e3**2)
    r31, r32, r33 = 2 * (e1 * e3 - eta * e2), 2 * (e2 * e3 + eta * e1), 1 - 2 * (e1**2 + e2**2)
    cosine = ca.sqrt(r11**2 + r21**2)
    locked = cosine < GIMBAL_LOCK
    return ca.vertcat(
        ca.if_else(locked, 0.0, ca.atan2(r32, r33)),
        ca.atan2(-r31, cosine),
        ca.if_else(locked, ca.atan2(-r12, r22), ca.atan2(r21, r11)),
    )


def euler_to_quaternion(phi, theta, psi) -> ca.SX:
    """Unit quaternion ``[eta_q, eps1, eps2, eps3]`` of the ZYX Euler angles (rad).

    The scalar part is kept non-negative.
    """
    cphi, sphi = ca.cos(phi / 2), ca.sin(phi / 2)
    cth, sth = ca.cos(theta / 2), ca.sin(theta / 2)
    cpsi, spsi = ca.cos(psi / 2), ca.sin(psi / 2)
    q = ca.vertcat(
        cphi * cth * cpsi + sphi * sth * spsi,
        sphi * cth * cpsi - cphi * sth * spsi,
        cphi * sth * cpsi + sphi * cth * spsi,
        cphi * cth * spsi - sphi * sth * cpsi,
    )
    return ca.if_else(q[0] < 0, -q, q)


def vrp_transform(vrp) -> ca.SX:
    """``T_E`` of eq. (4): BODY velocity at the origin to the velocity at the VRP ``E``.

    ``T_E = [[I3, S_E], [0, I3]]`` with ``S_E = paper_skew_matrix(E)`` (eq. 5),
    so ``(T_E nu)[0:3] = nu1 + omega x E``.

    Parameters
    ----------
    vrp : ``E = [eps_x, eps_y, eps_z]`` (m, BODY).
    """
    s_e = paper_skew_matrix(vrp)
    return ca.vertcat(ca.horzcat(ca.SX.eye(3), s_e), ca.horzcat(ca.SX.zeros(3, 3), ca.SX.eye(3)))


def vrp_transform_inverse(vrp) -> ca.SX:
    """Closed-form ``T_E^-1 = [[I3, -S_E], [0, I3]]`` (eqs. 4-5)."""
    s_e = paper_skew_matrix(vrp)
    return ca.vertcat(ca.horzcat(ca.SX.eye(3), -s_e), ca.horzcat(ca.SX.zeros(3, 3), ca.SX.eye(3)))


def vrp_position(pose_position, rotation, vrp) -> ca.SX:
    """NED position of the VRP: ``p = p_body + R E`` (m)."""
    return _as_sx(pose_position) + rotation @ _as_sx(vrp)


def vrp_velocity(rotation, nu, vrp) -> ca.SX:
    """NED velocity of the VRP: ``p_dot = R (T_E nu)[0:3] = R (nu1 + omega x E)`` (eq. 1a)."""
    nu = _as_sx(nu)
    return rotation @ (vrp_transform(vrp) @ nu)[0:3]


def check_attitude(attitude: str) -> None:
    """Raise unless ``attitude`` is one of :data:`ATTITUDES`."""
    if attitude not in ATTITUDES:
        raise ValueError(f"attitude must be one of {ATTITUDES}, got {attitude!r}")


def rotation_of(pose, attitude: str) -> ca.SX:
    """BODY-to-NED rotation ``R`` of ``pose`` (``eta``: 6 with Euler angles, 7 with a quaternion; eq. 2a)."""
    if attitude == EULER:
        return euler_rotation(pose[3], pose[4], pose[5])
    return quaternion_rotation(pose[3:7])


def yaw_of(pose, attitude: str) -> ca.SX:
    """Yaw angle ``psi`` (rad) of ``pose``."""
    if attitude == EULER:
        return pose[5]
    return quaternion_yaw(pose[3:7])


def pose_rate(pose, nu, attitude: str) -> ca.SX:
    """``eta_dot = J(eta) nu`` (eq. 1a with ``E = 0``): 6 (Euler) or 7 (quaternion) SX, NED."""
    if attitude == EULER:
        return euler_transformation(pose) @ nu
    return quaternion_transformation(pose) @ nu
