"""Runs of every guidance law: compiled = virtual machine, every built-in scenario, the crab of each law's
other point (closed form), switching that never fails silently, and the command line."""

import json
import math

import numpy as np
import pytest

from vrpguide import cli
from vrpguide.guidance import mission, path
from vrpguide.loop import closed_loop
from vrpguide.native import compiled
from vrpguide.simulation import current, metrics, scenario, simulate

requires_compiler = pytest.mark.skipif(compiled.find_compiler() is None, reason="no C compiler")
QUIET = scenario.MeasurementNoise(0.0, 0.0)
LAWS = closed_loop.LAWS


@requires_compiler
@pytest.mark.parametrize(
    "name, law", [("paper-current", "alos3d"), ("paper-current", "ilos"), ("npsauv-survey", "ilos")]
)
def test_compiled_and_virtual_machine_runs_agree(name, law):
    case = scenario.builtin(name).replace(law=law, duration=40.0)
    fast = simulate.simulate(case, seed=3, backend="compiled")
    slow = simulate.simulate(case, seed=3, backend="vm")
    assert fast.steps == slow.steps == case.steps and fast.law == law
    for field, a in fast.arrays().items():
        b = slow.arrays()[field]
        scale = max(1.0, float(np.abs(b).max())) if b.size else 1.0
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12 * scale, err_msg=field)


@pytest.mark.parametrize("law", LAWS)
@pytest.mark.parametrize("name", scenario.builtin_names())
def test_every_law_completes_every_builtin_scenario(name, law):
    base = scenario.builtin(name)
    if not base.is_committed_structure and not closed_loop.is_vrp_law(law):  # a curved path: the VRP laws only
        with pytest.raises(ValueError, match="follows straight legs with Euler angles"):
            base.replace(law=law)
        return
    case = base.replace(law=law)
    traj = simulate.simulate(case, seed=1)
    values = metrics.metrics(traj)
    assert traj.status == "complete" and traj.mission_complete and values["mission_complete"], traj.status_detail
    assert traj.missed_spheres == 0 == values["missed_spheres"]
    assert values["law"] == law and traj.segment[-1] == case.path.leg_count - 1
    window = values["window"]
    assert window["start_s"] == case.metrics_start
    for point in ("body_origin", "vrp"):
        assert 0.0 < window[point]["rms_cross_track_m"] < 3.0 and 0.0 < window[point]["rms_vertical_track_m"] < 2.0


def _straight(law, **changes):
    path = mission.WaypointPath([[0, 0, 20], [2000, 0, 20]], 5.0)
    case = scenario.Scenario(
        "straight",
        path=path,
        law=law,
        settings=scenario.GuidanceSettings(k_i=(0.01, 0.02, 0.02)),
        current=current.ConstantCurrent(0.4, math.pi / 2, 0.0),
        noise=QUIET,
        initial_velocity=(2, 0, 0, 0, 0, 0),
        initial_position=(0, 0, 20),
        duration=800.0,
    )
    return case.replace(**changes)


@pytest.mark.parametrize("law", LAWS)
def test_in_a_cross_current_each_law_puts_its_point_on_the_path_and_the_other_crabs(law):
    """Steady state on a straight leg in a 0.4 m/s cross current: the VRP law holds the VRP on the path, the
    LOS laws the body origin; the other point is off by eps_x sin(psi - chi_p) (the heading's crab angle)."""
    traj = simulate.simulate(_straight(law))
    late = traj.time > 600
    psi = traj.state[late, traj.state_labels.index("psi")]
    eps_x = 1.5
    vrp_law = closed_loop.is_vrp_law(law)
    controlled, other = (traj.errors, traj.body_errors) if vrp_law else (traj.body_errors, traj.errors)
    assert np.degrees(np.abs(psi)).min() > 10  # a real crab
    assert np.abs(controlled[late, 1:]).max() < 1e-4
    sign = -1.0 if vrp_law else 1.0  # the body origin lies behind the VRP along the heading
    np.testing.assert_allclose(other[late, 1], sign * eps_x * np.sin(psi), atol=1e-4)
    if law == "alos3d":  # the estimate converges to the crab angle beta_c = chi - psi of the velocity over ground
        beta_hat = traj.autopilot_log[late, traj.autopilot_labels.index("beta_c_hat")]
        course = np.arctan2(traj.state[late, 1], traj.state[late, 0])  # chi - psi from [u, v] (level, no roll)
        np.testing.assert_allclose(beta_hat, course, atol=1e-4)


TIGHT_MOWER = mission.WaypointPath([[0, 0, 10], [150, 0, 10], [150, 15, 10], [0, 15, 10], [0, 30, 10]], 5.0)


