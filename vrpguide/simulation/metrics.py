"""Metrics of a :class:`~vrpguide.trajectory.Trajectory`: track errors, convergence, effort, saturation.

* RMS and maximum of ``|x_e|``, ``|y_e|``, ``|z_e|`` of the VRP over the whole
  run, and *settled*: over the samples at least ``settle_time`` after the
  start and after every waypoint switch (straight segments away from
  switches), overall and per segment (with the segment's elevation, so that
  level segments can be told from slopes).  For the LOS laws, which have no
  particle, the along-track statistics are NaN and the VRP is the point ``E``
  of the scenario (the same point as the VRP law's), logged only.
* :func:`window_metrics`: cross- and vertical-track RMS and maximum at *both*
  points, the body origin (MSS's error definition) and the VRP, over every
  sample from ``start`` (the scenario's ``[metrics] start``) to the end,
  relative to the active leg.
* Convergence time after the start and after each switch: the time until
  ``|eps|`` enters a ball of radius ``threshold`` and stays there until the
  next switch (NaN if it never does); :func:`switch_metrics`: at each point,
  the settling time after each switch and the overshoot beyond the new leg in
  the turn.
* Control effort: RMS fin angles, mean absolute propeller speed, mean
  absolute fin rates; time in saturation per actuator.
* The mission: its completion and the spheres of acceptance missed (legs
  ended at their passing plane).
* The Lyapunov function along the run (VRP laws, :func:`lyapunov_metrics`):
  the share of settled samples at which ``V`` grows along the actual motion,
  and the size of the mismatch term ``V_dot(nu) - V_dot(nu_c)`` that the
  paper's analysis (``nu = nu_c``) leaves out.
"""

import json
import math

import numpy as np

AXES = ("along", "cross", "vertical")
ACTUATOR_NAMES = {"delta_r": "rudder", "delta_s": "stern_plane", "n": "propeller"}  # metric names by input label
SETTLE_TIME = 90.0  # s after the start and after each switch before errors count as settled
THRESHOLD = 0.25  # m, the ball of convergence (above the true-error noise of the paper's 0.1 m measurement noise)


def _rms(values):
    return float(np.sqrt(np.mean(values**2))) if values.size else math.nan


def _max_abs(values):
    return float(np.max(np.abs(values))) if values.size else math.nan


def event_indices(traj):
    """Indices where a segment starts: 0 and every switch (none for an empty trajectory)."""
    if traj.steps == 0:
        return np.zeros(0, dtype=int)
    return np.concatenate([[0], np.flatnonzero(np.diff(traj.segment) != 0) + 1]).astype(int)


def _segment_ranges(traj):
    """``(begin, end)`` index ranges of the successive active segments (the segment index only grows)."""
    if traj.steps == 0:
        return []
    bounds = list(event_indices(traj)) + [traj.steps]
    return list(zip(bounds[:-1], bounds[1:]))


def settled_mask(traj, settle_time=SETTLE_TIME):
    """True for samples at least ``settle_time`` after the start and after the latest switch."""
    mask = np.zeros(traj.steps, dtype=bool)
    for begin, end in _segment_ranges(traj):
        mask[begin:end] = traj.time[begin:end] - traj.time[begin] >= settle_time
    return mask


def convergence_times(traj, threshold=THRESHOLD):
    """Time (s) from the start and from each switch until ``|eps|`` stays below ``threshold``."""
    size = np.linalg.norm(traj.errors, axis=1)
    times = []
    for begin, end in _segment_ranges(traj):
        outside = np.flatnonzero(size[begin:end] > threshold)
        if outside.size == 0:
            times.append(0.0)
        elif outside[-1] == end - begin - 1:
            times.append(math.nan)
        else:
            times.append(float(traj.time[begin + outside[-1] + 1] - traj.time[begin]))
    return times


