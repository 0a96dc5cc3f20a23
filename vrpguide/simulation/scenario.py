"""Scenarios: everything one run needs, as Python objects or TOML files, and the built-ins.

A TOML scenario has a top level (``name``, ``description``, ``duration``,
``vehicle``) and the sections ``[path]``, ``[guidance]``, ``[initial]``,
``[noise]``, ``[current]``, ``[simulation]`` (``attitude = "euler"`` or
``"quaternion"``: the plant's attitude kinematics, :class:`Scenario`),
``[model]`` (the plant's deviation from the
nominal model: ``<group>_scale = factor`` for the vehicle's scale names, e.g.
``drag_scale = 1.2``; the autopilot keeps the nominal model) and ``[metrics]``
(``start``: the time, s, from which the window metrics count, default 0).
``[guidance]`` holds ``law = "vrp" | "vrp_sideslip" | "alos3d" | "ilos"``
(default ``"vrp"``; ``sideslip_compensation = true`` is another way to write
``"vrp_sideslip"``, the VRP law with sideslip compensation of
:mod:`vrpguide.guidance.sideslip`),
the VRP law's tunables (:class:`~vrpguide.loop.settings.GuidanceSettings`; the
step, rate limits, divergence limit and VRP serve every law) and the
sub-tables ``[guidance.alos3d]``, ``[guidance.ilos]``, ``[guidance.heading]``,
``[guidance.pitch]`` and ``[guidance.propeller]`` of the LOS laws
(:class:`~vrpguide.loop.los_settings.LosSettings`); ``vehicle`` is a vehicle name (default
``"remus100"``) or a table ``{name = ..., <option> = ...}`` of
:func:`vrpguide.vehicles.get`; every value is in SI units and radians (rpm for the
propeller).  Every field is type-checked; unknown or invalid fields are errors
naming the section and the field.  Angle fields (``ANGLE_FIELDS``: attitude,
fin angles, rates, the current's direction) are also accepted in degrees as
``<field>_deg`` (``direction_deg = 90.0``; in a vector only the entries in rad
or rad/s convert, rpm stays rpm); an angle in radians outside ``[-2 pi, 2 pi]``
is an error that suggests the ``_deg`` field, and a ``_deg`` field is checked
as written, in degrees (``DEGREE_RANGES``).  With Euler-angle attitude the
initial pitch must lie inside the closed loop's limit
(:data:`~vrpguide.loop.closed_loop.EULER_PITCH_LIMIT`, 89 deg).  ``[path]`` has a ``kind``
(:data:`PATH_KINDS`): ``"waypoints"`` (the default: ``waypoints``,
``acceptance_radius``, ``finish``; with ``turn_radius`` instead of
``acceptance_radius`` the legs are joined by arcs,
:class:`~vrpguide.guidance.curves.FilletedPath`), ``"helix"`` and ``"arc"``
(:class:`~vrpguide.guidance.curves.HelixPath`: ``centre``, ``radius``,
``climb_per_radian`` (m/rad, positive climbs) or ``depth_change_per_turn`` (m,
positive descends), ``turns`` or ``sweep`` (rad), ``direction``
(``"clockwise"`` or ``"counterclockwise"`` seen from above), ``start_angle``,
``finish``) or ``"pieces"`` (:class:`~vrpguide.guidance.curves.PiecewisePath`).
:func:`to_toml` writes any
scenario (built in Python too) as TOML that reads back to the same scenario.
The built-ins live in ``vrpguide/scenarios/*.toml``, each commented with the
reasons for its values.
"""

import dataclasses
import functools
import importlib
import importlib.resources
import inspect
import json
import math
import pathlib
import tomllib

import casadi as ca
import numpy as np

from vrpguide import kinematics, validation, vehicles
from vrpguide.guidance import curves, mission
from vrpguide.loop import closed_loop, los_settings, los_step
from vrpguide.loop.los_settings import LosSettings
from vrpguide.loop.settings import GuidanceSettings
from vrpguide.simulation import current as current_models

MAX_STEPS = 5_000_000  # periods per run: about 2.8 GB of states and log
PATH_KINDS = ("waypoints", "helix", "arc", "pieces")  # [path] kind
UNUSED_ACCEPTANCE_RADIUS = 1.0  # m, packed into p on curved paths, whose pieces end by the particle's arclength
CURRENT_KINDS = {
    "none": None,
    "constant": current_models.ConstantCurrent,
    "gauss-markov": current_models.GaussMarkovCurrent,
    "mss": current_models.MssCurrentProfile,
}


class ScenarioError(ValueError):
    """An invalid scenario; the message names the file, the section and the field."""


@dataclasses.dataclass(frozen=True)
class MeasurementNoise:
    """White measurement noise added to the position (m) and the Euler angles (rad), per step."""

    position_std: float = 0.1
    attitude_std: float = 0.01

    def __post_init__(self):
        validation.scalar(self.position_std, "position_std", low=0.0, unit="m")
        validation.scalar(self.attitude_std, "attitude_std", low=0.0, high=2 * math.pi, unit="rad")


