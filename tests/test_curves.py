"""Curved paths: the pieces' geometry against independent references, the path kinds, their scenario fields."""

import dataclasses
import math
import tomllib

import casadi as ca
import numpy as np
import pytest

from vrpguide.guidance import curves, path
from vrpguide.loop import closed_loop
from vrpguide.simulation import scenario

LAYOUT = curves.PIECE_LAYOUT


def _helix(**changes):
    values = dict(centre=(10.0, -5.0, 20.0), radius=15.0, climb_per_radian=-1.6, sweep=3 * 2 * math.pi,
                  direction="clockwise", start_angle=0.7)  # fmt: skip
    values.update(changes)
    return curves.HelixPath(**values)


def _random_piece(rng, curvature=None, torsion=None):
    tangent = rng.normal(size=3)
    normal = np.cross(tangent, rng.normal(size=3))
    kappa = rng.uniform(0.01, 0.2) if curvature is None else curvature
    tau = rng.uniform(-0.1, 0.1) if torsion is None else torsion
    return curves.piece_row(rng.uniform(-50, 50, 3), tangent, normal, kappa, tau, rng.uniform(10, 200))


def _symbolic(row, s):
    """The piece's SX expressions at ``s`` for the numeric ``row``: position, tangent and normal in closed form."""
    leg = ca.SX.sym("leg", LAYOUT.size)
    arclength = ca.SX.sym("s")
    piece = curves.piece_of(leg)
    f = ca.Function("f", [leg, arclength], [piece.position(arclength), piece.tangent_at(arclength),
                                            piece.normal_at(arclength)])  # fmt: skip
    return [np.array(v).ravel() for v in f(row, s)]


@pytest.mark.parametrize("direction", curves.DIRECTIONS)
def test_a_helix_piece_is_the_helix_expression_and_its_frame(direction):
    """The Frenet-Serret piece equals path.helix_position's expression (angle parametrization), with its frame."""
    helix = _helix(direction=direction)
    row = helix.pieces()[0]
    per_radian = helix.arclength_per_radian
    varpi, leg = ca.SX.sym("varpi"), ca.SX.sym("leg", LAYOUT.size)
    ours = curves.piece_of(leg).point(varpi)
    sign = 1.0 if direction == "clockwise" else -1.0

    def position(angle):  # the helix written independently: z falls by h per radian, the angle turns by sign
        return ca.DM(helix.centre) + ca.vertcat(
            15.0 * ca.cos(0.7 + sign * angle), 15.0 * ca.sin(0.7 + sign * angle), 1.6 * angle
        )

    reference = path.path_point(position, varpi)
    names = ("position", "tangent", "azimuth", "elevation", "azimuth_per_varpi", "elevation_per_varpi")
    f = ca.Function("f", [varpi, leg], [getattr(ours, n) for n in names])
    g = ca.Function("g", [varpi], [getattr(reference, n) for n in names])
    for angle in (0.0, 0.3, 2.0, 7.5, 18.0):
        a, b = f(angle * per_radian, row), g(angle)
        assert np.allclose(np.array(a[0]).ravel(), np.array(b[0]).ravel(), atol=1e-12)
        assert np.allclose(np.array(a[1]).ravel(), np.array(b[1]).ravel() / per_radian, atol=1e-14)  # unit speed
        assert abs(math.remainder(float(a[2] - b[2]), 2 * math.pi)) < 1e-13  # chi_p, eq. 8a
        assert abs(float(a[3] - b[3])) < 1e-14  # nu_p, eq. 8b
        assert abs(float(a[4]) - float(b[4]) / per_radian) < 1e-14 and abs(float(a[5])) < 1e-15
    assert float(g(1.0)[3]) == pytest.approx(helix.elevation, abs=1e-15) and helix.elevation < 0  # a descent
    assert float(f(0.0, row)[4]) == pytest.approx(sign / per_radian, rel=1e-12)  # chi_p turns 1 rad per radian


