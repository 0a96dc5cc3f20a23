"""Open-loop manoeuvring tests of a vehicle model: turning circle, zig-zag and step responses.

The tests and their measures follow the standards for surface ships, applied
to an AUV moving in the horizontal plane: IMO Resolution MSC.137(76),
"Standards for Ship Manoeuvrability" (2002) with its explanatory notes
MSC/Circ.1053, and ITTC Recommended Procedure 7.5-04-02-01, "Full Scale
Manoeuvring Trials".  MSS ``LIBRARY/maneuvering/turncircle.m`` and
``zigzag.m`` (Fossen) are the behavioural reference; here the integrator is RK4
instead of Euler and every crossing is interpolated between steps instead of
being taken at a step.

The vehicle is described by a :class:`ManoeuvreVehicle`: a CasADi Function
``xdot(x, ui, current) -> (xdot, U)`` whose state starts with
``[u v w p q r x y z phi theta psi]`` (BODY velocities in m/s and rad/s, NED
position in m, ZYX Euler angles in rad; extra states such as actuator states
may follow) and the indices of the rudder, stern plane and propeller in ``ui``.
Every test runs in calm water (``current = 0``).  :func:`for_vehicle` makes one
from a :class:`vrpguide.vehicles.Vehicle` (``vrpguide manoeuvre`` on the command
line), with the cruise propeller speed given, found for a cruise speed by
steady straight runs (:func:`cruise_rpm`), or ``CRUISE_PROPELLER_FRACTION`` of
the propeller's limit.

Common conventions of the tests

* **Approach.**  Unless a ``speed`` is given, the test starts from the steady
  straight run at the propeller setting with the rudder at zero and the stern
  plane at ``stern_plane_deg`` (found by running the model straight ahead until
  every rate except the position rates is below ``APPROACH_TOLERANCE``).  Its
  horizontal position, depth and heading are then reset to those of
  ``vehicle.initial_state`` (the dynamics in calm water do not depend on them).
  With a ``speed``, the test starts from ``vehicle.initial_state(speed)``.
* **Execute.**  Time ``t = 0`` is the rudder (or stern-plane) execute.  The
  command is a step (the vehicle's own actuator states, if it has any, set the
  rate at which the fin follows).
* **Depth is free.**  The tests are open loop: no depth or pitch controller
  acts, and the vehicle may rise or sink during a turn.  ``stern_plane_deg``
  holds the stern plane at a fixed trim angle throughout.
* **Heading change** ``Delta psi(t) = s (psi(t) - psi(0))`` with ``s = +-1`` the
  direction in which the first rudder deflection turns the vehicle, so every
  measure is positive for a turn to either side.
* **Integration.**  Classical RK4 with the fixed step ``h`` (0.05 s by default),
  built once per test as a CasADi Function and run ``CHUNK_STEPS`` steps per call
  through ``Function.mapaccum``: no Python call per step.

Measures (keys carry their unit)

Turning circle, in the execute frame (origin at the body origin at execute,
``advance`` along the approach heading ``psi(0)``, ``transfer`` across it,
positive toward the turn):

* ``advance_m``: advance at 90 deg heading change (IMO/ITTC);
* ``transfer_m``: transfer at 90 deg heading change (ITTC);
* ``tactical_diameter_m``: transfer at 180 deg heading change (IMO/ITTC);
* ``time_to_90_deg_s``, ``time_to_180_deg_s``: time from execute;
  each crossing time is interpolated linearly in the heading change between the
  two steps that bracket it, and the position linearly at that time;
* the steady turn is the last full turn of the run (the final 360 deg of
  heading change, after at least 180 deg): ``steady_turning_radius_m`` and
  ``steady_turning_diameter_m`` are those of the least-squares circle fitted to
  the horizontal track over it (algebraic fit), ``steady_circle_fit_rms_m`` its
  radial RMS residual, and ``steady_radius_from_yaw_rate_m = U / |r|`` from the
  time means of the speed ``U`` and the BODY yaw rate ``r`` over the same turn;
* ``steady_speed_m_s`` (mean ``U``), ``approach_speed_m_s`` (``U`` at execute),
  ``speed_loss_percent = 100 (1 - U_steady / U_approach)``;
* ``steady_yaw_rate_deg_s`` (mean BODY ``r``, signed), ``steady_turn_rate_deg_s``
  (360 deg divided by the time of the last turn, the heading rate, signed);
* ``steady_drift_angle_deg``: mean of ``beta = atan2(v, u)``, the angle from the
  vehicle's x axis to its velocity over ground (signed, positive to starboard);
* ``steady_roll_deg``, ``steady_pitch_deg`` (means), ``depth_change_per_turn_m``
  (depth gained over the last turn) and ``final_depth_change_m``.

Zig-zag ``delta/psi`` (Kempf; IMO/ITTC): rudder to ``delta`` at execute; each
time the heading change reaches ``+psi`` (resp. ``-psi``) the rudder is reversed
to ``-delta`` (resp. ``+delta``):

* ``initial_turning_time_s``: time from execute until the heading change first
  reaches ``psi``; ``time_to_first_rudder_reversal_s``: time of the first rudder
  reversal (the "second execute").  The reversal is commanded inside the
  integrator step at the crossing, interpolated linearly in the heading change
  between the step's start and its end without reversal (the step is then split
  there), so the two are the same number; both keys are kept because the
  standards name both (they differ when a rudder is reversed with a delay);
* ``first_overshoot_deg``: largest heading change after the first reversal,
  minus ``psi``; ``first_overshoot_time_s``: when it occurs (from execute);
  ``first_time_to_check_yaw_s``: from the first reversal to it;
* ``second_overshoot_deg``, ``second_overshoot_time_s``,
  ``second_time_to_check_yaw_s``: the same after the second reversal, on the
  other side;
* ``period_s``: one full cycle, from the first to the third rudder reversal.
  Peaks are refined by a parabola through the largest sample and its neighbours.

Step response: from the approach, a step of ``amplitude_deg`` on the rudder or
the stern plane at ``t = 0``.  For a response ``y(t)``, its steady value is the
mean over the final ``STEADY_WINDOW_FRACTION`` of the run, and with
``y_n = (y - y(0)) / (y_steady - y(0))``: the time constant is the time at which
``y_n`` first reaches ``1 - 1/e`` (63.2 %), the rise time the time from 10 % to
90 %, the overshoot ``100 (max y_n - 1)`` percent, and the variation over the
final window ``100 (max - min) / |y_steady - y(0)|`` percent says how steady the
end is.  Rudder step: BODY yaw rate ``r``; stern-plane step: pitch ``theta``
and depth rate ``z_dot`` (NED).
"""

import collections.abc
import dataclasses
import math
import time as clock
import types
from collections.abc import Callable, Mapping, Sequence

import casadi as ca
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.markers import MarkerStyle
from matplotlib.path import Path
from matplotlib.transforms import Affine2D

from vrpguide import validation
from vrpguide.loop import closed_loop

DEFAULT_STEP = 0.05  # RK4 step h (s)
MAX_STEP = 1.0  # largest RK4 step accepted (s)
MAX_STEPS = 5_000_000  # longest run in RK4 steps, as a simulation's (vrpguide.simulation.scenario.MAX_STEPS)
CHUNK_STEPS = 400  # steps per call of the accumulated integrator (20 s at h = 0.05 s)
APPROACH_START_SPEED = 1.0  # forward speed the straight approach run starts from (m/s)
APPROACH_TOLERANCE = 1e-7  # largest |rate| (except the position rates) of a steady straight run (SI units)
APPROACH_MAX_DURATION = 1800.0  # longest straight approach run (s)
TURN_HEADING_CHANGE = 4 * math.pi  # a turning circle without a duration runs two full turns (rad)
STEADY_TURN = 2 * math.pi  # heading change of the steady-turn window (rad)
TURN_MAX_DURATION = 3600.0  # longest turning circle without a duration (s)
ZIGZAG_REVERSALS = 4  # a zig-zag runs until this rudder reversal (-)
ZIGZAG_MAX_DURATION = 1200.0  # longest zig-zag (s)
STEADY_WINDOW_FRACTION = 0.1  # final fraction of a step response over which its steady value is averaged (-)
STEP_INPUTS = ("rudder", "stern_plane")
TIME_CONSTANT_LEVEL = 1.0 - math.exp(-1.0)  # 63.2 % of the steady change (-)
CRUISE_PROPELLER_FRACTION = 0.8  # default cruise propeller speed of a vrpguide vehicle, of its limit (-)
CRUISE_SPEED_TOLERANCE = 1e-4  # relative speed error of the cruise rpm found for a speed (-)
CRUISE_SPEED_ITERATIONS = 12  # steady straight runs at most to find it (-)