@dataclasses.dataclass(frozen=True)
class Scenario:
    """One closed-loop run: path, guidance law and settings, initial condition, current, noise and time limit.

    ``vehicle`` is a :class:`~vrpguide.vehicles.Vehicle` (default: the Remus
    100).  ``law`` is the guidance law (``"vrp"``, ``"alos3d"``, ``"ilos"``);
    ``settings`` holds the VRP law's tunables and those every law shares,
    ``los`` the LOS laws' (:class:`~vrpguide.loop.los_settings.LosSettings`).
    ``initial_varpi`` (m) places the particle on the first segment (on a
    curved path: in ``[0, L]`` of the first piece); ``None`` puts it at the
    projection of the initial VRP (on a curved path, on the first turn of
    the first piece), so that the
    along-track error starts at zero.  ``initial_actuators`` (one value per
    vehicle input; default zero) start the rate limiter and, for a vehicle with
    actuator states, the actuators themselves; the LOS laws' propeller ramp
    starts from its propeller entry.  ``metrics_start`` (s) is where the
    window metrics begin (:func:`vrpguide.simulation.metrics.window_metrics`).
    """

    name: str
    path: mission.WaypointPath
    settings: GuidanceSettings = GuidanceSettings()
    vehicle: vehicles.Vehicle = None
    initial_velocity: tuple = (1.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # [u v w p q r] BODY (m/s, rad/s)
    initial_position: tuple = (0.0, 0.0, 0.0)  # NED (m)
    initial_attitude: tuple = (0.0, 0.0, 0.0)  # [phi theta psi] (rad)
    initial_actuators: tuple = None  # per vehicle input (rad, rpm); None: zero
    initial_varpi: float = None
    current: object = current_models.ConstantCurrent()
    model_scales: tuple = ()  # ((scale name, factor), ...): the plant's deviation from the nominal model
    noise: MeasurementNoise = MeasurementNoise()
    duration: float = 1400.0  # time limit (s)
    description: str = ""
    law: str = "vrp"
    los: LosSettings = LosSettings()
    metrics_start: float = 0.0  # s, where the window metrics begin
    attitude: str = kinematics.EULER  # the plant's attitude kinematics: "euler" or "quaternion"

    def __post_init__(self):
        if self.vehicle is None:
            object.__setattr__(self, "vehicle", vehicles.get("remus100"))
        if not isinstance(self.vehicle, vehicles.Vehicle):
            raise ValueError("vehicle must be a vrpguide.vehicles.Vehicle (see vrpguide.vehicles.get)")
        if not isinstance(self.path, (mission.WaypointPath, curves.CurvedPath)):
            raise ValueError(
                "path must be a vrpguide.guidance.mission.WaypointPath or a curved path of vrpguide.guidance.curves"
            )
        self.settings.check_for(self.vehicle)
        closed_loop.check_law(self.law)
        if self.attitude not in kinematics.ATTITUDES:
            raise ValueError(f"attitude must be one of {', '.join(kinematics.ATTITUDES)}, got {self.attitude!r}")
        if self.attitude not in self.vehicle.attitudes:
            raise ValueError(
                f"attitude {self.attitude!r}: the {self.vehicle.title} model has only "
                f"{', '.join(self.vehicle.attitudes)} attitude"
            )
        if not closed_loop.is_vrp_law(self.law) and not self.is_committed_structure:
            raise ValueError(
                f"law {self.law!r}: the {self.law} law follows straight legs with Euler angles; a curved path or "
                f"quaternion attitude needs law one of {', '.join(closed_loop.VRP_LAWS)}"
            )
        if self.structure == curves.CURVES:
            steepest = _steepest_beyond_limit(self.path)
            if steepest is not None and self.attitude == kinematics.EULER:
                _refuse_euler_path(*steepest)
            if steepest is not None:
                _check_vertical_integral(self.settings, *steepest)
        if not isinstance(self.los, LosSettings):
            raise ValueError("los must be a vrpguide.loop.los_settings.LosSettings")
        self.los.check_for(self.vehicle)
        validation.scalar(self.metrics_start, "metrics_start", low=0.0, unit="s")
        object.__setattr__(self, "metrics_start", float(self.metrics_start))
        if self.initial_actuators is None:
            object.__setattr__(self, "initial_actuators", (0.0,) * self.vehicle.input_size)
        scales = dict(self.model_scales)
        self.vehicle.plant_vector(**scales)  # checks the names and the values
        object.__setattr__(self, "model_scales", tuple(sorted((str(k), float(v)) for k, v in scales.items())))
        validation.vector(self.initial_velocity, "initial_velocity", 6, ("u", "v", "w", "p", "q", "r"))
        validation.vector(self.initial_position, "initial_position", 3, ("x", "y", "z"))
        attitude = validation.vector(self.initial_attitude, "initial_attitude", 3, ("phi", "theta", "psi"))
        for k, label in enumerate(("phi", "theta", "psi")):
            validation.angle(attitude[k], f"initial_attitude[{k}] ({label})")
        if self.attitude == kinematics.EULER:
            _check_euler_pitch(attitude[1], self.vehicle)
        inputs = self.vehicle.input_layout
        validation.vector(self.initial_actuators, "initial_actuators", inputs.size, inputs.labels)
        if self.initial_varpi is not None and self.structure == curves.CURVES:
            first = float(self.path.segment_lengths[0])  # the particle starts on the first piece
            validation.scalar(self.initial_varpi, "initial_varpi", 0.0, first, unit="m (the first piece)")
        elif self.initial_varpi is not None:
            validation.scalar(self.initial_varpi, "initial_varpi", unit="m")
        validation.scalar(self.duration, "duration", low=0.0, low_open=True, unit="s")
        steps = self.duration / self.settings.step
        if steps < 1 - 1e-9 or steps > MAX_STEPS:
            raise ValueError(
                f"duration must span 1 to {MAX_STEPS} steps of {self.settings.step} s, got {self.duration} s "
                f"({steps:.6g} steps)"
            )
        for name in ("initial_velocity", "initial_position", "initial_attitude", "initial_actuators"):
            object.__setattr__(self, name, tuple(float(v) for v in getattr(self, name)))

    def replace(self, **changes):
        """A copy with some fields changed (checked again)."""
        return dataclasses.replace(self, **changes)

    @property
    def steps(self):
        """Number of periods up to the time limit."""
        return int(math.ceil(self.duration / self.settings.step - 1e-9))

    @property
    def structure(self):
        """The path structure of the compiled step (:data:`vrpguide.guidance.curves.STRUCTURES`)."""
        return curves.CURVES if isinstance(self.path, curves.CurvedPath) else curves.STRAIGHT_LEGS

    @property
    def variant(self):
        """``(attitude, structure)``: what selects the compiled closed loop beside the vehicle and the law."""
        return self.attitude, self.structure

    @property
    def engine_options(self):
        """The keywords of :func:`vrpguide.simulation.simulate.engine` beyond the vehicle, backend and law: none
        for the committed structure, else the ``attitude`` and ``structure`` of the variant."""
        return {} if self.is_committed_structure else {"attitude": self.attitude, "structure": self.structure}

    @property
    def is_committed_structure(self):
        """True for straight legs with Euler angles: the structure of the committed library (``generated/``)."""
        return self.variant == (kinematics.EULER, curves.STRAIGHT_LEGS)

    def parameter_vector(self):
        """The parameter vector ``p`` of this scenario's law, settings, vehicle and path."""
        if closed_loop.is_vrp_law(self.law):
            radius = self.path.acceptance_radius if self.structure == curves.STRAIGHT_LEGS else UNUSED_ACCEPTANCE_RADIUS
            return self.settings.pack(self.vehicle, radius)
        return los_settings.pack(self.vehicle, self.law, self.settings, self.los, self.path.acceptance_radius)

    def plant_vector(self):
        """The plant parameters (the vehicle's ``plant_layout``) with this scenario's model scales."""
        return self.vehicle.plant_vector(**dict(self.model_scales))

    @functools.cached_property
    def run_arguments(self):
        """The read-only arrays every run of this scenario hands the time loop, whatever its seed
        (:class:`vrpguide.simulation.simulate.RunArguments`), made on first use (and again after a copy or
        a pickle, which leave them out)."""
        from vrpguide.simulation import simulate

        return simulate.run_arguments(self)

    def __getstate__(self):
        """The fields only: a copy or an unpickled scenario makes its own :attr:`run_arguments`."""
        state = dict(self.__dict__)
        state.pop("run_arguments", None)
        return state

    def initial_state(self):
        """The closed-loop state (:func:`vrpguide.loop.closed_loop.state_layout` of the law and attitude) at the
        start."""
        if self.attitude == kinematics.QUATERNION:
            quaternion = np.array(ca.evalf(kinematics.euler_to_quaternion(*self.initial_attitude))).ravel()
            pose = [*self.initial_position, *quaternion]
        else:
            pose = [*self.initial_position, *self.initial_attitude]
        vehicle = self.vehicle.state(self.initial_velocity, pose, self.initial_actuators)
        if not closed_loop.is_vrp_law(self.law):
            controller = los_step.initial_controller(
                self.vehicle, self.law, self.initial_attitude, self.initial_actuators[self.vehicle.propeller_index]
            )
            return closed_loop.state_layout(self.vehicle, self.law).pack(
                {"vehicle": vehicle, "controller": controller, "applied": self.initial_actuators}
            )
        varpi = self.initial_varpi
        if varpi is None:
            rotation = np.array(ca.evalf(kinematics.euler_rotation(*self.initial_attitude)))
            vrp = np.array(self.initial_position) + rotation @ np.array(self.settings.vrp)
            if self.structure == curves.CURVES:
                varpi = self.path.initial_arclength(vrp)
            else:
                start, end = self.path.waypoints[0], self.path.waypoints[1]
                tangent = (end - start) / np.linalg.norm(end - start)
                varpi = float(tangent @ (vrp - start))
        return closed_loop.state_layout(self.vehicle, self.law, self.attitude).pack(
            {"vehicle": vehicle, "controller": [varpi, 0.0, 0.0, 0.0], "applied": self.initial_actuators}
        )


def _steepest_beyond_limit(route):
    """``(piece, arclength, elevation)`` of the first piece of the curved path ``route`` whose steepest point
    (:func:`vrpguide.guidance.curves.steepest_point`, in closed form) reaches the Euler-angle pitch limit, or None."""
    for k, row in enumerate(route.design_pieces()):
        arclength, elevation = curves.steepest_point(row)
        if abs(elevation) >= closed_loop.EULER_PITCH_LIMIT:
            return k, arclength, elevation
    return None


def _refuse_euler_path(piece, arclength, elevation):
    """Raise: a curved path this steep makes the pitch pass the Euler-angle limit (eq. 2b: singular at 90 deg)."""
    limit = closed_loop.EULER_PITCH_LIMIT
    raise ValueError(
        f"the path {'dives' if elevation < 0 else 'climbs'} at {math.degrees(abs(elevation)):.4g}"
        f" deg (piece {piece}, {arclength:.4g} m from its start): a vehicle following it pitches beyond "
        f"{math.degrees(limit):.4g} deg, where the Euler-angle rates (eq. 2b) are singular; set [simulation] "
        'attitude = "quaternion" (Scenario(attitude="quaternion"))'
    )


def _check_euler_pitch(theta, vehicle):
    """Raise unless the initial pitch ``theta`` (rad) is inside the Euler-angle pitch limit of the closed loop.

    :data:`~vrpguide.loop.closed_loop.EULER_PITCH_LIMIT` is where a curved path's step stops with model_domain
    (the Euler-angle rates of eq. 2b grow as ``1 / cos theta``); a start beyond it would stop at step 0 there, and on
    straight legs run on rates within 1 deg of the singularity.
    """
    limit = closed_loop.EULER_PITCH_LIMIT
    if abs(theta) < limit:
        return
    if kinematics.QUATERNION in vehicle.attitudes:
        hint = 'for a steeper start set [simulation] attitude = "quaternion" (Scenario(attitude="quaternion"))'
    else:
        hint = f"the {vehicle.title} model has Euler-angle attitude only"
    raise ValueError(
        f"initial_attitude[1] (theta) must be in (-{math.degrees(limit):.4g}, {math.degrees(limit):.4g}) deg with "
        f"Euler-angle attitude (eq. 2b is singular at +-90 deg), got {math.degrees(theta):.6g} deg "
        f"({float(theta)!r} rad); {hint}"
    )


def _check_vertical_integral(settings, piece, arclength, elevation):
    """Raise if there is cross- or vertical-track integral action on a curved path that passes the vertical
    (within 1 deg) at ``arclength`` of ``piece``.

    At a vertical tangent ``chi_p`` (eq. 8a) jumps by pi: the path frame turns 180 deg about the tangent,
    ``y_e`` and ``z_e`` change sign, and ``z_int[1:3]``, which does not, would then push the wrong way.
    """
    if settings.k_i[1] == 0 and settings.k_i[2] == 0:
        return
    raise ValueError(
        f"[guidance] k_i = {list(settings.k_i)}: the path passes the vertical (piece {piece}, "
        f"{arclength:.4g} m from its start, {math.degrees(abs(elevation)):.4g} deg), where its frame "
        "turns 180 deg about the tangent (chi_p of eq. 8a jumps by pi) and the cross- and vertical-track "
        "integrals would push the wrong way; k_i[1] and k_i[2] must be 0 on this path"
    )


# --- TOML -----------------------------------------------------------------------
_TOP = {
    "name",
    "description",
    "duration",
    "vehicle",
    "path",
    "guidance",
    "initial",
    "noise",
    "current",
    "model",
    "metrics",
    "simulation",
}
_PATH = {"waypoints", "acceptance_radius", "finish"}
_HELIX = {"centre", "radius", "climb_per_radian", "depth_change_per_turn", "turns", "sweep", "direction",
          "start_angle", "finish"}  # fmt: skip
_PATH_FIELDS = {  # the fields of each [path] kind, besides ``kind``
    "waypoints": _PATH | {"turn_radius"},
    "helix": _HELIX,
    "arc": _HELIX,
    "pieces": {"pieces", "finish"},
}
SIDESLIP_FIELD = "sideslip_compensation"  # [guidance] sideslip_compensation = true: law "vrp_sideslip"
_GUIDANCE = {f.name for f in dataclasses.fields(GuidanceSettings)} | {"law", SIDESLIP_FIELD} | set(los_settings.GROUPS)
_INITIAL = {"velocity", "position", "attitude", "actuators", "varpi"}
_NOISE = {f.name for f in dataclasses.fields(MeasurementNoise)}
CURRENT_NAMES = {model: kind for kind, model in CURRENT_KINDS.items() if model is not None}

# The kind of value of each field: "number", "string", "vector" (a list of numbers) or "rows" (a list of lists
# of numbers).  Guidance fields follow their default (a float: "number", otherwise "vector"); current fields
# other than kind are numbers.
_KINDS = {
    "top level": {"name": "string", "description": "string", "duration": "number"},
    "[path]": {
        "kind": "string",
        "waypoints": "rows",
        "acceptance_radius": "number",
        "finish": "string",
        "turn_radius": "number",
        "centre": "vector",
        "radius": "number",
        "climb_per_radian": "number",
        "depth_change_per_turn": "number",
        "turns": "number",
        "sweep": "number",
        "direction": "string",
        "start_angle": "number",
        "pieces": "rows",
    },
    "[simulation]": {"attitude": "string"},
    "[initial]": {
        "velocity": "vector",
        "position": "vector",
        "attitude": "vector",
        "actuators": "vector",
        "varpi": "number",
    },
    "[noise]": {"position_std": "number", "attitude_std": "number"},
    "[current]": {"kind": "string"},
}
# Fields that hold angles (rad) or angular rates (rad/s); each is also accepted in degrees as <field>_deg.
# Per section and field: the entries measured in rad (None: a scalar), and whether they are rates.
ANGLE_FIELDS = {
    "[initial]": {"attitude": "angle", "velocity": "rate", "actuators": "angle"},
    "[noise]": {"attitude_std": "angle"},
    "[current]": {"direction": "angle", "direction_std": "angle"},
    "[guidance]": {"rate_limits": "rate"},
    "[path]": {"start_angle": "angle", "sweep": "turn"},  # a sweep may exceed one turn: converted, not bounded
}
DEGREES_SUFFIX = "_deg"
HELIX_TURNS = 1e4  # the most turns of a helix or arc (curves.HelixPath: sweep <= 2 pi 1e4 rad)
# The range of each <field>_deg as written (its angle entries, in deg or deg/s): (low, high, low open, unit, inf
# allowed); checked before the conversion, so that a message names the _deg field and the range in degrees.
DEGREE_RANGES = {
    ("[initial]", "attitude"): (-360.0, 360.0, False, "deg", False),
    ("[initial]", "actuators"): (-360.0, 360.0, False, "deg", False),
    ("[initial]", "velocity"): (-math.inf, math.inf, False, "deg/s", False),
    ("[noise]", "attitude_std"): (0.0, 360.0, False, "deg", False),
    ("[current]", "direction"): (-360.0, 360.0, False, "deg", False),
    ("[current]", "direction_std"): (0.0, 360.0, False, "deg", False),
    ("[guidance]", "rate_limits"): (0.0, math.inf, True, "deg/s", True),
    ("[path]", "start_angle"): (-360.0, 360.0, False, "deg", False),
    ("[path]", "sweep"): (0.0, 360.0 * HELIX_TURNS, True, "deg", False),
}


def _check_keys(table, allowed, where, source):
    if not isinstance(table, dict):
        raise ScenarioError(f"{source}: {where} must be a table, got {_describe(table)}")
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise ScenarioError(f"{source}: {where}: unknown field {unknown[0]!r}; allowed: {', '.join(sorted(allowed))}")


def _field(source, where, build):
    try:
        return build()
    except (ValueError, TypeError) as error:
        raise ScenarioError(f"{source}: {where}: {error}") from error


def _describe(value):
    """``value`` in words for a message: its TOML type and text."""
    if isinstance(value, str):
        return f"the string {value!r}"
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list):
        return f"the list {value!r}"
    return repr(value)


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _check_kind(value, kind, name, where, source):
    """Raise a ScenarioError naming ``name`` unless ``value`` is of ``kind`` (see ``_KINDS``)."""

    def fail(label, wanted, got):
        raise ScenarioError(f"{source}: {where}: {label} must be {wanted}, got {_describe(got)}")

    if kind == "string":
        if not isinstance(value, str):
            fail(name, "a string", value)
    elif kind == "number":
        if not _is_number(value):
            fail(name, "a number", value)
    elif kind == "vector":
        if not isinstance(value, list):
            fail(name, "a list of numbers", value)
        for k, entry in enumerate(value):
            if not _is_number(entry):
                fail(f"{name}[{k}]", "a number", entry)
    elif kind == "rows":
        if not isinstance(value, list):
            fail(name, "a list of [x, y, z] rows of numbers", value)
        for k, row in enumerate(value):
            if not isinstance(row, list):
                fail(f"{name}[{k}]", "a list of numbers", row)
            for j, entry in enumerate(row):
                if not _is_number(entry):
                    fail(f"{name}[{k}][{j}]", "a number", entry)
    else:  # pragma: no cover - the table above lists every kind
        raise AssertionError(kind)