def test_the_numeric_twin_equals_the_expression(rng):
    for row in [_random_piece(rng), _random_piece(rng, torsion=0.0), _random_piece(rng, 0.0, 0.0)]:
        for s in (0.0, 3.7, float(row[LAYOUT.slice("length")][0])):
            position, tangent, normal = _symbolic(row, s)
            np.testing.assert_allclose(curves.piece_position(row, s)[0], position, rtol=0, atol=1e-12)
            t, n = curves.piece_frame(row, s)
            np.testing.assert_allclose(t[0], tangent, rtol=0, atol=1e-14)
            np.testing.assert_allclose(n[0], normal, rtol=0, atol=1e-14)


def test_a_piece_has_unit_speed_and_its_curvature_and_torsion_by_finite_differences(rng):
    """|p'| = 1, |p''| = kappa and the torsion (p' x p'') . p''' / kappa^2, central differences of the positions."""
    row = _random_piece(rng)
    kappa, tau = float(row[LAYOUT.slice("curvature")][0]), float(row[LAYOUT.slice("torsion")][0])
    step = 1e-2
    for s in (1.0, 20.0, 55.5):
        p = curves.piece_position(row, s + step * np.arange(-2, 3))
        first = (p[3] - p[1]) / (2 * step)
        second = (p[3] - 2 * p[2] + p[1]) / step**2
        third = (p[4] - 2 * p[3] + 2 * p[1] - p[0]) / (2 * step**3)
        assert np.linalg.norm(first) == pytest.approx(1.0, abs=1e-5)
        assert np.linalg.norm(second) == pytest.approx(kappa, rel=1e-4)
        assert np.cross(first, second) @ third / kappa**2 == pytest.approx(tau, rel=1e-3, abs=1e-6)


def test_straight_pieces_have_no_division_by_zero():
    row = curves.piece_row([1.0, 2.0, 3.0], [0.6, 0.8, 0.0], [0.0, 0.0, 1.0], 0.0, 0.0, 50.0)
    position, tangent, normal = _symbolic(row, 12.5)
    np.testing.assert_array_equal(position, [1.0 + 0.6 * 12.5, 2.0 + 0.8 * 12.5, 3.0])
    np.testing.assert_array_equal(tangent, [0.6, 0.8, 0.0])
    np.testing.assert_array_equal(normal, [0.0, 0.0, 1.0])


def test_helix_geometry_in_closed_form():
    helix = _helix()
    per_radian = math.hypot(15.0, 1.6)
    assert helix.length == pytest.approx(3 * 2 * math.pi * per_radian, rel=1e-15)
    start, end = helix.waypoints
    np.testing.assert_allclose(start, [10 + 15 * math.cos(0.7), -5 + 15 * math.sin(0.7), 20.0], atol=1e-12)
    np.testing.assert_allclose(end, [10 + 15 * math.cos(0.7), -5 + 15 * math.sin(0.7), 20 + 1.6 * 6 * math.pi],
                               atol=1e-9)  # fmt: skip
    points = helix.sample(spacing=0.2)[0]
    assert np.allclose(np.hypot(points[:, 0] - 10, points[:, 1] + 5), 15.0, atol=1e-9)  # on the cylinder
    assert helix.pieces()[0][LAYOUT.offset("last")] == 1.0
    keep = _helix(finish="continue")
    table = keep.pieces()
    assert table.shape == (2, LAYOUT.size) and keep.leg_count == 2 and keep.piece_count == 1
    # the extension continues the helix: its points are on the cylinder and still fall 1.6 m per radian
    extension = curves.piece_position(table[1], np.array([0.0, 100.0]))
    assert np.allclose(np.hypot(extension[:, 0] - 10, extension[:, 1] + 5), 15.0, atol=1e-8)
    assert extension[1, 2] - extension[0, 2] == pytest.approx(1.6 * 100.0 / per_radian, rel=1e-9)


