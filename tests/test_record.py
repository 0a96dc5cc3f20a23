"""A run's record: the loop's own memory (no copies), grown with the run, decimated on request; metrics in C."""

import dataclasses
import json
import math
import tracemalloc

import numpy as np
import pytest

from vrpguide.loop import closed_loop
from vrpguide.native import compiled, run_kernels
from vrpguide.simulation import metrics, metrics_kernel, record, scenario, simulate

requires_compiler = pytest.mark.skipif(compiled.find_compiler() is None, reason="no C compiler")


def _bases(traj):
    """The distinct memory blocks (mappings) under the record's arrays."""
    blocks = {}
    for value in traj.arrays().values():
        base = value
        while isinstance(base, np.ndarray) and base.base is not None:
            base = base.base
        if not isinstance(base, np.ndarray):
            blocks[id(base)] = base
    return list(blocks.values())


def test_rows_grow_keep_their_rows_and_trim_to_the_rows_used():
    rows = record.Rows(3)
    rows.reserve(10)
    rows.rows(0, 10)[:] = np.arange(30.0).reshape(10, 3)
    rows.reserve(100_000)  # grows (remapped or copied): the rows written stay
    rows.rows(10, 12)[:] = -1.0
    assert rows.capacity >= 100_000
    out = rows.array(12)
    np.testing.assert_array_equal(out[:10], np.arange(30.0).reshape(10, 3))
    np.testing.assert_array_equal(out[10:], -1.0)
    assert not out.flags.writeable and len(_root(out)) == 12 * 3 * 8  # the mapping trimmed to the rows used
    with pytest.raises(ValueError, match="outside the"):
        record.Rows(2).rows(0, 1)


def _root(array):
    while isinstance(array, np.ndarray) and array.base is not None:
        array = array.base
    return array


@requires_compiler
def test_the_record_views_the_memory_the_loop_wrote_read_only():
    traj = simulate.simulate(scenario.builtin("paper-current").replace(duration=60.0), seed=3)
    blocks = _bases(traj)
    # states, log, legs, inputs, reached, saturated: the six mappings the loop and the input stream wrote,
    # under every array but time and final_state (computed)
    assert len(blocks) == 6
    log_bytes = traj.steps * closed_loop.log_layout(traj_vehicle(traj)).size * 8
    assert any(len(block) == log_bytes for block in blocks), [len(b) for b in blocks]
    for name, value in traj.arrays().items():
        assert not value.flags.writeable, name
        if value.size:
            with pytest.raises(ValueError, match="read-only"):
                value[(0,) * value.ndim] = 0


def traj_vehicle(traj):
    from vrpguide import vehicles

    return vehicles.get(traj.vehicle)


@requires_compiler
def test_a_long_limit_that_ends_early_reserves_only_what_the_run_used():
    """The reproducer of issue 10: memory followed the time limit (1.06 KB per step of the limit)."""
    case = scenario.builtin("paper-ideal").replace(duration=100_000.0)  # 2,000,000 steps; the mission: ~12,300
    simulate.simulate(case.replace(duration=10.0))  # the library loaded first
    tracemalloc.start()
    traj = simulate.simulate(case, seed=1)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert traj.status == "complete" and traj.steps < 13_000
    runner = simulate.engine(case.vehicle)
    # A period's row: state, log, leg and inputs (8 bytes each), reached (1 byte), saturated (1 byte per input).
    row_bytes = 8 * (runner.state_size + runner.log_size + 1 + closed_loop.INPUT_LAYOUT.size) + 1 + 3
    reserved = sum(len(block) for block in _bases(traj))
    assert reserved == traj.steps * row_bytes, (reserved, traj.steps * row_bytes)
    # Python-side allocations (inputs drawn piece by piece, the record's small arrays): nowhere near 2e6 steps
    # x 9 inputs x 8 bytes = 144 MB.
    assert peak < 8e6, peak


