"""Figures: derived angles against closed forms and CasADi, thinning, files in every format, labelled axes, ranges."""

import math
import re

import casadi as ca
import numpy as np
import pytest

from vrpguide import kinematics
from vrpguide.analysis import plots
from vrpguide.simulation import scenario, simulate

MAGIC = {"png": b"\x89PNG\r\n\x1a\n", "pdf": b"%PDF-", "svg": b"<?xml"}


class Record:
    """The few fields of a trajectory the derived quantities read."""

    labels = ("u", "v", "w", "p", "q", "r", "x", "y", "z", "phi", "theta", "psi")

    def __init__(self, state, current=None):
        self.state = np.atleast_2d(np.asarray(state, dtype=float))
        self.current = np.zeros((self.state.shape[0], 3)) if current is None else np.atleast_2d(current)
        self.steps = self.state.shape[0]

    def column(self, label):
        return self.state[:, self.labels.index(label)]


def _state(u=0.0, v=0.0, w=0.0, phi=0.0, theta=0.0, psi=0.0):
    return [u, v, w, 0, 0, 0, 0, 0, 0, phi, theta, psi]


def test_course_and_flight_path_closed_forms():
    # level, no roll: the course is the yaw plus the drift atan2(v, u); no climb
    chi, gamma = plots.course_angles(Record(_state(u=2.0, v=0.5, psi=0.3)))
    assert chi[0] == pytest.approx(0.3 + math.atan2(0.5, 2.0), abs=1e-15) and gamma[0] == pytest.approx(0.0, abs=1e-15)
    # pitched up, heave down the body: the flight path is theta - atan2(w, u) and the course the yaw
    chi, gamma = plots.course_angles(Record(_state(u=1.5, w=0.2, theta=0.1, psi=-2.0)))
    assert gamma[0] == pytest.approx(0.1 - math.atan2(0.2, 1.5), abs=1e-15) and chi[0] == pytest.approx(-2.0)


def test_ground_velocity_equals_the_zyx_rotation(rng):
    states = np.zeros((20, 12))
    states[:, :3] = rng.normal(0.0, 1.0, (20, 3))
    states[:, 9:12] = rng.uniform(-1.4, 1.4, (20, 3))
    velocity = plots.ground_velocity(Record(states))
    for k in range(20):
        rotation = np.array(ca.evalf(kinematics.euler_rotation(*states[k, 9:12])))
        np.testing.assert_allclose(velocity[k], rotation @ states[k, :3], rtol=0, atol=1e-14)


def test_flow_angles_relative_to_the_water(rng):
    from vrpguide.vehicles import remus100

    states = np.zeros((10, 12))
    states[:, :3] = rng.normal([1.5, 0.0, 0.0], 0.3, (10, 3))
    states[:, 11] = rng.uniform(-3.0, 3.0, 10)
    current = np.column_stack([rng.uniform(0, 0.6, 10), rng.uniform(-3, 3, 10), rng.normal(0, 0.05, 10)])
    speed, alpha, beta = plots.flow_angles(Record(states, current))
    for k in range(10):
        nu_c = np.array(ca.evalf(remus100.current_velocity(current[k], states[k, 11]))).ravel()
        u, v, w = states[k, :3] - nu_c[:3]
        assert speed[k] == pytest.approx(math.sqrt(u * u + v * v + w * w), rel=1e-14)
        assert alpha[k] == pytest.approx(math.atan2(w, u), abs=1e-14)
        assert beta[k] == pytest.approx(math.asin(v / math.sqrt(u * u + v * v + w * w)), abs=1e-14)


def test_thinning_keeps_every_bucket_extreme(rng):
    time = np.arange(100_001) * 0.05
    values = rng.normal(size=time.size)
    kept_time, kept = plots.thinned(time, values, 4000)
    assert kept.size <= 4000 + 100 and np.all(np.diff(kept_time) > 0)
    assert kept.max() == values.max() and kept.min() == values.min()
    np.testing.assert_array_equal(kept, values[np.searchsorted(time, kept_time)])
    short = np.arange(10.0)
    assert plots.thinned(short, short)[1] is not None and plots.thinned(short, short)[1].size == 10


def test_mathtext_symbols():
    assert plots.symbol("delta_r") == r"$\delta_{r}$" and plots.symbol("delta_bp") == r"$\delta_{bp}$"
    assert plots.symbol("n") == "$n$"


