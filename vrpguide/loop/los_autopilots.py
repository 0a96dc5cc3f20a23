"""The heading, pitch and propeller autopilots of MSS's 3-D ALOS runs, as discrete CasADi SX blocks.

Two designs, one per MSS script, chosen per vehicle by :func:`design`:

* ``SIMremus100.m`` (the Remus 100): integral sliding-mode heading control and
  a pitch PID whose outputs are the rudder and stern-plane angles;
* ``SIMnpsauv.m`` (the NPS AUV, and any other vehicle): PID pitch and yaw
  *moments* with gains from the vehicle's mass matrix, mapped to the fins by
  the vehicle's own allocation (for the NPS AUV the bow planes then follow
  the stern plane by its zero-heave rule).

Both feed the guidance law's heading and pitch commands through LOS observers
and ramp the propeller open-loop.  Every block is one sampling period:
``(state, measurement, command, params, h) -> (actuator, state_next)``.

The SIMremus100.m design
========================

Specification: MSS ``CRAFT/AUV/SIMremus100.m`` in its 3-D ALOS mode
(``ControlFlag = 4``, "successive-loop depth control, SMC heading control, and
ALOS guidance law for 3-D path following"), with ``GNC/integralSMCheading.m``,
``GNC/LOSobserver.m``, ``GNC/sat.m`` and ``LIBRARY/kinematics/ssa.m``
(github.com/cybergalactic/MSS, commit 736a3d1).  Every block is one sampling
period: ``(state, measurement, command, params, h) -> (actuator, state_next)``.

Heading: LOS observer and integral sliding-mode control
-------------------------------------------------------
State ``[psi_d, r_d, psi_int]``, measurement ``[psi, r]`` (rad, rad/s),
command ``psi_ref`` from the guidance law.  The mode uses
``integralSMCheading.m`` (not PID pole placement: its ``K_d`` is 0 and
``K_sigma`` 0.05 because ``ControlFlag != 1``) with ``lambda = 1`` (the
literal the mode passes; the script's ``lambda = 0.1`` serves the other
modes), and ``LOSobserver.m`` as the reference model (``refModel.m`` is not
used in this mode; the desired yaw acceleration ``a_d`` stays at its initial
0).  The sliding surface and the law (Fossen 2021, Handbook of Marine Craft
Hydrodynamics and Motion Control, 2nd ed., eq. 16.479, as cited by
``integralSMCheading.m``), on the Nomoto model ``T r_dot + r = K delta``::

    e_psi = ssa(psi - psi_d),  e_r = r - r_d
    r_r_dot = a_d - 2 lambda e_r - lambda^2 e_psi
    r_r     = r_d - 2 lambda e_psi - lambda^2 psi_int
    sigma   = r - r_r
    delta_r = sat((T r_r_dot + r_r - K_d sigma - K_sigma sat(sigma / phi_b, 1)) / K, delta_max)
    psi_int[k+1] = psi_int[k] + h e_psi

(MSS writes the boundary layer as ``sign(sigma)`` outside ``|sigma| <= phi_b``
and ``sigma / phi_b`` inside: the same as ``sat(sigma / phi_b, 1)``.)
Designed closed loop, inside the boundary layer and without saturation:
``sigma_dot = -(1 + K_d + K_sigma / phi_b) / T sigma`` (a pole at -1.5 rad/s
here) and, on ``sigma = 0``, ``(s + lambda)^2 e_psi = 0`` (two at -1 rad/s).
With the observer in front (``r_d`` not the rate of ``psi_d``, ``a_d = 0``)
and the rudder limit (``K delta_max`` = 5 deg/s of turn rate) the whole
chain on the Nomoto model overshoots a 5 deg step of ``psi_ref`` by 10 % and
a 30 deg step by 60 % (the integral winds up while the rudder saturates; MSS
has no anti-windup): properties of MSS's design, reproduced here.

LOS observer (``LOSobserver.m``, gain ``K_f``, ``T_f = 1 / (K_f + 2 sqrt(K_f) + 1)``)::

    angle[k+1] = angle[k] + h (rate[k] + K_f ssa(command[k] - angle[k]))
    xi[k]      = angle[k] - rate[k]
    xi[k+1]    = exp(-h / T_f) xi[k] + (1 - exp(-h / T_f)) angle[k]
    rate[k+1]  = angle[k+1] - xi[k+1]

Continuous-time ``angle / command = w_n^2 (T_f s + 1) / (s + w_n)^2`` with
``w_n = K_f + sqrt(K_f)`` (1.207 rad/s for ``K_f = 0.5``, ``T_f`` = 0.343 s).
Note that ``rate = T_f s / (T_f s + 1) angle`` is the high-passed angle, as
MSS defines it: in a steady turn it is ``T_f`` times the turn rate of
``angle``, not the turn rate.  Followed as MSS has it.  After the heading
observer SIMremus100 saturates ``r_d`` at ``r_max = 5 deg/s`` (which also
changes the observer's ``xi`` through ``xi = angle - rate``); the pitch
observer's ``q_d`` is not saturated and not used.

Pitch (depth): LOS observer and PID on the stern plane
------------------------------------------------------
State ``[theta_d, q_d, theta_int]``, measurement ``[theta, q]``, command
``theta_ref``::

    delta_s = sat(-K_p ssa(theta - theta_d) - K_d q - K_i theta_int, delta_max)
    K_p = M55 w^2,  K_d = M55 2 zeta w,  K_i = K_p w / 10,  w = 0.8 rad/s, zeta = 0.8

with ``M55 = M(5,5)`` of the Remus 100 mass matrix (7.8273 kg m^2, the
vehicle's ``mass_matrix()``, equal to MSS's).  The gains are
those of ``M55 theta_ddot = tau`` with the stern-plane angle standing for the
pitch moment at one N m per rad; the model's stern plane gives ``a k_s`` =
3.9, 8.7 and 15.4 N m/rad at 1, 1.5 and 2 m/s, so the real loop is stiffer
than designed.  The derivative acts on ``q`` alone (``q_d`` unused).

**Order, as SIMremus100 has it:** ``delta_s`` uses ``theta_d[k]``; the
observer then gives ``theta_d[k+1]``; the integral is updated at the end of
the period with the *updated* command,
``theta_int[k+1] = theta_int[k] + h ssa(theta[k] - theta_d[k+1])`` (while the
heading integral inside ``integralSMCheading.m`` uses ``psi_d[k]``).  Both are
followed.

**Stern-plane sign.**  ``delta_s`` above is positive nose up.  SIMremus100
calls the model with ``ui = [delta_r, -delta_s, n]``: MSS's ``remus100.m``
(and :mod:`vrpguide.remus100`) pitches the nose *down* for a positive stern
plane (``M = -x_s Z_s``, ``x_s < 0``).  :func:`pitch_autopilot` returns the
model's input, ``-delta_s``.

The SIMnpsauv.m design
======================

Specification: MSS ``CRAFT/AUV/SIMnpsauv.m`` in its 3-D ALOS mode.  Pitch
and yaw alike, state ``[angle_d, rate_d, integral]``, measurement ``[angle,
rate]``, command from the guidance law; the observer runs *first* (its gain
``K_f = 0.4``), then the moment uses the updated reference::

    angle_d[k+1], rate_d[k+1] = LOSobserver(angle_d[k], rate_d[k], command[k])
    tau = -K_p ssa(angle - angle_d[k+1]) - K_d rate - K_i integral[k]
    integral[k+1] = integral[k] + h ssa(angle - angle_d[k+1])
    K_p = M_ii w^2,  K_d = M_ii 2 zeta w,  K_i = K_p w / 10

with ``M_55`` (pitch: ``w = 0.6`` rad/s) and ``M_66`` (yaw: ``w = 1.0``
rad/s), ``zeta = 0.8`` both, of the vehicle's mass matrix (rigid body plus
added mass).  ``tau_5`` is the pitch moment ``M`` (positive nose up),
``tau_6`` the yaw moment ``N``.  MSS maps them to the four fins by a
weighted pseudo-inverse of its zero-state input matrix divided by ``u^2``;
vrpguide uses the vehicle's allocation instead (:meth:`Vehicle.allocate
<vrpguide.vehicles.Vehicle.allocate>` with zero surge demand; its propeller
output is replaced by the ramp): for the NPS AUV the rudder alone makes
``N``, and the stern and bow planes make ``M`` with zero heave force while
the bow planes are within their limits (see :mod:`vrpguide.vehicles.npsauv`),
which inverts the model's own fin map, ``epsilon`` terms included.  MSS does
not bound ``r_d`` in this mode (``rate_max`` unlimited).  Its propeller
command is the measured shaft speed plus 1 rpm per update below 1300 rpm;
here the command ramps like the Remus 100's (below), the model's first-order
actuator following it.

Propeller
=========
SIMremus100.m: ``n[k] = sat(n[k-1] + 0.1 rpm if n[k-1] < n_d, - 0.1 rpm if
n[k-1] > n_d, 1525 rpm)``, from ``n = 1000 rpm`` towards ``n_d = 1300 rpm``:
0.1 rpm per update (2 rpm/s at ``h = 0.05 s``).  vrpguide's ramp is the same
with the step given as a rate in rpm/s (``ramp_rate``; ``2 rpm/s * 0.05 s``
is the double ``0.1``, so the sequence is MSS's bit for bit)::

    n[k] = sat(n[k-1] + sign(n_d - n[k-1]) ramp_rate h, n_max)

and ``ramp_rate = inf`` (the default) commands ``n_d`` at once.  The applied
speed of period ``k`` is the updated ``n[k]``.  In floating point ``1000 +
0.1 + ...`` does not land on 1300 exactly, so, like MSS, the speed then
alternates by one step about the command (1300.1 and 1300.0 rpm in MSS's
run: 0.05 rpm above the command on average, which moves the vehicle about
1 cm further in 130 s and is visible, at the millimetre, in the vertical-track
error at the bottom of the dive).

Parameter values (SIMremus100.m): ``K = 5/20 1/s`` (5 deg/s turn rate at
20 deg rudder), ``T = 1 s``, ``lambda = 1 rad/s``, ``K_d = 0``, ``K_sigma =
0.05 rad/s``, ``phi_b = 0.1 rad/s``, ``r_max = 5 deg/s``, ``K_f = 0.5 1/s``,
``w = 0.8 rad/s``, ``h = 0.05 s``; ``delta_max = 20 deg`` is the vehicle's fin
limit.  No anti-windup, as in MSS.
"""

