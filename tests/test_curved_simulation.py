"""Closed loops on curved paths: the variants' C, the time loops, helix-descent against the nominal error system."""

import math
import subprocess
import sys

import casadi as ca
import numpy as np
import pytest

from vrpguide import cli, kinematics, vehicles
from vrpguide.analysis import plots
from vrpguide.guidance import curves
from vrpguide.native import c_source, compiled, variants
from vrpguide.simulation import batch, current, metrics, scenario, simulate

REMUS = vehicles.get("remus100")
VARIANTS = [
    variants.Variant(REMUS, "vrp", kinematics.QUATERNION, curves.STRAIGHT_LEGS),
    variants.Variant(REMUS, "vrp", kinematics.EULER, curves.CURVES),
    variants.Variant(REMUS, "vrp_sideslip", kinematics.QUATERNION, curves.CURVES),
]
needs_compiler = pytest.mark.skipif(compiled.find_compiler() is None, reason="no C compiler")


def _helix_piece():
    return scenario.builtin("helix-descent").path.pieces()[0]


def _random_inputs(function, rng, variant):
    """Inputs of a variant's function at a plausible random point: a unit quaternion, a regular leg or piece."""
    values = []
    for k in range(function.n_in()):
        name, size = function.name_in(k), function.nnz_in(k)
        value = rng.uniform(-1, 1, size)
        if name in ("x", "y") and size >= 12:  # a vehicle state first (the step's x, the guidance's x, the y)
            state = value
            state[0] = rng.uniform(1.0, 2.0)  # surge
            layout = variant.vehicle.layout(variant.attitude)
            pose = layout.slice("eta")
            state[pose.start : pose.start + 3] = rng.uniform(-20, 20, 3)
            if variant.attitude == kinematics.QUATERNION:
                q = rng.normal(size=4)
                state[pose.start + 3 : pose.start + 7] = q / np.linalg.norm(q)
            value = state
        if name == "leg":
            if variant.structure == curves.CURVES:
                value = _helix_piece()
            else:
                value = np.array([0, 0, 0, 100, 10, 5, 200, 0, 5, 0.0])
        if name == "p":
            value = scenario.builtin("helix-descent").parameter_vector()
        if name == "plant":
            value = REMUS.plant_vector()
        values.append(value)
    return values


@needs_compiler
@pytest.mark.parametrize("variant", VARIANTS, ids=lambda v: v.prefix)
def test_a_variant_compiled_equals_the_virtual_machine(variant, rng):
    library = variants.library(variant)
    assert library is not None, variants.unavailable_reason(variant)
    for name, function in variants.functions(variant).items():
        for _ in range(5):
            inputs = _random_inputs(function, rng, variant)
            expected = [np.array(v).ravel() for v in function(*inputs)]
            got = [np.ravel(v) for v in library[name](*inputs)]
            for a, b in zip(got, expected):
                scale = np.maximum(1.0, np.abs(b))
                assert np.all(np.isfinite(b)) and np.all(np.abs(a - b) <= 1e-12 * scale), name


@needs_compiler
def test_a_variant_is_built_once_and_cached_by_content(tmp_path):
    variant = VARIANTS[1]
    sources = variants.sources(variant)
    first = compiled.build(sources, tmp_path, title="a variant")
    stamp = first.stat().st_mtime_ns
    again = compiled.build(dict(sources), tmp_path, title="a variant")
    assert again == first and again.stat().st_mtime_ns == stamp  # found in the cache, not rebuilt
    other = compiled.build(variants.sources(VARIANTS[0]), tmp_path, title="another variant")
    assert other != first  # another structure, another library
    names = subprocess.run(["nm", "-D", "--defined-only", str(first)], capture_output=True, text=True, check=True)
    exported = [line.split()[-1] for line in names.stdout.splitlines() if line.split()[1] in "TDRB"]
    assert exported and all(symbol.startswith("vrpguide_") for symbol in exported)
    assert f"{variant.prefix}_simulate_pieces" in exported


def test_variant_sources_are_deterministic_and_not_committed():
    text = "\n".join(f"{name}\n{body}" for name, body in variants.sources(VARIANTS[1]).items())
    code = (
        "import hashlib; from vrpguide import vehicles; from vrpguide.native import variants; "
        "v = variants.Variant(vehicles.get('remus100'), 'vrp', 'euler', 'curves'); "
        "print(hashlib.sha256('\\n'.join(f'{n}\\n{b}' for n, b in variants.sources(v).items()).encode()).hexdigest())"
    )
    fresh = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    import hashlib

    assert fresh == hashlib.sha256(text.encode()).hexdigest()
    committed = c_source.generated_tree()
    assert not [name for name in committed if "curves" in name or "quaternion_closed_loop" in name]


