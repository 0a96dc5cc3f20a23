"""The thin Python integrator: runs a :class:`~vrpguide.simulation.scenario.Scenario` and returns a Trajectory.

Fixed-step RK4 (default ``h = 0.05`` s) with the plant under zero-order hold;
the autopilot samples the noisy measurement at the start of every period
(see :mod:`vrpguide.loop.closed_loop`), under the scenario's guidance law.
The time loop runs in compiled code (``vrpguide_<vehicle>_simulate``, or
``vrpguide_<vehicle>_<law>_simulate`` for a baseline law, of the generated
driver, with the mission manager that feeds the legs of a mission of any
length) in chunks; Python
only prepares the per-step inputs, hands preallocated arrays to the loop and
assembles the record.  Where no C compiler exists the same step Function runs
in the CasADi virtual machine (``backend="vm"``), with the Python twin of the
mission manager, step for step like the compiled loop.

Per-step inputs are drawn from the run's seed as the run goes: the measurement
noise and the current from two independent streams of ``SeedSequence(seed)``,
so a seed gives the same run, bit for bit, whatever else runs beside it.

A run ends when the mission is complete, at the scenario's time limit, or at
the first other status of :mod:`vrpguide.status` (diverged, invalid input, a
state outside the model's domain, a non-finite value); the status says which,
naming the step and, where there is one, the quantity.  A run that reaches
its time limit before its mission is complete is ``"incomplete"``.  The arrays
of a run stopped by a fault end before the offending period: a trajectory
never holds NaN.
"""

import dataclasses
import functools
import json
import sys
import time

import casadi as ca
import numpy as np

from vrpguide import status as statuses
from vrpguide.guidance import curves, mission, path
from vrpguide.loop import closed_loop
from vrpguide.native import compiled, registry
from vrpguide.native.virtual_machine import VirtualMachineEngine
from vrpguide.simulation import inputs as inputs_module
from vrpguide.simulation import record, trajectory
from vrpguide.simulation.inputs import exogenous_inputs  # noqa: F401 (part of this module's interface)

BACKENDS = ("auto", "compiled", "vm")
CHUNK = 16384  # periods per call of the compiled loop (the record's growth, progress and a stop's granularity)
FAULTS = (statuses.INVALID_INPUT, statuses.MODEL_DOMAIN, statuses.NON_FINITE)  # their period's row is not kept


@functools.cache
def engine(vehicle, backend="auto", law="vrp", fused=False, attitude="euler", structure="legs"):
    """The engine of ``vehicle`` and ``law`` for ``backend``: ``"compiled"``, ``"vm"``, or ``"auto"`` (compiled
    where possible).

    ``fused=True`` runs the opt-in fused-multiply-add build of the library
    (:data:`vrpguide.native.compiled.FUSED_FLAGS`: faster, its results differ
    in the last bits from the default build and between machines); the virtual
    machine has no such build.  Every engine names what computes with it in
    ``provenance``: ``{"backend", "library", "fused", "flags"}``.  Another
    ``attitude`` or path ``structure`` than Euler angles on straight legs is a
    variant built on demand (:mod:`vrpguide.native.variants`; the keywords of
    :attr:`vrpguide.simulation.scenario.Scenario.engine_options`).
    """
    if (attitude, structure) != ("euler", "legs"):
        from vrpguide.native import variants

        return variants.engine(vehicle, backend, law, attitude, structure, fused)
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
    closed_loop.check_law(law)
    fused = bool(fused)
    if fused and backend == "vm":
        raise ValueError("fused=True needs the compiled backend ('auto' or 'compiled'), not 'vm'")
    if backend in ("auto", "compiled"):
        library = compiled.default_library(vehicle, fused=fused)
        if library is not None:
            if law == "vrp":  # the library's own driver; the other laws' drivers by their prefix
                return library.driver
            return compiled.load(library.path, [], registry.driver_prefix(vehicle, law), fused).driver
        if backend == "compiled" or fused:
            reason = compiled.unavailable_reason(vehicle, fused)
            raise RuntimeError(f"backend 'compiled'{' (fused)' if fused else ''} is not available: {reason}")
    step = registry.functions(vehicle)[registry.step_name(vehicle, law)]
    return VirtualMachineEngine(step, closed_loop.log_layout(vehicle, law))


