"""Curved paths: pieces of constant curvature and torsion (paper Section III, eqs. 7-11, 25, 29).

A curved path is a chain of *pieces*, each a regular curve of constant
curvature ``kappa >= 0`` and torsion ``tau`` parametrized by its arclength
``varpi`` (m) from the piece's start: straight lines (``kappa = 0``), circular
arcs in any plane (``tau = 0``) and helices about any axis.  By the
Frenet-Serret formulas, a piece with start ``p_0`` and initial frame
``(T_0, N_0, B_0 = T_0 x N_0)`` (NED) is, with ``omega = sqrt(kappa^2 + tau^2)``::

    p_p(s) = p_0 + (s - kappa^2 f_3) T_0 + kappa f_2 N_0 + kappa tau f_3 B_0
    f_1 = sin(omega s) / omega,  f_2 = (1 - cos(omega s)) / omega^2,  f_3 = (s - f_1) / omega^2

(``f_1 = s``, ``f_2 = s^2/2``, ``f_3 = s^3/6`` at ``omega = 0``; ``f_2`` is
evaluated as ``2 sin^2(omega s / 2) / omega^2``, which loses no digits).  The
path frame of the particle is that of eqs. (8)-(10) from the tangent
``p_p'(varpi)``, computed from the expression by CasADi's AD
(:func:`vrpguide.guidance.path.path_point`), and the particle moves by eq. (29),
``varpi_dot = u_p / |p_p'(varpi)|`` (``= u_p`` for this parametrization), so
that ``p_p_dot = R_p [u_p, 0, 0]`` (eq. 25).

The compiled step takes the active piece as its ``leg`` input
(:data:`PIECE_LAYOUT`, all runtime values: one compiled variant serves every
curved path of any length); the mission is the table of its pieces
(:meth:`CurvedPath.pieces`), fed one row at a time by the time loop (the C
driver of :mod:`vrpguide.native.curve_driver`, or its Python twin).  Pieces
join with a continuous position and tangent (G1), and a piece ends when the
particle reaches its end (``varpi >= L``): the particle keeps its progress
(``varpi <- varpi - L``) on the next piece, and ``z_int`` keeps each axis's
meaning, as on straight legs.  On the last piece, the particle reaching the
end completes the mission (the stopping rule of a helix: its final arclength,
``sweep`` radians of turn); with ``finish = "continue"`` an extension piece
continues the last one (the helix goes on turning) until the time limit.

Path kinds (every field SI and radians, NED):

* :class:`HelixPath` (``[path] kind = "helix"``, and ``kind = "arc"`` for a
  circular arc, a helix with no climb): about a vertical axis through
  ``centre``, of ``radius`` R, ``climb_per_radian`` h (m/rad, positive
  climbs: ``z`` decreases), turning ``clockwise`` or ``counterclockwise`` seen
  from above (clockwise: North to East) through ``sweep`` radians from
  ``start_angle`` (measured from North toward East about the axis).
* :class:`FilletedPath` (``kind = "waypoints"`` with ``turn_radius``):
  straight legs between waypoints joined by circular arcs of radius
  ``turn_radius`` in the plane of the two legs (exact 3-D fillets, tangent to
  both legs).
* :class:`PiecewisePath` (``kind = "pieces"``): any chain of pieces, e.g. a
  vertical loop (:func:`vertical_loop`).

A vertical tangent (a vertical loop) has no azimuth ``chi_p`` (eq. 8a):
there ``atan2(0, 0) = 0``, and as the path passes the vertical ``chi_p``
jumps by pi, so the path frame turns 180 deg about the tangent: ``y_e`` and
``z_e`` change sign, ``|[y_e, z_e]|`` does not.  Any diagonal ``K_p`` is
unchanged by that turn (``diag(k_x, k_y, k_z)`` commutes with ``diag(1, -1,
-1)``), so the command does not jump; the integral ``z_int[1:3]`` does not
change sign and would push the wrong way after the vertical point, so a
scenario whose curved path passes within 1 deg of the vertical refuses
``k_i[1] > 0`` or ``k_i[2] > 0``.  A vertical *straight* piece has no azimuth
anywhere and is refused (:class:`PiecewisePath`); a curved piece only passes
the vertical.  The steepest point of every piece is in closed form
(:func:`steepest_point`).
"""

import dataclasses
import math

import casadi as ca
import numpy as np

from vrpguide import validation
from vrpguide.guidance import path
from vrpguide.layouts import Field, Layout

