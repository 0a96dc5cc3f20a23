"""Curved paths and quaternion attitude through the record the loop writes: the flags the loop along pieces writes,
keep_every, batches that reuse their recordings, the fused build and provenance, the sideslip-compensated law."""

import json
import math
import re

import casadi as ca
import numpy as np
import pytest

from vrpguide import cli, kinematics, vehicles
from vrpguide import status as statuses
from vrpguide.guidance import curves
from vrpguide.loop import closed_loop
from vrpguide.native import compiled, variants
from vrpguide.simulation import batch, metrics, scenario, simulate, trajectory

REMUS = vehicles.get("remus100")
needs_compiler = pytest.mark.skipif(compiled.find_compiler() is None, reason="no C compiler")


def _saturated_offset(case):
    layout = closed_loop.log_layout(case.vehicle, case.law)
    return layout.offset("autopilot") + closed_loop.autopilot_log_layout(case.vehicle, case.law).offset("saturated")


@needs_compiler
@pytest.mark.parametrize("backend", ("compiled", "vm"))
def test_the_loop_along_pieces_writes_the_flags_of_its_log_rows(backend):
    """reached and saturated, written by the loop along pieces (C and its Python twin) from each row, equal the
    log's, also in a recording that a second run reuses (a flag left by the first run would show)."""
    loop = scenario.builtin("vertical-loop")  # three pieces; the stern plane saturates in the loop
    helix = scenario.builtin("helix-descent").replace(attitude="quaternion", duration=150.0)  # the same variant
    assert loop.engine_options == helix.engine_options
    recording = simulate.Recording(simulate.engine(loop.vehicle, backend, loop.law, **loop.engine_options), loop)
    reached_at = closed_loop.log_layout(loop.vehicle, loop.law).offset("reached")
    offset = _saturated_offset(loop)
    first = None
    for case in (loop, helix):
        outcome = simulate.run_record(case, 1, recording)
        rows = recording.arrays(outcome.steps, trim=False)
        log = rows["log"]
        np.testing.assert_array_equal(rows["reached"], log[:, reached_at].astype(np.int8))
        np.testing.assert_array_equal(rows["saturated"], log[:, offset : offset + case.vehicle.input_size] > 0.5)
        if first is None:  # the whole loop: the ends of its three pieces, saturation exercised
            assert outcome.status == statuses.COMPLETE and outcome.final_leg == 2
            assert np.count_nonzero(rows["reached"] == curves.END_REACHED) == 3
            first = np.flatnonzero(rows["saturated"].any(axis=1))
            assert first.size > 0
        else:  # rows the first run saturated that this one does not
            assert outcome.steps > first.max() and not rows["saturated"][first].any(axis=1).all()


@needs_compiler
def test_the_loop_along_pieces_refuses_saturated_flags_outside_a_log_row():
    case = scenario.builtin("helix-descent").replace(duration=1.0)
    runner = simulate.engine(case.vehicle, "compiled", case.law, **case.engine_options)
    inputs = simulate.exogenous_inputs(case, 0, 1)
    log, saturated = np.zeros((1, runner.log_size)), np.zeros((1, 3), dtype=bool)
    with pytest.raises(ValueError, match="lie outside a log row"):
        runner.run(
            case.initial_state(), inputs, case.parameter_vector(), case.plant_vector(), simulate.mission_rows(case),
            False, 0, None, log, None, runner.workspace(), saturated=saturated, saturated_offset=runner.log_size - 2,
        )  # fmt: skip


def _assert_close(got, expected, where="metrics"):
    """Equal keys; counts, flags and lengths exact; floats equal to rounding (both NaN allowed)."""
    if isinstance(expected, dict):
        assert got.keys() == expected.keys(), where
        for key in expected:
            _assert_close(got[key], expected[key], f"{where}.{key}")
    elif isinstance(expected, list):
        assert len(got) == len(expected), where
        for k, (a, b) in enumerate(zip(got, expected)):
            _assert_close(a, b, f"{where}[{k}]")
    elif isinstance(expected, float):
        assert (math.isnan(got) and math.isnan(expected)) or got == pytest.approx(expected, rel=1e-12, abs=1e-15), (
            where, got, expected,
        )  # fmt: skip
    else:
        assert got == expected, where


