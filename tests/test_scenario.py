"""Scenarios: the built-ins, TOML files, and invalid files with messages that name the field."""

import math
import tomllib

import numpy as np
import pytest

from vrpguide.guidance import curves
from vrpguide.simulation import current, scenario

VALID = """
name = "custom"
duration = 30.0
[path]
waypoints = [[0.0, 0.0, 0.0], [100.0, 0.0, 5.0], [200.0, 50.0, 5.0]]
acceptance_radius = 4.0
[guidance]
vrp = [2.0, 0.0, 0.0]
k_i = [0.01, 0.02, 0.02]
rate_limits = [inf, inf, inf]
[initial]
velocity = [1.5, 0, 0, 0, 0, 0]
[noise]
position_std = 0.0
[current]
kind = "constant"
speed = 0.3
direction = 1.0
"""


def test_builtins():
    assert {"mss-remus100", "paper-current", "paper-ideal"} <= set(scenario.builtin_names())
    assert scenario.builtin_names() == sorted(scenario.builtin_names())
    ideal, with_current, mss = (scenario.builtin(n) for n in ("paper-ideal", "paper-current", "mss-remus100"))
    assert ideal.initial_position == (0.0, 2.0, 0.0) and ideal.settings.k_i == (0.0, 0.0, 0.0)
    assert ideal.settings.particle_speed == 2.0 and ideal.noise.position_std == 0.1 and ideal.noise.attitude_std == 0.01
    assert isinstance(with_current.current, current.GaussMarkovCurrent)
    assert with_current.current.speed == 0.5 and with_current.current.direction == pytest.approx(math.pi / 2)
    assert all(k > 0 for k in with_current.settings.k_i)
    assert isinstance(mss.current, current.MssCurrentProfile) and mss.noise.position_std == 0.0
    np.testing.assert_array_equal(mss.path.waypoints[:, 0], [0, -20, -100, 0, 200, 200, 400])
    np.testing.assert_array_equal(mss.path.waypoints[:, 1], [0, 200, 600, 950, 1300, 1800, 2200])
    np.testing.assert_array_equal(mss.path.waypoints[:, 2], [0, 10, 100, 100, 50, 50, 50])
    assert mss.initial_attitude[2] == pytest.approx(math.atan2(200, -20))
    # The paper-ideal path has a steep 0 -> 50 m descent early on and several turns.
    depths = ideal.path.waypoints[:, 2]
    assert depths[0] == 0 and depths[2] == 50 and ideal.path.segment_lengths[:2].sum() / 2.0 < 160


def test_toml_file(tmp_path):
    file = tmp_path / "custom.toml"
    file.write_text(VALID)
    case = scenario.resolve(str(file))
    assert case.name == "custom" and case.duration == 30.0 and case.steps == 600
    assert case.settings.vrp == (2.0, 0.0, 0.0) and case.settings.rate_limits == (math.inf,) * 3
    assert case.current == current.ConstantCurrent(0.3, 1.0, 0.0)
    assert case.noise.position_std == 0.0 and case.noise.attitude_std == 0.01


