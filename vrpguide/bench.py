"""``vrpguide bench``: the speed of the compiled closed loop, measured in one run (a benchmark, not a test).

Reported (keys of :func:`run`):

* ``compiled_us_per_step``: one closed-loop period in the compiled time loop
  (``vrpguide_simulate``, no Python per step), best of three;
* ``compiled_call_us_per_step``: the compiled step called once per period
  from Python through ctypes into preallocated buffers;
* ``vm_us_per_step``: the same step in the CasADi virtual machine, called
  through ``Function.buffer()`` into preallocated buffers;
* ``vm_over_compiled``: their ratio;
* ``paper_run_wall_s``: a 1400 s run at h = 0.05 s (28,000 periods) through
  :func:`vrpguide.simulation.simulate.simulate`, logging into numpy, best of
  three (the run's ``wall_s``: its inputs and the time loop; the record's
  assembly after it is not included);
* ``paper_run_c_loop_s``, ``paper_run_over_c_loop``: the compiled time loop
  alone over the same 28,000 periods (inputs made beforehand, preallocated
  record), best of three, measured alternately with the run; and the run's
  time over it (what the run adds to the C loop: its inputs, the record);
* ``batch_runs``, ``batch_wall_s``, ``batch_runs_per_s``: ``mss-remus100`` to
  its path's end, ``batch_runs`` times on every core;
* ``batch_single_runs_per_s``, ``batch_speedup``, ``batch_serial_share``: 100
  runs (at most ``batch_runs``) of the same scenario on one thread and on
  every core, alternately, five times; the best one-thread throughput, the
  best all-thread throughput over it, and the share
  ``s`` of a run that does not run in parallel, from Amdahl's law
  ``speedup = 1 / (s + (1 - s) / n)`` with ``n`` the threads
  (``s = (n / speedup - 1) / (n - 1)``; 0 when the batch scales perfectly,
  slightly negative when the measured speedup exceeds ``n`` by noise);
* ``c_loop_thread_speedup``: the compiled time loop alone (no Python, no
  interpreter lock: 20,000 periods, 10 times per thread) on every core over
  one, measured alternately, best of three: what this machine's cores give
  work that shares nothing, the ceiling of ``batch_speedup`` here;
* ``compiled_cpu_us_per_step``, ``floor_us_per_step``, ``compiled_over_floor``,
  ``critical_path_us``: the period in the thread's CPU time, its arithmetic
  floor (:mod:`vrpguide.floor`: the step's operations times this core's
  throughput of each kind) and the measured period over it (the best of seven
  rounds each, the period measured between the cost rounds, both in the
  thread's CPU time, see :func:`_floor_section`), and the step's longest
  chain of dependent operations (a strict lower bound); the same for the
  NPS AUV (``npsauv_...``, on ``npsauv-survey``), and under ``floor`` the
  operation counts, the floor by kind and the cost of each kind (ns);
* ``library``: the provenance of the measured build (file, ``fused``, flags);
  with ``fused=True`` also ``fused_us_per_step`` and ``npsauv_fused_us_per_step``,
  the opt-in fused-multiply-add build (``compiled.FUSED_FLAGS``), measured
  alternately with the default build (``default_alternate_us_per_step``), in
  the thread's CPU time like the floor, and ``fused_library``.
"""

import os
import platform
import statistics
import threading
import time

import numpy as np

from vrpguide import floor
from vrpguide.guidance import mission
from vrpguide.native import compiled, registry
from vrpguide.simulation import batch, scenario, simulate

PAPER_RUN_SECONDS = 1400.0


def _long_run_scenario():
    """mss-remus100 as MSS runs it: on along the last leg's extension after the last waypoint, for 1400 s."""
    base = scenario.builtin("mss-remus100")
    route = mission.WaypointPath(base.path.waypoints, base.path.acceptance_radius, finish="continue")
    return base.replace(path=route, duration=PAPER_RUN_SECONDS)


def _best(measure, repeats):
    return min(measure() for _ in range(repeats))


