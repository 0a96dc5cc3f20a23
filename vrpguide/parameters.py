"""The runtime parameter vector ``p`` shared by every generated function.

Every tunable is a runtime parameter, never a constant baked into the C: the
VRP, the gains, the speeds, the waypoints (up to ``max_waypoints``), the step,
the rate limits.  :class:`ParameterLayout` names the slices of ``p``;
:class:`GuidanceSettings` holds the values a user chooses, checked, and packs
them with a path into ``p``.
"""

import dataclasses
import math

import casadi as ca
import numpy as np

from vrpguide import path, validation

DEFAULT_MAX_WAYPOINTS = 32


@dataclasses.dataclass(frozen=True)
class Field:
    """One named slice of the parameter vector."""

    name: str
    size: int
    unit: str
    description: str


def _fields(max_waypoints):
    return (
        Field("vrp", 3, "m", "E = [eps_x, eps_y, eps_z], the VRP in BODY (eq. 4)"),
        Field("inner_gains", 6, "1/s", "diagonal of K, inner-loop velocity gains (eq. 13)"),
        Field("k_p", 3, "1/s", "diagonal of K_p (eq. 15b)"),
        Field("k_i", 3, "1/s^2", "diagonal of K_i (eq. 15b)"),
        Field("particle_speed", 1, "m/s", "u_p, speed of the path particle (eqs. 25, 29)"),
        Field("tracking_gain", 1, "1/s", "k_x of eq. (28); 0 gives path following (eq. 27)"),
        Field("integral_limit", 3, "m s", "anti-windup bound on |z_int| per axis"),
        Field("acceptance_radius", 1, "m", "R of the sphere of acceptance (eq. 30)"),
        Field("step", 1, "s", "h, the sampling period and RK4 step"),
        Field("rate_limits", 3, "rad/s, rad/s, rpm/s", "actuator rate limits [delta_r, delta_s, n] (inf: none)"),
        Field("divergence_limit", 1, "m", "a run stops as diverged when |eps| exceeds this"),
        Field("waypoint_count", 1, "-", "number of waypoints in use"),
        Field("segments", path.SEGMENT_ROW * max_waypoints, "m", "segment table of the NED waypoints (see path)"),
    )


@dataclasses.dataclass(frozen=True)
class ParameterLayout:
    """The order and sizes of the fields of ``p`` for a given ``max_waypoints``."""

    max_waypoints: int = DEFAULT_MAX_WAYPOINTS

    @property
    def fields(self):
        return _fields(self.max_waypoints)

    @property
    def size(self):
        return sum(f.size for f in self.fields)

    def offsets(self):
        """``{name: slice}`` into ``p``."""
        result, start = {}, 0
        for f in self.fields:
            result[f.name] = slice(start, start + f.size)
            start += f.size
        return result

    def split(self, p):
        """``{name: p[slice]}`` for a symbolic (or numeric) ``p``."""
        return {name: p[s] for name, s in self.offsets().items()}

    def symbol(self):
        """A fresh ``casadi.SX`` parameter vector ``p``."""
        return ca.SX.sym("p", self.size)


