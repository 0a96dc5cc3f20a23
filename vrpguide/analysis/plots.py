"""Figures of a run for a report: the equivalents of the paper's Figs 4-9, the full state, the actuators.

* ``positions``: the VRP (blue) and the particle (dashed red) with the
  numbered waypoints in the horizontal plane (East right, North up, equal
  scale, limits fitted to the path) and in the vertical plane (North against
  depth, depth exaggerated and said so), with zoomed views where the two can
  be told apart: the convergence from the start and the largest switch
  transient (Figs 4 and 7).
* ``track_errors``: ``x_e``, ``y_e``, ``z_e`` over the whole run, and beside
  them zoomed to the settled samples (at least ``metrics.SETTLE_TIME`` after
  the start and each switch, unsettled spans shaded), so that centimetre
  errors are not hidden by the switch transients (Figs 5 and 9).
* ``pitch_yaw``: pitch ``theta`` with the flight-path angle ``gamma`` and the
  path elevation ``nu_p``; yaw ``psi`` with the course ``chi`` and the path
  azimuth ``chi_p`` (Figs 6 and 8: course against yaw is the crab into a current).
* ``path_3d``: path, VRP and particle in 3-D, depth down; depth exaggerated
  (said in the title) or at equal scale (``equal=True``).
* ``vehicle_state``: speed, ``u v w``, ``p q r``, ``phi``, ``theta`` and
  ``gamma``, ``psi`` and ``chi``, angle of attack ``alpha`` and sideslip ``beta``
  (relative to the water), depth.
* ``actuators`` and ``actuator_rates``: every input of the vehicle
  (``vehicle.input_layout``): applied values with their limits where they fall
  in the plotted range, and their rates, each with a 2 s moving mean over the
  per-period values (measurement noise makes the per-period commands chatter).
  For a vehicle with actuator dynamics (the NPS AUV) the inputs are the
  commands the actuators follow.

A record that kept only every ``K``-th row (``traj.keep_every > 1``) is drawn
from the kept rows, and said so: its rates are differences between kept rows
(every ``K`` periods), its moving means average the kept rows in the window
(drawn when at least :data:`MIN_MEAN_ROWS` fall in it), and the numbers in the
titles that the metrics count over every period (saturation time, fin-rate
RMS) are those the record carries (``traj.every_period_metrics``, see
:func:`vrpguide.simulation.metrics.metrics`).  :func:`write_figures` writes no
figure of a record with fewer than two rows (one line on stderr says so).

Derived quantities (from the true state; NED, BODY as the vehicle layout):
the velocity over ground ``v_N = R(eta) nu[0:3]`` with ``R = Rz(psi) Ry(theta)
Rx(phi)``, the course ``chi = atan2(v_E, v_N)`` and the flight-path angle
``gamma = atan2(-v_D, sqrt(v_N^2 + v_E^2))`` (:func:`course_angles`); the
velocity relative to the water ``nu_r = nu - nu_c`` with the current rotated by
yaw only, as the models of MSS do, the angle of attack ``alpha = atan2(w_r,
u_r)`` and the sideslip ``beta = asin(v_r / U_r)`` (:func:`flow_angles`).

On a curved path (``route``, a path of :mod:`vrpguide.guidance.curves`) the
designed path is drawn (grey) beside the particle, the vertical profile runs
over the horizontal distance along the path itself (:func:`along_path`), the
marked points are the path's (a helix's start and end), and the second zoom
shows the largest settled cross-track error |y_e|.

Built on ``matplotlib.figure.Figure`` with the Agg canvas: no global pyplot
state, no display needed.  :func:`write_figures` writes PNG, PDF or SVG.
"""

import json
import math
import pathlib
import sys
import textwrap

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle
from matplotlib.ticker import MaxNLocator

from vrpguide.guidance import curves
from vrpguide.simulation import metrics

BLUE, RED, GREEN, GREY, ORANGE, PURPLE = "tab:blue", "tab:red", "tab:green", "0.45", "tab:orange", "tab:purple"
FORMATS = ("png", "pdf", "svg")
DEFAULT_DPI = 200  # PNG resolution (dots per inch)
WIDTH = 7.2  # figure width (in): a full text width
MOVING_MEAN = 2.0  # s, window of the moving mean over the per-period actuator values
MIN_MEAN_ROWS = 3  # rows the moving mean needs in its window to be drawn (fewer: it would be the rows themselves)
DEGREES = 180.0 / math.pi
ZOOM_MARGIN = 0.15  # fraction of the data range added around zoomed views


def _figure(height, width=WIDTH):
    figure = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(figure)
    return figure


MAX_POINTS = 4000  # points per plotted time series; longer ones keep each bucket's extremes


def thinned(time, values, max_points=MAX_POINTS):
    """``(time, values)`` thinned to at most ``max_points`` points keeping the minimum and maximum of each bucket
    of samples, in time order: the drawn line covers the same band at a figure's resolution (NaN gaps kept)."""
    time, values = np.asarray(time), np.asarray(values, dtype=float)
    if time.size <= max_points or not np.all(np.isfinite(values)):
        return time, values
    size = -(-time.size // (max_points // 2))  # samples per bucket
    buckets = time.size // size
    body = values[: buckets * size].reshape(buckets, size)
    starts = np.arange(buckets) * size
    low, high = starts + np.argmin(body, axis=1), starts + np.argmax(body, axis=1)
    keep = np.column_stack([np.minimum(low, high), np.maximum(low, high)]).ravel()
    keep = np.concatenate([keep, np.arange(buckets * size, time.size)])
    return time[keep], values[keep]


def _series(ax, time, values, *style, **options):
    """``ax.plot`` of a time series, thinned by :func:`thinned`."""
    return ax.plot(*thinned(time, values), *style, **options)


def _grid(axes):
    axes.grid(True, alpha=0.3, linewidth=0.6)


def _switch_times(traj):
    return [traj.time[index] for index in metrics.event_indices(traj)[1:]]


def _mark_switches(axes, traj):
    for time in _switch_times(traj):
        for ax in axes:
            ax.axvline(time, color="0.75", linewidth=0.7, zorder=0)


def _time_axis(ax, traj):
    ax.set_xlabel("time t (s)")
    if traj.steps:
        ax.set_xlim(traj.time[0], traj.time[-1])


def _limits(values, margin=ZOOM_MARGIN, minimum=None):
    """``(low, high)`` of the finite ``values`` with a relative margin; at least ``minimum`` wide if given."""
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    if values.size == 0:
        return -1.0, 1.0
    low, high = float(values.min()), float(values.max())
    span = high - low
    if minimum is not None and span < minimum:
        centre = 0.5 * (low + high)
        low, high, span = centre - minimum / 2, centre + minimum / 2, minimum
    if span == 0.0:
        span = max(abs(low), 1.0)
    return low - margin * span, high + margin * span


# --- derived quantities -----------------------------------------------------------------------
def ground_velocity(traj):
    """``(N, 3)`` velocity over ground in NED, ``R(eta) nu[0:3]`` with ``R = Rz(psi) Ry(theta) Rx(phi)`` (m/s)."""
    u, v, w = (traj.column(label) for label in ("u", "v", "w"))
    phi, theta, psi = (traj.column(label) for label in ("phi", "theta", "psi"))
    cf, sf, ct, st, cp, sp = np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta), np.cos(psi), np.sin(psi)
    north = cp * ct * u + (cp * st * sf - sp * cf) * v + (cp * st * cf + sp * sf) * w
    east = sp * ct * u + (sp * st * sf + cp * cf) * v + (sp * st * cf - cp * sf) * w
    down = -st * u + ct * sf * v + ct * cf * w
    return np.column_stack([north, east, down])