@pytest.mark.parametrize(
    "edit, message",
    [
        (
            ("acceptance_radius = 4.0", "acceptance_radius = 400.0"),
            r"\[path\]: acceptance_radius must be smaller than half",
        ),
        (("vrp = [2.0, 0.0, 0.0]", "vrp = [0.0, 0.0, 0.0]"), r"\[guidance\]: vrp\[0\] \(eps_x\) must be >= 0.01 m"),
        (("vrp = [2.0, 0.0, 0.0]", "vrp = [1e-12, 0, 0]"), r"\[guidance\]: vrp\[0\] \(eps_x\) must be >= 0.01 m"),
        (("vrp = [2.0, 0.0, 0.0]", "vrp = [2.0, nan, 0.0]"), r"\[guidance\]: vrp\[1\] \(eps_y\) must be finite"),
        (("k_i = [0.01, 0.02, 0.02]", "k_i = [0.01, -0.02, 0.02]"), r"\[guidance\]: k_i\[1\] \(y_e\) must be >= 0"),
        (("k_i = [0.01, 0.02, 0.02]", "kp = [1, 1, 1]"), r"\[guidance\]: unknown field 'kp'"),
        (("duration = 30.0", "duration = -1.0"), r"top level: duration must be a finite number > 0"),
        (("position_std = 0.0", "position_std = -1.0"), r"\[noise\]: position_std must be a finite number >= 0"),
        (('kind = "constant"', 'kind = "tidal"'), r"\[current\] kind: must be one of"),
        (("speed = 0.3", "speed = -0.3"), r"\[current\]: current speed must be a finite number >= 0"),
        (("speed = 0.3", "speeed = 0.3"), r"\[current\]: unknown field 'speeed'"),
        (("velocity = [1.5, 0, 0, 0, 0, 0]", "velocity = [1.5, 0, 0]"), r"initial_velocity must be a vector with 6"),
        (
            ("velocity = [1.5, 0, 0, 0, 0, 0]", "attitude = [0, 1.5707963267948966, 0]"),
            r"initial_attitude\[1\] \(theta\)",
        ),
        (
            ("[[0.0, 0.0, 0.0], [100.0, 0.0, 5.0]", "[[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]"),
            r"\[path\]: waypoints 0 and 1 are coincident",
        ),
        (('name = "custom"', 'nom = "custom"'), r"top level: unknown field 'nom'"),
        (("duration = 30.0", "duration = [30"), "not valid TOML"),
        (("duration = 30.0", "duration = 0.01"), r"duration must span 1 to 5000000 steps"),
        (('kind = "constant"', 'kind = ["mss"]'), r"\[current\] kind: must be one of"),
        (
            ("rate_limits = [inf, inf, inf]", 'rate_limits = "fast"'),
            r"\[guidance\]: rate_limits must be a list of numbers, got the string 'fast'",
        ),
        (
            ("rate_limits = [inf, inf, inf]", "rate_limits = [inf, inf]"),
            r"\[guidance\]: rate_limits must have 3 entries for the Remus 100 \(delta_r, delta_s, n\)",
        ),
        (
            ('name = "custom"', 'name = "custom"\nvehicle = "submarine"'),
            r"top level: vehicle: unknown vehicle 'submarine'",
        ),
        (
            ("velocity = [1.5, 0, 0, 0, 0, 0]", 'velocity = "fast"'),
            r"\[initial\]: velocity must be a list of numbers, got the string 'fast'",
        ),
        (('name = "custom"', "name = 3"), r"top level: name must be a string"),
    ],
)
def test_invalid_files_name_the_field(tmp_path, edit, message):
    file = tmp_path / "bad.toml"
    old, new = edit
    assert old in VALID
    file.write_text(VALID.replace(old, new, 1))
    with pytest.raises(scenario.ScenarioError, match=message):
        scenario.load(file)


def test_missing_sections_and_names(tmp_path):
    with pytest.raises(scenario.ScenarioError, match="missing field 'path'"):
        scenario.from_dict({"name": "x"})
    with pytest.raises(scenario.ScenarioError, match="no built-in scenario 'paper'"):
        scenario.builtin("paper")
    with pytest.raises(scenario.ScenarioError, match="neither a built-in scenario"):
        scenario.resolve("paper")
    with pytest.raises(scenario.ScenarioError, match="no such file"):
        scenario.resolve(str(tmp_path / "absent.toml"))


def test_python_objects_and_replace():
    case = scenario.builtin("paper-ideal")
    changed = case.replace(duration=10.0, settings=case.settings.replace(particle_speed=1.5))
    assert changed.steps == 200 and changed.settings.particle_speed == 1.5 and case.duration == 900.0
    with pytest.raises(ValueError, match="particle_speed must be a finite number > 0"):
        case.settings.replace(particle_speed=0.0)
    with pytest.raises(ValueError, match=r"inner_gains\[4\] \(q\) must be > 0 \(1/s\).*actuated DOFs of the Remus 100"):
        case.replace(settings=case.settings.replace(inner_gains=(1, 1, 1, 1, 0, 1)))
    case.replace(settings=case.settings.replace(inner_gains=(1, 0, 0, 0, 1, 1)))  # unactuated DOFs may have K = 0
    with pytest.raises(ValueError, match="rate_limits must be numbers > 0"):
        case.settings.replace(rate_limits=(1.0, math.nan, 1.0))