def _guidance_kind(name):
    default = GuidanceSettings.__dataclass_fields__[name].default
    return "number" if isinstance(default, float) else "vector"


def _angle_entries(where, name, value, vehicle):
    """Indices of the entries of ``value`` measured in rad or rad/s (None for a scalar field)."""
    if not isinstance(value, list):
        return None
    if where == "[initial]" and name == "velocity":
        return [k for k in range(len(value)) if k >= 3]  # p, q, r (rad/s)
    if name in ("actuators", "rate_limits"):
        units = vehicle.input_layout.units
        return [k for k in range(len(value)) if k < len(units) and units[k] == "rad"]
    return list(range(len(value)))


def _in_degrees(table, where, vehicle, source):
    """``table`` (type-checked) with each ``<angle field>_deg`` converted to its radian field.

    An angle given in radians outside ``[-2 pi, 2 pi]`` is an error that suggests the ``_deg`` field; a ``_deg``
    field is checked as written, in degrees (``DEGREE_RANGES``).
    """
    table = dict(table)
    for name, kind in ANGLE_FIELDS.get(where, {}).items():
        degrees = name + DEGREES_SUFFIX
        if name in table and degrees in table:
            raise ScenarioError(f"{source}: {where}: give {name} (rad) or {degrees} (deg), not both")
        if name in table and kind == "angle":
            value = table[name]
            entries = _angle_entries(where, name, value, vehicle)
            for k in [None] if entries is None else entries:
                angle = value if k is None else value[k]
                if abs(angle) > 2 * math.pi:
                    label = name if k is None else f"{name}[{k}]"
                    raise ScenarioError(
                        f"{source}: {where}: {label} = {angle!r} rad is outside [-2 pi, 2 pi]; "
                        f"for degrees write {degrees} instead of {name}"
                    )
        if degrees in table:
            value = table.pop(degrees)
            entries = _angle_entries(where, name, value, vehicle)
            low, high, low_open, unit, infinite = DEGREE_RANGES[(where, name)]
            for k in [None] if entries is None else entries:
                written = value if k is None else value[k]
                label = degrees if k is None else f"{degrees}[{k}]"
                if not (infinite and written == math.inf):
                    _field(source, where, lambda: validation.degrees(written, label, low, high, low_open, unit))
            if entries is None:
                table[name] = math.radians(value)
            else:
                table[name] = [math.radians(v) if k in entries else v for k, v in enumerate(value)]
    return table


