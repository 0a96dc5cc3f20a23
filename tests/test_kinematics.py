"""Kinematic identities (eqs. 2, 4, 5, 31), checked numerically at seeded random points."""

import casadi as ca
import numpy as np
import pytest

from vrpguide import kinematics


def _np(expr):
    return np.array(ca.DM(expr), dtype=float)


def _random_angles(rng, n=50):
    return np.column_stack([rng.uniform(-np.pi, np.pi, n), rng.uniform(-1.5, 1.5, n), rng.uniform(-np.pi, np.pi, n)])


def test_rotation_is_orthonormal(rng):
    for phi, theta, psi in _random_angles(rng):
        r = _np(kinematics.euler_rotation(phi, theta, psi))
        np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-14)
        assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-14)


def test_rotation_is_zyx_product(rng):
    for phi, theta, psi in _random_angles(rng, 10):
        expected = _np(kinematics.rotation_z(psi)) @ _np(kinematics.rotation_y(theta)) @ _np(kinematics.rotation_x(phi))
        np.testing.assert_allclose(_np(kinematics.euler_rotation(phi, theta, psi)), expected, atol=1e-14)


def test_euler_transformation_inverse(rng):
    for phi, theta, psi in _random_angles(rng):
        eta = [1.0, 2.0, 3.0, phi, theta, psi]
        j = _np(kinematics.euler_transformation(eta))
        j_inv = np.block(
            [
                [_np(kinematics.euler_rotation(phi, theta, psi)).T, np.zeros((3, 3))],
                [np.zeros((3, 3)), _np(kinematics.euler_rate_matrix_inverse(phi, theta))],
            ]
        )
        np.testing.assert_allclose(j @ j_inv, np.eye(6), atol=1e-10)
        np.testing.assert_allclose(j_inv @ j, np.eye(6), atol=1e-10)


def test_euler_rate_matrix_by_finite_difference(rng):
    """R(Theta + J2 omega dt) = R(Theta) (I + [omega]x dt) + O(dt^2): J2 maps BODY rates to Euler rates."""
    dt = 1e-6
    for phi, theta, psi in _random_angles(rng, 20):
        omega = rng.uniform(-1, 1, 3)
        rates = _np(kinematics.euler_rate_matrix(phi, theta)) @ omega
        forward = _np(kinematics.euler_rotation(*(np.array([phi, theta, psi]) + rates * dt)))
        backward = _np(kinematics.euler_rotation(*(np.array([phi, theta, psi]) - rates * dt)))
        r_dot = (forward - backward) / (2 * dt)
        r = _np(kinematics.euler_rotation(phi, theta, psi))
        np.testing.assert_allclose(r_dot, r @ _np(kinematics.cross_product_matrix(omega)), atol=1e-7)


def test_quaternion_matches_euler(rng):
    for phi, theta, psi in _random_angles(rng):
        q = _np(kinematics.euler_to_quaternion(phi, theta, psi)).ravel()
        assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-15)
        r_euler = _np(kinematics.euler_rotation(phi, theta, psi))
        np.testing.assert_allclose(_np(kinematics.quaternion_rotation(q)), r_euler, atol=1e-14)
        np.testing.assert_allclose(_np(kinematics.quaternion_rotation(-q)), r_euler, atol=1e-14)
        assert float(kinematics.quaternion_yaw(q)) == pytest.approx(psi, abs=1e-12)


def test_quaternion_rate_matrix_by_finite_difference(rng):
    """q_dot = T(q) omega reproduces R_dot = R [omega]x."""
    dt = 1e-6
    for phi, theta, psi in _random_angles(rng, 20):
        q = _np(kinematics.euler_to_quaternion(phi, theta, psi)).ravel()
        omega = rng.uniform(-1, 1, 3)
        q_dot = _np(kinematics.quaternion_rate_matrix(q)) @ omega
        r_dot = (
            _np(kinematics.quaternion_rotation(q + q_dot * dt)) - _np(kinematics.quaternion_rotation(q - q_dot * dt))
        ) / (2 * dt)
        r = _np(kinematics.quaternion_rotation(q))
        np.testing.assert_allclose(r_dot, r @ _np(kinematics.cross_product_matrix(omega)), atol=1e-7)
        # T(q) keeps the norm: q^T T(q) = 0.
        np.testing.assert_allclose(q @ _np(kinematics.quaternion_rate_matrix(q)), 0.0, atol=1e-15)


def test_paper_skew_matrix_is_transposed_cross_product(rng):
    for _ in range(20):
        a, b = rng.normal(size=3), rng.normal(size=3)
        s = _np(kinematics.paper_skew_matrix(a))
        np.testing.assert_allclose(s, -s.T, atol=0)
        np.testing.assert_allclose(s @ b, np.cross(b, a), atol=1e-14)
        np.testing.assert_allclose(_np(kinematics.cross_product_matrix(a)) @ b, np.cross(a, b), atol=1e-14)
    # Eq. (5) element by element.
    s = _np(kinematics.paper_skew_matrix([1.0, 2.0, 3.0]))
    np.testing.assert_array_equal(s, [[0, 3, -2], [-3, 0, 1], [2, -1, 0]])


def test_vrp_transform_inverse_and_velocity(rng):
    for _ in range(20):
        e = rng.normal(size=3)
        t = _np(kinematics.vrp_transform(e))
        np.testing.assert_allclose(t @ _np(kinematics.vrp_transform_inverse(e)), np.eye(6), atol=1e-14)
        nu = rng.normal(size=6)
        np.testing.assert_allclose((t @ nu)[:3], nu[:3] + np.cross(nu[3:], e), atol=1e-14)


def test_vrp_velocity_by_finite_difference(rng):
    """d/dt (p_b + R E) along eta_dot = J nu equals R (nu1 + omega x E)."""
    dt = 1e-6
    for _ in range(10):
        eta = np.concatenate([rng.normal(size=3), rng.uniform(-1, 1, 3)])
        nu, e = rng.normal(size=6), rng.normal(size=3)

        def position(eta):
            r = kinematics.euler_rotation(eta[3], eta[4], eta[5])
            return _np(kinematics.vrp_position(eta[:3], r, e)).ravel()

        eta_dot = _np(kinematics.euler_transformation(eta)) @ nu
        numeric = (position(eta + eta_dot * dt) - position(eta - eta_dot * dt)) / (2 * dt)
        r = kinematics.euler_rotation(eta[3], eta[4], eta[5])
        np.testing.assert_allclose(_np(kinematics.vrp_velocity(r, nu, e)).ravel(), numeric, atol=1e-7)


def test_paper_eq6_vrp_on_centreline():
    """Eq. (6), whose printed matrix is garbled: T_E for E = [eps_x, 0, 0]."""
    ex = 0.8
    t = _np(kinematics.vrp_transform([ex, 0.0, 0.0]))
    expected = np.eye(6)
    expected[1, 5] = ex
    expected[2, 4] = -ex
    np.testing.assert_array_equal(t, expected)