def quantity_names(vehicle, law="vrp"):
    """Names of the closed-loop state entries followed by the log entries (for status messages)."""
    state = [f"state {label}" for label in closed_loop.state_layout(vehicle, law).labels]
    return state + list(closed_loop.log_layout(vehicle, law).labels)


class Workspace:
    """Preallocated arrays for runs of up to ``steps`` periods (reused across runs by one thread)."""

    def __init__(self, runner, steps):
        self.runner = runner
        self.states = np.zeros((steps, runner.state_size))
        self.log = np.zeros((steps, runner.log_size))
        self.legs = np.zeros(steps, dtype=np.int64)
        self.buffers = runner.workspace()


def check_inputs(inputs, steps, first_step=0):
    """Raise unless ``inputs`` is a finite ``(n, 9)`` float64 array with ``n <= steps``; names the first bad entry.

    ``first_step``: the step of the first row (for the message).
    """
    layout = closed_loop.INPUT_LAYOUT
    if not isinstance(inputs, np.ndarray) or inputs.ndim != 2 or inputs.shape[1] != layout.size:
        raise ValueError(f"per-step inputs must be an (n, {layout.size}) array")
    if inputs.shape[0] > steps:
        raise ValueError(f"per-step inputs hold {inputs.shape[0]} steps, more than the workspace's {steps}")
    bad = np.argwhere(~np.isfinite(inputs))
    if bad.size:
        step, column = (int(v) for v in bad[0])
        label = f"{layout.labels[column]} ({layout.units[column]})"
        raise ValueError(f"per-step input {label} is not finite at step {first_step + step}: {inputs[step, column]}")


def mission_rows(scenario):
    """What the time loop is fed as the mission (float64, C order): the waypoints ``(count, 3)`` (NED, m) of a
    waypoint path, or the table of pieces of a curved path (:meth:`vrpguide.guidance.curves.CurvedPath.pieces`,
    one row of :data:`vrpguide.guidance.curves.PIECE_LAYOUT` per piece)."""
    route = scenario.path
    if scenario.structure == curves.CURVES:
        return np.ascontiguousarray(route.pieces(), dtype=float)
    return np.ascontiguousarray(route.waypoints, dtype=float)


@dataclasses.dataclass(frozen=True)
class RunArguments:
    """What the time loop is handed for every run of a scenario, whatever its seed (read-only arrays).

    ``parameters`` is :meth:`~vrpguide.simulation.scenario.Scenario.parameter_vector`, ``plant``
    :meth:`~vrpguide.simulation.scenario.Scenario.plant_vector`, ``mission`` :func:`mission_rows` and
    ``initial_state`` :meth:`~vrpguide.simulation.scenario.Scenario.initial_state`: made once per scenario
    (:attr:`~vrpguide.simulation.scenario.Scenario.run_arguments`), not once per run.
    """

    parameters: np.ndarray
    plant: np.ndarray
    mission: np.ndarray
    initial_state: np.ndarray


def run_arguments(scenario):
    """The :class:`RunArguments` of ``scenario``."""
    arrays = (scenario.parameter_vector(), scenario.plant_vector(), mission_rows(scenario), scenario.initial_state())
    for array in arrays:
        array.flags.writeable = False
    return RunArguments(*arrays)


