"""Small integrators and closed-form references used by several tests."""

import numpy as np


def rk4(rhs, x, h, steps):
    """Integrate ``x_dot = rhs(x)`` with classical RK4; returns the states at every step (steps + 1 rows)."""
    out = np.empty((steps + 1, x.size))
    out[0] = x
    for k in range(steps):
        k1 = rhs(x)
        k2 = rhs(x + h / 2 * k1)
        k3 = rhs(x + h / 2 * k2)
        k4 = rhs(x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        out[k + 1] = x
    return out


def second_order_response(k_p, k_i, e0, z0, t):
    """``e(t)`` of ``e_dot = -k_p e - k_i z``, ``z_dot = e`` (one axis), by the matrix exponential."""
    a = np.array([[-k_p, -k_i], [1.0, 0.0]])
    values, vectors = np.linalg.eig(a)
    coefficients = np.linalg.solve(vectors, np.array([e0, z0], dtype=complex))
    states = (vectors @ (coefficients[:, None] * np.exp(np.outer(values, t)))).real
    return states[0]
