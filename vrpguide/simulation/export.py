"""Export of a stored run for spreadsheets (CSV) and MATLAB/MSS users (``.mat``).

Both read the :class:`xarray.Dataset` of a trajectory file
(:func:`vrpguide.simulation.trajectory_file.open_dataset`), so the names and
units are those of the netCDF file.

* :func:`write_csv`: one row per sample, one header row naming every column
  with its unit, e.g. ``time (s)``, ``u (m/s)``, ``vrp_north (m)``,
  ``applied_delta_r (rad)``, ``saturated_n (1)``; every number written with 17
  significant digits (exact for float64).
* :func:`write_mat`: a MATLAB struct ``trajectory`` (scipy.io.savemat, MATLAB 5
  format) with the names MSS simulations use: ``t``, ``x`` (the state),
  ``nu = [u v w p q r]``, ``eta = [x y z phi theta psi]``, ``ui`` (applied
  inputs, as passed to the MSS model function), ``U``, ``Vc``, ``betaVc``,
  ``wc``, and further the VRP, the particle, the track errors ``x_e``,
  ``y_e``, ``z_e``, the guidance signals, and the autopilot's state
  ``controller`` and log ``autopilot_log`` (every law; their columns as the
  law's layouts name them).  The VRP law's ``z_int``, ``nu_c``, ``tau_c`` and
  ``lyapunov`` are written when the run has them (not for the LOS laws, see
  :mod:`vrpguide.simulation.trajectory`).  ``labels`` and ``units`` structs
  name the columns; the scenario's TOML text and the ``law`` are string
  fields.  Angles stay in radians (as in MSS); ``segment`` counts from 0.
"""

import numpy as np

from vrpguide.simulation import trajectory_file

FORMATS = ("csv", "mat")


def _units_of(variable):
    """One unit per component of ``variable`` (its ``units``, or parsed from ``component_units``)."""
    component = variable.dims[-1] if variable.dims and variable.dims[-1] != "time" else None
    labels = variable.coords[component].values if component else [None]
    if "units" in variable.attrs:
        return [variable.attrs["units"]] * len(labels)
    pairs = dict(entry.split(": ", 1) for entry in variable.attrs["component_units"].split(", "))
    return [pairs[str(label)] for label in labels]


def columns(data):
    """``[(header, values)]``: the time, then every per-sample variable of ``data``, one column per component."""
    result = [(f"time ({data['time'].attrs['units']})", data["time"].values)]
    for name, variable in data.data_vars.items():
        if variable.dims[:1] != ("time",):
            continue
        units = _units_of(variable)
        if variable.ndim == 1:
            result.append((f"{name} ({units[0]})", variable.values))
            continue
        for k, label in enumerate(variable.coords[variable.dims[1]].values):
            result.append((f"{name}_{label} ({units[k]})", variable.values[:, k]))
    return result


def write_csv(data, path):
    """Write the per-sample variables of ``data`` as CSV with a header row of names and units; returns the path."""
    table = columns(data)
    values = np.column_stack([np.asarray(column, dtype=float) for _, column in table])
    header = ",".join(name for name, _ in table)
    np.savetxt(path, values, delimiter=",", header=header, comments="", fmt="%.17g")
    return path


def _matrix(data, name):
    return np.asarray(data[name].values, dtype=float)


def _column(values):
    return np.asarray(values, dtype=float).reshape(-1, 1)


def _cell(labels):
    cell = np.empty((1, len(labels)), dtype=object)
    for k, label in enumerate(labels):
        cell[0, k] = str(label)
    return cell


# Arrays of the record the .mat struct carries by their MSS-style name when the run has them: the VRP law's
# integral, velocity and force commands and Lyapunov terms (absent for the LOS laws), the leg flags and the
# body origin's track errors.  {file variable: struct field}
OPTIONAL_MATRICES = {
    "integral": "z_int",
    "velocity_command": "nu_c",
    "force_command": "tau_c",
    "lyapunov": "lyapunov",
    "body_errors": "body_errors",
    "reached": "reached",
    "controller": "controller",
    "autopilot_log": "autopilot_log",
}