def run_periods(scenario, seed, workspace, progress=None, inputs=None, p=None):
    """Run ``scenario`` into ``workspace``; returns ``(steps, status, bad_index, final state, inputs, final leg)``."""
    inputs = exogenous_inputs(scenario, seed) if inputs is None else np.ascontiguousarray(inputs, dtype=float)
    check_inputs(inputs, workspace.log.shape[0])
    arguments = scenario.run_arguments
    p = arguments.parameters if p is None else p
    plant, waypoints = arguments.plant, arguments.mission
    keep_going = scenario.path.finish == "continue"
    x, leg = arguments.initial_state, 0
    total, status, bad = 0, statuses.RUNNING, -1
    steps = inputs.shape[0]
    while total < steps and status == statuses.RUNNING:
        stop = min(total + CHUNK, steps)
        chunk = workspace.runner.run(
            x,
            inputs[total:stop],
            p,
            plant,
            waypoints,
            keep_going,
            leg,
            workspace.states[total:stop],
            workspace.log[total:stop],
            workspace.legs[total:stop],
            workspace.buffers,
        )
        total, status, bad, leg, x = total + chunk.steps, chunk.status, chunk.bad_index, chunk.leg, chunk.state
        if progress is not None:
            progress.update(chunk.steps)
    return total, status, bad, x, inputs, leg


class Recording:
    """The record of a run while it is written: state, log, leg and input rows in growing memory.

    Each array is a :class:`~vrpguide.simulation.record.Rows`, reserved chunk by
    chunk as the run proceeds, so its memory follows the periods run, not the
    time limit (in memory of earlier records where there is spare, see
    :mod:`~vrpguide.simulation.record`).  With ``keep_every = k > 1`` every period still runs through
    full-resolution chunk rows (reused from chunk to chunk) and only every k-th
    row is kept.  A thread may reuse one recording from run to run
    (:meth:`arrays` with ``trim=False``): its memory then stays reserved.
    """

    NAMES = ("states", "log", "legs", "inputs", "reached", "saturated")

    def __init__(self, runner, scenario, keep_every=1):
        self.runner = runner
        self.keep_every = int(keep_every)
        vehicle, law = scenario.vehicle, scenario.law
        self.saturated_offset = closed_loop.log_layout(vehicle, law).offset("autopilot") + (
            closed_loop.autopilot_log_layout(vehicle, law).offset("saturated")
        )
        widths = (runner.state_size, runner.log_size, None, closed_loop.INPUT_LAYOUT.size, None, vehicle.input_size)
        dtypes = (np.float64, np.float64, np.int64, np.float64, np.int8, np.bool_)
        self.kept = {n: record.Rows(w, d) for n, w, d in zip(self.NAMES, widths, dtypes)}
        self.chunk = (
            {n: record.Rows(w, d) for n, w, d in zip(self.NAMES, widths, dtypes)} if self.keep_every > 1 else None
        )
        self.buffers = runner.workspace()

    @property
    def nbytes(self):
        """Memory reserved for the rows (bytes; pages never written take no physical memory)."""
        parts = [*self.kept.values(), *(self.chunk.values() if self.chunk else ())]
        return sum(rows.nbytes for rows in parts)

    def arrays(self, rows, trim=True):
        """``{name: array}`` of the first ``rows`` kept rows, read-only, over the recording's memory."""
        return {name: self.kept[name].array(rows, trim=trim) for name in self.NAMES}


def _run_chunk(runner, rows, start, stop, stream, x, p, plant, waypoints, keep_going, leg, recording):
    """Inputs for periods ``start:stop`` into ``rows["inputs"]``, then the loop over them; returns its Chunk.

    ``rows`` maps each name of :attr:`Recording.NAMES` to its :class:`~vrpguide.simulation.record.Rows`,
    whose views live only during the call.
    """
    inputs = stream.fill(rows["inputs"].rows(start, stop))
    if not stream.finite:
        check_inputs(inputs, stop - start, first_step=stream.done - (stop - start))
    return runner.run(
        x,
        inputs,
        p,
        plant,
        waypoints,
        keep_going,
        leg,
        rows["states"].rows(start, stop),
        rows["log"].rows(start, stop),
        rows["legs"].rows(start, stop),
        recording.buffers,
        reached=rows["reached"].rows(start, stop),
        saturated=rows["saturated"].rows(start, stop),
        saturated_offset=recording.saturated_offset,
    )


