"""Open-loop manoeuvres: measures against closed forms and an independent integration, Remus 100 consistency.

The synthetic vehicle is a CasADi kinematic model with constant surge speed
``U``, zero sway and heave, the first-order Nomoto yaw model
``r_dot = (K delta_r - r) / T``, ``psi_dot = r``, and a first-order pitch model
``theta_dot = (K_theta delta_s - theta) / T_theta``; NED position from
``x_dot = U cos(theta) cos(psi)``, ``y_dot = U cos(theta) sin(psi)``,
``z_dot = -U sin(theta)``.  Its closed forms, with ``Omega = K delta``:

* heading ``psi(t) = Omega (t - T (1 - exp(-t / T)))``; the heading change
  ``alpha`` is reached at ``t = T (a + 1 + W0(-exp(-(a + 1))))`` with
  ``a = alpha / (Omega T)`` (``W0``: principal Lambert W), from
  ``s - 1 + exp(-s) = a`` with ``s = t / T``;
* advance and transfer are ``int_0^t U cos psi`` and ``int_0^t U sin psi`` of that
  heading (scipy quadrature of the closed-form heading, not of the ODE);
* the steady turn has ``r = Omega`` and radius ``U / Omega`` exactly;
* ``T -> 0`` (``psi_dot = Omega``): a pure circle of radius ``R = U / Omega``
  from the execute point: advance ``R``, transfer ``R``, tactical diameter ``2 R``,
  ``t_90 = pi / (2 Omega)``, ``t_180 = pi / Omega``;
* zig-zag: with the yaw rate ``r_1`` at the reversal, ``r`` decays to zero after
  ``tau = T ln(1 + r_1 / Omega)`` and the heading gains ``T r_1 - Omega tau``
  more: the first overshoot;
* step response: ``r = Omega (1 - exp(-t / T))``: steady ``Omega``, 63.2 % at
  ``t = T``, 10-90 % rise time ``T ln 9``, no overshoot; pitch likewise, and the
  depth rate ``-U sin(theta)`` reaches 63.2 % of its steady value at
  ``t = -T_theta ln(1 - asin(c sin theta_ss) / theta_ss)``, ``c = 1 - 1/e``.
"""

import dataclasses
import io
import json
import math

import casadi as ca
import numpy as np
import pytest
from scipy import integrate, optimize, special

from vrpguide import vehicles
from vrpguide.analysis import manoeuvres

SPEED = 1.5  # U of the synthetic model (m/s)
YAW_GAIN = 0.5  # K (1/s)
YAW_TIME_CONSTANT = 2.0  # T (s)
PITCH_GAIN = 0.8  # K_theta (-)
PITCH_TIME_CONSTANT = 1.5  # T_theta (s)
H = manoeuvres.DEFAULT_STEP


def kinematic_vehicle(yaw_time_constant=YAW_TIME_CONSTANT, yaw_gain=YAW_GAIN):
    """The synthetic 12-state vehicle; ``yaw_time_constant = 0`` gives ``psi_dot = K delta_r`` directly.

    With ``T = 0`` the state ``r`` only follows ``K delta_r`` through a 1 s lag, so
    that the yaw-rate measures stay defined; it does not drive the heading.
    """
    x = ca.SX.sym("x", 12)
    ui = ca.SX.sym("ui", 3)
    current = ca.SX.sym("current", 3)
    u, r, theta, psi = x[0], x[5], x[10], x[11]
    omega = yaw_gain * ui[0]
    if yaw_time_constant > 0:
        r_dot, psi_dot = (omega - r) / yaw_time_constant, r
    else:
        r_dot, psi_dot = omega - r, omega
    theta_dot = (PITCH_GAIN * ui[1] - theta) / PITCH_TIME_CONSTANT
    xdot = ca.vertcat(
        0, 0, 0, 0, 0, r_dot, u * ca.cos(theta) * ca.cos(psi), u * ca.cos(theta) * ca.sin(psi), -u * ca.sin(theta),
        0, theta_dot, psi_dot,
    )  # fmt: skip
    speed = ca.sqrt(x[0] ** 2 + x[1] ** 2 + x[2] ** 2)
    function = ca.Function("kinematic_xdot", [x, ui, current], [xdot, speed], ["x", "ui", "current"], ["xdot", "U"])
    return manoeuvres.ManoeuvreVehicle(
        name="Nomoto", xdot=function, state_size=12, rudder_index=0, stern_plane_index=1, propeller_index=2,
        rudder_limit=math.radians(35.0), cruise_input=(0.0, 0.0, 1000.0), initial_state=_straight_state,
    )  # fmt: skip


