"""Stopping a batch: SIGINT, SIGTERM, Ctrl-C and a stop event end it early and keep every finished run."""

import json
import os
import pathlib
import signal
import subprocess
import sys
import threading

import pytest

from vrpguide.simulation import batch, metrics, scenario, simulate

ROOT = pathlib.Path(__file__).resolve().parent.parent
RUNS = 1000  # about 20 s of work: a stop a second in leaves most of them unfinished


def _wait_for_line(stream, start):
    lines = []
    for line in stream:
        lines.append(line)
        if line.startswith(start):
            return lines
    raise AssertionError(f"no line starting with {start!r}: {lines}")


@pytest.mark.parametrize("number", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_stops_a_cli_batch_writes_the_finished_runs_and_exits_130(tmp_path, number):
    """The reproducer: `timeout -s INT 5 vrpguide simulate mss-remus100 --runs 1000 --out b` ran every run first."""
    out = tmp_path / "b"
    case = scenario.builtin("mss-remus100")
    simulate.engine(case.vehicle, "auto", case.law)  # the library built (and cached) before: the test is of the batch
    command = [sys.executable, "-m", "vrpguide", "simulate", "mss-remus100", "--runs", str(RUNS), "--out", str(out)]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    child = subprocess.Popen(
        command + ["--json"], cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        _wait_for_line(child.stderr, f"vrpguide: {RUNS} runs of mss-remus100")
        threading.Event().wait(1.0)  # let some runs finish
        child.send_signal(number)
        stdout, stderr = child.communicate(timeout=120)
    finally:
        child.kill()
    assert child.returncode == 130, stderr
    assert f"interrupted by {number.name}" in stderr
    written = json.loads((out / "batch_metrics.json").read_text())
    summary, rows = written["summary"], written["runs"]
    assert summary["interrupted"] == number.name
    assert summary["runs"] == len(rows) and summary["runs"] + summary["unfinished_runs"] == RUNS
    assert summary["unfinished_runs"] > 0 and summary["runs"] > 0
    assert json.loads(stdout)["unfinished_runs"] == summary["unfinished_runs"]
    seeds = [row["seed"] for row in rows]
    assert seeds == sorted(set(seeds)) and all(0 <= s < RUNS for s in seeds)
    assert all(row["status"] == "complete" for row in rows)


SCRIPT = """
import signal
import sys
signal.signal(signal.SIGINT, signal.default_int_handler)  # Ctrl-C raises, even if this process inherited it ignored
from vrpguide.simulation import batch, scenario, simulate
case = scenario.builtin("mss-remus100")
simulate.engine(case.vehicle, "auto", case.law)  # built (or loaded) before the signal: the test is of the batch
print("started", file=sys.stderr, flush=True)
try:
    batch.simulate_batch(case, {runs})
    print("finished")
except batch.BatchInterrupted as stopped:
    result = stopped.result
    print("interrupted", result.interrupted, len(result.metrics), len(result.unfinished_seeds))
"""


def test_ctrl_c_in_a_script_stops_simulate_batch_with_the_finished_runs():
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    child = subprocess.Popen(
        [sys.executable, "-c", SCRIPT.format(runs=RUNS)],
        cwd=ROOT,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        _wait_for_line(child.stderr, "started")
        threading.Event().wait(1.0)  # past the import, into the batch
        child.send_signal(signal.SIGINT)
        stdout, stderr = child.communicate(timeout=120)
    finally:
        child.kill()
    assert child.returncode == 0, stderr
    word, reason, finished, unfinished = stdout.split()
    assert (word, reason) == ("interrupted", "KeyboardInterrupt")
    assert int(finished) + int(unfinished) == RUNS and int(unfinished) > 0


@pytest.fixture
def short_case():
    return scenario.builtin("paper-current").replace(duration=20.0)


def test_a_stop_event_keeps_exactly_the_finished_runs(short_case, monkeypatch):
    stop = threading.Event()
    calls = []
    original = metrics.metrics

    def metrics_then_stop(traj, *args, **kwargs):
        calls.append(traj.seed)
        if len(calls) == 3:
            stop.set()  # after the third run: no further run may start
        return original(traj, *args, **kwargs)

    monkeypatch.setattr(metrics, "metrics", metrics_then_stop)
    with pytest.raises(batch.BatchInterrupted) as stopped:
        batch.simulate_batch(short_case, 8, seed=10, threads=1, stop=stop)
    result = stopped.value.result
    assert result.seeds == (10, 11, 12) and result.unfinished_seeds == tuple(range(13, 18))
    assert result.interrupted == "stop requested"
    summary = result.summary()
    assert summary["runs"] == 3 and summary["unfinished_runs"] == 5
    for seed, row in zip(result.seeds, result.metrics):  # each kept run is the single run of its seed
        alone = original(simulate.simulate(short_case, seed=seed))
        assert row["rms_cross_track_m"] == alone["rms_cross_track_m"] and row["steps"] == alone["steps"]


def test_a_stop_before_the_start_runs_nothing(short_case):
    stop = threading.Event()
    stop.set()
    with pytest.raises(batch.BatchInterrupted) as stopped:
        batch.simulate_batch(short_case, 4, stop=stop)
    result = stopped.value.result
    assert result.metrics == () and result.unfinished_seeds == (0, 1, 2, 3)
    summary = result.summary()
    assert summary["runs"] == 0 and summary["status_counts"] == {}
    assert summary["mean_rms_cross_track_m"] != summary["mean_rms_cross_track_m"]  # NaN: no run to average


def test_a_failing_run_stops_the_batch_and_raises_its_error(short_case, monkeypatch):
    calls = []

    def failing(traj, *args, **kwargs):
        calls.append(traj.seed)
        raise ArithmeticError(f"run {traj.seed} failed")

    monkeypatch.setattr(metrics, "metrics", failing)
    with pytest.raises(ArithmeticError, match="failed"):
        batch.simulate_batch(short_case, 50, threads=1)
    assert len(calls) < 50  # the queued runs did not all run first


def test_a_run_is_abandoned_between_chunks(short_case, monkeypatch):
    """A stop set during a run ends it at its next chunk of periods, before the run's end."""
    monkeypatch.setattr(simulate, "CHUNK", 50)
    stop = threading.Event()
    engine = simulate.engine(short_case.vehicle)
    chunks = []

    class CountingEngine:
        def __getattr__(self, name):
            return getattr(engine, name)

        def run(self, *args, **kwargs):
            chunks.append(1)
            if len(chunks) == 2:
                stop.set()
            return engine.run(*args, **kwargs)

    monkeypatch.setattr(simulate, "engine", lambda vehicle, backend="auto", law="vrp", fused=False: CountingEngine())
    with pytest.raises(batch.BatchInterrupted) as stopped:
        batch.simulate_batch(short_case, 3, threads=1, stop=stop)
    assert len(chunks) == 2  # 400 periods in chunks of 50: the run stopped after its second chunk
    assert stopped.value.result.unfinished_seeds == (0, 1, 2)