U_INDEX, V_INDEX, W_INDEX, R_INDEX = 0, 1, 2, 5
X_INDEX, Y_INDEX, Z_INDEX = 6, 7, 8
PHI_INDEX, THETA_INDEX, PSI_INDEX = 9, 10, 11
POSE_STATE_SIZE = 12  # [u v w p q r x y z phi theta psi] (-)


@dataclasses.dataclass(frozen=True, eq=False)
class ManoeuvreVehicle:
    """What a manoeuvring test needs to know about a vehicle model.

    Attributes
    ----------
    name : str
        Shown in figures and records.
    xdot : casadi.Function
        ``xdot(x, ui, current) -> (xdot, U)``: state derivative and speed over
        ground (m/s).  ``x`` starts with ``[u v w p q r x y z phi theta psi]``
        (BODY m/s and rad/s, NED m, ZYX Euler rad).
    state_size : int
        Length of ``x`` (12 or more; extra states follow the first 12).
    rudder_index, stern_plane_index, propeller_index : int
        Entries of ``ui`` (rad, rad, rpm).
    rudder_limit : float
        Largest rudder angle (rad), in (0, pi/2].
    cruise_input : sequence of float
        ``ui`` of the straight cruise (the propeller entry sets the default rpm;
        the entries of other actuators, e.g. bow planes, are held at these values).
    initial_state : callable
        ``initial_state(speed) -> x``: a state moving straight ahead at the
        forward speed ``speed`` (m/s), with its initial NED position and heading.
    stern_plane_limit : float, optional
        Largest stern-plane angle (rad); the rudder limit when omitted.
    propeller_limit : float, optional
        Largest propeller speed (rpm); none when omitted.
    """

    name: str
    xdot: ca.Function
    state_size: int
    rudder_index: int
    stern_plane_index: int
    propeller_index: int
    rudder_limit: float
    cruise_input: Sequence[float]
    initial_state: Callable[[float], Sequence[float]]
    stern_plane_limit: float | None = None
    propeller_limit: float = math.inf

    def __post_init__(self):
        if not isinstance(self.xdot, ca.Function) or self.xdot.n_in() != 3 or self.xdot.n_out() != 2:
            raise ValueError("xdot must be a casadi.Function xdot(x, ui, current) -> (xdot, U)")
        if not isinstance(self.state_size, int) or self.state_size < POSE_STATE_SIZE:
            raise ValueError(f"state_size must be an integer >= {POSE_STATE_SIZE}, got {self.state_size!r}")
        if self.xdot.size_in(0) != (self.state_size, 1) or self.xdot.size_out(0) != (self.state_size, 1):
            raise ValueError(f"xdot must take and return a state of {self.state_size} entries (state_size)")
        if self.xdot.size_out(1) != (1, 1):
            raise ValueError("xdot's second output U must be a scalar (m/s)")
        inputs = self.xdot.size1_in(1)
        indices = (self.rudder_index, self.stern_plane_index, self.propeller_index)
        for label, index in zip(("rudder_index", "stern_plane_index", "propeller_index"), indices):
            if not isinstance(index, int) or not 0 <= index < inputs:
                raise ValueError(f"{label} must be an integer in [0, {inputs - 1}], got {index!r}")
        if len(set(indices)) != 3:
            raise ValueError(f"rudder_index, stern_plane_index and propeller_index must differ, got {indices}")
        validation.scalar(self.rudder_limit, "rudder_limit", 0.0, math.pi / 2, low_open=True, unit="rad")
        if self.stern_plane_limit is not None:
            validation.scalar(self.stern_plane_limit, "stern_plane_limit", 0.0, math.pi / 2, low_open=True, unit="rad")
        if not self.propeller_limit > 0:
            raise ValueError(f"propeller_limit must be > 0 rpm (inf for none), got {self.propeller_limit!r}")
        cruise = validation.vector(self.cruise_input, "cruise_input", inputs)
        object.__setattr__(self, "cruise_input", tuple(float(value) for value in cruise))
        if not callable(self.initial_state):
            raise ValueError("initial_state must be callable: initial_state(speed) -> x")

    @property
    def input_size(self) -> int:
        """Length of ``ui``."""
        return self.xdot.size1_in(1)

    @property
    def plane_limit(self) -> float:
        """Largest stern-plane angle (rad)."""
        return self.rudder_limit if self.stern_plane_limit is None else self.stern_plane_limit

    def state_at(self, speed: float) -> np.ndarray:
        """``initial_state(speed)`` checked: a float array of ``state_size`` finite entries."""
        return validation.vector(self.initial_state(speed), f"initial_state({speed})", self.state_size)


@dataclasses.dataclass(frozen=True, eq=False)
class ManoeuvreResult(collections.abc.Mapping):
    """A finished manoeuvring test: its measures (read as a mapping) and its time series.

    ``result["advance_m"]`` reads a measure; ``dict(result)`` gives all of them,
    ready for JSON; :meth:`to_dict` adds the settings and the timing.

    Attributes
    ----------
    manoeuvre : str
        ``"turning_circle"``, ``"zigzag"`` or ``"step_response"``.
    vehicle : str
        The vehicle's name.
    settings : Mapping
        The test's arguments (units in the keys).
    measures : Mapping
        The measures (units in the keys; see the module docstring).
    time : numpy.ndarray
        ``(N + 1,)`` time from execute (s).
    state : numpy.ndarray
        ``(N + 1, state_size)`` states at ``time``.
    state_rate : numpy.ndarray
        ``(N + 1, state_size)`` state derivatives at ``time`` (from ``xdot``).
    speed : numpy.ndarray
        ``(N + 1,)`` speed over ground ``U`` (m/s).
    inputs : numpy.ndarray
        ``(N + 1, input_size)`` ``ui`` commanded at the start of each step.
    marks : Mapping
        Events for figures: crossing points, rudder reversal times, fitted circle.
    timing : Mapping
        ``build_s``, ``approach_s``, ``run_s`` (wall time, s), ``steps`` (kept), ``computed_steps``
        (integrated, in whole chunks, including a zig-zag's direction probe) and ``us_per_step`` (of the run).
    """

    manoeuvre: str
    vehicle: str
    settings: Mapping
    measures: Mapping
    time: np.ndarray
    state: np.ndarray
    state_rate: np.ndarray
    speed: np.ndarray
    inputs: np.ndarray
    marks: Mapping
    timing: Mapping

    def __getitem__(self, key):
        return self.measures[key]

    def __iter__(self):
        return iter(self.measures)

    def __len__(self):
        return len(self.measures)

    def to_dict(self) -> dict:
        """Manoeuvre, vehicle, settings, measures and timing as plain JSON-ready values."""
        return {
            "manoeuvre": self.manoeuvre,
            "vehicle": self.vehicle,
            "settings": dict(self.settings),
            "measures": dict(self.measures),
            "timing": dict(self.timing),
        }


# --- a vrpguide vehicle as a ManoeuvreVehicle ----------------------------------------
def cruise_rpm(vehicle: ManoeuvreVehicle, speed: float, step: float = DEFAULT_STEP) -> float:
    """The propeller speed (rpm) whose steady straight run (rudder and stern plane at zero) has the speed ``speed``.

    Fixed-point iteration ``n <- n U_target / U(n)`` on steady straight runs
    (:func:`steady_straight_run`): thrust and drag both grow about with the
    square of their speeds, so ``U`` is nearly proportional to ``n`` and the
    iteration converges in a few runs, to ``CRUISE_SPEED_TOLERANCE`` relative.

    Raises
    ------
    ValueError
        ``speed`` not positive, or not reached within the propeller's limit.
    """
    speed = validation.scalar(speed, "speed", 0.0, low_open=True, unit="m/s")
    runner = _Runner(vehicle, _check_step(step))
    ui = np.array(vehicle.cruise_input, dtype=float)
    ui[vehicle.rudder_index] = ui[vehicle.stern_plane_index] = 0.0
    rpm = ui[vehicle.propeller_index] if ui[vehicle.propeller_index] > 0 else 1000.0
    for _ in range(CRUISE_SPEED_ITERATIONS):
        ui[vehicle.propeller_index] = rpm
        reached = float(vehicle.xdot(_steady_straight_run(runner, ui), ui, runner.current)[1])
        if abs(reached - speed) <= CRUISE_SPEED_TOLERANCE * speed:
            return float(rpm)
        rpm = rpm * speed / reached
        if rpm > vehicle.propeller_limit:
            raise ValueError(
                f"speed {speed} m/s needs more than the propeller limit of {vehicle.propeller_limit} rpm "
                f"({reached:.3f} m/s at {ui[vehicle.propeller_index]:.0f} rpm)"
            )
    raise ValueError(f"no steady propeller speed found for speed {speed} m/s in {CRUISE_SPEED_ITERATIONS} runs")