def _straight_state(speed):
    state = np.zeros(12)
    state[0] = speed
    return state


def remus_vehicle(model=None):
    """The Remus 100 at 1200 rpm cruise (``model``: its constants, default those of MSS)."""
    remus = vehicles.get("remus100")
    if model is not None:
        remus = dataclasses.replace(remus, model=model)
    return manoeuvres.for_vehicle(remus, propeller_rpm=1200.0)


def time_to_heading(change, omega, time_constant):
    """Closed-form time at which the Nomoto heading change reaches ``change`` (rad)."""
    a = change / (omega * time_constant)
    return time_constant * (a + 1 + special.lambertw(-math.exp(-(a + 1)), 0).real)


def nomoto_heading(t, omega, time_constant):
    return omega * (t - time_constant * (1 - np.exp(-t / time_constant)))


# --- (a) the synthetic vehicle against closed forms ---------------------------------------
def test_pure_circle_geometry_for_vanishing_time_constant():
    rudder = math.radians(17.0)  # t_90 = 10.59 s: between two steps
    omega = YAW_GAIN * rudder
    radius = SPEED / omega
    result = manoeuvres.turning_circle(kinematic_vehicle(0.0), rudder_deg=17.0, speed=SPEED)
    # heading linear in time: the interpolated crossing times are exact, not snapped to a step
    assert abs(math.pi / 2 / omega / H - round(math.pi / 2 / omega / H)) > 0.1
    assert result["time_to_90_deg_s"] == pytest.approx(math.pi / 2 / omega, abs=1e-9)
    assert result["time_to_180_deg_s"] == pytest.approx(math.pi / omega, abs=1e-9)
    # positions interpolated linearly on the circle: error <= h^2 / 8 * U * Omega (the chord's sagitta), + 20 %
    bound = 1.2 * H**2 / 8 * SPEED * omega
    assert result["advance_m"] == pytest.approx(radius, abs=bound)
    assert result["transfer_m"] == pytest.approx(radius, abs=bound)
    assert result["tactical_diameter_m"] == pytest.approx(2 * radius, abs=bound)
    assert result["steady_turning_radius_m"] == pytest.approx(radius, rel=1e-7)
    assert result["steady_turning_diameter_m"] == pytest.approx(2 * radius, rel=1e-7)
    assert result["steady_radius_from_yaw_rate_m"] == pytest.approx(radius, rel=1e-7)
    assert result["steady_turn_rate_deg_s"] == pytest.approx(math.degrees(omega), rel=1e-7)
    assert result["speed_loss_percent"] == pytest.approx(0.0, abs=1e-9)
    assert result["steady_drift_angle_deg"] == pytest.approx(0.0, abs=1e-12)


def test_nomoto_turning_circle_against_closed_form():
    rudder = math.radians(20.0)
    omega = YAW_GAIN * rudder
    result = manoeuvres.turning_circle(kinematic_vehicle(), rudder_deg=20.0, speed=SPEED)
    t90 = time_to_heading(math.pi / 2, omega, YAW_TIME_CONSTANT)
    t180 = time_to_heading(math.pi, omega, YAW_TIME_CONSTANT)
    # the closed-form heading of t90 is 90 deg (checks the Lambert-W root itself)
    assert nomoto_heading(t90, omega, YAW_TIME_CONSTANT) == pytest.approx(math.pi / 2, abs=1e-12)

    def along(t):
        return integrate.quad(lambda s: SPEED * math.cos(nomoto_heading(s, omega, YAW_TIME_CONSTANT)), 0, t,
                              epsabs=1e-13, epsrel=1e-13)[0]  # fmt: skip

    def across(t):
        return integrate.quad(lambda s: SPEED * math.sin(nomoto_heading(s, omega, YAW_TIME_CONSTANT)), 0, t,
                              epsabs=1e-13, epsrel=1e-13)[0]  # fmt: skip

    # linear interpolation between steps: position error <= h^2 / 8 * U * Omega (~1e-4 m here)
    bound = 2 * H**2 / 8 * SPEED * omega
    assert result["time_to_90_deg_s"] == pytest.approx(t90, abs=1e-5)
    assert result["time_to_180_deg_s"] == pytest.approx(t180, abs=1e-5)
    assert result["advance_m"] == pytest.approx(along(t90), abs=bound)
    assert result["transfer_m"] == pytest.approx(across(t90), abs=bound)
    assert result["tactical_diameter_m"] == pytest.approx(across(t180), abs=bound)
    # the lag T makes the turn start later and wider than the pure circle of the same radius
    radius = SPEED / omega
    assert result["advance_m"] > radius and result["tactical_diameter_m"] > 2 * radius
    assert result["steady_turning_radius_m"] == pytest.approx(radius, rel=1e-7)
    assert result["steady_radius_from_yaw_rate_m"] == pytest.approx(radius, rel=1e-7)
    assert result["steady_yaw_rate_deg_s"] == pytest.approx(math.degrees(omega), rel=1e-7)
    assert result["steady_circle_fit_rms_m"] < 1e-6


