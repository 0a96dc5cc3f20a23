"""Export of every guidance law's run: the .mat struct round-trips through scipy.io.loadmat; units per column.

The expected fields and units are written out here from the laws' definitions (the VRP law has the integral
z_int, the velocity and force commands and V; the LOS laws have none of them, and each law has its own
controller state and autopilot log), not taken from the exporter.
"""

import numpy as np
import pytest

from vrpguide.simulation import export, scenario, simulate, trajectory_file

LAWS = ("vrp", "vrp_sideslip", "alos3d", "ilos")
VEHICLE_SCENARIOS = {"remus100": "paper-current", "npsauv": "npsauv-survey"}
VRP_ONLY = ("z_int", "nu_c", "tau_c", "lyapunov")
ALWAYS = ("t", "x", "nu", "eta", "ui", "U", "Vc", "betaVc", "wc", "vrp", "particle", "x_e", "y_e", "z_e",
          "track_errors", "varpi", "segment", "chi_p", "nu_p", "controller", "autopilot_log", "body_errors",
          "reached", "labels", "units", "law")  # fmt: skip
# The controller state of each law, written out from its definition: (label, unit).
CONTROLLER = {
    "vrp": [("varpi", "m"), ("z_int_x", "m s"), ("z_int_y", "m s"), ("z_int_z", "m s")],
    "alos3d": [("beta_c_hat", "rad"), ("alpha_c_hat", "rad"), ("psi_d", "rad"), ("r_d", "rad/s"),
               ("psi_int", "rad s"), ("theta_d", "rad"), ("q_d", "rad/s"), ("theta_int", "rad s"),
               ("propeller", "rpm")],
    "ilos": [("y_int", "s"), ("z_int", "s"), ("psi_d", "rad"), ("r_d", "rad/s"), ("psi_int", "rad s"),
             ("theta_d", "rad"), ("q_d", "rad/s"), ("theta_int", "rad s"), ("propeller", "rpm")],
}  # fmt: skip
CONTROLLER["vrp_sideslip"] = CONTROLLER["vrp"]
# Dimensional columns of the CSV with their SI unit (rpm for the propeller), by law family.
KNOWN_VRP = {
    "controller_varpi": "m",
    "controller_z_int_x": "m s",
    "controller_z_int_z": "m s",
    "autopilot_log_x_e": "m",
    "autopilot_log_velocity_command[0]": "m/s",
    "autopilot_log_velocity_command[5]": "rad/s",
    "autopilot_log_velocity_command_rate[2]": "m/s^2",
    "autopilot_log_velocity_command_rate[3]": "rad/s^2",
    "autopilot_log_X": "N",
    "autopilot_log_M": "N m",
    "autopilot_log_N": "N m",
    "autopilot_log_vrp_position[1]": "m",
    "autopilot_log_particle_position[2]": "m",
    "autopilot_log_chi_p": "rad",
    "autopilot_log_desired_speed": "m/s",
}
KNOWN_LOS = {
    "controller_psi_d": "rad",
    "controller_r_d": "rad/s",
    "controller_theta_int": "rad s",
    "controller_propeller": "rpm",
    "autopilot_log_y_e": "m",
    "autopilot_log_heading_command": "rad",
    "autopilot_log_pitch_command": "rad",
    "autopilot_log_nu_p": "rad",
}
DIMENSIONLESS = ("segment", "reached", "saturated_")  # counters and 0/1 flags: unit 1


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """``{(vehicle, law): (trajectory, dataset of its file)}`` of short runs."""
    folder = tmp_path_factory.mktemp("runs")
    result = {}
    for vehicle, name in VEHICLE_SCENARIOS.items():
        for law in LAWS:
            case = scenario.builtin(name).replace(duration=3.0, law=law)
            traj = simulate.simulate(case, seed=2)
            assert traj.steps > 10
            path = traj.save(folder / f"{vehicle}-{law}.nc", scenario=case)
            result[vehicle, law] = traj, trajectory_file.open_dataset(path)
    return result