import dataclasses
import math

import casadi as ca

from vrpguide.tunable import Tunable, parameter
from vrpguide.vehicles import saturation

HEADING_STATE = ("psi_d", "r_d", "psi_int")  # rad, rad/s, rad s
PITCH_STATE = ("theta_d", "q_d", "theta_int")  # rad, rad/s, rad s
MSS_PROPELLER_START = 1000.0  # n_p at t = 0 in SIMremus100.m (rpm)
MSS_PROPELLER_COMMAND = 1300.0  # n_d in SIMremus100.m (rpm)
MSS_PROPELLER_RAMP = 2.0  # rpm/s: SIMremus100.m's 0.1 rpm per update at h = 0.05 s


@dataclasses.dataclass(frozen=True)
class HeadingSmcParameters(Tunable):
    """Integral sliding-mode heading autopilot and its LOS observer; defaults are SIMremus100.m's 3-D ALOS mode."""

    nomoto_gain: float = parameter(5.0 / 20.0, "1/s", "K_yaw: r_max / delta_max, deg/s per deg (SIMremus100.m)")
    nomoto_time_constant: float = parameter(1.0, "s", "T_yaw of the Nomoto model (SIMremus100.m)")
    surface_bandwidth: float = parameter(1.0, "rad/s", "lambda of the sliding surface (SIMremus100.m, 3-D ALOS)")
    derivative_gain: float = parameter(0.0, "-", "K_d: 0 for SMC (SIMremus100.m)", low_open=False)
    switching_gain: float = parameter(0.05, "rad/s", "K_sigma (SIMremus100.m)", low_open=False)
    boundary_layer: float = parameter(0.1, "rad/s", "phi_b (SIMremus100.m)")
    observer_gain: float = parameter(0.5, "1/s", "K_f of the LOS observer (SIMremus100.m)")
    rate_max: float = parameter(math.radians(5.0), "rad/s", "r_max, bound on r_d (SIMremus100.m)", unlimited=True)


