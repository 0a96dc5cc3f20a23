"""Sideslip compensation: the VRP moves as lambda_1 for any sway, the inner loop is exact with the unactuated
accelerations solved in, the loop's velocity errors decay at the rate K, and the scenario field and metrics."""

import casadi as ca
import numpy as np
import pytest
from closed_form import rk4

from vrpguide import kinematics, vehicles
from vrpguide.guidance import mission, sideslip
from vrpguide.loop import autopilot, inner_loop, settings
from vrpguide.native import registry
from vrpguide.simulation import metrics, scenario, simulate

VEHICLES = ("remus100", "npsauv")


def _rotation(pose):
    """R = Rz(psi) Ry(theta) Rx(phi), BODY to NED, written out (independent of the package)."""
    phi, theta, psi = pose[3:6]
    c, s = np.cos, np.sin
    rx = np.array([[1, 0, 0], [0, c(phi), -s(phi)], [0, s(phi), c(phi)]])
    ry = np.array([[c(theta), 0, s(theta)], [0, 1, 0], [-s(theta), 0, c(theta)]])
    rz = np.array([[c(psi), -s(psi), 0], [s(psi), c(psi), 0], [0, 0, 1]])
    return rz @ ry @ rx


def _random_state(vehicle, rng):
    """A cruising state with sway, heave and roll rates of the size turns and currents give, near leg 0."""
    nu = np.r_[rng.uniform(1.2, 2.0), rng.uniform(-0.3, 0.3, 2), rng.uniform(-0.05, 0.05, 3)]
    pose = np.r_[rng.normal(0.0, 3.0, 3) + [40.0, 0.0, 10.0], rng.uniform(-0.2, 0.2, 2), rng.uniform(-np.pi, np.pi)]
    actuators = None
    if vehicle.actuator_states:
        actuators = np.zeros(vehicle.input_size)
        actuators[vehicle.propeller_index] = 1200.0
    controller = np.r_[rng.uniform(30.0, 50.0), rng.normal(0.0, 2.0, 3)]
    return vehicle.state(nu, pose, actuators), controller


def _guidance_outputs(function, x, p, leg):
    return {name: np.array(value).ravel() for name, value in function(x=x, p=p, leg=leg).items()}


@pytest.mark.parametrize("name", VEHICLES)
def test_the_compensated_command_moves_the_vrp_as_lambda1_for_any_sway(name, rng):
    """R (T_E nu_c)[1:3] = lambda_1 with nu_c's unactuated part the measured one (the registry's Function);
    the paper's command misses it by the sway, heave and roll velocities' share."""
    vehicle = vehicles.get(name)
    case = scenario.builtin("paper-current").replace(vehicle=vehicle, initial_actuators=None)
    p, leg = case.settings.pack(vehicle, case.path.acceptance_radius), case.path.leg(0)
    built = registry.functions(vehicle)
    compensated = built[f"{registry.prefix(vehicle)}_vrp_sideslip_guidance"]
    paper = built[f"{registry.prefix(vehicle)}_guidance"]
    t_e = np.array(ca.DM(kinematics.vrp_transform(list(case.settings.vrp))))
    worst, paper_misses = 0.0, []
    for _ in range(100):
        y, controller = _random_state(vehicle, rng)
        x = np.r_[y, controller]
        rotation = _rotation(y[6:12])
        for function, residuals in ((compensated, None), (paper, paper_misses)):
            g = _guidance_outputs(function, x, p, leg)
            moving = g["velocity"].copy()  # the actuated DOFs track the command; the others are the vehicle's
            moving[[1, 2, 3]] = y[[1, 2, 3]]
            vrp_velocity = rotation @ (t_e @ moving)[0:3]
            miss = np.abs(vrp_velocity - g["lambda1"]).max()
            if residuals is None:
                worst = max(worst, miss)
                np.testing.assert_array_equal(g["velocity"][[1, 2, 3]], y[[1, 2, 3]])  # nu_c,U = nu_U
            else:
                residuals.append(miss)
    assert worst < 1e-12, worst
    assert np.median(paper_misses) > 0.05  # m/s: the sway and heave the paper's command ignores