def test_port_turn_mirrors_the_starboard_turn():
    starboard = manoeuvres.turning_circle(kinematic_vehicle(), rudder_deg=15.0, speed=SPEED)
    port = manoeuvres.turning_circle(kinematic_vehicle(), rudder_deg=-15.0, speed=SPEED)
    assert starboard["turn_direction"] == 1.0 and port["turn_direction"] == -1.0
    for key in ("advance_m", "transfer_m", "tactical_diameter_m", "time_to_90_deg_s", "steady_turning_radius_m"):
        assert port[key] == pytest.approx(starboard[key], rel=1e-10)
    assert port.state[-1, 7] < 0 < starboard.state[-1, 7]  # east position: to port is west


def nomoto_zigzag_reference(rudder, switch, reversals=3):
    """Zig-zag of the Nomoto model by scipy (DOP853, exact event switching); reversal and peak times, peaks."""
    omega = YAW_GAIN * rudder
    t0, y0, sigma = 0.0, np.array([0.0, 0.0]), 1.0
    reversal_times, peaks = [], []
    for _ in range(reversals):

        def rhs(t, y, sigma=sigma):
            return [(sigma * omega - y[0]) / YAW_TIME_CONSTANT, y[0]]

        def reversal(t, y, sigma=sigma):
            return sigma * y[1] - switch

        def peak(t, y):
            return y[0]

        reversal.terminal, reversal.direction = True, 1.0
        solution = integrate.solve_ivp(
            rhs, (t0, t0 + 200.0), y0, method="DOP853", rtol=1e-12, atol=1e-14, events=[reversal, peak]
        )
        peaks += [(t, y[1]) for t, y in zip(solution.t_events[1], solution.y_events[1]) if t > t0 + 1e-9]
        if not solution.t_events[0].size:
            break
        t0, y0, sigma = solution.t_events[0][0], solution.y_events[0][0], -sigma
        reversal_times.append(t0)
    return np.array(reversal_times), peaks


def test_nomoto_zigzag_against_closed_form_and_scipy():
    rudder, switch = math.radians(10.0), math.radians(10.0)
    omega = YAW_GAIN * rudder
    result = manoeuvres.zigzag(kinematic_vehicle(), rudder_deg=10.0, heading_deg=10.0, speed=SPEED)
    # closed form of the first swing
    t1 = time_to_heading(switch, omega, YAW_TIME_CONSTANT)
    r1 = omega * (1 - math.exp(-t1 / YAW_TIME_CONSTANT))
    check = YAW_TIME_CONSTANT * math.log(1 + r1 / omega)
    first_overshoot = YAW_TIME_CONSTANT * r1 - omega * check
    assert result["initial_turning_time_s"] == pytest.approx(t1, abs=1e-4)
    assert result["time_to_first_rudder_reversal_s"] == pytest.approx(t1, abs=1e-4)
    assert result["first_overshoot_deg"] == pytest.approx(math.degrees(first_overshoot), abs=1e-3)
    assert result["first_overshoot_time_s"] == pytest.approx(t1 + check, abs=2e-3)
    assert result["first_time_to_check_yaw_s"] == pytest.approx(check, abs=2e-3)
    # independent fine integration with exact event switching
    reversal_times, peaks = nomoto_zigzag_reference(rudder, switch)
    assert reversal_times.size == 3 and len(peaks) >= 2
    assert reversal_times[0] == pytest.approx(t1, abs=1e-9)  # the reference agrees with the closed form
    assert peaks[0][1] - switch == pytest.approx(first_overshoot, abs=1e-9)
    assert np.allclose(result.marks["reversal_times_s"][:3], reversal_times, atol=2e-4)
    assert result["second_overshoot_deg"] == pytest.approx(math.degrees(-peaks[1][1] - switch), abs=1e-3)
    assert result["second_overshoot_time_s"] == pytest.approx(peaks[1][0], abs=2e-3)
    assert result["period_s"] == pytest.approx(reversal_times[2] - reversal_times[0], abs=2e-4)
    # the rudder follows the reversals: +delta, then -delta after the first
    column = result.inputs[:, 0]
    first = math.ceil(reversal_times[0] / H)
    assert np.all(column[: first - 1] == rudder) and column[first + 1] == -rudder