@dataclasses.dataclass(frozen=True)
class PidParameters(Tunable):
    """A PID autopilot on one rotational DOF with its LOS observer: gains from the inertia (SIMremus100/npsauv.m).

    ``K_p = inertia w^2``, ``K_d = inertia 2 zeta w``, ``K_i = K_p w / ratio``
    (see the module docstring for where the output goes).
    """

    inertia: float = parameter(1.0, "kg m^2", "M(i,i) of the vehicle's mass matrix")
    natural_frequency: float = parameter(0.8, "rad/s", "w of the designed closed loop")
    damping_ratio: float = parameter(0.8, "-", "zeta in K_d = M 2 zeta w")
    integral_ratio: float = parameter(10.0, "-", "K_i = K_p w / ratio")
    observer_gain: float = parameter(0.5, "1/s", "K_f of the LOS observer")
    rate_max: float = parameter(math.inf, "rad/s", "bound on the observer's rate (inf: none)", unlimited=True)

    @property
    def proportional_gain(self):
        """``K_p = M w^2``."""
        return self.inertia * self.natural_frequency**2

    @property
    def derivative_gain(self):
        """``K_d = M 2 zeta w``."""
        return self.inertia * 2 * self.damping_ratio * self.natural_frequency

    @property
    def integral_gain(self):
        """``K_i = K_p w / ratio``."""
        return self.proportional_gain * self.natural_frequency / self.integral_ratio