def _allowed(names, where):
    return set(names) | {name + DEGREES_SUFFIX for name in ANGLE_FIELDS.get(where, {}) if name in names}


def _checked_table(data, key, allowed, where, source, vehicle, kind_of):
    """The section ``key`` of ``data`` (empty if absent): keys and value types checked, degrees converted."""
    table = data.get(key, {})
    _check_keys(table, _allowed(allowed, where), where, source)
    for name, value in table.items():
        base = name[: -len(DEGREES_SUFFIX)] if name not in allowed and name.endswith(DEGREES_SUFFIX) else name
        _check_kind(value, kind_of(base), name, where, source)
    return _in_degrees(table, where, vehicle, source)


def _current(table, source, vehicle):
    if not isinstance(table, dict):
        raise ScenarioError(f"{source}: [current] must be a table, got {_describe(table)}")
    kind = table.get("kind", "none")
    if not isinstance(kind, str) or kind not in CURRENT_KINDS:
        raise ScenarioError(f"{source}: [current] kind: must be one of {', '.join(CURRENT_KINDS)}, got {kind!r}")
    model = CURRENT_KINDS[kind]
    fields = {f.name for f in dataclasses.fields(model)} if model is not None else set()
    table = _checked_table(
        {"current": table}, "current", fields | {"kind"}, "[current]", source, vehicle,
        lambda name: "string" if name == "kind" else "number",
    )  # fmt: skip
    if model is None:
        return current_models.ConstantCurrent()
    return _field(source, "[current]", lambda: model(**{k: v for k, v in table.items() if k != "kind"}))


