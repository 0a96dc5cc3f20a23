"""The self-describing trajectory file: a :class:`~vrpguide.simulation.trajectory.Trajectory` as netCDF-4.

Written and read with xarray (netCDF4 engine).  One dimension ``time`` (s
from the start of the run), and labelled component dimensions: ``ned``
(north, east, down), ``track_axis`` (``x_e, y_e, z_e``), ``dof``
(``u ... r``), ``actuated_force`` (e.g. ``X, M, N``), ``input`` (the
vehicle's input labels), ``path_angle`` (``chi_p, nu_p``), ``current_component``
(``V_c, beta_c, w_c``), ``lyapunov_term`` and ``state_component``.

Every variable has a ``long_name`` naming its frame and source, and ``units``
where its entries share a unit; a variable whose entries differ in unit
(e.g. the actuators in rad and rpm) has ``component_units`` instead, e.g.
``"delta_r: rad, delta_s: rad, n: rpm"`` (CF has no per-column ``units``; a
reader takes column ``k``'s unit from this text, as
:func:`vrpguide.simulation.export.columns` does; a dimensionless entry is
``1``).  The autopilot's state ``controller`` and log ``autopilot_log``
(over ``controller_component`` and ``autopilot_log_component``, labelled by
the record's ``controller_labels`` and ``autopilot_labels``) take their units
from the law's layouts (:func:`column_units`), e.g. ``"varpi: m, z_int_x: m
s, ..."`` for the VRP law.  The vehicle state is split into one
variable per entry: ``u v w p q r`` (BODY), ``x y z`` (NED position of the body
origin), ``phi theta psi`` (ZYX Euler angles), and ``actuator_<label>`` for the
actuator states of a vehicle that has them.  Booleans (``saturated``) are
stored as 0/1 bytes with CF ``flag_values``.

Fields of the record not named here (those of later versions, e.g. a leg's
``reached`` flag) are written generically: arrays as variables over ``time``
(and ``<name>_component``) with their dtype, scalars as attributes.

Global attributes: the scalar fields of the record (``scenario``, ``vehicle``,
``seed``, ``step_s``, ``status``, ``status_detail``, ``wall_s``), the state and
input labels (JSON lists), ``vrpguide_version``, and, when the scenario is
given, ``scenario_toml`` (its :func:`~vrpguide.simulation.scenario.to_toml`
text, which :func:`vrpguide.simulation.scenario.from_dict` reads back) with its
``scenario_sha256``.  :func:`read` gives back the same record bit for bit.
"""

import dataclasses
import hashlib
import json
import pathlib

import numpy as np

FORMAT = "vrpguide trajectory 1"
FORCE_NAMES = ("X", "Y", "Z", "K", "M", "N")  # BODY force and moment per DOF
FORCE_UNITS = ("N", "N", "N", "N m", "N m", "N m")
LYAPUNOV_TERMS = ("V", "V_dot_formula", "V_dot_command", "V_dot_actual")
LYAPUNOV_UNITS = ("m^2", "m^2/s", "m^2/s", "m^2/s")
STATE_NAMES = {
    "u": ("surge velocity (BODY)", "m/s"),
    "v": ("sway velocity (BODY)", "m/s"),
    "w": ("heave velocity (BODY)", "m/s"),
    "p": ("roll rate (BODY)", "rad/s"),
    "q": ("pitch rate (BODY)", "rad/s"),
    "r": ("yaw rate (BODY)", "rad/s"),
    "x": ("north position of the body origin (NED)", "m"),
    "y": ("east position of the body origin (NED)", "m"),
    "z": ("depth of the body origin (NED, down)", "m"),
    "phi": ("roll angle (ZYX Euler)", "rad"),
    "theta": ("pitch angle (ZYX Euler)", "rad"),
    "psi": ("yaw angle (ZYX Euler)", "rad"),
    "eta_q": ("unit quaternion, scalar part", "1"),
    "eps1": ("unit quaternion, vector part 1", "1"),
    "eps2": ("unit quaternion, vector part 2", "1"),
    "eps3": ("unit quaternion, vector part 3", "1"),
}
DOF_LABELS = ("u", "v", "w", "p", "q", "r")
DOF_UNITS = ("m/s",) * 3 + ("rad/s",) * 3
CURRENT_LABELS, CURRENT_UNITS = ("V_c", "beta_c", "w_c"), ("m/s", "rad", "m/s")
# The arrays and scalars written by name above; any other field of the record is written generically
# (``EXTRA_ARRAYS`` gives the meaning and unit of those it knows).
WRITTEN_ARRAYS = (
    "time", "state", "final_state", "varpi", "integral", "segment", "vrp", "particle", "errors", "measured_errors",
    "lyapunov", "velocity_command", "force_command", "commanded", "applied", "saturated", "path_angles", "speed",
    "current",
)  # fmt: skip
WRITTEN_SCALARS = (
    "scenario", "vehicle", "state_labels", "input_labels", "seed", "step", "status", "status_detail", "wall_s",
)  # fmt: skip
EXTRA_ARRAYS = {  # name: (long name, unit, component labels or None)
    "reached": ("the active leg's end reached in this period: 0 no, 1 sphere of acceptance, 2 passing plane", "1",
                None),
    "body_errors": ("true body origin relative to the leg: arclength, cross-track, vertical-track", "m",
                    ("arclength", "cross_track", "vertical_track")),
    "controller": ("the autopilot's discrete state (the law's controller layout)", "1", None),
    "autopilot_log": ("the autopilot's log row (the law's autopilot log layout)", "1", None),
}  # fmt: skip