def _driver_us_per_step(runner, case, steps, repeats=3, clock=time.perf_counter):
    workspace = simulate.Workspace(runner, steps)
    inputs = simulate.exogenous_inputs(case, 0, steps)
    arguments = case.run_arguments

    def measure():
        start = clock()
        chunk = runner.run(
            arguments.initial_state,
            inputs,
            arguments.parameters,
            arguments.plant,
            arguments.mission,
            case.path.finish == "continue",
            0,
            workspace.states,
            workspace.log,
            workspace.legs,
            workspace.buffers,
        )
        return (clock() - start) / chunk.steps * 1e6

    return _best(measure, repeats)


def _compiled_call_us_per_step(library, case, steps):
    function = library[registry.step_name(case.vehicle)]
    inputs = simulate.exogenous_inputs(case, 0, steps)
    x, p, leg, plant = case.initial_state(), case.parameter_vector(), case.path.leg(0), case.plant_vector()
    u, x_next, log = np.zeros(inputs.shape[1]), np.zeros(x.size), np.zeros(function.shape_out[1][0])
    evaluate = function.bind([x, u, p, leg, plant], [x_next, log])
    start = time.perf_counter()
    for k in range(steps):
        u[:] = inputs[k]
        evaluate()
        x[:] = x_next
    return (time.perf_counter() - start) / steps * 1e6


def _floor_section(cases, libraries, steps):
    """``{"costs_ns", <vehicle>: {counts, floor, measured}}`` and the headline keys of :func:`run`.

    The operation costs and the periods (2000 and 1000 periods) are measured in
    interleaved rounds of about 2 ms each, in the thread's CPU time; the ratio
    is of the best of each (see :mod:`vrpguide.floor`).
    """
    periods = {case.vehicle.name: [] for case in cases}

    def measure_periods():
        for case in cases:
            runner = libraries[case.vehicle.name].driver
            period = _driver_us_per_step(runner, case, steps[case.vehicle.name], repeats=1, clock=time.thread_time)
            periods[case.vehicle.name].append(period)

    costs = floor.operation_costs(between=measure_periods)
    section, headline = {"costs_ns": costs}, {}
    for case in cases:
        vehicle = case.vehicle
        counts = floor.operation_counts(registry.functions(vehicle)[registry.step_name(vehicle)])
        estimate = floor.floor_estimate(counts, costs)
        estimate["critical_path_us"] = floor.critical_path_us(
            registry.functions(vehicle)[registry.step_name(vehicle)], costs
        )
        measured = min(periods[vehicle.name])
        section[vehicle.name] = {
            "operation_counts": counts,
            **estimate,
            "measured_us": measured,
            "measured_median_us": statistics.median(periods[vehicle.name]),
        }
        key = "" if vehicle.name == "remus100" else f"{vehicle.name}_"
        headline[f"{key}compiled_cpu_us_per_step"] = measured
        headline[f"{key}floor_us_per_step"] = estimate["floor_us"]
        headline[f"{key}critical_path_us"] = estimate["critical_path_us"]
        headline[f"{key}compiled_over_floor"] = measured / estimate["floor_us"]
    return section, headline


def _fused_periods(cases, libraries, steps, repeats=7):
    """Best periods (us, thread CPU time) of the default and the fused build of each case, measured alternately."""
    samples = {}
    for _ in range(repeats):
        for case in cases:
            for fused in (False, True):
                runner = libraries[case.vehicle.name, fused].driver
                sample = _driver_us_per_step(runner, case, steps[case.vehicle.name], repeats=1, clock=time.thread_time)
                samples.setdefault((case.vehicle.name, fused), []).append(sample)
    return {key: min(values) for key, values in samples.items()}


