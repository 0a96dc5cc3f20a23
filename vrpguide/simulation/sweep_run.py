"""The simulator as the run function of a sweep: one scenario, its factors applied, simulated, its metrics.

:class:`ScenarioRun` is picklable (it carries the scenario's source text, not
the scenario), so the same object runs on local threads and on the workers of
a Dask cluster; each worker process rebuilds the scenario once and finds or
builds the compiled library in its own cache.  A run is a pure function of its
factors and its seed, so results are identical, bit for bit, whatever the
backend, the number of workers or the chunking.

Each run returns the flat metrics of :func:`vrpguide.simulation.metrics.metrics`
(lists and dicts are stored JSON-encoded by the sweep), its status
(``complete``, ``incomplete``, ``diverged``, ...), an *envelope* (the
largest absolute cross- and vertical-track errors of the VRP and of the body
origin in bins of :data:`ENVELOPE_BIN` seconds on a grid common to every run,
NaN after the run ended) and, when asked for, its trajectory.
"""

import dataclasses
import functools
import json
import math
import pathlib
import tomllib

import numpy as np

from vrpguide.simulation import designs, metrics, scenario, simulate
from vrpguide.simulation import factors as factor_names
from vrpguide.simulation.sweep import RunOutput, TimeSeries

ENVELOPE_BIN = 10.0  # s, the time bins of the error envelopes
TRAJECTORY_UNITS = {
    "x": "m",
    "y": "m",
    "z": "m",
    "psi": "rad",
    "theta": "rad",
    "speed": "m/s",
    "cross_track": "m",
    "vertical_track": "m",
    "along_track": "m",
    "body_cross_track": "m",
    "body_vertical_track": "m",
    "segment": "1",
}


@dataclasses.dataclass(frozen=True)
class ScenarioRun:
    """Run function of a sweep over the scenario ``reference`` (a built-in name or the TOML text of a file).

    ``source`` names the scenario in messages; ``backend`` is the simulator's;
    ``fused`` runs the opt-in fused-multiply-add build (each run's ``build``
    metric names the build).
    """

    reference: str
    is_text: bool
    source: str
    backend: str = "auto"
    fused: bool = False

    @classmethod
    def of(cls, name_or_path, base=None, backend="auto", fused=False):
        """The run function of a built-in scenario name, or of a scenario file (relative to ``base``)."""
        if name_or_path in scenario.builtin_names():
            return cls(name_or_path, False, f"built-in {name_or_path}", backend, fused)
        file = pathlib.Path(name_or_path)
        if not file.is_absolute() and base is not None:
            file = pathlib.Path(base) / file
        if not file.is_file():
            raise scenario.unknown(str(name_or_path))
        return cls(file.read_text(encoding="utf-8"), True, str(file), backend, fused)

    def scenario(self):
        """The base scenario (built once per process)."""
        return _scenario(self.reference, self.is_text, self.source)

    def __call__(self, request):
        case = factor_names.apply_all(self.scenario(), request.factors)
        traj = simulate.simulate(case, seed=request.seed, backend=self.backend, fused=self.fused)
        values = metrics.metrics(traj)
        status = values.pop("status")
        # The sweep's own columns carry the seed and the scenario; wall time is not a function of the run's inputs.
        for name in ("status_detail", "seed", "scenario", "wall_s"):
            values.pop(name, None)
        output = RunOutput(
            metrics=values,
            units=units_of(values),
            status=status,
            message=traj.status_detail if status != "complete" else "",
            envelopes=_envelopes(traj, case.duration),
            trajectory=_series(traj) if request.keep_trajectory else None,
        )
        return output


@functools.cache
def _scenario(reference, is_text, source):
    if not is_text:
        return scenario.builtin(reference)
    try:
        data = tomllib.loads(reference)
    except tomllib.TOMLDecodeError as error:
        raise scenario.ScenarioError(f"{source}: not valid TOML: {error}") from error
    return scenario.from_dict(data, source)


