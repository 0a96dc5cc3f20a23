"""The result record of a simulation: a frozen :class:`Trajectory` of read-only arrays.

Every row ``k`` holds the quantities at the start of period ``k`` (time
``k h``), computed from the *true* state, except ``measured_errors`` (what the
autopilot saw).  Frames and units: the vehicle state as its layout names it
(``state_labels``: ``[u v w p q r]`` BODY in m/s, rad/s, ``[x y z phi theta
psi]`` NED in m, rad, then any actuator states); positions NED (m); track
errors in the path frame (m); actuators as ``input_labels`` (rad, rpm).

A long run may keep only every ``keep_every``-th row (``time`` says which);
its metrics over every period are then carried in ``every_period_metrics``
(JSON, see :func:`vrpguide.simulation.metrics.metrics`).  ``backend``,
``library``, ``fused`` and ``build_flags`` name the build that computed it.

The arrays of a simulated record are views of the memory the compiled loop
wrote (no copy): keeping any one of them keeps that whole memory alive (about
0.7 kB per period).  To keep a column beyond the record, copy it
(``np.array(traj.errors)``) or keep :meth:`Trajectory.decimated` rows.

``law`` names the guidance law.  The fields only the VRP law has
(``integral``, ``lyapunov``, ``velocity_command``, ``force_command``) have no
columns for the LOS laws, whose own state and log are in ``controller`` and
``autopilot_log`` (every law has those, named by ``controller_labels`` and
``autopilot_labels``).
"""

import dataclasses
import pathlib

import numpy as np

# A run's status: its mission is complete; it reached its time limit before that (incomplete); or a fault
# of vrpguide.status stopped it.
STATUS_TEXTS = ("complete", "incomplete", "diverged", "invalid_input", "model_domain", "non_finite")
# The fields later versions added, with their value for the records of earlier ones (files that lack them).
ADDED_LATER = {
    "keep_every": 1,
    "every_period_metrics": "",
    "backend": "",
    "library": "",
    "fused": False,
    "build_flags": "",
}