def segment_metrics(traj, settle_time=SETTLE_TIME):
    """Per active segment: its index, elevation ``nu_p`` (rad), whether level, and settled RMS/max errors."""
    rows = []
    for begin, end in _segment_ranges(traj):
        first = begin + int(np.searchsorted(traj.time[begin:end] - traj.time[begin], settle_time))
        errors = traj.errors[first:end]
        elevation = float(traj.path_angles[begin, 1])
        row = {
            "segment": int(traj.segment[begin]),
            "elevation_rad": elevation,
            "level": bool(abs(elevation) < 1e-9),
            "settled_samples": int(end - first),
        }
        for k, axis in enumerate(AXES):
            row[f"settled_rms_{axis}_track_m"] = _rms(errors[:, k])
            row[f"settled_max_abs_{axis}_track_m"] = _max_abs(errors[:, k])
        rows.append(row)
    return rows


POINTS = ("body_origin", "vrp")  # the points whose errors the window and switch metrics report


def point_errors(traj, point):
    """``(N, 2)`` cross- and vertical-track errors (m) of ``point`` (one of :data:`POINTS`) relative to the leg."""
    if point not in POINTS:
        raise ValueError(f"point must be one of {POINTS}, got {point!r}")
    return (traj.body_errors if point == "body_origin" else traj.errors)[:, 1:3]


def window_metrics(traj, start=None):
    """``{"start_s", "body_origin": {...}, "vrp": {...}}``: cross- and vertical-track RMS and maximum per point.

    Over every sample with ``t >= start`` (s; default the trajectory's
    ``metrics_start``), relative to the active leg: ``rms_cross_track_m``,
    ``rms_vertical_track_m``, ``max_cross_track_m`` and
    ``max_vertical_track_m`` (maxima of the absolute values), and the number
    of ``samples``.  NaN where the window holds no sample.
    """
    start = traj.metrics_start if start is None else float(start)
    inside = traj.time >= start - 1e-9 * max(1.0, abs(start))
    result = {"start_s": start}
    for point in POINTS:
        errors = point_errors(traj, point)[inside]
        result[point] = {
            "rms_cross_track_m": _rms(errors[:, 0]),
            "rms_vertical_track_m": _rms(errors[:, 1]),
            "max_cross_track_m": _max_abs(errors[:, 0]),
            "max_vertical_track_m": _max_abs(errors[:, 1]),
            "samples": int(errors.shape[0]),
        }
    return result


def switch_metrics(traj, threshold=THRESHOLD):
    """Per point, after each waypoint switch: settling time and overshoot in the turn (lists, one per switch).

    ``settling_s``: the time from the switch until the distance of the point
    to the new leg, ``sqrt(y^2 + z^2)``, enters ``threshold`` (m) and stays
    there until the next switch (NaN if it never does).  ``overshoot_m``: how
    far the point goes past the new leg's line in the turn, on the side
    opposite to the one it started on: ``max(0, max(-sign(y_0) y))`` over the
    leg, with ``y_0`` the cross-track error at the switch (0 when the point
    started on the line).
    """
    ranges = _segment_ranges(traj)[1:]
    result = {}
    for point in POINTS:
        errors = point_errors(traj, point)
        distance = np.hypot(errors[:, 0], errors[:, 1])
        settling, overshoot = [], []
        for begin, end in ranges:
            outside = np.flatnonzero(distance[begin:end] > threshold)
            if outside.size == 0:
                settling.append(0.0)
            elif outside[-1] == end - begin - 1:
                settling.append(math.nan)
            else:
                settling.append(float(traj.time[begin + outside[-1] + 1] - traj.time[begin]))
            side = np.sign(errors[begin, 0])
            overshoot.append(float(max(0.0, np.max(-side * errors[begin:end, 0]))) if side != 0 else 0.0)
        result[point] = {"settling_s": settling, "overshoot_m": overshoot}
    return result


def lyapunov_metrics(traj, settle_time=SETTLE_TIME):
    """``V_dot`` along the actual motion against the paper's kinematic loop (VRP laws; NaN for the LOS laws).

    ``vdot_positive_share``: the share of settled samples with ``V_dot > 0``
    along the actual motion (the paper's analysis has ``V_dot <= 0``);
    ``rms_lyapunov_mismatch_m2_s`` and ``max_lyapunov_mismatch_m2_s``: RMS over
    the settled samples and largest value over the run of the mismatch term
    ``V_dot(nu) - V_dot(nu_c)`` (m^2/s), which is zero when the vehicle moves
    as commanded.
    """
    names = ("vdot_positive_share", "rms_lyapunov_mismatch_m2_s", "max_lyapunov_mismatch_m2_s")
    if traj.lyapunov.shape[1] == 0:
        return dict.fromkeys(names, math.nan)
    kinematic, actual = traj.lyapunov[:, 2], traj.lyapunov[:, 3]
    mismatch = actual - kinematic
    settled = settled_mask(traj, settle_time)
    share = float(np.mean(actual[settled] > 0)) if settled.any() else math.nan
    largest = float(np.max(mismatch)) if mismatch.size else math.nan
    return dict(zip(names, (share, _rms(mismatch[settled]), largest)))


