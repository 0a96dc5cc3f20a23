"""Every check can fail: each test hands a check a broken expression or Function (built here, never by editing
the source) and asserts the outcome ``fails``; the same check on the product's own holds."""

import dataclasses

import casadi as ca
import numpy as np
import pytest

from vrpguide import kinematics, vehicles
from vrpguide.analysis import verification
from vrpguide.analysis.checks import control, generated, handy_matrix, model, path_frame, stability
from vrpguide.guidance import handy, mission, path, sideslip, vrp
from vrpguide.loop import autopilot, inner_loop, settings
from vrpguide.native import compiled, registry
from vrpguide.vehicles import Allocation, remus100

REMUS = vehicles.get("remus100")
NPS = vehicles.get("npsauv")
FAILS, HOLDS, UNDECIDED = verification.FAILS, verification.HOLDS, verification.UNDECIDED
COMPENSATED = control.COMPENSATED


@pytest.fixture(scope="module")
def backends():
    return verification.shipped_backends(REMUS)


def _registry_with(vehicle, broken_autopilot, law="vrp"):
    name = f"{registry.driver_prefix(vehicle, law)}_autopilot"
    return [verification.registry_backend(vehicle, {name: broken_autopilot})]


# --- the Handy Matrix: the roll term of the passthrough DOF ----------------------------------------------------
def _handy_with_roll_term_sign_flipped(vrp, controlled_dofs, actuated_dofs, method="exact"):
    """The exact H with the wrong sign on the roll compensation of the actuated rows.

    The exact H solves ``T_E[C, A] H_A = T_E[C, :] - T_E[C, roll] e_roll^T``; the
    wrong sign gives ``H_A + 2 T_E[C, A]^-1 T_E[C, roll] e_roll^T``, which equals
    eq. (16) on the centreline and leaves eq. (19) intact (nu_c's roll input is 0).
    """
    h = handy.handy_matrix(vrp, controlled_dofs, actuated_dofs, method)
    t_e = kinematics.vrp_transform(vrp)
    rows = [k for k in range(6) if controlled_dofs[k]]
    cols = [k for k in range(6) if actuated_dofs[k]]
    roll = 3
    h[cols, roll] = h[cols, roll] + 2 * ca.inv_minor(t_e[rows, cols]) @ t_e[rows, roll]
    return h


def test_handy_roll_term_sign():
    broken = _handy_with_roll_term_sign_flipped
    assert handy_matrix.handy_property(REMUS, handy_matrix=broken).outcome == FAILS
    # the checks that cannot see it: eq. (16) on the centreline and eq. (19)
    assert (
        handy_matrix.equation16(
            "exact", True, handy_matrix=lambda e, method: broken(e, handy.PATH_FOLLOWING, handy.SURGE_PITCH_YAW, method)
        ).outcome
        == HOLDS
    )
    assert handy_matrix.handy_property(REMUS).outcome == HOLDS


# --- the path frame ---------------------------------------------------------------------------------------------
def _rate_matrix_with_a_wrong_sign(chi_p, nu_p, chi_p_rate, nu_p_rate):
    s_p = path_frame.path.path_frame_rate_matrix(chi_p, nu_p, chi_p_rate, nu_p_rate)
    s_p[1, 2] = -s_p[1, 2]  # -chi_p_dot sin(nu_p) with the wrong sign
    return s_p


def test_an_s_p_entry_sign():
    assert path_frame.equation21(False, rate_matrix=_rate_matrix_with_a_wrong_sign).outcome == FAILS
    assert path_frame.error_dynamics(rate_matrix=_rate_matrix_with_a_wrong_sign).outcome == FAILS
    assert path_frame.equation21(False).outcome == HOLDS


# --- the Lyapunov analysis ----------------------------------------------------------------------------------------
def test_eq_28_sign():
    def wrong(particle_speed, tracking_gain, along_track):
        return particle_speed + tracking_gain * along_track

    assert stability.equation28(desired_speed=wrong).outcome == FAILS
    assert stability.equation28().outcome == HOLDS