def test_nomoto_rudder_step_response():
    rudder = math.radians(5.0)
    result = manoeuvres.step_response(kinematic_vehicle(), "rudder", amplitude_deg=5.0, speed=SPEED, duration=40.0)
    assert result["steady_yaw_rate_deg_s"] == pytest.approx(math.degrees(YAW_GAIN * rudder), rel=1e-6)
    assert result["yaw_rate_gain_1_s"] == pytest.approx(YAW_GAIN, rel=1e-6)
    # linear interpolation of an exponential: time error <= h^2 / (8 T)
    assert result["yaw_rate_time_constant_s"] == pytest.approx(YAW_TIME_CONSTANT, abs=H**2 / YAW_TIME_CONSTANT)
    assert result["yaw_rate_rise_time_s"] == pytest.approx(YAW_TIME_CONSTANT * math.log(9), abs=H**2)
    assert result["yaw_rate_overshoot_percent"] == pytest.approx(0.0, abs=1e-6)


def test_nomoto_stern_plane_step_response():
    plane = math.radians(10.0)
    theta = PITCH_GAIN * plane
    result = manoeuvres.step_response(
        kinematic_vehicle(), "stern_plane", amplitude_deg=10.0, speed=SPEED, duration=30.0
    )
    assert result["steady_pitch_deg"] == pytest.approx(math.degrees(theta), rel=1e-6)
    assert result["pitch_gain"] == pytest.approx(PITCH_GAIN, rel=1e-6)
    assert result["pitch_time_constant_s"] == pytest.approx(PITCH_TIME_CONSTANT, abs=H**2 / PITCH_TIME_CONSTANT)
    assert result["steady_depth_rate_m_s"] == pytest.approx(-SPEED * math.sin(theta), rel=1e-6)
    level = manoeuvres.TIME_CONSTANT_LEVEL
    depth_tau = -PITCH_TIME_CONSTANT * math.log(1 - math.asin(level * math.sin(theta)) / theta)
    assert result["depth_rate_time_constant_s"] == pytest.approx(depth_tau, abs=H**2 / PITCH_TIME_CONSTANT)
    assert result["final_depth_change_m"] < 0  # nose up: the vehicle rises


def test_rk4_is_fourth_order_on_the_smooth_model():
    """States at the run's end for h, h/2, h/4: the observed order log2(e1 / e2) of classical RK4 is 4."""
    ends = [
        manoeuvres.turning_circle(kinematic_vehicle(), 20.0, speed=SPEED, duration=80.0, step=h).state[-1]
        for h in (0.2, 0.1, 0.05)
    ]
    first, second = np.abs(ends[0] - ends[1]).max(), np.abs(ends[1] - ends[2]).max()
    assert second > 0
    assert 3.7 < math.log2(first / second) < 4.3


def test_steady_approach_of_the_synthetic_model():
    """Without a speed the test starts from the steady straight run from ``initial_state(1 m/s)``."""
    result = manoeuvres.turning_circle(kinematic_vehicle(0.0), rudder_deg=20.0)
    radius = manoeuvres.APPROACH_START_SPEED / (YAW_GAIN * math.radians(20.0))
    assert result["approach_speed_m_s"] == pytest.approx(manoeuvres.APPROACH_START_SPEED, rel=1e-12)
    assert result["tactical_diameter_m"] == pytest.approx(2 * radius, rel=1e-7)


ACTUATOR_TIME_CONSTANT = 0.5  # T_a of the rudder servo of the 13-state model (s)