def _finite_mean(values):
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    return float(np.mean(values)) if values.size else math.nan


def _header(traj):
    """The run's own fields of :func:`metrics` (the statistics follow them)."""
    return {
        "scenario": traj.scenario,
        "law": traj.law,
        "seed": traj.seed,
        "status": traj.status,
        "status_detail": traj.status_detail,
        "mission_complete": bool(traj.mission_complete),
        "missed_spheres": int(traj.missed_spheres),
        "steps": traj.steps,
        "duration_s": float(traj.steps * traj.step),
        "wall_s": traj.wall_s,
        "final_segment": int(traj.segment[-1]) if traj.steps else 0,
    }


HEADER_KEYS = ("scenario", "law", "seed", "status", "status_detail", "mission_complete", "missed_spheres", "wall_s")


def every_period(values):
    """The JSON text a decimated record carries: ``values`` (of :func:`metrics`) without the run's own fields.

    ``steps``, ``duration_s`` and ``final_segment`` are kept: they count every period.
    """
    return json.dumps({k: v for k, v in values.items() if k not in HEADER_KEYS and k != "build"})


def build(traj):
    """``{"backend", "library", "fused", "flags"}``: the build that computed ``traj`` (the ``build`` metric)."""
    return {"backend": traj.backend, "library": traj.library, "fused": bool(traj.fused), "flags": traj.build_flags}


def metrics(traj, settle_time=SETTLE_TIME, threshold=THRESHOLD, start=None):
    """A flat ``dict`` of metrics (JSON-ready), plus ``"segments"``, ``"convergence_time_s"``, ``"window"``,
    ``"switches"`` and ``"build"``.

    ``start`` (s) begins the window metrics (default: the trajectory's
    ``metrics_start``, the scenario's ``[metrics] start``).  An empty
    trajectory (a run stopped at its first step) gives NaN statistics and
    empty lists.  A trajectory that kept only every k-th row carries the
    statistics over every period, computed as it ran: they are returned for
    the default ``settle_time``, ``threshold`` and ``start`` (other values are
    computed from the rows kept).  Computed by the compiled kernel
    (:mod:`~vrpguide.simulation.metrics_kernel`, the GIL released) where it
    exists, else by :func:`reference_metrics`; both give the same values, bit
    for bit.
    """
    if traj.every_period_metrics and (settle_time, threshold, start) == (SETTLE_TIME, THRESHOLD, None):
        result = _header(traj)
        result.update(json.loads(traj.every_period_metrics))
        result["build"] = build(traj)
        return result
    from vrpguide.simulation import metrics_kernel

    handle = metrics_kernel.kernel()
    if handle is None or len(traj.input_labels) > metrics_kernel.MAX_INPUTS:
        result = reference_metrics(traj, settle_time, threshold, start)
    else:
        result = _header(traj)
        accumulator = Accumulator(
            handle, traj.law, traj.input_labels, traj.step, traj.metrics_start if start is None else float(start),
            metrics_kernel.range_count(handle, traj.segment), settle_time, threshold,
        )  # fmt: skip
        accumulator.feed_arrays(
            traj.time, traj.segment, traj.errors, traj.body_errors, traj.applied, traj.saturated,
            traj.lyapunov if traj.lyapunov.shape[1] else None, traj.path_angles, 0,
        )  # fmt: skip
        result.update(accumulator.statistics())
    result["build"] = build(traj)
    return result