def course_angles(traj):
    """``(chi, gamma)`` (rad): course ``atan2(v_E, v_N)`` and flight-path angle ``atan2(-v_D, |v_NE|)`` over ground."""
    velocity = ground_velocity(traj)
    chi = np.arctan2(velocity[:, 1], velocity[:, 0])
    gamma = np.arctan2(-velocity[:, 2], np.hypot(velocity[:, 0], velocity[:, 1]))
    return chi, gamma


def relative_velocity(traj):
    """``(N, 3)`` BODY velocity relative to the water ``[u_r, v_r, w_r]`` (m/s).

    ``nu_c = [V_c cos(beta_c - psi), V_c sin(beta_c - psi), w_c]``: the horizontal
    current rotated by yaw only and ``w_c`` added to heave, as in MSS's models.
    """
    speed, direction, heave = traj.current[:, 0], traj.current[:, 1], traj.current[:, 2]
    psi = traj.column("psi")
    return np.column_stack(
        [
            traj.column("u") - speed * np.cos(direction - psi),
            traj.column("v") - speed * np.sin(direction - psi),
            traj.column("w") - heave,
        ]
    )


def flow_angles(traj):
    """``(U_r, alpha, beta)``: speed through the water (m/s), angle of attack ``atan2(w_r, u_r)`` and sideslip
    ``asin(v_r / U_r)`` (rad), from :func:`relative_velocity` (zero current: relative to the ground)."""
    relative = relative_velocity(traj)
    speed = np.linalg.norm(relative, axis=1)
    alpha = np.arctan2(relative[:, 2], relative[:, 0])
    with np.errstate(invalid="ignore", divide="ignore"):
        beta = np.where(speed > 0, np.arcsin(np.clip(relative[:, 1] / speed, -1.0, 1.0)), 0.0)
    return speed, alpha, beta


def _quaternion(traj):
    """Whether ``traj`` was flown with quaternion attitude (its state carries the quaternion after the angles)."""
    return "eta_q" in traj.state_labels


def _has_current(traj):
    return bool(traj.steps) and bool(np.any(traj.current[:, 0] != 0) or np.any(traj.current[:, 2] != 0))


def _unwrapped_degrees(angles):
    return np.degrees(np.unwrap(angles)) if len(angles) else np.zeros(0)


def turns_more_than_once(angles_deg):
    """Whether ``angles_deg`` (unwrapped, deg) span more than a turn: then a figure draws angles relative to them."""
    return bool(len(angles_deg)) and float(np.ptp(angles_deg)) > 360.0


def _on_branch_of(reference, angles):
    """``angles`` (deg) moved by whole turns, sample by sample, to within 180 deg of ``reference`` (deg): a course
    drawn beside the yaw shows their difference (the crab angle), whichever way each was unwrapped."""
    return reference + (angles - reference + 180.0) % 360.0 - 180.0


def _moving_mean(values, samples):
    """Centred moving mean over ``samples`` samples (shorter windows at the ends)."""
    samples = min(samples, values.size)
    if samples <= 1:
        return values
    kernel = np.ones(samples)
    total = np.convolve(values, kernel, mode="same")
    count = np.convolve(np.ones_like(values), kernel, mode="same")
    return total / count


# --- positions (Figs 4 and 7) ----------------------------------------------------------------------
LABEL_OFFSET = 4  # points from a marked point to its number
LABEL_STEP = 11  # points between the numbers of points that would overlap (the later ones below the point)


def label_offsets(x, y, x_span, y_span, share=0.03):
    """Text offsets (points) of the numbers of the points ``(x, y)``: ``(4, 4)``, moved down ``LABEL_STEP`` points
    per earlier point closer than ``share`` of the axis spans ``x_span``, ``y_span`` in both directions (a loop's
    start and end waypoints coincide): below the point, inside axes whose top the path runs along."""
    offsets = []
    for k in range(len(x)):
        near = sum(abs(x[k] - x[j]) < share * x_span and abs(y[k] - y[j]) < share * y_span for j in range(k))
        offsets.append((LABEL_OFFSET, LABEL_OFFSET - LABEL_STEP * near))
    return offsets


def _label_points(ax, x, y, clip=True):
    """Number the points ``(x, y)`` of ``ax`` (after its limits are set), overlapping numbers moved apart."""
    x_span, y_span = np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim())
    for k, (a, b, offset) in enumerate(zip(x, y, label_offsets(x, y, x_span, y_span))):
        ax.annotate(f"{k}", (a, b), xytext=offset, textcoords="offset points", fontsize=7, color=RED, clip_on=clip)


def _curved(route):
    return isinstance(route, curves.CurvedPath)