def for_vehicle(vehicle, propeller_rpm: float | None = None, speed: float | None = None) -> ManoeuvreVehicle:
    """The :class:`ManoeuvreVehicle` of a :class:`vrpguide.vehicles.Vehicle` (Euler attitude).

    The rudder, stern plane and propeller are the vehicle's
    ``rudder_index``, ``stern_plane_index`` and ``propeller_index``; the fin
    limits come from its input layout; every other input (e.g. bow planes) is
    held at zero.  Actuator states, where the model has them, start at the
    cruise input.  The cruise propeller speed is ``propeller_rpm`` if given,
    else the rpm of the steady straight run at ``speed`` (m/s, :func:`cruise_rpm`),
    else ``CRUISE_PROPELLER_FRACTION`` of the propeller limit: 1220 rpm for the
    Remus 100 (about 1.6 m/s), 1200 rpm for the NPS AUV (about 1.5 m/s).
    """
    if propeller_rpm is not None and speed is not None:
        raise ValueError("give propeller_rpm or speed, not both")
    inputs = vehicle.input_layout
    labels = inputs.labels
    rudder, plane, propeller = vehicle.rudder_index, vehicle.stern_plane_index, vehicle.propeller_index
    propeller_limit = inputs.fields[propeller].high[0] if inputs.fields[propeller].high else math.inf
    cruise = np.zeros(inputs.size)
    if propeller_rpm is not None:
        cruise[propeller] = validation.scalar(
            propeller_rpm, "propeller_rpm", 0.0, propeller_limit, low_open=True, unit="rpm"
        )
    else:
        cruise[propeller] = CRUISE_PROPELLER_FRACTION * propeller_limit
    actuator_states = vehicle.actuator_states

    def initial_state(forward_speed):
        return vehicle.state([forward_speed, 0, 0, 0, 0, 0], np.zeros(6), cruise if actuator_states else None)

    def described(cruise_input):
        return ManoeuvreVehicle(
            name=vehicle.title,
            xdot=vehicle.xdot_function(),
            state_size=vehicle.state_layout.size,
            rudder_index=rudder,
            stern_plane_index=plane,
            propeller_index=propeller,
            rudder_limit=_limit(inputs, rudder, labels),
            cruise_input=tuple(cruise_input),
            initial_state=initial_state,
            stern_plane_limit=_limit(inputs, plane, labels),
            propeller_limit=propeller_limit,
        )

    if speed is None:
        return described(cruise)
    cruise[propeller] = cruise_rpm(described(cruise), speed)
    return described(cruise)


def _limit(inputs, index, labels):
    """The symmetric limit (rad) of the fin ``index`` of an input layout (each input is one field)."""
    field = inputs.fields[index]
    if field.size != 1 or field.high is None:
        raise ValueError(f"input {labels[index]} needs a limit in the vehicle's input layout")
    return float(min(field.high[0], -field.low[0] if field.low else field.high[0]))


# --- the integrator -----------------------------------------------------------
def rk4_step_function(vehicle: ManoeuvreVehicle) -> ca.Function:
    """``rk4(x, ui, h) -> x_next``: one classical RK4 step of ``xdot`` in calm water.

    Expanded to an SX Function when ``xdot`` allows it (one flat instruction list).
    """
    x = ca.MX.sym("x", vehicle.state_size)
    ui = ca.MX.sym("ui", vehicle.input_size)
    h = ca.MX.sym("h")
    current = ca.DM.zeros(vehicle.xdot.size1_in(2))

    x_next = closed_loop.rk4_step(lambda state: vehicle.xdot(state, ui, current)[0], x, h)
    step = ca.Function("rk4", [x, ui, h], [x_next], ["x", "ui", "h"], ["x_next"])
    return _expanded(step)


def _expanded(function):
    try:
        return function.expand()
    except RuntimeError:  # xdot holds an MX-only node: keep the MX Function
        return function


def _with_entry(vector, index, value):
    return ca.vertcat(*[value if k == index else vector[k] for k in range(vector.shape[0])])


def zigzag_step_function(vehicle: ManoeuvreVehicle, rk4: ca.Function) -> ca.Function:
    """``step(x_sigma, ui, p) -> (x_sigma_next, event)``: one RK4 step of the zig-zag.

    ``x_sigma = [x; sigma]`` carries the rudder sign ``sigma = +-1``; the rudder is
    ``sigma delta``.  ``p = [delta, psi_switch, psi_0, s, h]``: rudder amplitude
    (rad), heading change at which the rudder reverses (rad), heading at execute
    (rad), turn direction of ``+delta`` (+-1) and step (s).  When the heading
    change ``sigma s (psi - psi_0)`` reaches ``psi_switch`` inside the step, the
    step is split at the linearly interpolated crossing: RK4 to the crossing with
    the old rudder, then RK4 to the step's end with the reversed one (evaluated
    only in that step, through a ``Function.conditional``).  ``event`` is the
    fraction of the step at which the reversal happened, or -1.
    """
    n, m = vehicle.state_size, vehicle.input_size
    x, x_full, fraction, h = ca.MX.sym("x", n), ca.MX.sym("x_full", n), ca.MX.sym("fraction"), ca.MX.sym("h")
    old_input, new_input = ca.MX.sym("ui_old", m), ca.MX.sym("ui_new", m)
    arguments = [x, x_full, old_input, new_input, fraction, h]
    names = ["x", "x_full", "ui_old", "ui_new", "fraction", "h"]
    keep = ca.Function("full_step", arguments, [x_full], names, ["x_next"])
    split_state = rk4(rk4(x, old_input, fraction * h), new_input, (1 - fraction) * h)
    split = _expanded(ca.Function("split_step", arguments, [split_state], names, ["x_next"]))
    reversal = ca.Function.conditional("rudder_reversal", [keep], split)  # index 0: keep, 1: split

    x_sigma = ca.MX.sym("x_sigma", n + 1)
    ui = ca.MX.sym("ui", m)
    p = ca.MX.sym("p", 5)
    state, sigma = x_sigma[:n], x_sigma[n]
    delta, psi_switch, psi_0, direction, step = p[0], p[1], p[2], p[3], p[4]
    rudder = vehicle.rudder_index
    old = _with_entry(ui, rudder, sigma * delta)
    new = _with_entry(ui, rudder, -sigma * delta)
    full = rk4(state, old, step)
    change_start = sigma * direction * (state[PSI_INDEX] - psi_0)
    change_end = sigma * direction * (full[PSI_INDEX] - psi_0)
    crossed = ca.logic_and(change_start < psi_switch, change_end >= psi_switch)
    span = ca.if_else(crossed, change_end - change_start, 1.0)
    crossing = ca.fmin(ca.fmax((psi_switch - change_start) / span, 0.0), 1.0)
    x_next = reversal(crossed, state, full, old, new, crossing, step)
    outputs = [ca.vertcat(x_next, ca.if_else(crossed, -sigma, sigma)), ca.if_else(crossed, crossing, -1.0)]
    return ca.Function("zigzag_step", [x_sigma, ui, p], outputs, ["x_sigma", "ui", "p"], ["x_sigma_next", "event"])


