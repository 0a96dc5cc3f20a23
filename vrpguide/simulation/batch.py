"""Many runs of one scenario on every local core: :func:`simulate_batch`.

Run ``i`` of a batch with seed ``S`` is exactly ``simulate(scenario, seed=S + i)``:
its per-step inputs come from its own seed only, so results are bit-identical
whatever the number of threads.  Threads call the compiled time loop, which
releases the GIL (ctypes), so the runs spread over the cores; each thread
reuses one preallocated workspace.  A batch returns per-run metrics and, on
request, trajectories decimated by ``keep_every`` (full logs of a thousand
runs would be gigabytes), with their metrics over every period.  Each thread
runs into one recording whose memory it keeps from run to run, and the metrics
are computed in compiled code too (the GIL released), so a run holds the GIL
only for its Python glue and threads scale with the cores.

A batch can be stopped: by Ctrl-C (KeyboardInterrupt in the calling thread)
or by setting its ``stop`` event (the command line sets it on SIGINT and
SIGTERM).  No new run starts, the runs under way are abandoned at the end of
their current chunk of periods (:data:`vrpguide.simulation.simulate.CHUNK`,
well under a second), and :class:`BatchInterrupted` carries the result of
every finished run, with the unfinished seeds.
"""

import concurrent.futures
import dataclasses
import math
import os
import threading
import time

import numpy as np

from vrpguide.simulation import metrics, simulate


@dataclasses.dataclass(frozen=True)
class BatchResult:
    """Per-run metrics (and optional decimated trajectories) of the finished runs of a batch.

    ``seeds``, ``metrics`` and ``trajectories`` hold the finished runs in seed
    order; ``unfinished_seeds`` the runs a stop left undone (or not started),
    and ``interrupted`` what stopped the batch (None when every run finished).
    """

    scenario: str
    seeds: tuple
    metrics: tuple  # one metrics dict per finished run, in seed order
    trajectories: tuple  # decimated Trajectory per finished run, or () when not requested
    wall_s: float
    threads: int
    unfinished_seeds: tuple = ()
    interrupted: str | None = None

    def summary(self):
        """Aggregates over the finished runs: status counts, mean and percentiles of the RMS errors, runs per second.

        An interrupted batch says so (``interrupted``) and counts its unfinished runs.
        """
        statuses = {}
        for row in self.metrics:
            statuses[row["status"]] = statuses.get(row["status"], 0) + 1
        result = {
            "scenario": self.scenario,
            "runs": len(self.metrics),
            "unfinished_runs": len(self.unfinished_seeds),
            "interrupted": self.interrupted,
            "threads": self.threads,
            "wall_s": self.wall_s,
            "runs_per_s": len(self.metrics) / self.wall_s if self.wall_s > 0 else float("inf"),
            "status_counts": statuses,
            "steps_total": int(sum(row["steps"] for row in self.metrics)),
        }
        for key in (
            "rms_along_track_m",
            "rms_cross_track_m",
            "rms_vertical_track_m",
            "max_abs_cross_track_m",
            "max_abs_vertical_track_m",
        ):
            values = np.array([row[key] for row in self.metrics], dtype=float)
            finite = values[np.isfinite(values)]
            result[f"mean_{key}"] = float(np.mean(finite)) if finite.size else math.nan
            result[f"p95_{key}"] = float(np.percentile(finite, 95)) if finite.size else math.nan
        return result


class BatchInterrupted(KeyboardInterrupt):
    """A batch stopped before every run finished; ``result`` is the :class:`BatchResult` of the finished runs.

    A KeyboardInterrupt, so that an uncaught stop still ends a script as Ctrl-C does.
    """

    def __init__(self, result):
        super().__init__(
            f"{result.scenario} batch stopped ({result.interrupted}): {len(result.metrics)} runs finished, "
            f"{len(result.unfinished_seeds)} unfinished"
        )
        self.result = result


class _Abandoned(Exception):
    """A run left between two chunks because its batch was stopped."""


AHEAD = 4  # runs submitted per thread ahead of the running ones


class _StoppableRunner:
    """An engine whose every chunk first checks the batch's stop event (so a run is abandoned between chunks)."""

    def __init__(self, runner, stop):
        self._runner = runner
        self._stop = stop

    def __getattr__(self, name):
        return getattr(self._runner, name)

    def run(self, *args, **kwargs):
        if self._stop.is_set():
            raise _Abandoned
        return self._runner.run(*args, **kwargs)