def _zoom_windows(traj, curved=False):
    """Index ranges ``(title, begin, end)`` of the views where the VRP and the particle can be told apart.

    The start, until ``|eps|`` first falls below ``max(THRESHOLD, |eps(0)| / 10)`` (at least 20 s, at most
    120 s), and the switch with the largest error, from 10 s before it until the error is below a tenth of its
    peak (at most 40 s after it); on a curved path instead of the switch, 2.5 s on either side of the largest
    settled cross-track error ``|y_e|`` (the horizontal views show it; an along-track error lies along the path).
    """
    if traj.steps < 2:
        return []
    size = np.linalg.norm(traj.errors, axis=1)
    samples = int(round(20.0 / traj.step)), int(round(120.0 / traj.step))
    below = np.flatnonzero(size < max(metrics.THRESHOLD, 0.1 * size[0]))
    stop = int(below[0]) if below.size else traj.steps
    windows = [("start", 0, min(traj.steps, max(samples[0], min(samples[1], stop + 1))))]
    if curved:
        settled = metrics.settled_mask(traj)
        if settled.any():
            cross = np.where(settled, np.abs(traj.errors[:, 1]), -1.0)
            peak, half = int(np.argmax(cross)), int(round(2.5 / traj.step))
            windows.append(("largest settled |y_e|", max(0, peak - half), min(traj.steps, peak + half + 1)))
        return windows
    events = metrics.event_indices(traj)
    ranges = list(zip(events[1:], [*events[2:], traj.steps]))
    if ranges:
        peak, begin, end = max((float(size[b:e].max()), b, e) for b, e in ranges)
        late = np.flatnonzero(size[begin:end] > max(metrics.THRESHOLD, 0.1 * peak))
        stop = begin + (int(late[-1]) + 1 if late.size else 1)
        lead = max(0, begin - int(round(10.0 / traj.step)))
        windows.append(("worst switch", lead, min(end, stop + 1, begin + samples[0] * 2)))
    return windows


def positions(traj, waypoints, route=None):
    """Horizontal and vertical planes with zoomed views (Figs 4 and 7); ``route``: the path, when curved."""
    waypoints = np.asarray(waypoints, dtype=float)
    curved = _curved(route)
    designed = route.sample()[0] if curved else waypoints
    points = np.vstack([designed, traj.vrp, traj.particle]) if traj.steps else designed
    spans = np.ptp(points[:, :2], axis=0)
    pad = 0.07 * float(max(spans.max(), 1.0))
    north = (points[:, 0].min() - pad, points[:, 0].max() + pad)
    east = (points[:, 1].min() - pad, points[:, 1].max() + pad)
    aspect = (east[1] - east[0]) / (north[1] - north[0])  # width / height of the plan at equal scale
    windows = _zoom_windows(traj, curved)
    if aspect < 1.0:  # a northward path: the plan in a tall column on the left
        height = 7.6
        plan_width = min(0.5 * WIDTH - 0.9, max(1.4, (height - 0.9) * aspect)) + 0.9  # + the axis labels
        figure = _figure(height)
        grid = figure.add_gridspec(3, 2, width_ratios=(plan_width, WIDTH - plan_width))
        plan = figure.add_subplot(grid[:, 0])
        side = figure.add_subplot(grid[0, 1])
        zooms = [figure.add_subplot(grid[k + 1, 1]) for k in range(2)]
    else:  # an eastward path: the plan across the top
        plan_height = min(4.2, max(1.6, (WIDTH - 0.9) / aspect)) + 0.7
        figure = _figure(plan_height + 5.0)
        grid = figure.add_gridspec(3, 2, height_ratios=(plan_height, 2.0, 3.0))
        plan = figure.add_subplot(grid[0, :])
        side = figure.add_subplot(grid[1, :])
        zooms = [figure.add_subplot(grid[2, k]) for k in range(2)]
    if curved:
        plan.plot(designed[:, 1], designed[:, 0], color=GREY, linewidth=2.4, alpha=0.35, label="path")
    plan.plot(traj.vrp[:, 1], traj.vrp[:, 0], color=BLUE, linewidth=1.0, label="VRP")
    plan.plot(traj.particle[:, 1], traj.particle[:, 0], "--", color=RED, linewidth=0.9, label="particle")
    marks = "the path's start and end (numbered)" if isinstance(route, curves.HelixPath) else "waypoints (numbered)"
    plan.plot(waypoints[:, 1], waypoints[:, 0], "x", color=RED, markersize=6, label=marks)
    if traj.steps:
        plan.plot(traj.vrp[0, 1], traj.vrp[0, 0], "o", color=BLUE, markersize=4, label="start of the VRP")
    plan.set_xlim(*east)
    plan.set_ylim(*north)
    plan.set_aspect("equal", adjustable="box")
    _label_points(plan, waypoints[:, 1], waypoints[:, 0])
    plan.set_xlabel("East $y_0$ (m)")
    plan.set_ylabel("North $x_0$ (m)")
    title = "horizontal plane (equal scale; boxes: zooms)"
    if aspect < 1.0:  # the plan's column: the title wrapped to its width (9 pt text: about 4.6 pt per character)
        title = textwrap.fill(title, width=max(12, int(plan_width * 72 / 4.6) - 4))
    plan.set_title(title, fontsize=9)
    _grid(plan)

    along_vrp, along_particle, along_waypoints = along_path(traj, waypoints, route)
    if curved:
        points_along, depths = along_path_of_route(route)
        side.plot(points_along, depths, color=GREY, linewidth=2.4, alpha=0.35)
    side.plot(along_vrp, traj.vrp[:, 2], color=BLUE, linewidth=1.0)
    side.plot(along_particle, traj.particle[:, 2], "--", color=RED, linewidth=0.9)
    side.plot(along_waypoints, waypoints[:, 2], "x", color=RED, markersize=6)
    depth = _limits(points[:, 2], 0.12, minimum=2.0)
    side.set_xlim(*_limits(np.concatenate([along_waypoints, along_vrp]), 0.03))
    side.set_ylim(depth[1], depth[0])  # depth down
    _label_points(side, along_waypoints, waypoints[:, 2], clip=False)
    plane = _vertical_plane(route) if curved else None
    side.set_xlabel("horizontal distance along the path (m)" if plane is None else f"distance {plane[2]} (m)")
    side.set_ylabel("depth $z_0$ (m)")
    _grid(side)
    box = side.get_position()  # of the grid cell, before the layout makes room for labels: about right
    width, height = box.width * figure.get_figwidth(), box.height * figure.get_figheight()
    exaggeration = (height / (depth[1] - depth[0])) / (width / np.ptp(side.get_xlim()))
    if exaggeration < 1.5:  # a profile as deep as it is long (a loop): at equal scale, as it is
        side.set_aspect("equal", adjustable="box")
        side.set_title("vertical profile (equal scale)", fontsize=9)
    else:
        side.set_title(f"vertical profile (depth exaggerated about {exaggeration:.0f}x)", fontsize=9)

    for ax, window in zip(zooms, windows + [None] * (2 - len(windows))):
        if window is None:
            ax.set_visible(False)
            continue
        title, begin, end = window
        view = slice(begin, end)
        ax.plot(traj.vrp[view, 1], traj.vrp[view, 0], color=BLUE, linewidth=1.0)
        ax.plot(traj.particle[view, 1], traj.particle[view, 0], "--", color=RED, linewidth=0.9)
        both = np.vstack([traj.vrp[view], traj.particle[view]])
        inside = [k for k, p in enumerate(waypoints) if _inside(p, both)]
        ax.plot(waypoints[inside, 1], waypoints[inside, 0], "x", color=RED, markersize=6)
        e, n = _limits(both[:, 1], 0.12, minimum=0.5), _limits(both[:, 0], 0.12, minimum=0.5)
        stretch = (n[1] - n[0]) / (e[1] - e[0])
        if 1 / 3 <= stretch <= 3:
            ax.set_aspect("equal", adjustable="datalim")
            ax.update_datalim([(e[0], n[0]), (e[1], n[1])])
            scale = "equal scale"
        else:
            ax.set_xlim(*e)
            ax.set_ylim(*n)
            scale = f"East stretched {stretch:.0f}x" if stretch > 1 else f"North stretched {1 / stretch:.0f}x"
        ax.set_xlabel("East $y_0$ (m)")
        ax.set_ylabel("North $x_0$ (m)")
        ax.set_title(f"{title}, {traj.time[begin]:.0f}-{traj.time[end - 1]:.0f} s ({scale})", fontsize=8)
        _grid(ax)
        plan.add_patch(
            Rectangle((e[0], n[0]), e[1] - e[0], n[1] - n[0], fill=False, edgecolor=GREY, linewidth=0.8, zorder=5)
        )
    figure.suptitle(f"{traj.scenario}: VRP and particle positions (NED)", fontsize=11)
    figure.legend(*plan.get_legend_handles_labels(), loc="outside lower center", ncols=4, fontsize=8, frameon=False)
    return figure