@pytest.fixture(scope="module")
def runs():
    result = {}
    for name in ("paper-current", "npsauv-survey"):
        case = scenario.builtin(name).replace(duration=260.0)
        result[name] = case, simulate.simulate(case, seed=2)
    return result


def _labelled(figure):
    """Every visible axes has x and y labels (and z in 3-D) with a unit in parentheses."""
    axes = [ax for ax in figure.axes if ax.get_visible()]
    assert axes
    for ax in axes:
        x_label = ax.get_xlabel() or next(  # a shared time axis is labelled once, at the bottom
            (other.get_xlabel() for other in ax.get_shared_x_axes().get_siblings(ax) if other.get_xlabel()), ""
        )
        labels = [x_label, ax.get_ylabel()] + ([ax.get_zlabel()] if hasattr(ax, "get_zlabel") else [])
        for label in labels:
            assert label and "(" in label and label.endswith(")"), (figure.get_suptitle(), labels)
    return axes


@pytest.mark.parametrize("name", ["paper-current", "npsauv-survey"])
def test_every_figure_has_labelled_axes_with_units(runs, name):
    case, traj = runs[name]
    figures = plots.figures(traj, case.path.waypoints, case.vehicle)
    assert set(figures) == {
        "positions", "track_errors", "pitch_yaw", "path_3d", "path_3d_equal", "vehicle_state", "actuators",
        "actuator_rates",
    }  # fmt: skip
    for figure in figures.values():  # (rendered to files in the tests below)
        _labelled(figure)
    inputs = case.vehicle.input_size
    assert len(figures["actuators"].axes) == inputs and len(figures["actuator_rates"].axes) == inputs
    assert [ax.get_ylabel() for ax in figures["actuators"].axes][-1] == "$n$ (rpm)"
    labels = [text.get_text() for ax in figures["pitch_yaw"].axes for text in ax.get_legend().get_texts()]
    assert any("course" in label for label in labels) and any("flight-path" in label for label in labels)


def test_the_rpm_axis_spans_the_used_range(runs):
    case, traj = runs["paper-current"]
    axes = plots.actuators(traj, case.vehicle).axes
    low, high = axes[2].get_ylim()
    used = traj.applied[:, 2]
    assert low <= used.min() and used.max() <= high
    assert low > 0.0  # not the -1525 rpm limit: the propeller never reverses here
    drawn = [line.get_ydata()[0] for line in axes[2].get_lines() if line.get_linestyle() == ":"]
    limit = case.vehicle.input_layout.fields[2].high[0]
    assert drawn == ([limit] if high >= limit else [])
    # the rudder saturates in this run: both its limits are drawn, in degrees
    rudder = sorted(line.get_ydata()[0] for line in axes[0].get_lines() if line.get_linestyle() == ":")
    assert rudder == pytest.approx([-20.0, 20.0])


def test_the_settled_zoom_is_narrower_than_the_whole_run(runs):
    from vrpguide.simulation import metrics

    _, traj = runs["paper-current"]
    axes = plots.track_errors(traj).axes
    settled = traj.errors[metrics.settled_mask(traj)]
    for k in range(3):
        whole, zoom = axes[2 * k], axes[2 * k + 1]
        assert "(cm)" in zoom.get_ylabel()
        low, high = zoom.get_ylim()
        assert low <= 100 * settled[:, k].min() and 100 * settled[:, k].max() <= high
        assert (high - low) / 100 < 0.5 * np.ptp(whole.get_ylim())


def test_the_horizontal_plane_is_fitted_to_the_path(runs):
    case, traj = runs["paper-current"]
    plan = plots.positions(traj, case.path.waypoints).axes[0]
    east, north = plan.get_xlim(), plan.get_ylim()
    points = np.vstack([case.path.waypoints, traj.vrp])
    assert east[0] <= points[:, 1].min() and points[:, 1].max() <= east[1]
    assert np.ptp(east) < 1.3 * np.ptp(points[:, 1]) + 0.2 * np.ptp(points[:, 0])  # not stretched to the figure
    assert plan.get_aspect() == 1.0 and north[0] <= points[:, 0].min()


def test_the_equal_3d_view_has_the_data_proportions(runs):
    case, traj = runs["paper-current"]
    for equal in (False, True):
        ax = plots.path_3d(traj, case.path.waypoints, equal=equal).axes[0]
        spans = [abs(np.ptp(limits)) for limits in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim())]
        box = ax.get_box_aspect()
        ratio = (box[2] / box[1]) / (spans[2] / spans[1])
        assert ratio == pytest.approx(1.0) if equal else ratio > 1.5  # depth exaggerated unless equal
        assert len(ax.get_lines()) >= 3  # waypoints, VRP and particle