class Accumulator:
    """The statistics of :func:`metrics` accumulated by the compiled kernel from rows fed in order.

    Fed a whole trajectory at once, they are :func:`reference_metrics`' bit for
    bit; fed chunk by chunk (:meth:`for_run`, for runs that keep only every k-th
    row), each chunk is summed pairwise and the chunks' sums added: equal to
    rounding (counts, maxima and times exactly).
    """

    def __init__(self, handle, law, input_labels, step, start, capacity, settle_time=SETTLE_TIME,
                 threshold=THRESHOLD):  # fmt: skip
        from vrpguide.loop import closed_loop
        from vrpguide.simulation import metrics_kernel

        self.handle = handle
        self.law = law
        self.vrp_law = closed_loop.is_vrp_law(law)
        self.input_labels = tuple(input_labels)
        self.fins = tuple(self.input_labels.index(label) for label in ("delta_r", "delta_s", "n"))
        self.step = float(step)
        self.start = float(start)
        self.settle_time, self.threshold = settle_time, threshold  # reported as given
        window = self.start - 1e-9 * max(1.0, abs(self.start))
        self.settings = (float(settle_time), float(threshold), window, self.step)
        self.state = metrics_kernel.State(capacity, len(self.input_labels))
        self.rows = 0  # rows fed
        self.has_lyapunov = False  # V and its derivatives fed (the VRP laws)
        self.layout = None  # set by for_run: where a chunk's log holds each column

    @classmethod
    def for_run(cls, scenario):
        """An accumulator fed by :func:`vrpguide.simulation.simulate.run_record`'s chunks of ``scenario``'s run."""
        from vrpguide.loop import closed_loop
        from vrpguide.simulation import metrics_kernel

        handle = metrics_kernel.kernel()
        if handle is None:
            raise RuntimeError("keep_every > 1 needs the compiled metrics kernel (a C compiler): none could be built")
        vehicle, law = scenario.vehicle, scenario.law
        accumulator = cls(handle, law, vehicle.input_layout.labels, scenario.settings.step, scenario.metrics_start,
                          scenario.path.leg_count)  # fmt: skip
        top = closed_loop.log_layout(vehicle, law).slices()
        pilot = closed_loop.log_layout(vehicle, law).offset("autopilot")
        angles = closed_loop.autopilot_log_layout(vehicle, law).slice("path_angles")
        accumulator.layout = {
            "errors": top["errors"], "body_errors": top["body_errors"], "applied": top["applied"],
            "lyapunov": top.get("lyapunov"), "path_angles": slice(pilot + angles.start, pilot + angles.stop),
        }  # fmt: skip
        return accumulator

    def feed(self, first_step, rows, count):
        """Feed ``count`` full-resolution rows of a run (``rows``: the chunk's arrays by name) from ``first_step``."""
        if count == 0:
            return
        log, where = rows["log"][:count], self.layout
        lyapunov = log[:, where["lyapunov"]] if where["lyapunov"] is not None and self.vrp_law else None
        self.feed_arrays(
            np.arange(first_step, first_step + count) * self.step, rows["legs"][:count], log[:, where["errors"]],
            log[:, where["body_errors"]], log[:, where["applied"]], rows["saturated"][:count], lyapunov,
            log[:, where["path_angles"]], first_step,
        )  # fmt: skip

    def feed_arrays(self, time, segment, errors, body_errors, applied, saturated, lyapunov, path_angles, first_row):
        """Feed rows given as the trajectory's arrays (any row strides)."""
        self.state.feed(self.handle, self.settings, time, segment, errors, body_errors, errors, applied, self.fins,
                        saturated, lyapunov, path_angles, first_row)  # fmt: skip
        self.rows += int(time.shape[0])
        self.has_lyapunov = lyapunov is not None

    def result(self):
        """The statistics with the run's ``steps``, ``duration_s`` and ``final_segment`` over every period."""
        values = {
            "steps": self.rows,
            "duration_s": float(self.rows * self.step),
            "final_segment": int(self.state.ranges[self.state.range_count - 1, 0]) if self.rows else 0,
        }
        values.update(self.statistics())
        return values

    def statistics(self):
        """The statistics of :func:`metrics` (every key after ``final_segment``) from the rows fed."""
        from vrpguide.simulation.metrics_kernel import R, T

        totals, count = self.state.totals, self.rows
        ranges = self.state.ranges[: self.state.range_count]
        nan = math.nan

        def rms(total, samples):
            return math.sqrt(total / samples) if samples else nan

        def largest(value, samples):
            return float(value) if samples else nan

        result = {}
        settled = int(totals[T["settled"]])
        for k, axis in enumerate(AXES):
            undefined = axis == "along" and not self.vrp_law
            result[f"rms_{axis}_track_m"] = nan if undefined else rms(totals[T[f"sq_all_{k}"]], count)
            result[f"max_abs_{axis}_track_m"] = nan if undefined else largest(totals[T[f"max_all_{k}"]], count)
            result[f"settled_rms_{axis}_track_m"] = nan if undefined else rms(totals[T[f"sq_settled_{k}"]], settled)
            result[f"settled_max_abs_{axis}_track_m"] = (
                nan if undefined else largest(totals[T[f"max_settled_{k}"]], settled)
            )
        result["convergence_time_s"] = [
            _time_after(row[R["last_outside"]], row[R["after_outside"]], row[R["t0"]], row[R["end"]]) for row in ranges
        ]
        result["convergence_threshold_m"] = self.threshold
        result["settle_time_s"] = self.settle_time
        result["rms_rudder_rad"] = rms(totals[T["sq_rudder"]], count)
        result["rms_stern_plane_rad"] = rms(totals[T["sq_stern"]], count)
        result["mean_abs_propeller_rpm"] = float(totals[T["abs_propeller"]] / count) if count else nan
        rates = int(totals[T["rates"]]) if count > 1 else 0
        result["mean_abs_rudder_rate_rad_s"] = float(totals[T["rate_rudder"]] / rates) if rates else nan
        result["mean_abs_stern_plane_rate_rad_s"] = float(totals[T["rate_stern"]] / rates) if rates else nan
        for k, label in enumerate(self.input_labels):
            result[f"saturated_{ACTUATOR_NAMES.get(label, label)}_s"] = float(
                int(totals[T[f"saturated_{k}"]]) * self.step
            )
        result["rms_rudder_rate_rad_s"] = rms(totals[T["rate_sq_rudder"]], rates)
        result["rms_stern_plane_rate_rad_s"] = rms(totals[T["rate_sq_stern"]], rates)
        window = {"start_s": self.start}
        for p, point in enumerate(POINTS):
            samples = int(totals[T[f"window_{p}"]])
            window[point] = {
                "rms_cross_track_m": rms(totals[T[f"window_sq_cross_{p}"]], samples),
                "rms_vertical_track_m": rms(totals[T[f"window_sq_vertical_{p}"]], samples),
                "max_cross_track_m": largest(totals[T[f"window_max_cross_{p}"]], samples),
                "max_vertical_track_m": largest(totals[T[f"window_max_vertical_{p}"]], samples),
                "samples": samples,
            }
        result["window"] = window
        switches = {}
        for p, point in enumerate(POINTS):
            settling = [
                _time_after(row[R[f"last_{p}"]], row[R[f"after_{p}"]], row[R["t0"]], row[R["end"]])
                for row in ranges[1:]
            ]
            overshoot = [
                float(row[R[f"over_{p}"]]) if row[R[f"side_{p}"]] != 0 and row[R[f"over_{p}"]] > 0.0 else 0.0
                for row in ranges[1:]
            ]
            switches[point] = {"settling_s": settling, "overshoot_m": overshoot}
        result["switches"] = switches
        for point in POINTS:
            settling = switches[point]["settling_s"]
            result[f"mean_settling_after_switch_{point}_s"] = _finite_mean(settling)
            result[f"unsettled_switches_{point}"] = int(np.count_nonzero(~np.isfinite(settling)))
            overshoot = switches[point]["overshoot_m"]
            result[f"max_overshoot_in_turns_{point}_m"] = float(max(overshoot)) if overshoot else nan
        names = ("vdot_positive_share", "rms_lyapunov_mismatch_m2_s", "max_lyapunov_mismatch_m2_s")
        if not self.has_lyapunov:
            result.update(dict.fromkeys(names, nan))
        else:
            share = float(totals[T["lyapunov_positive"]] / settled) if settled else nan
            result.update(zip(names, (share, rms(totals[T["lyapunov_sq"]], settled), largest(
                totals[T["lyapunov_max"]], count))))  # fmt: skip
        segments = []
        for row in ranges:
            elevation = float(row[R["elevation"]])
            samples = int(row[R["settled"]])
            entry = {
                "segment": int(row[R["segment"]]),
                "elevation_rad": elevation,
                "level": bool(abs(elevation) < 1e-9),
                "settled_samples": samples,
            }
            for k, axis in enumerate(AXES):
                entry[f"settled_rms_{axis}_track_m"] = rms(row[R[f"sq_{k}"]], samples)
                entry[f"settled_max_abs_{axis}_track_m"] = largest(row[R[f"max_{k}"]], samples)
            segments.append(entry)
        result["segments"] = segments
        return result