STRAIGHT_LEGS, CURVES = "legs", "curves"
STRUCTURES = (STRAIGHT_LEGS, CURVES)  # the path structures of the compiled step: waypoint legs, curved pieces
FINISHES = ("stop", "continue")
DIRECTIONS = ("clockwise", "counterclockwise")  # seen from above (looking down the NED z axis)
EXTENSION_LENGTH = 1e6  # m, the extension piece after the last one with finish = "continue"
END_REACHED = 1  # the step's ``reached`` output: the particle reached the end of the piece
UNIT_TOLERANCE = 1e-9  # |T| and |N| within this of 1, and T.N within this of 0 (Python checks)
STEP_UNIT_TOLERANCE = 1e-6  # the same, checked by the compiled step on every period
JOIN_TOLERANCE = 1e-6  # m and rad: consecutive pieces must join within this (position and tangent)
SMALLEST_RATE = 1e-12  # 1/m: a nonzero curvature or torsion must be at least this (omega^2 must not underflow)
LARGEST_RADIUS = 1e6  # m, the largest radius of a helix, arc or fillet
LARGEST_RATE = 1 / 1e-6  # 1/m: the largest curvature and |torsion| of a piece (a radius of 1 um)
LONGEST_PIECE = 1e11  # m, the longest piece (longer than any helix its fields allow: 1e4 turns of 1.5e6 m)
VERTICAL_TOLERANCE = 1e-9  # a straight piece whose tangent has a horizontal part <= this is vertical (-)
BODY_NEWTON_STEPS = 2  # Newton iterations projecting the body origin on the piece (from the particle)

PIECE_LAYOUT = Layout(
    "piece",
    (
        Field("start", 3, "m", "p_0: the first point of the active piece (NED)", ("start_x", "start_y", "start_z")),
        Field("tangent", 3, "-", "T_0: unit tangent at the start (NED)", ("tangent_x", "tangent_y", "tangent_z")),
        Field(
            "normal",
            3,
            "-",
            "N_0: unit principal normal at the start, perpendicular to T_0 (NED; any such for a line)",
            ("normal_x", "normal_y", "normal_z"),
        ),
        Field("curvature", 1, "1/m", "kappa >= 0 (0: a straight line)"),
        Field("torsion", 1, "1/m", "tau (0: a plane curve)"),
        Field("length", 1, "m", "L > 0: the arclength of the piece; varpi runs from 0 to L"),
        Field("last", 1, "-", "1 on the piece that ends the mission, else 0"),
    ),
)


# --- the piece as expressions (SX) and numbers (numpy) ----------------------------------------------
def frenet_coefficients(curvature, torsion, s):
    """``(f_1, f_2, f_3, cos(omega s))`` of the module docstring as SX (no division by zero at ``omega = 0``)."""
    omega = ca.sqrt(curvature**2 + torsion**2)
    turning = omega > 0
    safe = ca.if_else(turning, omega, 1.0)
    half = ca.sin(safe * s / 2)
    f1 = ca.if_else(turning, ca.sin(safe * s) / safe, s)
    f2 = ca.if_else(turning, 2 * half * half / safe**2, s**2 / 2)
    f3 = ca.if_else(turning, (s - f1) / safe**2, s**3 / 6)
    return f1, f2, f3, ca.cos(omega * s)