class _Runner:
    """The integrators of one vehicle and step, built once; each call runs ``CHUNK_STEPS`` steps."""

    def __init__(self, vehicle, step, zigzag=False):
        start = clock.perf_counter()
        self.vehicle = vehicle
        self.step = step
        self.rk4 = rk4_step_function(vehicle)
        self.fixed_chunk = self.rk4.mapaccum("rk4_chunk", CHUNK_STEPS)
        if zigzag:
            self.zigzag_chunk = zigzag_step_function(vehicle, self.rk4).mapaccum("zigzag_chunk", CHUNK_STEPS)
        self.current = np.zeros(vehicle.xdot.size1_in(2))
        self.computed_steps = 0  # steps integrated so far (whole chunks, also those cut off at the end)
        self.build_s = clock.perf_counter() - start

    def run_fixed(self, x0, ui, max_steps, stop=None):
        """States ``(steps + 1, n)`` of a run at the constant input ``ui``.

        ``stop(states)`` (optional) returns the number of steps to keep once the
        run is long enough, else ``None``; the run ends after ``max_steps``.
        """
        blocks, x, total = [np.asarray(x0, dtype=float)[None, :]], np.asarray(x0, dtype=float), 0
        while total < max_steps:
            chunk = np.array(self.fixed_chunk(x, ui, self.step)).T
            blocks.append(chunk)
            total += CHUNK_STEPS
            self.computed_steps += CHUNK_STEPS
            x = chunk[-1]
            if stop is not None:
                keep = stop(np.vstack(blocks))
                if keep is not None:
                    return np.vstack(blocks)[: keep + 1]
        return np.vstack(blocks)[: max_steps + 1]

    def run_zigzag(self, x0, ui, p, reversals, max_steps):
        """States ``(steps + 1, n + 1)`` (last column ``sigma``) and events ``(steps,)`` of a zig-zag."""
        x = np.append(np.asarray(x0, dtype=float), 1.0)
        blocks, events, total = [x[None, :]], [], 0
        while total < max_steps:
            states, fractions = self.zigzag_chunk(x, ui, p)
            blocks.append(np.array(states).T)
            events.append(np.array(fractions).ravel())
            total += CHUNK_STEPS
            self.computed_steps += CHUNK_STEPS
            x = blocks[-1][-1]
            event_steps = np.flatnonzero(np.concatenate(events) >= 0)
            if event_steps.size >= reversals:
                keep = int(event_steps[reversals - 1]) + 1
                return np.vstack(blocks)[: keep + 1], np.concatenate(events)[:keep]
        return np.vstack(blocks)[: max_steps + 1], np.concatenate(events)[:max_steps]

    def rates(self, states, ui):
        """``xdot`` and ``U`` along ``states`` (rows) at the inputs ``ui`` (rows, or one vector)."""
        count = states.shape[0]
        ui = np.asarray(ui, dtype=float)
        ui = ui.T if ui.ndim == 2 else ui
        rates, speed = self.vehicle.xdot.map(count)(states.T, ui, self.current)
        return np.array(rates).T, np.array(speed).ravel()


# --- checks and the approach ------------------------------------------------------
def _check_step(step):
    return validation.scalar(step, "step", 0.0, MAX_STEP, low_open=True, unit="s")


def _check_duration(duration, name, step, high=math.inf):
    """``duration`` (s) in ``(0, min(high, MAX_STEPS step)]``: at most ``MAX_STEPS`` RK4 steps of ``step`` (s)."""
    longest = MAX_STEPS * step
    if longest <= high:
        return validation.scalar(duration, name, 0.0, longest, low_open=True, unit=f"s ({MAX_STEPS} steps of {step} s)")
    return validation.scalar(duration, name, 0.0, high, low_open=True, unit="s")


def _base_input(vehicle, propeller_rpm, stern_plane_deg):
    ui = np.array(vehicle.cruise_input, dtype=float)
    if propeller_rpm is not None:
        ui[vehicle.propeller_index] = validation.scalar(propeller_rpm, "propeller_rpm", 0.0, low_open=True, unit="rpm")
    elif ui[vehicle.propeller_index] <= 0:
        raise ValueError("the cruise propeller speed must be > 0 rpm: a manoeuvre needs headway")
    limit = math.degrees(vehicle.plane_limit)
    ui[vehicle.rudder_index] = 0.0
    ui[vehicle.stern_plane_index] = math.radians(
        validation.scalar(stern_plane_deg, "stern_plane_deg", -limit, limit, unit="deg")
    )
    return ui


def _check_rudder(vehicle, rudder_deg, name="rudder_deg"):
    limit = math.degrees(vehicle.rudder_limit)
    value = validation.scalar(rudder_deg, name, -limit, limit, unit="deg")
    if value == 0.0:
        raise ValueError(f"{name} must be nonzero, in [-{limit}, {limit}] deg")
    return value


def _approach(runner, vehicle, ui, speed):
    """The state at execute and the wall time (s) spent finding it."""
    start = clock.perf_counter()
    if speed is not None:
        speed = validation.scalar(speed, "speed", 0.0, low_open=True, unit="m/s")
        return vehicle.state_at(speed), 0.0
    x = _steady_straight_run(runner, ui)
    return x, clock.perf_counter() - start


def steady_straight_run(vehicle: ManoeuvreVehicle, ui: Sequence[float], step: float = DEFAULT_STEP) -> np.ndarray:
    """The steady straight run of ``vehicle`` at the constant input ``ui``, as a state.

    Runs the model from ``vehicle.initial_state(APPROACH_START_SPEED)`` until every
    rate except the NED position rates is below ``APPROACH_TOLERANCE``, then
    resets the horizontal position, the depth and the heading to those of the
    initial state (calm water: the dynamics do not depend on them).

    Raises
    ------
    ValueError
        The run is not steady after ``APPROACH_MAX_DURATION`` seconds.
    """
    ui = validation.vector(ui, "ui", vehicle.input_size)
    return _steady_straight_run(_Runner(vehicle, _check_step(step)), ui)


def _steady_straight_run(runner, ui):
    vehicle = runner.vehicle
    initial = vehicle.state_at(APPROACH_START_SPEED)
    rate_indices = [k for k in range(vehicle.state_size) if k not in (X_INDEX, Y_INDEX, Z_INDEX)]
    x, elapsed = initial, 0.0
    while elapsed < APPROACH_MAX_DURATION:
        x = runner.run_fixed(x, ui, CHUNK_STEPS)[-1]
        elapsed += CHUNK_STEPS * runner.step
        rate = np.array(vehicle.xdot(x, ui, runner.current)[0]).ravel()
        if np.max(np.abs(rate[rate_indices])) < APPROACH_TOLERANCE:
            x = x.copy()
            for index in (X_INDEX, Y_INDEX, Z_INDEX, PSI_INDEX):
                x[index] = initial[index]
            return x
    raise ValueError(
        f"the straight run at ui = {list(ui)} is not steady after {APPROACH_MAX_DURATION} s "
        f"(largest rate {np.max(np.abs(rate[rate_indices])):.3g}); give the approach speed explicitly"
    )


# --- small numerical helpers ------------------------------------------------------
def _crossing(time, signal, level):
    """First time ``signal`` reaches ``level`` from below: ``(t, k, w)``, interpolated between samples k-1, k.

    ``w`` is the weight of sample ``k`` (0 at ``k - 1``, 1 at ``k``); ``None`` if never reached.
    """
    above = np.flatnonzero(signal >= level)
    if above.size == 0:
        return None
    k = int(above[0])
    if k == 0:
        return float(time[0]), 0, 1.0
    w = (level - signal[k - 1]) / (signal[k] - signal[k - 1])
    return float(time[k - 1] + w * (time[k] - time[k - 1])), k, float(w)


def _at(values, k, w):
    """``values`` interpolated linearly between rows ``k - 1`` and ``k`` with weight ``w`` on ``k``."""
    return values[k] if k == 0 else (1 - w) * values[k - 1] + w * values[k]


def _fit_circle(east, north):
    """Least-squares circle ``(centre_east, centre_north, radius, rms)`` (algebraic fit, Kasa 1976)."""
    design = np.column_stack([2 * east, 2 * north, np.ones_like(east)])
    (a, b, c), *_ = np.linalg.lstsq(design, east**2 + north**2, rcond=None)
    radius = math.sqrt(c + a**2 + b**2)
    residual = np.hypot(east - a, north - b) - radius
    return float(a), float(b), radius, float(np.sqrt(np.mean(residual**2)))


def _peak(time, signal, first, last):
    """Largest value of ``signal[first:last + 1]`` and its time, refined by a parabola through 3 samples."""
    k = first + int(np.argmax(signal[first : last + 1]))
    if 0 < k < signal.size - 1:
        before, centre, after = signal[k - 1], signal[k], signal[k + 1]
        curvature = before - 2 * centre + after
        if curvature < 0:
            offset = 0.5 * (before - after) / curvature
            step = time[k + 1] - time[k]
            return float(centre - 0.25 * (before - after) * offset), float(time[k] + offset * step)
    return float(signal[k]), float(time[k])


def _frozen(array):
    array = np.ascontiguousarray(array, dtype=float)
    array.setflags(write=False)
    return array


def _record(manoeuvre, vehicle, settings, measures, time, states, rates, speed, inputs, marks, timing):
    return ManoeuvreResult(
        manoeuvre=manoeuvre,
        vehicle=vehicle.name,
        settings=types.MappingProxyType(dict(settings)),
        measures=types.MappingProxyType({k: (float(v) if v is not None else None) for k, v in measures.items()}),
        time=_frozen(time),
        state=_frozen(states),
        state_rate=_frozen(rates),
        speed=_frozen(speed),
        inputs=_frozen(inputs),
        marks=types.MappingProxyType(dict(marks)),
        timing=types.MappingProxyType(dict(timing)),
    )


