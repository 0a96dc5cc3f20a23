"""The ``vrpguide`` command line: ``verify``, ``simulate``, ``sweep``, ``export``,
``export-c``, ``manoeuvre``, ``bench``.

Every mistake of the user (a bad option, scenario, output folder or file) ends
with one line ``vrpguide <command>: error: ...`` on stderr and exit status 2;
output folders are checked before any work starts.
"""

import argparse
import dataclasses
import json
import math
import os
import pathlib
import sys
import tempfile
import threading
import traceback

INTERRUPTED = 130  # the exit status after SIGINT or SIGTERM (128 + SIGINT, as shells report Ctrl-C)
# The exit status of a defect (an unexpected exception), apart from 1 (mission not complete) and 2 (use).
INTERNAL_ERROR = 3
BROKEN_PIPE = 141  # 128 + SIGPIPE: the output's reader went away
FIGURE_FORMATS = ("png", "pdf", "svg")
MANOEUVRES = ("turning-circle", "zigzag", "step")


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line ``<prog>: error: <message>`` and exit status 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def _positive(kind, name):
    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a {kind.__name__} > 0, got {text!r}") from None
        if not value > 0:
            raise argparse.ArgumentTypeError(f"{name} must be > 0, got {text!r}")
        return value

    return parse


def _within(kind, name, low, high, unit=""):
    """An argparse type: a ``kind`` number in ``[low, high]``; the message names the option and the range."""

    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            value = None
        if value is None or not low <= value <= high:
            what = "an integer" if kind is int else "a number"
            raise argparse.ArgumentTypeError(f"{name} must be {what} in [{low}, {high}]{unit}, got {text!r}")
        return value

    return parse


MAX_BATCH_RUNS = 100_000  # runs of one batch: their metrics stay in memory (vrpguide sweep streams to Parquet)
MAX_SEED = 2**63 - 1  # seeds are stored as 64-bit integers (trajectory.nc, runs.parquet)
MAX_DPI = 1200.0  # a 6.4 x 4.8 inch figure at 1200 dpi is 44 megapixels


def output_folder(value, option="--out"):
    """The folder ``value`` for results, checked (not created): it is a folder or can be made one, and writable.

    Raises
    ------
    ValueError
        ``value`` is a file, lies under a file, or neither it nor the folder it
        would be created in is writable; the message names the path and the reason.
    """
    folder = pathlib.Path(value)
    if folder.exists() and not folder.is_dir():
        raise ValueError(f"{option} {value}: is a file, not a folder")
    existing = folder
    while not existing.exists() and existing.parent != existing:
        existing = existing.parent  # the closest existing folder (or file) on the way up
    if not existing.is_dir():
        raise ValueError(f"{option} {value}: {existing} is a file, so no folder can be made under it")
    try:
        with tempfile.TemporaryFile(dir=existing):
            pass
    except OSError as error:
        where = "the folder" if existing == folder else f"{existing}, where it would be created,"
        raise ValueError(f"{option} {value}: {where} is not writable ({error.strerror})") from None
    return folder


def _make_folder(folder, option="--out"):
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise ValueError(f"{option} {folder}: cannot create the folder ({error.strerror})") from None
    return folder


