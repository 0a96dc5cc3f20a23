"""Quaternion attitude in the closed loop: equal to Euler angles away from +-90 deg of pitch, through it where
Euler angles cannot go."""

import math
import tomllib

import casadi as ca
import numpy as np
import pytest

from vrpguide import cli, kinematics, vehicles
from vrpguide.guidance import curves
from vrpguide.loop import closed_loop
from vrpguide.simulation import scenario, simulate, variant_run


def _angles_to_rotation(phi, theta, psi):
    return np.array(ca.evalf(kinematics.euler_rotation(phi, theta, psi)))


def test_quaternion_to_euler_inverts_euler_to_quaternion(rng):
    convert = ca.Function("c", [q := ca.SX.sym("q", 4)], [kinematics.quaternion_to_euler(q)])
    for _ in range(200):
        angles = rng.uniform([-math.pi, -math.pi / 2 + 1e-3, -math.pi], [math.pi, math.pi / 2 - 1e-3, math.pi])
        quaternion = np.array(ca.evalf(kinematics.euler_to_quaternion(*angles))).ravel()
        back = np.array(convert(quaternion)).ravel()
        np.testing.assert_allclose(back, angles, atol=1e-9)
        np.testing.assert_allclose(variant_run.quaternion_euler(quaternion)[0], back, rtol=0, atol=1e-15)
    # at gimbal lock only psi - phi is defined, but the angles still give the quaternion's rotation
    for theta in (math.pi / 2, -math.pi / 2, math.pi / 2 - 1e-9):
        quaternion = np.array(ca.evalf(kinematics.euler_to_quaternion(0.3, theta, -1.1))).ravel()
        rotation = np.array(ca.evalf(kinematics.quaternion_rotation(quaternion)))
        back = np.array(convert(quaternion)).ravel()
        assert np.all(np.isfinite(back))
        np.testing.assert_allclose(_angles_to_rotation(*back), rotation, atol=1e-7)


def test_the_measured_quaternion_is_that_of_the_noisy_euler_angles(rng):
    q, noise = ca.SX.sym("q", 4), ca.SX.sym("n", 3)
    measure = ca.Function("m", [q, noise], [closed_loop.measured_quaternion(q, noise)])
    for _ in range(50):
        angles = rng.uniform([-1, -1.2, -3], [1, 1.2, 3])
        delta = rng.normal(0, 0.01, 3)
        quaternion = np.array(ca.evalf(kinematics.euler_to_quaternion(*angles))).ravel()
        measured = np.array(measure(quaternion, delta)).ravel()
        rotation = np.array(ca.evalf(kinematics.quaternion_rotation(measured)))
        np.testing.assert_allclose(rotation, _angles_to_rotation(*(angles + delta)), atol=1e-12)


def _positions(traj):
    return traj.state[:, [traj.state_labels.index(label) for label in ("x", "y", "z")]]


def test_a_quaternion_run_equals_the_euler_run_of_a_paper_scenario():
    """Two equivalent ODEs under RK4: the runs differ by the truncation error, O(h^4), far below a micrometre.

    The bound: the same short run at h and h/2 differs between the attitudes by 2^4 = 16 times less (fourth
    order, measured 17-18x); at h = 0.05 s the whole paper-ideal run (noise included, 617 s) differs by
    6e-8 m; 1e-6 m leaves a factor 16 (one halving of the step) of margin.
    """
    case = scenario.builtin("paper-ideal")
    euler, quaternion = simulate.simulate(case, seed=1), simulate.simulate(case.replace(attitude="quaternion"), seed=1)
    assert euler.status == quaternion.status == "complete" and euler.steps == quaternion.steps
    np.testing.assert_array_equal(euler.segment, quaternion.segment)
    difference = np.abs(_positions(euler) - _positions(quaternion)).max()
    assert 1e-12 < difference < 1e-6
    np.testing.assert_allclose(quaternion.errors, euler.errors, rtol=0, atol=1e-6)
    gaps = []
    for step in (0.1, 0.05, 0.025):
        short = case.replace(settings=case.settings.replace(step=step), duration=120.0)
        a, b = simulate.simulate(short, seed=1), simulate.simulate(short.replace(attitude="quaternion"), seed=1)
        gaps.append(np.abs(_positions(a) - _positions(b)).max())
    for coarse, fine in zip(gaps, gaps[1:]):
        assert 10 < coarse / fine < 25  # fourth order: 2^4 = 16


def test_the_quaternion_stays_a_unit_quaternion():
    traj = simulate.simulate(scenario.builtin("paper-current").replace(attitude="quaternion", duration=200.0), seed=2)
    quaternion = traj.state[:, [traj.state_labels.index(label) for label in variant_run.QUATERNION_LABELS]]
    assert np.abs(np.linalg.norm(quaternion, axis=1) - 1).max() < 4e-16
    # the record's Euler angles are the quaternion's attitude: R(phi, theta, psi) = R(q), with R(q) = I +
    # 2 eta S(eps) + 2 S(eps)^2 (Fossen 2021, eq. 2.65), and theta on the canonical branch
    angles = traj.state[:, 9:12]
    assert np.all(np.abs(angles[:, 1]) <= math.pi / 2)
    for k in range(0, traj.state.shape[0], 97):
        eta, eps = quaternion[k, 0], quaternion[k, 1:]
        skew = np.array([[0, -eps[2], eps[1]], [eps[2], 0, -eps[0]], [-eps[1], eps[0], 0]])
        rotation = np.eye(3) + 2 * eta * skew + 2 * skew @ skew
        np.testing.assert_allclose(_angles_to_rotation(*angles[k]), rotation, rtol=0, atol=1e-12)