# --- type checks of every field -----------------------------------------------------------
@pytest.mark.parametrize(
    "edit, message",
    [
        (("duration = 30.0", 'duration = "1200"'), r"top level: duration must be a number, got the string '1200'"),
        (("duration = 30.0", "duration = true"), r"top level: duration must be a number, got the boolean true"),
        (('name = "custom"', 'name = "custom"\ndescription = 4'), r"top level: description must be a string, got 4"),
        (
            ("vrp = [2.0, 0.0, 0.0]", 'k_p = ["0.2", 0.3, 0.3]'),
            r"\[guidance\]: k_p\[0\] must be a number, got the string '0.2'",
        ),
        (("vrp = [2.0, 0.0, 0.0]", "vrp = 2.0"), r"\[guidance\]: vrp must be a list of numbers, got 2.0"),
        (("vrp = [2.0, 0.0, 0.0]", "step = [0.05]"), r"\[guidance\]: step must be a number, got the list \[0.05\]"),
        (
            ("rate_limits = [inf, inf, inf]", 'rate_limits = ["1", 1.0, 1.0]'),
            r"\[guidance\]: rate_limits\[0\] must be a number, got the string '1'",
        ),
        (
            ("[200.0, 50.0, 5.0]]", '[200.0, "50", 5.0]]'),
            r"\[path\]: waypoints\[2\]\[1\] must be a number, got the string '50'",
        ),
        (
            ("[200.0, 50.0, 5.0]]", "200.0]"),
            r"\[path\]: waypoints\[2\] must be a list of numbers, got 200.0",
        ),
        (("acceptance_radius = 4.0", 'acceptance_radius = "4"'), r"\[path\]: acceptance_radius must be a number"),
        (
            ("velocity = [1.5, 0, 0, 0, 0, 0]", "velocity = [1.5, 0, 0, 0, 0, false]"),
            r"\[initial\]: velocity\[5\] must be a number, got the boolean false",
        ),
        (("velocity = [1.5, 0, 0, 0, 0, 0]", 'varpi = "0"'), r"\[initial\]: varpi must be a number"),
        (("position_std = 0.0", 'position_std = "0.1"'), r"\[noise\]: position_std must be a number"),
        (("speed = 0.3", 'speed = "0.3"'), r"\[current\]: speed must be a number, got the string '0.3'"),
        (('kind = "constant"', 'kind = "constant"\nvertical = [0.1]'), r"\[current\]: vertical must be a number"),
        (("[noise]", "noise = 3\n[other]"), r"top level: unknown field 'other'"),
        (
            ('name = "custom"', 'name = "custom"\nvehicle = {name = "remus100", mss_as_published = "yes"}'),
            r"top level: vehicle mss_as_published must be a boolean \(true or false\), got the string 'yes'",
        ),
        (('name = "custom"', 'name = "custom"\nvehicle = 3'), r"top level: vehicle must be a name or a table"),
    ],
)
def test_every_field_is_type_checked_by_name(tmp_path, edit, message):
    old, new = edit
    assert old in VALID
    file = tmp_path / "bad.toml"
    file.write_text(VALID.replace(old, new, 1))
    with pytest.raises(scenario.ScenarioError, match=message):
        scenario.load(file)


LOS = VALID.replace(
    "[initial]",
    """law = "alos3d"
[guidance.alos3d]
lookahead_horizontal = 15.0
smooth_projection = 1
[guidance.heading]
observer_gain = 0.6
[guidance.propeller]
command = 1250.0
ramp_rate = 2.0
[metrics]
start = 12.5
[initial]""",
)


def test_the_law_its_tables_and_the_metrics_start(tmp_path):
    from vrpguide.loop import los_settings

    file = tmp_path / "los.toml"
    file.write_text(LOS)
    case = scenario.load(file)
    assert case.law == "alos3d" and case.metrics_start == 12.5
    assert dict(case.los.alos3d) == {"lookahead_horizontal": 15.0, "smooth_projection": 1.0}
    layout = los_settings.parameter_layout(case.vehicle, "alos3d")
    values = layout.split(case.parameter_vector())
    assert values["lookahead_horizontal"][0] == 15.0 and values["lookahead_vertical"][0] == 20.0  # the default
    assert values["smooth_projection"][0] == 1.0 and values["heading_observer_gain"][0] == 0.6
    assert values["propeller_command"][0] == 1250.0 and values["propeller_ramp_rate"][0] == 2.0
    np.testing.assert_array_equal(values["vrp"], [2.0, 0.0, 0.0])  # shared with the VRP law's settings
    assert values["acceptance_radius"][0] == 4.0 and values["step"][0] == 0.05
    from vrpguide.loop import settings

    assert case.replace(law="vrp").parameter_vector().size == settings.parameter_layout(case.vehicle).size
    ilos = case.replace(law="ilos")
    ilos_values = los_settings.parameter_layout(case.vehicle, "ilos").split(ilos.parameter_vector())
    assert ilos_values["integral_gain_horizontal"][0] == 0.4 and "smooth_projection" not in ilos_values
    state = case.initial_state()
    assert state.size == 12 + 9 + 3 and state[12 + 2] == 0.0  # psi_d starts at the initial heading (0 here)
    assert state[12 + 8] == 0.0  # the ramp starts at the initial propeller speed