def _horizontal_table(route, spacing=0.1):
    """Per row of the mission table: the arclengths sampled and the horizontal distance along the path there (m)."""
    table, tables, before = route.pieces(), [], 0.0
    for k, row in enumerate(table):
        length = float(row[curves.PIECE_LAYOUT.slice("length")][0])
        if k == table.shape[0] - 1 and route.finish == "continue":
            length = min(length, 1000.0)  # the extension: far enough for any plot
        s = np.linspace(0.0, length, max(2, int(math.ceil(length / spacing)) + 1))
        points = curves.piece_position(row, s)
        distance = before + np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points[:, :2], axis=0).T))])
        tables.append((s, distance, points))
        before = float(distance[-1])
    return tables


def _vertical_plane(route):
    """``(origin, direction, words)`` when the curved path ``route`` lies in one vertical plane (a loop, a dive)
    whose horizontal direction is ``direction`` (unit, NED), else None (the path turns horizontally)."""
    points = route.sample(spacing=1.0)[0][:, :2]
    centred = points - points.mean(axis=0)
    _, sizes, axes = np.linalg.svd(centred, full_matrices=False)
    if sizes.size < 2 or sizes[1] > 1e-6 * max(sizes[0], 1.0):
        return None
    direction = axes[0] if axes[0] @ (points[-1] - points[0]) >= 0 else -axes[0]
    angle = math.degrees(math.atan2(direction[1], direction[0])) % 360.0
    words = {0: "North", 90: "East", 180: "South", 270: "West"}.get(
        round(angle) % 360, f"along azimuth {angle:.0f} deg"
    )
    return points[0], direction, words if words.startswith("along") else f"to the {words}"


def _profile_distance(route, points):
    """The abscissa of ``points`` (NED) in the vertical profile of ``route``: along its vertical plane, or None."""
    plane = _vertical_plane(route)
    if plane is None:
        return None
    origin, direction, _ = plane
    return (np.asarray(points)[:, :2] - origin) @ direction


def along_path_of_route(route):
    """``(distance, depth)``: the curved path ``route`` drawn over the horizontal distance along it (m), or over
    the distance along its vertical plane when it lies in one (a loop is drawn as the circle it is)."""
    tables = _horizontal_table(route, spacing=0.5)[: route.piece_count]
    points = np.vstack([t[2] for t in tables])
    planar = _profile_distance(route, points)
    distance = np.concatenate([t[1] for t in tables]) if planar is None else planar
    return distance, points[:, 2]