def _vehicle(value, source):
    """The vehicle of the top-level ``vehicle`` field: a name, or a table with ``name`` and options."""
    if isinstance(value, str):
        name, options = value, {}
    elif isinstance(value, dict) and isinstance(value.get("name"), str):
        name, options = value["name"], {k: v for k, v in value.items() if k != "name"}
    else:
        raise ScenarioError(
            f"{source}: top level: vehicle must be a name or a table with a name, got {_describe(value)}"
        )
    if name in vehicles.MODULES:
        parameters = inspect.signature(importlib.import_module(vehicles.MODULES[name]).vehicle).parameters
        for option, given in options.items():
            default = parameters[option].default if option in parameters else inspect.Parameter.empty
            if isinstance(default, (bool, str)) and type(given) is not type(default):
                wanted = "a boolean (true or false)" if isinstance(default, bool) else "a string"
                raise ScenarioError(f"{source}: top level: vehicle {option} must be {wanted}, got {_describe(given)}")
    return _field(source, "top level: vehicle", lambda: vehicles.get(name, **options))


def from_dict(data, source="<scenario>"):
    """A :class:`Scenario` from the parsed TOML ``data``; ``source`` names it in messages.

    Every field is type-checked (a message names the section and the field);
    angle fields (see ``ANGLE_FIELDS``) are also accepted in degrees as
    ``<field>_deg`` (checked in degrees as written), and an angle in radians outside ``[-2 pi, 2 pi]`` is an error.
    """
    _check_keys(data, _TOP, "top level", source)
    for required in ("name", "path"):
        if required not in data:
            raise ScenarioError(f"{source}: missing field {required!r}")
    for key, kind in _KINDS["top level"].items():
        if key in data:
            _check_kind(data[key], kind, key, "top level", source)
    vehicle = _vehicle(data.get("vehicle", "remus100"), source)
    waypoints = _path(data.get("path"), source, vehicle)
    simulation_table = _checked_table(
        data, "simulation", {"attitude"}, "[simulation]", source, vehicle, _KINDS["[simulation]"].get
    )
    attitude = simulation_table.get("attitude", kinematics.EULER)
    if attitude not in kinematics.ATTITUDES:
        raise ScenarioError(
            f"{source}: [simulation] attitude: must be one of {', '.join(kinematics.ATTITUDES)}, got {attitude!r}"
        )
    raw_guidance = data.get("guidance", {})
    _check_keys(raw_guidance, _allowed(_GUIDANCE, "[guidance]"), "[guidance]", source)
    raw_guidance = dict(raw_guidance)
    law = raw_guidance.pop("law", "vrp")
    if not isinstance(law, str) or law not in closed_loop.LAWS:
        raise ScenarioError(f"{source}: [guidance] law: must be one of {', '.join(closed_loop.LAWS)}, got {law!r}")
    compensation = raw_guidance.pop(SIDESLIP_FIELD, False)
    if not isinstance(compensation, bool):
        raise ScenarioError(
            f"{source}: [guidance] {SIDESLIP_FIELD} must be true or false, got {_describe(compensation)}"
        )
    if compensation and not closed_loop.is_vrp_law(law):
        raise ScenarioError(f"{source}: [guidance] {SIDESLIP_FIELD} = true is a form of the VRP law, not of {law!r}")
    if compensation:
        law = "vrp_sideslip"
    groups = {}
    for group in los_settings.GROUPS:
        table = raw_guidance.pop(group, {})
        _check_keys(table, set(table), f"[guidance.{group}]", source)
        groups[group] = table
    tunable_fields = _GUIDANCE - {"law", SIDESLIP_FIELD, *los_settings.GROUPS}
    guidance_table = _checked_table(
        {"guidance": raw_guidance}, "guidance", tunable_fields, "[guidance]", source, vehicle, _guidance_kind
    )
    tunables = _field(source, "[guidance]", lambda: GuidanceSettings(**guidance_table))
    _field(source, "[guidance]", lambda: tunables.check_for(vehicle))
    los = _field(source, "[guidance]", lambda: LosSettings(**groups))
    _field(source, "[guidance]", lambda: los.check_for(vehicle))
    metrics_table = _checked_table(data, "metrics", {"start"}, "[metrics]", source, vehicle, lambda name: "number")
    initial = _checked_table(data, "initial", _INITIAL, "[initial]", source, vehicle, _KINDS["[initial]"].get)
    noise_table = _checked_table(data, "noise", _NOISE, "[noise]", source, vehicle, _KINDS["[noise]"].get)
    noise = _field(source, "[noise]", lambda: MeasurementNoise(**noise_table))
    current = _current(data.get("current", {}), source, vehicle)
    scale_fields = {f"{name}_scale" for name in vehicle.scale_names}
    model_table = _checked_table(data, "model", scale_fields, "[model]", source, vehicle, lambda name: "number")
    model_scales = tuple((key[: -len("_scale")], value) for key, value in model_table.items())
    defaults = Scenario.__dataclass_fields__
    starts = {f"initial_{key}": initial.get(key, defaults[f"initial_{key}"].default) for key in sorted(_INITIAL)}
    # each check under the section of its field: the attitude, then the path, then the law and gains on it
    straight = mission.WaypointPath([[0.0, 0.0, 0.0], [100.0, 0.0, 0.0]], 1.0)
    check = {"name": "check", "vehicle": vehicle, "attitude": attitude}
    _field(source, "[simulation]", lambda: Scenario(path=straight, **check))
    _field(source, "[guidance]", lambda: Scenario(path=straight, settings=tunables, law=law, **check))
    along_only = dataclasses.replace(tunables, k_i=(tunables.k_i[0], 0.0, 0.0))
    on_path = _field(source, "[path]", lambda: Scenario(path=waypoints, settings=along_only, **check))
    base = _field(source, "[guidance]", lambda: on_path.replace(settings=tunables, law=law))
    for key in sorted(_INITIAL):
        _field(source, f"[initial] {key}", lambda: base.replace(**{f"initial_{key}": starts[f"initial_{key}"]}))
    values = {
        "name": data["name"],
        "description": data.get("description", ""),
        "duration": data.get("duration", defaults["duration"].default),
        "path": waypoints,
        "settings": tunables,
        "vehicle": vehicle,
        "noise": noise,
        "current": current,
        "model_scales": model_scales,
        "law": law,
        "los": los,
        "metrics_start": metrics_table.get("start", defaults["metrics_start"].default),
        "attitude": attitude,
        **starts,
    }
    return _field(source, "top level", lambda: Scenario(**values))