@pytest.mark.parametrize(
    "edit, message",
    [
        (
            ('law = "alos3d"', 'law = "pid"'),
            r"\[guidance\] law: must be one of vrp, vrp_sideslip, alos3d, ilos, got 'pid'",
        ),
        (("lookahead_horizontal = 15.0", "lookahead_horizontal = -1.0"), r"\[guidance.alos3d\]: lookahead_horizontal"),
        (("observer_gain = 0.6", "natural_frequency = 0.6"), r"\[guidance.heading\]: unknown parameter"),
        (("smooth_projection = 1", "smooth_projection = 2"), r"smooth_projection must be 0 or 1"),
        (("start = 12.5", "start = -1.0"), r"metrics_start must be a finite number >= 0"),
        (("start = 12.5", "begin = 12.5"), r"\[metrics\]: unknown field 'begin'"),
        (("command = 1250.0", 'command = "fast"'), r"propeller.command must be a number"),
    ],
)
def test_invalid_law_tables_name_the_field(tmp_path, edit, message):
    file = tmp_path / "bad.toml"
    old, new = edit
    assert old in LOS
    file.write_text(LOS.replace(old, new, 1))
    with pytest.raises(scenario.ScenarioError, match=message):
        scenario.load(file)


def test_a_section_that_is_not_a_table_is_named():
    with pytest.raises(scenario.ScenarioError, match=r"\[noise\] must be a table, got 3"):
        scenario.from_dict(
            {"name": "x", "path": {"waypoints": [[0, 0, 0], [10, 0, 0]], "acceptance_radius": 1}, "noise": 3}
        )


# --- angles in degrees --------------------------------------------------------------------
def _with(section_lines):
    """VALID with extra lines appended to the sections named in ``section_lines``."""
    text = VALID
    for section, lines in section_lines.items():
        text = text.replace(f"[{section}]\n", f"[{section}]\n{lines}\n", 1)
    return text


def test_degree_fields_equal_their_radian_fields():
    base = scenario.from_dict(tomllib.loads(VALID))
    in_degrees = scenario.from_dict(
        tomllib.loads(
            _with({"initial": "attitude_deg = [0.0, -10.0, 90.0]\nactuators_deg = [5.0, -3.0, 1000.0]"})
            .replace("velocity = [1.5, 0, 0, 0, 0, 0]", "velocity_deg = [1.5, 0.1, 0, 0, 0, 18.0]")
            .replace("direction = 1.0", "direction_deg = 180.0")
            .replace("rate_limits = [inf, inf, inf]", "rate_limits_deg = [10.0, 20.0, 500.0]")
            .replace("position_std = 0.0", "position_std = 0.0\nattitude_std_deg = 1.0")
        )
    )
    assert in_degrees.initial_attitude == (0.0, -math.pi / 18, math.pi / 2)
    assert in_degrees.initial_actuators == pytest.approx((5 * math.pi / 180, -3 * math.pi / 180, 1000.0), rel=1e-15)
    assert in_degrees.initial_actuators[2] == 1000.0  # rpm is not an angle
    # p, q, r are rates (deg/s -> rad/s); u, v, w stay in m/s
    assert in_degrees.initial_velocity == pytest.approx((1.5, 0.1, 0, 0, 0, math.pi / 10), rel=1e-15)
    assert in_degrees.current.direction == math.pi and base.current.direction == 1.0
    assert in_degrees.settings.rate_limits == pytest.approx((math.pi / 18, math.pi / 9, 500.0), rel=1e-15)
    assert in_degrees.noise.attitude_std == pytest.approx(math.pi / 180, rel=1e-15)