def along_path(traj, waypoints, route=None):
    """Horizontal distance along the path (m) of the VRP, the particle and the waypoints.

    On a waypoint path the particle at ``varpi`` on segment ``k`` is at ``L_k +
    varpi cos(nu_p)`` (``L_k``: the horizontal length of the segments before
    ``k``).  On a curved path (``route``) it is the horizontal length of the
    path up to the particle's arclength on its piece, and each marked point is
    placed at the nearest point of the path.  The VRP is ``x_e cos(nu_p)``
    further along the tangent.  A curved path in one vertical plane (a loop)
    uses the distance along that plane instead, for the points themselves.
    """
    waypoints = np.asarray(waypoints, dtype=float)
    if _curved(route) and _vertical_plane(route) is not None:
        return (_profile_distance(route, traj.vrp), _profile_distance(route, traj.particle),
                _profile_distance(route, waypoints))  # fmt: skip
    if _curved(route):
        tables = _horizontal_table(route)
        particle = np.zeros(traj.steps)
        for k, (s, distance, _) in enumerate(tables):
            rows = traj.segment == k
            particle[rows] = np.interp(traj.varpi[rows], s, distance)
        path_points = np.vstack([t[2] for t in tables[: route.piece_count]])
        path_distance = np.concatenate([t[1] for t in tables[: route.piece_count]])
        nearest = [int(np.argmin(np.linalg.norm(path_points - point, axis=1))) for point in waypoints]
        elevation = np.cos(traj.path_angles[:, 1]) if traj.steps else np.zeros(0)
        return particle + traj.errors[:, 0] * elevation, particle, path_distance[nearest]
    lengths = np.hypot(*np.diff(waypoints[:, :2], axis=0).T)
    starts = np.concatenate([[0.0], np.cumsum(lengths)])
    if not traj.steps:
        return np.zeros(0), np.zeros(0), starts
    elevation = np.cos(traj.path_angles[:, 1])
    particle = starts[np.clip(traj.segment, 0, lengths.size)] + traj.varpi * elevation
    return particle + traj.errors[:, 0] * elevation, particle, starts


def _inside(point, track):
    low, high = track.min(axis=0) - 2.0, track.max(axis=0) + 2.0
    return bool(np.all(point[:2] >= low[:2]) and np.all(point[:2] <= high[:2]))


# --- track errors (Figs 5 and 9) --------------------------------------------------------------------
def track_errors(traj, curved=False):
    """Track errors over the whole run and zoomed to the settled samples (Figs 5 and 9); ``curved``: on pieces."""
    figure = _figure(7.0)
    axes = figure.subplots(3, 2, sharex=True)
    settled = metrics.settled_mask(traj)
    names = (("x_e", "along-track"), ("y_e", "cross-track"), ("z_e", "vertical-track"))
    values = traj.errors[settled] if settled.any() else np.zeros((0, 3))
    zoom_span = float(np.max(np.abs(values))) if values.size else 0.0
    scale, unit = (100.0, "cm") if zoom_span < 0.5 else (1.0, "m")
    for k, (symbol, meaning) in enumerate(names):
        whole, zoom = axes[k]
        label = f"${symbol[0]}_{symbol[2]}$"
        _series(whole, traj.time, traj.errors[:, k], color=BLUE, linewidth=0.7)
        whole.set_ylabel(f"{meaning} {label} (m)")
        _series(zoom, traj.time, traj.errors[:, k] * scale, color="0.65", linewidth=0.6)
        _series(zoom, traj.time, np.where(settled, traj.errors[:, k] * scale, np.nan), color=BLUE, linewidth=0.7)
        if values.size:
            low, high = _limits(values[:, k] * scale, 0.1, minimum=0.2 if unit == "cm" else 0.002)
            zoom.set_ylim(low, high)
            rms = float(np.sqrt(np.mean(values[:, k] ** 2))) * scale
            zoom.text(
                0.99, 0.04, f"settled RMS {rms:.2g} {unit}", transform=zoom.transAxes, ha="right", va="bottom",
                fontsize=7, bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.8, "pad": 1.5},
            )  # fmt: skip
        zoom.set_ylabel(f"{label} ({unit})")
        _shade_unsettled(zoom, traj, settled)
        for ax in (whole, zoom):
            _grid(ax)
            ax.axhline(0.0, color="0.3", linewidth=0.5)
    _mark_switches(axes.ravel(), traj)
    axes[0, 0].set_title(f"whole run (grey lines: {'piece' if curved else 'waypoint'} switches)", fontsize=9)
    axes[0, 1].set_title(f"settled (shaded: the first {metrics.SETTLE_TIME:.0f} s of a segment)", fontsize=9)
    for ax in axes[-1]:
        _time_axis(ax, traj)
    figure.suptitle(f"{traj.scenario}: true track errors (path frame)", fontsize=11)
    return figure


def _shade_unsettled(ax, traj, settled):
    if not traj.steps:
        return
    edges = np.flatnonzero(np.diff(np.concatenate([[1], settled.astype(int), [1]])))
    for begin, end in zip(edges[::2], edges[1::2]):
        ax.axvspan(traj.time[begin], traj.time[min(end, traj.steps) - 1], color="0.85", alpha=0.6, linewidth=0)


# --- attitude and course (Figs 6 and 8) ------------------------------------------------------------
def pitch_yaw(traj):
    """Pitch, flight-path angle and path elevation; yaw, course and path azimuth (Figs 6 and 8)."""
    figure = _figure(5.6)
    top, bottom = figure.subplots(2, 1, sharex=True)
    chi, gamma = course_angles(traj)
    _series(top, traj.time, np.degrees(traj.column("theta")), color=BLUE, linewidth=0.9, label=r"pitch $\theta$")
    _series(top, traj.time, np.degrees(gamma), color=GREEN, linewidth=0.9, label=r"flight-path angle $\gamma$")
    top.plot(
        traj.time, np.degrees(traj.path_angles[:, 1]), "--", color=RED, linewidth=1.0, label=r"path elevation $\nu_p$"
    )
    top.set_ylabel(r"$\theta$, $\gamma$, $\nu_p$ (deg)")
    top.legend(loc="best", fontsize=8)
    psi = _unwrapped_degrees(traj.column("psi"))
    reference = _unwrapped_degrees(traj.path_angles[:, 0])
    relative = turns_more_than_once(reference)
    span = float(np.ptp(reference)) if relative else 0.0
    course = _unwrapped_degrees(chi)
    course, reference = _on_branch_of(psi, course), _on_branch_of(psi, reference)  # the same branch for all three
    if relative:  # a helix: the angles grow by turns; their differences (the crab angles) are what can be read
        psi, course, reference = psi - reference, course - reference, np.zeros_like(reference)
    _series(bottom, traj.time, psi, color=BLUE, linewidth=0.9, label=r"yaw $\psi$" + (r" $-\ \chi_p$" * relative))
    _series(bottom, traj.time, course, color=GREEN, linewidth=0.9,
            label=r"course $\chi$ (over ground)" + (r" $-\ \chi_p$" * relative))  # fmt: skip
    _series(bottom, traj.time, reference, "--", color=RED, linewidth=1.0, label=r"path azimuth $\chi_p$"
            + (" (the zero line)" * relative))  # fmt: skip
    bottom.set_ylabel(r"$\psi$, $\chi$ relative to $\chi_p$ (deg)" if relative else r"$\psi$, $\chi$, $\chi_p$ (deg)")
    bottom.legend(loc="best", fontsize=8)
    for ax in (top, bottom):
        _grid(ax)
    _mark_switches((top, bottom), traj)
    _time_axis(bottom, traj)
    top.set_title("pitch against flight path and path elevation", fontsize=9)
    title = "yaw against course and path azimuth (their difference: the crab angle)"
    if relative:
        title = f"yaw and course relative to the path azimuth, which turns {span:.0f} deg"
    bottom.set_title(title, fontsize=9)
    note = "\n(ZYX angles of the quaternion, |theta| <= 90 deg: past the vertical psi and phi turn 180 deg)"
    figure.suptitle(f"{traj.scenario}: attitude, course and path angles{note if _quaternion(traj) else ''}",
                    fontsize=11 if not _quaternion(traj) else 9)  # fmt: skip
    return figure