def _nose(traj):
    """The body x axis in NED of every row (the first column of R(q))."""
    q = traj.state[:, [traj.state_labels.index(label) for label in variant_run.QUATERNION_LABELS]]
    eta, e1, e2, e3 = q.T
    return np.column_stack([1 - 2 * (e2**2 + e3**2), 2 * (e1 * e2 + eta * e3), 2 * (e1 * e3 - eta * e2)])


def test_the_vertical_loop_passes_through_ninety_degrees_of_pitch_with_quaternions(capsys):
    case = scenario.builtin("vertical-loop")
    traj = simulate.simulate(case, seed=1)
    assert traj.status == "complete" and traj.mission_complete, traj.status_detail
    nose = _nose(traj)
    assert nose[:, 2].max() > 0.999 and nose[:, 2].min() < -0.999  # straight down and straight up (within 2.6 deg)
    loop_angle = np.unwrap(np.arctan2(-nose[:, 2], nose[:, 0]))  # the nose's angle in the North-down plane
    assert loop_angle.min() < -2 * math.pi + 0.1 and abs(loop_angle[-1] + 2 * math.pi) < 0.05  # one whole loop
    # followed to within half a metre on a 40 m loop: the translations are controlled through +-90 deg
    assert np.abs(traj.errors).max() < 0.6 and np.linalg.norm(traj.errors, axis=1)[traj.time > 10].max() < 0.6
    assert cli.main(["simulate", "vertical-loop", "--seed", "1", "--json"]) == 0
    assert '"status": "complete"' in capsys.readouterr().out


def test_the_euler_step_on_curves_stops_at_the_pitch_limit_with_a_clear_status():
    """A level line accepted with Euler angles, the vehicle started nose down at 88.9 deg and pitching down."""
    line = curves.PiecewisePath([[0.0, 0.0, 20.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 200.0]])
    case = scenario.Scenario(
        "steep", path=line, initial_attitude=(0.0, -math.radians(88.9), 0.0),
        initial_velocity=(1.5, 0.0, 0.0, 0.0, -0.2, 0.0), initial_position=(0.0, 0.0, 20.0), duration=10.0,
        noise=scenario.MeasurementNoise(0.0, 0.0),
    )  # fmt: skip
    traj = simulate.simulate(case, seed=0)
    assert traj.status == "model_domain" and traj.steps <= 1
    assert "the pitch passed 89 deg in the period of step 0" in traj.status_detail
    assert 'set [simulation] attitude = "quaternion"' in traj.status_detail
    flown = simulate.simulate(case.replace(attitude="quaternion"), seed=0)
    assert flown.status != "model_domain" and flown.steps > 10
    assert _nose(flown)[:, 2].max() > math.sin(math.radians(89.0))  # it does pitch past 89 deg


def test_quaternion_attitude_needs_a_model_with_it_and_a_vrp_law():
    npsauv = scenario.builtin("npsauv-survey")
    with pytest.raises(ValueError, match="has only euler attitude"):
        npsauv.replace(attitude="quaternion")
    with pytest.raises(ValueError, match="the ilos law follows straight legs with Euler angles"):
        scenario.builtin("paper-ideal").replace(attitude="quaternion", law="ilos")
    with pytest.raises(ValueError, match="attitude must be one of euler, quaternion"):
        scenario.builtin("paper-ideal").replace(attitude="quaternions")
    assert vehicles.get("remus100").attitudes == ("euler", "quaternion")


def test_the_attitude_field_of_a_scenario_file():
    text = scenario.to_toml(scenario.builtin("paper-ideal").replace(attitude="quaternion"))
    assert '[simulation]\nattitude = "quaternion"' in text
    assert scenario.from_dict(tomllib.loads(text)).attitude == "quaternion"
    assert "[simulation]" not in scenario.to_toml(scenario.builtin("paper-ideal"))
    with pytest.raises(scenario.ScenarioError, match=r"\[simulation\] attitude: must be one of euler, quaternion"):
        scenario.from_dict(tomllib.loads(text.replace('"quaternion"', '"matrix"')))
    with pytest.raises(scenario.ScenarioError, match=r"\[simulation\]: attitude must be a string, got 1"):
        scenario.from_dict(tomllib.loads(text.replace('"quaternion"', "1")))
    with pytest.raises(scenario.ScenarioError, match=r"\[simulation\]: unknown field 'step'"):
        scenario.from_dict(tomllib.loads(text + "step = 0.1\n"))
