"""Sweeps: every run of a :class:`~vrpguide.simulation.designs.SweepSpec`, on local cores or a Dask cluster.

:func:`run_sweep` plans the runs (:func:`plan_runs`), skips those already in
the output folder, runs the rest in chunks through a *run function*, and
writes each finished chunk at once, so a sweep killed at any point (SIGKILL
included) loses no finished run and the same call on the same folder resumes.

The run function
----------------
``run_function(request: RunRequest) -> RunOutput | Mapping``: one run with the
factor values ``request.factors`` (SI units, as in the spec) and the noise seed
``request.seed``.  It must be deterministic given ``(factors, seed)`` (then the
results are identical, bit for bit, whatever the backend, the number of
workers or the chunking), thread-safe for ``executor="thread"``, and picklable
(a module-level function or an object of a module-level class) for processes
and Dask; a Dask cluster's workers must be able to import its module.
A plain mapping is read as metrics, with its optional ``"status"`` (default
``"ok"``) and ``"message"`` entries taken out.  An exception becomes a run with
status ``"error"`` and the message ``"<ExceptionType>: <text>"``; any other
status (e.g. ``"diverged"``) is recorded as reported.  Either way the sweep
goes on.

Metrics should be flat scalars (bool, int, float, str, None; numpy scalars are
converted); a list, tuple, dict or array is stored JSON-encoded as a string.
A metric keeps one type over all runs (ints and floats mix into float).

The folder
----------
``runs.parquet``
    one row per finished run, sorted by ``run_id``: ``run_id``, ``point``
    (design point), ``replicate``, ``seed`` (int64), one column per factor
    named exactly as the factor (float64 for ranges; string, bool, int64 or
    float64 for levels), ``status``, ``message`` (strings; the message is
    ``""`` unless the run function or an exception gave one), then the metrics
    in alphabetical order (missing values null).  Field metadata ``units``
    holds the unit of a column when the run function or ``run_sweep(units=)``
    gave one.
``envelopes.parquet`` (only if runs returned envelopes)
    long format, one row per run and time bin: ``run_id``, ``time_s``, one
    float64 column per series (field metadata ``units``); see :class:`RunOutput`.
``trajectories/run_<id>.nc``
    netCDF (xarray) time series of the run ids in ``[outputs] trajectories``,
    every ``keep_every``-th sample, each variable with its ``units``.
``manifest.json``
    see :func:`manifest_keys`; rewritten (atomically) at the start and end of each call.
``parts/part-<first>-<last>.runs.parquet`` (and ``.envelopes.parquet``)
    finished runs not yet consolidated, one part per batch of finished chunks
    (the chunks that finished while the previous part was written).  Each
    file is written under a temporary name and renamed into place
    (``os.replace``), so it is there whole or not at all; the envelopes file
    comes first, and the runs file marks the runs done.  At the end (also
    after an interruption) the parts and the previous ``runs.parquet`` are
    merged into a new ``runs.parquet`` (temporary file, then ``os.replace``)
    and the parts are deleted.

Chunking
--------
With ``chunk_size=None`` the first missing run is a pilot, run (and kept) in
the calling process; its wall time ``t`` sets the chunk size
``ceil(min_task_seconds / t)`` so each task carries at least about
``min_task_seconds`` of work, capped at ``ceil(missing / (4 workers))`` so
each worker gets at least four tasks to balance the load.  The pilot includes
first-call costs (imports, loading compiled code), so it errs towards smaller
chunks.  Measured engine cost per task on 2 cores: about 4 ms on a Dask
LocalCluster, 0.3 ms with local processes, 0.05 ms with threads; the driver
writes one part per batch of finished chunks, so writing never falls behind.

Interruption
------------
SIGINT and SIGTERM (when called from the main thread) stop the sweep within
about a second: no new chunk starts, worker processes are killed (threads
finish the run in hand), the finished runs are consolidated and
:class:`SweepInterrupted` is raised with the counts; its ``exit_status`` is
130 for the command line.  A lock (``flock`` on ``DIR/.lock``, released by
the system even on SIGKILL) keeps a second sweep out of a folder in use.
"""

import collections
import concurrent.futures
import contextlib
import dataclasses
import datetime
import hashlib
import json
import logging
import math
import multiprocessing
import numbers
import os
import pathlib
import pickle
import platform
import queue
import signal
import sys
import threading
import time
from collections.abc import Callable, Mapping

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq

from vrpguide import signals
from vrpguide.simulation.designs import RESERVED_NAMES, SpecError, SweepSpec, design_points, load_spec, run_seed

__all__ = [
    "RunOutput",
    "RunRequest",
    "SpecError",
    "SweepDirectoryError",
    "SweepFailed",
    "SweepInterrupted",
    "SweepResult",
    "SweepSpec",
    "TimeSeries",
    "design_points",
    "load_spec",
    "plan_runs",
    "run_chunk",
    "run_seed",
    "run_sweep",
]