def run(batch_runs=1000, progress=False, fused=False):
    """Measure everything in one run; returns a JSON-ready dict (see the module docstring)."""
    case = _long_run_scenario()
    library = compiled.default_library(case.vehicle)
    result = {
        "machine": platform.machine(),
        "cpus": os.cpu_count(),
        "python": platform.python_version(),
        "compiler": compiled._compiler_identity(compiled.find_compiler()) if library else None,
    }
    vm = simulate.engine(case.vehicle, "vm")
    result["vm_us_per_step"] = _driver_us_per_step(vm, case, 2000, repeats=2)
    if library is None:
        result["note"] = "no C compiler: only the virtual machine was measured"
        return result
    result["library"] = library.provenance()
    result["compiled_us_per_step"] = _driver_us_per_step(library.driver, case, 20000)
    nps = scenario.builtin("npsauv-survey")
    nps_library = compiled.default_library(nps.vehicle)
    result["npsauv_compiled_us_per_step"] = _driver_us_per_step(nps_library.driver, nps, 10000)
    result["floor"], headline = _floor_section(
        [case, nps], {"remus100": library, "npsauv": nps_library}, {"remus100": 2000, "npsauv": 1000}
    )
    result.update(headline)
    if fused:
        libraries = {
            (c.vehicle.name, f): compiled.default_library(c.vehicle, fused=f) for c in (case, nps) for f in (0, 1)
        }
        periods = _fused_periods([case, nps], libraries, {"remus100": 2000, "npsauv": 1000})
        result["fused_library"] = libraries["remus100", True].provenance()
        for name, key in (("remus100", ""), ("npsauv", "npsauv_")):
            result[f"{key}default_alternate_us_per_step"] = periods[name, False]
            result[f"{key}fused_us_per_step"] = periods[name, True]
    result["compiled_call_us_per_step"] = _compiled_call_us_per_step(library, case, 20000)
    result["vm_over_compiled"] = result["vm_us_per_step"] / result["compiled_us_per_step"]

    def paper_run():
        traj = simulate.simulate(case, seed=1, backend="compiled")
        if traj.steps != case.steps:
            raise RuntimeError(f"the benchmark run ended early: {traj.status_detail}")
        return traj.wall_s

    def c_loop():
        return _driver_us_per_step(library.driver, case, case.steps, repeats=1) * case.steps * 1e-6

    runs, loops = [], []
    for _ in range(3):
        runs.append(paper_run())
        loops.append(c_loop())
    result["paper_run_steps"] = case.steps
    result["paper_run_wall_s"] = min(runs)
    result["paper_run_c_loop_s"] = min(loops)
    result["paper_run_over_c_loop"] = result["paper_run_wall_s"] / result["paper_run_c_loop_s"]
    result["c_loop_thread_speedup"] = _thread_speedup(library.driver, case)
    result.update(_batch_section(batch_runs, progress))
    return result


def _thread_speedup(runner, case, steps=20_000, loops=10, rounds=3):
    """The time loop alone on every core (``loops`` runs of ``steps`` periods per thread) over one thread."""
    threads = os.cpu_count() or 1
    inputs = simulate.exogenous_inputs(case, 0, steps)
    fixed = case.run_arguments
    arguments = (fixed.parameters, fixed.plant, fixed.mission, case.path.finish == "continue", 0)

    def work():
        workspace = simulate.Workspace(runner, steps)
        for _ in range(loops):
            runner.run(fixed.initial_state, inputs, *arguments, workspace.states, workspace.log, workspace.legs,
                       workspace.buffers)  # fmt: skip

    def wall(count):
        pool = [threading.Thread(target=work) for _ in range(count)]
        start = time.perf_counter()
        for thread in pool:
            thread.start()
        for thread in pool:
            thread.join()
        return time.perf_counter() - start

    single, every = [], []
    for _ in range(rounds):
        single.append(wall(1))
        every.append(wall(threads))
    return threads * min(single) / min(every)


def serial_share(speedup, threads):
    """The serial share ``s`` of Amdahl's law ``speedup = 1 / (s + (1 - s) / threads)`` (NaN for one thread)."""
    if threads < 2:
        return float("nan")
    return (threads / speedup - 1.0) / (threads - 1.0)