def run_record(scenario, seed, recording, progress=None, on_chunk=None):
    """Run ``scenario`` with the inputs of ``seed`` into ``recording``, chunk by chunk; returns a :class:`RunOutcome`.

    The inputs are drawn piece by piece (:class:`~vrpguide.simulation.inputs.InputStream`); the other arrays
    are the scenario's :attr:`~vrpguide.simulation.scenario.Scenario.run_arguments`.
    ``on_chunk(first_step, rows, count)`` (optional) sees each chunk's full-resolution rows
    (``{name: array}``; ``count`` rows, the faulty period's row left out) before they are decimated.
    """
    runner = recording.runner
    stream = inputs_module.InputStream(scenario, seed)
    arguments = scenario.run_arguments
    p, plant, waypoints = arguments.parameters, arguments.plant, arguments.mission
    keep_going = scenario.path.finish == "continue"
    every = recording.keep_every
    x, leg = arguments.initial_state, 0
    total, status, bad, kept, missed, last_log = 0, statuses.RUNNING, -1, 0, 0, None
    steps = stream.steps
    while total < steps and status == statuses.RUNNING:
        stop = min(total + CHUNK, steps)
        # Where the loop writes: the kept rows themselves, or (keep_every > 1) full-resolution chunk rows.
        target, base = (recording.kept, total) if every == 1 else (recording.chunk, 0)
        end = base + stop - total
        for rows in target.values():
            rows.reserve(end)
        chunk = _run_chunk(runner, target, base, end, stream, x, p, plant, waypoints, keep_going, leg, recording)
        done = chunk.steps
        good = done - 1 if chunk.status in FAULTS else done
        full = {name: rows.rows(base, base + good) for name, rows in target.items()}
        log = target["log"].rows(base, base + done)
        missed += int(np.count_nonzero(full["reached"] == mission.PLANE_SWITCH))
        if on_chunk is not None:
            on_chunk(total, full, good)
        if every == 1:
            kept = total + good
        else:  # every k-th row kept
            first = (-total) % every  # the chunk's first row with a step that is a multiple of keep_every
            count = len(range(first, good, every))
            if count:
                for name, rows in recording.kept.items():
                    rows.reserve(kept + count)
                    rows.rows(kept, kept + count)[:] = full[name][first:good:every]
            kept += count
        del full  # no view may outlive the chunk: the next reserve remaps the rows
        if done:
            last_log = log[done - 1].copy()
        del log
        total, status, bad, leg, x = total + done, chunk.status, chunk.bad_index, chunk.leg, chunk.state
        if progress is not None:
            progress.update(done)
    return RunOutcome(total, status, bad, x, leg, kept, missed, last_log)


@dataclasses.dataclass(frozen=True)
class RunOutcome:
    """What :func:`run_record` did: periods run, status, the non-finite quantity, the final state and leg, the rows
    kept, the spheres missed over every period and the log row of the last period run (None without one)."""

    steps: int
    status: int
    bad_index: int
    final: np.ndarray
    final_leg: int
    kept: int
    missed: int
    last_log: np.ndarray | None


def simulate(scenario, seed=0, backend="auto", progress=False, keep_every=1, fused=False):
    """Run ``scenario`` once with the per-step inputs of ``seed``; returns a frozen ``Trajectory``.

    ``progress=True`` shows a progress bar on a terminal (quiet otherwise).
    ``keep_every = k`` keeps every k-th period's row (and the final state) for
    long runs; the metrics are then computed over every period as the run goes
    and carried by the record (:func:`vrpguide.simulation.metrics.metrics`
    returns them).  ``fused=True`` runs the opt-in fused-multiply-add build
    (see :func:`engine`; not bit-identical with the default build).
    """
    keep_every = _keep_every(keep_every)
    runner = engine(scenario.vehicle, backend, scenario.law, fused, **scenario.engine_options)
    return simulate_with(runner, scenario, seed, progress, keep_every)


def _keep_every(value):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"keep_every must be an integer >= 1, got {value!r}")
    return int(value)


def accumulates(keep_every):
    """Whether a run keeping every ``keep_every``-th row accumulates its metrics as it goes (the compiled
    metrics kernel, memory that follows the rows kept); without the kernel it records every period and
    decimates at its end (memory as with every row kept), after a one-line notice, once."""
    from vrpguide.simulation import metrics_kernel

    if keep_every == 1:
        return False
    if metrics_kernel.kernel() is not None:
        return True
    _full_resolution_notice()
    return False