def _binned_max(time, values, edges):
    """Max of ``|values|`` in each bin ``[edges[k], edges[k + 1])`` of ``time`` (ascending); NaN for an empty bin,
    and for a bin holding a NaN value (as ``np.max``)."""
    out = np.full(len(edges) - 1, np.nan)
    index = np.searchsorted(edges, time, side="right") - 1
    inside = (index >= 0) & (index < out.size)
    index, magnitudes = index[inside], np.abs(values[inside])
    if index.size:
        starts = np.flatnonzero(np.concatenate([[True], index[1:] != index[:-1]]))  # each bin's first sample
        out[index[starts]] = np.maximum.reduceat(magnitudes, starts)
    return out


def _envelopes(traj, duration):
    bins = max(1, int(math.ceil(duration / ENVELOPE_BIN - 1e-9)))
    edges = np.arange(bins + 1) * ENVELOPE_BIN
    series = {
        "cross_track_m": traj.errors[:, 1],
        "vertical_track_m": traj.errors[:, 2],
        "body_cross_track_m": traj.body_errors[:, 1],
        "body_vertical_track_m": traj.body_errors[:, 2],
    }
    values = {name: _binned_max(traj.time, data, edges) for name, data in series.items()}
    return TimeSeries(time=edges[:-1] + ENVELOPE_BIN / 2, values=values, units={name: "m" for name in series})


def _series(traj):
    labels = traj.state_labels
    values = {
        "x": traj.state[:, labels.index("x")],
        "y": traj.state[:, labels.index("y")],
        "z": traj.state[:, labels.index("z")],
        "psi": traj.state[:, labels.index("psi")],
        "theta": traj.state[:, labels.index("theta")],
        "speed": traj.speed,
        "along_track": traj.errors[:, 0],
        "cross_track": traj.errors[:, 1],
        "vertical_track": traj.errors[:, 2],
        "body_cross_track": traj.body_errors[:, 1],
        "body_vertical_track": traj.body_errors[:, 2],
        "segment": traj.segment.astype(float),
    }
    # Copies: a column of the record is a view that would keep the whole record's memory alive.
    values = {name: np.array(column) for name, column in values.items()}
    return TimeSeries(time=np.array(traj.time), values=values, units=dict(TRAJECTORY_UNITS))


def check_factors(run, spec):
    """Raise a :class:`~vrpguide.simulation.designs.SpecError` naming the spec file, the first factor of ``spec``
    the scenario does not have or does not take, and its value (before any run).

    Each factor alone is applied to the scenario at each of its levels, or at both ends of its range.
    """
    base = run.scenario()
    for factor in spec.factors:
        for value in factor.levels if factor.discrete else (factor.low, factor.high):
            try:
                factor_names.apply(base, factor.name, value)
            except (ValueError, TypeError) as error:
                written = json.dumps(value, default=str)
                raise designs.SpecError(
                    f"sweep spec {spec.source}: factor {json.dumps(factor.name)} = {written}: {error}"
                ) from error


UNIT_SUFFIXES = (("_rad_s", "rad/s"), ("_rpm", "rpm"), ("_rad", "rad"), ("_m", "m"), ("_s", "s"))


def units_of(names):
    """``{name: unit}`` of the metric names that carry their unit as a suffix (``rms_cross_track_m`` -> m)."""
    units = {}
    for name in names:
        for suffix, unit in UNIT_SUFFIXES:
            if name.endswith(suffix):
                units[name] = unit
                break
    return units


def factor_units(spec):
    """``{factor: unit}`` by the factor's field name (degrees for ``_deg``, the scale factors dimensionless)."""
    units = {}
    for factor in spec.factors:
        field = factor.name.rpartition(".")[2]
        if field.endswith("_deg"):
            units[factor.name] = "deg"
        elif field.endswith("_scale"):
            units[factor.name] = "1"
        elif field in ("speed", "particle_speed", "vertical", "speed_std") or factor.name in (
            "initial.u",
            "initial.v",
            "initial.w",
        ):
            units[factor.name] = "m/s"
        elif field.endswith("_offset") or field.startswith("vrp_") or field in ("x", "y", "z", "acceptance_radius"):
            units[factor.name] = "m"
        elif field in factor_names.ANGLES:
            units[factor.name] = "rad"
    return units