def test_the_ges_check_is_undecided_when_it_cannot_disprove():
    """A V_dot that does not vanish at eps = 0 neither proves nor disproves GES: undecided, never holds."""
    chain = stability._lyapunov_chain("symmetric", tracking=True)
    arguments = [ca.SX.sym(chain.name_in(k), chain.sparsity_in(k)) for k in range(chain.n_in())]
    rate, claimed = chain(*arguments)
    stricter = ca.Function("stricter", arguments, [rate - ca.dot(arguments[1], arguments[1]), claimed])
    assert stability.abstract_ges(chain=stricter).outcome == UNDECIDED
    assert stability.abstract_ges().outcome == FAILS


def test_unstable_gains_fail_the_eigenvalue_check():
    gains = {"negative k_i": ((0.2, 0.3, 0.3), (0.01, -0.02, 0.02), 0.0)}
    assert stability.nominal_eigenvalues(REMUS, gains=gains).outcome == FAILS
    assert (
        stability.nominal_eigenvalues(REMUS, gains={"ok": ((0.2, 0.3, 0.3), (0.01, 0.0, 0.02), 0.1)}).outcome == HOLDS
    )


# --- the inner loop: eq. (13) without nu_c_dot ------------------------------------------------------------------
@pytest.mark.parametrize("vehicle", [REMUS, NPS], ids=lambda v: v.name)
def test_eq_13_without_the_feed_forward(vehicle, monkeypatch):
    registry.functions(vehicle)  # built (and cached) before the patch, so that only the broken autopilot has it
    monkeypatch.setattr(
        inner_loop, "desired_acceleration", lambda nu, velocity, rate, gains: ca.diag(gains) @ (velocity - nu)
    )
    name = f"{registry.prefix(vehicle)}_autopilot"
    broken = autopilot.autopilot_function(vehicle, settings.parameter_layout(vehicle), name=name)
    sampling = verification.Sampling(40, 10)
    assert control.inner_loop(vehicle, _registry_with(vehicle, broken), sampling).outcome == FAILS
    monkeypatch.undo()
    assert control.inner_loop(vehicle, [verification.registry_backend(vehicle)], sampling).outcome == HOLDS


# --- sideslip compensation: eq. (19) for any sway, the sensitivity D, eq. (13) and nu_c_dot with nu_dot_U --------
PRODUCT_SENSITIVITY = sideslip.unactuated_sensitivity  # the product's, kept for the broken ones built from it


def _sensitivity_with_one_entry_altered(vrp_offset, actuated_dofs, controlled_dofs=handy.PATH_FOLLOWING):
    """``D`` with its yaw-from-sway entry ``-1 / eps_x`` one percent off."""
    d = PRODUCT_SENSITIVITY(vrp_offset, actuated_dofs, controlled_dofs)
    d[2, 0] = 1.01 * d[2, 0]
    return d


def _compensated_guidance_with_the_sign_of_d_flipped(vehicle):
    """The registry's compensated guidance with ``nu_c,A = B^-1 (R^T lambda_1 + T_E[C, U] nu_U)`` (``-D``)."""
    real = registry.functions(vehicle)[f"{registry.driver_prefix(vehicle, COMPENSATED)}_guidance"]
    arguments = [ca.SX.sym(real.name_in(k), real.sparsity_in(k)) for k in range(real.n_in())]
    x, p, _ = arguments
    outputs = list(real(*arguments))
    nu = x[vrp.guidance_input_layout(vehicle).slice("nu")]
    nu_u = ca.vertcat(*[nu[k] for k in sideslip.unactuated_dofs(vehicle.actuated_dofs)])
    d = PRODUCT_SENSITIVITY(p[settings.parameter_layout(vehicle).slice("vrp")], vehicle.actuated_dofs)
    velocity = outputs[real.name_out().index("velocity")]
    actuated = list(vehicle.applied_dofs)
    velocity[actuated] = velocity[actuated] - 2 * d @ nu_u
    outputs[real.name_out().index("velocity")] = velocity
    return ca.Function(real.name(), arguments, outputs, real.name_in(), real.name_out())