@pytest.mark.parametrize("law", LAWS)
def test_a_missed_sphere_ends_the_leg_at_its_passing_plane_and_is_counted(law):
    """A lawnmower with 15 m legs between 90-degree turns: the controlled point cannot make the turns within
    R = 5 m; each such leg ends where the point passes the plane through its end (never silently)."""
    case = scenario.Scenario(
        "mower", path=TIGHT_MOWER, law=law, noise=QUIET, initial_velocity=(2, 0, 0, 0, 0, 0), duration=1000.0
    )
    case = case.replace(initial_position=(0.0, 0.0, 10.0))
    traj = simulate.simulate(case)
    values = metrics.metrics(traj)
    assert traj.status == "complete" and values["missed_spheres"] == traj.missed_spheres >= 1
    assert "sphere(s) of acceptance missed" in traj.status_detail
    point = traj.vrp if closed_loop.is_vrp_law(law) else traj.state[:, 6:9]
    for k in np.flatnonzero(traj.reached > 0):
        leg = path.LEG_LAYOUT.split(TIGHT_MOWER.leg(int(traj.segment[k])))
        start, end = leg["start"], leg["end"]
        tangent = (end - start) / np.linalg.norm(end - start)
        distance = np.linalg.norm(point[k] - end)
        if traj.reached[k] == mission.SPHERE_SWITCH:
            assert distance <= 5.0
        else:  # outside the sphere, past the plane
            assert distance > 5.0 and tangent @ (point[k] - end) >= 0
            assert k == 0 or tangent @ (point[k - 1] - end) < 0  # it had not passed the plane one period before
    assert np.all(np.diff(traj.segment) >= 0) and traj.segment[-1] == TIGHT_MOWER.leg_count - 1


def test_a_start_far_off_the_path_still_switches():
    path = mission.WaypointPath([[0, 0, 10], [60, 0, 10], [200, 50, 10]], 5.0)
    case = scenario.Scenario("off", path=path, noise=QUIET, initial_velocity=(2, 0, 0, 0, 0, 0), duration=600.0)
    traj = simulate.simulate(case.replace(initial_position=(0.0, 100.0, 10.0)))
    assert traj.status == "complete" and traj.missed_spheres == 1 and traj.segment[-1] == 1


def test_a_trajectory_of_a_baseline_law_saves_and_loads(tmp_path):
    import dataclasses

    from vrpguide.simulation import trajectory

    traj = simulate.simulate(scenario.builtin("paper-current").replace(law="alos3d", duration=20.0), seed=2)
    assert traj.integral.shape == (traj.steps, 0) and traj.lyapunov.shape == (traj.steps, 0)
    assert traj.controller_labels[:2] == ("beta_c_hat", "alpha_c_hat") and "chi_d" not in traj.autopilot_labels
    assert {"course", "flight_path", "heading_command", "pitch_command"} <= set(traj.autopilot_labels)
    np.testing.assert_allclose(traj.errors[:, 0], 0.0)  # no particle
    traj.save(tmp_path / "run.nc")
    loaded = trajectory.Trajectory.load(tmp_path / "run.nc")
    for field in dataclasses.fields(trajectory.Trajectory):
        value, again = getattr(traj, field.name), getattr(loaded, field.name)
        if isinstance(value, np.ndarray):
            np.testing.assert_array_equal(again, value, err_msg=field.name)
        else:
            assert again == value and type(again) is type(value), field.name


@pytest.mark.parametrize("law", ["alos3d", "ilos"])
def test_the_command_line_runs_a_law_and_fails_an_incomplete_mission(law, capsys, tmp_path):
    assert cli.main(["simulate", "paper-ideal", "--guidance", law, "--duration", "30", "--json"]) == 1
    captured = capsys.readouterr()
    values = json.loads(captured.out)
    assert values["law"] == law and values["status"] == "incomplete" and values["mission_complete"] is False
    assert "did not complete its mission (incomplete)" in captured.err
    assert values["rms_along_track_m"] is None  # no particle: no along-track error
    assert set(values["window"]) == {"start_s", "body_origin", "vrp"}
    keys = {"rms_cross_track_m", "rms_vertical_track_m", "max_cross_track_m", "max_vertical_track_m", "samples"}
    assert set(values["window"]["body_origin"]) == keys and values["window"]["vrp"]["samples"] == 600
    assert cli.main(["simulate", "paper-ideal", "--guidance", law, "--no-figures", "--out", str(tmp_path)]) == 0
    written = json.loads((tmp_path / "metrics.json").read_text())
    assert written["status"] == "complete" and written["law"] == law and written["missed_spheres"] == 0
    assert "body origin" in capsys.readouterr().out