@needs_compiler
@pytest.mark.parametrize(
    "case",
    [
        scenario.builtin("vertical-loop"),  # curves and a quaternion
        scenario.builtin("helix-descent").replace(duration=200.0),  # curves, Euler angles, stopped on the way
        scenario.builtin("paper-current").replace(attitude="quaternion", duration=200.0),  # straight legs
    ],
    ids=("vertical-loop", "helix-200s", "paper-current-quaternion"),
)
def test_keep_every_keeps_the_rows_of_the_full_variant_run_and_its_metrics(case, monkeypatch):
    """Every k-th row of the full run bit for bit, the same status and detail, the metrics over every period
    (accumulated chunk by chunk: short chunks make many of them)."""
    monkeypatch.setattr(simulate, "CHUNK", 997)
    full = simulate.simulate(case, seed=4)
    every = 7
    part = simulate.simulate(case, seed=4, keep_every=every)
    assert part.keep_every == every and part.step == full.step * every and part.state_labels == full.state_labels
    for field, value in full.arrays().items():
        kept = value if field == "final_state" else value[::every]
        np.testing.assert_array_equal(getattr(part, field), kept, err_msg=field)
    assert (part.status, part.status_detail) == (full.status, full.status_detail)
    expected, got = metrics.reference_metrics(full), metrics.metrics(part)
    expected.pop("wall_s"), got.pop("wall_s")
    assert got.pop("build") == metrics.build(full)
    _assert_close(got, expected)


@needs_compiler
def test_a_run_stopped_on_a_helix_names_where_the_particle_is():
    """The particle's arclength in the detail is the final state's: one period of u_p past the last row's, with
    or without keep_every."""
    case = scenario.builtin("helix-descent").replace(duration=100.0)
    full, part = simulate.simulate(case, seed=1), simulate.simulate(case, seed=1, keep_every=9)
    assert full.status == "incomplete" and part.status_detail == full.status_detail
    where = float(re.search(r"the particle at ([0-9.]+) of", full.status_detail).group(1))
    expected = full.varpi[-1] + case.settings.particle_speed * case.settings.step  # eq. 29 on a unit-speed piece
    assert abs(where - expected) < 1e-3 * max(1.0, expected), (where, expected)


@needs_compiler
def test_a_batch_that_reuses_its_recording_on_curves_is_the_runs_one_by_one():
    case = scenario.builtin("vertical-loop").replace(duration=60.0)
    outcome = batch.simulate_batch(case, 3, seed=7, threads=1, keep_every=5)
    for k, (row, kept) in enumerate(zip(outcome.metrics, outcome.trajectories)):
        alone = simulate.simulate(case, seed=7 + k)
        expected = metrics.metrics(alone)
        row, expected = dict(row), dict(expected)
        row.pop("wall_s"), expected.pop("wall_s")
        assert json.dumps(row) == json.dumps(expected)
        np.testing.assert_array_equal(kept.state, alone.state[::5])
        np.testing.assert_array_equal(kept.saturated, alone.saturated[::5])


@needs_compiler
def test_every_variant_engine_names_its_build():
    keys = {"backend", "library", "fused", "flags"}
    for attitude, structure in (
        (kinematics.EULER, curves.CURVES),
        (kinematics.QUATERNION, curves.STRAIGHT_LEGS),
        (kinematics.QUATERNION, curves.CURVES),
    ):
        fast = simulate.engine(REMUS, "compiled", "vrp", attitude=attitude, structure=structure)
        slow = simulate.engine(REMUS, "vm", "vrp", attitude=attitude, structure=structure)
        assert set(fast.provenance) == set(slow.provenance) == keys
        assert fast.provenance["backend"] == "compiled" and fast.provenance["library"].startswith("libvrpguide-")
        assert fast.provenance["fused"] is False and fast.provenance["flags"] == " ".join(compiled.FLAGS)
        assert slow.provenance["backend"] == "vm" and "virtual machine" in slow.provenance["library"]
    traj = simulate.simulate(scenario.builtin("helix-descent").replace(duration=5.0), seed=0)
    assert (
        metrics.metrics(traj)["build"]
        == simulate.engine(REMUS, "auto", "vrp", attitude=kinematics.EULER, structure=curves.CURVES).provenance
    )


