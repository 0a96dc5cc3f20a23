"""vrpguide sweep with the simulator: factors applied to scenarios, identical results on threads and on a real
Dask LocalCluster, resumption after an interruption, the summary."""

import json
import math
import pathlib
import signal
import subprocess
import sys
import time

import numpy as np
import pyarrow.parquet as pq
import pytest
from conftest import DATA

from vrpguide import cli
from vrpguide.simulation import designs, factors, scenario, sweep, sweep_run

EXAMPLE = DATA / "sweeps" / "issue_example.toml"


def _small(tmp_path, samples=8, scenario_name="mss-remus100"):
    text = EXAMPLE.read_text().replace("samples = 256", f"samples = {samples}")
    text = text.replace('scenario = "mss-remus100"', f'scenario = "{scenario_name}"')
    file = tmp_path / "small.toml"
    file.write_text(text)
    return file


def test_each_factor_changes_its_scenario_field():
    base = scenario.builtin("mss-remus100")
    case = factors.apply_all(
        base,
        {
            "initial.cross_offset": 3.0,
            "current.speed": 0.2,
            "current.direction_deg": 90.0,
            "guidance.vrp_x": 2.5,
            "guidance.k_p_y": 0.4,
            "model.drag_scale": 1.1,
            "noise.position_std": 0.05,
            "path.acceptance_radius": 4.0,
            "initial.u": 1.7,
            "duration": 100.0,
        },
    )
    leg = base.path.waypoints[1] - base.path.waypoints[0]
    cross = np.array([-leg[1], leg[0], 0.0]) / np.hypot(leg[0], leg[1])  # the first leg's y axis (eqs. 9-10)
    np.testing.assert_allclose(np.array(case.initial_position) - base.initial_position, 3.0 * cross, atol=1e-12)
    assert case.current.speed == 0.2 and case.current.direction == pytest.approx(math.pi / 2)
    assert case.settings.vrp == (2.5, 0.0, 0.0) and case.settings.k_p[1] == 0.4
    assert dict(case.model_scales) == {"drag": 1.1} and case.noise.position_std == 0.05
    assert case.path.acceptance_radius == 4.0 and case.initial_velocity[0] == 1.7 and case.duration == 100.0


@pytest.mark.parametrize(
    "name, message",
    [
        ("current.sped", r"current.sped is not a field of the scenario's current \(MssCurrentProfile\)"),
        ("model.hydrodynamic_scale", "model.hydrodynamic_scale is not a scale of the Remus 100 model"),
        ("guidance.vrp_w", "guidance.vrp_w is not a factor"),
        ("weather.wind", "'weather.wind' is not a factor; sections: initial, current, guidance"),
        ("initial.speed", "initial.speed is not a factor; initial factors: along_offset"),
        ("guidance.particle_speed_deg", "only angles take a _deg variant"),
    ],
)
def test_unknown_factors_are_named(name, message):
    with pytest.raises(ValueError, match=message):
        factors.apply(scenario.builtin("mss-remus100"), name, 1.0)


def test_a_factor_in_degrees_is_checked_as_written():
    with pytest.raises(ValueError, match=r"direction_deg must be a finite number in \[-360.0, 360.0\] deg, got 400"):
        factors.apply(scenario.builtin("mss-remus100"), "current.direction_deg", 400.0)
    with pytest.raises(ValueError, match=r"^factor \"initial.psi_deg\" = -400.0: psi_deg must be .* deg, got -400"):
        factors.apply_all(scenario.builtin("mss-remus100"), {"current.speed": 0.2, "initial.psi_deg": -400.0})


def _spec(tmp_path, scenario_name, factor, values):
    file = tmp_path / "spec.toml"
    file.write_text(f'scenario = "{scenario_name}"\n[design]\nkind = "grid"\n[factors]\n"{factor}" = {values}\n')
    return file


