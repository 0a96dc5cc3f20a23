"""The result record of a simulation: a frozen :class:`Trajectory` of read-only arrays.

Every row ``k`` holds the quantities at the start of period ``k`` (time
``k h``), computed from the *true* state, except ``measured_errors`` (what the
autopilot saw).  Frames and units: vehicle state ``[u v w p q r]`` BODY
(m/s, rad/s) and ``[x y z phi theta psi]`` NED (m, rad); positions NED (m);
track errors in the path frame (m); actuators ``[delta_r, delta_s, n]``
(rad, rad, rpm).
"""

import dataclasses

import numpy as np

STATUS_TEXT = {0: "time_limit", 1: "complete", 2: "diverged", 3: "non_finite"}


@dataclasses.dataclass(frozen=True)
class Trajectory:
    """One closed-loop run (see the module docstring for frames and units).

    ``status`` is ``"complete"`` (the VRP reached the last waypoint's sphere),
    ``"time_limit"``, ``"diverged"`` or ``"non_finite"``; ``status_detail``
    names the step and, for the last two, the quantity.
    """

    scenario: str
    seed: int
    step: float  # s between rows: the period h (or a multiple of it once decimated)
    time: np.ndarray  # (N,) s
    state: np.ndarray  # (N, 12) vehicle state
    final_state: np.ndarray  # (12,) after the last period
    varpi: np.ndarray  # (N,) path parameter (m on the active segment)
    integral: np.ndarray  # (N, 3) z_int (m s)
    segment: np.ndarray  # (N,) active segment (int)
    vrp: np.ndarray  # (N, 3) true VRP position
    particle: np.ndarray  # (N, 3) particle position
    errors: np.ndarray  # (N, 3) true [x_e, y_e, z_e]
    measured_errors: np.ndarray  # (N, 3) errors from the noisy measurement
    lyapunov: np.ndarray  # (N, 4) V, V_dot formula (eq. 26/28), along nu = nu_c, along the actual motion
    velocity_command: np.ndarray  # (N, 6) nu_c
    force_command: np.ndarray  # (N, 3) [X, M, N] of eq. (13)
    commanded: np.ndarray  # (N, 3) autopilot output, within the actuator limits
    applied: np.ndarray  # (N, 3) after the optional rate limiter
    saturated: np.ndarray  # (N, 3) bool: the allocation's demand exceeded the limit
    path_angles: np.ndarray  # (N, 2) [chi_p, nu_p] of the active segment (rad)
    speed: np.ndarray  # (N,) |nu1| (m/s)
    current: np.ndarray  # (N, 3) [V_c, beta_c, w_c]
    status: str
    status_detail: str
    wall_s: float

    def __post_init__(self):
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if isinstance(value, np.ndarray):
                value.flags.writeable = False

    @property
    def steps(self):
        """Number of periods simulated."""
        return int(self.time.size)

    def arrays(self):
        """``{name: array}`` of every array field (for saving)."""
        return {
            f.name: getattr(self, f.name)
            for f in dataclasses.fields(self)
            if isinstance(getattr(self, f.name), np.ndarray)
        }

    def save(self, path):
        """Write the trajectory to ``path`` as a compressed ``.npz`` (arrays plus the scalar fields)."""
        scalars = {
            "scenario": np.array(self.scenario),
            "seed": np.array(self.seed),
            "step": np.array(self.step),
            "status": np.array(self.status),
            "status_detail": np.array(self.status_detail),
            "wall_s": np.array(self.wall_s),
        }
        np.savez_compressed(path, **self.arrays(), **scalars)

    @classmethod
    def load(cls, path):
        """Read a trajectory written by :meth:`save`."""
        with np.load(path, allow_pickle=False) as data:
            values = {name: data[name] for name in data.files}
        for name in ("scenario", "status", "status_detail"):
            values[name] = str(values[name])
        values["seed"] = int(values["seed"])
        values["step"] = float(values["step"])
        values["wall_s"] = float(values["wall_s"])
        return cls(**values)

    def decimated(self, every):
        """A copy keeping every ``every``-th row; its ``step`` is the new row spacing ``every * step``.

        The final state and the status are unchanged.
        """
        changes = {"step": self.step * every}
        for name, value in self.arrays().items():
            changes[name] = value if name == "final_state" else value[::every].copy()
        return dataclasses.replace(self, **changes)