@needs_compiler
def test_a_fused_variant_is_another_build_says_so_and_is_the_same_run_to_rounding(tmp_path):
    case = scenario.builtin("vertical-loop").replace(duration=60.0)
    default, fused = simulate.simulate(case, seed=1), simulate.simulate(case, seed=1, fused=True)
    assert not default.fused and "-ffp-contract=fast" not in default.build_flags
    assert fused.fused and "-march=native -ffp-contract=fast" in fused.build_flags and fused.library != default.library
    assert metrics.metrics(fused)["build"]["fused"] is True
    assert fused.steps == default.steps and fused.status == default.status
    np.testing.assert_allclose(fused.errors, default.errors, rtol=0, atol=1e-6)
    loaded = trajectory.Trajectory.load(fused.save(tmp_path / "fused.nc", scenario=case))
    assert (loaded.fused, loaded.build_flags, loaded.state_labels) == (True, fused.build_flags, fused.state_labels)
    with pytest.raises(ValueError, match="fused=True needs the compiled backend"):
        simulate.simulate(case, backend="vm", fused=True)


# --- the sideslip-compensated law on curves and with a quaternion ---------------------------------------------
def _quaternion_rotation(q):
    """R(q), BODY to NED, of a unit quaternion ``[eta, eps1, eps2, eps3]`` (Fossen 2021, eq. 2.72), written out."""
    eta, e1, e2, e3 = q
    return np.array(
        [
            [1 - 2 * (e2**2 + e3**2), 2 * (e1 * e2 - e3 * eta), 2 * (e1 * e3 + e2 * eta)],
            [2 * (e1 * e2 + e3 * eta), 1 - 2 * (e1**2 + e3**2), 2 * (e2 * e3 - e1 * eta)],
            [2 * (e1 * e3 - e2 * eta), 2 * (e2 * e3 + e1 * eta), 1 - 2 * (e1**2 + e2**2)],
        ]
    )


def _euler_rotation(phi, theta, psi):
    """R = Rz(psi) Ry(theta) Rx(phi), BODY to NED, written out."""
    c, s = np.cos, np.sin
    rx = np.array([[1, 0, 0], [0, c(phi), -s(phi)], [0, s(phi), c(phi)]])
    ry = np.array([[c(theta), 0, s(theta)], [0, 1, 0], [-s(theta), 0, c(theta)]])
    rz = np.array([[c(psi), -s(psi), 0], [s(psi), c(psi), 0], [0, 0, 1]])
    return rz @ ry @ rx