@pytest.mark.parametrize(
    "factor, values, message",
    [
        ("current.speed", "[-1.0, 0.8]", r'factor "current.speed" = -1.0: current speed must be .* >= 0.0 m/s'),
        ("guidance.vrp_x", "[0.0, 3.0]", r'factor "guidance.vrp_x" = 0.0: vrp\[0\] \(eps_x\) must be >= 0.01 m'),
        (
            "noise.attitude_std",
            "[0.0, 7.0]",
            r'factor "noise.attitude_std" = 7.0: attitude_std must be',
        ),  # the high end
        ("guidance.law", '["vrp", "pid"]', r'factor "guidance.law" = "pid": '),  # every level
    ],
)
def test_a_value_the_scenario_does_not_take_names_the_spec_and_the_factor(tmp_path, capsys, factor, values, message):
    file = _spec(tmp_path, "mss-remus100", factor, values)
    spec = designs.load_spec(file)
    with pytest.raises(designs.SpecError, match=f"^sweep spec {file}: " + message):
        sweep_run.check_factors(sweep_run.ScenarioRun.of(spec.scenario), spec)
    assert cli.main(["sweep", str(file), "--out", str(tmp_path / "out")]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and f"sweep spec {file}: factor" in error and not (tmp_path / "out").exists()


def test_a_misspelt_scenario_lists_the_built_ins(tmp_path, capsys):
    file = _spec(tmp_path, "mss-remus10", "current.speed", "[0.0, 0.8]")
    with pytest.raises(scenario.ScenarioError, match=r"'mss-remus10' is neither a built-in scenario \(.*mss-remus100"):
        sweep_run.ScenarioRun.of(designs.load_spec(file).scenario)
    assert cli.main(["sweep", str(file), "--out", str(tmp_path / "out")]) == 2
    assert "Errno" not in capsys.readouterr().err


def test_an_output_folder_that_cannot_be_made_is_named(tmp_path, capsys):
    file = _spec(tmp_path, "mss-remus100", "current.speed", "[0.0, 0.8]")
    (tmp_path / "plain").write_text("")
    out = tmp_path / "plain" / "sw"  # a folder inside a file cannot be created (as one without write permission)
    with pytest.raises(
        sweep.SweepDirectoryError, match=f"cannot write the sweep's output folder {out}: Not a directory"
    ):
        sweep.run_sweep(file, out, lambda request: {}, executor="thread", progress=False)
    assert cli.main(["sweep", str(file), "--out", str(out)]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and str(out) in error and "Errno" not in error


def test_the_issue_example_runs_and_is_checked_before_any_run(tmp_path, capsys):
    """The example spec works as written (256 Sobol points); a misspelt factor fails before the first run."""
    out = tmp_path / "example"
    assert cli.main(["sweep", str(EXAMPLE), "--out", str(out), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["runs_finished"] == 256
    runs = pq.read_table(out / "runs.parquet")
    assert runs.num_rows == 256 and set(runs.column("status").to_pylist()) <= {"complete", "incomplete", "diverged"}
    for name in ("initial.cross_offset", "current.speed", "model.drag_scale", "rms_cross_track_m", "seed"):
        assert name in runs.column_names
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["spec_text"] == EXAMPLE.read_text() and manifest["seed"] == 7
    bad = tmp_path / "bad.toml"
    bad.write_text(EXAMPLE.read_text().replace('"model.drag_scale"', '"model.drag_factor"'))
    assert cli.main(["sweep", str(bad), "--out", str(tmp_path / "bad")]) == 2
    assert "model.drag_factor is not a scale of the Remus 100 model" in capsys.readouterr().err
    assert not (tmp_path / "bad" / "runs.parquet").exists()


def test_a_run_is_the_simulator_run_of_its_factors_and_seed(tmp_path):
    spec = designs.load_spec(_small(tmp_path, 4))
    run = sweep_run.ScenarioRun.of(spec.scenario)
    request = sweep.plan_runs(spec)[2]
    output = run(request)
    from vrpguide.simulation import metrics, simulate

    direct = simulate.simulate(factors.apply_all(run.scenario(), request.factors), seed=request.seed)
    assert output.status == direct.status
    assert output.metrics["rms_cross_track_m"] == metrics.metrics(direct)["rms_cross_track_m"]
    assert np.nanmax(output.envelopes.values["cross_track_m"]) == pytest.approx(np.abs(direct.errors[:, 1]).max())


def _table_without_provenance(folder):
    """The runs table as a dict of columns, NaN replaced by the text "NaN" so that equal tables compare equal."""
    columns = pq.read_table(folder / "runs.parquet").to_pydict()
    return {name: ["NaN" if isinstance(v, float) and v != v else v for v in values] for name, values in columns.items()}


def test_threads_and_a_dask_local_cluster_give_identical_runs(tmp_path):
    pytest.importorskip("distributed")
    spec = _small(tmp_path, 8, "paper-ideal")
    assert cli.main(["sweep", str(spec), "--out", str(tmp_path / "local"), "--json"]) == 0
    assert cli.main(["sweep", str(spec), "--out", str(tmp_path / "dask"), "--dask-local", "2", "--json"]) == 0
    local, dask = (_table_without_provenance(tmp_path / name) for name in ("local", "dask"))
    assert local == dask and len(local["run_id"]) == 8


def test_an_interrupted_sweep_keeps_its_finished_runs_and_resumes(tmp_path):
    spec = _small(tmp_path, 64, "paper-ideal")
    out = tmp_path / "interrupted"
    command = [sys.executable, "-m", "vrpguide", "sweep", str(spec), "--out", str(out), "--workers", "1"]
    process = subprocess.Popen(command, stderr=subprocess.PIPE, text=True, cwd=pathlib.Path(__file__).parents[1])
    deadline = time.monotonic() + 120
    while not list((out / "parts").glob("*.runs.parquet")) and time.monotonic() < deadline:
        time.sleep(0.1)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    assert "unfinished; run the same command again to resume" in err
    kept = pq.read_table(out / "runs.parquet").num_rows
    assert 0 < kept < 64
    assert cli.main(["sweep", str(spec), "--out", str(out), "--json"]) == 0
    assert cli.main(["sweep", str(spec), "--out", str(tmp_path / "whole"), "--json"]) == 0
    assert _table_without_provenance(out) == _table_without_provenance(tmp_path / "whole")


def test_the_summary_writes_statistics_and_figures(tmp_path, capsys):
    spec = _small(tmp_path, 8, "paper-ideal")
    out = tmp_path / "summary"
    assert cli.main(["sweep", str(spec), "--out", str(out), "--summary"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    values = pq.read_table(out / "runs.parquet").column("rms_cross_track_m").to_numpy()
    assert summary["metrics"]["rms_cross_track_m"]["mean"]["value"] == pytest.approx(float(np.mean(values)))
    entry = summary["metrics"]["rms_cross_track_m"]["mean"]
    assert entry["ci_low"] <= entry["value"] <= entry["ci_high"]
    figures = {p.name for p in (out / "figures").iterdir()}
    assert {"status.png", "hist_rms_cross_track_m.png", "sensitivity_rms_cross_track_m.png"} <= figures
    assert "envelope_cross_track_m.png" in figures
    assert cli.main(["sweep", str(spec), "--out", str(tmp_path / "empty"), "--summary-only"]) == 2
    assert "holds no runs.parquet" in capsys.readouterr().err


def test_the_sweep_benchmark_reports_both_backends_and_their_ratio():
    pytest.importorskip("distributed")
    from vrpguide import sweep_bench

    result = sweep_bench.run(runs=6, workers=2)
    assert result["identical_runs"] and result["sweep_runs"] == 6
    assert result["local_runs_per_s"] > 0 and result["cluster_runs_per_s"] > 0
    assert result["cluster_over_local"] == result["cluster_runs_per_s"] / result["local_runs_per_s"]
    assert "cluster / local" in sweep_bench.format_report(result)


def test_binned_max_is_the_maximum_of_each_bin_by_brute_force():
    from vrpguide.simulation import sweep_run

    rng = np.random.default_rng(3)
    time = np.sort(rng.uniform(-5.0, 105.0, 400))
    values = rng.normal(0.0, 1.0, time.size)
    values[[5, 150, 390]] = np.nan
    time[200:260] = 55.0  # a run of equal times
    time = np.sort(time)
    edges = np.array([0.0, 10.0, 20.0, 30.0, 30.5, 40.0, 50.0, 60.0, 100.0, 100.001])  # 30-30.5 and the last empty
    expected = []
    for low, high in zip(edges[:-1], edges[1:]):
        inside = np.abs(values[(time >= low) & (time < high)])
        expected.append(np.max(inside) if inside.size else np.nan)
    got = sweep_run._binned_max(time, values, edges)
    np.testing.assert_array_equal(got, np.array(expected))
    assert np.isnan(got).any() and np.isfinite(got).sum() >= 3