@pytest.mark.parametrize("vehicle", [REMUS, NPS], ids=lambda v: v.name)
def test_eq_19_with_compensation_on_the_papers_guidance_and_with_the_sign_of_d_flipped(vehicle):
    """p_dot = lambda_1 for any v, w, p: the paper's command (which ignores them) and a compensated command that
    adds T_E[C, U] nu_U instead of removing it both fail; the product's holds."""
    name = f"{registry.driver_prefix(vehicle, COMPENSATED)}_guidance"
    paper = registry.functions(vehicle)[f"{registry.prefix(vehicle)}_guidance"]
    sampling = verification.Sampling(30, 30)
    for broken in (paper, _compensated_guidance_with_the_sign_of_d_flipped(vehicle)):
        backends = [verification.registry_backend(vehicle, {name: broken})]
        result = handy_matrix.equation19_shipped(vehicle, backends, sampling, law=COMPENSATED)
        assert result.outcome == FAILS, result.detail
    backends = [verification.registry_backend(vehicle)]
    assert handy_matrix.equation19_shipped(vehicle, backends, sampling, law=COMPENSATED).outcome == HOLDS
    assert handy_matrix.equation19_shipped(vehicle, backends, sampling).outcome == HOLDS  # nu = nu_c, no sway


@pytest.mark.parametrize("vehicle", [REMUS, NPS], ids=lambda v: v.name)
def test_the_sensitivity_with_one_entry_altered(vehicle):
    result = handy_matrix.sensitivity(vehicle, sensitivity_of=_sensitivity_with_one_entry_altered)
    assert result.outcome == FAILS and result.evidence["nonzero"] == ["(3,1)"], result.detail
    flipped = _compensated_guidance_with_the_sign_of_d_flipped(vehicle)
    assert handy_matrix.sensitivity(vehicle, guidance_function=flipped).outcome == FAILS
    assert handy_matrix.sensitivity(vehicle).outcome == HOLDS


@pytest.mark.parametrize("vehicle", [REMUS, NPS], ids=lambda v: v.name)
def test_eq_13_with_compensation_when_the_inner_loop_holds_the_unactuated_velocities(vehicle, monkeypatch):
    """The guidance compensates and the log adds D nu_dot_U, but the inner loop solves with D = 0 (nu_U held):
    the model's nu_dot_A misses the logged nu_c_dot_A by D nu_dot_U."""
    product = inner_loop.compensated_force

    def holding(vehicle, measurement, velocity, velocity_rate, inner_gains, sensitivity, attitude=kinematics.EULER):
        zero = ca.SX.zeros(sensitivity.shape)
        return product(vehicle, measurement, velocity, velocity_rate, inner_gains, zero, attitude)

    broken = _autopilot_built_with(monkeypatch, inner_loop, "compensated_force", holding, vehicle, COMPENSATED)
    sampling = verification.Sampling(60, 10)
    result = control.inner_loop(vehicle, _registry_with(vehicle, broken, COMPENSATED), sampling, COMPENSATED)
    assert result.outcome == FAILS, result.detail
    product_result = control.inner_loop(vehicle, [verification.registry_backend(vehicle)], sampling, COMPENSATED)
    assert product_result.outcome == HOLDS, product_result.detail


def test_the_compensated_nu_c_dot_of_an_autopilot_whose_d_has_one_entry_altered(monkeypatch):
    """An autopilot solving and logging with a D one percent off: eq. (13) cannot see it (the model follows the
    log), the finite difference of nu_c along the motion does."""
    broken = _autopilot_built_with(
        monkeypatch, sideslip, "unactuated_sensitivity", _sensitivity_with_one_entry_altered, REMUS, COMPENSATED
    )
    backends = _registry_with(REMUS, broken, COMPENSATED)
    assert control.command_rate(REMUS, backends, verification.Sampling(20, 20), COMPENSATED).outcome == FAILS
    assert control.inner_loop(REMUS, backends, verification.Sampling(30, 10), COMPENSATED).outcome == HOLDS
    product = [verification.registry_backend(REMUS)]
    assert control.command_rate(REMUS, product, verification.Sampling(20, 20), COMPENSATED).outcome == HOLDS