def _fillet_reference(points, radius):
    """Lengths and tangent points of the fillets, from plane geometry: d = R tan(theta / 2), arc R theta."""
    directions = np.diff(points, axis=0)
    legs = np.linalg.norm(directions, axis=1)
    directions /= legs[:, None]
    angles = [math.acos(np.clip(directions[j - 1] @ directions[j], -1, 1)) for j in range(1, len(points) - 1)]
    setbacks = [radius * math.tan(a / 2) for a in angles]
    total = legs.sum() - sum(2 * d - radius * a for d, a in zip(setbacks, angles))
    return total, setbacks, directions


def test_filleted_waypoints_join_tangentially_with_arcs_of_the_radius():
    points = np.array(scenario.builtin("paper-current").path.waypoints)
    radius = 15.0
    route = curves.FilletedPath(points, radius)
    table = route.pieces()
    total, setbacks, directions = _fillet_reference(points, radius)
    assert route.length == pytest.approx(total, rel=1e-12)
    assert table.shape[0] == 2 * len(points) - 3
    for k in range(table.shape[0] - 1):  # G1: position and tangent continuous at every join
        end = float(table[k][LAYOUT.slice("length")][0])
        np.testing.assert_allclose(curves.piece_position(table[k], end)[0], table[k + 1][LAYOUT.slice("start")],
                                   atol=1e-9)  # fmt: skip
        np.testing.assert_allclose(curves.piece_frame(table[k], end)[0][0], table[k + 1][LAYOUT.slice("tangent")],
                                   atol=1e-12)  # fmt: skip
    for j, d in enumerate(setbacks, start=1):  # the arc at waypoint j starts d before it on the incoming leg
        arc = table[2 * j - 1]
        assert arc[LAYOUT.offset("curvature")] == 1 / radius
        np.testing.assert_allclose(arc[LAYOUT.slice("start")], points[j] - d * directions[j - 1], atol=1e-9)
        # every point of the arc is R from its centre, which is R from both legs' tangent points
        centre = arc[LAYOUT.slice("start")] + radius * arc[LAYOUT.slice("normal")]
        sampled = curves.piece_position(arc, np.linspace(0, arc[LAYOUT.offset("length")], 50))
        assert np.allclose(np.linalg.norm(sampled - centre, axis=1), radius, atol=1e-9)
    assert table[-1][LAYOUT.offset("last")] == 1.0 and not table[:-1, LAYOUT.offset("last")].any()


def test_collinear_waypoints_get_no_arc():
    route = curves.FilletedPath([[0, 0, 0], [50, 0, 0], [100, 0, 0], [100, 80, 0]], 10.0)
    assert route.pieces().shape[0] == 4  # two lines merged at the collinear waypoint are kept as two pieces
    assert route.length == pytest.approx(100 + 80 - 2 * 10 + 10 * math.pi / 2, rel=1e-12)


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: _helix(radius=0.0), r"radius must be a finite number in \(0.0, 1000000.0\] m, got 0.0"),
        (lambda: _helix(radius=-3), "radius must be"),
        (lambda: _helix(sweep=0.0), r"sweep must be a finite number in \(0.0, "),
        (lambda: _helix(direction="left"), r"direction must be one of \('clockwise', 'counterclockwise'\)"),
        (lambda: _helix(start_angle=90.0), r"start_angle must be an angle in radians in \[-2 pi, 2 pi\]"),
        (lambda: _helix(centre=(0, 0)), "centre must be a vector with 3 entries"),
        (lambda: _helix(finish="loop"), "finish must be one of"),
        (lambda: curves.FilletedPath([[0, 0, 0], [40, 0, 0], [40, 40, 0]], 50.0),
         r"turn_radius = 50.0 m is too large for leg 0 .* turn_radius must be in \(0, 40\] m"),
        (lambda: curves.FilletedPath([[0, 0, 0], [40, 0, 0], [0, 0, 0.0]], 5.0), "turns the path back"),
        (lambda: curves.FilletedPath([[0, 0, 0], [0, 0, 40.0]], 5.0), "is vertical"),
        (lambda: curves.FilletedPath([[0, 0, 0], [40, 0, 0]], 0.0), "turn_radius must be a finite number"),
        (lambda: curves.PiecewisePath([[0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 10], [11, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 5]]),
         "pieces 0 and 1 do not join: the end of piece 0 is 1 m"),
        (lambda: curves.PiecewisePath([[0, 0, 0, 1, 0, 0, 0, 1, 0.5, 0, 0, 10]]), "must be unit vectors"),
        (lambda: curves.PiecewisePath([[0, 0, 0, 1, 0, 0, 0, 0, 1, -0.1, 0, 10]]), "curvature must be >= 0"),
        (lambda: curves.PiecewisePath([[0, 0, 0, 1, 0, 0, 0, 0, 1, 1e-14, 0, 10]]), r"in \[1e-12, 1e\+06\] 1/m"),
        (lambda: curves.PiecewisePath([[0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0]]), r"length must be in \(0, "),
    ],
)  # fmt: skip
def test_invalid_paths_are_refused_naming_the_field_and_range(build, message):
    with pytest.raises(ValueError, match=message):
        build()


