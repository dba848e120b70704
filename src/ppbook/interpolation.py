"""Global waypoints -> dense local waypoints: the seed's interpolator and better ones.

The planner returns a waypoint only where the heading changes (seed section 3.1). The seed's
``interpolar()`` (section 4.1) joins them into the dense "/waypoints_local" vector the controller
follows. This module offers three methods, all sampled by arc length at ``points_per_m``:

``"seed"``
    ``interpolar()`` as the seed describes it. Walking the list from the start, at waypoint ``i``
    it tries the triple ``(i, i+1, i+2)`` (only when ``interp_dim == 3``): if the x coordinates
    are strictly monotone it fits ``y = f(x)``; failing that, if the y coordinates are, it fits
    ``x = f(y)`` (both with ``scipy.interpolate.CubicSpline``, default "not-a-knot" ends, which on
    three knots is the parabola through them) and moves on to ``i + 2``. Otherwise it joins
    ``(i, i+1)`` with a straight line and moves on to ``i + 1``. So it takes the FIRST monotone
    triple it meets, never the best one (the limitation the seed names).
``"linear"``
    Straight lines between consecutive waypoints (the seed with ``interp_dim = 2``).
``"best_triples"``
    The seed's own suggested fix: the same pieces (lines and monotone three-point parabolas), but
    the partition of the waypoint list into pieces is chosen by dynamic programming to minimise
    the sum of squared heading jumps at the joints.
``"smooth"``
    Corner rounding: each interior waypoint is replaced by a circular arc tangent to both
    adjacent segments, so the heading is continuous (no jump at any joint) and no monotonicity
    is needed. The corner is cut by at most ``max_deviation`` (distance from the waypoint to the
    arc), each arc uses at most half of each adjacent segment, and with a costmap each arc is
    shrunk until its clearance from lethal cells is at least ``min(inscribed radius, clearance
    of the planner's own polyline there)``; an arc that cannot be made clear is dropped (the
    sharp corner is kept). This method does NOT pass through interior waypoints: it passes within
    ``max_deviation`` of each of them.

Every method starts exactly at the first waypoint and ends exactly at the last one, orders the
points from start to end and spaces them at most ``1 / points_per_m`` apart. ``"seed"``,
``"linear"`` and ``"best_triples"`` contain every global waypoint exactly. Consecutive duplicate
waypoints (closer than 1e-9 m) are removed before interpolating (a documented clean-up).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .departures import departs, departure
from .errors import ParameterError, is_finite_number, require
from .costmap import ObstacleDistance
from .geometry import point_to_polyline_distance, polyline_lengths, wrap_angle

METHODS = ("seed", "linear", "best_triples", "smooth")
_DUPLICATE_TOL = 1e-9  # [m] consecutive waypoints closer than this are merged
departure("repeated_waypoints", what="repeated consecutive global waypoints",
          seed="§4.1: interpolar() fits CubicSpline on the triple as given",
          ppbook="consecutive waypoints closer than 1e-9 m are merged before interpolating",
          why="a repeated point is neither x- nor y-monotone and gives a zero-length segment",
          notebooks=("02",))
_MAX_POINTS = 5_000_000  # guard against a points_per_m typo exhausting memory
_TABLE = 65  # table samples per span for the first guess of the arc-length inversion


def _check_settings(points_per_m, method, interp_dim, max_deviation):
    require(is_finite_number(points_per_m) and points_per_m > 0,
            f"points_per_m must be a positive number of points per metre, got {points_per_m!r}; "
            f"the seed uses about {InterpolationParams.points_per_m:g}")
    require(isinstance(method, str) and method in METHODS,
            f"unknown interpolation method {method!r}; use one of {METHODS}")
    require(not isinstance(interp_dim, bool) and interp_dim in (2, 3),
            f"interp_dim must be 2 (pairs) or 3 (try triples), got {interp_dim!r}")
    if max_deviation is not None:
        require(is_finite_number(max_deviation) and max_deviation >= 0,
                f"max_deviation must be a non-negative distance [m], got {max_deviation!r}")
    return float(points_per_m)


@dataclass(frozen=True)
class InterpolationParams:
    """The interpolator's parameters with the seed's defaults (section 4.2.13).

    Attributes
    ----------
    points_per_m : float
        ``escala_npoints``: local waypoints per metre of path [1/m]. The seed gives no number;
        its figure 4.3 (``rostopic echo /waypoints_local``) shows consecutive points
        0.0165-0.0168 m apart and 587 points over at least 9.7 m, i.e. about 60 per metre
        (12 per lookahead L = 0.2 m, above the seed's "ten points per L" rule of thumb).
    interp_dim : int
        2: join pairs only; 3: try triples first (seed default).
    method : str
        One of ``"seed"``, ``"linear"``, ``"best_triples"``, ``"smooth"``.
    max_deviation : float
        For ``"smooth"``: largest distance from a waypoint to its rounded corner [m]. 0.10 m is
        about the corner cut pure pursuit makes anyway at L = 0.35 m (0.26 L), so the smoothed
        reference does not ask for more cut than the controller takes.
    """

    points_per_m: float = departs(
        60.0, key="points_per_m", what="local waypoints per metre (escala_npoints)",
        seed="§4.1, §4.2.13: escala_npoints, no value given; figure 4.3 shows points 0.0165-0.0168 m apart",
        ppbook="60 points/m (read from figure 4.3), spaced by arc length",
        why="the seed gives no number; 60/m reproduces its figure 4.3 spacing",
        seed_setting="points_per_m=<your escala_npoints>", notebooks=("02",))
    interp_dim: int = 3
    method: str = "seed"
    max_deviation: float = 0.10

    def __post_init__(self):
        _check_settings(self.points_per_m, self.method, self.interp_dim, self.max_deviation)


_DEFAULTS = InterpolationParams()


@dataclass(frozen=True)
class Piece:
    """One piece of an interpolation.

    Attributes
    ----------
    case : str
        ``"x-monotone"`` (y = f(x)), ``"y-monotone"`` (x = f(y)), ``"linear"`` or ``"arc"``.
    waypoints : tuple of int
        Indices of the (cleaned) global waypoints the piece is built on: two for a line, three
        for a parabola, one (the rounded corner) for an arc.
    start, end : int
        First and last index of the piece in ``points`` (inclusive); consecutive pieces share
        the joint point, so ``points[start:end + 1]`` draws the piece.
    """

    case: str
    waypoints: tuple
    start: int
    end: int


@dataclass(frozen=True, eq=False)
class Interpolation:
    """Result of :func:`interpolate_pieces`: dense local waypoints and how they were made.

    Attributes
    ----------
    points : np.ndarray (M, 2)
        Local waypoints [m], start to end.
    waypoints : np.ndarray (N, 2)
        The global waypoints after removing consecutive duplicates [m].
    pieces : tuple of Piece
        In path order.
    method, points_per_m, interp_dim, max_deviation
        The settings used.
    costmap : Costmap or None
        The costmap the smooth arcs were checked against (and :meth:`metrics` measures clearance on).
    """

    points: np.ndarray
    waypoints: np.ndarray
    pieces: tuple
    method: str
    points_per_m: float
    interp_dim: int = 3
    max_deviation: float | None = None
    costmap: object = field(default=None, repr=False)

    @property
    def joints(self) -> np.ndarray:
        """Indices in ``points`` where one piece ends and the next starts (interior only)."""
        return np.array([p.end for p in self.pieces[:-1]], dtype=int)

    def metrics(self, costmap=None) -> dict:
        """:func:`interpolation_metrics` of this result (the costmap given, or the one used)."""
        grid = self.costmap if costmap is None else costmap
        return interpolation_metrics(self.points, self.waypoints, grid, joints=self.joints)

    def plot(self, ax=None, **kwargs):
        """Global waypoints in red over the local ones coloured by case (seed figures 4.1/4.2)."""
        from .plots.interpolation import plot_interpolation

        return plot_interpolation(self, ax=ax, **kwargs)


# ----------------------------------------------------------------------------------------------
# validation


def clean_waypoints(waypoints) -> np.ndarray:
    """Validate global waypoints (N, 2) [m] and drop consecutive duplicates.

    Raises :class:`~ppbook.ParameterError` for a wrong shape, NaN/inf, or fewer than two distinct
    points. Consecutive points closer than 1e-9 m are merged into one (the first is kept).

    Parameters
    ----------
    waypoints : array_like (N, 2)
        Global waypoints [m]; consecutive duplicates are removed.

    >>> clean_waypoints([[0, 0], [0, 0], [1, 0]]).tolist()
    [[0.0, 0.0], [1.0, 0.0]]
    """
    try:
        w = np.asarray(waypoints, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"waypoints must be an (N, 2) array of numbers [m]; got {exc}") from exc
    require(w.ndim == 2 and w.shape[1] == 2,
            f"waypoints must be an (N, 2) array of (x, y) [m], got shape {w.shape}; "
            "pass e.g. plan.waypoints")
    require(len(w) >= 2, f"interpolation needs at least two waypoints, got {len(w)}; "
            "pass the start and the goal at least")
    require(bool(np.all(np.isfinite(w))), "waypoints contain NaN or inf; remove or fix those rows")
    keep = np.concatenate([[True], np.hypot(*np.diff(w, axis=0).T) > _DUPLICATE_TOL])
    w = w[keep]
    require(len(w) >= 2, "all waypoints are the same point; interpolation needs two distinct points")
    return w




# ----------------------------------------------------------------------------------------------
# the seed's cases


def monotonicity_case(p0, p1, p2) -> str:
    """Which function the seed fits through three points (section 4.1).

    Returns ``"x-monotone"`` when x1 < x2 < x3 or x1 > x2 > x3 (fit y = f(x); checked first),
    else ``"y-monotone"`` when the y coordinates are strictly monotone (fit x = f(y)), else
    ``"neither"`` (the seed falls back to straight lines). Equal coordinates (vertical or
    horizontal segments, repeated points) are not strictly monotone.

    Parameters
    ----------
    p0, p1, p2 : (x, y)
        Three consecutive global waypoints [m].

    >>> monotonicity_case((0, 0), (1, 2), (2, 1))
    'x-monotone'
    >>> monotonicity_case((0, 0), (0, 1), (1, 2))
    'y-monotone'
    >>> monotonicity_case((0, 0), (1, 1), (0, 0.5))
    'neither'
    """
    p = np.asarray([p0, p1, p2], dtype=float)
    require(p.shape == (3, 2) and bool(np.all(np.isfinite(p))),
            "monotonicity_case takes three finite (x, y) points")
    for axis, case in ((0, "x-monotone"), (1, "y-monotone")):
        d = np.diff(p[:, axis])
        if np.all(d > 0) or np.all(d < 0):
            return case
    return "neither"


def _parabola(p, case):
    """Polynomial span coefficients (A, B, C) of the seed's three-point CubicSpline."""
    u_axis = 0 if case == "x-monotone" else 1
    u, v = p[:, u_axis], p[:, 1 - u_axis]
    # exact parabola by divided differences: CubicSpline "not-a-knot" on 3 knots is this parabola
    m01, m12 = (v[1] - v[0]) / (u[1] - u[0]), (v[2] - v[1]) / (u[2] - u[1])
    c2 = (m12 - m01) / (u[2] - u[0])
    c1 = m01 - c2 * (u[0] + u[1])
    c0 = v[0] - c1 * u[0] - c2 * u[0] ** 2
    A, B, C = np.zeros(2), np.zeros(2), np.zeros(2)
    A[1 - u_axis], B[1 - u_axis], C[1 - u_axis] = c0, c1, c2
    B[u_axis] = 1.0
    return A, B, C, u


class _Spans:
    """Path spans p(u) = A + B u + C u^2 (lines, parabolas) or arcs c + R (cos u, sin u).

    Each span also keeps its exact start point (a waypoint or a tangent point) and its piece.
    """

    def __init__(self):
        self.rows = []  # (kind, A, B, C, u0, u1, piece, start point)

    def poly(self, A, B, C, u0, u1, piece, start):
        self.rows.append((0, A, B, C, u0, u1, piece, np.asarray(start, float)))

    def line(self, a, b, piece):
        a, b = np.asarray(a, float), np.asarray(b, float)
        self.poly(a, b - a, np.zeros(2), 0.0, 1.0, piece, a)

    def arc(self, centre, radius, theta0, theta1, piece, start):
        self.rows.append((1, np.asarray(centre, float), np.array([radius, 0.0]), np.zeros(2),
                          theta0, theta1, piece, np.asarray(start, float)))

    def column(self, i):
        return np.array([r[i] for r in self.rows])


def _evaluate(kind, A, B, C, u):
    """Points of spans at parameters ``u`` (all arrays broadcast over spans)."""
    uu = u[..., None]
    poly = A + B * uu + C * uu * uu
    arc = A + B[..., :1] * np.stack([np.cos(u), np.sin(u)], axis=-1)
    return np.where((kind == 1)[..., None], arc, poly)


def _quadratic(kind, B, C):
    """Per span: |dp/du|^2 = a u^2 + b u + c, and whether the span is a curved parabola."""
    a = 4 * np.sum(C * C, axis=-1)
    b = 4 * np.sum(B * C, axis=-1)
    c = np.where(kind == 1, B[..., 0] ** 2, np.sum(B * B, axis=-1))
    curved = (kind == 0) & (a > 1e-24 * np.maximum(c, 1e-300))
    return np.where(curved, a, 1.0), b, c, curved


def _primitive(q, u):
    """An antiderivative F(u) of |dp/du| (exact arc length F(u1) - F(u0)).

    Lines |B| u, arcs R u; parabolas the closed form of the integral of sqrt(a u^2 + b u + c).
    """
    a, b, c, curved = q
    disc = np.maximum(4 * a * c - b * b, 0.0)
    w = 2 * a * u + b
    with np.errstate(divide="ignore", invalid="ignore"):
        tail = np.where(disc > 0, disc / (8 * a ** 1.5) * np.arcsinh(w / np.sqrt(disc)), 0.0)
    parabola = w * np.sqrt(np.maximum(a * u * u + b * u + c, 0.0)) / (4 * a) + tail
    return np.where(curved, parabola, np.sqrt(c) * u)


def _sample(spans: _Spans, points_per_m, start, end):
    """Sample spans by exact arc length, at most 1/points_per_m apart; exact start and end.

    Arc length is inverted by a table guess and Newton steps on the closed-form length.
    Returns the points (M, 2) and, per span, the index of its first point.
    """
    kind, A, B, C, u0, u1 = (spans.column(i) for i in range(6))
    sign = np.sign(u1 - u0)
    q = _quadratic(kind, B, C)
    F0 = _primitive(q, u0)
    length = np.abs(_primitive(q, u1) - F0)
    n = np.maximum(1, np.ceil(length * points_per_m - 1e-9)).astype(int)  # spacing <= 1/ppm (+ rounding)
    require(n.sum() < _MAX_POINTS, f"points_per_m={points_per_m:g} would make {n.sum()} points; "
            "use a smaller density", ParameterError)
    span = np.repeat(np.arange(len(n)), n)
    first = np.concatenate([[0], np.cumsum(n)[:-1]])
    j = np.arange(n.sum()) - first[span]
    target = j * (length / n)[span]
    # first guess from a table; one monotone table for all spans: span k shifted by
    # (lengths before k) + k. Exact for lines and arcs, whose length is linear in u.
    u_tab = u0[:, None] + (u1 - u0)[:, None] * np.linspace(0.0, 1.0, _TABLE)
    s_tab = np.abs(_primitive(tuple(x[:, None] for x in q), u_tab) - F0[:, None])
    offset = np.concatenate([[0.0], np.cumsum(length)[:-1]]) + np.arange(len(n))
    u = np.interp(target + offset[span], (s_tab + offset[:, None]).ravel(), u_tab.ravel())
    curved = q[3][span]
    if curved.any():  # Newton on sigma(u) = sign (F(u) - F(u0)) = target, parabolas only
        idx = span[curved]
        qc = tuple(x[idx] for x in q)
        uc, tc, sc = u[curved], target[curved], sign[idx]
        lo, hi = np.minimum(u0, u1)[idx], np.maximum(u0, u1)[idx]
        for _ in range(3):
            speed = np.sqrt(np.maximum(qc[0] * uc * uc + qc[1] * uc + qc[2], 1e-300))
            uc = np.clip(uc - (sc * (_primitive(qc, uc) - F0[idx]) - tc) / (sc * speed), lo, hi)
        u[curved] = uc
    k, Bk, Ck = kind[span], B[span], C[span]
    pts = _evaluate(k, A[span], Bk, Ck, u)
    pts[first] = spans.column(7)  # each span starts exactly at its knot / tangent point
    points = np.vstack([pts, end])
    points[0] = start
    return points, first


def _tangent(A, B, C, u0, u1, at_end):
    """Unit direction of travel of a polynomial span at its start or end."""
    u = u1 if at_end else u0
    d = (B + 2 * C * u) * np.sign(u1 - u0)
    return d / np.hypot(*d)


def _candidate_pieces(w, i, interp_dim, both_cases):
    """Pieces that may start at waypoint i: (case, indices, [spans as (A, B, C, u0, u1)])."""
    out = []
    if interp_dim == 3 and i + 2 < len(w):
        case = monotonicity_case(*w[i:i + 3])
        cases = [case] if case != "neither" else []
        if both_cases and case == "x-monotone" and monotonicity_case(*w[i:i + 3][:, ::-1]) == "x-monotone":
            cases.append("y-monotone")  # y is also monotone: the DP may prefer x = f(y)
        for c in cases:
            A, B, C, u = _parabola(w[i:i + 3], c)
            out.append((c, (i, i + 1, i + 2), [(A, B, C, u[0], u[1], w[i]),
                                               (A, B, C, u[1], u[2], w[i + 1])]))
    a, b = w[i], w[i + 1]
    out.append(("linear", (i, i + 1), [(a, b - a, np.zeros(2), 0.0, 1.0, a)]))
    return out


def _seed_pieces(w, interp_dim):
    """The seed's walk: first monotone triple (x before y), else a pair."""
    pieces, i = [], 0
    while i < len(w) - 1:
        piece = _candidate_pieces(w, i, interp_dim, both_cases=False)[0]
        pieces.append(piece)
        i = piece[1][-1]
    return pieces


def _best_pieces(w, interp_dim):
    """Partition into lines / monotone parabolas minimising the sum of squared joint jumps."""
    n = len(w)
    # best[i] = list of (cost, end_tangent, chain) for chains of pieces ending at waypoint i
    best = {0: [(0.0, None, [])]}
    for i in range(n - 1):
        for piece in _candidate_pieces(w, i, interp_dim, both_cases=True):
            first, last = piece[2][0][:5], piece[2][-1][:5]
            t_in = _tangent(*first, at_end=False)
            opts = []
            for cost, t_end, chain in best.get(i, []):
                jump = 0.0 if t_end is None else float(wrap_angle(
                    np.arctan2(t_in[1], t_in[0]) - np.arctan2(t_end[1], t_end[0])))
                opts.append((cost + jump * jump, chain))
            if not opts:
                continue
            cost, chain = min(opts, key=lambda o: o[0])
            j = piece[1][-1]
            best.setdefault(j, []).append((cost, _tangent(*last, at_end=True), chain + [piece]))
    return min(best[n - 1], key=lambda o: o[0])[2]


# ----------------------------------------------------------------------------------------------
# the smoothing method


def _fillets(w, max_deviation, grid):
    """Setback t [m] of the arc at every interior waypoint (0 = sharp corner kept)."""
    d = np.diff(w, axis=0)
    seg = np.hypot(*d.T)
    u = d / seg[:, None]
    phi = wrap_angle(np.arctan2(u[1:, 1], u[1:, 0]) - np.arctan2(u[:-1, 1], u[:-1, 0]))
    a = np.abs(phi)
    roundable = (a > 1e-9) & (a < np.pi - 1e-6)
    with np.errstate(divide="ignore"):
        t = np.where(roundable, max_deviation / np.tan(a / 4), 0.0)
    t = np.minimum(t, 0.5 * np.minimum(seg[:-1], seg[1:]))
    if grid is not None and roundable.any():
        clearance = ObstacleDistance(grid)
        inscribed = float(getattr(grid, "inscribed_radius", 0.0))
        # sample each arc (and the legs it replaces) at most half a cell apart
        longest = float(np.max(np.where(roundable, t, 0.0))) * np.pi
        k = np.linspace(0.0, 1.0, int(np.clip(np.ceil(2 * longest / grid.resolution), 32, 4000)) + 1)
        # clearance of the polyline stretch each arc replaces
        legs = np.concatenate([w[1:-1, None] - (t[:, None] * (1 - k))[..., None] * u[:-1, None],
                               w[1:-1, None] + (t[:, None] * k)[..., None] * u[1:, None]], axis=1)
        poly_clear = clearance(legs.reshape(-1, 2)).reshape(len(t), -1).min(axis=1)
        # an arc keeps min(inscribed radius, the replaced polyline's clearance) less 1e-9 for
        # rounding, and never enters a lethal cell
        required = np.maximum(np.minimum(inscribed, poly_clear) - 1e-9, 1e-9)
        bad = roundable.copy()
        for _ in range(40):
            arcs = _arc_points(w[1:-1], u[:-1], u[1:], phi, t, k)
            clear = clearance(arcs.reshape(-1, 2)).reshape(len(t), -1).min(axis=1)
            bad = roundable & (t > 0) & (clear < required)
            if not bad.any():
                break
            t = np.where(bad, 0.75 * t, t)
        t = np.where(bad, 0.0, t)
    return t, phi, u


def _arc_geometry(vertex, u_in, u_out, phi, t):
    """Tangent points, centres, radii and start angles of corner arcs (vectorised)."""
    half = np.tan(np.abs(phi) / 2)
    radius = np.where(t > 0, t / np.where(half > 0, half, 1.0), 0.0)
    t_in = vertex - t[:, None] * u_in
    t_out = vertex + t[:, None] * u_out
    left = np.stack([-u_in[:, 1], u_in[:, 0]], axis=-1) * np.sign(phi)[:, None]
    centre = t_in + radius[:, None] * left
    theta0 = np.arctan2(*(t_in - centre).T[::-1])
    return t_in, t_out, centre, radius, theta0


def _arc_points(vertex, u_in, u_out, phi, t, k):
    """Points (corners, len(k), 2) along each corner arc at fractions k of its sweep."""
    _, _, centre, radius, theta0 = _arc_geometry(vertex, u_in, u_out, phi, t)
    ang = theta0[:, None] + phi[:, None] * k
    return centre[:, None] + radius[:, None, None] * np.stack([np.cos(ang), np.sin(ang)], axis=-1)


def _smooth_spans(w, max_deviation, grid):
    t, phi, u = _fillets(w, max_deviation, grid)
    t_in, t_out, centre, radius, theta0 = _arc_geometry(w[1:-1], u[:-1], u[1:], phi, t)
    spans, pieces = _Spans(), []
    start = w[0]
    for i in range(len(w) - 1):
        stop = w[i + 1] if i == len(w) - 2 or t[i] == 0 else t_in[i]
        if np.hypot(*(stop - start)) > 1e-12:
            spans.line(start, stop, len(pieces))
            pieces.append(("linear", (i, i + 1)))
        if i < len(w) - 2:
            if t[i] > 0:
                spans.arc(centre[i], radius[i], theta0[i], theta0[i] + phi[i], len(pieces), t_in[i])
                pieces.append(("arc", (i + 1,)))
                start = t_out[i]
            else:
                start = w[i + 1]
    return spans, pieces


# ----------------------------------------------------------------------------------------------
# public API


def interpolate_pieces(waypoints, points_per_m=_DEFAULTS.points_per_m, method=_DEFAULTS.method, *,
                       interp_dim=_DEFAULTS.interp_dim, costmap=None, max_deviation=None) -> Interpolation:
    """Interpolate global waypoints into local ones and keep the pieces (seed ``interpolar()``).

    Parameters
    ----------
    waypoints : array (N, 2)
        Global waypoints [m] from start to goal (e.g. ``plan.waypoints``), N >= 2.
    points_per_m : float
        Local waypoints per metre of path [1/m] (seed ``escala_npoints``); spacing <= 1/points_per_m.
    method : {"seed", "linear", "best_triples", "smooth"}
        See the module docstring.
    interp_dim : {2, 3}
        Seed ``interp_dim``: 2 joins pairs only, 3 tries triples first (seed and best_triples).
    costmap : Costmap or GridMap, optional
        For ``"smooth"``: shrink arcs that would come closer to lethal cells than the inscribed
        radius (or than the polyline itself). Kept on the result for :meth:`Interpolation.metrics`.
    max_deviation : float, optional
        For ``"smooth"``: largest corner cut [m]; default ``InterpolationParams.max_deviation``.

    Returns
    -------
    Interpolation

    Examples
    --------
    >>> r = interpolate_pieces([[0, 0], [1, 1], [2, 0], [2, -1]], points_per_m=10)
    >>> [p.case for p in r.pieces]
    ['x-monotone', 'linear']
    >>> r.points[[0, -1]].tolist()
    [[0.0, 0.0], [2.0, -1.0]]
    """
    ppm = _check_settings(points_per_m, method, interp_dim, max_deviation)
    w = clean_waypoints(waypoints)
    if method == "smooth":
        dev = _DEFAULTS.max_deviation if max_deviation is None else float(max_deviation)
        spans, pieces = _smooth_spans(w, dev, costmap)
    else:
        dev = None
        dim = 2 if method == "linear" else interp_dim
        chosen = _best_pieces(w, dim) if method == "best_triples" else _seed_pieces(w, dim)
        spans, pieces = _Spans(), []
        for case, idx, rows in chosen:
            for *row, knot in rows:
                spans.poly(*row, len(pieces), knot)
            pieces.append((case, idx))
    points, first = _sample(spans, ppm, w[0], w[-1])
    span_piece = spans.column(6)
    starts = [int(first[np.argmax(span_piece == k)]) for k in range(len(pieces))]
    ends = starts[1:] + [len(points) - 1]
    result_pieces = tuple(Piece(case, tuple(int(i) for i in idx), s, e)
                          for (case, idx), s, e in zip(pieces, starts, ends))
    return Interpolation(points, w, result_pieces, method, ppm, interp_dim, dev, costmap)


def interpolate(waypoints, points_per_m=_DEFAULTS.points_per_m, method=_DEFAULTS.method, *,
                interp_dim=_DEFAULTS.interp_dim, costmap=None, max_deviation=None) -> np.ndarray:
    """Dense local waypoints (M, 2) [m] from global ones; the seed's ``interpolar()`` (section 4.1).

    Same parameters as :func:`interpolate_pieces`, which also returns the pieces and their cases.

    Parameters
    ----------
    waypoints : array_like (N, 2)
        Global waypoints [m].
    points_per_m : float
        Local waypoints per metre [1/m] (seed ``escala_npoints``).
    method : {"seed", "linear", "best_triples", "smooth"}
        Interpolation method.
    interp_dim : {2, 3}
        Seed ``interp_dim``: 2 joins pairs only, 3 tries triples first.
    costmap : Costmap, optional
        Costmap whose lethal cells the clearance is measured from (and, for ``"smooth"``, kept).
    max_deviation : float, optional
        For ``"smooth"``: largest corner cut [m] (default 0.10).

    >>> interpolate([[0, 0], [1, 0]], points_per_m=4).tolist()
    [[0.0, 0.0], [0.25, 0.0], [0.5, 0.0], [0.75, 0.0], [1.0, 0.0]]
    """
    return interpolate_pieces(waypoints, points_per_m, method, interp_dim=interp_dim,
                              costmap=costmap, max_deviation=max_deviation).points


# ----------------------------------------------------------------------------------------------
# measures


def interpolation_metrics(points, waypoints, costmap=None, *, joints=None) -> dict:
    """Measures that compare interpolations of the same global waypoints.

    Parameters
    ----------
    points : array (M, 2)
        Local waypoints [m].
    waypoints : array (N, 2)
        The global waypoints (the planner's polyline) [m].
    costmap : Costmap or GridMap, optional
        Adds clearance from lethal cells.
    joints : array of int, optional
        Indices in ``points`` of the joints between pieces; default: the local point nearest to
        each interior global waypoint.

    Returns
    -------
    dict
        ``max_turn_per_step_deg`` (also under its old name ``max_heading_jump_deg``, and
        ``max_heading_jump_rad``): largest heading change between consecutive local
        segments anywhere (at a sharp joint it is the joint's jump; on a smooth curve it is
        curvature x spacing); ``heading_changes_deg`` at every interior local point (aligned with
        ``s``); ``mean_heading_jump_deg`` and ``heading_jumps_deg`` at the joints;
        ``s`` [m] and ``curvature`` [1/m] (signed, discrete: heading change / mean adjacent
        spacing, at each interior local point); ``max_abs_curvature`` [1/m];
        ``max_deviation_m`` (local points from the polyline); ``max_waypoint_miss_m`` (global
        waypoints from the local polyline); ``length_m``; with a costmap ``min_clearance_m`` and
        ``polyline_min_clearance_m`` (the planner's straight segments at the same density).

    >>> m = interpolation_metrics([[0, 0], [1, 0], [1, 1]], [[0, 0], [1, 0], [1, 1]])
    >>> round(m["max_heading_jump_deg"], 6), m["max_deviation_m"]
    (90.0, 0.0)
    """
    p = np.asarray(points, dtype=float)
    w = clean_waypoints(waypoints)
    require(p.ndim == 2 and p.shape[1] == 2 and len(p) >= 2, "points must be an (M, 2) array, M >= 2")
    d = np.diff(p, axis=0)
    seg = np.hypot(*d.T)
    keep = seg > _DUPLICATE_TOL
    heading = np.arctan2(d[keep, 1], d[keep, 0])
    vertex = np.flatnonzero(keep)[1:]  # index in points of each interior vertex kept
    jump = wrap_angle(np.diff(heading))
    ds = 0.5 * (seg[keep][:-1] + seg[keep][1:])
    s = polyline_lengths(p)
    if joints is None:
        joints = np.array([int(np.argmin(np.hypot(*(p - q).T))) for q in w[1:-1]], dtype=int)
    joints = np.asarray(joints, dtype=int)
    pos = np.searchsorted(vertex, joints)
    at = pos[(pos < len(vertex)) & (vertex[np.minimum(pos, len(vertex) - 1)] == joints)]
    joint_jumps = np.degrees(np.abs(jump[at])) if len(jump) else np.zeros(0)
    out = {
        "max_heading_jump_rad": float(np.max(np.abs(jump), initial=0.0)),
        "max_heading_jump_deg": float(np.degrees(np.max(np.abs(jump), initial=0.0))),
        # the same number under the name of what it measures (the old key stays for scripts)
        "max_turn_per_step_deg": float(np.degrees(np.max(np.abs(jump), initial=0.0))),
        "mean_heading_jump_deg": float(joint_jumps.mean()) if len(joint_jumps) else 0.0,
        "heading_jumps_deg": joint_jumps,
        "heading_changes_deg": np.degrees(np.abs(jump)),
        "s": s[vertex],
        "curvature": jump / ds if len(jump) else np.zeros(0),
        "max_abs_curvature": float(np.max(np.abs(jump / ds), initial=0.0)) if len(jump) else 0.0,
        "max_deviation_m": float(point_to_polyline_distance(p, w).max()),
        "max_waypoint_miss_m": float(point_to_polyline_distance(w, p).max()),
        "length_m": float(s[-1]),
    }
    if costmap is not None:
        clearance = ObstacleDistance(costmap)
        out["min_clearance_m"] = float(clearance(p).min())
        spacing = float(np.median(seg[keep])) if keep.any() else 0.05
        straight = interpolate(w, 1.0 / max(spacing, 1e-3), "linear")
        out["polyline_min_clearance_m"] = float(clearance(straight).min())
    return out