def _layout_unit(unit, label):
    """A layout's unit as the file writes it: ``"1"`` for a dimensionless entry, a force's own unit for ``N or N m``."""
    if unit in ("-", ""):
        return "1"
    if unit == "N or N m" and label in FORCE_NAMES:
        return FORCE_UNITS[FORCE_NAMES.index(label)]
    return unit


def column_units(traj, vehicle=None):
    """``{"controller": units, "autopilot_log": units}``: one unit per column, from the law's layouts.

    The layouts are :func:`vrpguide.loop.closed_loop.controller_layout` and
    :func:`~vrpguide.loop.closed_loop.autopilot_log_layout` of ``vehicle``
    (default: the vehicle named by the record) and the record's ``law``; a
    column whose label the layout does not name (a record of another version)
    gets ``"1"``.
    """
    from vrpguide import vehicles
    from vrpguide.loop import closed_loop

    if vehicle is None and traj.vehicle in vehicles.names():
        vehicle = vehicles.get(traj.vehicle)
    if vehicle is None or traj.law not in closed_loop.LAWS:
        layouts = {}
    else:
        layouts = {
            "controller": closed_loop.controller_layout(vehicle, traj.law),
            "autopilot_log": closed_loop.autopilot_log_layout(vehicle, traj.law),
        }
    result = {}
    for name, labels in (("controller", traj.controller_labels), ("autopilot_log", traj.autopilot_labels)):
        layout = layouts.get(name)
        if layout is not None and tuple(labels) == layout.labels:
            units = layout.units
        else:
            known = dict(zip(layout.labels, layout.units)) if layout is not None else {}
            units = tuple(known.get(label, "-") for label in labels)
        result[name] = tuple(_layout_unit(unit, label) for unit, label in zip(units, labels))
    return result


def state_variable_names(state_labels):
    """The netCDF variable of each state entry: its label, or ``actuator_<label>`` for an actuator state."""
    return tuple(label if label in STATE_NAMES else f"actuator_{label}" for label in state_labels)


def force_labels(vehicle):
    """Names of the entries of ``force_command`` of ``vehicle``: the forces of its actuated DOFs (e.g. X, M, N)."""
    return tuple(FORCE_NAMES[k] for k in vehicle.applied_dofs)


def _force_units(labels):
    return tuple(FORCE_UNITS[FORCE_NAMES.index(label)] if label in FORCE_NAMES else "N or N m" for label in labels)


def _component_units(labels, units):
    """``units`` if all entries share one unit, else ``None`` and the ``"label: unit, ..."`` text."""
    if len(set(units)) == 1:
        return {"units": units[0]}
    return {"component_units": ", ".join(f"{label}: {unit}" for label, unit in zip(labels, units))}


def _state_unit(label, input_units):
    if label in STATE_NAMES:
        return STATE_NAMES[label][1]
    return input_units.get(label, "-")


