"""Summaries and figures of a sweep folder written by :func:`vrpguide.simulation.sweep.run_sweep`.

* :func:`summarize`: per status the count and fraction with a Wilson score
  interval; per numeric metric ``n``, mean, standard deviation (ddof = 1),
  median, 5th and 95th percentiles (numpy's linear interpolation), each with a
  percentile-bootstrap confidence interval (``resamples`` resamples of the
  runs, seeded); the Spearman rank correlation of each metric with each
  numeric factor; and the percentile bands of the envelope series.
* :func:`write_summary_figures`: ``status``, ``hist_<metric>``,
  ``sensitivity_<metric>`` (the metric against each factor, coloured by
  status, with the mean per bin of the factor) and ``envelope_<series>``
  (5-95 % and 25-75 % bands and the median over time).

A metric counts the runs with a finite value (NaN and null are left out; runs
with status ``"error"`` have none); ``statuses`` restricts the runs to some
statuses.  Envelopes (``envelopes.parquet``, see the sweep module) are
time-binned series on a grid common to all runs; the bands at a time use the
runs with a finite value there.
"""

import json
import math
import pathlib
import re
import statistics
import warnings
import zlib

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq

from vrpguide.simulation.sweep import ENVELOPES_FILE, FIXED_COLUMNS, MANIFEST_FILE, RUNS_FILE, STATUS_COLUMNS

RESAMPLES = 1000
CONFIDENCE = 0.95
BOOTSTRAP_SEED = 0
BOOTSTRAP_BLOCK = 2_000_000  # resampled values held at once (memory of about 16 MB)
BAND_PERCENTILES = (5, 25, 50, 75, 95)
SENSITIVITY_BINS = 10  # bins of a factor for the binned mean; factors with at most this many values use each value
FIGURE_FOLDER = "figures"


def _mean(x):
    return np.mean(x, axis=-1)


def _std(x):
    return np.std(x, axis=-1, ddof=1) if x.shape[-1] > 1 else np.full(x.shape[:-1], np.nan)


def _median(x):
    return np.median(x, axis=-1)


def _p5(x):
    return np.percentile(x, 5, axis=-1)


def _p95(x):
    return np.percentile(x, 95, axis=-1)


STATISTICS = {"mean": _mean, "std": _std, "median": _median, "p5": _p5, "p95": _p95}


def _number(value):
    value = float(value)
    return value if math.isfinite(value) else None


