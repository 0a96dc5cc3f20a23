"""The command line: simulate (one run, a batch), bench; files written, JSON keys, exit statuses."""

import json
import math
import tomllib

import pytest

from vrpguide import cli
from vrpguide.simulation import scenario, trajectory, trajectory_file

PNG = b"\x89PNG\r\n\x1a\n"
FIGURES = (
    "positions", "track_errors", "pitch_yaw", "path_3d", "path_3d_equal", "vehicle_state", "actuators",
    "actuator_rates",
)  # fmt: skip


def test_simulate_writes_trajectory_metrics_and_figures(tmp_path, capsys):
    # 120 s of a 600 s mission: incomplete, so the exit status is 1, but everything is written.
    assert cli.main(["simulate", "paper-current", "--out", str(tmp_path), "--json", "--duration", "120"]) == 1
    values = json.loads(capsys.readouterr().out)
    for key in (
        "status",
        "steps",
        "wall_s",
        "rms_cross_track_m",
        "rms_vertical_track_m",
        "rms_along_track_m",
        "max_abs_cross_track_m",
        "max_abs_vertical_track_m",
    ):
        assert key in values
    assert values["status"] == "incomplete" and values["steps"] == 2400
    for name in FIGURES:
        assert (tmp_path / f"{name}.png").read_bytes()[:8] == PNG, name
    assert json.loads((tmp_path / "metrics.json").read_text())["steps"] == 2400
    stored = trajectory.Trajectory.load(tmp_path / "trajectory.nc")
    assert stored.steps == 2400 and stored.scenario == "paper-current"
    # the scenario that ran, with the --duration override, is stored and written beside
    text, _ = trajectory_file.scenario_text(tmp_path / "trajectory.nc")
    assert text == (tmp_path / "scenario.toml").read_text()
    assert scenario.from_dict(tomllib.loads(text)).duration == 120.0


def test_simulate_text_output(capsys):
    assert cli.main(["simulate", "paper-ideal", "--duration", "20", "--no-figures"]) == 1
    captured = capsys.readouterr()
    assert "RMS cross-track error y_e" in captured.out and "time limit" in captured.out
    assert "the run did not complete its mission (incomplete): time limit of 20.0 s reached" in captured.err


def test_with_json_the_reason_of_an_incomplete_run_is_on_stderr(capsys):
    assert cli.main(["simulate", "paper-ideal", "--duration", "20", "--json"]) == 1
    captured = capsys.readouterr()
    assert "(incomplete): time limit of 20.0 s reached" in captured.err and captured.out.startswith("{")


