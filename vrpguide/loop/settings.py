"""The runtime parameter vector ``p`` of the on-board controller, and the user's settings.

Every tunable is a runtime parameter, never a constant baked into the C: the
VRP, the gains, the speeds, the acceptance radius, the step, the rate
limits.  The mission is not in ``p``: the active leg is a separate input fed
by the mission manager (:mod:`vrpguide.guidance.mission`), so a mission may
have any number of waypoints.  :func:`parameter_layout` names the fields of
``p`` for a vehicle (the sizes of the inner-loop gains and the rate limits
follow its DOFs and inputs); :class:`GuidanceSettings` holds the values a
user chooses, checked, and packs them with a path's acceptance radius into
``p``.  :func:`controller_layout` is
the controller's discrete state.
"""

import dataclasses
import functools
import math

import numpy as np

from vrpguide import validation
from vrpguide.layouts import Field, Layout

DOF_LABELS = ("u", "v", "w", "p", "q", "r")
# The smallest eps_x (m): the Handy Matrix (eq. 16) has entries +-1/eps_x, so the commanded pitch and yaw rates
# scale as 1/eps_x; 1 cm is 150 times closer than the default 1.5 m, and the built-ins paper-ideal, paper-current,
# mss-remus100 and npsauv-survey still complete with it, while at 1 mm they diverge (or leave the NPS AUV model's
# domain) within 200 s.
MIN_VRP_X = 0.01
AXIS_LABELS = ("x_e", "y_e", "z_e")


@functools.cache
def rate_limits_field(vehicle) -> Field:
    """The field ``rate_limits`` of ``p``: one rate limit per input of ``vehicle`` (its unit per second; inf: none)."""
    inputs = vehicle.input_layout
    return Field(
        "rate_limits",
        inputs.size,
        tuple(f"{u}/s" for u in inputs.units),
        "actuator rate limits (inf: none)",
        tuple(f"{label}_rate" for label in inputs.labels),
    )


@functools.cache
def parameter_layout(vehicle):
    """The fields of ``p`` for ``vehicle`` (built once per vehicle)."""
    return Layout(
        f"{vehicle.name} parameters",
        (
            Field("vrp", 3, "m", "E = [eps_x, eps_y, eps_z], the VRP in BODY (eq. 4)", ("eps_x", "eps_y", "eps_z")),
            Field("inner_gains", 6, "1/s", "diagonal of K, inner-loop velocity gains (eq. 13)", DOF_LABELS),
            Field("k_p", 3, "1/s", "diagonal of K_p (eq. 15b)", ("k_p_x", "k_p_y", "k_p_z")),
            Field("k_i", 3, "1/s^2", "diagonal of K_i (eq. 15b)", ("k_i_x", "k_i_y", "k_i_z")),
            Field("particle_speed", 1, "m/s", "u_p, speed of the path particle (eqs. 25, 29)"),
            Field("tracking_gain", 1, "1/s", "k_x of eq. (28); 0 gives path following (eq. 27)"),
            Field("integral_limit", 3, "m s", "anti-windup bound on |z_int| per axis", AXIS_LABELS),
            Field("acceptance_radius", 1, "m", "R of the sphere of acceptance (eq. 30)"),
            Field("step", 1, "s", "h, the sampling period and RK4 step"),
            rate_limits_field(vehicle),
            Field("divergence_limit", 1, "m", "a run stops as diverged when |eps| exceeds this"),
        ),
    )