def actuated_vehicle():
    """The synthetic model with a rudder servo state and five inputs, laid out like a vehicle with bow planes.

    State: the 12 of the kinematic model, then the rudder angle ``delta_a`` with
    ``delta_a_dot = (delta_c - delta_a) / T_a``, which drives the Nomoto yaw.
    Inputs: ``[delta_c, delta_s, bow plane 1, bow plane 2, n]`` (rad, rad, rad, rad, rpm).
    """
    x = ca.SX.sym("x", 13)
    ui = ca.SX.sym("ui", 5)
    current = ca.SX.sym("current", 3)
    base = kinematic_vehicle().xdot
    xdot, speed = base(x[:12], ca.vertcat(x[12], ui[1], ui[4]), current)
    xdot = ca.vertcat(xdot, (ui[0] - x[12]) / ACTUATOR_TIME_CONSTANT)
    function = ca.Function("actuated_xdot", [x, ui, current], [xdot, speed], ["x", "ui", "current"], ["xdot", "U"])
    return manoeuvres.ManoeuvreVehicle(
        name="Nomoto with rudder servo", xdot=function, state_size=13, rudder_index=0, stern_plane_index=1,
        propeller_index=4, rudder_limit=math.radians(35.0), cruise_input=(0.0, 0.0, 0.0, 0.0, 1500.0),
        initial_state=lambda speed: np.r_[_straight_state(speed), 0.0],
    )  # fmt: skip


def test_vehicle_with_actuator_state_and_five_inputs():
    """Two lags: psi = Omega (t - (T + T_a) + (T^2 e^(-t/T) - T_a^2 e^(-t/T_a)) / (T - T_a))."""
    omega = YAW_GAIN * math.radians(20.0)
    tau, servo = YAW_TIME_CONSTANT, ACTUATOR_TIME_CONSTANT

    def heading(t):
        return omega * (
            t - (tau + servo) + (tau**2 * math.exp(-t / tau) - servo**2 * math.exp(-t / servo)) / (tau - servo)
        )

    t90 = optimize.brentq(lambda t: heading(t) - math.pi / 2, 1.0, 100.0, xtol=1e-14)
    result = manoeuvres.turning_circle(actuated_vehicle(), rudder_deg=20.0)  # steady approach of 13 states
    assert result["time_to_90_deg_s"] == pytest.approx(t90, abs=1e-5)
    assert result["steady_turning_radius_m"] == pytest.approx(manoeuvres.APPROACH_START_SPEED / omega, rel=1e-7)
    assert result.state.shape[1] == 13 and result.inputs.shape[1] == 5
    zigzag = manoeuvres.zigzag(actuated_vehicle(), rudder_deg=10.0, heading_deg=10.0)
    change = np.degrees(zigzag.state[:, 11])
    for k, t in enumerate(zigzag.marks["reversal_times_s"][:3]):
        assert np.interp(t, zigzag.time, change) == pytest.approx(10.0 * (-1) ** k, abs=1e-3)
    # the servo lag makes the overshoot larger than without it
    plain = manoeuvres.zigzag(kinematic_vehicle(), rudder_deg=10.0, heading_deg=10.0)
    assert zigzag["first_overshoot_deg"] > plain["first_overshoot_deg"]


# --- the record, figures and argument checks ------------------------------------------------
UNIT_SUFFIXES = ("_m", "_s", "_deg", "_deg_s", "_m_s", "_percent", "_1_s")
DIMENSIONLESS = ("turn_direction", "pitch_gain")


def test_record_is_frozen_json_ready_and_keys_carry_units():
    vehicle = kinematic_vehicle()
    results = [
        manoeuvres.turning_circle(vehicle, 20.0, speed=SPEED),
        manoeuvres.zigzag(vehicle, 10.0, 10.0, speed=SPEED),
        manoeuvres.step_response(vehicle, "rudder", 5.0, speed=SPEED),
        manoeuvres.step_response(vehicle, "stern_plane", 5.0, speed=SPEED),
    ]
    for result in results:
        text = json.dumps(result.to_dict())
        assert json.loads(text)["measures"] == dict(result)
        for key, value in result.items():
            assert key.endswith(UNIT_SUFFIXES) or key in DIMENSIONLESS, key
            assert math.isfinite(value), key
        with pytest.raises(TypeError):
            result.measures["advance_m"] = 0.0
        with pytest.raises(ValueError):
            result.state[0, 0] = 0.0
        with pytest.raises(dataclasses.FrozenInstanceError):
            result.time = None
        assert result.time.shape[0] == result.state.shape[0] == result.inputs.shape[0] == result.speed.shape[0]
        assert result.timing["steps"] == result.time.shape[0] - 1


def _png(figure):
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=60)
    return buffer.getvalue()