@pytest.mark.parametrize("attitude", kinematics.ATTITUDES)
def test_the_compensated_command_moves_the_vrp_as_lambda1_on_a_curved_piece(attitude, rng):
    """R (T_E nu_c)[1:3] = lambda_1 for any sway, heave and roll rate, nu_c's unactuated part the measured one,
    on the helix and the loop's pieces (the variant's Function); the paper's command misses it."""
    case = scenario.builtin("helix-descent")
    p = case.parameter_vector()
    vrp = np.array(case.settings.vrp)
    built = {
        law: variants.functions(variants.Variant(REMUS, law, attitude, curves.CURVES))
        for law in closed_loop.VRP_LAWS
    }  # fmt: skip
    guidance = {
        law: functions[next(n for n in functions if n.endswith("_guidance"))] for law, functions in built.items()
    }
    pieces = [*case.path.pieces(), *scenario.builtin("vertical-loop").path.pieces()]
    layout = REMUS.layout(attitude)
    pose = layout.slice("eta")
    worst, paper_misses = 0.0, []
    for k in range(60):
        piece = pieces[k % len(pieces)]
        length = float(piece[curves.PIECE_LAYOUT.slice("length")][0])
        varpi = rng.uniform(0.0, length)
        angles = rng.uniform([-0.3, -1.2, -np.pi], [0.3, 1.2, np.pi])  # steep pitch: the loop's
        nu = np.r_[rng.uniform(1.2, 2.0), rng.uniform(-0.3, 0.3, 2), rng.uniform(-0.05, 0.05, 3)]
        position = curves.piece_position(piece, np.array([varpi]))[0] + rng.normal(0.0, 2.0, 3)
        if attitude == kinematics.QUATERNION:
            q = np.array(ca.evalf(kinematics.euler_to_quaternion(*angles))).ravel()
            orientation, rotation = q, _quaternion_rotation(q)
        else:
            orientation, rotation = angles, _euler_rotation(*angles)
        y = np.zeros(layout.size)
        y[layout.slice("nu")] = nu
        y[pose] = np.r_[position, orientation]
        x = np.r_[y, varpi, rng.normal(0.0, 2.0, 3)]
        for law, misses in (("vrp_sideslip", None), ("vrp", paper_misses)):
            g = {name: np.array(v).ravel() for name, v in guidance[law](x=x, p=p, leg=piece).items()}
            moving = g["velocity"].copy()  # the actuated DOFs track the command; the others are the vehicle's
            moving[[1, 2, 3]] = nu[[1, 2, 3]]
            vrp_velocity = rotation @ (moving[0:3] + np.cross(moving[3:6], vrp))  # p_dot = R (v + omega x E)
            miss = np.abs(vrp_velocity - g["lambda1"]).max()
            if misses is None:
                worst = max(worst, miss)
                np.testing.assert_array_equal(g["velocity"][[1, 2, 3]], nu[[1, 2, 3]])  # nu_c,U = nu_U
            else:
                misses.append(miss)
    assert worst < 1e-12, worst
    assert np.median(paper_misses) > 0.05  # m/s: the sway and heave the paper's command ignores


@needs_compiler
def test_the_compensated_law_flies_the_vertical_loop_with_the_lyapunov_mismatch_gone():
    """Without measurement noise or current the actuated DOFs track (eq. 13 exact), so the mismatch
    V_dot(nu) - V_dot(nu_c) that the sway and heave leave under the paper's command nearly vanishes."""
    case = scenario.builtin("vertical-loop").replace(noise=scenario.MeasurementNoise(0.0, 0.0))
    runs = {law: simulate.simulate(case.replace(law=law), seed=3) for law in closed_loop.VRP_LAWS}
    values = {law: metrics.metrics(traj) for law, traj in runs.items()}
    for law, traj in runs.items():
        assert traj.status == "complete" and traj.law == law, traj.status_detail
        assert np.isfinite(values[law]["rms_lyapunov_mismatch_m2_s"])
    paper, compensated = values["vrp"], values["vrp_sideslip"]
    assert compensated["rms_lyapunov_mismatch_m2_s"] < 0.05 * paper["rms_lyapunov_mismatch_m2_s"]
    assert compensated["rms_cross_track_m"] < 0.5 * paper["rms_cross_track_m"]
    assert np.abs(runs["vrp"].state[:, runs["vrp"].state_labels.index("w")]).max() > 0.05  # heave: exercised


def test_the_los_laws_are_refused_on_curves_and_with_a_quaternion_naming_the_field(capsys):
    allowed = ", ".join(closed_loop.VRP_LAWS)
    for law in ("alos3d", "ilos"):
        for case in (scenario.builtin("helix-descent"), scenario.builtin("paper-ideal").replace(attitude="quaternion")):
            with pytest.raises(ValueError, match=f"law '{law}'.*needs law one of {allowed}"):
                case.replace(law=law)
        with pytest.raises(ValueError, match=f"law '{law}'.*need law one of {allowed}"):
            variants.Variant(REMUS, law, kinematics.EULER, curves.CURVES)
    assert cli.main(["simulate", "vertical-loop", "--guidance", "ilos", "--no-figures"]) == 2
    assert "law 'ilos'" in capsys.readouterr().err