@dataclasses.dataclass(frozen=True)
class PropellerParameters(Tunable):
    """Open-loop propeller-speed command and its ramp (SIMremus100.m: 1300 rpm, 0.1 rpm per update)."""

    command: float = parameter(MSS_PROPELLER_COMMAND, "rpm", "n_d, the propeller speed commanded", low_open=False)
    ramp_rate: float = parameter(math.inf, "rpm/s", "rate of the ramp towards n_d (inf: at once)", unlimited=True)


@dataclasses.dataclass(frozen=True)
class AutopilotDesign:
    """The LOS laws' autopilots of one vehicle: which MSS design, and its default parameters.

    ``fin_angles`` True: the SIMremus100.m design (rudder and stern-plane
    angles); False: the SIMnpsauv.m design (pitch and yaw moments through the
    vehicle's allocation).  ``heading`` is :class:`HeadingSmcParameters` or
    :class:`PidParameters` accordingly; ``pitch`` :class:`PidParameters`.
    """

    source: str
    fin_angles: bool
    heading: Tunable
    pitch: PidParameters
    propeller: PropellerParameters


def design(vehicle) -> AutopilotDesign:
    """The autopilot design of ``vehicle``: SIMremus100.m's for the Remus 100 (and its variants, e.g. the model
    as published), SIMnpsauv.m's for any other.

    The PID gains come from the diagonal of the vehicle's mass matrix (rigid
    body plus added mass), as both MSS scripts compute them.
    """
    mass = vehicle.mass_matrix()
    pitch_inertia, yaw_inertia = float(mass[4, 4]), float(mass[5, 5])
    if vehicle.name.startswith("remus100"):
        return AutopilotDesign(
            source="MSS SIMremus100.m (3-D ALOS mode)",
            fin_angles=True,
            heading=HeadingSmcParameters(),
            pitch=PidParameters(pitch_inertia, 0.8, 0.8, 10.0, 0.5),
            propeller=PropellerParameters(),
        )
    return AutopilotDesign(
        source="MSS SIMnpsauv.m (3-D ALOS mode)",
        fin_angles=False,
        heading=PidParameters(yaw_inertia, 1.0, 0.8, 10.0, 0.4),
        pitch=PidParameters(pitch_inertia, 0.6, 0.8, 10.0, 0.4),
        propeller=PropellerParameters(),
    )