def test_figures_render_with_labelled_axes():
    vehicle = kinematic_vehicle()
    turn = manoeuvres.turning_circle(vehicle, 20.0, speed=SPEED)
    figures = [
        manoeuvres.turning_circle_figure(turn),
        manoeuvres.zigzag_figure(manoeuvres.zigzag(vehicle, 10.0, 10.0, speed=SPEED)),
        manoeuvres.step_response_figure(manoeuvres.step_response(vehicle, "rudder", 5.0, speed=SPEED)),
        manoeuvres.step_response_figure(manoeuvres.step_response(vehicle, "stern_plane", 5.0, speed=SPEED)),
    ]
    for figure in figures:
        assert _png(figure).startswith(b"\x89PNG")
        plotted = [ax for ax in figure.axes if ax.axison]
        assert plotted and all(ax.get_ylabel() for ax in plotted)
        assert plotted[-1].get_xlabel()
    track = figures[0].axes[0]
    assert track.get_aspect() == 1.0
    with pytest.raises(ValueError, match="turning_circle"):
        manoeuvres.turning_circle_figure(manoeuvres.step_response(vehicle, "rudder", 5.0, speed=SPEED))


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda v: manoeuvres.turning_circle(v, rudder_deg=40.0), "rudder_deg"),
        (lambda v: manoeuvres.turning_circle(v, rudder_deg=0.0), "rudder_deg"),
        (lambda v: manoeuvres.turning_circle(v, 20.0, speed=SPEED, duration=20.0), "duration"),
        (lambda v: manoeuvres.turning_circle(v, 20.0, step=0.0), "step"),
        (lambda v: manoeuvres.turning_circle(v, 20.0, speed=-1.0), "speed"),
        (lambda v: manoeuvres.turning_circle(v, 20.0, propeller_rpm=0.0), "propeller_rpm"),
        (lambda v: manoeuvres.turning_circle(v, 20.0, stern_plane_deg=50.0), "stern_plane_deg"),
        (lambda v: manoeuvres.zigzag(v, 10.0, heading_deg=0.0), "heading_deg"),
        (lambda v: manoeuvres.zigzag(v, 10.0, 10.0, speed=SPEED, max_duration=5.0), "max_duration"),
        (lambda v: manoeuvres.step_response(v, "bow_plane"), "input"),
        (lambda v: manoeuvres.step_response(v, "stern_plane", 30.0, stern_plane_deg=10.0), "amplitude_deg"),
    ],
)
def test_bad_arguments_raise_value_errors_naming_the_field(call, match):
    with pytest.raises(ValueError, match=match):
        call(kinematic_vehicle())


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda v: manoeuvres.step_response(v, "rudder", duration=1e9), r"^duration must be .* \(0.0, 250000.0\] s"),
        (lambda v: manoeuvres.step_response(v, "rudder", duration=2e5, step=0.01), r"\(0.0, 50000.0\] s"),
        (lambda v: manoeuvres.zigzag(v, max_duration=1e9), r"^max_duration must be .* \(5000000 steps of 0.05 s\)"),
    ],
)
def test_a_run_is_at_most_five_million_steps_as_a_simulation(call, match):
    """The cap of a simulation (5,000,000 steps of the step h): a longer run would hold gigabytes of states."""
    with pytest.raises(ValueError, match=match):
        call(kinematic_vehicle())