def _toml(path_table, extra=""):
    lines = ['name = "c"', "[path]"] + [f"{key} = {value}" for key, value in path_table.items()]
    return tomllib.loads("\n".join(lines) + "\n" + extra)


def test_helix_fields_of_a_scenario_file():
    data = _toml({"kind": '"helix"', "centre": "[0.0, 40.0, 0.0]", "radius": 40, "depth_change_per_turn": 20.0,
                  "turns": 3, "direction": '"counterclockwise"', "start_angle_deg": -90})  # fmt: skip
    route = scenario.from_dict(data).path
    assert isinstance(route, curves.HelixPath) and route.direction == "counterclockwise"
    assert route.climb_per_radian == -20.0 / (2 * math.pi) and route.sweep == 6 * math.pi
    assert route.start_angle == math.radians(-90)
    same = _toml({"kind": '"helix"', "centre": "[0.0, 40.0, 0.0]", "radius": 40.0,
                  "climb_per_radian": -20.0 / (2 * math.pi), "sweep_deg": 1080.0, "direction": '"counterclockwise"',
                  "start_angle": math.radians(-90)})  # fmt: skip
    assert scenario.from_dict(same).path == route
    arc = scenario.from_dict(_toml({"kind": '"arc"', "centre": "[0, 0, 5]", "radius": 20, "sweep_deg": 90})).path
    assert arc.kind == "arc" and arc.climb_per_radian == 0.0 and arc.length == pytest.approx(10 * math.pi)