@pytest.mark.parametrize(
    "text, message",
    [
        (
            VALID.replace("direction = 1.0", "direction = 90.0"),
            r"\[current\]: direction = 90.0 rad is outside \[-2 pi, 2 pi\]; for degrees write direction_deg",
        ),
        (
            _with({"initial": "attitude = [0.0, 0.0, 90.0]"}),
            r"\[initial\]: attitude\[2\] = 90.0 rad is outside \[-2 pi, 2 pi\]; for degrees write attitude_deg",
        ),
        (
            _with({"initial": "actuators = [20.0, 0.0, 1000.0]"}),
            r"\[initial\]: actuators\[0\] = 20.0 rad is outside .* actuators_deg",
        ),
        (
            _with({"noise": "attitude_std = 10.0"}),
            r"\[noise\]: attitude_std = 10.0 rad is outside .* attitude_std_deg",
        ),
        (
            VALID.replace("direction = 1.0", "direction = 1.0\ndirection_deg = 57.0"),
            r"\[current\]: give direction \(rad\) or direction_deg \(deg\), not both",
        ),
        (
            VALID.replace("direction = 1.0", 'direction_deg = "90"'),
            r"\[current\]: direction_deg must be a number, got the string '90'",
        ),
        (VALID.replace("speed = 0.3", "speed_deg = 0.3"), r"\[current\]: unknown field 'speed_deg'"),
    ],
)
def test_angles_in_radians_beyond_two_pi_suggest_degrees(text, message):
    with pytest.raises(scenario.ScenarioError, match=message):
        scenario.from_dict(tomllib.loads(text))


@pytest.mark.parametrize(
    "text, message",
    [
        (
            VALID.replace("direction = 1.0", "direction_deg = 400.0"),
            r"\[current\]: direction_deg must be .* in \[-360.0",
        ),
        (
            VALID.replace('kind = "constant"', 'kind = "gauss-markov"').replace(
                "direction = 1.0", "direction_std_deg = -1"
            ),
            r"\[current\]: direction_std_deg must be a finite number in \[0.0, 360.0\] deg, got -1",
        ),
        (
            _with({"initial": "attitude_deg = [0.0, 0.0, 400.0]"}),
            r"\[initial\]: attitude_deg\[2\] must be .* deg, got 400",
        ),
        (
            _with({"initial": "actuators_deg = [-400.0, 0.0, 1000.0]"}),
            r"\[initial\]: actuators_deg\[0\] must be a finite number in \[-360.0, 360.0\] deg, got -400",
        ),
        (
            VALID.replace("velocity = [1.5, 0, 0, 0, 0, 0]", "velocity_deg = [1.5, 0, 0, 0, nan, 0]"),
            r"\[initial\]: velocity_deg\[4\] must be a finite number, got nan",
        ),
        (_with({"noise": "attitude_std_deg = 400.0"}), r"\[noise\]: attitude_std_deg must be .* \[0.0, 360.0\] deg"),
        (
            VALID.replace("rate_limits = [inf, inf, inf]", "rate_limits_deg = [-10.0, inf, 500.0]"),
            r"\[guidance\]: rate_limits_deg\[0\] must be a finite number > 0.0 deg/s, got -10",
        ),
    ],
)
def test_degree_fields_are_checked_as_written_in_degrees(text, message):
    """A ``_deg`` field out of range is named as written, with its range in degrees (no hint about radians)."""
    with pytest.raises(scenario.ScenarioError, match=message) as raised:
        scenario.from_dict(tomllib.loads(text))
    assert "radians" not in str(raised.value) and "rad)" not in str(raised.value)


@pytest.mark.parametrize(
    "field, message",
    [
        ("start_angle_deg = 400.0", r"\[path\]: start_angle_deg must be a finite number in \[-360.0, 360.0\] deg"),
        ("sweep_deg = 0.0", r"\[path\]: sweep_deg must be a finite number in \(0.0, 3600000.0\] deg, got 0.0"),
    ],
)
def test_path_degree_fields_are_checked_as_written_in_degrees(field, message):
    helix = 'name = "h"\n[path]\nkind = "helix"\ncentre = [0.0, 0.0, 10.0]\nradius = 20.0\nturns = 1.0\n'
    text = helix.replace("turns = 1.0\n", "") if field.startswith("sweep") else helix
    with pytest.raises(scenario.ScenarioError, match=message):
        scenario.from_dict(tomllib.loads(text + field + "\n"))