def dataset(traj, scenario=None, input_units=None):
    """The :class:`xarray.Dataset` of ``traj`` (see the module docstring).

    ``scenario`` (optional) is the :class:`~vrpguide.simulation.scenario.Scenario`
    that ran: its TOML text, hash, force labels and input units are written.
    ``input_units`` (``{label: unit}``) is used without a scenario (default:
    rad for fins, rpm for ``n``).
    """
    import xarray as xr

    from vrpguide import __version__
    from vrpguide.simulation import scenario as scenarios

    if scenario is not None:
        text = scenarios.to_toml(scenario)
        forces = force_labels(scenario.vehicle)
        units = dict(zip(scenario.vehicle.input_layout.labels, scenario.vehicle.input_layout.units))
    else:
        text = ""
        forces = tuple(f"tau_{k}" for k in range(traj.force_command.shape[1]))
        units = dict(input_units or {})
    input_unit = tuple(units.get(label, "rpm" if label == "n" else "rad") for label in traj.input_labels)
    state_names = state_variable_names(traj.state_labels)
    time = ("time",)
    variables = {}
    for k, (label, name) in enumerate(zip(traj.state_labels, state_names)):
        meaning, unit = STATE_NAMES.get(label, (f"actuator state {label}", _state_unit(label, units)))
        variables[name] = (time, traj.state[:, k], {"long_name": meaning, "units": unit})
    state_units = tuple(_state_unit(label, units) for label in traj.state_labels)

    empty = []  # arrays without columns (the VRP law's integral, lyapunov, ... under a LOS law): not written

    def add(name, dims, values, long_name, labels=None, component_units=None, **attributes):
        if values.ndim == 2 and values.shape[1] == 0:
            empty.append(name)
            return
        attrs = {"long_name": long_name, **attributes}
        if component_units is not None:
            attrs.update(_component_units(labels, component_units))
        variables[name] = (dims, values, attrs)

    add(
        "final_state", ("state_component",), traj.final_state, "vehicle state after the last period",
        traj.state_labels, state_units,
    )  # fmt: skip
    add("varpi", time, traj.varpi, "path parameter varpi of the particle on the active segment", units="m")
    add("segment", time, traj.segment, "active segment (0: waypoints 0 -> 1)", units="1")
    add("integral", (*time, "track_axis"), traj.integral, "z_int, integral of the track errors (eq. 15b)", units="m s")
    add("vrp", (*time, "ned"), traj.vrp, "true VRP position (NED, eq. 4)", units="m")
    add("particle", (*time, "ned"), traj.particle, "particle position p_p on the path (NED)", units="m")
    add("errors", (*time, "track_axis"), traj.errors, "true track errors eps (path frame, eq. 11)", units="m")
    add(
        "measured_errors", (*time, "track_axis"), traj.measured_errors,
        "track errors from the noisy measurement (path frame)", units="m",
    )  # fmt: skip
    add(
        "lyapunov", (*time, "lyapunov_term"), traj.lyapunov,
        "V (eq. 20), V_dot by the formula (eq. 26/28), along nu = nu_c, along the actual motion",
        LYAPUNOV_TERMS, LYAPUNOV_UNITS,
    )  # fmt: skip
    add(
        "velocity_command", (*time, "dof"), traj.velocity_command, "commanded velocity nu_c (BODY, eq. 14)",
        DOF_LABELS, DOF_UNITS,
    )  # fmt: skip
    add(
        "force_command", (*time, "actuated_force"), traj.force_command,
        "inner-loop force demand tau of the actuated DOFs (BODY, eq. 13)", forces, _force_units(forces),
    )  # fmt: skip
    add(
        "commanded", (*time, "input"), traj.commanded, "actuator commands of the autopilot (within the limits)",
        traj.input_labels, input_unit,
    )  # fmt: skip
    add(
        "applied", (*time, "input"), traj.applied, "actuator values applied to the vehicle (after the rate limiter)",
        traj.input_labels, input_unit,
    )  # fmt: skip
    add(
        "saturated", (*time, "input"), traj.saturated.astype(np.int8),
        "the allocation's demand exceeded the actuator limit", flag_values=np.array([0, 1], dtype=np.int8),
        flag_meanings="within_limit saturated", units="1",
    )  # fmt: skip
    add(
        "path_angles", (*time, "path_angle"), traj.path_angles,
        "azimuth chi_p and elevation nu_p of the active segment (eq. 8)", units="rad",
    )  # fmt: skip
    add("speed", time, traj.speed, "speed |nu1| relative to the ground", units="m/s")
    add(
        "current", (*time, "current_component"), traj.current,
        "ocean current: speed and direction (NED, beta_c = pi/2 flows east), vertical w_c added to BODY heave",
        CURRENT_LABELS, CURRENT_UNITS,
    )  # fmt: skip
    coordinates = {}
    per_column = column_units(traj, scenario.vehicle if scenario is not None else None)
    for field in dataclasses.fields(traj):
        value = getattr(traj, field.name)
        if field.name in WRITTEN_ARRAYS or not isinstance(value, np.ndarray):
            continue
        meaning, unit, labels = EXTRA_ARRAYS.get(field.name, (field.name.replace("_", " "), "1", None))
        dims = ("time",) if value.ndim == 1 else ("time", f"{field.name}_component")
        if value.ndim == 2:
            labels = labels or _column_labels(traj, field.name) or tuple(str(k) for k in range(value.shape[1]))
            if value.shape[1]:
                coordinates[dims[1]] = (dims[1], list(labels))
        stored = value.astype(np.int8) if value.dtype == bool else value
        if field.name in per_column:  # one unit per column, from the law's layout
            add(field.name, dims, stored, meaning, labels, per_column[field.name], vrpguide_dtype=str(value.dtype))
            continue
        add(field.name, dims, stored, meaning, units=unit, vrpguide_dtype=str(value.dtype))
    coordinates |= {
        "time": ("time", traj.time, {"long_name": "time from the start of the run", "units": "s"}),
        "state_component": ("state_component", list(traj.state_labels)),
        "track_axis": ("track_axis", ["x_e", "y_e", "z_e"]),
        "ned": ("ned", ["north", "east", "down"]),
        "lyapunov_term": ("lyapunov_term", list(LYAPUNOV_TERMS)),
        "dof": ("dof", list(DOF_LABELS)),
        "actuated_force": ("actuated_force", list(forces)),
        "input": ("input", list(traj.input_labels)),
        "path_angle": ("path_angle", ["chi_p", "nu_p"]),
        "current_component": ("current_component", list(CURRENT_LABELS)),
    }
    attributes = {
        "title": f"vrpguide run of scenario {traj.scenario}",
        "format": FORMAT,
        "vrpguide_version": __version__,
        "scenario": traj.scenario,
        "vehicle": traj.vehicle,
        "seed": np.int64(traj.seed),
        "step_s": np.float64(traj.step),
        "status": traj.status,
        "status_detail": traj.status_detail,
        "wall_s": np.float64(traj.wall_s),
        "state_labels": json.dumps(list(traj.state_labels)),
        "input_labels": json.dumps(list(traj.input_labels)),
        "scenario_toml": text,
        "scenario_sha256": hashlib.sha256(text.encode("utf-8")).hexdigest() if text else "",
        "conventions": "SI units and radians (rpm for propellers); NED positions, BODY velocities, "
        "ZYX Euler angles; row k holds the quantities at time k step_s (see vrpguide.simulation.trajectory)",
    }
    attributes["empty_arrays"] = json.dumps(empty)
    for field in dataclasses.fields(traj):  # scalars of later record versions: bool, int, float, str, or a tuple
        value = getattr(traj, field.name)
        if field.name not in WRITTEN_SCALARS and not isinstance(value, np.ndarray):
            if isinstance(value, tuple):  # of strings (column labels): JSON text, named here
                attributes[field.name] = json.dumps(list(value))
                attributes["json_attributes"] = " ".join(
                    [*str(attributes.get("json_attributes", "")).split(), field.name]
                )
                continue
            attributes[field.name] = np.int8(value) if isinstance(value, bool) else value
            if isinstance(value, bool):  # netCDF has no boolean attribute: 0/1, named here
                attributes["bool_attributes"] = " ".join(
                    [*str(attributes.get("bool_attributes", "")).split(), field.name]
                )
    return xr.Dataset(variables, coords=coordinates, attrs=attributes)