@pytest.mark.parametrize(
    ("table", "message"),
    [
        ({"kind": '"spiral"'}, r"\[path\] kind: must be one of waypoints, helix, arc, pieces, got 'spiral'"),
        ({"kind": '"helix"', "radius": 5, "turns": 1}, r'\[path\] kind = "helix" needs centre'),
        ({"kind": '"helix"', "centre": "[0, 0, 0]", "turns": 1}, r'kind = "helix" needs radius'),
        ({"kind": '"helix"', "centre": "[0, 0, 0]", "radius": 5}, r"needs turns or sweep"),
        ({"kind": '"helix"', "centre": "[0, 0, 0]", "radius": 5, "turns": 1, "sweep": 1.0},
         "give turns or sweep, not turns and sweep"),
        ({"kind": '"helix"', "centre": "[0, 0, 0]", "radius": 5, "turns": 1, "climb_per_radian": 1,
          "depth_change_per_turn": 1}, "give climb_per_radian or depth_change_per_turn"),
        ({"kind": '"helix"', "centre": "[0, 0, 0]", "radius": '"5"', "turns": 1},
         "radius must be a number, got the string '5'"),
        ({"kind": '"helix"', "centre": "[0, 0, 0]", "radius": -5, "turns": 1}, r"\[path\]: radius must be"),
        ({"kind": '"helix"', "centre": "[0, 0, 0]", "radius": 5, "turns": 1, "start_angle": 90},
         "start_angle = 90 rad is outside .* write start_angle_deg"),
        ({"kind": '"helix"', "centre": "[0, 0, 0]", "radius": 5, "turns": 1, "waypoints": "[[0, 0, 0]]"},
         "unknown field 'waypoints'"),
        ({"waypoints": "[[0, 0, 0], [50, 0, 0]]", "acceptance_radius": 5, "turn_radius": 5},
         "give acceptance_radius or turn_radius, not acceptance_radius and turn_radius"),
        ({"waypoints": "[[0, 0, 0], [50, 0, 0]]"}, "needs acceptance_radius or turn_radius"),
        ({"kind": '"helix"', "centre": "[0, 0, 0]", "radius": 5, "turns": -1},
         r"\[path\]: turns must be a finite number in \(0.0, 10000.0\], got -1"),
        ({"kind": '"helix"', "centre": "[0, 0, 0]", "radius": 5, "turns": 1, "depth_change_per_turn": 1e9},
         r"depth_change_per_turn must be a finite number in \[-6283185.3\d*, 6283185.3\d*\] m, got 1"),
        ({"kind": '"helix"', "centre": "[0, 0, 0]", "radius": 5, "turns": 1, "start_angle_deg": "nan"},
         r"start_angle_deg must be a finite number in \[-360.0, 360.0\] deg, got nan"),
        ({"kind": '"helix"', "centre": "[0, 0, 0]", "radius": 5, "sweep_deg": -90},
         r"sweep_deg must be a finite number in \(0.0, 3600000.0\] deg, got -90"),
        ({"kind": '"arc"', "centre": "[0, 0, 0]", "radius": 5, "turns": 3, "depth_change_per_turn": 20.0},
         r'kind = "arc" is a circular arc \(no climb\): depth_change_per_turn must be 0, got 20.0'),
        ({"kind": '"helix"', "centre": "[0, 0, 0]", "radius": 5, "turns": 1}, r"\[initial\] varpi: initial_varpi "
         r"must be a finite number in \[0.0, 31.4\d*\] m \(the first piece\), got -1"),
    ],
)  # fmt: skip
def test_invalid_path_fields_name_the_field(table, message):
    if "varpi" in message:
        with pytest.raises(scenario.ScenarioError, match=message):
            scenario.from_dict(_toml(table, "[initial]\nvarpi = -1.0"))
        return
    with pytest.raises(scenario.ScenarioError, match=message):
        scenario.from_dict(_toml(table))


def test_filleted_waypoints_and_pieces_in_a_scenario_file():
    data = _toml({"waypoints": "[[0, 0, 0], [60, 0, 0], [60, 60, 10]]", "turn_radius": 8.0})
    route = scenario.from_dict(data).path
    assert isinstance(route, curves.FilletedPath) and route.turn_radius == 8.0
    loop = scenario.builtin("vertical-loop")
    assert isinstance(loop.path, curves.PiecewisePath) and loop.path.piece_count == 3 and loop.attitude == "quaternion"


@pytest.mark.parametrize(
    "route",
    [
        _helix(finish="continue"),
        _helix(kind="arc", climb_per_radian=0.0, sweep=1.0, direction="counterclockwise"),
        curves.FilletedPath([[0.1, 0, 0], [60, 1.0 / 3, 0], [60, 60, 10]], 7.5, "continue"),
        curves.vertical_loop((0.0, 0.0, 10.0), 0.3, 40.0, 60.0, 80.0),
    ],
)
def test_curved_paths_round_trip_through_toml(route):
    case = scenario.Scenario("round", path=route, attitude="quaternion")
    back = scenario.from_dict(tomllib.loads(scenario.to_toml(case)), "written")
    assert type(back.path) is type(route) and back.attitude == "quaternion" and back.path.finish == route.finish
    assert back.path.pieces().tobytes() == route.pieces().tobytes()
    assert scenario.to_toml(back) == scenario.to_toml(case)


