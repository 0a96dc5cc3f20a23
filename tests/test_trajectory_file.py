"""The netCDF trajectory file: bit-for-bit round trip, names, units and the stored scenario; CSV and .mat export."""

import dataclasses
import hashlib
import tomllib

import numpy as np
import pytest

from vrpguide import __version__
from vrpguide.simulation import export, scenario, simulate, trajectory, trajectory_file


def assert_identical(back, traj):
    """Every field equal: arrays with the same dtype, shape and bytes; scalars with the same type and value."""
    for field in dataclasses.fields(trajectory.Trajectory):
        a, b = getattr(back, field.name), getattr(traj, field.name)
        if isinstance(b, np.ndarray):
            assert a.dtype == b.dtype and a.shape == b.shape, field.name
            assert a.tobytes() == b.tobytes(), field.name
            assert not a.flags.writeable, field.name
        else:
            assert type(a) is type(b) and a == b, field.name


@pytest.fixture(scope="module")
def runs():
    cases = {
        "remus100": scenario.builtin("paper-current").replace(duration=6.0),
        "npsauv": scenario.builtin("npsauv-survey").replace(duration=6.0),
    }
    return {name: (case, simulate.simulate(case, seed=4)) for name, case in cases.items()}


@pytest.mark.parametrize("vehicle", ["remus100", "npsauv"])
def test_round_trip_is_bit_for_bit(tmp_path, runs, vehicle):
    case, traj = runs[vehicle]
    path = traj.save(tmp_path / "run.nc", scenario=case)
    assert_identical(trajectory.Trajectory.load(path), traj)
    assert_identical(trajectory.Trajectory.load(traj.save(tmp_path / "bare.nc")), traj)  # no scenario


def test_an_empty_run_round_trips(tmp_path):
    case = scenario.builtin("npsauv-survey").replace(
        initial_velocity=(0.1, 0, 0, 0, 0, 0), initial_actuators=(0, 0, 0, 0, -1500.0), duration=5.0
    )
    traj = simulate.simulate(case)
    assert traj.steps == 0 and traj.status == "model_domain"
    assert_identical(trajectory.Trajectory.load(traj.save(tmp_path / "empty.nc", scenario=case)), traj)


def test_the_file_describes_itself(tmp_path, runs):
    import xarray as xr

    case, traj = runs["npsauv"]
    with xr.open_dataset(traj.save(tmp_path / "run.nc", scenario=case), engine="netcdf4") as data:
        assert data.sizes["time"] == traj.steps
        for name, unit in (("u", "m/s"), ("r", "rad/s"), ("z", "m"), ("theta", "rad"), ("actuator_n", "rpm")):
            assert data[name].attrs["units"] == unit and data[name].dims == ("time",), name
            assert data[name].attrs["long_name"], name
        assert data["actuator_delta_r"].attrs["units"] == "rad"
        assert list(data["input"].values) == ["delta_r", "delta_s", "delta_bp", "delta_bs", "n"]
        assert data["applied"].dims == ("time", "input")
        assert data["applied"].attrs["component_units"] == (
            "delta_r: rad, delta_s: rad, delta_bp: rad, delta_bs: rad, n: rpm"
        )
        assert list(data["actuated_force"].values) == ["X", "M", "N"]
        assert data["force_command"].attrs["component_units"] == "X: N, M: N m, N: N m"
        assert list(data["ned"].values) == ["north", "east", "down"] and data["vrp"].attrs["units"] == "m"
        assert list(data["track_axis"].values) == ["x_e", "y_e", "z_e"]
        assert data["time"].attrs["units"] == "s"
        for name, variable in data.data_vars.items():
            assert "long_name" in variable.attrs, name
            assert ("units" in variable.attrs) != ("component_units" in variable.attrs), name
        attributes = data.attrs
        assert attributes["vrpguide_version"] == __version__ and attributes["vehicle"] == "npsauv"
        text = attributes["scenario_toml"]
        assert attributes["scenario_sha256"] == hashlib.sha256(text.encode()).hexdigest()
        again = scenario.from_dict(tomllib.loads(text))
        assert scenario.to_toml(again) == text and again.duration == 6.0 and again.vehicle is case.vehicle
        np.testing.assert_array_equal(again.path.waypoints, case.path.waypoints)