@dataclasses.dataclass(frozen=True)
class GuidanceSettings:
    """The tunables of the guidance law, the inner loop and the simulation step.

    Units: SI and radians; rpm for the propeller.  The paper gives none of
    these values; the defaults are this package's choices (see README,
    "Choices where the paper is silent").
    """

    vrp: tuple = (1.5, 0.0, 0.0)  # E (m, BODY): 1.5 m ahead of the origin, 0.7 m ahead of the bow
    inner_gains: tuple = (1.0, 1.0, 1.0, 1.0, 2.0, 2.0)  # K diagonal (1/s); only u, q, r act
    k_p: tuple = (0.2, 0.3, 0.3)  # K_p diagonal (1/s)
    k_i: tuple = (0.0, 0.0, 0.0)  # K_i diagonal (1/s^2)
    particle_speed: float = 2.0  # u_p (m/s), the paper's 2.0 m/s
    tracking_gain: float = 0.0  # k_x (1/s); 0: path following (eq. 27)
    integral_limit: tuple = (math.inf, math.inf, math.inf)  # |z_int| bound (m s)
    step: float = 0.05  # h (s)
    rate_limits: tuple = (math.inf, math.inf, math.inf)  # (rad/s, rad/s, rpm/s); inf: no limit (as in the paper)
    divergence_limit: float = 200.0  # |eps| beyond which a run is diverged (m)

    def __post_init__(self):
        vrp = validation.vector(self.vrp, "vrp", 3, ("eps_x", "eps_y", "eps_z"))
        if vrp[0] <= 0.0:
            raise ValueError(
                f"vrp[0] (eps_x) must be > 0 m, got {vrp[0]}: the VRP lies ahead of the body origin "
                "(paper Sec. II; eps_x = 0 makes the Handy Matrix singular, a VRP behind turns the vehicle around)"
            )
        _nonnegative_vector(self.inner_gains, "inner_gains", 6, ("u", "v", "w", "p", "q", "r"), "1/s")
        for k in (0, 4, 5):
            if self.inner_gains[k] <= 0:
                raise ValueError(f"inner_gains[{k}] must be > 0 (1/s): K must be positive definite on u, q, r")
        k_p = _nonnegative_vector(self.k_p, "k_p", 3, ("x_e", "y_e", "z_e"), "1/s")
        if np.any(k_p <= 0):
            raise ValueError(f"k_p must be > 0 on every axis (1/s): K_p is positive definite (eq. 15b), got {self.k_p}")
        _nonnegative_vector(self.k_i, "k_i", 3, ("x_e", "y_e", "z_e"), "1/s^2")
        validation.scalar(self.particle_speed, "particle_speed", low=0.0, low_open=True, unit="m/s")
        validation.scalar(self.tracking_gain, "tracking_gain", low=0.0, unit="1/s")
        _positive_or_infinite(self.integral_limit, "integral_limit", 3, "m s")
        validation.scalar(self.step, "step", low=0.0, high=1.0, low_open=True, unit="s")
        _positive_or_infinite(self.rate_limits, "rate_limits", 3, "rad/s, rad/s, rpm/s")
        validation.scalar(self.divergence_limit, "divergence_limit", low=0.0, low_open=True, unit="m")
        for name in ("vrp", "inner_gains", "k_p", "k_i", "integral_limit", "rate_limits"):
            object.__setattr__(self, name, tuple(float(v) for v in getattr(self, name)))
        for name in ("particle_speed", "tracking_gain", "step", "divergence_limit"):
            object.__setattr__(self, name, float(getattr(self, name)))

    def replace(self, **changes):
        """A copy with some fields changed (checked again)."""
        return dataclasses.replace(self, **changes)

    def pack(self, waypoint_path, layout=ParameterLayout()):
        """The parameter vector ``p`` (float64) of these settings and a :class:`~vrpguide.path.WaypointPath`."""
        values = {
            "vrp": self.vrp,
            "inner_gains": self.inner_gains,
            "k_p": self.k_p,
            "k_i": self.k_i,
            "particle_speed": self.particle_speed,
            "tracking_gain": self.tracking_gain,
            "integral_limit": self.integral_limit,
            "acceptance_radius": waypoint_path.acceptance_radius,
            "step": self.step,
            "rate_limits": self.rate_limits,
            "divergence_limit": self.divergence_limit,
            "waypoint_count": waypoint_path.count,
            "segments": waypoint_path.segment_table(layout.max_waypoints),
        }
        p = np.empty(layout.size)
        for name, s in layout.offsets().items():
            p[s] = values[name]
        return p


def _nonnegative_vector(value, name, size, labels, unit):
    array = validation.vector(value, name, size, labels)
    negative = np.flatnonzero(array < 0)
    if negative.size:
        k = int(negative[0])
        raise ValueError(f"{name}[{k}] ({labels[k]}) must be >= 0 {unit}, got {array[k]}")
    return array


def _positive_or_infinite(value, name, size, unit):
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError):
        array = np.full(0, np.nan)
    if array.shape != (size,) or np.any(np.isnan(array)) or np.any(array <= 0):
        raise ValueError(f"{name} must be {size} numbers > 0 ({unit}; inf for none), got {value!r}")
    return array