def test_write_figures_as_png_at_the_given_dpi(tmp_path, runs, monkeypatch):
    from PIL import Image

    case, traj = runs["npsauv-survey"]
    made = {}
    every = plots.figures
    monkeypatch.setattr(plots, "figures", lambda *a, **k: made.setdefault("figures", every(*a, **k)))
    paths = plots.write_figures(traj.decimated(20), case.path.waypoints, tmp_path, case.vehicle, dpi=60)
    assert [path.name for path in paths] == [f"{name}.png" for name in made["figures"]] and len(paths) == 8
    for path, figure in zip(paths, made["figures"].values()):
        assert path.read_bytes()[:8] == MAGIC["png"]
        assert Image.open(path).size == pytest.approx(tuple(60 * figure.get_size_inches()), abs=1)


@pytest.mark.parametrize("format", ["pdf", "svg"])
def test_write_figures_as_pdf_and_svg(tmp_path, runs, monkeypatch, format):
    case, traj = runs["npsauv-survey"]
    every = plots.figures

    def some(*args, **kwargs):  # mathtext, a 3-D view and a figure legend: what a vector backend could trip on
        return {k: v for k, v in every(*args, **kwargs).items() if k in ("positions", "path_3d", "actuators")}

    monkeypatch.setattr(plots, "figures", some)
    paths = plots.write_figures(traj.decimated(20), case.path.waypoints, tmp_path, case.vehicle, format=format)
    assert [path.name for path in paths] == [f"{name}.{format}" for name in ("positions", "path_3d", "actuators")]
    for path in paths:
        assert path.read_bytes().lstrip()[: len(MAGIC[format])] == MAGIC[format]


def test_bad_format_and_dpi(tmp_path, runs):
    case, traj = runs["paper-current"]
    with pytest.raises(ValueError, match="format must be one of png, pdf, svg, got 'gif'"):
        plots.write_figures(traj, case.path.waypoints, tmp_path, case.vehicle, format="gif")
    with pytest.raises(ValueError, match="dpi must be a number > 0, got 0"):
        plots.write_figures(traj, case.path.waypoints, tmp_path, case.vehicle, dpi=0)


def test_rate_limits_are_drawn_in_degrees_per_second(runs):
    case, traj = runs["paper-current"]
    axes = plots.actuator_rates(traj, case.vehicle, rate_limits=(0.2, math.inf, 300.0)).axes
    dotted = [sorted(line.get_ydata()[0] for line in ax.get_lines() if line.get_linestyle() == ":") for ax in axes]
    assert dotted[0] == pytest.approx([-math.degrees(0.2), math.degrees(0.2)]) and dotted[1] == []
    assert dotted[2] == [-300.0, 300.0] and axes[2].get_ylabel() == "d$n$/dt (rpm/s)"


def test_a_course_is_drawn_on_the_branch_of_the_yaw():
    from vrpguide.analysis import plots

    yaw = np.array([0.0, 10.0, 180.0, 181.0, 0.0, -720.0])
    course = np.array([350.0, 12.0, -170.0, 541.0, 360.0, 5.0])
    drawn = plots._on_branch_of(yaw, course)
    np.testing.assert_allclose(drawn, [-10.0, 12.0, 190.0, 181.0, 0.0, -715.0])
    assert np.all(np.abs(drawn - yaw) <= 180.0)
    np.testing.assert_allclose((drawn - course) % 360.0, 0.0, atol=1e-12)


# --- a decimated record, empty records, titles and labels ---------------------------------------
def _panel_titles(figure):
    return [ax.get_title(loc="left") for ax in figure.axes]


def _legend_texts(figure):
    return [text.get_text() for text in figure.axes[0].get_legend().get_texts()]