def smallest_signed_angle(angle):
    """``ssa(angle) = mod(angle + pi, 2 pi) - pi`` in ``[-pi, pi)`` (rad), MATLAB's ``mod`` (floored)."""
    shifted = angle + math.pi
    return shifted - 2 * math.pi * ca.floor(shifted / (2 * math.pi)) - math.pi


saturate = saturation.symmetric  # MSS sat.m: min(max(value, -limit), limit), a NaN or infinite value passing


def los_observer(angle, rate, command, gain, h) -> tuple[ca.SX, ca.SX]:
    """``(angle[k+1], rate[k+1])`` of ``LOSobserver.m`` (equations in the module docstring).

    ``angle`` and ``rate`` (rad, rad/s) are the observer's state, ``command``
    the guidance law's angle (rad), ``gain`` ``K_f`` (1/s), ``h`` the period (s).
    """
    time_constant = 1 / (gain + 2 * ca.sqrt(gain) + 1)
    xi = angle - rate
    angle_next = angle + h * (rate + gain * smallest_signed_angle(command - angle))
    decay = ca.exp(-h / time_constant)
    xi_next = decay * xi + (1 - decay) * angle
    return angle_next, angle_next - xi_next


def integral_smc_heading(integral, psi, r, psi_d, r_d, a_d, params: HeadingSmcParameters) -> ca.SX:
    """Rudder angle (rad, unsaturated) of ``integralSMCheading.m`` for the integral state ``integral`` (rad s)."""
    lam = params.surface_bandwidth
    e_psi = smallest_signed_angle(psi - psi_d)
    e_r = r - r_d
    reference_rate_dot = a_d - 2 * lam * e_r - lam**2 * e_psi
    reference_rate = r_d - 2 * lam * e_psi - lam**2 * integral
    sigma = r - reference_rate
    switching = params.switching_gain * saturate(sigma / params.boundary_layer, 1.0)
    return (
        params.nomoto_time_constant * reference_rate_dot + reference_rate - params.derivative_gain * sigma - switching
    ) / params.nomoto_gain


def heading_autopilot(
    state: ca.SX, measurement: ca.SX, command, params: HeadingSmcParameters, h, rudder_max
) -> tuple[ca.SX, ca.SX, ca.SX]:
    """``(delta_r, state_next, demand)``: one period of SIMremus100's 3-D ALOS heading autopilot.

    Parameters
    ----------
    state : ``[psi_d, r_d, psi_int]`` (rad, rad/s, rad s), :data:`HEADING_STATE`.
    measurement : ``[psi, r]``, yaw angle and yaw rate (rad, rad/s).
    command : ``psi_ref`` of the guidance law (rad).
    params : :class:`HeadingSmcParameters`.
    h : sampling period (s).
    rudder_max : the rudder limit (rad).

    Returns
    -------
    The rudder angle for the model (rad, saturated at ``rudder_max``; positive
    rudder gives positive yaw acceleration in MSS's model and vrpguide's),
    the next state (integral with ``psi_d[k]``, then the observer and the
    ``r_d`` bound), and the unsaturated demand (rad).
    """
    psi_d, r_d, integral = state[0], state[1], state[2]
    psi, r = measurement[0], measurement[1]
    demand = integral_smc_heading(integral, psi, r, psi_d, r_d, 0.0, params)
    integral_next = integral + h * smallest_signed_angle(psi - psi_d)
    psi_d_next, r_d_next = los_observer(psi_d, r_d, command, params.observer_gain, h)
    r_d_next = saturate(r_d_next, params.rate_max)
    return saturate(demand, rudder_max), ca.vertcat(psi_d_next, r_d_next, integral_next), demand