def test_the_euler_attitude_refuses_a_path_through_the_vertical():
    loop = scenario.builtin("vertical-loop")
    with pytest.raises(
        ValueError, match=r'dives at 90 deg \(piece 1, 62.83 m .* set \[simulation\] attitude = "quaternion"'
    ):
        loop.replace(attitude="euler")
    text = scenario.to_toml(loop).replace('attitude = "quaternion"', 'attitude = "euler"')
    with pytest.raises(scenario.ScenarioError, match=r"\[path\]: the path dives at"):
        scenario.from_dict(tomllib.loads(text), "file")
    # a helix well within the limit is accepted with Euler angles
    assert scenario.Scenario("ok", path=_helix()).attitude == "euler"


def test_curved_paths_need_a_vrp_law():
    for law in ("alos3d", "ilos"):
        with pytest.raises(ValueError, match=f"the {law} law follows straight legs with Euler angles"):
            scenario.builtin("helix-descent").replace(law=law)
    assert scenario.builtin("helix-descent").replace(law="vrp_sideslip").law == "vrp_sideslip"


@pytest.mark.parametrize("kind", ["helix", "arc"])
def test_the_particle_starts_on_the_first_turn_of_a_circle_of_several_turns(kind):
    """A flat circle repeats itself every turn: the particle starts at the closed-form nearest point of turn 1."""
    text = scenario.builtin_path("helix-descent").read_text(encoding="utf-8")
    flat = text.replace("depth_change_per_turn = 20.0", "depth_change_per_turn = 0.0")
    case = scenario.from_dict(tomllib.loads(flat.replace('kind = "helix"', f'kind = "{kind}"')), "flat")
    assert case.path.length == pytest.approx(3 * 2 * math.pi * 40.0, rel=1e-12)
    vrp = np.array(case.initial_position) + np.array(case.settings.vrp)  # level, heading North
    angle = math.atan2(vrp[1] - 40.0, vrp[0]) - math.radians(-90.0)  # turned clockwise from the start
    layout = closed_loop.state_layout(case.vehicle, case.law, case.attitude)
    varpi = case.initial_state()[layout.slice("controller")][0]
    assert varpi == pytest.approx(40.0 * angle, abs=1e-9)


@pytest.mark.parametrize("depth", [0.6, 0.5, 0.3, -0.2])
def test_a_start_between_two_turns_of_a_helix_starts_the_particle_on_the_first(depth):
    """1 m per turn: a point ``depth`` below the start is nearer the second turn, but the particle starts on
    the first (brute force over the first half turn)."""
    route = _helix(centre=(0.0, 0.0, 0.0), radius=20.0, climb_per_radian=-1.0 / (2 * math.pi), sweep=3 * 2 * math.pi,
                   start_angle=0.0)  # fmt: skip
    row = route.pieces()[0]
    point = curves.piece_position(row, 0.0)[0] + [0.0, 0.0, depth]
    s = route.initial_arclength(point)
    grid = np.linspace(0.0, math.pi * route.arclength_per_radian, 2_000_001)
    brute = grid[np.argmin(np.linalg.norm(curves.piece_position(row, grid) - point, axis=1))]
    assert s == pytest.approx(brute, abs=1e-4) and s < 1.0
    # the whole path is still ahead of the particle: three turns
    assert route.length - s > 3 * 2 * math.pi * route.arclength_per_radian - 1.0


def test_the_steepest_point_of_a_piece_is_that_of_dense_sampling(rng):
    """The closed form of :func:`curves.steepest_point` against brute force (1e6 samples of the tangent)."""
    for _ in range(30):
        row = _random_piece(rng)
        s, elevation = curves.steepest_point(row)
        grid = np.linspace(0.0, row[LAYOUT.slice("length")][0], 1_000_001)
        tangents, _ = curves.piece_frame(row, grid)
        sampled = np.arctan2(-tangents[:, 2], np.hypot(tangents[:, 0], tangents[:, 1]))
        worst = int(np.argmax(np.abs(sampled)))
        assert abs(elevation) == pytest.approx(abs(sampled[worst]), abs=1e-9)
        assert abs(elevation) >= abs(sampled[worst]) - 1e-15
    # a vertical loop of radius 40 m diving first: straight down a quarter turn in, its steepest point
    loop = curves.vertical_loop((0.0, 0.0, 10.0), 0.0, 40.0, 60.0, 80.0).design_pieces()[1]
    assert curves.steepest_point(loop) == pytest.approx((40.0 * math.pi / 2, -math.pi / 2), abs=1e-12)
    # a helix about a vertical axis climbs at atan(h / R) everywhere
    assert curves.steepest_point(_helix().pieces()[0])[1] == pytest.approx(math.atan2(-1.6, 15.0), abs=1e-15)