@pytest.mark.parametrize("every", [7, 20])
def test_a_decimated_record_quotes_the_metrics_of_every_period(runs, every):
    """Saturation share and fin-rate RMS in the titles are those over every period (computed here from the full
    record), the kept rows' rates are said to be between kept rows, and a 2 s mean is drawn only over >= 3 rows."""
    case, traj = runs["npsauv-survey"]
    kept = traj.decimated(every)
    h = traj.step
    rates = plots.actuator_rates(kept, case.vehicle)
    for k, title in enumerate(_panel_titles(rates)):
        assert f"between kept rows (every {every} periods)" in title and "per period," not in title, title
        if traj.input_labels[k] in ("delta_r", "delta_s"):  # the fins: the metrics count their rate every period
            rms = math.degrees(float(np.sqrt(np.mean((np.diff(traj.applied[:, k]) / h) ** 2))))
            assert f", {rms:.3g} deg/s per period (metrics)" in title, title
    actuators = plots.actuators(kept, case.vehicle)
    for k, title in enumerate(_panel_titles(actuators)):
        share = 100.0 * np.count_nonzero(traj.saturated[:, k]) / traj.steps
        assert f"saturated {share:.1f} % of the time" in title, title
    spacing = every * h
    for figure in (rates, actuators):
        labels = _legend_texts(figure)
        assert labels[0] in (f"kept rows (every {every} periods)", f"between kept rows (every {every} periods)")
        assert ("2 s mean of the kept rows" in labels) == (round(2.0 / spacing) >= 3), labels


def test_the_saturation_share_differs_between_kept_rows_and_every_period(runs):
    """The case the test above relies on: 20th rows alone give another rudder share than every period."""
    _, traj = runs["npsauv-survey"]
    assert f"{100 * traj.saturated[::20, 0].mean():.1f}" != f"{100 * traj.saturated[:, 0].mean():.1f}"


def test_the_rate_titles_name_the_unit_of_the_mean(runs):
    case, traj = runs["paper-current"]
    for title, unit in zip(_panel_titles(plots.actuator_rates(traj, case.vehicle)), ("deg/s", "deg/s", "rpm/s")):
        assert re.search(rf"RMS \S+ {unit} per period, \S+ {unit} of the 2 s mean$", title), title


def test_fewer_than_two_rows_write_no_figures(tmp_path, runs, capsys):
    case, traj = runs["paper-current"]
    record = traj.decimated(100000)  # more than the run's steps: only the row of t = 0 is kept
    assert record.steps == 1
    assert plots.write_figures(record, case.path.waypoints, tmp_path, case.vehicle, dpi=40) == []
    assert list(tmp_path.iterdir()) == []
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "no figures written" in lines[0] and "1 row(s)" in lines[0], lines


@pytest.mark.parametrize("name", ["paper-current", "npsauv-survey"])
def test_the_actuator_titles_agree_with_what_is_drawn(runs, name):
    """The NPS AUV's inputs are commands to its actuator dynamics: figure and panels both say command."""
    case, traj = runs[name]
    commanded = case.vehicle.actuator_states
    for figure in (plots.actuators(traj, case.vehicle), plots.actuator_rates(traj, case.vehicle)):
        assert [("command" in title) for title in _panel_titles(figure)] == [commanded] * case.vehicle.input_size
        assert ("command" in figure.get_suptitle()) == commanded, figure.get_suptitle()
        assert "(applied)" not in figure.get_suptitle() or not commanded, figure.get_suptitle()


def test_coincident_waypoints_get_separate_labels():
    offsets = plots.label_offsets([0.0, 60.0, 60.0, 140.0], [10.0, 10.0, 10.0, 10.0], 150.0, 80.0)
    assert offsets[0] == offsets[1] == offsets[3] == (4, 4)
    assert abs(offsets[2][1] - offsets[1][1]) >= 10  # a 7 pt number's height apart


@pytest.fixture(scope="module")
def loop():
    case = scenario.builtin("vertical-loop").replace(duration=30.0)
    return case, simulate.simulate(case, seed=1)


def test_the_loop_positions_titles_fit_and_its_labels_do_not_overlap(loop):
    case, traj = loop
    figure = plots.positions(traj, case.path.waypoints, case.path)
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    width = figure.bbox.width
    for ax in figure.axes:
        if not ax.get_visible():
            continue
        box = ax.title.get_window_extent(renderer)
        assert box.x0 >= 0 and box.x1 <= width, ax.get_title()
        numbers = [t for t in ax.texts if t.get_text().isdigit()]
        boxes = [t.get_window_extent(renderer) for t in numbers]
        for i in range(len(boxes)):
            for j in range(i):
                assert not boxes[i].overlaps(boxes[j]), (ax.get_title(), numbers[i].get_text(), numbers[j].get_text())


def test_angles_are_drawn_relative_to_the_path_only_when_it_turns_more_than_once():
    from vrpguide.analysis import plots

    assert not plots.turns_more_than_once(np.array([0.0, 90.0, 350.0]))  # a waypoint mission's legs
    assert plots.turns_more_than_once(np.linspace(0.0, 1078.0, 50))  # three turns of a helix
    assert not plots.turns_more_than_once(np.zeros(0))