@dataclasses.dataclass(frozen=True)
class Trajectory:
    """One closed-loop run (see the module docstring for frames and units).

    ``status`` is one of :data:`STATUS_TEXTS`: ``"complete"`` (the mission's
    last waypoint was reached; with ``finish = "continue"`` the run then went
    on to its time limit), ``"incomplete"`` (the time limit came first), or a
    fault of :mod:`vrpguide.status` (``"diverged"``, ``"invalid_input"``,
    ``"model_domain"``, ``"non_finite"``); ``status_detail`` names the step
    and, where there is one, the quantity.  ``missed_spheres`` counts the legs
    that ended at their passing plane rather than in the sphere of acceptance.
    """

    scenario: str
    vehicle: str  # the vehicle's name
    state_labels: tuple  # names of the columns of ``state``
    input_labels: tuple  # names of the columns of ``commanded`` and ``applied``
    seed: int
    step: float  # s between rows: the period h (or a multiple of it once decimated)
    time: np.ndarray  # (N,) s
    state: np.ndarray  # (N, n) vehicle state
    final_state: np.ndarray  # (n,) after the last period
    varpi: np.ndarray  # (N,) path parameter (m on the active segment; LOS laws: of the VRP's projection)
    integral: np.ndarray  # (N, 3) z_int (m s); (N, 0) for the LOS laws
    segment: np.ndarray  # (N,) active leg (int): leg k runs from waypoint k to k + 1
    reached: np.ndarray  # (N,) int8: the active leg's end reached in this period: 0 no, 1 sphere, 2 passing plane
    vrp: np.ndarray  # (N, 3) true VRP position
    particle: np.ndarray  # (N, 3) particle position
    errors: np.ndarray  # (N, 3) true [x_e, y_e, z_e] of the VRP (path frame; LOS laws: x_e = 0)
    body_errors: np.ndarray  # (N, 3) true body origin relative to the leg: [arclength, cross-track, vertical-track]
    measured_errors: np.ndarray  # (N, 3) errors from the noisy measurement (of the VRP; LOS laws: the body origin)
    lyapunov: np.ndarray  # (N, 4) V, V_dot formula (eq. 26/28), along nu = nu_c, along the actual motion (VRP law)
    velocity_command: np.ndarray  # (N, 6) nu_c (VRP law)
    force_command: np.ndarray  # (N, 3) tau of the actuated DOFs, e.g. [X, M, N] (eq. 13; VRP law)
    commanded: np.ndarray  # (N, m) autopilot output, within the actuator limits
    applied: np.ndarray  # (N, m) after the optional rate limiter
    saturated: np.ndarray  # (N, m) bool: the allocation's demand exceeded the limit
    path_angles: np.ndarray  # (N, 2) [chi_p, nu_p] of the active segment (rad)
    speed: np.ndarray  # (N,) |nu1| (m/s)
    current: np.ndarray  # (N, 3) [V_c, beta_c, w_c]
    status: str
    status_detail: str
    mission_complete: bool
    missed_spheres: int
    wall_s: float
    law: str  # the guidance law: "vrp", "alos3d" or "ilos"
    controller: np.ndarray  # (N, k) the autopilot's state, columns named by controller_labels
    controller_labels: tuple
    autopilot_log: np.ndarray  # (N, m) the autopilot's log, columns named by autopilot_labels
    autopilot_labels: tuple
    metrics_start: float  # s: the scenario's start of the window metrics
    keep_every: int  # rows kept: every keep_every-th period (1: every period); the final state is always kept
    every_period_metrics: str  # JSON of the metrics over every period, when rows were left out (keep_every > 1)
    backend: str  # what ran the loop: "compiled" or "vm" ("" in records of older versions)
    library: str  # the compiled library's file (or the virtual machine's name)
    fused: bool  # the opt-in fused-multiply-add build: not bit-identical with the default build
    build_flags: str  # the compiler flags of the library

    def __post_init__(self):
        self._freeze()

    def _freeze(self):
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if isinstance(value, np.ndarray):
                value.flags.writeable = False

    def __setstate__(self, state):
        """Unpickled (a sweep's result from another process) or deep-copied: read-only arrays again."""
        self.__dict__.update(state)
        self._freeze()

    def column(self, label):
        """The column of ``state`` named ``label`` (e.g. ``"theta"``)."""
        return self.state[:, self.state_labels.index(label)]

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

    def save(self, path, scenario=None):
        """Write the trajectory to ``path`` as self-describing netCDF-4 (``.nc``; see :mod:`.trajectory_file`).

        ``scenario`` (optional): the :class:`~vrpguide.simulation.scenario.Scenario`
        that ran, stored as its TOML text with its SHA-256.  ``.npz`` is no
        longer written (:meth:`load` still reads the files of older versions).
        """
        from vrpguide.simulation import trajectory_file

        if pathlib.Path(path).suffix == ".npz":
            raise ValueError(f"{path}: trajectories are written as netCDF (.nc); .npz files are only read (old runs)")
        return trajectory_file.write(self, path, scenario)

    @classmethod
    def load(cls, path):
        """Read a trajectory written by :meth:`save` (``.nc``) or by vrpguide 0.2 and older (``.npz``)."""
        if pathlib.Path(path).suffix != ".npz":
            from vrpguide.simulation import trajectory_file

            return trajectory_file.read(path)
        with np.load(path, allow_pickle=False) as data:
            values = {name: data[name] for name in data.files}
        for name in ("reached", "body_errors", "controller", "autopilot_log"):
            if name not in values:
                raise ValueError(f"{path}: written before vrpguide recorded {name}; run the scenario again")
        # What older files did not store follows from what they did.
        values.setdefault("missed_spheres", np.count_nonzero(values["reached"] == 2))
        values.setdefault("mission_complete", values["status"] == "complete")
        values.setdefault("law", "vrp")  # the only law before the LOS baselines
        values.setdefault("metrics_start", 0.0)
        for name, value in ADDED_LATER.items():
            values.setdefault(name, value)
        for name, labels in (("controller", "controller_labels"), ("autopilot_log", "autopilot_labels")):
            values.setdefault(labels, [str(k) for k in range(values[name].shape[1])])
        for name in ("scenario", "vehicle", "status", "status_detail", "law"):
            values[name] = str(values[name])
        for name in ("state_labels", "input_labels", "controller_labels", "autopilot_labels"):
            values[name] = tuple(str(v) for v in values[name])
        for name, kind in (("seed", int), ("missed_spheres", int), ("mission_complete", bool), ("step", float),
                           ("wall_s", float), ("metrics_start", float), ("keep_every", int), ("fused", bool),
                           ("every_period_metrics", str), ("backend", str), ("library", str),
                           ("build_flags", str)):  # fmt: skip
            values[name] = kind(values[name])
        return cls(**values)

    def decimated(self, every, every_period_metrics=None):
        """A copy keeping every ``every``-th row; its ``step`` is the new row spacing ``every * step``.

        The final state and the status are unchanged.  The copy carries the
        metrics over every period (those of this record, computed now unless
        given as ``every_period_metrics``, the JSON text of
        :func:`vrpguide.simulation.metrics.every_period`), so its metrics are
        this record's.
        """
        if every_period_metrics is None:
            every_period_metrics = self.every_period_metrics
        if not every_period_metrics and every > 1:
            from vrpguide.simulation import metrics

            every_period_metrics = metrics.every_period(metrics.metrics(self))
        changes = {
            "step": self.step * every,
            "keep_every": self.keep_every * every,
            "every_period_metrics": every_period_metrics,
        }
        for name, value in self.arrays().items():
            changes[name] = value if name == "final_state" else value[::every].copy()
        return dataclasses.replace(self, **changes)