def _cross(a, b):
    return ca.vertcat(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@dataclasses.dataclass(frozen=True)
class Piece:
    """The active piece as CasADi expressions (:data:`PIECE_LAYOUT`), with its position and frame (NED)."""

    start: ca.SX
    tangent: ca.SX
    normal: ca.SX
    curvature: ca.SX
    torsion: ca.SX
    length: ca.SX
    last: ca.SX

    @property
    def binormal(self):
        """``B_0 = T_0 x N_0``."""
        return _cross(self.tangent, self.normal)

    def position(self, s):
        """``p_p(s)`` (m, NED) at the arclength ``s`` (m) from the start (module docstring)."""
        k, t = self.curvature, self.torsion
        _, f2, f3, _ = frenet_coefficients(k, t, s)
        return self.start + (s - k**2 * f3) * self.tangent + k * f2 * self.normal + k * t * f3 * self.binormal

    def tangent_at(self, s):
        """The unit tangent ``T(s) = p_p'(s)`` in closed form (NED)."""
        k, t = self.curvature, self.torsion
        f1, f2, _, _ = frenet_coefficients(k, t, s)
        return (1 - k**2 * f2) * self.tangent + k * f1 * self.normal + k * t * f2 * self.binormal

    def normal_at(self, s):
        """The principal normal ``N(s) = T'(s) / kappa`` in closed form (NED; ``N_0`` turned, for a line too)."""
        k, t = self.curvature, self.torsion
        f1, _, _, cosine = frenet_coefficients(k, t, s)
        return -k * f1 * self.tangent + cosine * self.normal + t * f1 * self.binormal

    def point(self, varpi):
        """The :class:`~vrpguide.guidance.path.PathPoint` of the particle at ``varpi`` (a symbolic primitive).

        The frame comes from the expression by AD: eqs. (8)-(10) from ``p_p'(varpi)``.
        """
        return path.path_point(self.position, varpi)

    def body_errors(self, position, varpi):
        """``[s*, y, z]``: ``position`` (NED) relative to the piece near the particle (m).

        ``s*`` is the arclength of the point of the piece nearest to
        ``position``, by :data:`BODY_NEWTON_STEPS` Newton steps on
        ``T(s) . (position - p_p(s)) = 0`` from ``varpi`` (quadratic
        convergence: from the VRP's 1.5 m offset, a residual of micrometres);
        ``y``, ``z`` are the cross- and vertical-track entries of
        ``R_p(s*)^T (position - p_p(s*))`` (eq. 11 at that point).
        """
        s = varpi
        for _ in range(BODY_NEWTON_STEPS):
            offset = position - self.position(s)
            slope = self.curvature * ca.dot(self.normal_at(s), offset) - 1
            s = s - ca.dot(self.tangent_at(s), offset) / slope
        azimuth, elevation = path.path_angles(self.tangent_at(s))
        errors = path.track_errors(position, self.position(s), path.path_frame(azimuth, elevation))
        return ca.vertcat(s, errors[1], errors[2])

    def regular(self):
        """Flags (SX) that the piece is well formed: unit ``T_0``, ``N_0`` orthogonal to it, ``kappa >= 0``,
        ``L > 0``, ``last`` 0 or 1 (to :data:`STEP_UNIT_TOLERANCE`)."""
        tolerance = STEP_UNIT_TOLERANCE
        return [
            ca.fabs(ca.dot(self.tangent, self.tangent) - 1) < tolerance,
            ca.fabs(ca.dot(self.normal, self.normal) - 1) < tolerance,
            ca.fabs(ca.dot(self.tangent, self.normal)) < tolerance,
            self.curvature >= 0,
            self.length > 0,
            (self.last == 0) + (self.last == 1) > 0,
        ]


def piece_of(vector):
    """The :class:`Piece` of a vector of :data:`PIECE_LAYOUT`."""
    return Piece(**PIECE_LAYOUT.split(vector))


def _coefficients(curvature, torsion, s):
    """``(f_1, f_2, f_3, cos(omega s))`` as numpy arrays of ``s`` (the twin of :func:`frenet_coefficients`)."""
    s = np.asarray(s, dtype=float)
    omega = math.sqrt(curvature**2 + torsion**2)
    if omega == 0.0:
        return s, s**2 / 2, s**3 / 6, np.ones_like(s)
    half = np.sin(omega * s / 2)
    f1 = np.sin(omega * s) / omega
    return f1, 2 * half * half / omega**2, (s - f1) / omega**2, np.cos(omega * s)


def _row(row):
    values = PIECE_LAYOUT.split(np.asarray(row, dtype=float))
    start, tangent, normal = values["start"], values["tangent"], values["normal"]
    return start, tangent, normal, np.cross(tangent, normal), float(values["curvature"][0]), float(values["torsion"][0])


def piece_position(row, s):
    """``p_p(s)`` (``(n, 3)``, m, NED) of the piece ``row`` (:data:`PIECE_LAYOUT`) at the arclengths ``s``."""
    start, tangent, normal, binormal, k, t = _row(row)
    _, f2, f3, _ = _coefficients(k, t, np.atleast_1d(s))
    return start + np.outer(s - k**2 * f3, tangent) + np.outer(k * f2, normal) + np.outer(k * t * f3, binormal)


def piece_frame(row, s):
    """``(T(s), N(s))``, each ``(n, 3)``: the unit tangent and principal normal of the piece ``row`` (NED)."""
    start, tangent, normal, binormal, k, t = _row(row)
    f1, f2, _, cosine = _coefficients(k, t, np.atleast_1d(s))
    tangents = np.outer(1 - k**2 * f2, tangent) + np.outer(k * f1, normal) + np.outer(k * t * f2, binormal)
    normals = np.outer(-k * f1, tangent) + np.outer(cosine, normal) + np.outer(t * f1, binormal)
    return tangents, normals


def piece_row(start, tangent, normal, curvature, torsion, length, last=0.0):
    """A float64 row of :data:`PIECE_LAYOUT`; ``tangent`` and ``normal`` are made orthonormal (Gram-Schmidt)."""
    tangent = np.asarray(tangent, dtype=float)
    tangent = tangent / np.linalg.norm(tangent)
    normal = np.asarray(normal, dtype=float)
    normal = normal - (normal @ tangent) * tangent
    normal = normal / np.linalg.norm(normal)
    return PIECE_LAYOUT.pack(
        {
            "start": start,
            "tangent": tangent,
            "normal": normal,
            "curvature": float(curvature),
            "torsion": float(torsion),
            "length": float(length),
            "last": float(last),
        }
    )


def any_normal(tangent):
    """A unit vector perpendicular to ``tangent`` (NED): horizontal to the right of it, or North if vertical."""
    tangent = np.asarray(tangent, dtype=float)
    right = np.array([-tangent[1], tangent[0], 0.0])
    return right / np.linalg.norm(right) if np.linalg.norm(right) > 1e-9 else np.array([1.0, 0.0, 0.0])


def continuation(row, length=EXTENSION_LENGTH):
    """The piece that continues ``row`` past its end with the same curvature and torsion (the extension)."""
    values = PIECE_LAYOUT.split(np.asarray(row, dtype=float))
    end = float(values["length"][0])
    tangents, normals = piece_frame(row, end)
    normal = normals[0] if values["curvature"][0] > 0 else values["normal"]
    return piece_row(
        piece_position(row, end)[0], tangents[0], normal, values["curvature"][0], values["torsion"][0], length, 0.0
    )


def steepest_point(row):
    """``(s, nu_p)``: the arclength (m) and elevation (rad, eq. 8b, positive climbs) of the steepest point of the
    piece ``row`` (the largest ``|nu_p|``; the earliest of equals), in closed form.

    By the module docstring the tangent's down component is ``T_z(s) = A + B cos(omega s) + C sin(omega s)``
    with ``A = T_0z - B``, ``B = (kappa^2 T_0z - kappa tau B_0z) / omega^2``, ``C = kappa N_0z / omega``, so its
    extremes are at ``omega s = atan2(C, B)`` and that plus ``pi``: the candidates are those within the piece
    and its two ends (a helix about a vertical axis has ``B = C = 0``, a constant elevation).
    """
    values = PIECE_LAYOUT.split(np.asarray(row, dtype=float))
    curvature, torsion = float(values["curvature"][0]), float(values["torsion"][0])
    length = float(values["length"][0])
    candidates = [0.0, length]
    omega = math.hypot(curvature, torsion)
    if omega > 0:
        tangent_z, normal_z = float(values["tangent"][2]), float(values["normal"][2])
        binormal_z = float(np.cross(values["tangent"], values["normal"])[2])
        cosine = (curvature**2 * tangent_z - curvature * torsion * binormal_z) / omega**2
        sine = curvature * normal_z / omega
        if math.hypot(cosine, sine) > 0:
            phase = math.atan2(sine, cosine)
            for extreme in (phase, phase + math.pi):
                s = (extreme % (2 * math.pi)) / omega
                if s <= length:
                    candidates.append(s)
    candidates = np.array(sorted(candidates))
    tangents, _ = piece_frame(row, candidates)
    elevation = np.arctan2(-tangents[:, 2], np.hypot(tangents[:, 0], tangents[:, 1]))
    steepest = int(np.flatnonzero(np.abs(elevation) >= np.max(np.abs(elevation)) - 1e-12)[0])
    return float(candidates[steepest]), float(elevation[steepest])


def turn_length(row):
    """The arclength of one turn of the piece ``row``, ``2 pi / omega`` (m; ``inf`` for a straight line).

    After it the piece's frame (and a circle's point) repeats; a helix advances ``2 pi tau / omega^2`` along
    its axis per turn.
    """
    values = PIECE_LAYOUT.split(np.asarray(row, dtype=float))
    omega = math.hypot(float(values["curvature"][0]), float(values["torsion"][0]))
    return 2 * math.pi / omega if omega > 0 else math.inf


def nearest_arclength(row, point, samples=4001, end=None, margin=0.0):
    """The arclength (m) in ``[0, end]`` (default ``[0, L]``) of the point of the piece ``row`` nearest to
    ``point`` (NED, m).

    Dense sampling, then Newton steps on ``T(s) . (point - p_p(s)) = 0``, kept within ``[0, end]``.  With
    ``margin > 0`` (m) the search starts from the earliest sampled local minimum of the distance that is
    within ``margin`` of the smallest one, not from the smallest.
    """
    point = np.asarray(point, dtype=float)
    length = float(PIECE_LAYOUT.split(np.asarray(row, dtype=float))["length"][0])
    end = length if end is None else min(float(end), length)
    grid = np.linspace(0.0, end, samples)
    distance = np.linalg.norm(piece_position(row, grid) - point, axis=1)
    index = int(np.argmin(distance))
    if margin > 0:
        lower = np.concatenate(([True], distance[1:] <= distance[:-1]))
        upper = np.concatenate((distance[:-1] <= distance[1:], [True]))
        near = np.flatnonzero(lower & upper & (distance <= distance[index] + margin))
        index = int(near[0])
    s = float(grid[index])
    curvature = float(PIECE_LAYOUT.split(np.asarray(row))["curvature"][0])
    for _ in range(20):
        offset = point - piece_position(row, s)[0]
        tangent, normal = (v[0] for v in piece_frame(row, s))
        slope = curvature * float(normal @ offset) - 1.0
        update = float(tangent @ offset) / slope
        s = min(max(s - update, 0.0), end)
        if abs(update) < 1e-12 * max(1.0, end):
            break
    return s


def first_turn_arclength(row, point):
    """The particle's start on the piece ``row``: the arclength (m) of its point nearest to ``point`` (NED) on
    its first turn, ``[0, min(L, 2 pi / omega)]`` (:func:`turn_length`).

    The end of the first turn is the start of the second: when the piece turns more than once, the search
    starts from the earliest local minimum of the distance within the separation of the turn's two ends
    (``|p_p(2 pi / omega) - p_p(0)|``, a helix's rise per turn, 0 on a circle) of the smallest, so that a
    point between two turns of a helix, or at the start of a circle of several turns, starts the particle on
    the first turn and the whole path is flown.
    """
    length = float(PIECE_LAYOUT.split(np.asarray(row, dtype=float))["length"][0])
    turn = turn_length(row)
    if turn >= length:
        return nearest_arclength(row, point)
    ends = piece_position(row, np.array([0.0, turn]))
    margin = float(np.linalg.norm(ends[1] - ends[0])) + 1e-9 * max(1.0, turn)
    return nearest_arclength(row, point, end=turn, margin=margin)


# --- path kinds -----------------------------------------------------------------------------------------
class CurvedPath:
    """What every curved path offers the simulator (a mixin of the path kinds below).

    :meth:`pieces` is the mission: the table of pieces (one row of
    :data:`PIECE_LAYOUT` each, the extension included when ``finish =
    "continue"``); ``waypoints`` are the points the figures mark (for a helix
    or an arc: its start and end); :meth:`sample` a polyline for drawing.
    """

    structure = CURVES

    @property
    def count(self):
        """Number of pieces of the path proper plus one (as a waypoint path's number of waypoints)."""
        return self.piece_count + 1

    @property
    def piece_count(self):
        """Pieces of the path, the extension not counted."""
        return self.design_pieces().shape[0]

    @property
    def leg_count(self):
        """Rows of the mission table: the pieces, plus the extension with ``finish = "continue"``."""
        return self.piece_count + (1 if self.finish == "continue" else 0)

    @property
    def segment_lengths(self):
        """Arclengths of the pieces (m)."""
        return self.design_pieces()[:, PIECE_LAYOUT.slice("length")][:, 0].copy()

    @property
    def length(self):
        """Total arclength of the path (m)."""
        return float(np.sum(self.segment_lengths))

    def pieces(self):
        """The mission table ``(leg_count, PIECE_LAYOUT.size)``, float64, C order (read-only)."""
        rows = self.design_pieces()
        last = PIECE_LAYOUT.offset("last")
        rows = rows.copy()
        rows[:, last] = 0.0
        if self.finish == "continue":
            rows = np.vstack([rows, continuation(rows[-1])])
        else:
            rows[-1, last] = 1.0
        rows = np.ascontiguousarray(rows)
        rows.flags.writeable = False
        return rows

    def leg(self, index):
        """Row ``index`` of :meth:`pieces` (the mission manager's piece ``index``)."""
        table = self.pieces()
        if not 0 <= index < table.shape[0]:
            raise ValueError(f"piece index must be in [0, {table.shape[0] - 1}] for this path, got {index}")
        return table[index].copy()

    def sample(self, spacing=0.5, extension=False):
        """``(points, piece, s)``: a polyline of the path every ``spacing`` m at most (NED), the piece and the
        arclength of each point; the extension only if asked."""
        table = self.pieces() if extension else self.design_pieces()
        points, pieces, arclengths = [], [], []
        for k, row in enumerate(table):
            length = float(row[PIECE_LAYOUT.slice("length")][0])
            if extension and k == table.shape[0] - 1 and self.finish == "continue":
                length = min(length, 200.0)
            s = np.linspace(0.0, length, max(2, int(math.ceil(length / spacing)) + 1))
            points.append(piece_position(row, s))
            pieces.append(np.full(s.size, k))
            arclengths.append(s)
        return np.vstack(points), np.concatenate(pieces), np.concatenate(arclengths)

    def initial_arclength(self, point):
        """The particle's start: the arclength of the point of the first piece's first turn nearest to ``point``
        (the initial VRP, NED; :func:`first_turn_arclength`), so that a circle or helix of several turns is
        flown from its start."""
        return first_turn_arclength(self.pieces()[0], point)

    def segment_angles(self, k):
        """``(chi_p, nu_p)`` (rad) at the start of piece ``k`` (eq. 8)."""
        tangent = PIECE_LAYOUT.split(self.design_pieces()[k])["tangent"]
        return math.atan2(tangent[1], tangent[0]), math.atan2(-tangent[2], math.hypot(tangent[0], tangent[1]))


def _finish(value):
    if value not in FINISHES:
        raise ValueError(f"finish must be one of {FINISHES}, got {value!r}")
    return value


@dataclasses.dataclass(frozen=True)
class HelixPath(CurvedPath):
    """A helix about a vertical axis (a circular arc when ``climb_per_radian = 0``), NED, SI units.

    Parameters
    ----------
    centre : ``[x, y, z]`` (m): the axis passes through ``(x, y)``; ``z`` is the depth of the start.
    radius : R (m), in ``(0, 1e6]``.
    climb_per_radian : h (m/rad), positive climbs (``z`` decreases by ``h`` per radian of turn), as
        :func:`vrpguide.guidance.path.helix_position`; a descent has ``h < 0`` (``depth_change_per_turn =
        -2 pi h`` in a scenario file).
    sweep : the angle turned from the start to the end (rad), > 0 (``2 pi`` times the number of turns).
    direction : ``"clockwise"`` (North to East, seen from above) or ``"counterclockwise"``.
    start_angle : where the path starts on the circle (rad, in ``[-2 pi, 2 pi]``), from North toward East.
    finish : ``"stop"`` (complete at the end) or ``"continue"`` (go on turning to the time limit).
    kind : ``"helix"`` or ``"arc"`` (how a scenario file names it; the same path).

    The path is one piece: start ``c + R [cos a_0, sin a_0, 0]``, arclength per
    radian ``l = sqrt(R^2 + h^2)``, curvature ``R / l^2``, torsion ``-d h / l^2``
    (``d = +1`` clockwise), elevation ``nu_p = atan(h / R)``, length ``sweep l``.
    """

    centre: tuple
    radius: float
    climb_per_radian: float = 0.0
    sweep: float = 2 * math.pi
    direction: str = "clockwise"
    start_angle: float = 0.0
    finish: str = "stop"
    kind: str = "helix"

    def __post_init__(self):
        centre = validation.vector(self.centre, "centre", 3, ("x", "y", "z"))
        radius = validation.scalar(self.radius, "radius", 0.0, LARGEST_RADIUS, low_open=True, unit="m")
        climb = validation.scalar(self.climb_per_radian, "climb_per_radian", -LARGEST_RADIUS, LARGEST_RADIUS,
                                  unit="m/rad")  # fmt: skip
        sweep = validation.scalar(self.sweep, "sweep", 0.0, 2 * math.pi * 1e4, low_open=True, unit="rad")
        if self.direction not in DIRECTIONS:
            raise ValueError(f"direction must be one of {DIRECTIONS} (seen from above), got {self.direction!r}")
        start = validation.angle(self.start_angle, "start_angle")
        _finish(self.finish)
        if self.kind not in ("helix", "arc"):
            raise ValueError(f"kind must be 'helix' or 'arc', got {self.kind!r}")
        object.__setattr__(self, "centre", tuple(float(v) for v in centre))
        for name, value in (("radius", radius), ("climb_per_radian", climb), ("sweep", sweep), ("start_angle", start)):
            object.__setattr__(self, name, value)

    @property
    def turns(self):
        """Number of turns, ``sweep / (2 pi)``."""
        return self.sweep / (2 * math.pi)

    @property
    def arclength_per_radian(self):
        """``l = sqrt(R^2 + h^2)`` (m/rad)."""
        return math.hypot(self.radius, self.climb_per_radian)

    @property
    def elevation(self):
        """The path elevation ``nu_p = atan2(h, R)`` (rad, eq. 8b; positive climbs)."""
        return math.atan2(self.climb_per_radian, self.radius)

    def design_pieces(self):
        sign = 1.0 if self.direction == "clockwise" else -1.0
        a0, radius, climb = self.start_angle, self.radius, self.climb_per_radian
        per_radian = self.arclength_per_radian
        start = np.array(self.centre) + radius * np.array([math.cos(a0), math.sin(a0), 0.0])
        tangent = np.array([-sign * radius * math.sin(a0), sign * radius * math.cos(a0), -climb]) / per_radian
        normal = np.array([-math.cos(a0), -math.sin(a0), 0.0])
        row = piece_row(start, tangent, normal, radius / per_radian**2, -sign * climb / per_radian**2,
                        self.sweep * per_radian)  # fmt: skip
        return row[None, :]

    def position_of(self):
        """``varpi -> p_p(varpi)`` with ``varpi`` the angle turned (rad): the same helix as a CasADi expression,
        for :func:`vrpguide.guidance.path.path_point` (an independent form of the path)."""
        sign = 1.0 if self.direction == "clockwise" else -1.0
        centre = ca.DM(self.centre)

        def position(varpi):
            angle = self.start_angle + sign * varpi
            return centre + ca.vertcat(
                self.radius * ca.cos(angle), self.radius * ca.sin(angle), -self.climb_per_radian * varpi
            )

        return position

    @property
    def waypoints(self):
        """The start and the end of the helix (NED, m): the points the figures mark."""
        row = self.design_pieces()[0]
        return np.vstack([piece_position(row, 0.0), piece_position(row, self.length)])


@dataclasses.dataclass(frozen=True)
class FilletedPath(CurvedPath):
    """Straight legs between 3-D waypoints joined by circular arcs of radius ``turn_radius`` (NED, m).

    At an inner waypoint ``w_j`` with incoming and outgoing unit directions
    ``a`` and ``b`` and turn angle ``theta = acos(a . b)``, the arc lies in the
    plane of ``a`` and ``b``, is tangent to both legs at the distance ``d = R
    tan(theta / 2)`` from ``w_j`` and turns through ``theta`` (length ``R
    theta``); the straight pieces are what remains of the legs.  Waypoints on
    one line get no arc.

    Raises
    ------
    ValueError
        As :class:`~vrpguide.guidance.mission.WaypointPath` for the waypoints
        (fewer than two, non-finite, coincident, a vertical leg), a turn of
        (nearly) 180 degrees, a ``turn_radius`` outside ``(0, 1e6]`` m, or one
        too large for a leg (the arcs at its two ends would overlap).
    """

    waypoints: np.ndarray
    turn_radius: float
    finish: str = "stop"

    def __post_init__(self):
        from vrpguide.guidance import mission

        straight = mission.WaypointPath(self.waypoints, 1e-300, "stop")  # the waypoint checks (not the radius)
        radius = validation.scalar(self.turn_radius, "turn_radius", 0.0, LARGEST_RADIUS, low_open=True, unit="m")
        _finish(self.finish)
        object.__setattr__(self, "waypoints", straight.waypoints)
        object.__setattr__(self, "turn_radius", radius)
        self.design_pieces()  # checks that the arcs fit

    def design_pieces(self):
        points = self.waypoints
        radius = self.turn_radius
        steps = np.diff(points, axis=0)
        lengths = np.linalg.norm(steps, axis=1)
        directions = steps / lengths[:, None]
        setback = np.zeros(points.shape[0])  # d_j: where the arc at waypoint j meets its legs
        angles = np.zeros(points.shape[0])
        for j in range(1, points.shape[0] - 1):
            cosine = float(np.clip(directions[j - 1] @ directions[j], -1.0, 1.0))
            angle = math.acos(cosine)
            if angle > math.pi - 1e-6:
                raise ValueError(
                    f"waypoint {j} turns the path back by {math.degrees(angle):.6g} deg: no arc of turn_radius "
                    "joins legs that reverse; move the waypoint"
                )
            angles[j] = angle
            setback[j] = radius * math.tan(angle / 2) if angle > 1e-12 else 0.0
        for k, length in enumerate(lengths):
            need = setback[k] + setback[k + 1]
            if need > length * (1 + 1e-12):
                spread = sum(math.tan(angles[j] / 2) for j in (k, k + 1) if setback[j] > 0)
                raise ValueError(
                    f"turn_radius = {radius} m is too large for leg {k} (waypoints {k} -> {k + 1}, {length:.6g} m): "
                    f"the arcs at its ends need {need:.6g} m of it; turn_radius must be in (0, {length / spread:.6g}] "
                    "m for this leg"
                )
        rows = []
        for k, length in enumerate(lengths):
            straight = length - setback[k] - setback[k + 1]
            if straight > 1e-9:
                start = points[k] + setback[k] * directions[k]
                rows.append(piece_row(start, directions[k], any_normal(directions[k]), 0.0, 0.0, straight))
            j = k + 1
            if j < points.shape[0] - 1 and setback[j] > 0:
                a, b = directions[j - 1], directions[j]
                rows.append(piece_row(points[j] - setback[j] * a, a, b - (a @ b) * a, 1.0 / radius, 0.0,
                                      radius * angles[j]))  # fmt: skip
        return np.vstack(rows)


@dataclasses.dataclass(frozen=True)
class PiecewisePath(CurvedPath):
    """Any chain of pieces (rows of :data:`PIECE_LAYOUT` without ``last``, or with it ignored), NED.

    Parameters
    ----------
    rows : ``(n, 12)`` or ``(n, 13)`` array-like: start (3), tangent (3), normal (3), curvature, torsion,
        length per piece.
    finish : ``"stop"`` or ``"continue"``.

    Raises
    ------
    ValueError
        Non-finite entries, a tangent or normal that is not a unit vector, a
        normal not perpendicular to the tangent (to 1e-9), a negative curvature,
        a curvature or ``|torsion|`` neither 0 nor in ``[1e-12, 1e6]`` 1/m
        (:data:`SMALLEST_RATE`, :data:`LARGEST_RATE`), a length outside ``(0,
        1e11]`` m (:data:`LONGEST_PIECE`), a vertical straight piece (no azimuth,
        eq. 8a), or pieces that do not join (position or tangent off by more
        than 1e-6).
    """

    rows: np.ndarray
    finish: str = "stop"

    def __post_init__(self):
        size = PIECE_LAYOUT.size - 1
        try:
            rows = np.array(self.rows, dtype=float)
        except (TypeError, ValueError) as error:
            raise ValueError(f"pieces must be an (n, {size}) array of numbers, got {self.rows!r}") from error
        if rows.ndim != 2 or rows.shape[1] not in (size, size + 1) or rows.shape[0] < 1:
            raise ValueError(f"pieces must be an (n, {size}) array (n >= 1), got shape {rows.shape}")
        validation.finite(rows.ravel(), "pieces (flattened row by row)")
        _finish(self.finish)
        checked = []
        for k, row in enumerate(rows):
            values = PIECE_LAYOUT.split(np.append(row[:size], 0.0))
            tangent, normal = values["tangent"], values["normal"]
            curvature, torsion = float(values["curvature"][0]), float(values["torsion"][0])
            length = float(values["length"][0])
            if abs(np.linalg.norm(tangent) - 1) > UNIT_TOLERANCE or abs(np.linalg.norm(normal) - 1) > UNIT_TOLERANCE:
                raise ValueError(f"piece {k}: tangent and normal must be unit vectors (to {UNIT_TOLERANCE})")
            if abs(tangent @ normal) > UNIT_TOLERANCE:
                raise ValueError(f"piece {k}: the normal must be perpendicular to the tangent (to {UNIT_TOLERANCE})")
            if curvature < 0:
                raise ValueError(f"piece {k}: curvature must be >= 0 (1/m), got {curvature}")
            for name, value in (("curvature", curvature), ("torsion", torsion)):
                if 0 < abs(value) < SMALLEST_RATE or abs(value) > LARGEST_RATE:
                    bound = "|torsion|" if name == "torsion" else name
                    raise ValueError(
                        f"piece {k}: {name} must be 0 or {bound} in [{SMALLEST_RATE}, {LARGEST_RATE:.0e}] 1/m, "
                        f"got {value}"
                    )
            if not 0 < length <= LONGEST_PIECE:
                raise ValueError(f"piece {k}: length must be in (0, {LONGEST_PIECE:.0e}] m, got {length}")
            if curvature == 0 and math.hypot(tangent[0], tangent[1]) <= VERTICAL_TOLERANCE:
                raise ValueError(
                    f"piece {k} is a vertical line: its azimuth chi_p (eq. 8a) is undefined; give it a horizontal "
                    "extent (a curved piece may pass the vertical)"
                )
            checked.append(piece_row(values["start"], tangent, normal, curvature, torsion, length))
        for k in range(len(checked) - 1):
            end = float(checked[k][PIECE_LAYOUT.slice("length")][0])
            gap = np.linalg.norm(piece_position(checked[k], end)[0] - PIECE_LAYOUT.split(checked[k + 1])["start"])
            turn = np.linalg.norm(piece_frame(checked[k], end)[0][0] - PIECE_LAYOUT.split(checked[k + 1])["tangent"])
            if gap > JOIN_TOLERANCE or turn > JOIN_TOLERANCE:
                raise ValueError(
                    f"pieces {k} and {k + 1} do not join: the end of piece {k} is {gap:.3g} m from the start of "
                    f"piece {k + 1} and its tangent differs by {turn:.3g} (both must be within {JOIN_TOLERANCE})"
                )
        table = np.vstack(checked)
        table.flags.writeable = False
        object.__setattr__(self, "rows", table)

    def design_pieces(self):
        return np.array(self.rows)

    @property
    def waypoints(self):
        """The start of every piece and the end of the last (NED, m)."""
        table = self.design_pieces()
        starts = table[:, PIECE_LAYOUT.slice("start")]
        last = table[-1]
        return np.vstack([starts, piece_position(last, float(last[PIECE_LAYOUT.slice("length")][0]))])


def vertical_loop(start, heading, radius, approach, exit_length, downward=True):
    """A :class:`PiecewisePath`: a level approach, a full loop in the vertical plane of ``heading``, a level exit.

    ``start`` (NED, m), ``heading`` (rad, the course of the level legs),
    ``radius`` (m) of the loop, ``approach`` and ``exit_length`` (m) of the
    level legs.  ``downward``: the loop first dives (the vehicle pitches nose
    down through -90 deg, climbs back through +90 deg); else it first
    climbs.  A whole loop ends where it began, so the
    exit leg continues the approach line.
    """
    forward = np.array([math.cos(heading), math.sin(heading), 0.0])
    down = np.array([0.0, 0.0, 1.0 if downward else -1.0])
    start = np.asarray(start, dtype=float)
    level = piece_row(start, forward, down, 0.0, 0.0, approach)
    loop = piece_row(start + approach * forward, forward, down, 1.0 / radius, 0.0, 2 * math.pi * radius)
    # after a whole loop the particle is back on the approach line, heading the same way
    after = piece_row(start + approach * forward, forward, down, 0.0, 0.0, exit_length)
    return PiecewisePath(np.vstack([level[:-1], loop[:-1], after[:-1]]))