def _timing(runner, approach_s, run_s, steps, computed_steps):
    """Wall times (s) of building the integrators, the approach and the run; steps kept and integrated."""
    return {
        "build_s": runner.build_s,
        "approach_s": approach_s,
        "run_s": run_s,
        "steps": steps,
        "computed_steps": computed_steps,
        "us_per_step": run_s / max(computed_steps, 1) * 1e6,
    }


def execute_frame(state: np.ndarray, direction: float) -> tuple[np.ndarray, np.ndarray]:
    """``(advance, transfer)`` of every row of ``state`` in the execute frame (m).

    Origin at the first row's NED position; ``advance`` along its heading
    ``psi_0``, ``transfer`` across it, positive toward the turn ``direction``
    (+1 starboard, -1 port).
    """
    north = state[:, X_INDEX] - state[0, X_INDEX]
    east = state[:, Y_INDEX] - state[0, Y_INDEX]
    psi_0 = state[0, PSI_INDEX]
    advance = north * math.cos(psi_0) + east * math.sin(psi_0)
    transfer = direction * (-north * math.sin(psi_0) + east * math.cos(psi_0))
    return advance, transfer


# --- turning circle ---------------------------------------------------------------
def turning_circle(
    vehicle: ManoeuvreVehicle,
    rudder_deg: float | None = None,
    speed: float | None = None,
    duration: float | None = None,
    propeller_rpm: float | None = None,
    stern_plane_deg: float = 0.0,
    step: float = DEFAULT_STEP,
) -> ManoeuvreResult:
    """Turning circle: the rudder held at ``rudder_deg`` from execute (IMO MSC.137(76); ITTC 7.5-04-02-01).

    Parameters
    ----------
    vehicle : ManoeuvreVehicle
    rudder_deg : float, optional
        Rudder angle (deg), nonzero within the vehicle's limit; the limit when omitted.
    speed : float, optional
        Forward speed at execute (m/s); the steady straight run at the propeller
        setting when omitted (see the module docstring).
    duration : float, optional
        Length of the run after execute (s); it must give at least 540 deg of
        heading change (180 deg plus a full steady turn).  Without it the run
        lasts until 720 deg (at most ``TURN_MAX_DURATION``).
    propeller_rpm : float, optional
        Propeller speed (rpm, > 0); the cruise input's when omitted.
    stern_plane_deg : float
        Stern plane held at this trim angle (deg); depth is otherwise free.
    step : float
        RK4 step (s).

    Returns
    -------
    ManoeuvreResult
        Measures as listed in the module docstring, in the execute frame.

    Raises
    ------
    ValueError
        An argument out of range, or too little heading change in the run.
    """
    h = _check_step(step)
    rudder = _check_rudder(vehicle, math.degrees(vehicle.rudder_limit) if rudder_deg is None else rudder_deg)
    ui = _base_input(vehicle, propeller_rpm, stern_plane_deg)
    if duration is not None:
        duration = _check_duration(duration, "duration", h, TURN_MAX_DURATION)
    runner = _Runner(vehicle, h)
    x0, approach_s = _approach(runner, vehicle, ui, speed)
    turn_input = ui.copy()
    turn_input[vehicle.rudder_index] = math.radians(rudder)
    psi_0 = x0[PSI_INDEX]

    def enough(states):
        reached = np.flatnonzero(np.abs(states[:, PSI_INDEX] - psi_0) >= TURN_HEADING_CHANGE)
        return int(reached[0]) if reached.size else None

    start, computed = clock.perf_counter(), runner.computed_steps
    if duration is None:
        states = runner.run_fixed(x0, turn_input, round(TURN_MAX_DURATION / h), enough)
    else:
        states = runner.run_fixed(x0, turn_input, round(duration / h))
    run_s = clock.perf_counter() - start
    time = h * np.arange(states.shape[0])
    rates, speed_series = runner.rates(states, turn_input)

    direction = 1.0 if states[-1, PSI_INDEX] >= psi_0 else -1.0
    change = direction * (states[:, PSI_INDEX] - psi_0)
    needed = math.pi + STEADY_TURN
    if change[-1] < needed:
        raise ValueError(
            f"the heading changed by only {math.degrees(change[-1]):.1f} deg in {time[-1]:.1f} s; a turning circle "
            f"needs {math.degrees(needed):.0f} deg (180 deg and a full steady turn): give a longer duration"
        )
    advance, transfer = execute_frame(states, direction)
    t90, k90, w90 = _crossing(time, change, math.pi / 2)
    t180, k180, w180 = _crossing(time, change, math.pi)
    t_window, k_window, w_window = _crossing(time, change, change[-1] - STEADY_TURN)
    window = slice(k_window, None)
    centre_transfer, centre_advance, radius, rms = _fit_circle(transfer[window], advance[window])
    steady_speed = float(np.mean(speed_series[window]))
    steady_r = float(np.mean(states[window, R_INDEX]))
    drift = np.arctan2(states[window, V_INDEX], states[window, U_INDEX])
    measures = {
        "advance_m": _at(advance, k90, w90),
        "transfer_m": _at(transfer, k90, w90),
        "tactical_diameter_m": _at(transfer, k180, w180),
        "time_to_90_deg_s": t90,
        "time_to_180_deg_s": t180,
        "steady_turning_radius_m": radius,
        "steady_turning_diameter_m": 2 * radius,
        "steady_circle_fit_rms_m": rms,
        "steady_radius_from_yaw_rate_m": steady_speed / abs(steady_r),
        "approach_speed_m_s": speed_series[0],
        "steady_speed_m_s": steady_speed,
        "speed_loss_percent": 100 * (1 - steady_speed / speed_series[0]),
        "steady_yaw_rate_deg_s": math.degrees(steady_r),
        "steady_turn_rate_deg_s": direction * math.degrees(STEADY_TURN) / (time[-1] - t_window),
        "steady_drift_angle_deg": math.degrees(float(np.mean(drift))),
        "steady_roll_deg": math.degrees(float(np.mean(states[window, PHI_INDEX]))),
        "steady_pitch_deg": math.degrees(float(np.mean(states[window, THETA_INDEX]))),
        "depth_change_per_turn_m": states[-1, Z_INDEX] - _at(states[:, Z_INDEX], k_window, w_window),
        "final_depth_change_m": states[-1, Z_INDEX] - states[0, Z_INDEX],
        "turn_direction": direction,
        "heading_change_deg": math.degrees(change[-1]),
    }
    marks = {
        "direction": direction,
        "point_90_deg": (_at(transfer, k90, w90), _at(advance, k90, w90)),
        "point_180_deg": (_at(transfer, k180, w180), _at(advance, k180, w180)),
        "steady_circle": (centre_transfer, centre_advance, radius),
        "steady_window_start_s": t_window,
    }
    settings = {
        "rudder_deg": rudder,
        "propeller_rpm": float(ui[vehicle.propeller_index]),
        "stern_plane_deg": float(stern_plane_deg),
        "speed_m_s": speed,
        "duration_s": duration,
        "step_s": h,
    }
    inputs = np.tile(turn_input, (states.shape[0], 1))
    timing = _timing(runner, approach_s, run_s, states.shape[0] - 1, runner.computed_steps - computed)
    return _record(
        "turning_circle", vehicle, settings, measures, time, states, rates, speed_series, inputs, marks, timing
    )


# --- zig-zag ----------------------------------------------------------------------
def _turn_direction(runner, x0, ui, rudder_rad):
    """+1 if the rudder angle ``rudder_rad`` increases the heading, -1 if it decreases it (one chunk's run)."""
    probe_input = ui.copy()
    probe_input[runner.vehicle.rudder_index] = rudder_rad
    change = runner.run_fixed(x0, probe_input, CHUNK_STEPS)[-1, PSI_INDEX] - x0[PSI_INDEX]
    if not abs(change) > 1e-9:
        raise ValueError(f"a rudder angle of {math.degrees(rudder_rad)} deg does not change the heading")
    return 1.0 if change > 0 else -1.0