def test_the_sensitivity_is_the_derivative_of_the_command(rng):
    """D = -B^-1 T_E[C, U] (closed form) against AD of the compensated command with respect to v, w, p."""
    vehicle = vehicles.get("remus100")
    for _ in range(5):
        vrp = np.r_[rng.uniform(0.5, 3.0), rng.normal(0.0, 0.2, 2)]
        rotation, lambda1, nu = ca.SX.sym("R", 3, 3), ca.SX.sym("lambda1", 3), ca.SX.sym("nu", 6)
        command = sideslip.compensated_velocity(rotation, lambda1, vrp, nu, vehicle.actuated_dofs)
        actuated, unactuated = list(vehicle.applied_dofs), sideslip.unactuated_dofs(vehicle.actuated_dofs)
        jacobian = ca.jacobian(command[actuated], nu[unactuated])
        by_ad = np.array(ca.DM(ca.evalf(jacobian)))
        closed = np.array(ca.DM(sideslip.unactuated_sensitivity(vrp, vehicle.actuated_dofs)))
        np.testing.assert_allclose(closed, by_ad, rtol=1e-14, atol=1e-15)
        eps_x, eps_y, eps_z = vrp
        # Rows u, q, r; columns v, w, p: q = w / eps_x, r = -v / eps_x, u from the roll and pitch terms.
        np.testing.assert_allclose(closed[1], [0.0, 1 / eps_x, eps_y / eps_x], rtol=1e-14)
        np.testing.assert_allclose(closed[2], [-1 / eps_x, 0.0, eps_z / eps_x], rtol=1e-14)


def _settled_actuators(pilot, controller, y, p, leg, vehicle):
    """Actuator states equal to the commands they produce (the NPS AUV's actuators are states)."""
    if not vehicle.actuator_states:
        return y
    for _ in range(40):
        commands = np.array(pilot(controller, y, p, leg)[0]).ravel()
        if np.abs(commands - y[12:]).max() < 1e-10:
            return y
        y = y.copy()
        y[12:] = commands
    raise AssertionError("the allocation's fixed point was not reached")


@pytest.mark.parametrize("name", VEHICLES)
def test_the_inner_loop_solves_the_unactuated_accelerations_in(name, rng):
    """On the nominal model (zero current): nu_dot_A = g_A + D nu_dot_U and nu_dot_U is the solved one, to
    rounding; holding nu_U (no D nu_dot_U) misses nu_dot_A by far more."""
    vehicle = vehicles.get(name)
    layout = settings.parameter_layout(vehicle)
    base = scenario.builtin("npsauv-survey" if name == "npsauv" else "paper-current")
    p, leg = base.settings.pack(vehicle, base.path.acceptance_radius), base.path.leg(2)
    pilot = autopilot.autopilot_function(vehicle, layout, sideslip_compensation=True)
    plant = vehicle.xdot_function()
    gains = np.array(base.settings.inner_gains)
    fields_of = autopilot.log_layout(vehicle).split
    start, end = np.array(leg[0:3]), np.array(leg[3:6])
    direction = (end - start) / np.linalg.norm(end - start)
    actuated, unactuated = list(vehicle.applied_dofs), sideslip.unactuated_dofs(vehicle.actuated_dofs)
    sensitivity = np.array(ca.DM(sideslip.unactuated_sensitivity(list(base.settings.vrp), vehicle.actuated_dofs)))
    checked, errors, unactuated_errors, held_errors = 0, [], [], []
    for _ in range(60):
        along = rng.uniform(20.0, 60.0)
        position = start + along * direction + rng.normal(0.0, 0.3, 3)
        heading = np.arctan2(direction[1], direction[0]) + rng.normal(0.0, 0.03)
        nu = np.r_[rng.uniform(1.45, 1.55), rng.normal(0.0, 0.05, 2), rng.normal(0.0, 0.005, 3)]
        pose = np.r_[position, rng.normal(0.0, 0.02, 2), heading]
        actuators = np.zeros(vehicle.input_size)
        actuators[vehicle.propeller_index] = 1200.0
        y = vehicle.state(nu, pose, actuators)
        controller = np.r_[along + base.settings.vrp[0] + rng.normal(0.0, 0.2), np.zeros(3)]
        y = _settled_actuators(pilot, controller, y, p, leg, vehicle)
        ui, _, _, _, log = (np.array(v).ravel() for v in pilot(controller, y, p, leg))
        fields = fields_of(log)
        if fields["saturated"].any():
            continue
        checked += 1
        velocity, rate = fields["velocity_command"], fields["velocity_command_rate"]
        achieved = np.array(plant(y, ui if not vehicle.actuator_states else y[12:], np.zeros(3))[0]).ravel()[0:6]
        target = rate + gains * (velocity - y[0:6])  # the whole nu_c_dot: D nu_dot_U included
        errors.append(np.abs(achieved[actuated] - target[actuated]).max())
        unactuated_errors.append(np.abs(achieved[unactuated] - rate[unactuated]).max())
        held = target[actuated] - sensitivity @ rate[unactuated]  # the target had nu_U been held
        held_errors.append(np.abs(achieved[actuated] - held).max())
    assert checked >= 30
    assert max(errors) < 1e-10, max(errors)
    assert max(unactuated_errors) < 1e-10, max(unactuated_errors)
    assert min(held_errors) > 1e4 * max(errors), (min(held_errors), max(errors))