# --- 3-D ---------------------------------------------------------------------------------------------
def path_3d(traj, waypoints, equal=False, route=None):
    """Path, VRP and particle in 3-D (NED, depth pointing down); ``route``: the path, when curved.

    East and North are always at equal scale; the depth is exaggerated so
    that the box is at least ``0.3`` times as high as it is long (said in the
    title), or at equal scale too with ``equal=True``.
    """
    waypoints = np.asarray(waypoints, dtype=float)
    figure = _figure(4.8)
    ax = figure.add_subplot(1, 1, 1, projection="3d")
    if _curved(route):
        designed = route.sample()[0]
        ax.plot(designed[:, 1], designed[:, 0], designed[:, 2], color=GREY, linewidth=2.0, alpha=0.4, label="path")
        ax.plot(waypoints[:, 1], waypoints[:, 0], waypoints[:, 2], "x", color=GREY, label="marked points")
        waypoints = np.vstack([waypoints, designed])
    else:
        ax.plot(waypoints[:, 1], waypoints[:, 0], waypoints[:, 2], "x:", color=GREY, linewidth=0.8, label="waypoints")
    ax.plot(traj.vrp[:, 1], traj.vrp[:, 0], traj.vrp[:, 2], color=BLUE, linewidth=1.1, label="VRP")
    ax.plot(traj.particle[:, 1], traj.particle[:, 0], traj.particle[:, 2], "--", color=RED, linewidth=0.9,
            label="particle")  # fmt: skip
    if traj.steps:
        ax.plot(*traj.vrp[0, [1, 0, 2]], "o", color=BLUE, markersize=4, label="start")
    points = np.vstack([waypoints, traj.vrp, traj.particle]) if traj.steps else waypoints
    pad = 0.04 * float(max(np.ptp(points[:, :2], axis=0).max(), 1.0))
    spans = [(points[:, k].min() - pad, points[:, k].max() + pad) for k in (1, 0)]
    spans.append(_limits(points[:, 2], 0.05, minimum=1.0))
    widths = [high - low for low, high in spans]
    height = widths[2] if equal else max(widths[2], 0.3 * max(widths[:2]))
    ax.set_box_aspect((widths[0], widths[1], height), zoom=1.0)
    ax.set_xlim(*spans[0])
    ax.set_ylim(*spans[1])
    ax.set_zlim(spans[2][1], spans[2][0])  # depth down
    exaggeration = height / widths[2]
    scale = f"depth exaggerated {exaggeration:.0f}x" if exaggeration > 1.05 else "equal scale"
    for axis, width in zip((ax.xaxis, ax.yaxis, ax.zaxis), (widths[0], widths[1], height)):
        axis.set_major_locator(MaxNLocator(max(2, min(5, int(8 * width / max(widths[0], widths[1], height))))))
    ax.view_init(elev=22, azim=-35 if widths[1] > widths[0] else -65)
    ax.set_xlabel("East $y_0$ (m)", labelpad=8)
    ax.set_ylabel("North $x_0$ (m)", labelpad=8)
    ax.set_zlabel("depth $z_0$ (m)", labelpad=8)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(f"{traj.scenario}: 3-D path ({scale})", fontsize=11)
    return figure