def zigzag(
    vehicle: ManoeuvreVehicle,
    rudder_deg: float = 10.0,
    heading_deg: float = 10.0,
    speed: float | None = None,
    propeller_rpm: float | None = None,
    stern_plane_deg: float = 0.0,
    step: float = DEFAULT_STEP,
    max_duration: float = ZIGZAG_MAX_DURATION,
) -> ManoeuvreResult:
    """Zig-zag ``rudder_deg/heading_deg`` (Kempf; IMO MSC.137(76); ITTC 7.5-04-02-01).

    The rudder goes to ``rudder_deg`` at execute (a negative value starts to the
    other side) and is reversed each time the heading change reaches
    ``+-heading_deg``, inside the integrator step at the interpolated crossing.
    The run ends at the ``ZIGZAG_REVERSALS``-th reversal.

    Parameters
    ----------
    vehicle : ManoeuvreVehicle
    rudder_deg : float
        Rudder amplitude (deg), nonzero within the limit.
    heading_deg : float
        Heading change that reverses the rudder (deg), in (0, 90].
    speed, propeller_rpm, stern_plane_deg, step
        As for :func:`turning_circle`.
    max_duration : float
        Longest run (s), at most ``MAX_STEPS`` steps.

    Returns
    -------
    ManoeuvreResult
        Overshoot angles and times, initial turning time, time to the first
        reversal and period (module docstring); ``marks["reversal_times_s"]``.

    Raises
    ------
    ValueError
        An argument out of range, or fewer than three reversals in ``max_duration``.
    """
    h = _check_step(step)
    rudder = _check_rudder(vehicle, rudder_deg)
    switch = validation.scalar(heading_deg, "heading_deg", 0.0, 90.0, low_open=True, unit="deg")
    max_duration = _check_duration(max_duration, "max_duration", h)
    ui = _base_input(vehicle, propeller_rpm, stern_plane_deg)
    runner = _Runner(vehicle, h, zigzag=True)
    x0, approach_s = _approach(runner, vehicle, ui, speed)
    start, computed = clock.perf_counter(), runner.computed_steps
    direction = _turn_direction(runner, x0, ui, math.radians(rudder))
    p = np.array([math.radians(rudder), math.radians(switch), x0[PSI_INDEX], direction, h])
    states, events = runner.run_zigzag(x0, ui, p, ZIGZAG_REVERSALS, round(max_duration / h))
    run_s = clock.perf_counter() - start
    event_steps = np.flatnonzero(events >= 0)
    if event_steps.size < 3:
        raise ValueError(
            f"only {event_steps.size} rudder reversals in max_duration = {max_duration} s; a zig-zag needs 3: "
            "give a longer max_duration or a larger rudder_deg"
        )
    time = h * np.arange(states.shape[0])
    sigma = states[:, -1]
    states = states[:, :-1]
    inputs = np.tile(ui, (states.shape[0], 1))
    # sigma of each row is the one in effect at the start of the step from that row (before its reversal, if any)
    inputs[:, vehicle.rudder_index] = math.radians(rudder) * sigma
    rates, speed_series = runner.rates(states, inputs)
    reversal_times = h * (event_steps + events[event_steps])
    change = direction * np.degrees(states[:, PSI_INDEX] - x0[PSI_INDEX])
    samples = [math.ceil(t / h - 1e-9) for t in reversal_times]
    first_peak, first_peak_time = _peak(time, change, samples[0], samples[1])
    second_peak, second_peak_time = _peak(time, -change, samples[1], samples[2])
    measures = {
        "initial_turning_time_s": reversal_times[0],
        "time_to_first_rudder_reversal_s": reversal_times[0],
        "first_overshoot_deg": first_peak - switch,
        "first_overshoot_time_s": first_peak_time,
        "first_time_to_check_yaw_s": first_peak_time - reversal_times[0],
        "second_overshoot_deg": second_peak - switch,
        "second_overshoot_time_s": second_peak_time,
        "second_time_to_check_yaw_s": second_peak_time - reversal_times[1],
        "period_s": reversal_times[2] - reversal_times[0],
        "approach_speed_m_s": speed_series[0],
        "minimum_speed_m_s": float(np.min(speed_series)),
        "final_depth_change_m": states[-1, Z_INDEX] - states[0, Z_INDEX],
        "turn_direction": direction,
    }
    marks = {
        "direction": direction,
        "reversal_times_s": tuple(float(t) for t in reversal_times),
        "first_overshoot": (first_peak_time, direction * first_peak),
        "second_overshoot": (second_peak_time, -direction * second_peak),
        "heading_switch_deg": switch,
        "rudder_deg": rudder,
    }
    settings = {
        "rudder_deg": rudder,
        "heading_deg": switch,
        "propeller_rpm": float(ui[vehicle.propeller_index]),
        "stern_plane_deg": float(stern_plane_deg),
        "speed_m_s": speed,
        "step_s": h,
    }
    timing = _timing(runner, approach_s, run_s, states.shape[0] - 1, runner.computed_steps - computed)
    return _record("zigzag", vehicle, settings, measures, time, states, rates, speed_series, inputs, marks, timing)


# --- step responses ---------------------------------------------------------------
def _response_measures(time, signal, prefix, unit, scale, window_start):
    """Steady value, 63.2 % time constant, 10-90 % rise time, overshoot and end variation of ``signal``."""
    steady = float(np.mean(signal[window_start:]))
    change = steady - signal[0]
    if not abs(change) > 1e-12:
        raise ValueError(f"the {prefix.replace('_', ' ')} does not respond to the step")
    normalised = (signal - signal[0]) / change
    crossings = {level: _crossing(time, normalised, level) for level in (0.1, 0.9, TIME_CONSTANT_LEVEL)}
    if any(value is None for value in crossings.values()):
        raise ValueError(f"the {prefix.replace('_', ' ')} does not settle: give a longer duration")
    end = signal[window_start:]
    return {
        f"steady_{prefix}_{unit}": scale * steady,
        f"{prefix}_time_constant_s": crossings[TIME_CONSTANT_LEVEL][0],
        f"{prefix}_rise_time_s": crossings[0.9][0] - crossings[0.1][0],
        f"{prefix}_overshoot_percent": 100 * max(float(np.max(normalised)) - 1.0, 0.0),
        f"{prefix}_end_variation_percent": 100 * float(np.max(end) - np.min(end)) / abs(change),
    }


def step_response(
    vehicle: ManoeuvreVehicle,
    input: str = "rudder",
    amplitude_deg: float = 5.0,
    speed: float | None = None,
    duration: float = 30.0,
    propeller_rpm: float | None = None,
    stern_plane_deg: float = 0.0,
    step: float = DEFAULT_STEP,
) -> ManoeuvreResult:
    """Step of the rudder or the stern plane from the straight approach, open loop.

    Rudder step: the BODY yaw rate ``r`` (steady value, gain ``K = r / delta_r``
    in 1/s, time constant, rise time, overshoot).  Stern-plane step (on top of
    the trim ``stern_plane_deg``): the pitch ``theta`` and the NED depth rate
    ``z_dot`` (steady values, pitch gain ``theta / delta_s``, time constants, rise
    times, overshoots).  Definitions in the module docstring.

    Parameters
    ----------
    vehicle : ManoeuvreVehicle
    input : {"rudder", "stern_plane"}
    amplitude_deg : float
        Step size (deg), nonzero; the stepped fin stays within its limit.
    speed, propeller_rpm, stern_plane_deg, step
        As for :func:`turning_circle`.
    duration : float
        Length of the run after the step (s), at most ``MAX_STEPS`` steps.

    Raises
    ------
    ValueError
        An argument out of range, or a response that does not change or settle.
    """
    if input not in STEP_INPUTS:
        raise ValueError(f"input must be one of {STEP_INPUTS}, got {input!r}")
    h = _check_step(step)
    duration = _check_duration(duration, "duration", h)
    ui = _base_input(vehicle, propeller_rpm, stern_plane_deg)
    stepped = ui.copy()
    if input == "rudder":
        amplitude = _check_rudder(vehicle, amplitude_deg, "amplitude_deg")
        stepped[vehicle.rudder_index] = math.radians(amplitude)
    else:
        limit = math.degrees(vehicle.plane_limit)
        amplitude = validation.scalar(amplitude_deg, "amplitude_deg", unit="deg")
        validation.scalar(stern_plane_deg + amplitude, "stern_plane_deg + amplitude_deg", -limit, limit, unit="deg")
        if amplitude == 0.0:
            raise ValueError("amplitude_deg must be nonzero")
        stepped[vehicle.stern_plane_index] += math.radians(amplitude)
    runner = _Runner(vehicle, h)
    x0, approach_s = _approach(runner, vehicle, ui, speed)
    start, computed = clock.perf_counter(), runner.computed_steps
    states = runner.run_fixed(x0, stepped, max(round(duration / h), 1))
    run_s = clock.perf_counter() - start
    time = h * np.arange(states.shape[0])
    rates, speed_series = runner.rates(states, stepped)
    window_start = min(round((1 - STEADY_WINDOW_FRACTION) * (states.shape[0] - 1)), states.shape[0] - 2)
    if input == "rudder":
        measures = _response_measures(time, states[:, R_INDEX], "yaw_rate", "deg_s", 180 / math.pi, window_start)
        measures["yaw_rate_gain_1_s"] = float(np.mean(states[window_start:, R_INDEX])) / math.radians(amplitude)
    else:
        measures = _response_measures(time, states[:, THETA_INDEX], "pitch", "deg", 180 / math.pi, window_start)
        measures["pitch_gain"] = float(np.mean(states[window_start:, THETA_INDEX]) - states[0, THETA_INDEX]) / (
            math.radians(amplitude)
        )
        measures.update(_response_measures(time, rates[:, Z_INDEX], "depth_rate", "m_s", 1.0, window_start))
        measures["final_depth_change_m"] = states[-1, Z_INDEX] - states[0, Z_INDEX]
    measures["approach_speed_m_s"] = speed_series[0]
    measures["steady_speed_m_s"] = float(np.mean(speed_series[window_start:]))
    column = vehicle.rudder_index if input == "rudder" else vehicle.stern_plane_index
    marks = {
        "input": input,
        "amplitude_deg": amplitude,
        "steady_window_start_s": float(time[window_start]),
        "stepped_index": column,
        "input_before_step_rad": float(ui[column]),
    }
    settings = {
        "input": input,
        "amplitude_deg": amplitude,
        "propeller_rpm": float(ui[vehicle.propeller_index]),
        "stern_plane_deg": float(stern_plane_deg),
        "speed_m_s": speed,
        "duration_s": duration,
        "step_s": h,
    }
    inputs = np.tile(stepped, (states.shape[0], 1))
    timing = _timing(runner, approach_s, run_s, states.shape[0] - 1, runner.computed_steps - computed)
    return _record(
        "step_response", vehicle, settings, measures, time, states, rates, speed_series, inputs, marks, timing
    )