def test_a_complete_run_exits_0(capsys):
    assert cli.main(["simulate", "npsauv-survey", "--no-figures", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["status"] == "complete"


def test_simulate_batch(tmp_path, capsys):
    assert (
        cli.main(
            [
                "simulate",
                "paper-ideal",
                "--runs",
                "3",
                "--seed",
                "5",
                "--duration",
                "20",
                "--json",
                "--out",
                str(tmp_path),
            ]
        )
        == 1
    )
    summary = json.loads(capsys.readouterr().out)
    assert summary["runs"] == 3 and summary["status_counts"] == {"incomplete": 3}
    runs = json.loads((tmp_path / "batch_metrics.json").read_text())["runs"]
    assert [r["seed"] for r in runs] == [5, 6, 7]


def test_invalid_scenario_exits_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\n[path]\nwaypoints = [[0, 0, 0]]\nacceptance_radius = 1.0\n')
    assert cli.main(["simulate", str(bad)]) == 2
    assert "at least 2 waypoints" in capsys.readouterr().err


def test_zero_runs_is_an_error(capsys):
    assert cli.main(["simulate", "paper-ideal", "--runs", "0"]) == 2
    assert "--runs must be an integer in [1, 100000], got '0'" in capsys.readouterr().err


def test_bench_reports_the_figures(capsys):
    assert cli.main(["bench", "--runs", "2", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    for key in ("compiled_us_per_step", "vm_us_per_step", "paper_run_wall_s", "batch_wall_s"):
        assert result[key] > 0
    assert result["paper_run_steps"] == 28000 and result["batch_runs"] == 2
    for key in ("floor_us_per_step", "compiled_over_floor", "npsauv_floor_us_per_step", "npsauv_compiled_over_floor"):
        assert result[key] > 0
    assert result["floor"]["remus100"]["operation_counts"]["table lookup"] == 5
    assert result["library"]["fused"] is False and "fused_us_per_step" not in result
    assert result["paper_run_c_loop_s"] > 0 and result["paper_run_over_c_loop"] > 0
    assert result["batch_single_runs_per_s"] > 0 and result["batch_speedup"] > 0
    assert math.isfinite(result["batch_serial_share"]) or result["batch_threads"] == 1
    assert result["c_loop_thread_speedup"] > 0


def test_serial_share_inverts_amdahls_law():
    from vrpguide import bench

    for share, threads in ((0.0, 2), (0.03, 2), (0.25, 4), (1.0, 8)):
        speedup = 1.0 / (share + (1.0 - share) / threads)
        assert bench.serial_share(speedup, threads) == pytest.approx(share, abs=1e-12)
    assert math.isnan(bench.serial_share(1.0, 1))


def test_the_module_runs(capsys):
    import runpy
    import sys

    argv, sys.argv = sys.argv, ["vrpguide", "verify", "--json"]
    try:
        with pytest.raises(SystemExit) as stop:
            runpy.run_module("vrpguide", run_name="__main__")
    finally:
        sys.argv = argv
    assert stop.value.code == 0
    assert json.loads(capsys.readouterr().out)


# --- every mistake: one line "vrpguide <command>: error: ..." and exit status 2 ----------------------
def error_line(capsys, command):
    """The single stderr line of a failed command (asserting there is exactly one, with the prefix)."""
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith(f"vrpguide {command}: error: " if command else "vrpguide: error: "), lines
    return lines[0]


def test_version(capsys):
    from vrpguide import __version__

    assert cli.main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"vrpguide {__version__}"


@pytest.mark.parametrize(
    "argv, command, message",
    [
        ([], None, "the following arguments are required: command"),
        (["frobnicate"], None, "invalid choice: 'frobnicate'"),
        (["simulate"], "simulate", "the following arguments are required: scenario"),
        (["simulate", "paper-ideal", "--format", "gif"], "simulate", "invalid choice: 'gif'"),
        (
            ["simulate", "paper-ideal", "--dpi", "0"],
            "simulate",
            "--dpi must be a number in [10.0, 1200.0] dots per inch",
        ),
        (["simulate", "paper-ideal", "--dpi", "5000"], "simulate", "--dpi must be a number in [10.0, 1200.0]"),
        (["simulate", "paper-ideal", "--dpi", "1e9"], "simulate", "--dpi must be a number in [10.0, 1200.0]"),
        (
            ["simulate", "paper-ideal", "--seed", "-1"],
            "simulate",
            "--seed must be an integer in [0, 9223372036854775807]",
        ),
        (["simulate", "paper-ideal", "--seed", "9223372036854775808"], "simulate", "--seed must be an integer in [0, "),
        (["simulate", "paper-ideal", "--runs", "100000000"], "simulate", "--runs must be an integer in [1, 100000]"),
        (
            ["simulate", "paper-ideal", "--dpi", "many"],
            "simulate",
            "--dpi must be a number in [10.0, 1200.0] dots per inch, got 'many'",
        ),
        (["simulate", "paper-ideal", "--duration", "-5"], "simulate", "--duration must be > 0, got '-5'"),
        (
            ["simulate", "paper-ideal", "--seed", "x"],
            "simulate",
            "--seed must be an integer in [0, 9223372036854775807], got 'x'",
        ),
        (["simulate", "paper-ideal", "--backend", "gpu"], "simulate", "invalid choice: 'gpu'"),
        (["simulate", "paper-ideal", "--runs", "0"], "simulate", "--runs must be an integer in [1, 100000], got '0'"),
        (["simulate", "paper"], "simulate", "'paper' is neither a built-in scenario"),
        (["simulate", "absent.toml"], "simulate", "absent.toml: no such file"),
        (["export"], "export", "the following arguments are required: RUN_DIR, --format"),
        (["export", ".", "--format", "xls"], "export", "invalid choice: 'xls'"),
        (["manoeuvre", "spin"], "manoeuvre", "invalid choice: 'spin'"),
        (["manoeuvre", "zigzag", "--vehicle", "submarine"], "manoeuvre", "invalid choice: 'submarine'"),
        (["manoeuvre", "step", "--rpm", "-3"], "manoeuvre", "--rpm must be > 0, got '-3'"),
        (["manoeuvre", "step", "--rpm", "900", "--speed", "1"], "manoeuvre", "give --rpm or --speed, not both"),
        (["manoeuvre", "turning-circle", "--rudder-deg", "0"], "manoeuvre", "--rudder-deg must be nonzero"),
        (["manoeuvre", "zigzag", "--input", "stern_plane"], "manoeuvre", "--input applies to step only, not to zigzag"),
        (["manoeuvre", "turning-circle", "--heading-deg", "10"], "manoeuvre", "--heading-deg applies to zigzag only"),
        (["manoeuvre", "zigzag", "--duration", "10"], "manoeuvre", "--duration applies to step only"),
        (["manoeuvre", "turning-circle", "--rudder-deg", "35"], "manoeuvre", "--rudder-deg must be a finite number in"),
        (["manoeuvre", "zigzag", "--heading-deg", "100"], "manoeuvre", "--heading-deg must be a finite number in"),
        (["manoeuvre", "step", "--amplitude-deg", "0"], "manoeuvre", "--amplitude-deg must be nonzero"),
        (["manoeuvre", "step", "--speed", "9"], "manoeuvre", "needs more than the propeller limit of 1525.0 rpm"),
        (["verify", "--vehicle", "x"], "verify", "invalid choice: 'x'"),
        (["bench", "--runs", "0"], "bench", "--runs must be > 0, got '0'"),
    ],
)
def test_usage_and_argument_errors_are_one_line(capsys, argv, command, message):
    assert cli.main(argv) == 2
    assert message in error_line(capsys, command)


@pytest.mark.parametrize(
    "edit, message",
    [
        (("duration = 900.0", 'duration = "1200"'), "top level: duration must be a number, got the string '1200'"),
        (("k_p = [0.2, 0.3, 0.3]", 'k_p = ["0.2", 0.3, 0.3]'), "[guidance]: k_p[0] must be a number, got the string"),
        (
            ('kind = "none"', 'kind = "constant"\nspeed = 0.5\ndirection = 90.0'),
            "[current]: direction = 90.0 rad is outside [-2 pi, 2 pi]; for degrees write direction_deg",
        ),
        (("attitude = [0.0, 0.0, 0.0]", "attitude = [0.0, 0.0, 180.0]"), "attitude[2] = 180.0 rad is outside"),
        (("[path]", "[path\n"), "not valid TOML"),
    ],
)
def test_scenario_mistakes_are_one_line(tmp_path, capsys, edit, message):
    from importlib import resources

    text = (resources.files("vrpguide") / "scenarios" / "paper-ideal.toml").read_text()
    assert edit[0] in text
    file = tmp_path / "mine.toml"
    file.write_text(text.replace(edit[0], edit[1], 1))
    assert cli.main(["simulate", str(file), "--no-figures"]) == 2
    assert message in error_line(capsys, "simulate")


def test_degrees_in_a_scenario_run(tmp_path, capsys):
    from importlib import resources

    text = (resources.files("vrpguide") / "scenarios" / "paper-ideal.toml").read_text()
    file = tmp_path / "degrees.toml"
    file.write_text(text.replace("attitude = [0.0, 0.0, 0.0]", "attitude_deg = [0.0, 0.0, 10.0]"))
    assert cli.main(["simulate", str(file), "--duration", "1", "--json"]) == 1  # incomplete (1 s of the mission)
    assert json.loads(capsys.readouterr().out)["steps"] == 20


@pytest.fixture
def read_only_folder(tmp_path):
    """A folder nobody may write to (as root, whom permissions do not stop, a read-only system folder)."""
    import os
    import stat

    folder = tmp_path / "locked"
    folder.mkdir()
    folder.chmod(stat.S_IRUSR | stat.S_IXUSR)
    if os.access(folder, os.W_OK):  # root
        folder = __import__("pathlib").Path("/sys")
        try:
            (folder / "vrpguide-probe").touch()
        except OSError:
            pass
        else:  # pragma: no cover - a writable /sys
            pytest.skip("no folder here refuses writing")
    yield folder
    (tmp_path / "locked").chmod(stat.S_IRWXU)


def _out_cases(tmp_path, read_only_folder):
    afile = tmp_path / "afile"
    afile.write_text("not a folder")
    return [
        (afile, f"--out {afile}: is a file, not a folder"),
        (afile / "sub" / "dir", f"--out {afile / 'sub' / 'dir'}: {afile} is a file, so no folder can be made"),
        (read_only_folder, f"--out {read_only_folder}: the folder is not writable"),
        (read_only_folder / "new", f"--out {read_only_folder / 'new'}: {read_only_folder}, where it would be created,"),
    ]


def test_bad_output_folders_fail_before_any_run(tmp_path, capsys, monkeypatch, read_only_folder):
    from vrpguide.analysis import manoeuvres
    from vrpguide.simulation import batch, simulate

    def no_work(*args, **kwargs):
        raise AssertionError("a run started before the output folder was checked")

    monkeypatch.setattr(simulate, "simulate", no_work)
    monkeypatch.setattr(batch, "simulate_batch", no_work)
    monkeypatch.setattr(manoeuvres, "for_vehicle", no_work)
    for out, message in _out_cases(tmp_path, read_only_folder):
        for argv, command in (
            (["simulate", "paper-ideal", "--out", str(out)], "simulate"),
            (["simulate", "paper-ideal", "--runs", "200", "--out", str(out)], "simulate"),
            (["manoeuvre", "step", "--out", str(out)], "manoeuvre"),
        ):
            assert cli.main(argv) == 2, argv
            assert message in error_line(capsys, command), argv


def test_a_new_output_folder_is_made_with_its_parents_and_figures_take_format_and_dpi(tmp_path, monkeypatch):
    from vrpguide.analysis import plots

    every = plots.figures
    monkeypatch.setattr(plots, "figures", lambda *a, **k: {"pitch_yaw": every(*a, **k)["pitch_yaw"]})
    out = tmp_path / "a" / "b"
    assert cli.main(["simulate", "paper-ideal", "--duration", "2", "--out", str(out), "--format", "svg"]) == 1
    assert (out / "trajectory.nc").is_file() and (out / "pitch_yaw.svg").read_bytes().lstrip().startswith(b"<?xml")
    assert cli.main(["simulate", "paper-ideal", "--duration", "2", "--out", str(out), "--dpi", "40"]) == 1
    from PIL import Image

    assert Image.open(out / "pitch_yaw.png").size == (288, 224)  # 7.2 x 5.6 in at 40 dpi


# --- export -------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def run_folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("run")
    assert cli.main(["simulate", "paper-current", "--duration", "3", "--out", str(folder), "--no-figures"]) == 1
    return folder


def test_export_csv_and_mat(run_folder, capsys):
    import numpy as np
    from scipy import io

    capsys.readouterr()
    assert cli.main(["export", str(run_folder), "--format", "csv"]) == 0
    assert "trajectory.csv (60 samples)" in capsys.readouterr().out
    traj = trajectory.Trajectory.load(run_folder / "trajectory.nc")
    header = (run_folder / "trajectory.csv").read_text().splitlines()[0].split(",")
    table = np.loadtxt(run_folder / "trajectory.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(table[:, header.index("theta (rad)")], traj.column("theta"))
    np.testing.assert_array_equal(table[:, header.index("applied_n (rpm)")], traj.applied[:, 2])
    assert cli.main(["export", str(run_folder), "--format", "mat", "--out", str(run_folder / "m" / "run.mat")]) == 0
    struct = io.loadmat(run_folder / "m" / "run.mat", squeeze_me=True, struct_as_record=False)["trajectory"]
    np.testing.assert_array_equal(struct.eta, traj.state[:, 6:12])
    assert struct.scenario_toml == (run_folder / "scenario.toml").read_text()


@pytest.mark.parametrize(
    "case, message",
    [
        ("missing", "no such folder (give the --out folder of vrpguide simulate)"),
        ("empty", "holds no trajectory.nc (nor an old trajectory.npz)"),
        ("broken", "not a readable vrpguide trajectory"),
        ("foreign", "not a vrpguide trajectory file"),
        ("out-is-folder", "is a folder; give a file name"),
        ("out-under-file", "afile: is a file, not a folder"),
    ],
)
def test_export_errors_are_one_line(tmp_path, capsys, run_folder, case, message):
    import shutil

    folder = tmp_path / case
    argv = ["export", str(folder), "--format", "csv"]
    if case != "missing":
        folder.mkdir()
    if case == "broken":
        (folder / "trajectory.nc").write_bytes(b"CDF\x01 not really")
    elif case == "foreign":
        import xarray as xr

        xr.Dataset({"a": ("t", [1.0, 2.0])}).to_netcdf(folder / "trajectory.nc", engine="netcdf4")
    elif case.startswith("out"):
        shutil.copy(run_folder / "trajectory.nc", folder / "trajectory.nc")
        (folder / "afile").write_text("x")
        argv += ["--out", str(folder if case == "out-is-folder" else folder / "afile" / "t.csv")]
    assert cli.main(argv) == 2
    assert message in error_line(capsys, "export")


# --- manoeuvres -------------------------------------------------------------------------------------
@pytest.mark.parametrize("vehicle", ["remus100", "npsauv"])
@pytest.mark.parametrize(
    "kind, name, keys",
    [
        (
            "turning-circle",
            "turning_circle",
            ("advance_m", "transfer_m", "tactical_diameter_m", "steady_turning_radius_m"),
        ),
        ("zigzag", "zigzag", ("first_overshoot_deg", "second_overshoot_deg", "initial_turning_time_s", "period_s")),
        ("step", "step_rudder", ("steady_yaw_rate_deg_s", "yaw_rate_time_constant_s")),
    ],
)
def test_manoeuvres_for_both_vehicles(tmp_path, capsys, vehicle, kind, name, keys):
    assert cli.main(["manoeuvre", kind, "--vehicle", vehicle, "--json", "--out", str(tmp_path)]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["manoeuvre"] == name.replace("step_rudder", "step_response")
    for key in keys:
        assert isinstance(record["measures"][key], float) and record["measures"][key] == record["measures"][key], key
    assert json.loads((tmp_path / f"{name}.json").read_text()) == record
    assert (tmp_path / f"{name}.png").read_bytes()[:8] == PNG


def test_manoeuvre_text_output_and_options(capsys):
    assert cli.main(["manoeuvre", "zigzag", "--rudder-deg", "20"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("zigzag of the Remus 100 (rudder_deg 20, heading_deg 20, propeller_rpm 1220")
    assert "first_overshoot_deg" in out
    assert cli.main(["manoeuvre", "step", "--input", "stern_plane", "--speed", "1.5", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["measures"]["approach_speed_m_s"] == pytest.approx(1.5, rel=1e-3)
    assert "steady_pitch_deg" in record["measures"]


def test_a_step_response_runs_until_it_settles(capsys):
    assert cli.main(["manoeuvre", "step", "--vehicle", "npsauv", "--input", "stern_plane", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["settings"]["duration_s"] == 120.0  # 30 s doubled twice: the NPS AUV pitches slowly
    assert record["measures"]["pitch_end_variation_percent"] <= cli.STEP_SETTLED_PERCENT
    assert cli.main(["manoeuvre", "step", "--vehicle", "npsauv", "--input", "stern_plane", "--duration", "30",
                     "--json"]) == 0  # fmt: skip
    record = json.loads(capsys.readouterr().out)
    assert record["settings"]["duration_s"] == 30.0 and record["measures"]["pitch_end_variation_percent"] > 1.0


@pytest.mark.parametrize("name", ["helix-descent", "vertical-loop"])
def test_backend_compiled_on_a_variant_checks_the_variant_not_the_committed_library(name, monkeypatch):
    """A curved or quaternion run uses its variant: --backend compiled and --fused must check that library."""
    from vrpguide.native import compiled, variants

    case = scenario.builtin(name)
    asked = []

    def committed(*args, **kwargs):
        raise AssertionError("the committed library was checked for a variant's run")

    monkeypatch.setattr(compiled, "default_library", committed)
    monkeypatch.setattr(variants, "library", lambda variant, announce=True, fused=False: asked.append(variant))
    monkeypatch.setattr(variants, "unavailable_reason", lambda variant, fused=False: "no build in this test")
    for fused, backend in ((False, "compiled"), (True, "auto")):
        with pytest.raises(RuntimeError, match=r"backend 'compiled'.* is not available: no build in this test"):
            cli._require_compiled(case, backend, fused)
    expected = variants.Variant(case.vehicle, case.law, case.attitude, case.structure)
    assert asked == [expected, expected]


def test_files_written_atomically_have_the_permissions_of_any_other_file(tmp_path):
    plain = tmp_path / "plain.txt"
    plain.write_text("x")
    atomic = tmp_path / "atomic.json"
    cli._write_atomically(atomic, "{}")
    assert atomic.read_text() == "{}" and atomic.stat().st_mode == plain.stat().st_mode


def test_a_defect_exits_3_with_its_traceback_apart_from_use_errors(monkeypatch, capsys):
    def broken(case, *args, **kwargs):
        raise KeyError("a defect")

    monkeypatch.setattr("vrpguide.simulation.simulate.simulate", broken)
    assert cli.main(["simulate", "paper-ideal", "--duration", "1"]) == cli.INTERNAL_ERROR == 3
    err = capsys.readouterr().err
    assert "internal error" in err and "Traceback" in err and "KeyError: 'a defect'" in err


def test_a_closed_pipe_ends_quietly(tmp_path):
    import subprocess
    import sys

    command = f"{sys.executable} -m vrpguide verify --json | head -c 10 > /dev/null; echo ${{PIPESTATUS[0]}}"
    result = subprocess.run(["bash", "-c", command], capture_output=True, text=True, timeout=300)
    assert result.stdout.strip() in ("0", str(cli.BROKEN_PIPE)) and "Broken pipe" not in result.stderr