def _column_labels(traj, name):
    """The labels of the columns of the array field ``name`` (``controller`` -> ``controller_labels``), or None."""
    for candidate in (f"{name}_labels", f"{name.split('_')[0]}_labels"):
        labels = getattr(traj, candidate, None)
        if isinstance(labels, tuple):
            return labels
    return None


def write(traj, path, scenario=None):
    """Write ``traj`` to the netCDF-4 file ``path`` (see :func:`dataset`); returns the path."""
    path = pathlib.Path(path)
    data = dataset(traj, scenario)
    encoding = {name: {"_FillValue": None, "zlib": True, "complevel": 4} for name in [*data.data_vars, "time"]}
    data.to_netcdf(path, engine="netcdf4", format="NETCDF4", encoding=encoding)
    return path


def open_dataset(path):
    """The :class:`xarray.Dataset` of the trajectory file ``path``, loaded into memory (the file is closed).

    A ``.npz`` file of vrpguide 0.2 is converted (without scenario text, force labels ``tau_k``).

    Raises
    ------
    ValueError
        The file is not a vrpguide trajectory (no ``format`` attribute ``FORMAT``).
    """
    import xarray as xr

    path = pathlib.Path(path)
    if path.suffix == ".npz":
        from vrpguide.simulation import trajectory

        return dataset(trajectory.Trajectory.load(path))
    with xr.open_dataset(path, engine="netcdf4", decode_times=False, mask_and_scale=False) as data:
        data = data.load()
    if data.attrs.get("format") != FORMAT:
        raise ValueError(f"{path}: not a vrpguide trajectory file (no format attribute {FORMAT!r})")
    return data