# --- figures ------------------------------------------------------------------------
BLUE, RED, GREEN, GREY = "tab:blue", "tab:red", "tab:green", "0.45"
_HULL = Path(
    [(0.0, 1.0), (0.42, -0.7), (0.0, -0.35), (-0.42, -0.7), (0.0, 1.0)],
    [Path.MOVETO, Path.LINETO, Path.LINETO, Path.LINETO, Path.CLOSEPOLY],
)


def _figure(width, height, rows=1, columns=1, **grid):
    figure = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(figure)
    return figure, figure.subplots(rows, columns, squeeze=False, gridspec_kw=grid or None)


def _check_kind(result, manoeuvre):
    if not isinstance(result, ManoeuvreResult) or result.manoeuvre != manoeuvre:
        found = getattr(result, "manoeuvre", type(result).__name__)
        raise ValueError(f"result must be the ManoeuvreResult of a {manoeuvre}, got {found!r}")


def _dimension(ax, start, end, text, text_offset, rotation=0.0, color="0.15"):
    """A double-headed dimension arrow from ``start`` to ``end`` labelled ``text`` at its middle."""
    ax.annotate(
        "",
        xy=end,
        xytext=start,
        arrowprops={"arrowstyle": "<|-|>", "color": color, "lw": 1.0, "shrinkA": 0, "shrinkB": 0},
    )
    middle = ((start[0] + end[0]) / 2, (start[1] + end[1]) / 2)
    ax.annotate(
        text,
        middle,
        xytext=text_offset,
        textcoords="offset points",
        ha="center",
        va="center",
        rotation=rotation,
        color=color,
        fontsize=9.5,
    )


def _extension(ax, start, end):
    ax.plot([start[0], end[0]], [start[1], end[1]], color=GREY, linewidth=0.7, linestyle=(0, (2, 2)), zorder=1)


def turning_circle_figure(result: ManoeuvreResult) -> Figure:
    """Track in the execute frame with advance, transfer, tactical diameter and the steady circle (equal aspect)."""
    _check_kind(result, "turning_circle")
    measures, marks = result.measures, result.marks
    advance, transfer = execute_frame(result.state, marks["direction"])
    figure, axes = _figure(10.0, 7.2, 1, 2, width_ratios=(3.0, 1.15))
    ax, table = axes[0]
    span = max(np.ptp(transfer), np.ptp(advance))
    ax.axvline(0.0, color=GREY, linewidth=0.8, linestyle=":", zorder=0)
    ax.plot(transfer, advance, color=BLUE, linewidth=1.6, label="track of the body origin", zorder=3)
    centre_transfer, centre_advance, radius = marks["steady_circle"]
    angle = np.linspace(0.0, 2 * math.pi, 361)
    ax.plot(
        centre_transfer + radius * np.cos(angle),
        centre_advance + radius * np.sin(angle),
        color=GREEN,
        linewidth=1.1,
        linestyle=(0, (4, 4)),
        label="steady circle (fit to the last turn)",
        zorder=4,
    )
    ax.plot(centre_transfer, centre_advance, "+", color=GREEN, markersize=9)
    _dimension(
        ax,
        (centre_transfer, centre_advance),
        (centre_transfer - radius, centre_advance),
        f"R = {radius:.2f} m",
        (0, 8),
        color=GREEN,
    )
    # Heading glyphs every 30 deg of heading change over the first turn, between the marked points.
    direction = marks["direction"]
    change = direction * (result.state[:, PSI_INDEX] - result.state[0, PSI_INDEX])
    for level in np.radians([30.0, 60.0, 120.0, 150.0, 210.0, 240.0, 300.0, 330.0]):
        hit = _crossing(result.time, change, level)
        if hit is None:
            break
        _, k, w = hit
        marker = MarkerStyle(_HULL, transform=Affine2D().rotate_deg(-math.degrees(level)))
        ax.plot(_at(transfer, k, w), _at(advance, k, w), marker=marker, markersize=13, color="0.2", zorder=4)
    transfer_90, advance_90 = marks["point_90_deg"]
    tactical, advance_180 = marks["point_180_deg"]
    ax.plot(0.0, 0.0, "*", color=RED, markersize=12, label="rudder execute", zorder=5)
    ax.plot(transfer_90, advance_90, "o", color=RED, markersize=7, label="90 deg heading change", zorder=5)
    ax.plot(tactical, advance_180, "s", color=RED, markersize=7, label="180 deg heading change", zorder=5)
    # Dimensions: advance left of the track, transfer above it, tactical diameter below it.
    left = min(float(transfer.min()), 0.0) - 0.12 * span
    top = max(float(advance.max()), advance_90) + 0.10 * span
    bottom = min(float(advance.min()), 0.0) - 0.10 * span
    _extension(ax, (left, 0.0), (0.0, 0.0))
    _extension(ax, (left, advance_90), (transfer_90, advance_90))
    _dimension(ax, (left, 0.0), (left, advance_90), f"advance {measures['advance_m']:.2f} m", (-9, 0), rotation=90)
    _extension(ax, (transfer_90, advance_90), (transfer_90, top))
    _extension(ax, (0.0, 0.0), (0.0, top))
    _dimension(ax, (0.0, top), (transfer_90, top), f"transfer {measures['transfer_m']:.2f} m", (0, 8))
    _extension(ax, (tactical, advance_180), (tactical, bottom))
    _extension(ax, (0.0, 0.0), (0.0, bottom))
    _dimension(
        ax, (0.0, bottom), (tactical, bottom), f"tactical diameter {measures['tactical_diameter_m']:.2f} m", (0, -9)
    )
    ax.set_aspect("equal", adjustable="datalim")
    ax.margins(0.06)
    ax.set_xlabel("transfer, across the approach heading, toward the turn (m)")
    ax.set_ylabel("advance, along the approach heading (m)")
    ax.grid(True, alpha=0.25)
    handles, labels = ax.get_legend_handles_labels()
    side = "starboard" if direction > 0 else "port"
    ax.set_title(
        f"{result.vehicle}: turning circle, rudder {result.settings['rudder_deg']:g} deg to {side}, "
        f"{result.settings['propeller_rpm']:g} rpm"
    )
    _measure_table(
        table,
        [
            ("advance", measures["advance_m"], "m"),
            ("transfer", measures["transfer_m"], "m"),
            ("tactical diameter", measures["tactical_diameter_m"], "m"),
            ("steady diameter (fit)", measures["steady_turning_diameter_m"], "m"),
            ("steady radius U/|r|", measures["steady_radius_from_yaw_rate_m"], "m"),
            ("time to 90 deg", measures["time_to_90_deg_s"], "s"),
            ("time to 180 deg", measures["time_to_180_deg_s"], "s"),
            ("approach speed", measures["approach_speed_m_s"], "m/s"),
            ("steady speed", measures["steady_speed_m_s"], "m/s"),
            ("speed loss", measures["speed_loss_percent"], "%"),
            ("steady yaw rate r", measures["steady_yaw_rate_deg_s"], "deg/s"),
            ("steady drift angle", measures["steady_drift_angle_deg"], "deg"),
            ("steady roll", measures["steady_roll_deg"], "deg"),
            ("steady pitch", measures["steady_pitch_deg"], "deg"),
            ("depth change per turn", measures["depth_change_per_turn_m"], "m"),
        ],
        "open loop, depth free"
        if result.settings["stern_plane_deg"] == 0
        else f"open loop, stern plane {result.settings['stern_plane_deg']:g} deg",
    )
    table.legend(handles, labels, loc="upper left", fontsize=8.5, frameon=False, borderaxespad=0.0)
    return figure