def _path(table, source, vehicle):
    """The path of the ``[path]`` table: a waypoint path, or a curved path of its ``kind`` (:data:`PATH_KINDS`)."""
    if not isinstance(table, dict):
        raise ScenarioError(f"{source}: [path] must be a table, got {_describe(table)}")
    kind = table.get("kind", "waypoints")
    if not isinstance(kind, str) or kind not in PATH_KINDS:
        raise ScenarioError(f"{source}: [path] kind: must be one of {', '.join(PATH_KINDS)}, got {kind!r}")
    allowed = _PATH_FIELDS[kind] | {"kind"}
    path_table = _checked_table({"path": table}, "path", allowed, "[path]", source, vehicle, _KINDS["[path]"].get)
    finish = path_table.get("finish", "stop")

    def given(*names, needed=True):
        present = [name for name in names if name in path_table]
        if len(present) > 1:
            raise ScenarioError(f"{source}: [path] give {' or '.join(names)}, not {' and '.join(present)}")
        if needed and not present:
            raise ScenarioError(f'{source}: [path] kind = "{kind}" needs {" or ".join(names)}')
        return present[0] if present else None

    if kind == "waypoints":
        given("waypoints")
        if given("acceptance_radius", "turn_radius") == "turn_radius":
            return _field(
                source, "[path]",
                lambda: curves.FilletedPath(path_table["waypoints"], path_table["turn_radius"], finish),
            )  # fmt: skip
        return _field(
            source,
            "[path]",
            lambda: mission.WaypointPath(path_table["waypoints"], path_table["acceptance_radius"], finish),
        )
    if kind == "pieces":
        given("pieces")
        return _field(source, "[path]", lambda: curves.PiecewisePath(path_table["pieces"], finish))
    given("centre")
    given("radius")
    options = {"kind": kind, "finish": finish}
    climb = given("climb_per_radian", "depth_change_per_turn", needed=False)
    _field(source, "[path]", lambda: _check_helix_fields(table, kind, climb))
    if climb == "climb_per_radian":
        options["climb_per_radian"] = path_table[climb]
    elif climb is not None:
        options["climb_per_radian"] = -path_table[climb] / (2 * math.pi)
    if given("turns", "sweep") == "turns":
        options["sweep"] = path_table["turns"] * 2 * math.pi
    else:
        options["sweep"] = path_table["sweep"]
    for name in ("direction", "start_angle"):
        if name in path_table:
            options[name] = path_table[name]
    return _field(
        source, "[path]", lambda: curves.HelixPath(centre=path_table["centre"], radius=path_table["radius"], **options)
    )


