"""Sweep factors: a scenario field named ``"<section>.<field>"``, applied to a :class:`Scenario`.

Every field a scenario has can be a factor of a sweep (SI units and radians;
an angle also as ``<name>_deg`` in degrees, checked as written: one turn either
way, a standard deviation in ``[0, 360]`` deg):

``initial.cross_offset``, ``initial.along_offset``, ``initial.vertical_offset`` (m)
    the start moved across, along and below the first leg (its path frame, eq. 11); the
    particle starts at the projection of the VRP unless the scenario fixes ``initial_varpi``.
``initial.<u|v|w|p|q|r>``, ``initial.<x|y|z>``, ``initial.<phi|theta|psi>`` (m/s, rad/s, m, rad)
    one entry of the initial velocity (BODY), position (NED) or attitude.
``current.<field>``
    a field of the scenario's current model (e.g. ``speed``, ``direction``,
    ``vertical``, ``speed_std``; see :mod:`vrpguide.simulation.current`).
``guidance.<field>``
    a field of :class:`~vrpguide.loop.settings.GuidanceSettings`
    (``particle_speed``, ``tracking_gain``, ...), one entry of a vector field
    by its label (``vrp_x``/``vrp_y``/``vrp_z``, ``k_p_x``..., ``k_i_z``,
    ``inner_gains_u``..., ``integral_limit_y``, ``rate_limits_<input>``), or a
    field of the scenario itself (e.g. the guidance law where the scenario has one).
``noise.position_std``, ``noise.attitude_std`` (m, rad)
``model.<group>_scale``
    a factor of the plant model (:mod:`vrpguide.vehicles`: ``drag_scale``,
    ``added_mass_scale``, ...); the autopilot keeps the nominal model.
``path.acceptance_radius`` (m), ``duration`` (s)

Unknown names are a ValueError naming the factor and what exists; in
:func:`apply_all` a value the scenario does not take is a ValueError that
begins with the factor's name and value.
"""

import dataclasses
import json
import math

import casadi as ca
import numpy as np

from vrpguide import validation
from vrpguide.guidance import mission, path
from vrpguide.loop import settings
from vrpguide.simulation import scenario as scenarios

VECTOR_ENTRIES = {
    "vrp": ("x", "y", "z"),
    "k_p": ("x", "y", "z"),
    "k_i": ("x", "y", "z"),
    "integral_limit": ("x", "y", "z"),
    "inner_gains": settings.DOF_LABELS,
}
INITIAL_FIELDS = {
    "initial_velocity": ("u", "v", "w", "p", "q", "r"),
    "initial_position": ("x", "y", "z"),
    "initial_attitude": ("phi", "theta", "psi"),
}
ANGLES = {"direction", "phi", "theta", "psi", "attitude_std", "direction_std"}
DEVIATIONS = {"attitude_std", "direction_std"}  # standard deviations: in [0, 360] deg; other angles in [-360, 360]


def _radians(name, value):
    """``(field, value in SI)``: a ``*_deg`` name gives the radian field and the converted value.

    The value of a ``*_deg`` name is checked as written, in degrees (one turn either way; a standard deviation in
    ``[0, 360]`` deg), so that a message names the ``_deg`` field.
    """
    if name.endswith("_deg"):
        field = name[: -len("_deg")]
        if field not in ANGLES:
            raise ValueError(f"{name}: only angles take a _deg variant ({', '.join(sorted(ANGLES))})")
        low = 0.0 if field in DEVIATIONS else -360.0
        return field, math.radians(validation.degrees(value, name, low, 360.0))
    return name, value


def _initial(case, field, value):
    offsets = {"along_offset": 0, "cross_offset": 1, "vertical_offset": 2}  # axes of the first leg's path frame
    if field in offsets:
        if case.structure == "curves":  # the frame of eqs. 8-10 at the first piece's start
            rotation = np.array(ca.evalf(path.path_frame(*case.path.segment_angles(0))))
        else:
            rotation = np.array(ca.evalf(path.leg_of(case.path.leg(0)).frame.rotation))
        position = np.array(case.initial_position) + rotation[:, offsets[field]] * float(value)
        return case.replace(initial_position=tuple(float(v) for v in position))
    for name, labels in INITIAL_FIELDS.items():
        if field in labels:
            values = list(getattr(case, name))
            values[labels.index(field)] = float(value)
            return case.replace(**{name: tuple(values)})
    known = [*offsets, *(label for labels in INITIAL_FIELDS.values() for label in labels)]
    raise ValueError(f"initial.{field} is not a factor; initial factors: {', '.join(known)}")