@requires_compiler
@pytest.mark.parametrize(
    ("name", "law"), [("paper-current", "vrp"), ("mss-remus100", "alos3d"), ("npsauv-survey", "vrp")]
)
def test_keep_every_keeps_the_rows_of_the_full_run_and_its_metrics_over_every_period(name, law):
    case = scenario.builtin(name).replace(law=law, duration=900.0)
    full = simulate.simulate(case, seed=2)
    every = 7
    part = simulate.simulate(case, seed=2, keep_every=every)
    assert part.keep_every == every and part.step == full.step * every
    for field, value in full.arrays().items():  # bit for bit the full run's rows 0, k, 2k, ...
        kept = value if field == "final_state" else value[::every]
        np.testing.assert_array_equal(getattr(part, field), kept, err_msg=field)
        assert getattr(part, field).dtype == value.dtype, field
    assert (part.status, part.status_detail, part.missed_spheres) == (
        full.status,
        full.status_detail,
        full.missed_spheres,
    )
    expected, got = metrics.reference_metrics(full), metrics.metrics(part)
    for key in ("wall_s",):
        expected.pop(key), got.pop(key)
    assert got.pop("build") == metrics.build(full)
    _assert_close(got, expected)
    # The decimated record of the full run carries the same every-period metrics (the full run's, exactly).
    again = metrics.metrics(full.decimated(every))
    again.pop("wall_s"), again.pop("build")
    assert json.dumps(again) == json.dumps(expected)


def _assert_close(got, expected, where="metrics"):
    """Equal keys; counts, flags and lists' lengths exact; floats equal to rounding (both NaN allowed)."""
    assert type(got) is type(expected) or {type(got), type(expected)} <= {int, float}, where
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


def test_keep_every_is_checked():
    case = scenario.builtin("paper-ideal").replace(duration=1.0)
    for bad in (0, -3, 1.5, True):
        with pytest.raises(ValueError, match="keep_every must be an integer >= 1"):
            simulate.simulate(case, keep_every=bad)


def _identical(a, b, where="metrics"):
    """Equal as JSON values of the same types (a numpy scalar is not a float), every float bit for bit."""
    if isinstance(b, dict):
        assert a.keys() == b.keys(), where
        for key in b:
            _identical(a[key], b[key], f"{where}.{key}")
    elif isinstance(b, list):
        assert len(a) == len(b), where
        for k, (x, y) in enumerate(zip(a, b)):
            _identical(x, y, f"{where}[{k}]")
    elif isinstance(b, float):
        assert type(a) is type(b) and (np.float64(a).tobytes() == np.float64(b).tobytes() or (a != a and b != b)), (
            where, a, b,
        )  # fmt: skip
    else:
        assert type(a) is type(b) and a == b, where


@requires_compiler
@pytest.mark.parametrize(
    ("name", "law"),
    [
        ("paper-current", "vrp"),
        ("paper-ideal", "vrp_sideslip"),
        ("mss-remus100", "alos3d"),
        ("mss-remus100", "ilos"),
        ("npsauv-survey", "vrp"),
        ("paper-steep-dive", "vrp"),
    ],
)
def test_the_compiled_metrics_are_numpys_bit_for_bit(name, law):
    """Every sum NumPy's pairwise sum of the same values: the compiled kernel against the NumPy definition."""
    assert metrics_kernel.kernel() is not None
    traj = simulate.simulate(scenario.builtin(name).replace(law=law), seed=1)
    for record_ in (traj, dataclasses.replace(traj.decimated(13), every_period_metrics="")):
        got = metrics.metrics(record_)
        got.pop("build")
        _identical(got, metrics.reference_metrics(record_))
        for start in (0.0, 333.3):
            got = metrics.metrics(record_, settle_time=45.0, threshold=0.5, start=start)
            got.pop("build")
            _identical(got, metrics.reference_metrics(record_, settle_time=45.0, threshold=0.5, start=start))