def test_a_variant_needs_a_vrp_law_and_a_model_with_the_attitude():
    with pytest.raises(ValueError, match="alos3d law runs on straight legs"):
        variants.Variant(REMUS, "alos3d", kinematics.EULER, curves.CURVES)
    with pytest.raises(ValueError, match="has no quaternion attitude"):
        variants.Variant(vehicles.get("npsauv"), "vrp", kinematics.QUATERNION, curves.STRAIGHT_LEGS)
    with pytest.raises(ValueError, match="the committed library"):
        variants.Variant(REMUS)


def _short_helix(seconds=30.0, **changes):
    return scenario.builtin("helix-descent").replace(duration=seconds, **changes)


@needs_compiler
def test_the_compiled_loop_equals_the_virtual_machine_along_a_helix():
    case = _short_helix(40.0)
    fast, slow = simulate.simulate(case, seed=3, backend="compiled"), simulate.simulate(case, seed=3, backend="vm")
    assert fast.steps == slow.steps == case.steps
    for field, a in fast.arrays().items():
        np.testing.assert_array_equal(a, slow.arrays()[field], err_msg=field)


@needs_compiler
def test_a_batch_on_a_helix_is_the_runs_one_by_one():
    case = _short_helix(20.0)
    outcome = batch.simulate_batch(case, 2, seed=5, threads=2)
    for k, row in enumerate(outcome.metrics):
        alone = metrics.metrics(simulate.simulate(case, seed=5 + k))
        assert row["rms_cross_track_m"] == alone["rms_cross_track_m"] and row["steps"] == alone["steps"]


def _slowest_decay(settings):
    """The slowest decay rate (1/s) of the nominal error system's axes: roots of s^2 + k_p s + k_i (eqs. 15b, 19)."""
    return min(-max(np.roots([1.0, kp, ki]).real) for kp, ki in zip(settings.k_p, settings.k_i))


def test_helix_descent_converges_as_the_nominal_error_system_without_disturbances():
    """Without current and noise the errors decay at least at the rate of the PI loop's slowest root, to ~0."""
    case = scenario.builtin("helix-descent").replace(
        noise=scenario.MeasurementNoise(0.0, 0.0), current=current.ConstantCurrent()
    )
    traj = simulate.simulate(case, seed=1)
    assert traj.status == "complete", traj.status_detail
    sigma = _slowest_decay(case.settings)  # 0.1/s: the vertical-track axis (k_p = 0.3, k_i = 0.02)
    size = np.linalg.norm(traj.errors, axis=1)
    early = size[(traj.time >= 60) & (traj.time < 70)].max()
    late = size[traj.time >= 150].max()
    assert 0 < late <= early * math.exp(-0.8 * sigma * (150 - 70)) and late < 1e-5
    # the stopping rule: the particle's final arclength, reached in the period it passes the helix's length
    length = case.path.length
    assert length - case.settings.step * case.settings.particle_speed <= traj.varpi[-1] < length
    assert traj.time[-1] == pytest.approx((length - traj.varpi[0]) / case.settings.particle_speed, abs=0.051)


def test_helix_descent_in_the_current_follows_the_closed_form_error_system():
    """The current turns with the path frame; its cross-track part through s / (s^2 + k_p s + k_i) is y_e.

    The nominal error system (eqs. 15b, 19, 21 with nu = nu_c, eq. 21 corrected) across the path:
    ``y_e' = -k_p y_e - k_i z_y + d - chi_p' (cos nu_p x_e + sin nu_p z_e)`` with the disturbance
    ``d = V_c sin(beta_c - chi_p)``, the current's component across the path, integrated from the logged
    current and path angles from the settled start on.
    """
    case = scenario.builtin("helix-descent")
    traj = simulate.simulate(case, seed=1)
    assert traj.status == "complete" and traj.mission_complete
    values = metrics.metrics(traj)
    kp, ki, h = case.settings.k_p[1], case.settings.k_i[1], traj.step
    chi, nu = traj.path_angles[:, 0], traj.path_angles[:, 1]
    disturbance = traj.current[:, 0] * np.sin(traj.current[:, 1] - chi)
    turn = case.settings.particle_speed * np.cos(nu) / case.path.radius  # chi_p' on the helix
    start = int(round(metrics.SETTLE_TIME / h))
    y, z = traj.errors[start, 1], traj.integral[start, 1]
    predicted = np.zeros(traj.steps - start)
    for k in range(start, traj.steps):
        predicted[k - start] = y
        coupling = turn[k] * (np.cos(nu[k]) * traj.errors[k, 0] + np.sin(nu[k]) * traj.errors[k, 2])
        y, z = y + h * (-kp * y - ki * z + disturbance[k] - coupling), z + h * y
    measured = traj.errors[start:, 1]
    rms = float(np.sqrt(np.mean(measured**2)))
    assert rms == pytest.approx(values["settled_rms_cross_track_m"], rel=1e-12)
    assert rms == pytest.approx(float(np.sqrt(np.mean(predicted**2))), rel=0.25)
    assert np.corrcoef(measured, predicted)[0, 1] > 0.8
    # and the frequency response bounds the swing: |G(j w)| V_c with w = chi_p', plus the fluctuations
    omega = float(turn.mean())
    gain = omega / math.hypot(ki - omega**2, kp * omega)
    assert 0.5 * gain * 0.5 / math.sqrt(2) < rms < 2 * gain * traj.current[:, 0].max() / math.sqrt(2)
    assert values["settled_rms_vertical_track_m"] < 0.05 and values["settled_max_abs_cross_track_m"] < 0.5