def _texts(cell):
    return [str(v[0]) for v in cell[0]]


@pytest.mark.parametrize("law", LAWS)
@pytest.mark.parametrize("vehicle", list(VEHICLE_SCENARIOS))
def test_mat_round_trips_for_every_law_and_vehicle(tmp_path, files, vehicle, law):
    from scipy import io

    traj, data = files[vehicle, law]
    export.write_mat(data, tmp_path / "run.mat")
    struct = io.loadmat(tmp_path / "run.mat", squeeze_me=False, struct_as_record=True)["trajectory"][0, 0]
    fields = set(struct.dtype.names)
    vrp_law = law.startswith("vrp")
    assert set(ALWAYS) <= fields, sorted(set(ALWAYS) - fields)
    assert set(VRP_ONLY) <= fields if vrp_law else not set(VRP_ONLY) & fields, sorted(fields)
    assert str(struct["law"][0]) == law
    np.testing.assert_array_equal(struct["t"][:, 0], traj.time)
    np.testing.assert_array_equal(struct["x"], traj.state)
    np.testing.assert_array_equal(struct["ui"], traj.applied)
    np.testing.assert_array_equal(struct["controller"], traj.controller)
    np.testing.assert_array_equal(struct["autopilot_log"], traj.autopilot_log)
    np.testing.assert_array_equal(struct["body_errors"], traj.body_errors)
    np.testing.assert_array_equal(struct["reached"][:, 0], traj.reached)
    labels, units = struct["labels"][0, 0], struct["units"][0, 0]
    assert _texts(labels["controller"]) == [label for label, _ in CONTROLLER[law]]
    assert _texts(units["controller"]) == [unit for _, unit in CONTROLLER[law]]
    assert _texts(labels["autopilot_log"]) == list(traj.autopilot_labels)
    assert _texts(labels["autopilot_log"])[:3] == ["x_e", "y_e", "z_e"]
    assert _texts(units["autopilot_log"])[:3] == ["m", "m", "m"]
    if vrp_law:
        np.testing.assert_array_equal(struct["z_int"], traj.integral)
        np.testing.assert_array_equal(struct["nu_c"], traj.velocity_command)
        np.testing.assert_array_equal(struct["tau_c"], traj.force_command)
        np.testing.assert_array_equal(struct["lyapunov"], traj.lyapunov)
        assert _texts(labels["tau_c"]) == ["X", "M", "N"] and _texts(units["tau_c"]) == ["N", "N m", "N m"]
        assert _texts(units["nu_c"]) == ["m/s"] * 3 + ["rad/s"] * 3 and str(units["z_int"][0]) == "m s"


@pytest.mark.parametrize("law", LAWS)
@pytest.mark.parametrize("vehicle", list(VEHICLE_SCENARIOS))
def test_csv_headers_carry_the_layout_units(tmp_path, files, vehicle, law):
    traj, data = files[vehicle, law]
    header = export.write_csv(data, tmp_path / "run.csv").read_text().splitlines()[0].split(",")
    units = {}
    for entry in header:
        name, _, unit = entry.rpartition(" (")
        assert name and unit.endswith(")") and unit[:-1], entry  # every column names a unit
        units[name] = unit[:-1]
    known = KNOWN_VRP if law.startswith("vrp") else KNOWN_LOS
    for name, unit in known.items():
        assert units[name] == unit, name
    for label, unit in CONTROLLER[law]:
        assert units[f"controller_{label}"] == unit, label
    for name, unit in units.items():
        if unit == "1":  # only counters, 0/1 flags and the autopilot's saturation flags (named by the inputs)
            flag = name.startswith(DIMENSIONLESS) or name.removeprefix("autopilot_log_") in traj.input_labels
            assert flag, name
    assert data["controller"].attrs.get("units") != "1" and data["autopilot_log"].attrs.get("units") != "1"