# --- anti-windup and switching -----------------------------------------------------------------------------------
def test_anti_windup_axes_swapped():
    swapped = dataclasses.replace(REMUS, axis_actuators=(2, 1, 0))  # y_e <-> stern plane, z_e <-> rudder
    name = f"{registry.prefix(REMUS)}_autopilot"
    broken = autopilot.autopilot_function(swapped, settings.parameter_layout(REMUS), name=name)
    sampling = verification.Sampling(100, 20)
    assert control.anti_windup(REMUS, _registry_with(REMUS, broken), sampling).outcome == FAILS
    assert control.anti_windup(REMUS, [verification.registry_backend(REMUS)], sampling).outcome == HOLDS


def _wrapped_autopilot(vehicle, change_inputs):
    """The registry's autopilot called with its inputs changed by ``change_inputs(x, y, p, leg)`` (a broken one)."""
    real = registry.functions(vehicle)[f"{registry.prefix(vehicle)}_autopilot"]
    arguments = [ca.SX.sym(real.name_in(k), real.sparsity_in(k)) for k in range(real.n_in())]
    outputs = real(*change_inputs(*arguments))
    return ca.Function(real.name(), arguments, outputs, real.name_in(), real.name_out())


def test_the_acceptance_test_with_r_for_r_squared():
    """|p - w|^2 <= R instead of R^2: the real autopilot with sqrt(R) as its radius."""
    index = settings.parameter_layout(REMUS).offset("acceptance_radius")

    def radius_for_r(x, y, p, leg):
        return x, y, ca.vertcat(p[:index], ca.sqrt(p[index]), p[index + 1 :]), leg

    broken = _wrapped_autopilot(REMUS, radius_for_r)
    sampling = verification.Sampling(60, 60)
    assert control.acceptance(REMUS, _registry_with(REMUS, broken), sampling).outcome == FAILS
    assert control.acceptance(REMUS, [verification.registry_backend(REMUS)], sampling).outcome == HOLDS


def _autopilot_built_with(monkeypatch, module, name, replacement, vehicle=REMUS, law="vrp"):
    """``law``'s autopilot built while ``module.name`` is ``replacement`` (the product's own, built before, kept)."""
    registry.functions(vehicle)
    monkeypatch.setattr(module, name, replacement)
    built = autopilot.autopilot_function(
        vehicle,
        settings.parameter_layout(vehicle),
        name=f"{registry.driver_prefix(vehicle, law)}_autopilot",
        sideslip_compensation=law == COMPENSATED,
    )
    monkeypatch.undo()
    return built


def test_the_passing_plane_on_the_wrong_side(monkeypatch):
    """The fallback's plane test with the wrong sign: a VRP before the plane counts as passed."""
    real = autopilot.leg_end_reached

    def wrong_side(leg, position, radius):
        inside, passed = real(leg, position, radius)
        return inside, ca.logic_not(passed)

    broken = _autopilot_built_with(monkeypatch, autopilot, "leg_end_reached", wrong_side)
    result = control.acceptance(REMUS, _registry_with(REMUS, broken), verification.Sampling(60, 60))
    assert result.outcome == FAILS


def test_no_passing_plane():
    """An autopilot whose leg ends only in the sphere (eq. 30 alone, no fallback): reached = 2 never comes."""
    real = registry.functions(REMUS)[f"{registry.prefix(REMUS)}_autopilot"]
    arguments = [ca.SX.sym(real.name_in(k), real.sparsity_in(k)) for k in range(real.n_in())]
    ui, x_next, status, reached, log = real(*arguments)
    leg = path.LEG_LAYOUT.split(arguments[3])
    plane = reached == 2
    undo_switch = plane * (leg["last"] == 0) * ca.norm_2(leg["end"] - leg["start"])  # varpi -= L taken back
    outputs = [
        ui,
        ca.vertcat(x_next[0] + undo_switch, x_next[1:]),
        ca.if_else(plane, 0, status),
        reached * (1 - plane),
        log,
    ]
    broken = ca.Function(real.name(), arguments, outputs, real.name_in(), real.name_out())
    result = control.acceptance(REMUS, _registry_with(REMUS, broken), verification.Sampling(60, 60))
    assert result.outcome == FAILS