# --- the full state ----------------------------------------------------------------------------------
def vehicle_state(traj):
    """Speed, BODY velocities and rates, Euler angles with course and flight path, alpha and beta, depth."""
    figure = _figure(8.6)
    axes = figure.subplots(4, 2, sharex=True)
    chi, gamma = course_angles(traj)
    water_speed, alpha, beta = flow_angles(traj)
    current = _has_current(traj)
    relative = "relative to the water" if current else "no current: water = ground"
    ax = axes[0, 0]
    _series(ax, traj.time, traj.speed, color=BLUE, linewidth=0.9, label="$U$ over ground")
    if current:
        _series(ax, traj.time, water_speed, color=ORANGE, linewidth=0.9, label="$U_r$ through the water")
    _series(ax, traj.time, traj.column("u"), "--", color=GREEN, linewidth=0.9, label="surge $u$")
    ax.set_ylabel("speed (m/s)")
    ax = axes[0, 1]
    _series(ax, traj.time, traj.column("v"), color=BLUE, linewidth=0.9, label="sway $v$")
    _series(ax, traj.time, traj.column("w"), color=GREEN, linewidth=0.9, label="heave $w$")
    ax.set_ylabel("velocity (m/s)")
    ax = axes[1, 0]
    for label, color in (("p", BLUE), ("q", GREEN), ("r", RED)):
        _series(ax, traj.time, np.degrees(traj.column(label)), color=color, linewidth=0.8, label=f"${label}$")
    ax.set_ylabel("$p$, $q$, $r$ (deg/s)")
    ax = axes[1, 1]
    _series(ax, traj.time, np.degrees(traj.column("phi")), color=BLUE, linewidth=0.9, label=r"roll $\phi$")
    ax.set_ylabel(r"$\phi$ (deg)")
    if _quaternion(traj):
        ax.set_title(r"from the quaternion: near $\theta = \pm 90$ deg only $\psi \mp \phi$ is defined", fontsize=7)
    ax = axes[2, 0]
    _series(ax, traj.time, np.degrees(traj.column("theta")), color=BLUE, linewidth=0.9, label=r"pitch $\theta$")
    _series(ax, traj.time, np.degrees(gamma), color=GREEN, linewidth=0.9, label=r"flight path $\gamma$")
    ax.set_ylabel(r"$\theta$, $\gamma$ (deg)")
    ax = axes[2, 1]
    psi = _unwrapped_degrees(traj.column("psi"))
    course = _on_branch_of(psi, _unwrapped_degrees(chi))
    _series(ax, traj.time, psi, color=BLUE, linewidth=0.9, label=r"yaw $\psi$")
    _series(ax, traj.time, course, color=GREEN, linewidth=0.9, label=r"course $\chi$")
    ax.set_ylabel(r"$\psi$, $\chi$ (deg)")
    ax = axes[3, 0]
    _series(ax, traj.time, np.degrees(alpha), color=BLUE, linewidth=0.8, label=r"attack $\alpha$")
    _series(ax, traj.time, np.degrees(beta), color=GREEN, linewidth=0.8, label=r"sideslip $\beta$")
    ax.set_ylabel(r"$\alpha$, $\beta$ (deg)")
    ax = axes[3, 1]
    _series(ax, traj.time, traj.column("z"), color=BLUE, linewidth=0.9, label="vehicle $z$")
    _series(ax, traj.time, traj.particle[:, 2], "--", color=RED, linewidth=0.9, label="particle")
    ax.invert_yaxis()
    ax.set_ylabel("depth $z$ (m)")
    for ax in axes.ravel():
        _grid(ax)
        ax.legend(loc="best", fontsize=7)
    axes[3, 0].legend(loc="best", fontsize=7, title=relative, title_fontsize=7)
    _mark_switches(axes.ravel(), traj)
    for ax in axes[-1]:
        _time_axis(ax, traj)
    figure.suptitle(
        f"{traj.scenario}: vehicle state (BODY velocities, ZYX Euler angles; "
        r"$\alpha$ = atan2($w_r$, $u_r$), $\beta$ = asin($v_r/U_r$))",
        fontsize=10,
    )
    return figure


# --- actuators ---------------------------------------------------------------------------------------
GREEK = ("alpha", "beta", "gamma", "delta", "epsilon", "theta", "phi", "psi", "chi", "nu", "omega", "tau")


def symbol(label):
    """A label such as ``delta_r`` or ``delta_bp`` as mathtext (``$\\delta_{bp}$``); others in italics."""
    head, _, tail = label.partition("_")
    head = f"\\{head}" if head in GREEK else head
    return f"${head}_{{{tail}}}$" if tail else f"${head}$"


def _input_scale(field):
    return (DEGREES, "deg") if field.unit == "rad" else (1.0, field.unit)


def _limit_lines(ax, field, scale, values):
    """Draw the limits of ``field`` that fall in (or just beyond) the range of ``values``; set that range."""
    low, high = _limits(values, 0.08, minimum=1.0 if scale == 1.0 else 0.5)
    drawn = False
    for bound in (field.low, field.high):
        if bound is None:
            continue
        limit = bound[0] * scale
        if low - 0.02 * (high - low) <= limit <= high + 0.02 * (high - low):
            ax.axhline(limit, color=RED, linestyle=":", linewidth=1.0)
            low, high = min(low, limit - 0.03 * (high - low)), max(high, limit + 0.03 * (high - low))
            drawn = True
    ax.set_ylim(low, high)
    return drawn


def every_period_metrics(traj):
    """The metrics over every period that a record keeping only every K-th row carries (``dict``), else None."""
    if traj.keep_every > 1 and traj.every_period_metrics:
        return json.loads(traj.every_period_metrics)
    return None


def _rows_words(traj):
    """How the drawn rows were taken: ``"per period"``, or ``"kept rows (every K periods)"`` of a decimated record."""
    return "per period" if traj.keep_every <= 1 else f"kept rows (every {traj.keep_every} periods)"


def _mean_window(traj):
    """Rows in the :data:`MOVING_MEAN` window at the rows' spacing ``traj.step``, or 0 when fewer than
    :data:`MIN_MEAN_ROWS` fall in it (no mean is drawn)."""
    window = max(1, int(round(MOVING_MEAN / traj.step)))
    return window if window >= MIN_MEAN_ROWS else 0


def saturated_percent(traj, k, every=None):
    """Share of the time (%) the input ``k``'s demand exceeded its limit: over every period when ``every`` (the
    metrics of :func:`every_period_metrics`) has it, else over the rows of ``traj``."""
    label = traj.input_labels[k]
    key = f"saturated_{metrics.ACTUATOR_NAMES.get(label, label)}_s"
    if every is not None and key in every and every.get("duration_s"):
        return 100.0 * float(every[key]) / float(every["duration_s"])
    return 100.0 * float(traj.saturated[:, k].mean()) if traj.steps else 0.0


def rms_rate_per_period(traj, k, every):
    """RMS rate (rad/s) of input ``k`` over every period from the metrics ``every`` (the fins have one), or None."""
    label = traj.input_labels[k]
    key = f"rms_{metrics.ACTUATOR_NAMES.get(label, label)}_rate_rad_s"
    value = every.get(key) if every is not None else None
    return float(value) if value is not None and math.isfinite(value) else None


def actuators(traj, vehicle):
    """Every applied actuator value (``vehicle``'s input layout) with its limits where they fall in range."""
    inputs = vehicle.input_layout
    figure = _figure(1.55 * inputs.size + 0.9)
    axes = np.atleast_1d(figure.subplots(inputs.size, 1, sharex=True))
    window = _mean_window(traj)
    every = every_period_metrics(traj)
    mean_words = f"{MOVING_MEAN:.0f} s mean" + ("" if traj.keep_every <= 1 else " of the kept rows")
    for k, (ax, field) in enumerate(zip(axes, inputs.fields)):
        scale, unit = _input_scale(field)
        values = traj.applied[:, k] * scale
        _series(ax, traj.time, values, color=BLUE, linewidth=0.5, alpha=0.45, label=_rows_words(traj))
        if window:
            _series(ax, traj.time, _moving_mean(values, window), color=BLUE, linewidth=1.2, label=mean_words)
        limited = _limit_lines(ax, field, scale, values)
        share = saturated_percent(traj, k, every)
        ax.set_ylabel(f"{symbol(field.name)} ({unit})")
        ax.set_title(
            f"{field.description}; saturated {share:.1f} % of the time" + ("; dotted: limit" if limited else ""),
            loc="left", fontsize=8,
        )  # fmt: skip
        ax.yaxis.set_major_locator(MaxNLocator(5))
        _grid(ax)
    axes[0].legend(loc="upper right", fontsize=7)
    _mark_switches(axes, traj)
    _time_axis(axes[-1], traj)
    what = "actuator commands of the" if vehicle.actuator_states else "actuators (applied) of the"
    figure.suptitle(f"{traj.scenario}: {what} {vehicle.title}", fontsize=11)
    return figure