@requires_compiler
def test_the_compiled_metrics_of_edge_cases_are_numpys(rng):
    base = simulate.simulate(scenario.builtin("paper-ideal").replace(duration=30.0), seed=1)
    n = base.steps
    cases = {
        "one row": {name: v[:1] for name, v in base.arrays().items() if name != "final_state"},
        "empty": {name: v[:0] for name, v in base.arrays().items() if name != "final_state"},
        # NaN propagates through the maxima and sums; ties of the distance with the threshold
        "nan": {"errors": np.where(np.arange(n)[:, None] == 77, np.nan, base.errors)},
        "on the threshold": {
            "errors": np.tile([0.0, 0.15, 0.2], (n, 1)),
            "body_errors": np.tile([0.0, 0.15, 0.2], (n, 1)),
        },  # fmt: skip
        "segments": {"segment": (np.arange(n) // 37) % 3},  # ranges that come back to a segment
        "random": {"errors": rng.normal(size=(n, 3)), "applied": rng.normal(size=(n, 3)) * [0.3, 0.3, 1000.0]},
    }
    for label, fields in cases.items():
        traj = dataclasses.replace(base, **fields)
        got = metrics.metrics(traj)
        got.pop("build")
        _identical(got, metrics.reference_metrics(traj), label)


@requires_compiler
def test_the_loop_writes_the_flags_of_its_log_rows():
    """reached and saturated, written by the C loop (and its Python twin) from each row, equal the log's."""
    case = scenario.builtin("paper-ideal").replace(
        initial_velocity=(0.0,) * 6, duration=200.0
    )  # saturates at the start, reaches waypoints
    layout = closed_loop.log_layout(case.vehicle)
    offset = layout.offset("autopilot") + closed_loop.autopilot_log_layout(case.vehicle).offset("saturated")
    for backend in ("compiled", "vm"):
        runner = simulate.engine(case.vehicle, backend)
        steps = 400 if backend == "vm" else case.steps
        inputs = simulate.exogenous_inputs(case, 0, steps)
        log = np.zeros((steps, runner.log_size))
        reached = np.full(steps, -5, dtype=np.int8)
        saturated = np.zeros((steps, 3), dtype=bool)
        chunk = runner.run(
            case.initial_state(), inputs, case.parameter_vector(), case.plant_vector(),
            np.ascontiguousarray(case.path.waypoints), False, 0, None, log, None, runner.workspace(),
            reached=reached, saturated=saturated, saturated_offset=offset,
        )  # fmt: skip
        done = chunk.steps
        np.testing.assert_array_equal(reached[:done], log[:done, layout.offset("reached")].astype(np.int8))
        np.testing.assert_array_equal(saturated[:done], log[:done, offset : offset + 3] > 0.5)
        assert saturated[:done].any()
        if backend == "compiled":
            assert (reached[:done] > 0).any()
            with pytest.raises(ValueError, match="lie outside a log row"):
                runner.run(
                    case.initial_state(), inputs[:1], case.parameter_vector(), case.plant_vector(),
                    np.ascontiguousarray(case.path.waypoints), False, 0, None, log[:1], None, runner.workspace(),
                    saturated=saturated[:1], saturated_offset=runner.log_size - 2,
                )  # fmt: skip


@requires_compiler
def test_a_fused_run_says_so_and_the_default_run_does_not(tmp_path):
    case = scenario.builtin("paper-current").replace(duration=30.0)
    default, fused = simulate.simulate(case, seed=1), simulate.simulate(case, seed=1, fused=True)
    assert (default.backend, default.fused) == ("compiled", False) and "-ffp-contract=fast" not in default.build_flags
    assert fused.fused and "-march=native -ffp-contract=fast" in fused.build_flags and fused.library != default.library
    assert metrics.metrics(fused)["build"] == {
        "backend": "compiled", "library": fused.library, "fused": True, "flags": fused.build_flags,
    }  # fmt: skip
    np.testing.assert_allclose(fused.errors, default.errors, rtol=0, atol=1e-6)  # the same run, to rounding
    loaded = type(fused).load(fused.save(tmp_path / "fused.nc", scenario=case))
    assert (loaded.fused, loaded.build_flags, loaded.library) == (True, fused.build_flags, fused.library)
    vm = simulate.simulate(case, seed=1, backend="vm")
    assert vm.backend == "vm" and not vm.fused and "virtual machine" in vm.library
    with pytest.raises(ValueError, match="fused=True needs the compiled backend"):
        simulate.simulate(case, backend="vm", fused=True)


@requires_compiler
def test_the_command_line_keeps_every_kth_row_and_names_the_fused_build(tmp_path, capsys):
    from vrpguide import cli
    from vrpguide.simulation import trajectory

    out = tmp_path / "run"
    assert cli.main(["simulate", "paper-current", "--duration", "60", "--keep-every", "20", "--out", str(out),
                     "--no-figures", "--json", "--fused"]) == 1  # fmt: skip
    values = json.loads(capsys.readouterr().out)
    traj = trajectory.Trajectory.load(out / "trajectory.nc")
    assert traj.keep_every == 20 and traj.steps == 60 and values["steps"] == 1200  # rows kept, periods run
    assert values["build"]["fused"] is True and json.loads((out / "metrics.json").read_text()) == values
    assert cli.main(["simulate", "paper-current", "--keep-every", "0"]) == 2
    assert "--keep-every must be > 0" in capsys.readouterr().err
    assert cli.main(["simulate", "paper-current", "--backend", "vm", "--fused"]) == 2
    assert "--fused needs the compiled backend" in capsys.readouterr().err


def _short(name="paper-current", duration=120.0):
    return scenario.builtin(name).replace(duration=duration)


@requires_compiler
def test_keep_every_without_the_metrics_kernel_records_every_period_and_keeps_the_same_rows(monkeypatch):
    case = _short()
    full = simulate.simulate(case, seed=3)
    monkeypatch.setattr(metrics_kernel, "kernel", lambda: None)
    kept = simulate.simulate(case, seed=3, keep_every=7)
    for name, array in full.arrays().items():
        expected = array if name == "final_state" else array[::7]
        np.testing.assert_array_equal(kept.arrays()[name], expected, err_msg=name)
    _identical(_without_wall(metrics.metrics(kept)), _without_wall(metrics.reference_metrics(full)))


@requires_compiler
def test_a_batch_keeping_every_kth_row_accumulates_like_simulate_and_keeps_the_full_runs_rows():
    from vrpguide.simulation import batch

    case = _short(duration=150.0)  # past the 90 s of settling: the settled statistics are numbers
    outcome = batch.simulate_batch(case, 3, seed=5, threads=2, keep_every=4)
    for k, traj in enumerate(outcome.trajectories):
        alone = simulate.simulate(case, seed=5 + k, keep_every=4)
        full = simulate.simulate(case, seed=5 + k)
        for name, array in full.arrays().items():
            expected = array if name == "final_state" else array[::4]
            np.testing.assert_array_equal(traj.arrays()[name], expected, err_msg=name)
        _identical(_without_wall(outcome.metrics[k]), _without_wall(metrics.metrics(alone)))
        reference = metrics.reference_metrics(full)
        for key in ("rms_cross_track_m", "settled_rms_vertical_track_m", "steps", "saturated_rudder_s"):
            assert math.isfinite(reference[key]) and outcome.metrics[k][key] == pytest.approx(reference[key], rel=1e-12)


def _without_wall(values):
    return {key: value for key, value in values.items() if key not in ("wall_s", "build")}


KERNEL_SCRIPT = """
import sys, threading
from vrpguide.simulation import metrics_kernel
handles = []
threads = [threading.Thread(target=lambda: handles.append(metrics_kernel.kernel())) for _ in range(8)]
for thread in threads:
    thread.start()
for thread in threads:
    thread.join()
print(len(handles), sum(handle is not None for handle in handles), len({id(handle) for handle in handles}))
"""


@requires_compiler
@pytest.mark.parametrize("cache", ["fresh", "unusable"])
def test_the_metrics_kernel_is_built_once_for_many_threads_and_without_a_usable_cache(tmp_path, cache):
    import os
    import pathlib
    import subprocess
    import sys

    root = pathlib.Path(__file__).resolve().parents[1]
    folder = tmp_path / "cache" if cache == "fresh" else tmp_path / "a-file"
    if cache == "unusable":
        folder.write_text("not a folder")
    env = dict(os.environ, PYTHONPATH=str(root), VRPGUIDE_BUILD_DIR=str(folder))
    result = subprocess.run([sys.executable, "-c", KERNEL_SCRIPT], env=env, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["8", "8", "1"]
    assert result.stderr.count("compiling the run kernels") == 1, result.stderr
    if cache == "unusable":
        assert "private temporary folder" in result.stderr


def test_an_unpickled_or_copied_trajectory_is_read_only():
    import copy
    import pickle

    traj = simulate.simulate(_short(duration=5.0), seed=0)
    for other in (pickle.loads(pickle.dumps(traj)), copy.deepcopy(traj)):
        arrays = other.arrays()
        assert arrays and not any(array.flags.writeable for array in arrays.values())
        np.testing.assert_array_equal(other.state, traj.state)
        with pytest.raises(ValueError):
            other.errors[0, 0] = 1.0


def test_the_metrics_kernel_is_built_once_when_threads_ask_at_once(monkeypatch):
    """A batch's threads on a cold cache ask for the kernel together: one build, not one per thread."""
    import threading
    import time

    builds = []

    def slow_build(*args, **kwargs):
        builds.append(threading.get_ident())
        time.sleep(0.2)
        raise compiled.BuildError("no build in this test")

    monkeypatch.setattr(compiled, "build", slow_build)
    run_kernels._configured.cache_clear()
    run_kernels._library.cache_clear()
    try:
        threads = [threading.Thread(target=metrics_kernel.kernel) for _ in range(4)]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
        assert len(builds) == 1 and metrics_kernel.kernel() is None
    finally:
        run_kernels._configured.cache_clear()  # the next caller builds (or finds) the real kernel
        run_kernels._library.cache_clear()


def test_the_memory_of_a_gone_record_is_written_by_the_next_run_and_a_kept_view_is_never_handed_out():
    case = _short(duration=120.0)
    first = simulate.simulate(case, seed=3)
    expected = {name: np.array(array) for name, array in first.arrays().items()}
    kept = first.state[::7]  # a view: its mapping must stay this view's
    kept_values = np.array(kept)
    before = record.SPARES.nbytes
    del first
    spare = record.SPARES.nbytes
    assert spare > before  # every mapping but the viewed one is spare now
    again = simulate.simulate(case, seed=3)  # into the spare memory
    assert record.SPARES.nbytes < spare
    for name, array in again.arrays().items():
        np.testing.assert_array_equal(array, expected[name])
    other = simulate.simulate(case, seed=4)
    np.testing.assert_array_equal(kept, kept_values)  # never written by the later runs
    assert not np.array_equal(other.state, again.state)


def test_spare_mappings_stay_within_their_limit_and_refuse_memory_still_viewed():
    import mmap

    small = record.SPARE_SMALLEST
    spares = record.SpareMappings(limit=3 * small)
    memories = [mmap.mmap(-1, 2 * small) for _ in range(2)]
    spares.give(memories[0], 8)
    spares.give(memories[1], 8)  # beyond the limit: unmapped
    assert spares.nbytes == 2 * small and memories[1].closed
    viewed = mmap.mmap(-1, small)
    view = np.frombuffer(viewed, np.uint8)
    spares.give(viewed, 8)  # still viewed: left alone, neither kept nor unmapped
    assert spares.nbytes == 2 * small and not viewed.closed and view[0] == 0
    assert spares.take(small // 4, 16) is None  # another width, more than twice the size asked for
    assert spares.take(small // 4, 8) is None  # its own width, but more than four times the size asked for
    assert spares.take(4 * small, 8) is memories[0] and spares.nbytes == 0  # its own width, shorter: grown by Rows
    spares.give(mmap.mmap(-1, small - 1), 8)  # too small to keep
    assert spares.nbytes == 0


def test_a_run_shorter_than_a_chunk_writes_its_arrays_into_the_memory_of_the_same_arrays_before(monkeypatch):
    case = _short(duration=700.0)  # the mission ends before the time limit, a chunk is longer than the run
    simulate.simulate(case, seed=1)  # its record gone at once: spare
    fresh = []
    making = record._mapping
    monkeypatch.setattr(record, "_mapping", lambda size: fresh.append(size) or making(size))
    taken = []
    taking = record.SPARES.take
    monkeypatch.setattr(record.SPARES, "take", lambda size, width: taken.append(width) or taking(size, width))
    simulate.simulate(case, seed=1)
    runner = simulate.engine(case.vehicle, "auto", case.law, **case.engine_options)
    assert all(size < record.SPARE_SMALLEST for size in fresh), fresh  # only the small arrays mapped afresh
    assert 8 * runner.log_size in taken and 8 * runner.state_size in taken


def test_a_copied_or_unpickled_scenario_makes_its_own_read_only_run_arrays():
    import copy
    import pickle

    case = _short(duration=10.0)
    arrays = case.run_arguments
    for other in (pickle.loads(pickle.dumps(case)), copy.deepcopy(case), copy.copy(case)):
        assert "run_arguments" not in other.__dict__
        made = other.run_arguments
        assert made is not arrays and not any(array.flags.writeable for array in vars(made).values())
        for name, array in vars(made).items():
            np.testing.assert_array_equal(array, getattr(arrays, name))