def test_a_last_leg_that_does_not_end_the_mission():
    """An autopilot that reads every leg as not the last: it switches where the mission must complete."""
    last = path.LEG_LAYOUT.offset("last")

    def never_last(x, y, p, leg):
        return x, y, p, ca.vertcat(leg[:last], 0)

    broken = _wrapped_autopilot(REMUS, never_last)
    result = control.acceptance(REMUS, _registry_with(REMUS, broken), verification.Sampling(60, 60))
    assert result.outcome == FAILS


def test_finish_continue_marked_last(monkeypatch):
    """A mission manager that ends a 'continue' mission at its last waypoint (the leg to it marked last)."""
    real = mission.mission_leg

    def stops_anyway(waypoints, continue_after_last, index):
        return real(waypoints, False, index) if index < len(waypoints) - 1 else real(waypoints, True, index)

    monkeypatch.setattr(mission, "mission_leg", stops_anyway)
    result = control.acceptance(REMUS, [verification.registry_backend(REMUS)], verification.Sampling(60, 60))
    assert result.outcome == FAILS


def test_allocation_draws_are_bounded_and_an_always_saturated_allocation_is_undecided():
    def saturated(demand, measurement, params):
        return Allocation(commands=ca.DM.zeros(3), saturated=ca.DM.ones(3))

    broken = dataclasses.replace(REMUS, allocate_of=saturated)
    result = control.allocation(broken, sampling=verification.Sampling(50, 10))
    assert result.outcome == UNDECIDED and result.evidence["points_tried"] == 50
    assert result.evidence["unusable"] == {"the allocation saturates (another combination made the demand)": 50}


# --- the model: the drag table's Reynolds clamp ----------------------------------------------------------------
def _crossflow_without_clamp(nu_r, params):
    """MSS's cross-flow drag strip sum with the table interpolated at the raw Reynolds number (extrapolated)."""
    speed = ca.sqrt(nu_r[1] ** 2 + nu_r[2] ** 2)
    reynolds = speed * params.length * params.reynolds_per_speed_length
    kappa_sub, kappa_super = params.crossflow_kappa
    kappa = ca.if_else(reynolds < params.critical_reynolds, kappa_sub, kappa_super)
    cd_2d = remus100.cylinder_drag_table(params)(reynolds) * kappa
    dx = params.length / params.crossflow_strips
    sway = heave = pitch = yaw = 0
    for k in range(params.crossflow_strips + 1):
        x_l = -params.length / 2 + k * dx
        horizontal = ca.fabs(nu_r[1] + x_l * nu_r[5]) * (nu_r[1] + x_l * nu_r[5])
        vertical = ca.fabs(nu_r[2] + x_l * nu_r[4]) * (nu_r[2] + x_l * nu_r[4])
        sway, heave = sway + horizontal, heave + vertical
        pitch, yaw = pitch + x_l * vertical, yaw + x_l * horizontal
    factor = -0.5 * params.rho_hull * params.diameter * dx * cd_2d
    return ca.vertcat(0, factor * sway, factor * heave, 0, factor * pitch, factor * yaw)


def test_the_drag_tables_reynolds_clamp_removed(backends):
    assert model.crossflow_table_ends(REMUS, backends, crossflow_drag=_crossflow_without_clamp).outcome == FAILS
    assert model.crossflow_table_ends(REMUS, backends, crossflow_drag=remus100.crossflow_drag).outcome == HOLDS
    assert model.crossflow_table_ends(REMUS, backends).outcome == HOLDS  # the registry's model and the C


# --- a generator bug: one output of the compiled library scaled by 1.01 ---------------------------------------
class ScaledLibrary:
    """The compiled library with one output of one function scaled (a stand-in for a generator bug)."""

    def __init__(self, library, function_name, output, factor=1.01):
        self.library, self.function_name, self.output, self.factor = library, function_name, output, factor

    def __getitem__(self, name):
        function = self.library[name]
        if name != self.function_name:
            return function

        def scaled(*inputs):
            outputs = function(*inputs)
            outputs[self.output] = outputs[self.output] * self.factor
            return outputs

        return scaled