def test_a_step_duration_beyond_the_cap_is_a_one_line_cli_error(capsys):
    from vrpguide import cli

    assert cli.main(["manoeuvre", "step", "--duration", "1e9"]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and "duration must be" in error and "5000000 steps" in error


def test_vehicle_description_is_checked():
    good = kinematic_vehicle()
    with pytest.raises(ValueError, match="state_size"):
        dataclasses.replace(good, state_size=13)
    with pytest.raises(ValueError, match="must differ"):
        dataclasses.replace(good, stern_plane_index=0)
    with pytest.raises(ValueError, match="propeller_index"):
        dataclasses.replace(good, propeller_index=3)
    with pytest.raises(ValueError, match="cruise_input"):
        dataclasses.replace(good, cruise_input=(0.0, 0.0))
    with pytest.raises(ValueError, match="rudder_limit"):
        dataclasses.replace(good, rudder_limit=0.0)


def test_a_rudder_without_effect_is_reported():
    still = kinematic_vehicle(yaw_gain=0.0)
    with pytest.raises(ValueError, match="does not change the heading"):
        manoeuvres.zigzag(still, 10.0, 10.0, speed=SPEED)
    with pytest.raises(ValueError, match="heading changed by only 0.0 deg"):
        manoeuvres.turning_circle(still, 20.0, speed=SPEED, duration=60.0)


# --- (b) Remus 100 ----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def remus_turns():
    vehicle = remus_vehicle()
    return {sign: manoeuvres.turning_circle(vehicle, rudder_deg=sign * 20.0, propeller_rpm=1200.0) for sign in (1, -1)}


def test_remus_turning_circle_is_physically_consistent(remus_turns):
    turn = remus_turns[1]
    for key, value in turn.items():
        assert math.isfinite(value), key
    assert turn["turn_direction"] == 1.0
    assert 0 < turn["transfer_m"] < turn["tactical_diameter_m"]
    assert turn["advance_m"] > 0 and turn["time_to_180_deg_s"] > turn["time_to_90_deg_s"] > 0
    # the steady circle against U / r at the end of the run
    end_radius = turn.speed[-1] / abs(turn.state[-1, 5])
    assert turn["steady_turning_radius_m"] == pytest.approx(end_radius, rel=0.01)
    assert turn["steady_radius_from_yaw_rate_m"] == pytest.approx(end_radius, rel=0.01)
    assert turn["steady_turning_diameter_m"] == pytest.approx(turn["tactical_diameter_m"], rel=0.1)
    assert turn["steady_circle_fit_rms_m"] < 1e-3 * turn["steady_turning_radius_m"]  # the last turn is steady
    # rudder and hull drag slow the vehicle; the bow points into the turn (sway away from it)
    assert 0 < turn["speed_loss_percent"] < 50
    assert turn["steady_drift_angle_deg"] < 0 and np.all(turn.state[-100:, 1] < 0)
    assert turn["approach_speed_m_s"] == pytest.approx(turn.speed[0]) and turn.speed[0] > 1.0


def test_remus_turning_circle_is_symmetric(remus_turns):
    starboard, port = remus_turns[1], remus_turns[-1]
    assert port["turn_direction"] == -1.0
    for key in (
        "advance_m", "transfer_m", "tactical_diameter_m", "time_to_90_deg_s", "time_to_180_deg_s",
        "steady_turning_radius_m", "steady_speed_m_s",
    ):  # fmt: skip
        assert port[key] == pytest.approx(starboard[key], rel=0.01), key
    assert port["steady_yaw_rate_deg_s"] == pytest.approx(-starboard["steady_yaw_rate_deg_s"], rel=0.01)


def _relative_differences(vehicle, keys):
    coarse = manoeuvres.turning_circle(vehicle, rudder_deg=20.0, step=H)
    fine = manoeuvres.turning_circle(vehicle, rudder_deg=20.0, step=H / 2)
    return {key: abs(coarse[key] - fine[key]) / abs(fine[key]) for key in keys}


def test_remus_step_halving():
    """h and h/2 agree to the order expected.

    The Remus 100's right-hand side jumps once in a turn: the cross-flow drag
    coefficient switches from the sub- to the supercritical aspect-ratio factor
    at Re = 2e5 (cross-flow speed 0.125 m/s).  A jump inside one step costs RK4
    a local error O(h), so the transient measures converge to first order with a
    small constant: ~5e-5 relative at h = 0.05 s (an Euler integrator would be
    off by ~1e-2).  The steady circle does not depend on the transient and
    agrees to round-off; with the jump removed the transient measures agree
    more than ten times better (what is left is the O(h^2) interpolation).
    """
    transient = ("advance_m", "transfer_m", "tactical_diameter_m", "time_to_90_deg_s", "time_to_180_deg_s")
    stock = _relative_differences(remus_vehicle(), (*transient, "steady_turning_radius_m", "steady_speed_m_s"))
    for key in transient:
        assert stock[key] < 2e-4, key
    assert stock["steady_turning_radius_m"] < 1e-9 and stock["steady_speed_m_s"] < 1e-9
    params = vehicles.get("remus100").model
    smooth = dataclasses.replace(params, kappa_supercritical=params.kappa_subcritical)
    without_jump = _relative_differences(remus_vehicle(smooth), transient)
    assert without_jump["time_to_90_deg_s"] < stock["time_to_90_deg_s"] / 10
    assert without_jump["advance_m"] < stock["advance_m"] / 5


def test_remus_zigzag_and_steps_are_consistent():
    vehicle = remus_vehicle()
    for rudder in (20.0, 10.0):
        result = manoeuvres.zigzag(vehicle, rudder_deg=rudder, heading_deg=rudder)
        assert result["first_overshoot_deg"] > 0 and result["second_overshoot_deg"] > 0
        assert result["first_overshoot_time_s"] > result["time_to_first_rudder_reversal_s"]
        assert result["period_s"] > 2 * result["initial_turning_time_s"]
        # the heading at each reversal is the switching angle
        change = np.degrees(result.state[:, 11] - result.state[0, 11])
        for k, t in enumerate(result.marks["reversal_times_s"][:3]):
            assert np.interp(t, result.time, change) == pytest.approx(rudder * (-1) ** k, abs=0.05)
    rudder_step = manoeuvres.step_response(vehicle, "rudder", amplitude_deg=5.0)
    assert rudder_step["steady_yaw_rate_deg_s"] > 0 and rudder_step["yaw_rate_end_variation_percent"] < 0.1
    plane_step = manoeuvres.step_response(vehicle, "stern_plane", amplitude_deg=5.0)
    # positive stern plane pitches the nose down and the vehicle dives (NED depth grows)
    assert plane_step["steady_pitch_deg"] < 0 < plane_step["steady_depth_rate_m_s"]
    assert plane_step["final_depth_change_m"] > 0


# --- (c) a vrpguide Vehicle as a ManoeuvreVehicle --------------------------------------------------
@pytest.mark.parametrize("name", ["remus100", "npsauv"])
def test_the_adapter_takes_indices_limits_and_model_of_the_vehicle(name, rng):
    vehicle = vehicles.get(name)
    adapted = manoeuvres.for_vehicle(vehicle)
    inputs = vehicle.input_layout
    assert (adapted.rudder_index, adapted.stern_plane_index, adapted.propeller_index) == (
        vehicle.rudder_index, vehicle.stern_plane_index, vehicle.propeller_index,
    )  # fmt: skip
    assert adapted.rudder_limit == inputs.fields[vehicle.rudder_index].high[0] == math.radians(20.0)
    assert adapted.plane_limit == inputs.fields[vehicle.stern_plane_index].high[0]
    limit = inputs.fields[vehicle.propeller_index].high[0]
    assert adapted.propeller_limit == limit
    cruise = np.zeros(inputs.size)
    cruise[vehicle.propeller_index] = manoeuvres.CRUISE_PROPELLER_FRACTION * limit
    assert adapted.cruise_input == tuple(cruise) and adapted.state_size == vehicle.state_layout.size
    start = adapted.state_at(1.5)
    assert start[0] == 1.5 and not np.any(start[1:12])
    if vehicle.actuator_states:  # the actuators start at the cruise input
        np.testing.assert_array_equal(start[12:], cruise)
    x = start + np.r_[rng.normal(0, 0.05, 12), np.zeros(start.size - 12)]
    ui = cruise + np.r_[rng.normal(0, 0.05, inputs.size - 1), 0.0]
    xdot, _ = vehicle.evaluate_xdot(x, ui)
    np.testing.assert_allclose(np.array(adapted.xdot(x, ui, np.zeros(3))[0]).ravel(), xdot, rtol=1e-12, atol=1e-12)


def test_the_adapter_checks_its_arguments():
    remus = vehicles.get("remus100")
    with pytest.raises(ValueError, match="give propeller_rpm or speed, not both"):
        manoeuvres.for_vehicle(remus, propeller_rpm=1000.0, speed=1.5)
    with pytest.raises(ValueError, match=r"propeller_rpm must be a finite number in \(0.0, 1525.0\] rpm"):
        manoeuvres.for_vehicle(remus, propeller_rpm=2000.0)
    with pytest.raises(ValueError, match="speed 4.0 m/s needs more than the propeller limit of 1525.0 rpm"):
        manoeuvres.for_vehicle(remus, speed=4.0)


@pytest.mark.parametrize("name, speed", [("remus100", 1.5), ("npsauv", 1.2)])
def test_cruise_rpm_holds_the_speed_in_an_independent_integration(name, speed):
    """scipy's LSODA from 1 m/s at the rpm found settles at the asked speed (an integrator other than RK4)."""
    vehicle = vehicles.get(name)
    adapted = manoeuvres.for_vehicle(vehicle, speed=speed)
    rpm = adapted.cruise_input[vehicle.propeller_index]
    assert 0 < rpm < adapted.propeller_limit
    model = vehicle.xdot_function()
    ui = np.array(adapted.cruise_input)

    def rate(_, x):
        return np.array(model(x, ui, np.zeros(3))[0]).ravel()

    run = integrate.solve_ivp(rate, (0.0, 600.0), adapted.state_at(1.0), method="LSODA", rtol=1e-9, atol=1e-9)
    assert run.success
    assert float(model(run.y[:, -1], ui, np.zeros(3))[1]) == pytest.approx(speed, rel=5e-4)