def test_the_velocity_errors_decay_at_the_rate_k_with_compensation():
    """Continuous-time loop (controller at every RK stage): (nu_c - nu)[u, q, r] = e0 exp(-K t) with nu_c the
    compensated command, which moves with the sway and heave the dynamics produce."""
    vehicle = vehicles.get("remus100")
    gains = (0.4, 1.0, 1.0, 1.0, 0.8, 0.6)
    tunables = settings.GuidanceSettings(vrp=(2.0, 0.0, 0.0), inner_gains=gains, k_p=(0.05, 0.08, 0.08))
    route = mission.WaypointPath([[0, 0, 10], [2000, 300, 30], [2100, 300, 30]], 5.0)
    p, leg = tunables.pack(vehicle, route.acceptance_radius), route.leg(0)
    pilot = autopilot.autopilot_function(vehicle, settings.parameter_layout(vehicle), sideslip_compensation=True)
    plant = vehicle.xdot_function()
    slices = autopilot.log_layout(vehicle).slices()

    def evaluate(s):
        ui, _, _, _, log = pilot(s[12:16], s[:12], p, leg)
        return np.array(ui).ravel(), np.array(log).ravel()

    def rhs(s):
        ui, log = evaluate(s)
        vehicle_rate = np.array(plant(s[:12], ui, [0, 0, 0])[0]).ravel()
        return np.concatenate([vehicle_rate, [tunables.particle_speed], log[slices["errors"]]])

    s0 = np.zeros(16)
    s0[:6] = [1.6, 0.15, -0.08, 0.02, 0.02, -0.03]  # a sway and heave the command must follow
    s0[6:12] = [0.5, 1.0, 11.0, 0.0, 0.02, 0.1]
    h, steps = 0.01, 1000
    states = rk4(rhs, s0, h, steps)
    logs = [evaluate(s)[1] for s in states[::100]]
    assert not any(log[slices["saturated"]].any() for log in logs)
    dofs = [0, 4, 5]
    errors = np.array([log[slices["velocity_command"]][dofs] - s[:6][dofs] for log, s in zip(logs, states[::100])])
    t = np.arange(0, steps + 1, 100) * h
    expected = errors[0] * np.exp(-np.outer(t, np.array(gains)[dofs]))
    np.testing.assert_allclose(errors, expected, atol=2e-8)
    assert np.abs(states[:, 1]).max() > 0.05  # the vehicle did sway: the compensation was exercised


@pytest.fixture(scope="module")
def noise_free_runs():
    """paper-current without measurement noise, by both forms of the VRP law (V then follows the true errors)."""
    case = scenario.builtin("paper-current")
    quiet = case.replace(noise=scenario.MeasurementNoise(0.0, 0.0), duration=600.0)
    return {law: simulate.simulate(quiet.replace(law=law), seed=3) for law in ("vrp", "vrp_sideslip")}


@pytest.mark.parametrize("law", ("vrp", "vrp_sideslip"))
def test_the_logged_v_dot_is_the_rate_of_the_logged_v(noise_free_runs, law):
    """V_dot along the actual motion (AD, logged) against a central difference of the logged V, away from the
    switches (where V jumps with the leg) and from the periods where an anti-windup flag changes (there the
    integral's rate changes from one period to the next): second order in the step."""
    traj = noise_free_runs[law]
    value, rate = traj.lyapunov[:, 0], traj.lyapunov[:, 3]
    difference = (value[2:] - value[:-2]) / (2 * traj.step)
    steady = (traj.segment[2:] == traj.segment[:-2]) & np.all(traj.saturated[2:] == traj.saturated[:-2], axis=1)
    error = np.abs(difference - rate[1:-1])[steady]
    assert np.isfinite(error).all() and error.size > 0.9 * traj.steps
    assert error.max() < 5e-3 * np.abs(rate).max(), (error.max(), np.abs(rate).max())


def test_the_compensation_shrinks_the_lyapunov_mismatch(noise_free_runs):
    """The mismatch V_dot(nu) - V_dot(nu_c) left is the actuated DOFs' tracking error only."""
    paper, compensated = (metrics.lyapunov_metrics(noise_free_runs[law]) for law in ("vrp", "vrp_sideslip"))
    for values in (paper, compensated):
        assert all(np.isfinite(v) for v in values.values())
        assert 0.0 <= values["vdot_positive_share"] <= 1.0
    assert compensated["rms_lyapunov_mismatch_m2_s"] < 0.5 * paper["rms_lyapunov_mismatch_m2_s"]
    share = np.mean(noise_free_runs["vrp"].lyapunov[metrics.settled_mask(noise_free_runs["vrp"]), 3] > 0)
    assert paper["vdot_positive_share"] == share