def _every_output():
    functions = registry.functions(REMUS)
    return [(name, k) for name, f in functions.items() for k in range(f.n_out())]


@pytest.mark.skipif(compiled.find_compiler() is None, reason="no C compiler")
@pytest.mark.parametrize("function_name, output", _every_output())
def test_a_scaled_output_of_the_compiled_library_fails(function_name, output):
    library = ScaledLibrary(compiled.default_library(REMUS), function_name, output)
    wrapped = verification.shipped_backends(REMUS, library)
    assert generated.compiled_equals_registry(REMUS, wrapped, verification.Sampling(12, 12)).outcome == FAILS


@pytest.mark.skipif(compiled.find_compiler() is None, reason="no C compiler")
def test_a_scaled_output_fails_the_identity_checks_on_the_compiled_library_too():
    name = f"{registry.prefix(REMUS)}_lyapunov"
    output = registry.functions(REMUS)[name].name_out().index("V_dot_kinematic")
    wrapped = verification.shipped_backends(REMUS, ScaledLibrary(compiled.default_library(REMUS), name, output))
    result = stability.lyapunov_shipped(REMUS, wrapped, verification.Sampling(20, 20))
    assert result.outcome == FAILS and "on compiled C" in result.detail
    assert np.isclose(result.evidence["worst_relative_error"]["registry (CasADi VM)"], 0, atol=1e-9)


# --- the other checks: each fails on a broken input ------------------------------------------------------------
def test_the_vrp_velocity_check_fails_with_the_usual_cross_product_sign():
    def wrong(rotation, nu, vrp):  # nu1 + E x omega instead of nu1 + omega x E
        return rotation @ (nu[0:3] + kinematics.cross_product_matrix(vrp) @ nu[3:6])

    from vrpguide.analysis.checks import frames

    assert frames.vrp_velocity(vrp_velocity_of=wrong).outcome == FAILS
    assert frames.vrp_velocity().outcome == HOLDS


def _guidance_backend(vehicle, handy_method):
    from vrpguide.guidance import vrp

    name = f"{registry.prefix(vehicle)}_guidance"
    broken = vrp.guidance_function(vehicle, settings.parameter_layout(vehicle), handy_method, name=name)
    return [verification.registry_backend(vehicle, {name: broken})]


def test_eq_19_on_a_guidance_function_built_with_algorithm_1_as_printed():
    backends = _guidance_backend(REMUS, "algorithm1-as-printed")
    assert handy_matrix.equation19_shipped(REMUS, backends, verification.Sampling(20, 20)).outcome == FAILS


def test_eq_25_with_the_tangent_not_normalized():
    def wrong(particle_speed, tangent):
        return particle_speed / (tangent[0] ** 2 + tangent[1] ** 2 + tangent[2] ** 2)

    assert path_frame.equation25(particle_rate=wrong, sampling=verification.Sampling(20, 20)).outcome == FAILS


def test_the_v_dot_split_with_a_v_that_weighs_the_errors_twice():
    def wrong(errors, integral, k_i):
        return ca.dot(errors, errors) + 0.5 * ca.dot(integral, ca.diag(k_i) @ integral)

    assert stability.rate_split(REMUS, lyapunov_function=wrong).outcome == FAILS


def test_the_v_dot_split_on_a_compiled_library_with_a_scaled_closed_loop_rate():
    name = f"{registry.prefix(REMUS)}_lyapunov"
    output = registry.functions(REMUS)[name].name_out().index("V_dot_closed_loop")
    if compiled.find_compiler() is None:
        pytest.skip("no C compiler")
    wrapped = verification.shipped_backends(REMUS, ScaledLibrary(compiled.default_library(REMUS), name, output))
    assert stability.rate_split_shipped(REMUS, wrapped, verification.Sampling(20, 20)).outcome == FAILS


def _guidance_with_output_scaled(vehicle, output, factor):
    """The registry's guidance Function with one output scaled (a broken one)."""
    real = registry.functions(vehicle)[f"{registry.prefix(vehicle)}_guidance"]
    arguments = [ca.SX.sym(real.name_in(k), real.sparsity_in(k)) for k in range(real.n_in())]
    outputs = list(real(*arguments))
    outputs[real.name_out().index(output)] *= factor
    return ca.Function(real.name(), arguments, outputs, real.name_in(), real.name_out())