MANIFEST_FORMAT = "vrpguide-sweep/1"
RUNS_FILE = "runs.parquet"
ENVELOPES_FILE = "envelopes.parquet"
MANIFEST_FILE = "manifest.json"
PARTS_DIR = "parts"
TRAJECTORIES_DIR = "trajectories"
TEMP_PREFIX = ".tmp-"
LOCK_FILE = ".lock"
PART_RUNS = ".runs.parquet"  # suffixes of a part's two files
PART_ENVELOPES = ".envelopes.parquet"
FIXED_COLUMNS = ("run_id", "point", "replicate", "seed")
STATUS_COLUMNS = ("status", "message")
DEFAULT_STATUS = "ok"
ERROR_STATUS = "error"
EXECUTORS = ("process", "thread")
TASKS_PER_WORKER = 4  # at least this many chunks per worker, to balance the load
POLL_S = 0.1  # s between checks for a stop request while waiting for chunks
SEED_RULE = "numpy.random.SeedSequence(seed, spawn_key=(run_id,)).generate_state(1, numpy.uint64)[0] >> 1"


@dataclasses.dataclass(frozen=True)
class RunRequest:
    """What one run gets: its id, design point, replicate, noise seed, factor values and whether to keep its series."""

    run_id: int
    point: int
    replicate: int
    seed: int
    factors: dict  # factor name -> value, SI units as in the spec
    keep_trajectory: bool


@dataclasses.dataclass(frozen=True)
class TimeSeries:
    """Named series on a common time axis: ``time`` (s) and ``values[name]`` (first axis time) in ``units[name]``."""

    time: np.ndarray
    values: dict
    units: dict

    def __post_init__(self):
        time_s = np.asarray(self.time, dtype=float)
        if time_s.ndim != 1:
            raise ValueError(f"TimeSeries.time must be one-dimensional, got shape {time_s.shape}")
        for name, array in self.values.items():
            shape = np.shape(array)
            if not shape or shape[0] != time_s.size:
                raise ValueError(f"TimeSeries.values[{name!r}] must have {time_s.size} samples first, got {shape}")
            if name not in self.units:
                raise ValueError(f"TimeSeries.units[{name!r}] must give the unit of {name!r} (e.g. 'm', '1')")

    def decimated(self, keep_every: int) -> "TimeSeries":
        """Every ``keep_every``-th sample, starting with the first (copies: a strided view would keep the whole
        series alive)."""
        return TimeSeries(
            np.array(np.asarray(self.time, dtype=float)[::keep_every]),
            {name: np.array(np.asarray(array)[::keep_every]) for name, array in self.values.items()},
            dict(self.units),
        )


@dataclasses.dataclass(frozen=True)
class RunOutput:
    """What a run function returns.

    ``metrics``: flat scalars by name; ``units``: unit by metric name
    (optional).  ``trajectory``: the run's time series, used only when
    ``request.keep_trajectory`` (the engine keeps every ``keep_every``-th
    sample).  ``envelopes``: a time-binned error series for the summary's
    percentile bands: one-dimensional series on a time grid common to all
    runs (bin centres, s), NaN for bins after the run ended.
    """

    metrics: dict
    status: str = DEFAULT_STATUS
    message: str = ""
    units: dict = dataclasses.field(default_factory=dict)
    trajectory: TimeSeries | None = None
    envelopes: TimeSeries | None = None


@dataclasses.dataclass(frozen=True)
class RunRecord:
    """A finished run as the engine stores it (normalised :class:`RunOutput`)."""

    run_id: int
    status: str
    message: str
    metrics: dict
    units: dict
    trajectory: TimeSeries | None = None
    envelopes: TimeSeries | None = None


@dataclasses.dataclass(frozen=True)
class SweepResult:
    """The outcome of :func:`run_sweep`: counts over the whole folder and over this call."""

    out_dir: pathlib.Path
    runs_total: int
    runs_finished: int
    runs_executed: int  # in this call
    status_counts: dict
    wall_s: float
    chunk_size: int | None
    backend: str
    workers: int


class SweepInterrupted(Exception):
    """A sweep stopped by SIGINT/SIGTERM after writing every finished run; ``exit_status`` is 130."""

    exit_status = 130

    def __init__(self, out_dir, finished, total):
        self.out_dir = pathlib.Path(out_dir)
        self.finished = int(finished)
        self.total = int(total)
        self.unfinished = self.total - self.finished
        super().__init__(
            f"sweep interrupted: {self.finished} of {self.total} runs finished and kept in {self.out_dir},"
            f" {self.unfinished} unfinished; run the same command again to resume"
        )


class SweepFailed(RuntimeError):
    """Chunks lost to the backend (a worker died, a result could not be sent); finished runs are kept."""


class SweepDirectoryError(ValueError):
    """The output folder holds another sweep, or results without a manifest, or cannot be written."""


def plan_runs(spec: SweepSpec) -> list[RunRequest]:
    """Every run of ``spec`` in run-id order: point-major, replicate-minor, seeds from :func:`run_seed`."""
    keep = set(spec.trajectories)
    requests = []
    for point, factors in enumerate(design_points(spec)):
        for replicate in range(spec.replicates):
            run_id = point * spec.replicates + replicate
            requests.append(
                RunRequest(run_id, point, replicate, run_seed(spec.seed, run_id), dict(factors), run_id in keep)
            )
    return requests