def _guidance(case, field, value):
    tunables = case.settings
    names = {f.name for f in dataclasses.fields(tunables)}
    if field in names:
        return case.replace(settings=tunables.replace(**{field: value}))
    for vector, labels in VECTOR_ENTRIES.items():
        for k, label in enumerate(labels):
            if field == f"{vector}_{label}":
                values = list(getattr(tunables, vector))
                values[k] = float(value)
                return case.replace(settings=tunables.replace(**{vector: tuple(values)}))
    inputs = case.vehicle.input_layout.labels
    for k, label in enumerate(inputs):
        if field == f"rate_limits_{label}":
            values = list(tunables.rate_limits or (math.inf,) * len(inputs))
            values[k] = float(value)
            return case.replace(settings=tunables.replace(rate_limits=tuple(values)))
    if field in {f.name for f in dataclasses.fields(case)}:
        return case.replace(**{field: value})
    vectors = [f"{v}_{label}" for v, labels in VECTOR_ENTRIES.items() for label in labels]
    raise ValueError(
        f"guidance.{field} is not a factor; guidance factors: {', '.join(sorted(names))}, {', '.join(vectors)}, "
        + ", ".join(f"rate_limits_{label}" for label in inputs)
    )


def _current(case, field, value):
    model = case.current
    names = {f.name for f in dataclasses.fields(model)}
    if field not in names:
        raise ValueError(
            f"current.{field} is not a field of the scenario's current ({type(model).__name__}); "
            f"its fields: {', '.join(sorted(names)) or 'none'}"
        )
    return case.replace(current=dataclasses.replace(model, **{field: value}))


def apply(case, name, value):
    """The scenario ``case`` with the factor ``name`` set to ``value`` (see the module docstring)."""
    section, _, field = name.partition(".")
    if not field and section == "duration":
        return case.replace(duration=float(value))
    if not field:
        raise ValueError(
            f"{name!r} is not a factor: factors are named '<section>.<field>' (vrpguide.simulation.factors)"
        )
    field, value = _radians(field, value)
    if section == "initial":
        return _initial(case, field, value)
    if section == "guidance":
        return _guidance(case, field, value)
    if section == "current":
        return _current(case, field, value)
    if section == "noise":
        if field not in {f.name for f in dataclasses.fields(scenarios.MeasurementNoise)}:
            raise ValueError(f"noise.{field} is not a factor; noise factors: position_std, attitude_std")
        return case.replace(noise=dataclasses.replace(case.noise, **{field: float(value)}))
    if section == "model":
        if not field.endswith("_scale") or field[: -len("_scale")] not in case.vehicle.scale_names:
            scales = ", ".join(f"{n}_scale" for n in case.vehicle.scale_names)
            raise ValueError(f"model.{field} is not a scale of the {case.vehicle.title} model; scales: {scales}")
        scales = dict(case.model_scales)
        scales[field[: -len("_scale")]] = float(value)
        return case.replace(model_scales=tuple(scales.items()))
    if section == "path" and field == "acceptance_radius":
        route = case.path
        return case.replace(path=mission.WaypointPath(route.waypoints, float(value), route.finish))
    raise ValueError(
        f"{name!r} is not a factor; sections: initial, current, guidance, noise, model, path, and duration"
    )


def apply_all(case, factors):
    """``case`` with every factor of ``{name: value}`` applied, in the order given.

    A factor the scenario does not take is a ValueError that begins with the factor's name and value.
    """
    for name, value in factors.items():
        try:
            case = apply(case, name, value)
        except (ValueError, TypeError) as error:
            raise ValueError(f"factor {json.dumps(name)} = {json.dumps(value, default=str)}: {error}") from error
    return case