def test_the_nominal_error_system_of_a_guidance_whose_nu_c_is_one_percent_off():
    broken = _guidance_with_output_scaled(REMUS, "velocity", 1.01)
    assert stability.nominal_error_dynamics(REMUS, guidance_function=broken).outcome == FAILS
    assert stability.nominal_error_dynamics(REMUS).outcome == HOLDS


def test_the_v_dot_split_on_a_guidance_whose_varpi_rate_is_one_percent_off():
    broken = _guidance_with_output_scaled(REMUS, "varpi_rate", 1.01)
    assert stability.rate_split(REMUS, guidance_function=broken).outcome == HOLDS  # V_dot of either: m is the same
    wrong_errors = _guidance_with_output_scaled(REMUS, "errors", 1.01)
    assert stability.rate_split(REMUS, guidance_function=wrong_errors).outcome == FAILS


def test_the_characteristic_polynomial_of_an_a_with_the_integral_sign_flipped():
    def wrong(k_p, k_i, k_x):
        return stability._error_system_matrix(k_p, [-k for k in k_i], k_x)

    assert stability.nominal_characteristic_polynomial(error_matrix=wrong).outcome == FAILS


def test_nu_c_dot_of_a_guidance_function_whose_rate_misses_a_term():
    broken = _guidance_with_output_scaled(REMUS, "velocity_rate", 0.99)
    backends = [verification.registry_backend(REMUS, {broken.name(): broken})]
    assert control.command_rate(REMUS, backends, verification.Sampling(20, 20)).outcome == FAILS


def test_without_a_compiled_library_the_comparison_is_undecided_and_not_relied_on():
    result = generated.compiled_equals_registry(REMUS, verification.shipped_backends(REMUS, library=None))
    assert result.outcome == UNDECIDED and result.role == verification.FINDING


def test_eq_16_and_18_with_the_sign_of_the_pitch_term_flipped():
    def flipped(vrp, method="exact"):
        h = handy.handy_matrix(vrp, method=method)
        h[4, 2] = -h[4, 2]  # +1/eps_x for -1/eps_x (pitch from heave)
        return h

    assert handy_matrix.equation16("exact", True, handy_matrix=flipped).outcome == FAILS
    assert handy_matrix.equation18("exact", True, handy_matrix=flipped).outcome == FAILS


def test_the_rotation_order_of_a_model_whose_position_rates_use_xyz():
    from vrpguide.analysis.checks import frames

    real = registry.functions(REMUS)[f"{registry.prefix(REMUS)}_xdot"]
    layout = REMUS.state_layout
    x, ui, current = (ca.SX.sym(real.name_in(k), real.sparsity_in(k)) for k in range(3))
    xdot, speed = real(x, ui, current)
    phi, theta, psi = (x[layout.index(a)] for a in ("phi", "theta", "psi"))
    xyz = kinematics.rotation_x(phi) @ kinematics.rotation_y(theta) @ kinematics.rotation_z(psi)
    position = [layout.index(a) for a in ("x", "y", "z")]
    xdot[position] = xyz @ x[layout.slice("nu")][0:3]
    broken = ca.Function(real.name(), [x, ui, current], [xdot, speed], real.name_in(), real.name_out())
    assert frames.rotation_order(REMUS, "ZYX", model=broken).outcome == FAILS
    assert frames.rotation_order(REMUS, "XYZ", model=broken).outcome == HOLDS


def test_an_allocation_one_percent_off():
    def off(demand, measurement, params):
        allocated = REMUS.allocate_of(demand, measurement, params)
        return Allocation(commands=allocated.commands * 1.01, saturated=allocated.saturated, valid=allocated.valid)

    broken = dataclasses.replace(REMUS, allocate_of=off)
    assert control.allocation(broken, sampling=verification.Sampling(40, 20)).outcome == FAILS
    assert control.allocation(REMUS, sampling=verification.Sampling(40, 20)).outcome == HOLDS