def _jsonable(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    return value


def _scalar(value):
    """A metric value as bool, int, float, str or None; anything else JSON-encoded."""
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value.item()
    if isinstance(value, np.generic):
        value = value.item()
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        return float(value)
    return json.dumps(_jsonable(value))


def _record(request, output, keep_every):
    if isinstance(output, Mapping):
        metrics = dict(output)
        output = RunOutput(
            metrics=metrics,
            status=metrics.pop("status", DEFAULT_STATUS),
            message=metrics.pop("message", ""),
        )
    if not isinstance(output, RunOutput):
        raise TypeError(f"the run function must return a RunOutput or a mapping, got {type(output).__name__}")
    if not isinstance(output.status, str) or not output.status:
        raise ValueError(f"a run's status must be a non-empty string, got {output.status!r}")
    metrics = {}
    for name, value in output.metrics.items():
        if name in RESERVED_NAMES or name in request.factors:
            raise ValueError(f"metric name {name!r} is taken by a result column (reserved or a factor)")
        metrics[str(name)] = _scalar(value)
    envelopes = output.envelopes
    if envelopes is not None:
        for name, array in envelopes.values.items():
            if np.ndim(array) != 1:
                raise ValueError(f"envelope series {name!r} must be one-dimensional, got shape {np.shape(array)}")
    trajectory = output.trajectory.decimated(keep_every) if request.keep_trajectory and output.trajectory else None
    return RunRecord(
        request.run_id, output.status, str(output.message), metrics, dict(output.units), trajectory, envelopes
    )


def _run_one(run_function, request, keep_every):
    try:
        return _record(request, run_function(request), keep_every)
    except Exception as error:  # noqa: BLE001 - a failed run is a result, not the end of the sweep
        return RunRecord(request.run_id, ERROR_STATUS, f"{type(error).__name__}: {error}", {}, {})


def run_chunk(run_function, requests, keep_every=1, stop=None) -> list[RunRecord]:
    """Run ``requests`` one after the other (the task of every backend); stop early when ``stop`` is set."""
    records = []
    for request in requests:
        if stop is not None and stop.is_set():
            break
        records.append(_run_one(run_function, request, keep_every))
    return records


def _ignore_interrupts():
    """Worker process initializer: Ctrl-C on the terminal reaches the whole group; only the driver acts on it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


# ----------------------------------------------------------------------------- the folder


def _now():
    return datetime.datetime.now(datetime.UTC).isoformat(timespec="milliseconds")


def _replace_text(path, text):
    temp = path.with_name(f"{TEMP_PREFIX}{path.name}-{os.getpid()}")
    temp.write_text(text, encoding="utf-8")
    os.replace(temp, path)


def _write_table(table, path):
    temp = path.with_name(f"{TEMP_PREFIX}{path.name}-{os.getpid()}")
    pq.write_table(table, temp)
    os.replace(temp, path)


def _version(module_name):
    try:
        module = __import__(module_name)
    except ImportError:
        return None
    return getattr(module, "__version__", None)


def environment(compiler=None) -> dict:
    """Versions, platform and the caller-given compiler identity, as recorded in the manifest."""
    import vrpguide

    return {
        "vrpguide_version": getattr(vrpguide, "__version__", None),
        "casadi_version": _version("casadi"),
        "numpy_version": np.__version__,
        "scipy_version": _version("scipy"),
        "pyarrow_version": pa.__version__,
        "python_version": platform.python_version(),
        "platform": platform.platform(),
        "machine": platform.machine(),
        "compiler": compiler,
    }


def manifest_keys() -> tuple:
    """The top-level keys of ``manifest.json`` (each session in ``sessions`` has its own environment and counts)."""
    return (
        "format",
        *environment(),
        "scenario",
        "scenario_sha256",
        "spec_source",
        "spec_text",
        "spec_sha256",
        "spec_content_sha256",
        "seed",
        "seed_rule",
        "design_kind",
        "design_points",
        "design_sha256",
        "replicates",
        "run_count",
        "factors",
        "units",
        "status",
        "runs_finished",
        "runs_unfinished",
        "status_counts",
        "start_time",
        "end_time",
        "sessions",
    )


def _file_sha256(path):
    return None if path is None else hashlib.sha256(pathlib.Path(path).read_bytes()).hexdigest()


def _design_sha256(plan):
    text = json.dumps([[r.run_id, r.seed, r.factors] for r in plan], allow_nan=True)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _factor_type(factor):
    if not factor.discrete:
        return pa.float64()
    first = factor.levels[0]
    if isinstance(first, str):
        return pa.string()
    if isinstance(first, bool):
        return pa.bool_()
    return pa.int64() if isinstance(first, int) else pa.float64()


def _field(name, type_, units):
    unit = units.get(name)
    return pa.field(name, type_, metadata={"units": unit} if unit else None)


class _Folder:
    """The output folder of one sweep: manifest, parts, consolidated tables, trajectories."""

    def __init__(self, out_dir, spec, plan, units):
        self.path = pathlib.Path(out_dir)
        self.spec = spec
        self.by_id = {r.run_id: r for r in plan}
        self.units = dict(units)
        self.parts = self.path / PARTS_DIR
        self.manifest_path = self.path / MANIFEST_FILE
        self.lock = None

    # manifest and resumption

    def _lock(self):
        """Hold an exclusive lock on the folder for this process (none where ``fcntl`` is missing)."""
        try:
            import fcntl
        except ImportError:
            return
        self.lock = open(self.path / LOCK_FILE, "w")  # noqa: SIM115 - held until close()
        try:
            fcntl.flock(self.lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as error:
            self.close()
            raise SweepDirectoryError(f"{self.path} is in use by another sweep (its {LOCK_FILE} is locked)") from error

    def close(self):
        """Release the folder's lock."""
        if self.lock is not None:
            self.lock.close()
            self.lock = None

    def open(self, design_sha256, session):
        """Lock and create the folder and its manifest, or check that it holds this very sweep; clear temporaries."""
        try:
            self.path.mkdir(parents=True, exist_ok=True)
            self._lock()
        except OSError as error:
            reason = error.strerror or type(error).__name__
            raise SweepDirectoryError(f"cannot write the sweep's output folder {self.path}: {reason}") from error
        try:
            self._open(design_sha256, session)
        except BaseException:
            self.close()
            raise

    def _open(self, design_sha256, session):
        self.parts.mkdir(exist_ok=True)
        scenario_sha256 = _file_sha256(self.spec.scenario_path)
        if self.manifest_path.exists():
            manifest = json.loads(self.manifest_path.read_text(encoding="utf-8"))
            self._check(manifest, design_sha256, scenario_sha256)
        else:
            if (self.path / RUNS_FILE).exists() or any(self.parts.iterdir()):
                raise SweepDirectoryError(
                    f"{self.path} holds sweep results but no {MANIFEST_FILE}; it cannot be resumed safely:"
                    " give another output folder"
                )
            manifest = {
                "format": MANIFEST_FORMAT,
                **session["environment"],
                "scenario": self.spec.scenario,
                "scenario_sha256": scenario_sha256,
                "spec_source": self.spec.source,
                "spec_text": self.spec.text,
                "spec_sha256": self.spec.sha256,
                "spec_content_sha256": self.spec.content_sha256,
                "seed": self.spec.seed,
                "seed_rule": SEED_RULE,
                "design_kind": self.spec.kind,
                "design_points": self.spec.samples,
                "design_sha256": design_sha256,
                "replicates": self.spec.replicates,
                "run_count": self.spec.run_count,
                "factors": [f.as_dict() for f in self.spec.factors],
                "units": {},
                "status": "running",
                "runs_finished": 0,
                "runs_unfinished": self.spec.run_count,
                "status_counts": {},
                "start_time": session["start_time"],
                "end_time": None,
                "sessions": [],
            }
        manifest["units"] = {**self.units, **manifest.get("units", {})}
        self.units = dict(manifest["units"])
        manifest["status"] = "running"
        manifest["sessions"].append(session)
        self.manifest = manifest
        self._write_manifest()
        for folder in (self.path, self.parts, self.path / TRAJECTORIES_DIR):
            for stale in folder.glob(f"{TEMP_PREFIX}*") if folder.exists() else ():
                stale.unlink()
        for envelopes in self.parts.glob(f"*{PART_ENVELOPES}"):  # written before a runs part that never came
            if not envelopes.with_name(envelopes.name.replace(PART_ENVELOPES, PART_RUNS)).exists():
                envelopes.unlink()

    def _check(self, manifest, design_sha256, scenario_sha256):
        if manifest.get("format") != MANIFEST_FORMAT:
            raise SweepDirectoryError(
                f"{self.manifest_path}: format {manifest.get('format')!r} is not {MANIFEST_FORMAT!r}"
            )
        if manifest.get("spec_content_sha256") != self.spec.content_sha256:
            raise SweepDirectoryError(
                f"{self.path} holds a sweep of another spec (spec content sha256"
                f" {str(manifest.get('spec_content_sha256'))[:12]}..., this spec {self.spec.content_sha256[:12]}...;"
                f" it was {manifest.get('spec_source')!r}): give another output folder, or delete {self.path}"
                " to start over"
            )
        if manifest.get("design_sha256") != design_sha256:
            raise SweepDirectoryError(
                f"{self.path}: the design computed now differs from the one the sweep began with (scipy"
                f" {manifest.get('scipy_version')} then, {_version('scipy')} now?); resume with the same versions"
            )
        if manifest.get("scenario_sha256") != scenario_sha256:
            raise SweepDirectoryError(
                f"{self.path}: the scenario file {self.spec.scenario_path} changed since the sweep began;"
                " restore it or give another output folder"
            )

    def _write_manifest(self):
        _replace_text(self.manifest_path, json.dumps(self.manifest, indent=2, allow_nan=True) + "\n")

    def finish(self, status, session_changes, status_counts, finished):
        """Record the end of this call in the manifest."""
        self.manifest["sessions"][-1].update(session_changes)
        self.manifest["units"] = self.units
        self.manifest.update(
            status=status,
            runs_finished=finished,
            runs_unfinished=self.spec.run_count - finished,
            status_counts=status_counts,
            end_time=session_changes["end_time"],
        )
        self._write_manifest()

    # finished runs

    def _parts(self):
        """The names of the finished parts (without suffix), in run-id order."""
        return sorted(p.name[: -len(PART_RUNS)] for p in self.parts.glob(f"part-*{PART_RUNS}"))

    def finished_ids(self) -> set:
        """Run ids found in ``runs.parquet`` and in the parts."""
        done = set()
        for path in [self.path / RUNS_FILE] + [self.parts / f"{name}{PART_RUNS}" for name in self._parts()]:
            if path.exists():
                done.update(pq.read_table(path, columns=["run_id"])["run_id"].to_pylist())
        return done

    def _runs_table(self, records):
        for record in records:
            self.units = {**record.units, **self.units}
        requests = [self.by_id[r.run_id] for r in records]
        fields, arrays = [], []
        for name in FIXED_COLUMNS:
            fields.append(_field(name, pa.int64(), self.units))
            arrays.append(pa.array([getattr(q, name) for q in requests], pa.int64()))
        for factor in self.spec.factors:
            fields.append(_field(factor.name, _factor_type(factor), self.units))
            arrays.append(pa.array([q.factors[factor.name] for q in requests], fields[-1].type))
        for name in STATUS_COLUMNS:
            fields.append(_field(name, pa.string(), self.units))
            arrays.append(pa.array([getattr(r, name) for r in records], pa.string()))
        names = sorted({name for r in records for name in r.metrics})
        for name in names:
            try:
                array = pa.array([r.metrics.get(name) for r in records])
            except (pa.ArrowInvalid, pa.ArrowTypeError) as error:
                raise ValueError(f"metric {name!r} mixes value types across runs: {error}") from error
            fields.append(_field(name, array.type, self.units))
            arrays.append(array)
        return pa.Table.from_arrays(arrays, schema=pa.schema(fields))

    def _envelopes_table(self, records):
        tables = []
        for record in records:
            if record.envelopes is None:
                continue
            self.units = {**record.envelopes.units, **self.units}
            time_s = np.asarray(record.envelopes.time, dtype=float)
            columns = {"run_id": pa.array(np.full(time_s.size, record.run_id, dtype=np.int64)), "time_s": time_s}
            for name in sorted(record.envelopes.values):
                columns[name] = pa.array(np.asarray(record.envelopes.values[name], dtype=float))
            tables.append(pa.table(columns))
        return pa.concat_tables(tables, promote_options="permissive") if tables else None

    def _write_trajectory(self, record):
        import xarray as xr

        request = self.by_id[record.run_id]
        series = record.trajectory
        variables = {}
        for name, array in series.values.items():
            array = np.asarray(array)
            dims = ("time",) + tuple(f"{name}_index{k}" for k in range(1, array.ndim))
            variables[name] = (dims, array, {"units": series.units[name]})
        attrs = {
            "run_id": record.run_id,
            "seed": request.seed,
            "status": record.status,
            "scenario": self.spec.scenario,
            "factors": json.dumps(request.factors),
            "keep_every": self.spec.keep_every,
            "spec_sha256": self.spec.sha256,
        }
        dataset = xr.Dataset(variables, coords={"time": ("time", np.asarray(series.time), {"units": "s"})}, attrs=attrs)
        folder = self.path / TRAJECTORIES_DIR
        folder.mkdir(exist_ok=True)
        path = folder / f"run_{record.run_id}.nc"
        temp = folder / f"{TEMP_PREFIX}{path.name}-{os.getpid()}"
        dataset.to_netcdf(temp)
        os.replace(temp, path)

    def write_part(self, records):
        """Write finished runs as one part (trajectories first: the part is what marks the runs done)."""
        if not records:
            return
        records = sorted(records, key=lambda r: r.run_id)
        for record in records:
            if record.trajectory is not None:
                self._write_trajectory(record)
        name, copy = f"part-{records[0].run_id:09d}-{records[-1].run_id:09d}", 1
        while (self.parts / f"{name}{PART_RUNS}").exists():
            name, copy = f"part-{records[0].run_id:09d}-{records[-1].run_id:09d}-{copy}", copy + 1
        envelopes = self._envelopes_table(records)
        if envelopes is not None:
            _write_table(envelopes, self.parts / f"{name}{PART_ENVELOPES}")
        _write_table(self._runs_table(records), self.parts / f"{name}{PART_RUNS}")

    def _merge(self, file_name, suffix, parts, leading):
        """Merge the folder's ``file_name`` with the parts' (first occurrence of a run id wins), sorted by run id."""
        paths = [p for p in [self.path / file_name] + [self.parts / f"{n}{suffix}" for n in parts] if p.exists()]
        tables, seen = [], pa.array([], pa.int64())
        for path in paths:
            table = pq.read_table(path)
            for field in table.schema:
                if field.metadata and b"units" in field.metadata:
                    self.units.setdefault(field.name, field.metadata[b"units"].decode("utf-8"))
            table = table.filter(pc.invert(pc.is_in(table["run_id"], value_set=seen)))
            seen = pa.concat_arrays([seen, pc.unique(table["run_id"])])
            tables.append(table)
        if not tables:
            return None
        try:
            table = pa.concat_tables(tables, promote_options="permissive")
        except (pa.ArrowInvalid, pa.ArrowTypeError) as error:
            raise ValueError(f"{self.path}: the parts of {file_name} do not share column types: {error}") from error
        table = table.take(pc.sort_indices(table, sort_keys=[("run_id", "ascending")]))
        order = [n for n in leading if n in table.column_names]
        order += sorted(n for n in table.column_names if n not in order)
        table = table.select(order)
        fields = [_field(f.name, f.type, self.units) for f in table.schema]
        return pa.Table.from_arrays([c.combine_chunks() for c in table.columns], schema=pa.schema(fields))

    def consolidate(self) -> pa.Table:
        """Merge the parts into ``runs.parquet`` (and ``envelopes.parquet``), then delete the parts."""
        parts = self._parts()
        leading = FIXED_COLUMNS + self.spec.factor_names + STATUS_COLUMNS
        runs = self._merge(RUNS_FILE, PART_RUNS, parts, leading)
        if runs is None:
            runs = self._runs_table([])
        if parts or not (self.path / RUNS_FILE).exists():
            envelopes = self._merge(ENVELOPES_FILE, PART_ENVELOPES, parts, ("run_id", "time_s"))
            if envelopes is not None:
                _write_table(envelopes, self.path / ENVELOPES_FILE)
            _write_table(runs, self.path / RUNS_FILE)
            for name in parts:  # the runs file first: a lone envelopes file is cleared at the next start
                (self.parts / f"{name}{PART_RUNS}").unlink()
                (self.parts / f"{name}{PART_ENVELOPES}").unlink(missing_ok=True)
        return runs


# ----------------------------------------------------------------------------- backends


def _kill_workers(pool):
    """Kill a process pool's workers now (``ProcessPoolExecutor.kill_workers`` from Python 3.14 on)."""
    kill = getattr(pool, "kill_workers", None)
    if kill is not None:
        kill()
        return
    for process in list((getattr(pool, "_processes", None) or {}).values()):
        process.kill()


class _LocalBackend:
    """A thread or process pool on this machine; processes are spawned and ignore SIGINT."""

    def __init__(self, executor, workers, run_function, keep_every, stop):
        self.executor, self.workers = executor, workers
        self.run_function, self.keep_every, self.stop = run_function, keep_every, stop
        self.finishes_running = executor == "thread"
        if executor == "thread":
            self.pool = concurrent.futures.ThreadPoolExecutor(workers, thread_name_prefix="sweep")
        else:
            self.pool = concurrent.futures.ProcessPoolExecutor(
                workers, mp_context=multiprocessing.get_context("spawn"), initializer=_ignore_interrupts
            )

    @property
    def name(self):
        return f"local-{self.executor}"

    def submit(self, chunk):
        stop = self.stop if self.executor == "thread" else None
        return self.pool.submit(run_chunk, self.run_function, chunk, self.keep_every, stop)

    def close(self, abandon):
        """Wait for the pool; when ``abandon``, cancel what has not started and kill worker processes first."""
        if abandon and self.executor == "process":
            _kill_workers(self.pool)
        self.pool.shutdown(wait=True, cancel_futures=abandon)


class _DaskBackend:
    """A ``distributed.Client`` on an existing scheduler, or on a ``LocalCluster`` of processes on loopback."""

    def __init__(self, scheduler, dask_local, run_function, keep_every):
        import distributed

        self.run_function, self.keep_every = run_function, keep_every
        self.finishes_running = False
        self.cluster = None
        if dask_local:
            self.cluster = distributed.LocalCluster(
                n_workers=dask_local,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address=None,
                silence_logs=logging.ERROR,
            )
            self.client = distributed.Client(self.cluster)
            self.client.wait_for_workers(dask_local)
            self.name = f"dask-local-{dask_local}"
        else:
            self.client = distributed.Client(scheduler)
            self.name = f"dask {scheduler}"
        try:
            self.workers = max(1, sum(self.client.nthreads().values()))
            # Sent to every worker once, not with every task (a run function object may carry a scenario).
            self.function = self.client.scatter(run_function, broadcast=True, hash=False)
        except BaseException:
            self.close(abandon=True)
            raise

    def submit(self, chunk):
        return self.client.submit(run_chunk, self.function, chunk, self.keep_every, None, pure=False)

    def close(self, abandon):
        """Disconnect (the scheduler forgets the tasks not started; running ones end on their own), stop our cluster."""
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


# ----------------------------------------------------------------------------- the engine


@contextlib.contextmanager
def _stop_on_signals():
    """An event set by SIGINT or SIGTERM while the block runs (:func:`vrpguide.signals.setting`)."""
    stop = threading.Event()
    with signals.setting(stop):
        yield stop


def _cores():
    """Cores this process may use."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def choose_chunk_size(pilot_s: float, min_task_seconds: float, runs: int, workers: int) -> int:
    """Runs per task: enough for ``min_task_seconds`` of work, but at least four tasks per worker."""
    enough = math.ceil(min_task_seconds / max(pilot_s, 1e-9))
    balanced = math.ceil(runs / (TASKS_PER_WORKER * max(workers, 1)))
    return max(1, min(enough, balanced))


def _progress_bar(spec, done, enabled):
    from tqdm import tqdm

    return tqdm(
        total=spec.run_count,
        initial=done,
        desc=f"sweep {spec.scenario}",
        unit="run",
        disable=not (enabled and sys.stderr.isatty()),
        leave=False,
    )


def _check_arguments(run_function, executor, workers, scheduler, dask_local, chunk_size, min_task_seconds):
    if not callable(run_function):
        raise ValueError(f"run_function must be callable, got {run_function!r}")  # noqa: TRY004
    if scheduler is not None and dask_local is not None:
        raise ValueError("give scheduler (an existing Dask cluster) or dask_local (a LocalCluster), not both")
    if dask_local is not None and (not isinstance(dask_local, int) or dask_local < 1):
        raise ValueError(f"dask_local must be a number of workers >= 1, got {dask_local!r}")
    if scheduler is not None and not isinstance(scheduler, str):
        raise ValueError(f"scheduler must be an address such as 'tcp://HOST:PORT', got {scheduler!r}")
    if (scheduler is not None or dask_local is not None) and workers is not None:
        raise ValueError("workers applies to the local backend; a Dask backend uses the cluster's workers")
    if executor not in EXECUTORS:
        raise ValueError(f"executor must be one of {', '.join(EXECUTORS)}, got {executor!r}")
    if workers is not None and (not isinstance(workers, int) or workers < 1):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    if chunk_size is not None and (not isinstance(chunk_size, int) or chunk_size < 1):
        raise ValueError(f"chunk_size must be an integer >= 1 (or None: from a pilot run), got {chunk_size!r}")
    if not (isinstance(min_task_seconds, numbers.Real) and math.isfinite(min_task_seconds) and min_task_seconds >= 0):
        raise ValueError(f"min_task_seconds must be a finite number >= 0 s, got {min_task_seconds!r}")
    if scheduler is None and dask_local is None and executor == "process":
        try:
            pickle.dumps(run_function)
        except Exception as error:
            raise ValueError(
                "run_function must be picklable for executor='process' (a module-level function or an object"
                f" of a module-level class); use executor='thread' otherwise: {error}"
            ) from error


def _collect(backend, chunks, folder, stop, bar, failures):
    """Submit every chunk, write the finished ones as parts; returns the runs written (lost chunks: ``failures``)."""
    finished = queue.Queue()
    pending = {}
    for chunk in chunks:
        future = backend.submit(chunk)
        pending[future] = chunk
        future.add_done_callback(finished.put)
    written = 0

    def take(futures):
        """Write the runs of these finished chunks as one part."""
        nonlocal written
        records = []
        for future in futures:
            chunk = pending.pop(future)
            try:
                records += future.result()
            except Exception as error:  # noqa: BLE001 - the backend lost the chunk; its runs stay missing
                if not stop.is_set():
                    failures.append(f"runs {chunk[0].run_id}..{chunk[-1].run_id}: {type(error).__name__}: {error}")
        folder.write_part(records)
        written += len(records)
        bar.update(len(records))

    def backlog(first):
        """``first`` and every other chunk that has finished meanwhile (one part for all, when writing lags)."""
        futures = [first]
        with contextlib.suppress(queue.Empty):
            while True:
                futures.append(finished.get_nowait())
        return [f for f in futures if f in pending]

    while pending and not stop.is_set():
        try:
            take(backlog(finished.get(timeout=POLL_S)))
        except queue.Empty:
            pass
    if pending and backend.finishes_running:  # stopped: drop what has not started, threads finish the run in hand
        for future in list(pending):
            if future.cancel():
                pending.pop(future)
        while pending:
            take(backlog(finished.get()))
    elif pending:  # stopped: the backend's close stops processes and Dask; keep the results already here
        take([future for future in pending if future.done()])
    return written


def run_sweep(
    spec: SweepSpec | str | os.PathLike | dict,
    out_dir: str | os.PathLike,
    run_function: Callable[[RunRequest], RunOutput | Mapping],
    *,
    executor: str = "thread",
    workers: int | None = None,
    scheduler: str | None = None,
    dask_local: int | None = None,
    chunk_size: int | None = None,
    min_task_seconds: float = 0.5,
    progress: bool = True,
    units: Mapping[str, str] | None = None,
    compiler: str | None = None,
) -> SweepResult:
    """Run every missing run of ``spec`` into ``out_dir`` and consolidate ``runs.parquet``.

    Parameters
    ----------
    spec : a :class:`SweepSpec`, or a TOML file / dict for :func:`load_spec`.
    out_dir : the output folder; created, or resumed if it holds this sweep.
    run_function : ``run_function(request) -> RunOutput | Mapping`` (see the module docstring).
    executor : ``"thread"`` (for a run function that releases the GIL in compiled code, as the simulator's
        does) or ``"process"`` (spawned processes, for run functions in Python); local backend only.
    workers : local workers (default: every core).
    scheduler : ``"tcp://HOST:PORT"`` of an existing Dask scheduler.
    dask_local : start a ``distributed.LocalCluster`` of this many single-threaded worker processes on loopback.
    chunk_size : runs per task; None: from a pilot run and ``min_task_seconds`` (:func:`choose_chunk_size`).
    progress : a tqdm bar on a terminal (quiet otherwise).
    units : unit by column name (factors, metrics), stored as Parquet field metadata.
    compiler : identity of the compiler of the run function's native code, for the manifest.

    Raises
    ------
    SweepInterrupted : on SIGINT/SIGTERM, after writing every finished run.
    SweepFailed : when the backend lost chunks (their runs stay missing; call again to resume).
    SweepDirectoryError : ``out_dir`` holds another sweep.
    """
    _check_arguments(run_function, executor, workers, scheduler, dask_local, chunk_size, min_task_seconds)
    spec = spec if isinstance(spec, SweepSpec) else load_spec(spec)
    plan = plan_runs(spec)
    start = time.perf_counter()
    session = {"start_time": _now(), "spec_sha256": spec.sha256, "environment": environment(compiler)}
    folder = _Folder(out_dir, spec, plan, units or {})
    folder.open(_design_sha256(plan), session)
    with contextlib.closing(folder), _stop_on_signals() as stop:
        done = folder.finished_ids()
        missing = [r for r in plan if r.run_id not in done]
        outcome = {"backend": "none", "executor": None, "workers": 0, "chunk_size": chunk_size, "pilot_run_s": None}
        outcome.update(runs_executed=0, failures=[])
        bar = _progress_bar(spec, len(done), progress)
        status = "failed"  # unless the runs below end normally
        try:
            options = (executor, workers, scheduler, dask_local, chunk_size, min_task_seconds)
            _execute(missing, run_function, spec.keep_every, options, folder, stop, bar, outcome)
            status = "interrupted" if stop.is_set() else ("failed" if outcome["failures"] else "complete")
        finally:
            bar.close()
            runs = folder.consolidate()
            if status == "complete" and runs.num_rows < spec.run_count:
                status = "failed"
            counts = dict(sorted(collections.Counter(runs["status"].to_pylist()).items()))
            outcome.update(end_time=_now(), status=status, wall_s=time.perf_counter() - start)
            folder.finish(status, outcome, counts, runs.num_rows)
    if stop.is_set():
        raise SweepInterrupted(folder.path, runs.num_rows, spec.run_count)
    if outcome["failures"]:
        raise SweepFailed(
            f"{len(outcome['failures'])} chunk(s) lost by the backend, {spec.run_count - runs.num_rows} runs"
            f" unfinished (finished runs are kept in {folder.path}; call again to resume);"
            f" first: {outcome['failures'][0]}"
        )
    return SweepResult(
        out_dir=folder.path,
        runs_total=spec.run_count,
        runs_finished=runs.num_rows,
        runs_executed=outcome["runs_executed"],
        status_counts=counts,
        wall_s=outcome["wall_s"],
        chunk_size=outcome["chunk_size"],
        backend=outcome["backend"],
        workers=outcome["workers"],
    )


def _execute(missing, run_function, keep_every, options, folder, stop, bar, outcome):
    """The pilot run (when the chunk size is to be chosen), then every other missing run on the backend.

    Records the backend, worker count, chunk size, pilot time, runs written and lost chunks in ``outcome``.
    """
    executor, workers, scheduler, dask_local, chunk_size, min_task_seconds = options
    if missing and chunk_size is None:
        tic = time.perf_counter()
        record = _run_one(run_function, missing[0], keep_every)
        outcome["pilot_run_s"] = time.perf_counter() - tic
        folder.write_part([record])
        outcome["runs_executed"] += 1
        bar.update(1)
        missing = missing[1:]
    if not missing or stop.is_set():
        return
    pilot_s = outcome["pilot_run_s"]
    if scheduler is not None or dask_local is not None:
        backend = _DaskBackend(scheduler, dask_local, run_function, keep_every)
    else:
        count = workers or _cores()
        size = chunk_size or choose_chunk_size(pilot_s, min_task_seconds, len(missing), count)
        backend = _LocalBackend(executor, min(count, math.ceil(len(missing) / size)), run_function, keep_every, stop)
        outcome["executor"] = executor
    size = chunk_size or choose_chunk_size(pilot_s, min_task_seconds, len(missing), backend.workers)
    outcome.update(backend=backend.name, workers=backend.workers, chunk_size=size)
    chunks = [missing[k : k + size] for k in range(0, len(missing), size)]
    lost = []
    try:
        outcome["runs_executed"] += _collect(backend, chunks, folder, stop, bar, lost)
    finally:
        outcome["failures"] = lost
        backend.close(abandon=stop.is_set() or bool(lost))