@dataclasses.dataclass(frozen=True)
class GuidanceSettings:
    """The tunables of the guidance law, the inner loop and the simulation step.

    Units: SI and radians; rpm for the propeller.  The paper gives none of
    these values; the defaults are this package's choices (see README,
    "Choices where the paper is silent").  ``rate_limits`` has one entry per
    vehicle input, or is None for no limits.
    """

    vrp: tuple = (1.5, 0.0, 0.0)  # E (m, BODY): 1.5 m ahead of the origin, 0.7 m ahead of the Remus 100's bow
    inner_gains: tuple = (1.0, 1.0, 1.0, 1.0, 2.0, 2.0)  # K diagonal (1/s); only the actuated DOFs act
    k_p: tuple = (0.2, 0.3, 0.3)  # K_p diagonal (1/s)
    k_i: tuple = (0.0, 0.0, 0.0)  # K_i diagonal (1/s^2)
    particle_speed: float = 2.0  # u_p (m/s), the paper's 2.0 m/s
    tracking_gain: float = 0.0  # k_x (1/s); 0: path following (eq. 27)
    integral_limit: tuple = (math.inf, math.inf, math.inf)  # |z_int| bound (m s)
    step: float = 0.05  # h (s)
    rate_limits: tuple | None = None  # per vehicle input (unit/s); None: no limit (as in the paper)
    divergence_limit: float = 200.0  # |eps| beyond which a run is diverged (m)

    def __post_init__(self):
        vrp = validation.vector(self.vrp, "vrp", 3, ("eps_x", "eps_y", "eps_z"))
        if not vrp[0] >= MIN_VRP_X:
            raise ValueError(
                f"vrp[0] (eps_x) must be >= {MIN_VRP_X} m, got {vrp[0]}: the VRP lies ahead of the body origin "
                "(paper Sec. II; eps_x = 0 makes the Handy Matrix singular, and its 1/eps_x entries (eq. 16) make the "
                "commanded rates grow without bound as eps_x -> 0; a VRP behind turns the vehicle around)"
            )
        _nonnegative_vector(self.inner_gains, "inner_gains", 6, DOF_LABELS, "1/s")
        k_p = _nonnegative_vector(self.k_p, "k_p", 3, AXIS_LABELS, "1/s")
        if np.any(k_p <= 0):
            raise ValueError(f"k_p must be > 0 on every axis (1/s): K_p is positive definite (eq. 15b), got {self.k_p}")
        _nonnegative_vector(self.k_i, "k_i", 3, AXIS_LABELS, "1/s^2")
        validation.scalar(self.particle_speed, "particle_speed", low=0.0, low_open=True, unit="m/s")
        validation.scalar(self.tracking_gain, "tracking_gain", low=0.0, unit="1/s")
        _positive_or_infinite(self.integral_limit, "integral_limit", 3, "m s")
        validation.scalar(self.step, "step", low=0.0, high=1.0, low_open=True, unit="s")
        if self.rate_limits is not None:
            _positive_or_infinite(self.rate_limits, "rate_limits", None, "unit/s")
        validation.scalar(self.divergence_limit, "divergence_limit", low=0.0, low_open=True, unit="m")
        for name in ("vrp", "inner_gains", "k_p", "k_i", "integral_limit"):
            object.__setattr__(self, name, tuple(float(v) for v in getattr(self, name)))
        if self.rate_limits is not None:
            object.__setattr__(self, "rate_limits", tuple(float(v) for v in self.rate_limits))
        for name in ("particle_speed", "tracking_gain", "step", "divergence_limit"):
            object.__setattr__(self, name, float(getattr(self, name)))

    def replace(self, **changes):
        """A copy with some fields changed (checked again)."""
        return dataclasses.replace(self, **changes)

    def check_for(self, vehicle):
        """Raise unless these settings suit ``vehicle``: K > 0 on its actuated DOFs, one rate limit per input."""
        for k in vehicle.applied_dofs:
            if self.inner_gains[k] <= 0:
                raise ValueError(
                    f"inner_gains[{k}] ({DOF_LABELS[k]}) must be > 0 (1/s): K must be positive definite on the "
                    f"actuated DOFs of the {vehicle.title}"
                )
        if self.rate_limits is not None and len(self.rate_limits) != vehicle.input_size:
            raise ValueError(
                f"rate_limits must have {vehicle.input_size} entries for the {vehicle.title} "
                f"({', '.join(vehicle.input_layout.labels)}), got {len(self.rate_limits)}"
            )

    def pack(self, vehicle, acceptance_radius):
        """The parameter vector ``p`` (float64) of these settings for ``vehicle`` and an acceptance radius (m)."""
        self.check_for(vehicle)
        layout = parameter_layout(vehicle)
        rate_limits = self.rate_limits if self.rate_limits is not None else (math.inf,) * vehicle.input_size
        return layout.pack(
            {
                "vrp": self.vrp,
                "inner_gains": self.inner_gains,
                "k_p": self.k_p,
                "k_i": self.k_i,
                "particle_speed": self.particle_speed,
                "tracking_gain": self.tracking_gain,
                "integral_limit": self.integral_limit,
                "acceptance_radius": validation.scalar(
                    acceptance_radius, "acceptance_radius", low=0.0, low_open=True, unit="m"
                ),
                "step": self.step,
                "rate_limits": rate_limits,
                "divergence_limit": self.divergence_limit,
            }
        )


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
    wrong_shape = array.ndim != 1 or array.size == 0 or (size is not None and array.shape != (size,))
    if wrong_shape or np.any(np.isnan(array)) or np.any(array <= 0):
        count = f"{size} numbers" if size is not None else "numbers"
        raise ValueError(f"{name} must be {count} > 0 ({unit}; inf for none), got {value!r}")
    return array