def _measure_table(ax, rows, note, top=0.70, spacing=0.034):
    """Measures as a two-column table (label, value with unit) in an axes without frame."""
    ax.axis("off")
    for k, (label, value, unit) in enumerate(rows):
        y = top - k * spacing
        ax.text(0.0, y, label, transform=ax.transAxes, va="top", ha="left", fontsize=9)
        ax.text(1.0, y, f"{value:.2f} {unit}", transform=ax.transAxes, va="top", ha="right", fontsize=9)
    ax.text(
        0.0,
        top - len(rows) * spacing - 0.02,
        note,
        transform=ax.transAxes,
        va="top",
        ha="left",
        fontsize=8.5,
        color=GREY,
    )


def zigzag_figure(result: ManoeuvreResult) -> Figure:
    """Heading change and rudder over time with the overshoots marked; speed below."""
    _check_kind(result, "zigzag")
    measures, marks = result.measures, result.marks
    figure, axes = _figure(9.0, 6.4, 2, 1, height_ratios=(2.6, 1.0))
    ax, speed_ax = axes[0][0], axes[1][0]
    change = np.degrees(result.state[:, PSI_INDEX] - result.state[0, PSI_INDEX])
    switch, amplitude = marks["heading_switch_deg"], marks["rudder_deg"]
    reversals = marks["reversal_times_s"]
    times = [0.0, *reversals, float(result.time[-1])]
    rudder_time = np.repeat(times, 2)[1:-1]
    signs = np.sign(amplitude) * np.array([(-1.0) ** k for k in range(len(times) - 1)])
    rudder_trace = np.repeat(abs(amplitude) * signs, 2)
    for level in (switch, -switch):
        ax.axhline(level * marks["direction"], color=GREY, linewidth=0.8, linestyle="--", zorder=1)
    ax.axhline(0.0, color="0.7", linewidth=0.6, zorder=0)
    ax.plot(result.time, change, color=BLUE, linewidth=1.6, label="heading change psi - psi(0) (deg)", zorder=3)
    ax.plot(rudder_time, rudder_trace, color=RED, linewidth=1.3, label="rudder command delta_r (deg)", zorder=2)
    ax.plot(
        reversals,
        np.interp(reversals, result.time, change),
        "v",
        color=RED,
        markersize=6,
        label="rudder reversal",
        zorder=4,
    )
    for key, label in (("first_overshoot", "1st"), ("second_overshoot", "2nd")):
        peak_time, peak = marks[key]
        level = math.copysign(switch, peak)
        overshoot = measures[f"{key}_deg"]
        ax.annotate(
            "",
            xy=(peak_time, peak),
            xytext=(peak_time, level),
            arrowprops={"arrowstyle": "-|>", "color": "0.15", "lw": 1.0, "shrinkA": 0, "shrinkB": 0},
        )
        ax.plot(peak_time, peak, "o", color="0.15", markersize=4, zorder=5)
        ax.annotate(
            f"{label} overshoot {overshoot:.2f} deg\nat t = {peak_time:.2f} s",
            (peak_time, peak),
            xytext=(12, 10 * math.copysign(1.0, peak)),
            textcoords="offset points",
            va="bottom" if peak > 0 else "top",
            fontsize=9,
        )
    ax.set_ylabel("angle (deg)")
    limit = max(abs(amplitude), float(np.max(np.abs(change)))) * 1.5
    ax.set_ylim(-limit, limit)
    ax.grid(True, alpha=0.25)
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.01), fontsize=8.5, ncols=3, frameon=False, borderaxespad=0.0)
    ax.tick_params(labelbottom=False)
    figure.suptitle(
        f"{result.vehicle}: {abs(amplitude):g}/{switch:g} zig-zag at {result.settings['propeller_rpm']:g} rpm "
        f"(initial turning time {measures['initial_turning_time_s']:.2f} s, period {measures['period_s']:.2f} s)"
    )
    speed_ax.plot(result.time, result.speed, color=BLUE, linewidth=1.2)
    speed_ax.set_ylabel("speed U (m/s)")
    speed_ax.set_xlabel("time from execute (s)")
    speed_ax.grid(True, alpha=0.25)
    for reversal in reversals:
        for axis in (ax, speed_ax):
            axis.axvline(reversal, color="0.85", linewidth=0.8, zorder=0)
    speed_ax.sharex(ax)
    return figure


def step_response_figure(result: ManoeuvreResult) -> Figure:
    """The response to a rudder step (yaw rate) or a stern-plane step (pitch, depth rate, depth), with the input."""
    _check_kind(result, "step_response")
    measures, settings = result.measures, result.settings
    rudder = settings["input"] == "rudder"
    if rudder:
        panels = [("yaw_rate", np.degrees(result.state[:, R_INDEX]), "yaw rate r (deg/s)", "deg_s", "deg/s")]
    else:
        panels = [
            ("pitch", np.degrees(result.state[:, THETA_INDEX]), "pitch theta (deg)", "deg", "deg"),
            ("depth_rate", result.state_rate[:, Z_INDEX], "depth rate z_dot (m/s)", "m_s", "m/s"),
        ]
    rows = len(panels) + (1 if rudder else 2)
    figure, axes = _figure(
        8.5, 2.3 * rows + 0.6, rows, 1, height_ratios=[2.0] * len(panels) + [1.0] * (rows - len(panels))
    )
    axes = [row[0] for row in axes]
    for ax, (prefix, signal, label, unit, unit_text) in zip(axes, panels):
        steady = measures[f"steady_{prefix}_{unit}"]
        tau = measures[f"{prefix}_time_constant_s"]
        level = signal[0] + TIME_CONSTANT_LEVEL * (steady - signal[0])
        ax.plot(result.time, signal, color=BLUE, linewidth=1.5, label="response")
        ax.axhline(steady, color=GREEN, linewidth=1.0, linestyle="--", label=f"steady value {steady:.3g} {unit_text}")
        ax.axvspan(
            result.marks["steady_window_start_s"], result.time[-1], color="0.93", zorder=0, label="steady-value window"
        )
        ax.plot([tau, tau], [signal[0], level], color=RED, linewidth=0.9, linestyle=":")
        ax.plot(tau, level, "o", color=RED, markersize=5, label=f"63.2 % at T = {tau:.2f} s")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.25)
        ax.legend(loc="best", fontsize=8.5, framealpha=0.9)
    if not rudder:
        depth_ax = axes[len(panels)]
        depth_ax.plot(result.time, result.state[:, Z_INDEX] - result.state[0, Z_INDEX], color=BLUE, linewidth=1.2)
        depth_ax.invert_yaxis()
        depth_ax.set_ylabel("depth\nchange z (m)")
        depth_ax.grid(True, alpha=0.25)
    column, before = result.marks["stepped_index"], result.marks["input_before_step_rad"]
    input_ax = axes[-1]
    input_ax.plot(
        np.r_[-0.03 * result.time[-1], 0.0, result.time],
        np.degrees(np.r_[before, before, result.inputs[:, column]]),
        color=RED,
        linewidth=1.2,
    )
    input_ax.set_ylabel("rudder\ncommand (deg)" if rudder else "stern plane\ncommand (deg)")
    input_ax.set_xlabel("time from the step (s)")
    input_ax.grid(True, alpha=0.25)
    for ax in axes[:-1]:
        ax.sharex(input_ax)
        ax.tick_params(labelbottom=False)
    kind = "rudder" if rudder else "stern-plane"
    axes[0].set_title(
        f"{result.vehicle}: {settings['amplitude_deg']:g} deg {kind} step at {settings['propeller_rpm']:g} rpm "
        "(open loop, depth free)"
    )
    return figure