@functools.cache
def _full_resolution_notice():
    compiled._notice(
        "the compiled metrics kernel could not be built: keep_every records every period and keeps every k-th row "
        "at the run's end (the same rows and metrics; memory as without keep_every)"
    )


def simulate_with(runner, scenario, seed=0, progress=False, keep_every=1):
    """:func:`simulate` with a given engine (one of :func:`engine`'s, or one wrapping it, e.g. to time it)."""

    keep_every = _keep_every(keep_every)
    if keep_every > 1 and not accumulates(keep_every):
        traj = simulate_with(runner, scenario, seed, progress, 1)
        return traj.decimated(keep_every)  # its metrics over every period, computed from the full record
    recording = Recording(runner, scenario, keep_every)
    bar = _progress_bar(scenario.steps, scenario.name) if progress else None
    try:
        return run_into(scenario, seed, recording, bar)
    finally:
        if bar is not None:
            bar.close()


def run_into(scenario, seed, recording, progress=None, trim=True):
    """One run of ``scenario`` with ``seed`` into ``recording``; returns its :class:`Trajectory`.

    With the recording's ``keep_every = k > 1`` every k-th row is kept as the run goes and the metrics over
    every period are accumulated by the compiled kernel (:func:`accumulates` must hold).  ``wall_s`` is the
    time of the run itself; ``trim`` as for :func:`record_trajectory`.
    """
    from vrpguide.simulation import metrics

    accumulator = metrics.Accumulator.for_run(scenario) if recording.keep_every > 1 else None
    start = time.perf_counter()
    on_chunk = accumulator.feed if accumulator else None
    outcome = run_record(scenario, seed, recording, progress, on_chunk=on_chunk)
    wall = time.perf_counter() - start
    return record_trajectory(scenario, seed, recording, outcome, wall, trim=trim, accumulator=accumulator)


def record_trajectory(scenario, seed, recording, outcome, wall, trim=True, accumulator=None):
    """The :class:`Trajectory` of a run :func:`run_record` wrote into ``recording``: views of its rows.

    ``trim=False`` leaves the recording's memory reserved for its next run (the
    batch runner): the record is then valid only until that run starts.
    """
    arrays = recording.arrays(outcome.kept if recording.keep_every > 1 else outcome.steps, trim=trim)
    every = recording.keep_every
    h = scenario.settings.step
    if every == 1:
        rows = slice(0, outcome.kept)
        time_values = np.arange(outcome.kept) * h
    else:
        rows = slice(None)
        time_values = np.arange(0, outcome.kept * every, every) * h if outcome.kept else np.zeros(0)
    return _trajectory(
        scenario, seed,
        states=arrays["states"][rows], log=arrays["log"][rows], legs=arrays["legs"][rows],
        current=arrays["inputs"][rows, closed_loop.INPUT_LAYOUT.slice("current")], time_values=time_values,
        reached=arrays["reached"][rows], saturated=arrays["saturated"][rows],
        steps=outcome.steps, status=outcome.status, bad=outcome.bad_index, final=outcome.final,
        final_leg=outcome.final_leg, wall=wall, last_log=outcome.last_log, missed=outcome.missed, copy=False,
        provenance=recording.runner.provenance, keep_every=every,
        every_period_metrics=json.dumps(accumulator.result()) if accumulator is not None else None,
    )  # fmt: skip


def _progress_bar(total, name):
    from tqdm import tqdm

    return tqdm(total=total, desc=name, unit="step", disable=not sys.stderr.isatty(), leave=False)


def _domain_detail(vehicle, start, where):
    if float(ca.evalf(vehicle.domain_valid(start, np.zeros(vehicle.input_size), np.zeros(3)))) == 1.0:
        return (
            f"the state of the {vehicle.title} left the model's domain during the period of {where} "
            f"(its equations are not defined where it was heading: {vehicle.domain_summary})"
        )
    return f"the {vehicle.title} model is not defined at the state of {where}: {vehicle.explain_domain(start)}"