def _jsonable(value):
    """Replace NaN and infinities (not JSON) by None, recursively."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    return value


def _dump(value):
    return json.dumps(_jsonable(value), indent=2)


def _write_atomically(path, text):
    """Write ``text`` to ``path`` through a temporary file and a rename: never a half-written file."""
    handle, partial = tempfile.mkstemp(prefix=f".{path.name}-", dir=path.parent)
    with os.fdopen(handle, "w", encoding="utf-8") as stream:
        stream.write(text)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(partial, 0o666 & ~umask)  # the permissions of any other file written here (mkstemp makes it 0600)
    os.replace(partial, path)


def _require_compiled(case, backend, fused=False):
    """For ``--backend compiled`` (and ``--fused``): the library the run uses must exist (the committed one, or
    the variant of a curved path or quaternion attitude); one error, no fallback notice."""
    from vrpguide.native import compiled, variants

    if fused and backend == "vm":
        raise ValueError("--fused needs the compiled backend (--backend auto or compiled), not vm")
    if not (backend == "compiled" or fused):
        return
    if case.is_committed_structure:
        available = compiled.default_library(case.vehicle, False, fused) is not None
        reason = None if available else compiled.unavailable_reason(case.vehicle, fused)
    else:
        variant = variants.Variant(case.vehicle, case.law, case.attitude, case.structure)
        available = variants.library(variant, False, fused) is not None
        reason = None if available else variants.unavailable_reason(variant, fused)
    if not available:
        raise RuntimeError(f"backend 'compiled'{' (fused)' if fused else ''} is not available: {reason}")


def _verify(args):
    from vrpguide import vehicles
    from vrpguide.analysis import verify

    results = verify.run(vehicles.get(args.vehicle))
    print(_dump(verify.as_json(results)) if args.json else verify.format_table(results))
    return verify.exit_status(results)


SIMULATE_SUMMARY = (
    ("law", "guidance law", ""),
    ("status", "status", ""),
    ("missed_spheres", "spheres of acceptance missed", ""),
    ("steps", "steps", ""),
    ("duration_s", "simulated time", "s"),
    ("wall_s", "wall time", "s"),
    ("rms_along_track_m", "RMS along-track error x_e", "m"),
    ("rms_cross_track_m", "RMS cross-track error y_e", "m"),
    ("rms_vertical_track_m", "RMS vertical-track error z_e", "m"),
    ("max_abs_along_track_m", "max |x_e|", "m"),
    ("max_abs_cross_track_m", "max |y_e|", "m"),
    ("max_abs_vertical_track_m", "max |z_e|", "m"),
    ("settled_rms_cross_track_m", "settled RMS y_e (away from switches)", "m"),
    ("settled_rms_vertical_track_m", "settled RMS z_e (away from switches)", "m"),
    ("saturated_rudder_s", "rudder saturated", "s"),
    ("saturated_stern_plane_s", "stern plane saturated", "s"),
    ("saturated_propeller_s", "propeller saturated", "s"),
    ("vdot_positive_share", "settled samples with V_dot > 0", ""),
    ("rms_lyapunov_mismatch_m2_s", "RMS V_dot mismatch (settled)", "m^2/s"),
)


def _print_metrics(values):
    print(values.get("status_detail", ""))
    for key, label, unit in SIMULATE_SUMMARY:
        value = values[key]
        if value is None or (isinstance(value, float) and not math.isfinite(value)):
            shown, unit = "- (no settled samples)" if key.startswith("settled") else "-", ""
        else:
            shown = f"{value:.4g}" if isinstance(value, float) else str(value)
        print(f"  {label:40s} {shown} {unit}".rstrip())
    window = values["window"]
    print(f"  from t = {window['start_s']:g} s, relative to the active leg:")
    for point, title in (("body_origin", "body origin"), ("vrp", "VRP")):
        row = window[point]
        print(
            f"    {title:12s} RMS y_e {row['rms_cross_track_m']:.4g} m, z_e {row['rms_vertical_track_m']:.4g} m; "
            f"max |y_e| {row['max_cross_track_m']:.4g} m, |z_e| {row['max_vertical_track_m']:.4g} m"
        )


def _simulate(args):
    if args.seed + args.runs - 1 > MAX_SEED:
        raise ValueError(f"--seed + --runs - 1 must be at most {MAX_SEED} (the last run's seed), got "
                         f"{args.seed} + {args.runs} - 1")  # fmt: skip
    from vrpguide.simulation import scenario

    case = scenario.resolve(args.scenario)
    if args.guidance is not None:
        case = case.replace(law=args.guidance)
    if args.duration is not None:
        case = case.replace(duration=args.duration)
    out = output_folder(args.out) if args.out else None  # before any run
    _require_compiled(case, args.backend, args.fused)
    from vrpguide.analysis import plots
    from vrpguide.simulation import metrics, simulate

    if args.runs > 1:
        return _simulate_batch(case, args, out)
    traj = simulate.simulate(
        case, seed=args.seed, backend=args.backend, progress=not args.json, keep_every=args.keep_every, fused=args.fused
    )
    values = metrics.metrics(traj)
    if out is not None:
        _make_folder(out)
        traj.save(out / "trajectory.nc", scenario=case)
        (out / "scenario.toml").write_text(scenario.to_toml(case), encoding="utf-8")
        (out / "metrics.json").write_text(_dump(values))
        paths = []
        if not args.no_figures:
            paths = plots.write_figures(
                traj,
                case.path.waypoints,
                out,
                case.vehicle,
                format=args.format,
                dpi=args.dpi,
                rate_limits=case.settings.rate_limits,
                route=case.path,
            )
    if args.json:
        print(_dump(values))
    else:
        _print_metrics(values)
        if out is not None:
            figures = f" and {args.format.upper()} figures" if paths else ""
            print(f"wrote trajectory.nc, scenario.toml, metrics.json{figures} to {out}")
    if traj.status != "complete":
        print(f"vrpguide simulate: the run did not complete its mission ({traj.status}): {traj.status_detail}",
              file=sys.stderr)  # fmt: skip
    return 0 if traj.status == "complete" else 1


def _sweep(args):
    from vrpguide.native import compiled
    from vrpguide.simulation import designs, scenario, sweep, sweep_run, sweep_summary

    spec = designs.load_spec(args.spec)
    out = pathlib.Path(args.out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} is a file; give a folder for the sweep's results")
    if not args.summary_only:
        try:
            run = sweep_run.ScenarioRun.of(spec.scenario_path or spec.scenario, backend=args.backend)
        except scenario.ScenarioError as error:
            raise designs.SpecError(f"sweep spec {spec.source}: scenario: {error}") from None
        sweep_run.check_factors(run, spec)
        units = sweep_run.factor_units(spec)
        compiler = compiled.find_compiler()
        try:
            result = sweep.run_sweep(
                spec,
                out,
                run,
                executor=args.executor,
                workers=args.workers,
                scheduler=args.scheduler,
                dask_local=args.dask_local,
                progress=not args.json,
                units=units,
                compiler=compiled._compiler_identity(compiler) if compiler else None,
            )
        except sweep.SweepInterrupted as stop:
            print(f"vrpguide sweep: {stop}", file=sys.stderr)
            return stop.exit_status
        text = (
            f"{result.runs_finished} of {result.runs_total} runs in {out} ({result.runs_executed} run now, "
            f"{result.wall_s:.1f} s, {result.backend} with {result.workers} workers): {result.status_counts}"
        )
        report = dataclasses.asdict(result) | {"out_dir": str(result.out_dir)}
    else:
        text, report = f"summary of {out}", {}
    if args.summary or args.summary_only:
        if not (out / "runs.parquet").is_file():
            raise ValueError(f"{out} holds no runs.parquet: run the sweep first")
        summary = sweep_summary.summarize(out)  # once, for the file, the figures and the report
        summary_path = sweep_summary.write_summary(out, summary)
        figures = sweep_summary.write_summary_figures(out, format=args.format, summary=summary)
        text += f"\nwrote {summary_path.name} and {len(figures)} figures to {out / 'figures'}"
        report["summary"] = summary
    print(_dump(report) if args.json else text)
    return 0


def _export(args):
    from vrpguide.simulation import export, trajectory_file

    run = pathlib.Path(args.run_dir)
    if not run.is_dir():
        raise ValueError(f"{args.run_dir}: no such folder (give the --out folder of vrpguide simulate)")
    sources = [run / "trajectory.nc", run / "trajectory.npz"]
    source = next((path for path in sources if path.is_file()), None)
    if source is None:
        raise ValueError(f"{args.run_dir}: holds no trajectory.nc (nor an old trajectory.npz)")
    target = pathlib.Path(args.out) if args.out else run / f"trajectory.{args.format}"
    output_folder(target.parent, "--out")
    if target.is_dir():
        raise ValueError(f"--out {target}: is a folder; give a file name")
    try:
        data = trajectory_file.open_dataset(source)
    except (OSError, KeyError) as error:
        raise ValueError(f"{source}: not a readable vrpguide trajectory ({error})") from None
    _make_folder(target.parent, "--out")
    (export.write_csv if args.format == "csv" else export.write_mat)(data, target)
    print(f"wrote {target} ({data.sizes['time']} samples)")
    return 0


def _manoeuvre(args):
    from vrpguide import vehicles
    from vrpguide.analysis import manoeuvres

    if args.rpm is not None and args.speed is not None:
        raise ValueError("give --rpm or --speed, not both")
    for option, kinds in MANOEUVRE_ONLY.items():
        if getattr(args, option.removeprefix("--").replace("-", "_")) is not None and args.kind not in kinds:
            raise ValueError(f"{option} applies to {' and '.join(kinds)} only, not to {args.kind}")
    if args.kind == "step":
        args.input = "rudder" if args.input is None else args.input
        args.amplitude_deg = 5.0 if args.amplitude_deg is None else args.amplitude_deg
    out = output_folder(args.out) if args.out else None
    try:
        return _run_manoeuvre(manoeuvres, vehicles, args, out)
    except ValueError as error:  # name the command-line options, not the function arguments
        message = str(error)
        for argument, option in MANOEUVRE_OPTIONS.items():
            if message.startswith(argument):
                message = option + message[len(argument) :]
        raise ValueError(message) from None


MANOEUVRE_ONLY = {  # the options that apply to some manoeuvres only
    "--rudder-deg": ("turning-circle", "zigzag"),
    "--heading-deg": ("zigzag",),
    "--input": ("step",),
    "--amplitude-deg": ("step",),
    "--duration": ("step",),
}

MANOEUVRE_OPTIONS = {
    "rudder_deg": "--rudder-deg",
    "heading_deg": "--heading-deg",
    "amplitude_deg": "--amplitude-deg",
    "propeller_rpm": "--rpm",
    "duration": "--duration",
}


def _run_manoeuvre(manoeuvres, vehicles, args, out):
    vehicle = manoeuvres.for_vehicle(vehicles.get(args.vehicle), propeller_rpm=args.rpm, speed=args.speed)
    if args.kind == "turning-circle":
        result = manoeuvres.turning_circle(vehicle, rudder_deg=args.rudder_deg)
        figure, name = manoeuvres.turning_circle_figure, "turning_circle"
    elif args.kind == "zigzag":
        rudder = 10.0 if args.rudder_deg is None else args.rudder_deg
        heading = rudder if args.heading_deg is None else args.heading_deg
        result = manoeuvres.zigzag(vehicle, rudder_deg=rudder, heading_deg=heading)
        figure, name = manoeuvres.zigzag_figure, "zigzag"
    else:
        result = _settled_step(manoeuvres, vehicle, args)
        figure, name = manoeuvres.step_response_figure, f"step_{args.input}"
    record = result.to_dict()
    if out is not None:
        _make_folder(out)
        (out / f"{name}.json").write_text(_dump(record))
        figure(result).savefig(out / f"{name}.{args.format}", dpi=args.dpi)
    if args.json:
        print(_dump(record))
    else:
        settings = ", ".join(f"{key} {value:.4g}" for key, value in record["settings"].items() if _is_number(value))
        print(f"{name.replace('_', ' ')} of the {vehicle.name} ({settings})")
        for key, value in record["measures"].items():
            print(f"  {key:36s} {value:.5g}" if value is not None else f"  {key:36s} -")
        if out is not None:
            print(f"wrote {name}.json and {name}.{args.format} to {out}")
    return 0


STEP_DURATION = 30.0  # s, the first length of a step response run
STEP_MAX_DURATION = 960.0  # s, the longest one
STEP_SETTLED_PERCENT = 1.0  # largest variation over the final window of a settled response (%)


def _settled_step(manoeuvres, vehicle, args):
    """The step response over ``--duration``, or, without it, over 30 s doubled until every response settles."""
    if args.duration is not None:
        return manoeuvres.step_response(vehicle, args.input, amplitude_deg=args.amplitude_deg, duration=args.duration)
    duration = STEP_DURATION
    while True:
        result = manoeuvres.step_response(vehicle, args.input, amplitude_deg=args.amplitude_deg, duration=duration)
        variation = max(value for key, value in result.items() if key.endswith("_end_variation_percent"))
        if variation <= STEP_SETTLED_PERCENT or duration >= STEP_MAX_DURATION:
            return result
        duration *= 2


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _simulate_batch(case, args, out):
    """``simulate --runs N``: the batch; SIGINT or SIGTERM stops it, writes the finished runs and exits 130."""
    from vrpguide import signals
    from vrpguide.simulation import batch, scenario

    stop = threading.Event()
    with signals.setting(stop) as received:
        print(
            f"vrpguide: {args.runs} runs of {case.name} (Ctrl-C or SIGTERM stops them and keeps the finished runs)",
            file=sys.stderr,
            flush=True,
        )
        try:
            outcome = batch.simulate_batch(
                case, args.runs, seed=args.seed, backend=args.backend, progress=not args.json, stop=stop,
                fused=args.fused,
            )  # fmt: skip
        except batch.BatchInterrupted as stopped:
            outcome = dataclasses.replace(stopped.result, interrupted=received[0] if received else "SIGINT")
        summary = outcome.summary()
        if out is not None:
            _make_folder(out)
            _write_atomically(out / "batch_metrics.json", _dump({"summary": summary, "runs": list(outcome.metrics)}))
            (out / "scenario.toml").write_text(scenario.to_toml(case), encoding="utf-8")
    if args.json:
        print(_dump(summary))
    else:
        print(
            f"{summary['runs']} runs of {case.name} in {summary['wall_s']:.2f} s "
            f"({summary['runs_per_s']:.1f} runs/s on {summary['threads']} threads): {summary['status_counts']}"
        )
        for key in ("rms_cross_track_m", "rms_vertical_track_m", "max_abs_cross_track_m"):
            print(f"  {key:28s} mean {summary['mean_' + key]:.4g} m, 95th percentile {summary['p95_' + key]:.4g} m")
    if outcome.interrupted is not None:
        written = f"; written to {out / 'batch_metrics.json'}" if out is not None else ""
        print(
            f"vrpguide simulate: interrupted by {outcome.interrupted}: {summary['runs']} runs finished, "
            f"{summary['unfinished_runs']} unfinished{written}",
            file=sys.stderr,
        )
        return INTERRUPTED
    return 0 if all(row["status"] == "complete" for row in outcome.metrics) else 1


def _bench(args):
    if args.sweep:
        from vrpguide import sweep_bench

        result = sweep_bench.run(runs=args.sweep_runs, progress=not args.json)
        print(_dump(result) if args.json else sweep_bench.format_report(result))
        return 0
    from vrpguide import bench

    result = bench.run(batch_runs=args.runs, progress=not args.json, fused=args.fused)
    print(_dump(result) if args.json else bench.format_report(result))
    return 0


# --- export-c: the on-board autopilot as a C99 package for embedded targets ----------------------------------------
def _export_c(args):
    from vrpguide.native import firmware

    if args.directory is None and not args.report:
        raise ValueError("export-c needs a folder to write the package to (DIR), or --report")
    if args.directory is not None:
        output_folder(args.directory, "DIR")  # before any work
        written = firmware.export(args.directory, args.vehicle, args.precision)
        if not args.json:
            print(f"wrote the {args.vehicle} controller in {args.precision} ({len(written)} files) to {args.directory}")
    if args.report:
        from vrpguide.analysis import firmware_report

        result = firmware_report.run()
        print(_dump(result) if args.json else firmware_report.format_report(result))
    return 0


def _add_export_c(commands):
    from vrpguide import vehicles
    from vrpguide.native import firmware

    export = commands.add_parser(
        "export-c", help="write the on-board autopilot as a self-contained C99 package for embedded targets"
    )
    export.add_argument("directory", nargs="?", help="folder for the package (created; its files are overwritten)")
    export.add_argument(
        "--vehicle", choices=vehicles.names(), default="remus100", help="the vehicle (default remus100)"
    )
    export.add_argument(
        "--precision", choices=firmware.PRECISIONS, default="double", help="casadi_real of the package (default double)"
    )
    export.add_argument(
        "--report",
        action="store_true",
        help="build every vehicle and precision for a Cortex-M4F under QEMU and report flash, RAM, stack and time",
    )
    export.add_argument("--json", action="store_true", help="print the report as one JSON object")
    export.set_defaults(run=_export_c)


def build_parser():
    from vrpguide import __version__, vehicles
    from vrpguide.loop import closed_loop
    from vrpguide.simulation import scenario, simulate

    parser = _Parser(
        prog="vrpguide",
        description="VRP kinematic guidance for underactuated AUVs: verify, simulate, export, manoeuvre, benchmark.",
    )
    parser.add_argument("--version", action="version", version=f"vrpguide {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    verify = commands.add_parser(
        "verify",
        help="check the paper's identities on the registry's Functions and the compiled library (exact and "
        "randomized); exit status 1 if a relied-on check fails or is undecided",
    )
    verify.add_argument("--json", action="store_true", help="print a JSON list of results")
    verify.add_argument(
        "--vehicle", choices=vehicles.names(), default="remus100", help="the vehicle (default remus100)"
    )
    verify.set_defaults(run=_verify)

    run = commands.add_parser("simulate", help="run a scenario (built-in name or TOML file)")
    run.add_argument("scenario", help=f"a built-in ({', '.join(scenario.builtin_names())}) or a .toml file")
    run.add_argument("--out", help="folder for trajectory.nc, scenario.toml, metrics.json and the figures")
    run.add_argument("--json", action="store_true", help="print the metrics as one JSON object")
    run.add_argument(
        "--seed",
        type=_within(int, "--seed", 0, MAX_SEED),
        default=0,
        help="seed of the noise and current (run i of a batch: seed + i)",
    )
    run.add_argument(
        "--runs",
        type=_within(int, "--runs", 1, MAX_BATCH_RUNS),
        default=1,
        help=f"number of runs (a batch on every core; at most {MAX_BATCH_RUNS}, more with vrpguide sweep)",
    )
    run.add_argument(
        "--duration", type=_positive(float, "--duration"), help="time limit (s), overriding the scenario's"
    )
    run.add_argument(
        "--guidance", choices=closed_loop.LAWS, help="the guidance law, overriding the scenario's [guidance] law"
    )
    run.add_argument("--backend", choices=simulate.BACKENDS, default="auto", help="compiled C or the virtual machine")
    run.add_argument(
        "--keep-every",
        type=_positive(int, "--keep-every"),
        default=1,
        metavar="K",
        help="keep every K-th period's row in trajectory.nc (long runs; the metrics still count every period)",
    )
    run.add_argument(
        "--fused",
        action="store_true",
        help="run the opt-in fused multiply-add build (faster; not bit-identical with the default build)",
    )
    run.add_argument("--no-figures", action="store_true", help="do not write the figures")
    _figure_options(run)
    run.set_defaults(run=_simulate)

    sweep = commands.add_parser("sweep", help="run a sweep of a scenario over factors (Monte Carlo, designs)")
    sweep.add_argument("spec", help="the sweep's TOML file (see vrpguide.simulation.designs)")
    sweep.add_argument("--out", required=True, help="folder of runs.parquet and manifest.json (resumed if present)")
    sweep.add_argument("--summary", action="store_true", help="then write summary.json and the figures")
    sweep.add_argument("--summary-only", action="store_true", help="only summarize the runs already in --out")
    sweep.add_argument("--scheduler", help="address tcp://HOST:PORT of a running Dask scheduler")
    sweep.add_argument(
        "--dask-local",
        type=_positive(int, "--dask-local"),
        help="start a Dask LocalCluster of this many worker processes",
    )
    sweep.add_argument("--workers", type=_positive(int, "--workers"), help="local workers (default: every core)")
    sweep.add_argument("--executor", choices=("thread", "process"), default="thread", help="local workers' kind")
    sweep.add_argument("--backend", choices=simulate.BACKENDS, default="auto", help="compiled C or the virtual machine")
    sweep.add_argument("--format", choices=FIGURE_FORMATS, default="png", help="format of the figures")
    sweep.add_argument("--json", action="store_true", help="print one JSON object")
    sweep.set_defaults(run=_sweep)

    export = commands.add_parser("export", help="write a run's trajectory as CSV (spreadsheets) or .mat (MATLAB/MSS)")
    export.add_argument("run_dir", metavar="RUN_DIR", help="the --out folder of vrpguide simulate")
    export.add_argument("--format", choices=("csv", "mat"), required=True, help="csv or mat")
    export.add_argument("--out", help="file to write (default RUN_DIR/trajectory.csv or .mat)")
    export.set_defaults(run=_export)

    manoeuvre = commands.add_parser(
        "manoeuvre", help="open-loop manoeuvres of a vehicle model: turning circle, zig-zag, step response"
    )
    manoeuvre.add_argument("kind", choices=MANOEUVRES, help="the manoeuvre")
    manoeuvre.add_argument("--vehicle", choices=vehicles.names(), default="remus100", help="default remus100")
    manoeuvre.add_argument("--out", help="folder for the figure and the measures (JSON)")
    manoeuvre.add_argument("--json", action="store_true", help="print settings, measures and timing as JSON")
    manoeuvre.add_argument(
        "--rudder-deg", type=float, help="rudder angle (deg): turning circle default the limit, zig-zag default 10"
    )
    manoeuvre.add_argument("--heading-deg", type=float, help="zig-zag heading change that reverses the rudder (deg)")
    manoeuvre.add_argument("--input", choices=("rudder", "stern_plane"), help="step: the fin (default rudder)")
    manoeuvre.add_argument("--amplitude-deg", type=float, help="step: its size (deg, default 5)")
    manoeuvre.add_argument(
        "--duration",
        type=_positive(float, "--duration"),
        help="step: run length (s); default: 30 s, doubled until the response varies by < 1%% at the end",
    )
    manoeuvre.add_argument(
        "--rpm", type=_positive(float, "--rpm"), help="cruise propeller speed (default 80%% of the limit)"
    )
    manoeuvre.add_argument(
        "--speed", type=_positive(float, "--speed"), help="cruise speed (m/s): the rpm of a steady straight run"
    )
    _figure_options(manoeuvre)
    manoeuvre.set_defaults(run=_manoeuvre)

    bench = commands.add_parser("bench", help="measure the compiled and virtual-machine speed and a batch")
    bench.add_argument("--json", action="store_true", help="print one JSON object")
    bench.add_argument("--runs", type=_positive(int, "--runs"), default=1000, help="batch size (default 1000)")
    bench.add_argument("--sweep", action="store_true", help="a sweep on local threads and on a Dask LocalCluster")
    bench.add_argument(
        "--sweep-runs", type=_positive(int, "--sweep-runs"), default=10_000, help="runs of the --sweep benchmark"
    )
    bench.add_argument(
        "--fused", action="store_true", help="also measure the opt-in fused multiply-add build (not bit-identical)"
    )
    bench.set_defaults(run=_bench)
    _add_export_c(commands)
    return parser


def _figure_options(command):
    command.add_argument("--format", choices=FIGURE_FORMATS, default="png", help="figure file format (default png)")
    command.add_argument(
        "--dpi",
        type=_within(float, "--dpi", 10.0, MAX_DPI, " dots per inch"),
        default=200.0,
        help=f"resolution of PNG figures (default 200, at most {MAX_DPI:.0f})",
    )


def main(argv=None):
    """Entry point of the ``vrpguide`` command; returns the exit status."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as stop:  # --help, --version, or a usage error (already printed as one line)
        return stop.code if isinstance(stop.code, int) else 2
    try:
        return args.run(args)
    except BrokenPipeError:  # the reader went away (e.g. `| head`): no message, the status of a SIGPIPE
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no second error when Python flushes
        return BROKEN_PIPE
    except (ValueError, RuntimeError, OSError) as error:
        message = " ".join(str(error).split()) or type(error).__name__
        print(f"vrpguide {args.command}: error: {message}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"vrpguide {args.command}: interrupted", file=sys.stderr)
        return INTERRUPTED
    except Exception:  # a defect, not a use error: say so, with the traceback, and a status of its own
        print(f"vrpguide {args.command}: internal error (please report it with the traceback below)", file=sys.stderr)
        traceback.print_exc()
        return INTERNAL_ERROR


if __name__ == "__main__":
    sys.exit(main())