def _check_helix_fields(table, kind, climb):
    """Check the helix fields as written (before conversion: ``turns`` and ``depth_change_per_turn``; the ``_deg``
    fields are checked by ``DEGREE_RANGES``), so that a message names the field of the file; an arc has no climb."""
    largest = curves.LARGEST_RADIUS
    ranges = {
        "turns": (0.0, HELIX_TURNS, ""),
        "depth_change_per_turn": (-2 * math.pi * largest, 2 * math.pi * largest, "m"),
    }
    for name, (low, high, unit) in ranges.items():
        if name in table:
            validation.scalar(table[name], name, low, high, low_open=name == "turns", unit=unit)
    if kind == "arc" and climb is not None and table[climb] != 0:
        raise ValueError(
            f'kind = "arc" is a circular arc (no climb): {climb} must be 0, got {table[climb]!r}; for a climb or '
            'descent write kind = "helix"'
        )


def to_toml(scenario):
    """The TOML text of ``scenario``: :func:`from_dict` of its parsed text gives the same scenario, bit for bit.

    Every field is written, in SI units and radians (floats as Python's
    shortest round-trip repr); the vehicle by the name and options of the
    :func:`vrpguide.vehicles.get` call that built it.

    Raises
    ------
    ValueError
        The vehicle was not built by :func:`vrpguide.vehicles.get`, or the
        current is not one of the kinds of ``CURRENT_KINDS``.
    """
    from vrpguide import __version__

    if not scenario.vehicle.origin:
        raise ValueError("to_toml needs a vehicle built by vrpguide.vehicles.get (it names the vehicle by its origin)")
    name, options = scenario.vehicle.origin
    vehicle = _toml_value(name) if not options else _toml_value({"name": name, **dict(options)})
    kind = CURRENT_NAMES.get(type(scenario.current))
    if kind is None:
        raise ValueError(f"to_toml: current {type(scenario.current).__name__} is none of {', '.join(CURRENT_KINDS)}")
    lines = [
        f"# Scenario written by vrpguide {__version__} (vrpguide.simulation.scenario.to_toml): SI units and radians.",
        f"name = {_toml_value(scenario.name)}",
        f"description = {_toml_value(scenario.description)}",
        f"duration = {_toml_value(scenario.duration)}",
        f"vehicle = {vehicle}",
        "",
        "[path]",
        *_toml_path(scenario.path),
        "",
        "[guidance]",
        f"law = {_toml_value(scenario.law)}",
        *_toml_fields(scenario.settings),
        *[
            line
            for group in los_settings.GROUPS
            if getattr(scenario.los, group)
            for line in ("", f"[guidance.{group}]", *_toml_pairs(getattr(scenario.los, group)))
        ],
        "",
        "[initial]",
    ]
    for key in ("velocity", "position", "attitude", "actuators", "varpi"):
        value = getattr(scenario, f"initial_{key}")
        if value is not None:
            lines.append(f"{key} = {_toml_value(value)}")
    lines += ["", "[noise]", *_toml_fields(scenario.noise), "", "[current]", f"kind = {_toml_value(kind)}"]
    lines += _toml_fields(scenario.current)
    lines += ["", "[metrics]", f"start = {_toml_value(scenario.metrics_start)}"]
    if scenario.attitude != kinematics.EULER:
        lines += ["", "[simulation]", f"attitude = {_toml_value(scenario.attitude)}"]
    if scenario.model_scales:
        lines += ["", "[model]", *[f"{name}_scale = {_toml_value(factor)}" for name, factor in scenario.model_scales]]
    return "\n".join(lines) + "\n"