def _batch_section(runs, progress, rounds=5):
    """``mss-remus100`` ``runs`` times on every core (the throughput), then the speedup and serial share from
    ``rounds`` rounds of ``min(runs, 100)`` runs on one thread and on every core, alternately (the best of
    each: one batch of each was at the mercy of whatever else ran on the host at that moment)."""
    mss = scenario.builtin("mss-remus100")
    summary = batch.simulate_batch(mss, runs, seed=0, progress=progress).summary()
    round_runs = min(int(runs), 100)
    single, every = [], []
    for _ in range(rounds):
        single.append(batch.simulate_batch(mss, round_runs, seed=0, threads=1).summary()["runs_per_s"])
        every.append(batch.simulate_batch(mss, round_runs, seed=0).summary()["runs_per_s"])
    speedup = max(every) / max(single)
    return dict(
        batch_scenario=mss.name,
        batch_runs=summary["runs"],
        batch_threads=summary["threads"],
        batch_wall_s=summary["wall_s"],
        batch_runs_per_s=summary["runs_per_s"],
        batch_status_counts=summary["status_counts"],
        batch_single_runs_per_s=max(single),
        batch_speedup=speedup,
        batch_serial_share=serial_share(speedup, summary["threads"]),
    )


def format_report(result):
    """Plain-text lines of a :func:`run` result."""
    lines = [f"machine: {result['machine']}, {result['cpus']} cpus, Python {result['python']}, {result['compiler']}"]
    rows = (
        ("compiled_us_per_step", "compiled step (C time loop)", "us"),
        ("compiled_call_us_per_step", "compiled step (ctypes call per step)", "us"),
        ("vm_us_per_step", "CasADi virtual machine step (Function.buffer)", "us"),
        ("vm_over_compiled", "virtual machine / compiled", "x"),
        ("compiled_cpu_us_per_step", "compiled step, thread CPU time (best of 7 rounds)", "us"),
        ("floor_us_per_step", "its arithmetic floor (operations x this core's throughput)", "us"),
        ("compiled_over_floor", "compiled step (CPU time) / floor", "x"),
        ("critical_path_us", "longest dependent chain of the step (a strict lower bound)", "us"),
        ("npsauv_compiled_us_per_step", "NPS AUV compiled step (C time loop, npsauv-survey)", "us"),
        ("npsauv_compiled_cpu_us_per_step", "NPS AUV compiled step, thread CPU time", "us"),
        ("npsauv_floor_us_per_step", "NPS AUV arithmetic floor", "us"),
        ("npsauv_compiled_over_floor", "NPS AUV compiled step (CPU time) / floor", "x"),
        ("npsauv_critical_path_us", "NPS AUV longest dependent chain", "us"),
        ("default_alternate_us_per_step", "default build, CPU time, alternately with the fused build", "us"),
        ("fused_us_per_step", "fused multiply-add build (opt-in, not bit-identical)", "us"),
        ("npsauv_default_alternate_us_per_step", "NPS AUV default build, alternately", "us"),
        ("npsauv_fused_us_per_step", "NPS AUV fused multiply-add build", "us"),
        (
            "paper_run_wall_s",
            f"{PAPER_RUN_SECONDS:.0f} s run, {result.get('paper_run_steps', 0)} steps, with logging",
            "s",
        ),
        ("paper_run_c_loop_s", "the C time loop alone over the same periods", "s"),
        ("paper_run_over_c_loop", "run / C loop", "x"),
        (
            "batch_wall_s",
            f"batch of {result.get('batch_runs', 0)} x {result.get('batch_scenario', '')} on "
            f"{result.get('batch_threads', 0)} threads",
            "s",
        ),
        ("batch_runs_per_s", "batch throughput", "runs/s"),
        ("batch_single_runs_per_s", "the same batch on one thread", "runs/s"),
        ("batch_speedup", "all threads / one thread", "x"),
        ("batch_serial_share", "serial share of a run (Amdahl, from the speedup)", ""),
        ("c_loop_thread_speedup", "the C loop alone, all threads / one (this machine's ceiling)", "x"),
    )
    for key, label, unit in rows:
        if key in result:
            lines.append(f"{label:62s} {result[key]:10.3f} {unit}")
    if "library" in result:
        lines.append(f"library: {result['library']['library']} ({result['library']['flags']})")
    if "note" in result:
        lines.append(result["note"])
    return "\n".join(lines)