def _labels_of(variable):
    """The labels of the components of ``variable`` (its last dimension's coordinate)."""
    return [str(v) for v in variable.coords[variable.dims[-1]].values]


def mat_struct(data):
    """The ``trajectory`` struct of :func:`write_mat` as a dict of arrays (see the module docstring).

    The fields only some runs have (``z_int``, ``nu_c``, ``tau_c`` and
    ``lyapunov`` of the VRP law; ``controller`` and ``autopilot_log``, the
    autopilot's state and log of every law, named by ``labels``) are written
    when the file has them.
    """
    labels = [str(v) for v in data["state_component"].values]
    names = trajectory_file.state_variable_names(labels)
    state = np.column_stack([_matrix(data, name) for name in names]) if names else np.zeros((data.sizes["time"], 0))
    current = _matrix(data, "current")
    errors = _matrix(data, "errors")
    struct = {
        "t": _column(data["time"].values),
        "x": state,
        "nu": state[:, :6],
        "eta": state[:, 6:12],
        "ui": _matrix(data, "applied"),
        "ui_commanded": _matrix(data, "commanded"),
        "ui_saturated": _matrix(data, "saturated"),
        "U": _column(data["speed"].values),
        "Vc": _column(current[:, 0]),
        "betaVc": _column(current[:, 1]),
        "wc": _column(current[:, 2]),
        "vrp": _matrix(data, "vrp"),
        "particle": _matrix(data, "particle"),
        "x_e": _column(errors[:, 0]),
        "y_e": _column(errors[:, 1]),
        "z_e": _column(errors[:, 2]),
        "track_errors": errors,
        "measured_track_errors": _matrix(data, "measured_errors"),
        "varpi": _column(data["varpi"].values),
        "segment": _column(data["segment"].values),
        "chi_p": _column(data["path_angles"].values[:, 0]),
        "nu_p": _column(data["path_angles"].values[:, 1]),
        "final_state": _matrix(data, "final_state").reshape(1, -1),
    }
    inputs = [str(v) for v in data["input"].values]
    struct["labels"] = {
        "x": _cell(labels),
        "nu": _cell(labels[:6]),
        "eta": _cell(labels[6:12]),
        "ui": _cell(inputs),
        "vrp": _cell(["north", "east", "down"]),
        "particle": _cell(["north", "east", "down"]),
        "track_errors": _cell(["x_e", "y_e", "z_e"]),
    }
    state_units = _units_of(data["final_state"])
    input_units = _units_of(data["applied"])
    struct["units"] = {
        "t": "s",
        "x": _cell(state_units),
        "nu": _cell(state_units[:6]),
        "eta": _cell(state_units[6:12]),
        "ui": _cell(input_units),
        "U": "m/s",
        "Vc": "m/s",
        "betaVc": "rad",
        "wc": "m/s",
        "vrp": "m",
        "particle": "m",
        "track_errors": "m",
        "varpi": "m",
        "chi_p": "rad",
        "nu_p": "rad",
    }
    for name, field in OPTIONAL_MATRICES.items():
        if name not in data.data_vars:  # a law without it (the LOS laws have no z_int, nu_c, tau_c, V)
            continue
        variable = data[name]
        values = np.asarray(variable.values, dtype=float)
        struct[field] = values.reshape(-1, 1) if values.ndim == 1 else values
        units = _units_of(variable)
        if variable.ndim == 1:
            struct["units"][field] = units[0]
            continue
        struct["labels"][field] = _cell(_labels_of(variable))
        struct["units"][field] = units[0] if len(set(units)) == 1 else _cell(units)
    for key in ("scenario", "vehicle", "status", "status_detail", "scenario_toml", "scenario_sha256", "law"):
        struct[key] = str(data.attrs.get(key, ""))
    struct["vrpguide_version"] = str(data.attrs["vrpguide_version"])
    struct["seed"] = float(data.attrs["seed"])
    struct["h"] = float(data.attrs["step_s"])
    return struct


def write_mat(data, path):
    """Write the MATLAB struct ``trajectory`` (see the module docstring) to ``path``; returns the path."""
    from scipy import io

    io.savemat(path, {"trajectory": mat_struct(data)}, do_compression=True, oned_as="column")
    return path