def read(path):
    """The :class:`~vrpguide.simulation.trajectory.Trajectory` stored in the netCDF file ``path`` by :func:`write`.

    Raises
    ------
    ValueError
        The file is not a vrpguide trajectory.
    """
    from vrpguide.simulation import trajectory

    data = open_dataset(path)
    attributes = data.attrs
    state_labels = tuple(json.loads(attributes["state_labels"]))
    input_labels = tuple(json.loads(attributes["input_labels"]))
    names = state_variable_names(state_labels)
    steps = data.sizes["time"]
    state = np.empty((steps, len(names)))
    for k, name in enumerate(names):
        state[:, k] = data[name].values
    empty = set(json.loads(attributes.get("empty_arrays", "[]")))
    arrays = {
        name: np.empty((steps, 0)) if name in empty else np.ascontiguousarray(data[name].values)
        for name in (
            "final_state", "varpi", "integral", "vrp", "particle", "errors", "measured_errors", "lyapunov",
            "velocity_command", "force_command", "commanded", "applied", "path_angles", "speed", "current",
        )
    }  # fmt: skip
    booleans = set(str(attributes.get("bool_attributes", "")).split())
    texts = set(str(attributes.get("json_attributes", "")).split())
    for field in dataclasses.fields(trajectory.Trajectory):
        if field.name in WRITTEN_ARRAYS or field.name in WRITTEN_SCALARS:
            continue
        if field.name in empty:
            arrays[field.name] = np.empty((steps, 0))
        elif field.name in data.data_vars:  # an array of a later record version
            variable = data[field.name]
            arrays[field.name] = np.ascontiguousarray(variable.values.astype(variable.attrs["vrpguide_dtype"]))
        elif field.name in attributes:
            value = attributes[field.name]
            if field.name in texts:
                arrays[field.name] = tuple(json.loads(value))
            else:
                arrays[field.name] = bool(value) if field.name in booleans else _python_scalar(value)
        elif field.name in trajectory.ADDED_LATER:  # a file of an earlier version
            arrays[field.name] = trajectory.ADDED_LATER[field.name]
    return trajectory.Trajectory(
        scenario=str(attributes["scenario"]),
        vehicle=str(attributes["vehicle"]),
        state_labels=state_labels,
        input_labels=input_labels,
        seed=int(attributes["seed"]),
        step=float(attributes["step_s"]),
        time=np.ascontiguousarray(data["time"].values),
        state=state,
        segment=np.ascontiguousarray(data["segment"].values.astype(int)),
        saturated=np.ascontiguousarray(data["saturated"].values != 0),
        status=str(attributes["status"]),
        status_detail=str(attributes["status_detail"]),
        wall_s=float(attributes["wall_s"]),
        **arrays,
    )


def _python_scalar(value):
    """A netCDF attribute as the Python int, float or str it was written from."""
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return str(value) if isinstance(value, str) else value


def scenario_text(path):
    """``(toml_text, sha256)`` of the scenario stored in the trajectory file ``path`` (empty if none was stored).

    Raises
    ------
    ValueError
        The text does not match its stored SHA-256 (the file was edited).
    """
    attributes = open_dataset(path).attrs
    text, digest = str(attributes.get("scenario_toml", "")), str(attributes.get("scenario_sha256", ""))
    if text and hashlib.sha256(text.encode("utf-8")).hexdigest() != digest:
        raise ValueError(f"{path}: the stored scenario text does not match its SHA-256 {digest}")
    return text, digest