def actuator_rates(traj, vehicle, rate_limits=None):
    """Rates of the applied actuator values (per period and 2 s moving mean), with the rate limits if any.

    A decimated record's rates are differences between its kept rows; its
    per-period RMS, where the metrics have one (the fins), is the metrics'.
    """
    inputs = vehicle.input_layout
    figure = _figure(1.55 * inputs.size + 0.9)
    axes = np.atleast_1d(figure.subplots(inputs.size, 1, sharex=True))
    window = _mean_window(traj)
    every = every_period_metrics(traj)
    decimated = traj.keep_every > 1
    rows = "between kept rows" + (f" (every {traj.keep_every} periods)" if decimated else "")
    mean_words = f"{MOVING_MEAN:.0f} s mean" + (" of the kept rows" if decimated else "")
    time = traj.time[1:] if traj.steps > 1 else np.zeros(0)
    for k, (ax, field) in enumerate(zip(axes, inputs.fields)):
        scale, unit = _input_scale(field)
        rate = np.diff(traj.applied[:, k]) / traj.step * scale if traj.steps > 1 else np.zeros(0)
        _series(ax, time, rate, color=BLUE, linewidth=0.5, alpha=0.45, label=rows if decimated else "per period")
        if window:
            smooth = _moving_mean(rate, window)
            _series(ax, time, smooth, color=BLUE, linewidth=1.2, label=mean_words)
        low, high = _limits(rate, 0.08, minimum=1.0)
        if rate_limits is not None and math.isfinite(rate_limits[k]):
            for limit in (-rate_limits[k] * scale, rate_limits[k] * scale):
                ax.axhline(limit, color=RED, linestyle=":", linewidth=1.0)
            low, high = min(low, -1.05 * rate_limits[k] * scale), max(high, 1.05 * rate_limits[k] * scale)
        ax.set_ylim(low, high)
        rms = float(np.sqrt(np.mean(rate**2))) if rate.size else math.nan
        ax.set_ylabel(f"d{symbol(field.name)}/dt ({unit}/s)")
        text = f"rate of the {field.description.split(';')[0]}; RMS {rms:.3g} {unit}/s "
        if decimated:
            text += rows
            per_period = rms_rate_per_period(traj, k, every)
            if per_period is not None:
                text += f", {per_period * scale:.3g} {unit}/s per period (metrics)"
        else:
            text += "per period"
            if window:
                slow = float(np.sqrt(np.mean(smooth**2))) if rate.size else math.nan
                text += f", {slow:.3g} {unit}/s of the {MOVING_MEAN:.0f} s mean"
        ax.set_title(text, loc="left", fontsize=8)
        ax.yaxis.set_major_locator(MaxNLocator(5))
        _grid(ax)
    axes[0].legend(loc="upper right", fontsize=7)
    _mark_switches(axes, traj)
    _time_axis(axes[-1], traj)
    limits = "dotted: rate limits" if rate_limits is not None else "no rate limits"
    of = "actuator commands" if vehicle.actuator_states else "actuators"
    figure.suptitle(f"{traj.scenario}: rates of the {of} of the {vehicle.title} ({limits})", fontsize=11)
    return figure


# --- writing ------------------------------------------------------------------------------------------
def figures(traj, waypoints, vehicle, rate_limits=None, route=None):
    """``{name: Figure}`` of every figure of a run (names without a file extension); ``route``: the scenario's
    path (needed for a curved one: :mod:`vrpguide.guidance.curves`)."""
    waypoints = np.asarray(waypoints, dtype=float)
    return {
        "positions": positions(traj, waypoints, route),
        "track_errors": track_errors(traj, _curved(route)),
        "pitch_yaw": pitch_yaw(traj),
        "path_3d": path_3d(traj, waypoints, route=route),
        "path_3d_equal": path_3d(traj, waypoints, equal=True, route=route),
        "vehicle_state": vehicle_state(traj),
        "actuators": actuators(traj, vehicle),
        "actuator_rates": actuator_rates(traj, vehicle, rate_limits),
    }


def write_figures(traj, waypoints, folder, vehicle, format="png", dpi=DEFAULT_DPI, rate_limits=None, route=None):
    """Write every figure of :func:`figures` into ``folder`` as ``format`` (png, pdf or svg); returns the paths.

    ``dpi`` sets the resolution of PNG files (and of any raster parts of the others).  A record with fewer
    than two rows (a run stopped at its start, or ``keep_every`` beyond its steps) has nothing to draw: no
    figure is written, one line on stderr says so, and the list is empty.
    """
    if format not in FORMATS:
        raise ValueError(f"format must be one of {', '.join(FORMATS)}, got {format!r}")
    if not (isinstance(dpi, (int, float)) and math.isfinite(dpi) and dpi > 0):
        raise ValueError(f"dpi must be a number > 0, got {dpi!r}")
    if traj.steps < 2:
        kept = f"keep_every = {traj.keep_every} kept " if traj.keep_every > 1 else ""
        print(f"vrpguide: no figures written: {kept}{traj.steps} row(s), fewer than the 2 a figure needs",
              file=sys.stderr)  # fmt: skip
        return []
    folder = pathlib.Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, figure in figures(traj, waypoints, vehicle, rate_limits, route).items():
        path = folder / f"{name}.{format}"
        figure.savefig(path, dpi=dpi, format=format)
        paths.append(path)
    return paths