def test_the_stored_scenario_text_is_checked(tmp_path, runs):
    import netCDF4

    case, traj = runs["remus100"]
    path = traj.save(tmp_path / "run.nc", scenario=case)
    text, digest = trajectory_file.scenario_text(path)
    assert text == scenario.to_toml(case) and digest == hashlib.sha256(text.encode()).hexdigest()
    with netCDF4.Dataset(path, "a") as data:
        data.scenario_toml = text.replace("duration = 6.0", "duration = 7.0")
    with pytest.raises(ValueError, match="does not match its SHA-256"):
        trajectory_file.scenario_text(path)


def test_old_npz_files_are_read_and_npz_is_not_written(tmp_path, runs):
    _, traj = runs["remus100"]
    old = tmp_path / "trajectory.npz"  # the layout vrpguide 0.2 wrote
    scalars = {
        "scenario": np.array(traj.scenario), "vehicle": np.array(traj.vehicle),
        "state_labels": np.array(traj.state_labels), "input_labels": np.array(traj.input_labels),
        "seed": np.array(traj.seed), "step": np.array(traj.step), "status": np.array(traj.status),
        "status_detail": np.array(traj.status_detail), "wall_s": np.array(traj.wall_s),
        "controller_labels": np.array(traj.controller_labels), "autopilot_labels": np.array(traj.autopilot_labels),
    }  # fmt: skip
    np.savez_compressed(old, **traj.arrays(), **scalars)
    # Law, metrics start, mission flags: derived; the build that ran it: not recorded then.
    unrecorded = dataclasses.replace(traj, backend="", library="", fused=False, build_flags="")
    assert_identical(trajectory.Trajectory.load(old), unrecorded)
    arrays = traj.arrays()
    del arrays["controller"]
    np.savez_compressed(tmp_path / "older.npz", **arrays, **scalars)
    with pytest.raises(ValueError, match="written before vrpguide recorded controller; run the scenario again"):
        trajectory.Trajectory.load(tmp_path / "older.npz")
    with pytest.raises(ValueError, match=r"written as netCDF \(.nc\); .npz files are only read"):
        traj.save(tmp_path / "new.npz")
    data = trajectory_file.open_dataset(old)  # exportable too
    assert list(data["actuated_force"].values) == ["tau_0", "tau_1", "tau_2"]


def test_a_foreign_netcdf_file_is_refused(tmp_path):
    import xarray as xr

    xr.Dataset({"a": ("t", [1.0])}).to_netcdf(tmp_path / "other.nc", engine="netcdf4")
    with pytest.raises(ValueError, match="not a vrpguide trajectory file"):
        trajectory.Trajectory.load(tmp_path / "other.nc")


# --- export -------------------------------------------------------------------------------------------
def test_csv_columns_carry_units_and_equal_the_trajectory(tmp_path, runs):
    case, traj = runs["npsauv"]
    data = trajectory_file.open_dataset(traj.save(tmp_path / "run.nc", scenario=case))
    path = export.write_csv(data, tmp_path / "run.csv")
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    assert len(lines) == traj.steps + 1 and len(set(header)) == len(header)
    table = np.loadtxt(path, delimiter=",", skiprows=1)
    expected = {
        "time (s)": traj.time,
        "u (m/s)": traj.column("u"),
        "psi (rad)": traj.column("psi"),
        "actuator_n (rpm)": traj.column("n"),
        "varpi (m)": traj.varpi,
        "segment (1)": traj.segment,
        "vrp_north (m)": traj.vrp[:, 0],
        "particle_down (m)": traj.particle[:, 2],
        "errors_y_e (m)": traj.errors[:, 1],
        "integral_z_e (m s)": traj.integral[:, 2],
        "lyapunov_V (m^2)": traj.lyapunov[:, 0],
        "velocity_command_r (rad/s)": traj.velocity_command[:, 5],
        "force_command_M (N m)": traj.force_command[:, 1],
        "commanded_delta_bp (rad)": traj.commanded[:, 2],
        "applied_n (rpm)": traj.applied[:, 4],
        "saturated_n (1)": traj.saturated[:, 4],
        "path_angles_nu_p (rad)": traj.path_angles[:, 1],
        "speed (m/s)": traj.speed,
        "current_beta_c (rad)": traj.current[:, 1],
    }
    for name, values in expected.items():
        np.testing.assert_array_equal(table[:, header.index(name)], values, err_msg=name)  # 17 digits: exact
    per_sample = sum(
        (value.shape[1] if value.ndim == 2 else 1)
        for name, value in traj.arrays().items()
        if name not in ("final_state", "time")
    )
    assert len(header) == 1 + per_sample  # every per-sample array, every component