def make_trajectory(scenario, seed, workspace, steps, status, bad, final, inputs, final_leg, wall, copy=True):
    """Assemble the :class:`Trajectory` from the arrays of a :class:`Workspace` that :func:`run_periods` filled.

    ``copy=False`` makes a record of views into the workspace, valid only until
    the workspace runs again.
    """
    kept = steps - 1 if status in FAULTS else steps  # never a row with NaN
    log = workspace.log[:kept]
    reached = closed_loop.log_layout(scenario.vehicle, scenario.law).offset("reached")
    return _trajectory(
        scenario, seed,
        states=workspace.states[:kept], log=log, legs=workspace.legs[:kept],
        current=inputs[:kept, closed_loop.INPUT_LAYOUT.slice("current")],
        time_values=np.arange(kept) * scenario.settings.step,
        steps=steps, status=status, bad=bad, final=final, final_leg=final_leg, wall=wall,
        last_log=workspace.log[steps - 1] if steps else None,
        missed=int(np.count_nonzero(log[:, reached] == mission.PLANE_SWITCH)), copy=copy,
        provenance=getattr(workspace.runner, "provenance", {}),
    )  # fmt: skip


def _trajectory(scenario, seed, **record):
    """The :class:`Trajectory` of a run's kept rows: :func:`committed_record`'s, or the variant's record of a curved
    path or quaternion attitude (:func:`vrpguide.simulation.variant_run.trajectory`)."""
    if not scenario.is_committed_structure:
        from vrpguide.simulation import variant_run

        return variant_run.trajectory(scenario, seed, **record)
    return committed_record(scenario, seed, **record)


