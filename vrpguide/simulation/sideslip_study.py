"""What sideslip compensation changes: the VRP law with and without it on the paper's scenarios and MSS's.

Each of ``paper-ideal``, ``paper-current`` and ``mss-remus100`` is flown with
seeds ``0 .. runs - 1`` by the VRP law as the paper has it (``"vrp"``) and with
sideslip compensation (``"vrp_sideslip"``, :mod:`vrpguide.guidance.sideslip`),
on the same noise and current (a paired design).  Per run: the share of
settled samples at which ``V`` grows along the actual motion, the RMS of the
mismatch ``V_dot(nu) - V_dot(nu_c)``
(:func:`vrpguide.simulation.metrics.lyapunov_metrics`), and the cross- and
vertical-track RMS at the VRP and at the body origin over the window from
``max(the scenario's [metrics] start, 60 s)``, overall and away from the
switches (:func:`vrpguide.simulation.head_to_head.run_metrics`).  Each
scenario with measurement noise is also flown without it (``"<name>, no noise"``),
for the Lyapunov metrics only: with the noise, ``V`` is tiny on the settled
stretches and the sign of ``V_dot`` there is the noise's.  The table gives the
mean over the seeds with a 95 % percentile-bootstrap interval.

From the command line (the README's table)::

    python -m vrpguide.simulation.sideslip_study --runs 10 --out results/sideslip
"""

import argparse
import concurrent.futures
import json
import os
import pathlib
import sys

from vrpguide.simulation import head_to_head, metrics, scenario, simulate

SCENARIOS = ("paper-ideal", "paper-current", "mss-remus100")
LAWS = ("vrp", "vrp_sideslip")
WINDOW_START = head_to_head.WINDOW_START  # s, the earliest start of the window metrics
NO_NOISE = ", no noise"  # the suffix of a scenario flown without measurement noise
LYAPUNOV_METRICS = (
    ("vdot_positive_share", "settled samples with V_dot > 0", "-"),
    ("rms_lyapunov_mismatch_m2_s", "RMS of the V_dot mismatch (settled)", "m^2/s"),
)
METRICS = LYAPUNOV_METRICS + (
    ("rms_cross_track_vrp_m", "RMS cross-track, VRP", "m"),
    ("rms_cross_track_body_origin_m", "RMS cross-track, body origin", "m"),
    ("rms_vertical_track_vrp_m", "RMS vertical-track, VRP", "m"),
    ("rms_vertical_track_body_origin_m", "RMS vertical-track, body origin", "m"),
    ("settled_rms_cross_track_vrp_m", "RMS cross-track away from switches, VRP", "m"),
    ("settled_rms_cross_track_body_origin_m", "RMS cross-track away from switches, body origin", "m"),
)


def run(runs, scenarios=SCENARIOS, threads=None, backend="auto"):
    """Rows ``{"scenario", "law", "seed", <metrics>}`` of every scenario (with and without noise), law and seed
    ``0 .. runs - 1``."""

    bases = {name: scenario.builtin(name) for name in scenarios}  # read and checked once, not per run

    def one(task):
        name, law, seed = task
        case = bases[name.removesuffix(NO_NOISE)].replace(law=law)
        if name.endswith(NO_NOISE):
            case = case.replace(noise=scenario.MeasurementNoise(0.0, 0.0))
        traj = simulate.simulate(case, seed=seed, backend=backend)
        start = max(case.metrics_start, WINDOW_START)
        row = {"scenario": name, "seed": seed, **head_to_head.run_metrics(traj, start)}
        row.update(metrics.lyapunov_metrics(traj))
        return row

    def noisy(name):
        noise = bases[name].noise
        return noise.position_std > 0.0 or noise.attitude_std > 0.0

    # A scenario without measurement noise (mss-remus100, as MSS runs it) has no noise-free twin to add.
    names = [variant for name in scenarios for variant in ((name, name + NO_NOISE) if noisy(name) else (name,))]
    tasks = [(name, law, seed) for name in names for law in LAWS for seed in range(runs)]
    with concurrent.futures.ThreadPoolExecutor(max_workers=int(threads or os.cpu_count() or 1)) as pool:
        return list(pool.map(one, tasks))


def summarize(rows, resamples=2000):
    """``{scenario: {law: {metric: {"mean", "low", "high"}}}}`` (95 % bootstrap intervals over the seeds)."""
    summary = {}
    for row in rows:
        summary.setdefault(row["scenario"], {}).setdefault(row["law"], [])
    for name, laws in summary.items():
        for law in laws:
            mine = [row for row in rows if row["scenario"] == name and row["law"] == law]
            laws[law] = {}
            for key, _, _ in METRICS:
                mean, low, high = head_to_head.bootstrap_interval([row[key] for row in mine], resamples=resamples)
                laws[law][key] = {"mean": mean, "low": low, "high": high, "runs": len(mine)}
    return summary


def table(summary):
    """A Markdown table: per scenario and metric, the VRP law and the compensated law, mean [95 % CI]."""
    lines = ["| scenario | metric | VRP law | with sideslip compensation |", "| --- | --- | --- | --- |"]
    for name, laws in summary.items():
        for key, title, unit in LYAPUNOV_METRICS if name.endswith(NO_NOISE) else METRICS:
            digits = 4 if key == "rms_lyapunov_mismatch_m2_s" else 3
            cells = [
                f"{laws[law][key]['mean']:.{digits}f} [{laws[law][key]['low']:.{digits}f}, "
                f"{laws[law][key]['high']:.{digits}f}]"
                for law in LAWS
            ]
            lines.append(f"| {name} | {title} ({unit}) | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv=None):
    """``python -m vrpguide.simulation.sideslip_study``: run, write rows, summary and table."""
    parser = argparse.ArgumentParser(
        prog="python -m vrpguide.simulation.sideslip_study", description=__doc__.split("\n")[0]
    )
    parser.add_argument("--runs", type=int, default=10, help="seeds per scenario and law (default 10)")
    parser.add_argument("--out", type=pathlib.Path, required=True, help="folder for rows.json, summary.json, table.md")
    args = parser.parse_args(argv)
    if args.runs < 1:
        parser.error(f"--runs must be >= 1, got {args.runs}")
    rows = run(args.runs)
    summary = summarize(rows)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "rows.json").write_text(json.dumps(head_to_head._jsonable(rows), indent=1))
    (args.out / "summary.json").write_text(json.dumps(head_to_head._jsonable(summary), indent=1))
    text = table(summary)
    (args.out / "table.md").write_text(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