def _time_after(last, after, t0, end):
    """Convergence or settling time from a range's last row outside the ball: 0, NaN (at its end) or the time."""
    if last < 0:
        return 0.0
    if last == end - 1:
        return math.nan
    return float(after - t0)


def reference_metrics(traj, settle_time=SETTLE_TIME, threshold=THRESHOLD, start=None):
    """:func:`metrics` computed from the trajectory's rows in NumPy (the definition the compiled kernel follows)."""
    result = _header(traj)
    from vrpguide.loop import closed_loop

    settled = settled_mask(traj, settle_time)
    for k, axis in enumerate(AXES):
        undefined = axis == "along" and not closed_loop.is_vrp_law(traj.law)  # no particle, no along-track error
        result[f"rms_{axis}_track_m"] = math.nan if undefined else _rms(traj.errors[:, k])
        result[f"max_abs_{axis}_track_m"] = math.nan if undefined else _max_abs(traj.errors[:, k])
        result[f"settled_rms_{axis}_track_m"] = math.nan if undefined else _rms(traj.errors[settled, k])
        result[f"settled_max_abs_{axis}_track_m"] = math.nan if undefined else _max_abs(traj.errors[settled, k])
    result["convergence_time_s"] = convergence_times(traj, threshold)
    result["convergence_threshold_m"] = threshold
    result["settle_time_s"] = settle_time
    rudder, stern_plane, propeller = (traj.input_labels.index(label) for label in ("delta_r", "delta_s", "n"))
    result["rms_rudder_rad"] = _rms(traj.applied[:, rudder])
    result["rms_stern_plane_rad"] = _rms(traj.applied[:, stern_plane])
    result["mean_abs_propeller_rpm"] = float(np.mean(np.abs(traj.applied[:, propeller]))) if traj.steps else math.nan
    fins = [rudder, stern_plane]
    rates = np.abs(np.diff(traj.applied[:, fins], axis=0)) / traj.step if traj.steps > 1 else np.zeros((0, 2))
    result["mean_abs_rudder_rate_rad_s"] = float(rates[:, 0].mean()) if rates.size else math.nan
    result["mean_abs_stern_plane_rate_rad_s"] = float(rates[:, 1].mean()) if rates.size else math.nan
    for k, label in enumerate(traj.input_labels):
        result[f"saturated_{ACTUATOR_NAMES.get(label, label)}_s"] = float(traj.saturated[:, k].sum() * traj.step)
    if traj.steps > 1:
        result["rms_rudder_rate_rad_s"] = float(np.sqrt(np.mean(rates[:, 0] ** 2)))
        result["rms_stern_plane_rate_rad_s"] = float(np.sqrt(np.mean(rates[:, 1] ** 2)))
    else:
        result["rms_rudder_rate_rad_s"] = result["rms_stern_plane_rate_rad_s"] = math.nan
    result["window"] = window_metrics(traj, start)
    switches = switch_metrics(traj, threshold)
    result["switches"] = switches
    for point in POINTS:
        settling = switches[point]["settling_s"]
        result[f"mean_settling_after_switch_{point}_s"] = _finite_mean(settling)  # over the switches that settle
        result[f"unsettled_switches_{point}"] = int(np.count_nonzero(~np.isfinite(settling)))
        overshoot = switches[point]["overshoot_m"]
        result[f"max_overshoot_in_turns_{point}_m"] = float(max(overshoot)) if overshoot else math.nan
    result.update(lyapunov_metrics(traj, settle_time))
    result["segments"] = segment_metrics(traj, settle_time)
    return result