def pitch_pid(integral, theta, q, theta_d, params: PidParameters) -> ca.SX:
    """``delta_s`` of SIMremus100 (rad, MSS's sign: positive nose up; unsaturated)."""
    return (
        -params.proportional_gain * smallest_signed_angle(theta - theta_d)
        - params.derivative_gain * q
        - params.integral_gain * integral
    )


def pitch_autopilot(
    state: ca.SX, measurement: ca.SX, command, params: PidParameters, h, stern_plane_max
) -> tuple[ca.SX, ca.SX, ca.SX]:
    """``(stern_plane, state_next, demand)``: one period of SIMremus100's 3-D ALOS pitch autopilot.

    Parameters
    ----------
    state : ``[theta_d, q_d, theta_int]`` (rad, rad/s, rad s), :data:`PITCH_STATE`.
    measurement : ``[theta, q]``, pitch angle and pitch rate (rad, rad/s).
    command : ``theta_ref`` of the guidance law (rad, positive nose up).
    params : :class:`PidParameters`.
    h : sampling period (s).
    stern_plane_max : the stern-plane limit (rad).

    Returns
    -------
    The stern-plane angle *for the model*, ``-sat(delta_s)`` (rad; positive
    pitches the nose down), the next state (the observer, then the integral
    with the updated ``theta_d[k+1]``, SIMremus100's order), and the
    unsaturated ``delta_s`` (rad, MSS's sign).
    """
    theta_d, q_d, integral = state[0], state[1], state[2]
    theta, q = measurement[0], measurement[1]
    demand = pitch_pid(integral, theta, q, theta_d, params)
    theta_d_next, q_d_next = los_observer(theta_d, q_d, command, params.observer_gain, h)
    q_d_next = saturate(q_d_next, params.rate_max)
    integral_next = integral + h * smallest_signed_angle(theta - theta_d_next)
    return -saturate(demand, stern_plane_max), ca.vertcat(theta_d_next, q_d_next, integral_next), demand


def pid_moment_autopilot(state: ca.SX, measurement: ca.SX, command, params: PidParameters, h) -> tuple[ca.SX, ca.SX]:
    """``(moment, state_next)``: one period of SIMnpsauv's 3-D ALOS pitch or yaw autopilot.

    Parameters
    ----------
    state : ``[angle_d, rate_d, integral]`` (rad, rad/s, rad s).
    measurement : ``[angle, rate]``: ``[theta, q]`` or ``[psi, r]`` (rad, rad/s).
    command : the guidance law's ``theta_ref`` or ``psi_ref`` (rad).
    params : :class:`PidParameters` (the inertia ``M_55`` or ``M_66``).
    h : sampling period (s).

    Returns
    -------
    The moment demand (N m, BODY: ``M`` positive nose up, ``N`` positive to
    starboard), with the observer's updated reference, and the next state.
    """
    integral = state[2]
    angle, rate = measurement[0], measurement[1]
    angle_d_next, rate_d_next = los_observer(state[0], state[1], command, params.observer_gain, h)
    rate_d_next = saturate(rate_d_next, params.rate_max)
    error = smallest_signed_angle(angle - angle_d_next)
    moment = -params.proportional_gain * error - params.derivative_gain * rate - params.integral_gain * integral
    return moment, ca.vertcat(angle_d_next, rate_d_next, integral + h * error)