def committed_record(scenario, seed, *, states, log, legs, current, time_values, steps, status, bad, final,
                     final_leg, wall, last_log, missed, copy, provenance, reached=None, saturated=None, keep_every=1,
                     every_period_metrics=None):  # fmt: skip
    """The :class:`Trajectory` of the kept rows ``states``, ``log``, ``legs``, ``current`` at ``time_values``.

    ``steps`` periods ran; ``last_log`` is the log row of the last one (None
    without one); ``missed`` the spheres missed over every period; ``reached``
    and ``saturated`` the loop's flags of the kept rows (computed from ``log``
    when None).  ``copy`` copies the rows' columns, else the record views them.  The rows are in the
    committed layout (Euler angles; :func:`vrpguide.simulation.variant_run.trajectory` converts a variant's).
    """
    own = np.array if copy else np.asarray
    vehicle = scenario.vehicle
    law = scenario.law
    route = scenario.path
    h = scenario.settings.step
    kept = time_values.size
    top = closed_loop.log_layout(vehicle, law).slices()
    pilot_layout = closed_loop.autopilot_log_layout(vehicle, law)
    sub = pilot_layout.slices()
    parts = closed_loop.state_layout(vehicle, law).slices()
    controller_layout = closed_loop.controller_layout(vehicle, law)
    pilot = log[:, top["autopilot"]]
    control_states = states[:, parts["controller"]]
    if reached is None:
        reached = log[:, top["reached"]][:, 0].astype(np.int8)
    if saturated is None:
        saturated = pilot[:, sub["saturated"]] > 0.5
    legs = legs.astype(int, copy=copy)
    if closed_loop.is_vrp_law(law):
        controller = controller_layout.slices()
        varpi = own(control_states[:, controller["varpi"]][:, 0])
        integral = own(control_states[:, controller["z_int"]])
        lyapunov = own(log[:, top["lyapunov"]])
        velocity_command = own(pilot[:, sub["velocity_command"]])
        force_command = own(pilot[:, sub["force_command"]])
    else:  # no particle: the arclength of the VRP's projection; no integral of eps, no V
        varpi = _projection_arclength(route, legs, log[:, top["particle_position"]])
        integral, lyapunov, velocity_command, force_command = (np.zeros((kept, 0)) for _ in range(4))
    where = f"step {steps - 1} (t = {(steps - 1) * h:.2f} s)"
    mission_complete = status == statuses.COMPLETE or (route.finish == "continue" and final_leg == route.leg_count - 1)
    missed_text = f"; {missed} sphere(s) of acceptance missed, legs switched at their passing plane" if missed else ""
    if status == statuses.COMPLETE:
        text = "complete"
        point = "VRP" if closed_loop.is_vrp_law(law) else "body origin"
        last_reached = last_log[top["reached"]][0] if last_log is not None else 0
        how = "reached" if last_reached != mission.PLANE_SWITCH else "passed the plane of"
        detail = f"the {point} {how} the last waypoint at {where}{missed_text}"
    elif status == statuses.RUNNING and mission_complete:
        text = "complete"
        detail = (
            f"the last waypoint was reached and the run went on along the extension to the time limit of "
            f"{scenario.duration} s{missed_text}"
        )
    elif status == statuses.RUNNING:
        text = "incomplete"
        detail = (
            f"time limit of {scenario.duration} s reached after {steps} steps on leg {final_leg} of "
            f"{route.count - 1}: the mission is not complete{missed_text}"
        )
    elif status == statuses.DIVERGED:
        text = "diverged"
        size = float(np.linalg.norm(last_log[top["errors"]]))
        detail = (
            f"diverged at {where}: |eps| = {size:.4g} m exceeds "
            f"divergence_limit = {scenario.settings.divergence_limit} m"
        )
    elif status == statuses.INVALID_INPUT:
        text = "invalid_input"
        detail = f"invalid input at {where}: a non-finite or out-of-range measurement, state, leg or parameter"
    elif status == statuses.MODEL_DOMAIN:
        text = "model_domain"
        detail = _domain_detail(vehicle, final[parts["vehicle"]], where)
    else:
        text = "non_finite"
        detail = f"non-finite {quantity_names(vehicle, law)[bad]} at {where}; the run stopped there"
    return trajectory.Trajectory(
        scenario=scenario.name,
        vehicle=vehicle.name,
        state_labels=vehicle.state_layout.labels,
        input_labels=vehicle.input_layout.labels,
        seed=int(seed),
        step=h * keep_every if keep_every > 1 else h,
        time=time_values,
        state=own(states[:, parts["vehicle"]]),
        final_state=final[parts["vehicle"]].copy(),
        varpi=varpi,
        integral=integral,
        segment=legs,
        reached=own(reached),
        vrp=own(log[:, top["vrp_position"]]),
        particle=own(log[:, top["particle_position"]]),
        errors=own(log[:, top["errors"]]),
        body_errors=own(log[:, top["body_errors"]]),
        measured_errors=own(pilot[:, sub["errors"]]),
        lyapunov=lyapunov,
        velocity_command=velocity_command,
        force_command=force_command,
        commanded=own(log[:, top["commanded"]]),
        applied=own(log[:, top["applied"]]),
        saturated=own(saturated),
        path_angles=own(pilot[:, sub["path_angles"]]),
        speed=own(log[:, top["speed"]][:, 0]),
        current=own(current),
        status=text,
        status_detail=detail,
        mission_complete=bool(mission_complete),
        missed_spheres=missed,
        wall_s=wall,
        law=law,
        controller=own(control_states),
        controller_labels=controller_layout.labels,
        autopilot_log=own(pilot),
        autopilot_labels=pilot_layout.labels,
        metrics_start=scenario.metrics_start,
        keep_every=int(keep_every),
        every_period_metrics="" if every_period_metrics is None else every_period_metrics,
        backend=str(provenance.get("backend", "")),
        library=str(provenance.get("library", "")),
        fused=bool(provenance.get("fused", False)),
        build_flags=str(provenance.get("flags", "")),
    )


def _projection_arclength(route, legs, points):
    """The arclength (m) of ``points`` (NED, on the active legs ``legs``) from the start of their leg."""
    arclength = np.zeros(len(legs))
    for index in np.unique(legs):
        rows = legs == index
        leg = path.LEG_LAYOUT.split(route.leg(int(index)))
        start, end = leg["start"], leg["end"]
        arclength[rows] = (points[rows] - start) @ ((end - start) / np.linalg.norm(end - start))
    return arclength