def test_infinite_rate_limits_in_degrees_mean_none():
    text = VALID.replace("rate_limits = [inf, inf, inf]", "rate_limits_deg = [inf, 90.0, inf]")
    assert scenario.from_dict(tomllib.loads(text)).settings.rate_limits == (math.inf, math.pi / 2, math.inf)


STEEP_START = """
name = "steep"
vehicle = "{vehicle}"
[path]
waypoints = [[0.0, 0.0, 0.0], [100.0, 0.0, 5.0], [200.0, 50.0, 5.0]]
{ending}
[initial]
{attitude}
"""


@pytest.mark.parametrize(
    "ending, attitude",
    [
        ("acceptance_radius = 4.0", "attitude = [0, 1.57, 0]"),  # 89.95 deg, straight legs
        ("turn_radius = 10.0", "attitude_deg = [0, 89.5, 0]"),  # curved: the loop would stop at step 0
        ("acceptance_radius = 4.0", "attitude_deg = [0, -89.0, 0]"),  # the limit itself
    ],
)
def test_an_euler_start_beyond_the_pitch_limit_is_refused_with_the_quaternion_hint(ending, attitude):
    """The closed loop's Euler-angle pitch limit is 89 deg (closed_loop.EULER_PITCH_LIMIT): the start must be within."""
    text = STEEP_START.format(vehicle="remus100", ending=ending, attitude=attitude)
    message = (
        r"\[initial\] attitude: initial_attitude\[1\] \(theta\) must be in \(-89, 89\) deg with Euler-angle "
        r'attitude.*set \[simulation\] attitude = "quaternion"'
    )
    with pytest.raises(scenario.ScenarioError, match=message):
        scenario.from_dict(tomllib.loads(text))
    quaternion = scenario.from_dict(tomllib.loads(text + '[simulation]\nattitude = "quaternion"\n'))
    assert abs(quaternion.initial_attitude[1]) >= math.radians(89.0)


def test_an_euler_start_inside_the_pitch_limit_is_accepted_and_the_nps_auv_gets_no_quaternion_hint():
    inside = STEEP_START.format(
        vehicle="remus100", ending="acceptance_radius = 4.0", attitude="attitude_deg = [0, 88.9, 0]"
    )
    assert scenario.from_dict(tomllib.loads(inside)).initial_attitude[1] == pytest.approx(math.radians(88.9))
    steep = STEEP_START.format(
        vehicle="npsauv", ending="acceptance_radius = 4.0", attitude="attitude_deg = [0, 89.5, 0]"
    )
    with pytest.raises(
        scenario.ScenarioError, match=r"theta.*the NPS AUV model has Euler-angle attitude only"
    ) as raised:
        scenario.from_dict(tomllib.loads(steep))
    assert "quaternion" not in str(raised.value)


def test_the_built_ins_start_level_within_the_pitch_limit():
    for name in scenario.builtin_names():
        assert scenario.builtin(name).initial_attitude[1] == 0.0


@pytest.mark.parametrize("eps_x, accepted", [(0.01, True), (0.0099, False), (1e-12, False), (-1.0, False)])
def test_the_vrp_lies_at_least_1_cm_ahead_of_the_origin(eps_x, accepted):
    from vrpguide.loop.settings import GuidanceSettings

    if accepted:
        assert GuidanceSettings(vrp=(eps_x, 0.0, 0.0)).vrp[0] == eps_x
    else:
        with pytest.raises(ValueError, match=r"vrp\[0\] \(eps_x\) must be >= 0.01 m, got"):
            GuidanceSettings(vrp=(eps_x, 0.0, 0.0))


def test_python_angles_beyond_two_pi_are_errors():
    with pytest.raises(ValueError, match=r"current direction must be an angle in radians .* math.radians: 1.5708 rad"):
        current.ConstantCurrent(speed=0.5, direction=90.0)
    with pytest.raises(ValueError, match=r"initial_attitude\[2\] \(psi\) must be an angle in radians"):
        scenario.builtin("paper-ideal").replace(initial_attitude=(0.0, 0.0, 90.0))