def simulate_batch(
    scenario, runs, seed=0, threads=None, keep_every=None, backend="auto", progress=False, stop=None, fused=False
):
    """Run ``scenario`` ``runs`` times with seeds ``seed, seed + 1, ...`` on ``threads`` threads.

    Parameters
    ----------
    threads : number of threads (default: every core, ``os.cpu_count()``).
    keep_every : keep each run's trajectory decimated to every ``keep_every``-th step (None: metrics only);
        its metrics are those over every period.
    progress : a progress bar over the runs on a terminal.
    stop : a ``threading.Event``; once set, no run starts and the runs under way end at their next chunk.
    fused : run the opt-in fused-multiply-add build (not bit-identical with the default build; see
        :func:`vrpguide.simulation.simulate.engine`).

    Raises
    ------
    BatchInterrupted
        On Ctrl-C or ``stop``, after the running threads have ended (within a
        chunk of periods); its ``result`` holds every finished run.
    """
    if int(runs) < 1:
        raise ValueError(f"runs must be an integer >= 1, got {runs!r}")
    if keep_every is not None and int(keep_every) < 1:
        raise ValueError(f"keep_every must be an integer >= 1, got {keep_every!r}")
    threads = int(threads or os.cpu_count() or 1)
    stop = threading.Event() if stop is None else stop
    runner = _StoppableRunner(
        simulate.engine(scenario.vehicle, backend, scenario.law, fused, **scenario.engine_options), stop
    )
    seeds = tuple(int(seed) + k for k in range(int(runs)))
    local = threading.local()

    accumulate = simulate.accumulates(int(keep_every)) if keep_every else False

    def one(run_seed):
        if stop.is_set():
            raise _Abandoned
        if not hasattr(local, "recording"):  # one per thread, its memory kept from run to run
            local.recording = simulate.Recording(runner, scenario, int(keep_every) if accumulate else 1)
        if accumulate:  # every k-th row kept as the run goes, the metrics accumulated over every period
            kept = simulate.run_into(scenario, run_seed, local.recording)
            return metrics.metrics(kept), kept
        traj = simulate.run_into(scenario, run_seed, local.recording, trim=False)
        values = metrics.metrics(traj)
        kept = traj.decimated(int(keep_every), metrics.every_period(values)) if keep_every else None
        return values, kept

    bar = None
    if progress:
        import sys

        from tqdm import tqdm

        bar = tqdm(
            total=len(seeds),
            desc=f"{scenario.name} x{len(seeds)}",
            unit="run",
            disable=not sys.stderr.isatty(),
            leave=False,
        )
    start = time.perf_counter()
    interrupted = None
    futures = {}  # seed -> future: submitted a few runs ahead of the threads, so a stop is never behind a queue
    queue = iter(seeds)

    def top_up(pending):
        while len(pending) < AHEAD * threads and not stop.is_set():
            run_seed = next(queue, None)
            if run_seed is None:
                return
            futures[run_seed] = future = pool.submit(one, run_seed)
            pending.add(future)

    with concurrent.futures.ThreadPoolExecutor(max_workers=threads) as pool:
        pending = set()
        try:
            top_up(pending)
            while pending and not stop.is_set():
                done, pending = concurrent.futures.wait(pending, timeout=0.1, return_when="FIRST_COMPLETED")
                for future in done:
                    if future.exception() is not None and not isinstance(future.exception(), _Abandoned):
                        stop.set()  # a failed run: stop the others, then raise its error below
                    elif bar is not None:
                        bar.update(1)
                top_up(pending)
            if stop.is_set():
                interrupted = "stop requested"
        except KeyboardInterrupt:
            stop.set()
            interrupted = "KeyboardInterrupt"
        finally:
            for future in futures.values():
                future.cancel()  # the queued runs; the running ones end at their next chunk
            concurrent.futures.wait(list(futures.values()))
            if bar is not None:
                bar.close()
    wall = time.perf_counter() - start
    finished, unfinished = [], []
    for run_seed in seeds:
        future = futures.get(run_seed)
        if future is None or future.cancelled():  # never submitted, or cancelled before it started
            unfinished.append((run_seed, future))
            continue
        error = future.exception()
        if error is not None and not isinstance(error, _Abandoned):
            raise error
        (unfinished if error is not None else finished).append((run_seed, future))
    result = BatchResult(
        scenario=scenario.name,
        seeds=tuple(s for s, _ in finished),
        metrics=tuple(f.result()[0] for _, f in finished),
        trajectories=tuple(f.result()[1] for _, f in finished) if keep_every else (),
        wall_s=wall,
        threads=threads,
        unfinished_seeds=tuple(s for s, _ in unfinished),
        interrupted=interrupted,
    )
    if interrupted is not None:
        raise BatchInterrupted(result)
    return result