def test_mat_struct_has_the_mss_names(tmp_path, runs):
    from scipy import io

    case, traj = runs["remus100"]
    data = trajectory_file.open_dataset(traj.save(tmp_path / "run.nc", scenario=case))
    export.write_mat(data, tmp_path / "run.mat")
    struct = io.loadmat(tmp_path / "run.mat", squeeze_me=False, struct_as_record=True)["trajectory"][0, 0]
    np.testing.assert_array_equal(struct["t"], traj.time.reshape(-1, 1))
    np.testing.assert_array_equal(struct["x"], traj.state)
    np.testing.assert_array_equal(struct["nu"], traj.state[:, :6])
    np.testing.assert_array_equal(struct["eta"], traj.state[:, 6:12])
    np.testing.assert_array_equal(struct["ui"], traj.applied)
    np.testing.assert_array_equal(struct["U"][:, 0], traj.speed)
    for k, name in enumerate(("Vc", "betaVc", "wc")):
        np.testing.assert_array_equal(struct[name][:, 0], traj.current[:, k])
    for k, name in enumerate(("x_e", "y_e", "z_e")):
        np.testing.assert_array_equal(struct[name][:, 0], traj.errors[:, k])
    np.testing.assert_array_equal(struct["vrp"], traj.vrp)
    np.testing.assert_array_equal(struct["tau_c"], traj.force_command)
    assert struct["h"][0, 0] == traj.step and struct["seed"][0, 0] == traj.seed
    assert str(struct["scenario_toml"][0]) == scenario.to_toml(case)
    labels, units = struct["labels"][0, 0], struct["units"][0, 0]
    assert [str(v[0]) for v in labels["eta"][0]] == ["x", "y", "z", "phi", "theta", "psi"]
    assert [str(v[0]) for v in labels["ui"][0]] == ["delta_r", "delta_s", "n"]
    assert [str(v[0]) for v in units["ui"][0]] == ["rad", "rad", "rpm"]
    assert [str(v[0]) for v in units["nu"][0]] == ["m/s"] * 3 + ["rad/s"] * 3


def test_fields_of_a_later_record_version_round_trip(tmp_path, runs, monkeypatch):
    """Arrays and scalars the file does not name (a leg's reached flag, ...) are written generically and come back."""
    case, traj = runs["remus100"]
    extended = dataclasses.make_dataclass(
        "Extended",
        [("heading_rate", np.ndarray), ("leg_flags", np.ndarray), ("replanned", bool), ("replans", int),
         ("note", str), ("fraction", float)],
        bases=(trajectory.Trajectory,), frozen=True,
    )  # fmt: skip
    record = extended(
        **{f.name: getattr(traj, f.name) for f in dataclasses.fields(trajectory.Trajectory)},
        heading_rate=traj.state[:, 0] * 1.5, leg_flags=(np.arange(traj.steps) % 3).astype(np.int8),
        replanned=True, replans=2, note="later", fraction=0.1,
    )  # fmt: skip
    path = trajectory_file.write(record, tmp_path / "later.nc", scenario=case)
    monkeypatch.setattr(trajectory, "Trajectory", extended)
    back = trajectory_file.read(path)
    for field in dataclasses.fields(extended):
        a, b = getattr(back, field.name), getattr(record, field.name)
        if isinstance(b, np.ndarray):
            assert a.dtype == b.dtype and a.tobytes() == b.tobytes(), field.name
        else:
            assert type(a) is type(b) and a == b, field.name
    data = trajectory_file.open_dataset(path)
    assert data["body_errors"].attrs["units"] == "m" and data["reached"].dims == ("time",)
    assert list(data["body_errors_component"].values) == ["arclength", "cross_track", "vertical_track"]