# --- writing a scenario as TOML -------------------------------------------------------------
def assert_same_scenario(back, case):
    """Every field of the two scenarios equal, arrays bit for bit, numbers with their values and types."""
    import dataclasses

    for field in dataclasses.fields(scenario.Scenario):
        a, b = getattr(back, field.name), getattr(case, field.name)
        if field.name == "path" and isinstance(b, curves.CurvedPath):  # the same kind and the same pieces, bit for bit
            assert type(a) is type(b) and a.finish == b.finish and a.pieces().tobytes() == b.pieces().tobytes()
        elif field.name == "path":
            assert a.waypoints.tobytes() == b.waypoints.tobytes() and a.acceptance_radius == b.acceptance_radius
        elif field.name == "vehicle":
            assert a is b
        else:
            assert type(a) is type(b) and a == b, field.name


def _round_trip(case):

    text = scenario.to_toml(case)
    back = scenario.from_dict(tomllib.loads(text), "written")
    assert_same_scenario(back, case)
    return text


@pytest.mark.parametrize("name", scenario.builtin_names())
def test_builtins_round_trip_through_toml(name):
    _round_trip(scenario.builtin(name))


def test_python_built_scenarios_round_trip_through_toml():
    from vrpguide import vehicles
    from vrpguide.guidance import mission
    from vrpguide.loop.settings import GuidanceSettings

    case = scenario.Scenario(
        name='odd "name"\twith a tab',
        description="two\nlines, unicode ψ and a DEL \x7f",
        path=mission.WaypointPath([[0.1, -0.2, 0.3], [100.0 / 3, 1e-7, 5.0], [200.0, 50.0, 7.25]], 1.0 / 3, "continue"),
        settings=GuidanceSettings(
            vrp=(1.25, 0.1, -0.05),
            k_i=(0.01, 0.02, 0.02),
            rate_limits=(0.2, math.inf, 300.0),
            integral_limit=(math.inf, 5.0, 5.0),
            step=0.02,
        ),  # fmt: skip
        vehicle=vehicles.get("remus100", mss_as_published=True),
        initial_velocity=(1.5, 0.0, 0.0, 0.0, 0.0, 0.01),
        initial_attitude=(0.0, 0.1, -math.pi),
        initial_actuators=(0.01, -0.02, 900.0),
        initial_varpi=0.5,
        current=current.GaussMarkovCurrent(speed=0.3, direction=-1.0, speed_std=0.0),
        noise=scenario.MeasurementNoise(0.0, 0.0),
        duration=61.5,
        model_scales=(("drag", 1.2), ("added_mass", 0.9)),
    )
    text = _round_trip(case)
    assert 'finish = "continue"' in text and "drag_scale = 1.2" in text
    assert 'vehicle = {name = "remus100", mss_as_published = true}' in text
    assert "rate_limits = [0.2, inf, 300.0]" in text and "varpi = 0.5" in text
    _round_trip(case.replace(current=current.MssCurrentProfile(), initial_varpi=None, vehicle=vehicles.get("npsauv"),
                             model_scales=(("hydrodynamic", 1.1),),
                             initial_actuators=(0.0,) * 5, settings=GuidanceSettings()))  # fmt: skip
    _round_trip(case.replace(current=current.ConstantCurrent(0.2, 3.0, 0.01)))


def test_to_toml_needs_a_vehicle_from_the_list():
    import dataclasses

    case = scenario.builtin("paper-ideal")
    handmade = dataclasses.replace(case.vehicle, origin=())
    with pytest.raises(ValueError, match="to_toml needs a vehicle built by vrpguide.vehicles.get"):
        scenario.to_toml(case.replace(vehicle=handmade))


def test_mss_remus100_runs_as_mss_does():
    from vrpguide.loop import los_settings

    case = scenario.builtin("mss-remus100")
    assert case.law == "vrp" and case.duration == 1400.0 and case.path.finish == "continue"
    assert case.metrics_start == 200.0 and case.initial_actuators[2] == 1000.0
    values = los_settings.parameter_layout(case.vehicle, "alos3d").split(case.replace(law="alos3d").parameter_vector())
    assert values["propeller_command"][0] == 1300.0 and values["propeller_ramp_rate"][0] * 0.05 == 0.1