def _toml_path(route):
    """The lines of the ``[path]`` table of ``route`` (every kind reads back to the same path, bit for bit)."""
    if isinstance(route, curves.HelixPath):
        return [
            f"kind = {_toml_value(route.kind)}",
            *[f"{name} = {_toml_value(getattr(route, name))}"
              for name in ("centre", "radius", "climb_per_radian", "sweep", "direction", "start_angle", "finish")],
        ]  # fmt: skip
    if isinstance(route, curves.PiecewisePath):
        rows = route.design_pieces()[:, : curves.PIECE_LAYOUT.size - 1]
        return ['kind = "pieces"', "pieces = [", *[f"    {_toml_value(row)}," for row in rows], "]",
                f"finish = {_toml_value(route.finish)}"]  # fmt: skip
    lines = ["waypoints = [", *[f"    {_toml_value(row)}," for row in route.waypoints], "]"]
    if isinstance(route, curves.FilletedPath):
        return ['kind = "waypoints"', *lines, f"turn_radius = {_toml_value(route.turn_radius)}",
                f"finish = {_toml_value(route.finish)}"]  # fmt: skip
    return [
        *lines,
        f"acceptance_radius = {_toml_value(route.acceptance_radius)}",
        f"finish = {_toml_value(route.finish)}",
    ]


def _toml_fields(record):
    """``name = value`` lines of every field of the dataclass ``record`` that is not None."""
    values = ((f.name, getattr(record, f.name)) for f in dataclasses.fields(record))
    return [f"{name} = {_toml_value(value)}" for name, value in values if value is not None]


def _toml_pairs(table):
    """``name = value`` lines of the mapping (or tuple of pairs) ``table``."""
    return [f"{name} = {_toml_value(value)}" for name, value in dict(table).items()]


def _toml_value(value):
    """``value`` as TOML: booleans, numbers (exact repr), strings, arrays, inline tables."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False).replace("\x7f", "\\u007f")
    if isinstance(value, dict):
        return "{" + ", ".join(f"{key} = {_toml_value(entry)}" for key, entry in value.items()) + "}"
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml_value(entry) for entry in value) + "]"
    raise ValueError(f"to_toml: cannot write {type(value).__name__} {value!r} as TOML")


def load(file):
    """A :class:`Scenario` from a TOML file."""
    file = pathlib.Path(file)
    try:
        data = tomllib.loads(file.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as error:
        raise ScenarioError(f"{file}: not valid TOML: {error}") from error
    return from_dict(data, str(file))


def builtin_names():
    """Names of the built-in scenarios."""
    folder = importlib.resources.files("vrpguide") / "scenarios"
    return sorted(p.name[: -len(".toml")] for p in folder.iterdir() if p.name.endswith(".toml"))


def builtin_path(name):
    """The TOML file (an importlib resource) of the built-in scenario ``name``."""
    if name not in builtin_names():
        raise ScenarioError(f"no built-in scenario {name!r}; built-ins: {', '.join(builtin_names())}")
    return importlib.resources.files("vrpguide") / "scenarios" / f"{name}.toml"


def builtin(name):
    """The built-in scenario ``name`` (see :func:`builtin_names`)."""
    resource = builtin_path(name)
    return from_dict(tomllib.loads(resource.read_text(encoding="utf-8")), f"built-in {name}")


def resolve(name_or_file):
    """A built-in by name, or a TOML file by path."""
    if name_or_file in builtin_names():
        return builtin(name_or_file)
    candidate = pathlib.Path(name_or_file)
    if candidate.suffix == ".toml" or candidate.exists():
        if not candidate.is_file():
            raise ScenarioError(f"{name_or_file}: no such file")
        return load(candidate)
    raise unknown(name_or_file)


def unknown(name_or_file):
    """The :class:`ScenarioError` of a name that is neither a built-in scenario nor a file (listing the built-ins)."""
    return ScenarioError(
        f"{name_or_file!r} is neither a built-in scenario ({', '.join(builtin_names())}) nor a TOML file"
    )