def propeller_ramp(speed, params: PropellerParameters, h, speed_max) -> tuple[ca.SX, ca.SX]:
    """``(n, saturated)``: the ramp's propeller speed ``n[k]`` (rpm) from ``speed = n[k-1]``, and its flag.

    ``n[k] = sat(n[k-1] + sign(n_d - n[k-1]) rate h, speed_max)`` (SIMremus100.m's
    ramp), or ``n_d`` for an unlimited rate; ``saturated`` is 1.0 where the
    limit ``speed_max`` (rpm) cut it.
    """
    reach = params.ramp_rate * h
    stepped = ca.if_else(
        speed < params.command, speed + reach, ca.if_else(speed > params.command, speed - reach, speed)
    )
    moved = ca.if_else(reach < ca.inf, stepped, params.command)
    return saturate(moved, speed_max), ca.fabs(moved) > speed_max


def heading_autopilot_function(name: str = "vrpguide_heading_autopilot", rudder_max=math.radians(20.0)):
    """``casadi.Function`` ``name(x, y, command, p, h) -> (delta_r, x_next)`` of :func:`heading_autopilot`.

    ``p`` is :meth:`HeadingSmcParameters.vector` (8 entries).
    """
    params, p = HeadingSmcParameters.symbolic("p")
    x, y, command, h = ca.SX.sym("x", 3), ca.SX.sym("y", 2), ca.SX.sym("command"), ca.SX.sym("h")
    rudder, x_next, _ = heading_autopilot(x, y, command, params, h, rudder_max)
    return ca.Function(
        name,
        [x, y, command, p, h],
        [rudder, x_next],
        ["x", "y", "command", "p", "h"],
        ["delta_r", "x_next"],
        {"cse": True},
    )


def pitch_autopilot_function(name: str = "vrpguide_pitch_autopilot", stern_plane_max=math.radians(20.0)):
    """``casadi.Function`` ``name(x, y, command, p, h) -> (delta_s, x_next)`` of :func:`pitch_autopilot`.

    ``delta_s`` is the model's stern-plane input; ``p`` is :meth:`PidParameters.vector` (6 entries).
    """
    params, p = PidParameters.symbolic("p")
    x, y, command, h = ca.SX.sym("x", 3), ca.SX.sym("y", 2), ca.SX.sym("command"), ca.SX.sym("h")
    stern, x_next, _ = pitch_autopilot(x, y, command, params, h, stern_plane_max)
    return ca.Function(
        name,
        [x, y, command, p, h],
        [stern, x_next],
        ["x", "y", "command", "p", "h"],
        ["delta_s", "x_next"],
        {"cse": True},
    )


def pid_moment_function(name: str = "vrpguide_pid_moment_autopilot"):
    """``casadi.Function`` ``name(x, y, command, p, h) -> (moment, x_next)`` of :func:`pid_moment_autopilot`."""
    params, p = PidParameters.symbolic("p")
    x, y, command, h = ca.SX.sym("x", 3), ca.SX.sym("y", 2), ca.SX.sym("command"), ca.SX.sym("h")
    moment, x_next = pid_moment_autopilot(x, y, command, params, h)
    return ca.Function(
        name,
        [x, y, command, p, h],
        [moment, x_next],
        ["x", "y", "command", "p", "h"],
        ["moment", "x_next"],
        {"cse": True},
    )


def propeller_function(name: str = "vrpguide_propeller_ramp", speed_max=1525.0):
    """``casadi.Function`` ``name(x, p, h) -> (n, saturated)`` of :func:`propeller_ramp`.

    ``p`` is :meth:`PropellerParameters.vector` (2 entries: the command and the ramp rate).
    """
    params, p = PropellerParameters.symbolic("p")
    x, h = ca.SX.sym("x"), ca.SX.sym("h")
    applied, saturated = propeller_ramp(x, params, h, speed_max)
    return ca.Function(name, [x, p, h], [applied, saturated], ["x", "p", "h"], ["n", "saturated"], {"cse": True})