def bootstrap(values, functions=STATISTICS, resamples=RESAMPLES, confidence=CONFIDENCE, seed=BOOTSTRAP_SEED) -> dict:
    """Each statistic of ``values`` with its percentile-bootstrap interval: ``{name: (value, low, high)}``.

    The ``resamples`` resamples (with replacement, of the same size) are drawn
    once from ``numpy.random.default_rng(seed)`` and shared by the statistics;
    the interval is the ``(1 -/+ confidence) / 2`` quantiles of the resampled
    statistic.  Fewer than two values give NaN intervals.
    """
    values = np.asarray(values, dtype=float)
    result = {name: [float(function(values)) if values.size else math.nan] for name, function in functions.items()}
    if values.size < 2:
        return {name: (value[0], math.nan, math.nan) for name, value in result.items()}
    rng = np.random.default_rng(seed)
    replicas = {name: [] for name in functions}
    block = max(1, BOOTSTRAP_BLOCK // values.size)
    for start in range(0, resamples, block):
        sample = values[rng.integers(0, values.size, size=(min(block, resamples - start), values.size))]
        for name, function in functions.items():
            replicas[name].append(function(sample))
    tails = ((1.0 - confidence) / 2.0, (1.0 + confidence) / 2.0)
    out = {}
    for name, (value,) in result.items():
        low, high = np.quantile(np.concatenate(replicas[name]), tails)
        out[name] = (value, float(low), float(high))
    return out


def wilson_interval(count: int, total: int, confidence: float = CONFIDENCE) -> tuple:
    """Wilson score interval of a proportion ``count / total`` (NaN for ``total == 0``)."""
    if total == 0:
        return math.nan, math.nan
    z = statistics.NormalDist().inv_cdf((1.0 + confidence) / 2.0)
    p = count / total
    centre = (p + z * z / (2 * total)) / (1 + z * z / total)
    half = z * math.sqrt(p * (1 - p) / total + z * z / (4 * total * total)) / (1 + z * z / total)
    low = 0.0 if count == 0 else max(0.0, centre - half)  # the closed form gives 0 and 1 there; no rounding error
    high = 1.0 if count == total else min(1.0, centre + half)
    return low, high


def _units(schema):
    return {f.name: f.metadata[b"units"].decode("utf-8") for f in schema if f.metadata and b"units" in f.metadata}


def _factor_names(runs, manifest):
    names = [f["name"] for f in manifest.get("factors", [])]
    return [n for n in names if n in runs.column_names]


def _metric_names(runs, factors):
    taken = set(FIXED_COLUMNS) | set(STATUS_COLUMNS) | set(factors)
    return [
        f.name
        for f in runs.schema
        if f.name not in taken and (pa.types.is_integer(f.type) or pa.types.is_floating(f.type))
    ]


def _load(out_dir, statuses):
    out = pathlib.Path(out_dir)
    manifest = json.loads((out / MANIFEST_FILE).read_text(encoding="utf-8"))
    runs = pq.read_table(out / RUNS_FILE)
    everything = runs
    if statuses is not None:
        runs = runs.filter(pc.is_in(runs["status"], value_set=pa.array(list(statuses), pa.string())))
    envelopes = pq.read_table(out / ENVELOPES_FILE) if (out / ENVELOPES_FILE).exists() else None
    if envelopes is not None:
        envelopes = envelopes.filter(pc.is_in(envelopes["run_id"], value_set=runs["run_id"]))
    return out, manifest, everything, runs, envelopes


def _finite(column):
    values = np.asarray(column.to_numpy(zero_copy_only=False), dtype=float)
    return np.isfinite(values), values


def envelope_bands(envelopes, name, percentiles=BAND_PERCENTILES) -> dict:
    """Percentiles over runs of the envelope series ``name`` at each time: ``{"time_s", "n", "p5", ...}``."""
    times, time_index = np.unique(envelopes["time_s"].to_numpy(), return_inverse=True)
    _, run_index = np.unique(envelopes["run_id"].to_numpy(), return_inverse=True)
    matrix = np.full((run_index.max() + 1 if run_index.size else 0, times.size), np.nan)
    matrix[run_index, time_index] = np.asarray(envelopes[name].to_numpy(zero_copy_only=False), dtype=float)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a time with no finite value gives NaN
        bands = np.nanpercentile(matrix, percentiles, axis=0) if matrix.size else np.zeros((len(percentiles), 0))
    out = {"time_s": times.tolist(), "n": np.isfinite(matrix).sum(axis=0).tolist()}
    for p, band in zip(percentiles, bands):
        out[f"p{p}"] = [_number(v) for v in band]
    return out


def _spearman(x, y):
    from scipy import stats

    if x.size < 3 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return None
    return _number(stats.spearmanr(x, y).statistic)


def summarize(
    out_dir, *, statuses=None, resamples: int = RESAMPLES, confidence: float = CONFIDENCE, seed: int = BOOTSTRAP_SEED
) -> dict:
    """The summary of a sweep folder as a JSON-ready dict (non-finite numbers become None).

    Keys: ``runs`` (rows of runs.parquet), ``run_count`` and ``sweep_status``
    (from the manifest), ``status`` ({status: count, fraction, ci_low,
    ci_high} over all runs), ``metrics`` ({metric: units, n, and mean, std,
    median, p5, p95 each as {value, ci_low, ci_high}}), ``sensitivity``
    ({metric: {factor: Spearman rho}}), ``envelopes`` ({series: units, time_s,
    n, p5, p25, p50, p75, p95}) and ``bootstrap`` (its settings).  Metric
    ``k``'s bootstrap seed is ``[seed, crc32(name)]``, so a metric's interval
    does not depend on the other metrics.
    """
    _, manifest, everything, runs, envelopes = _load(out_dir, statuses)
    units = _units(everything.schema)
    total = everything.num_rows
    status = {}
    counts = {}
    for value in everything["status"].to_pylist():
        counts[value] = counts.get(value, 0) + 1
    for name in sorted(counts):
        low, high = wilson_interval(counts[name], total, confidence)
        status[name] = {"count": counts[name], "fraction": counts[name] / total, "ci_low": low, "ci_high": high}
    factors = _factor_names(runs, manifest)
    numeric_factors = [
        f
        for f in factors
        if pa.types.is_integer(runs.schema.field(f).type) or pa.types.is_floating(runs.schema.field(f).type)
    ]
    metrics, sensitivity = {}, {}
    for name in _metric_names(runs, factors):
        finite, values = _finite(runs[name])
        stats = bootstrap(values[finite], STATISTICS, resamples, confidence, [seed, zlib.crc32(name.encode("utf-8"))])
        entry = {"units": units.get(name), "n": int(finite.sum())}
        for key, (value, low, high) in stats.items():
            entry[key] = {"value": _number(value), "ci_low": _number(low), "ci_high": _number(high)}
        metrics[name] = entry
        sensitivity[name] = {f: _spearman(_finite(runs[f])[1][finite], values[finite]) for f in numeric_factors}
    bands = {}
    if envelopes is not None:
        for name in envelopes.column_names[2:]:
            bands[name] = {
                "units": units.get(name) or _units(envelopes.schema).get(name),
                **envelope_bands(envelopes, name),
            }
    return {
        "runs": total,
        "run_count": manifest.get("run_count"),
        "sweep_status": manifest.get("status"),
        "statuses_included": "all" if statuses is None else sorted(statuses),
        "status": status,
        "metrics": metrics,
        "sensitivity": sensitivity,
        "envelopes": bands,
        "bootstrap": {"resamples": resamples, "confidence": confidence, "seed": seed, "method": "percentile"},
    }


def write_summary(out_dir, summary=None, **options) -> pathlib.Path:
    """Write ``summary`` (default: :func:`summarize` with ``options``) to ``out_dir/summary.json``; returns its
    path."""
    path = pathlib.Path(out_dir) / "summary.json"
    summary = summarize(out_dir, **options) if summary is None else summary
    path.write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    return path


# ----------------------------------------------------------------------------- figures


def _figure(width, height):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(figure)
    return figure


def _label(name, units):
    unit = units.get(name)
    return f"{name} [{unit}]" if unit else name


def _file_name(prefix, name, format):
    return f"{prefix}_{re.sub(r'[^A-Za-z0-9_.-]+', '_', name)}.{format}"


def _log_scale(values):
    """True for positive values with a long upper tail (maximum above 20 times the median): shown on a log axis."""
    return values.size > 1 and float(np.min(values)) > 0 and float(np.max(values)) > 20.0 * float(np.median(values))


def _robust_range(values, log=False):
    """``(low, high, outside)``: the full range with a margin, or the 0.5-99.5 % range when outliers would squash it."""
    if log:
        low, high = float(np.min(values)), float(np.max(values))
        return low / 1.3, high * 1.3, 0
    low, high = float(np.min(values)), float(np.max(values))
    p_low, p_high = (float(v) for v in np.percentile(values, [0.5, 99.5]))
    if high - low > 4.0 * (p_high - p_low) and p_high > p_low:
        low, high = p_low, p_high
    if high == low:
        low, high = low - 0.5, high + 0.5
    margin = 0.05 * (high - low)
    low, high = low - margin, high + margin
    outside = int(np.sum((values < low) | (values > high)))
    return low, high, outside


def _status_colours(statuses):
    from matplotlib import colormaps

    palette = colormaps["tab10"].colors
    return {s: palette[k % len(palette)] for k, s in enumerate(sorted(statuses))}


def _status_figure(summary, path):
    names = list(summary["status"])
    figure = _figure(7.0, 1.0 + 0.45 * max(len(names), 1))
    ax = figure.add_subplot()
    fractions = np.array([summary["status"][n]["fraction"] for n in names])
    low = fractions - np.array([summary["status"][n]["ci_low"] for n in names])
    high = np.array([summary["status"][n]["ci_high"] for n in names]) - fractions
    labels = [f"{n} ({summary['status'][n]['count']})" for n in names]
    ax.barh(labels, 100 * fractions, xerr=100 * np.vstack([low, high]), color="tab:blue", capsize=3)
    ax.set_xlim(0, 105)
    ax.set_xlabel(f"runs [%] (of {summary['runs']}; bars: Wilson 95 % interval)")
    ax.set_title("Run status")
    ax.invert_yaxis()
    figure.savefig(path)


def _histogram(name, values, entry, units, path):
    figure = _figure(7.0, 4.0)
    ax = figure.add_subplot()
    log = _log_scale(values)
    low, high, outside = _robust_range(values, log)
    count = min(60, max(20, int(2 * np.sqrt(values.size))))
    bins = np.geomspace(low, high, count + 1) if log else np.linspace(low, high, count + 1)
    ax.hist(values, bins=bins, color="tab:blue", alpha=0.75)
    if log:
        ax.set_xscale("log")
    ax.set_xlim(low, high)
    for key, style, text in (
        ("mean", "-", "mean"),
        ("median", "--", "median"),
        ("p5", ":", "5 / 95 %"),
        ("p95", ":", None),
    ):
        value = entry[key]["value"]
        if value is not None and low <= value <= high:
            ax.axvline(value, color="black", linestyle=style, linewidth=1.2, label=text)
    mean = entry["mean"]
    title = f"{name}: n = {entry['n']}"
    if mean["ci_low"] is not None:
        title += f", mean {mean['value']:.4g} (95 % CI {mean['ci_low']:.4g} to {mean['ci_high']:.4g})"
    ax.set_title(title, fontsize=10)
    ax.set_xlabel(_label(name, units))
    ax.set_ylabel("runs")
    if outside:
        ax.text(
            0.99,
            0.97,
            f"{outside} runs outside the range shown",
            transform=ax.transAxes,
            ha="right",
            va="top",
            fontsize=8,
        )
    ax.legend(loc="best", fontsize=8)
    figure.savefig(path)


def _sensitivity(name, runs, factors, declared, units, path):
    finite, values = _finite(runs[name])
    statuses = np.array(runs["status"].to_pylist(), dtype=object)
    colours = _status_colours(set(statuses[finite]))
    columns = min(3, len(factors))
    rows = math.ceil(len(factors) / columns)
    figure = _figure(4.0 * columns, 3.2 * rows)
    log = _log_scale(values[finite])
    low, high, outside = _robust_range(values[finite], log)
    jitter = np.random.default_rng(0).uniform(-0.15, 0.15, values.size)
    for k, factor in enumerate(factors):
        ax = figure.add_subplot(rows, columns, k + 1)
        column = runs[factor].to_pylist()
        numeric = pa.types.is_integer(runs[factor].type) or pa.types.is_floating(runs[factor].type)
        levels = declared.get(factor) or sorted(set(column))
        if numeric and len(levels) > SENSITIVITY_BINS:
            x = np.asarray(column, dtype=float)
            edges = np.linspace(x.min(), x.max(), SENSITIVITY_BINS + 1)
            which = np.clip(np.digitize(x, edges) - 1, 0, SENSITIVITY_BINS - 1)
            centres = 0.5 * (edges[:-1] + edges[1:])
            means = [
                np.mean(values[finite & (which == b)]) if np.any(finite & (which == b)) else np.nan
                for b in range(SENSITIVITY_BINS)
            ]
            positions = x
        else:
            index = {level: j for j, level in enumerate(levels)}
            level_of = np.array([index[v] for v in column])
            positions = np.asarray(levels, dtype=float)[level_of] if numeric else level_of.astype(float)
            centres = np.asarray(levels, dtype=float) if numeric else np.arange(len(levels), dtype=float)
            spread = (np.ptp(centres) / max(len(levels), 1)) if numeric and len(levels) > 1 else 1.0
            positions = positions + jitter * spread
            means = [
                np.mean(values[finite & (level_of == j)]) if np.any(finite & (level_of == j)) else np.nan
                for j in range(len(levels))
            ]
            if not numeric:
                ax.set_xticks(centres, [str(v) for v in levels])
                ax.set_xlim(-0.5, len(levels) - 0.5)
        for status, colour in colours.items():
            mask = finite & (statuses == status)
            ax.scatter(positions[mask], values[mask], s=8, color=colour, alpha=0.6, label=status, linewidths=0)
        style = "k-o" if numeric else "ks"
        ax.plot(centres, means, style, markersize=4, linewidth=1.4, label="mean per bin or level")
        ax.set_ylim(low, high)
        if log:
            ax.set_yscale("log")
        ax.set_xlabel(_label(factor, units))
        ax.set_ylabel(_label(name, units))
        if k == 0:
            handles, labels = ax.get_legend_handles_labels()
    figure.legend(handles, labels, loc="outside right upper", fontsize=8, markerscale=2)
    title = f"{name} against each factor (n = {int(finite.sum())})"
    if outside:
        title += f"; {outside} runs outside the range shown"
    figure.suptitle(title, fontsize=11)
    figure.savefig(path)


def _envelope_figure(name, bands, path):
    figure = _figure(7.0, 4.0)
    ax = figure.add_subplot()
    t = np.asarray(bands["time_s"])
    band = {p: np.array([np.nan if v is None else v for v in bands[f"p{p}"]]) for p in BAND_PERCENTILES}
    ax.fill_between(t, band[5], band[95], color="tab:blue", alpha=0.2, label="5-95 %")
    ax.fill_between(t, band[25], band[75], color="tab:blue", alpha=0.4, label="25-75 %")
    ax.plot(t, band[50], color="tab:blue", linewidth=1.8, label="median")
    unit = bands.get("units")
    ax.set_xlabel("time [s]")
    ax.set_ylabel(f"{name} [{unit}]" if unit else name)
    counts = bands["n"]
    runs = (
        f"{counts[0]} runs"
        if counts and min(counts) == max(counts)
        else f"{max(counts, default=0)} to {min(counts, default=0)} runs"
    )
    ax.set_title(f"{name}: percentiles over {runs} with a value at that time", fontsize=10)
    ax.set_xlim(t.min() if t.size else 0, t.max() if t.size else 1)
    ax.legend(fontsize=8)
    figure.savefig(path)


def write_summary_figures(
    out_dir,
    format: str = "png",
    *,
    statuses=None,
    folder: str = FIGURE_FOLDER,
    resamples: int = RESAMPLES,
    summary=None,
) -> list:
    """Write the summary figures into ``out_dir/folder``; returns their paths (see the module docstring).

    ``summary``: the :func:`summarize` of the same folder and ``statuses`` when it is at hand (else computed).
    """
    out, manifest, everything, runs, _ = _load(out_dir, statuses)
    if summary is None:
        summary = summarize(out_dir, statuses=statuses, resamples=resamples)  # the numbers of summary.json
    units = _units(everything.schema)
    target = out / folder
    target.mkdir(exist_ok=True)
    paths = [target / f"status.{format}"]
    _status_figure(summary, paths[-1])
    factors = _factor_names(runs, manifest)
    declared = {f["name"]: f["levels"] for f in manifest.get("factors", []) if "levels" in f}
    for name in _metric_names(runs, factors):
        finite, values = _finite(runs[name])
        if not finite.any():
            continue
        paths.append(target / _file_name("hist", name, format))
        _histogram(name, values[finite], summary["metrics"][name], units, paths[-1])
        if factors:
            paths.append(target / _file_name("sensitivity", name, format))
            _sensitivity(name, runs, factors, declared, units, paths[-1])
    for name, bands in summary["envelopes"].items():
        paths.append(target / _file_name("envelope", name, format))
        _envelope_figure(name, bands, paths[-1])
    return paths