def test_the_los_laws_have_no_lyapunov_metrics():
    traj = simulate.simulate(scenario.builtin("paper-ideal").replace(law="alos3d", duration=20.0))
    assert all(np.isnan(v) for v in metrics.lyapunov_metrics(traj).values())


def test_the_scenario_field_selects_the_compensated_law(tmp_path):
    text = scenario.builtin_path("paper-current").read_text()
    file = tmp_path / "compensated.toml"
    file.write_text(text.replace("[guidance]\n", "[guidance]\nsideslip_compensation = true\n", 1))
    case = scenario.load(file)
    assert case.law == "vrp_sideslip"
    assert 'law = "vrp_sideslip"' in scenario.to_toml(case)
    file.write_text(text.replace("[guidance]\n", '[guidance]\nlaw = "alos3d"\nsideslip_compensation = true\n', 1))
    with pytest.raises(scenario.ScenarioError, match="sideslip_compensation = true is a form of the VRP law"):
        scenario.load(file)
    file.write_text(text.replace("[guidance]\n", '[guidance]\nsideslip_compensation = "yes"\n', 1))
    with pytest.raises(scenario.ScenarioError, match="sideslip_compensation must be true or false"):
        scenario.load(file)


def test_compensation_needs_a_vrp_ahead_of_the_origin():
    with pytest.raises(ValueError, match="eps_x != 0"):
        sideslip.unactuated_sensitivity([0.0, 0.0, 0.0], vehicles.get("remus100").actuated_dofs)


def test_the_holding_inner_loop_reduces_to_eq_13_without_sway():
    """With D = 0 the joint solve gives feedback_linearizing_force's forces (both vehicles, symbolic equality at
    a point)."""
    for name in VEHICLES:
        vehicle = vehicles.get(name)
        y = ca.SX.sym("y", vehicle.state_layout.size)
        velocity, rate, gains = ca.SX.sym("nu_c", 6), ca.SX.sym("nu_c_dot", 6), ca.SX.sym("K", 6)
        zero = ca.SX.zeros(3, 3)
        joint, _ = inner_loop.compensated_force(vehicle, y, velocity, rate, gains, zero)
        paper = inner_loop.feedback_linearizing_force(vehicle, y, velocity, rate, gains)
        both = ca.Function("both", [y, velocity, rate, gains], [joint, paper])
        state = vehicle.state([1.5, 0.05, -0.02, 0.01, 0.01, 0.02], [0, 0, 5, 0.02, 0.03, 0.4],
                              None if not vehicle.actuator_states else [0, 0, 0, 0, 1200.0])  # fmt: skip
        a, b = both(state, [1.5, 0, 0, 0, 0.02, 0.01], [0.01, 0, 0, 0, 0.001, 0.002], [0.4, 1, 1, 1, 0.8, 0.6])
        np.testing.assert_allclose(np.array(a).ravel(), np.array(b).ravel(), rtol=1e-10, atol=1e-9)


def test_the_study_flies_each_scenario_with_and_without_noise_by_both_laws():
    from vrpguide.simulation import sideslip_study

    rows = sideslip_study.run(2, scenarios=("paper-ideal",), threads=2)
    keys = sorted((row["scenario"], row["law"], row["seed"]) for row in rows)
    expected = sorted((name, law, seed) for name in ("paper-ideal", "paper-ideal, no noise")
                      for law in sideslip_study.LAWS for seed in (0, 1))  # fmt: skip
    assert keys == expected
    quiet = [row for row in rows if row["scenario"].endswith(sideslip_study.NO_NOISE) and row["law"] == "vrp_sideslip"]
    assert all(row["vdot_positive_share"] == 0.0 for row in quiet)  # no noise, no current: V never grows settled
    text = sideslip_study.table(sideslip_study.summarize(rows, resamples=50))
    lines = text.splitlines()
    assert len(lines) == 2 + len(sideslip_study.METRICS) + len(sideslip_study.LYAPUNOV_METRICS)
    assert all(line.count("[") == 2 for line in lines[2:])  # a mean [interval] per law


def test_the_study_adds_no_noise_free_twin_to_a_scenario_without_noise():
    from vrpguide.simulation import sideslip_study

    assert scenario.builtin("mss-remus100").noise.position_std == 0.0  # MSS's run: no measurement noise
    rows = sideslip_study.run(1, scenarios=("mss-remus100",), threads=2)
    assert sorted({row["scenario"] for row in rows}) == ["mss-remus100"]
