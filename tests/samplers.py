"""Seeded random and edge-case inputs for the registry's Functions, chosen by input name and size."""

import math

import numpy as np

from vrpguide import kinematics, parameters, path

WAYPOINTS = np.array([[0, 0, 0], [-20, 200, 10], [-100, 600, 100], [0, 950, 100], [200, 1300, 50]], dtype=float)


def vehicle_state(rng, size=12):
    nu = np.concatenate([rng.uniform(-0.5, 2.8, 1), rng.uniform(-0.6, 0.6, 2), rng.uniform(-0.4, 0.4, 3)])
    position = WAYPOINTS[1] + rng.normal(size=3) * 10
    angles = np.array([rng.uniform(-0.6, 0.6), rng.uniform(-1.2, 1.2), rng.uniform(-np.pi, np.pi)])
    if size == 13:
        return np.concatenate([nu, position, np.array(kinematics.euler_to_quaternion(*angles)).ravel()])
    return np.concatenate([nu, position, angles])


def controller_state(rng):
    return np.concatenate([rng.uniform(-5, 400, 1), rng.normal(size=3), [float(rng.integers(0, 4))]])


def parameter_vector(rng, layout):
    settings = parameters.GuidanceSettings(
        vrp=(rng.uniform(0.5, 3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)),
        k_p=tuple(rng.uniform(0.05, 1, 3)),
        k_i=tuple(rng.uniform(0, 0.05, 3)),
        particle_speed=rng.uniform(0.5, 2.5),
        tracking_gain=rng.uniform(0, 0.5),
        rate_limits=(math.inf, rng.uniform(0.1, 1), math.inf),
    )
    return settings.pack(path.WaypointPath(WAYPOINTS, rng.uniform(1, 10)), layout)


def sample(name, size, rng, layout):
    """A random value for the input ``name`` of ``size`` entries."""
    if name == "p":
        return parameter_vector(rng, layout)
    if name in ("x", "y") and size in (12, 13):
        return vehicle_state(rng, size)
    if name == "x" and size == 5:
        return controller_state(rng)
    if name == "x" and size == 17:
        return np.concatenate([vehicle_state(rng), controller_state(rng)])
    if name == "x" and size == 20:
        return np.concatenate([vehicle_state(rng), controller_state(rng), rng.uniform(-0.3, 0.3, 2), [1200.0]])
    if name == "ui":
        return np.array([rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), rng.uniform(-1700, 1700)])
    if name == "current":
        return np.array([rng.uniform(0, 1), rng.uniform(-np.pi, np.pi), rng.uniform(-0.2, 0.2)])
    if name == "u" and size == 9:
        return np.concatenate([rng.normal(size=3) * 0.1, rng.normal(size=3) * 0.01, sample("current", 3, rng, layout)])
    raise KeyError(f"no sampler for input {name!r} of size {size}: add one to tests/samplers.py")


def edge_cases(name, size, layout):
    """Hand-picked values of the input ``name``: zero speed, saturating inputs, psi = pi, last segment."""
    rng = np.random.default_rng(1)
    value = sample(name, size, rng, layout)
    cases = []
    if name in ("x", "y") and size >= 12:
        still = value.copy()
        still[:6] = 0.0  # zero speed: the fins saturate, nothing divides by zero
        cases.append(still)
        turned = value.copy()
        if size != 13:
            turned[11] = math.pi
        cases.append(turned)
        if size >= 17:
            last = value.copy()
            last[16] = 3.0  # the last segment
            cases.append(last)
    elif name == "ui":
        cases.append(np.array([0.7, -0.7, 2000.0]))
        cases.append(np.array([0.0, 0.0, -1525.0]))
    elif name == "current":
        cases.append(np.zeros(3))
    return cases or [value]