def test_helix_descent_from_the_command_line_writes_its_results(tmp_path, capsys):
    out = tmp_path / "helix"
    assert cli.main(["simulate", "helix-descent", "--out", str(out), "--seed", "1"]) == 0
    printed = capsys.readouterr().out
    assert "the particle reached the end of the path (756.366 m of arclength" in printed
    for name in ("trajectory.nc", "scenario.toml", "metrics.json", "positions.png", "path_3d.png", "pitch_yaw.png"):
        assert (out / name).stat().st_size > 0, name
    again = scenario.load(out / "scenario.toml")
    assert again.path == scenario.builtin("helix-descent").path


def test_the_vertical_profile_of_a_helix_runs_along_its_horizontal_length():
    case = _short_helix(600.0, noise=scenario.MeasurementNoise(0.0, 0.0), current=current.ConstantCurrent())
    traj = simulate.simulate(case, seed=1)
    along_vrp, along_particle, marks = plots.along_path(traj, case.path.waypoints, case.path)
    radius, sweep = case.path.radius, case.path.sweep
    # the particle's horizontal progress is its arclength times cos(nu_p); the end is R sweep along
    np.testing.assert_allclose(along_particle, traj.varpi * math.cos(case.path.elevation), rtol=0, atol=1e-3)
    assert marks[0] == 0.0 and marks[1] == pytest.approx(radius * sweep, abs=1e-3)
    assert np.all(np.diff(along_particle) > 0) and np.abs(along_vrp - along_particle).max() < 2.0
    loop = scenario.builtin("vertical-loop")
    distance, depth = plots.along_path_of_route(loop.path)
    assert distance.min() == 0.0 and distance.max() == pytest.approx(140.0, abs=1e-9)  # the level legs: 0-140 m
    on_loop = depth > 10.0 + 1e-9  # a loop drawn as the circle it is: centre 60 m North, 50 m deep, radius 40 m
    assert on_loop.sum() > 100 and np.allclose(np.hypot(distance[on_loop] - 60, depth[on_loop] - 50), 40, atol=1e-9)


def test_body_errors_on_a_piece_are_the_distance_to_the_curve(rng):
    """The body origin's cross- and vertical-track errors are those at the nearest point of the piece."""
    row = _helix_piece()
    leg, varpi, position = ca.SX.sym("leg", curves.PIECE_LAYOUT.size), ca.SX.sym("varpi"), ca.SX.sym("p", 3)
    body = ca.Function("body", [leg, varpi, position], [curves.piece_of(leg).body_errors(position, varpi)])
    for _ in range(10):
        s = rng.uniform(10, 700)
        tangent, normal = (v[0] for v in curves.piece_frame(row, s))
        offset = 0.4 * normal + 0.3 * np.cross(tangent, normal)
        point = curves.piece_position(row, s)[0] + offset
        along, cross, vertical = np.array(body(row, s + rng.uniform(-1.5, 1.5), point)).ravel()
        assert along == pytest.approx(curves.nearest_arclength(row, point), abs=1e-7)
        assert math.hypot(cross, vertical) == pytest.approx(0.5, abs=1e-9)  # |offset| from the nearest point


def test_sweep_offsets_on_a_curved_path_are_in_the_first_piece_frame():
    """The sweep's initial offsets along, across and below the path at the helix's start (heading North, nu_p < 0)."""
    from vrpguide.simulation import factors

    case = scenario.builtin("helix-descent")
    nu = case.path.elevation
    start = np.array(case.initial_position)
    across = np.array(factors._initial(case, "cross_offset", 1.0).initial_position) - start
    below = np.array(factors._initial(case, "vertical_offset", 1.0).initial_position) - start
    along = np.array(factors._initial(case, "along_offset", 1.0).initial_position) - start
    np.testing.assert_allclose(across, [0.0, 1.0, 0.0], atol=1e-15)  # to the right of a northward path: East
    np.testing.assert_allclose(below, [math.sin(nu), 0.0, math.cos(nu)], atol=1e-15)
    np.testing.assert_allclose(along, [math.cos(nu), 0.0, -math.sin(nu)], atol=1e-15)