def test_a_path_through_the_vertical_refuses_cross_and_vertical_track_integral_action():
    """The path frame turns 180 deg about a vertical tangent (chi_p jumps by pi): z_int[1:3] would push the
    wrong way after it, so such gains are refused; along-track integral action and any K_p are accepted."""
    loop = scenario.builtin("vertical-loop")
    for k_i in ((0.0, 0.05, 0.05), (0.0, 0.05, 0.0), (0.0, 0.0, 0.01)):
        settings = dataclasses.replace(loop.settings, k_i=k_i)
        with pytest.raises(ValueError, match=r"\[guidance\] k_i = .* passes the vertical .* k_i\[1\] and k_i\[2\]"):
            loop.replace(settings=settings)
    kept = loop.replace(settings=dataclasses.replace(loop.settings, k_i=(0.05, 0.0, 0.0), k_p=(0.2, 0.5, 0.1)))
    assert kept.settings.k_i == (0.05, 0.0, 0.0)
    text = scenario.to_toml(loop).replace("k_i = [0.0, 0.0, 0.0]", "k_i = [0.0, 0.05, 0.05]")
    with pytest.raises(scenario.ScenarioError, match=r"\[guidance\] k_i"):
        scenario.from_dict(tomllib.loads(text), "file")
    # a helix (never vertical) keeps its integral action
    assert scenario.builtin("helix-descent").settings.k_i[1] > 0


@pytest.mark.parametrize(
    ("row", "message"),
    [
        ([0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 10], "piece 0 is a vertical line: its azimuth chi_p"),
        ([0, 0, 0, 0, 0, -1, 1, 0, 0, 0, 0, 10], "piece 0 is a vertical line"),
        ([0, 0, 0, 1, 0, 0, 0, 0, 1, 1e200, 0, 10], r"curvature must be 0 or curvature in \[1e-12, 1e\+06\] 1/m"),
        ([0, 0, 0, 1, 0, 0, 0, 0, 1, 0.1, -2e6, 10], r"torsion must be 0 or \|torsion\| in \[1e-12, 1e\+06\]"),
        ([0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 1e300], r"length must be in \(0, 1e\+11\] m, got 1e\+300"),
    ],
)
def test_pieces_out_of_range_are_refused_naming_the_field_and_range(row, message):
    with pytest.raises(ValueError, match=message):
        curves.PiecewisePath([row])


def test_a_check_of_the_attitude_or_the_law_names_its_section_on_a_curved_path():
    helix = {"kind": '"helix"', "centre": "[0, 40, 0]", "radius": 40, "turns": 1}
    nps = tomllib.loads('name = "c"\nvehicle = "npsauv"\n[path]\n' + "\n".join(f"{k} = {v}" for k, v in helix.items())
                        + '\n[guidance]\nlaw = "ilos"\n[simulation]\nattitude = "quaternion"\n')  # fmt: skip
    with pytest.raises(scenario.ScenarioError, match=r"\[simulation\]: attitude 'quaternion': the NPS AUV"):
        scenario.from_dict(nps)
    with pytest.raises(scenario.ScenarioError, match=r"\[guidance\]: law 'ilos': the ilos law follows straight"):
        scenario.from_dict(_toml(helix, '[guidance]\nlaw = "ilos"'))
    with pytest.raises(scenario.ScenarioError, match=r"\[guidance\]: law 'alos3d'"):
        scenario.from_dict(_toml({"waypoints": "[[0, 0, 0], [50, 0, 0]]", "acceptance_radius": 5},
                                 '[guidance]\nlaw = "alos3d"\n[simulation]\nattitude = "quaternion"'))  # fmt: skip
