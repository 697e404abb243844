r"""Resolution by tolerance: vertex counts from a distance bound, checked by measurement.

The mesh approximates a *smooth surface*: for every slice parameter :math:`\tau` along the
staircase (slice :math:`k` at :math:`\tau = k`, the arc-length fractions :math:`f_0, f_1` of its
two ring vertices interpolated linearly in between), the biased hermite from the exact start
profile's point at :math:`f_0(\tau)` to the exact end profile's point at :math:`f_1(\tau)`,

.. math:: S(\tau, t) = h_{00}(t)\,P_0(f_0) + h_{10}(t)\,m_0 + h_{01}(t)\,P_1(f_1)
          + h_{11}(t)\,m_1,

with the joint's bias rule on that slice's own chord. Mesh vertices lie on it by construction.
The **deviation** (:func:`deviation`) is the largest distance :math:`\lVert X - S(\tau_X,
t_X)\rVert` over every wall triangle's edge midpoints and centroid :math:`X`, with
:math:`(\tau_X, t_X)` the same combination of the corners' parameters — an upper bound on the
distance to the surface. Caps, rims and sleeves are flat or straight: their deviation is the
ring's, measured on the ring rows.

Given ``tolerance`` :math:`\varepsilon`, :func:`resolve` picks the counts not given explicitly:

- around each ring, from each curved stretch's curvature radius :math:`\rho` and turning
  :math:`\theta`: :math:`\lceil \theta / (2 \arccos(1 - \varepsilon/2\rho)) \rceil` vertices (a
  circle: :math:`\lceil \pi / \arccos(1 - \varepsilon / 2r) \rceil`);
- along the slices, Wang's bound on a cubic's chord error over its Bézier control polygon
  :math:`A,\ A + m_0/3,\ B - m_1/3,\ B`: :math:`\lceil \sqrt{0.75\,M / (\varepsilon/2)} \rceil`
  intervals with :math:`M = \max(\lVert B - A - (2m_0 + m_1)/3 \rVert, \lVert A - B + (m_0 +
  2m_1)/3 \rVert)`, the largest over all slices, plus 1 for the end row;

each direction getting half the tolerance, since the errors add at a quad's centre. The joint is
then built and measured; while the deviation is over :math:`\varepsilon`, the count of the
direction whose own edges are over :math:`\varepsilon/2` (or every free count) is raised by
:math:`\sqrt{\text{error}/\text{target}}` (chord errors fall with the square of the count).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import SpecError
from ..geometry.bias import slice_tangents
from ..geometry.hermite import hermite_basis
from ..typed import FloatArray
from .sections import Section, place_profile
from .segment import Segment

if TYPE_CHECKING:
    from ..spec import Spec
    from .layout import JointLayout
    from .rings import JointFrame

MAX_ROUNDS = 12
"""Builds tried before giving up on meeting a tolerance."""


def wang_intervals(
    p0: ArrayLike, m0: ArrayLike, p1: ArrayLike, m1: ArrayLike, tolerance: float
) -> np.ndarray:
    r"""Intervals per hermite that keep its polyline within ``tolerance`` (Wang's bound).

    Parameters
    ----------
    p0, m0, p1, m1 : (k, 3) float
    tolerance : float

    Returns
    -------
    (k,) int
        :math:`\lceil \sqrt{0.75 M / \varepsilon} \rceil \ge 1`.
    """
    p0, m0, p1, m1 = (np.asarray(a, dtype=np.float64) for a in (p0, m0, p1, m1))
    first = np.linalg.norm(p1 - p0 - (2.0 * m0 + m1) / 3.0, axis=-1)
    second = np.linalg.norm(p0 - p1 + (m0 + 2.0 * m1) / 3.0, axis=-1)
    bound = np.maximum(first, second)
    return np.maximum(np.ceil(np.sqrt(0.75 * bound / tolerance)), 1).astype(np.int64)


def ring_segments(outline: Any, tolerance: float) -> int:
    r"""Vertices around a profile for a chord error of ``tolerance``.

    Uses :func:`tubejoin.geometry.profiles.segments_for_tolerance` where the profile module has
    it; otherwise the circle rule :math:`\lceil \pi / \arccos(1 - \varepsilon/r) \rceil` on the
    radius :math:`r = P / 2\pi` of the profile's perimeter, at least the profile's minimum.
    """
    from ..geometry import profiles

    rule = getattr(profiles, "segments_for_tolerance", None)
    if rule is not None:
        return int(rule(outline, tolerance))
    radius = outline.perimeter() / (2.0 * math.pi)
    ratio = min(tolerance / radius, 1.0)
    count = math.ceil(math.pi / math.acos(1.0 - ratio)) if ratio < 1.0 else 3
    return max(count, profiles.minimum_segments(outline))


def points_at(outline: Any, fractions: ArrayLike) -> FloatArray:
    """Points of a profile at arc-length fractions ``(k,)`` in ``[0, 1]`` → ``(k, 2)``."""
    from ..geometry import profiles

    public = getattr(profiles, "points_at", None)
    fractions = np.asarray(fractions, dtype=np.float64)
    if public is not None:
        return np.asarray(public(outline, fractions)[0])
    curve = outline._outline()
    measures = np.linspace(0.0, curve.total, 4097)
    _, _, arc = curve.evaluate(measures)
    wanted = np.interp(fractions * curve.perimeter, arc, measures)
    return curve.evaluate(wanted)[0]


def smooth_points(segment: Segment, tau: FloatArray, t: FloatArray) -> FloatArray:
    r"""Points :math:`S(\tau, t)` of a segment's smooth surface (module docstring).

    Parameters
    ----------
    segment : Segment
        Its sections carry their exact outlines.
    tau : (m,) float
        Slice parameters in :math:`[0, K]` (:math:`K` is slice 0 again).
    t : (m,) float

    Returns
    -------
    (m, 3) float
    """
    knots = np.arange(segment.slices + 1, dtype=np.float64)

    def ends(section: Section, column: int) -> FloatArray:
        index = segment.pairs[:, column]
        # unroll: a staircase may reach the seam again (index 0) before its last pair
        laps = np.concatenate([[0], np.cumsum(np.diff(index) < 0)])
        fractions = np.append(section.fractions[index] + laps, 1.0)
        where = np.interp(tau, knots, fractions) % 1.0
        points = points_at(section.outline, where)
        return place_profile(points, section.center, section.tangent, section.seam)

    start, end = ends(segment.start, 0), ends(segment.end, 1)
    m0, m1 = slice_tangents(
        segment.bias_kind,
        start,
        end,
        segment.start.tangent,
        segment.end.tangent,
        segment.bias_params,
    )
    basis = hermite_basis(t)
    return basis[:, 0:1] * start + basis[:, 1:2] * m0 + basis[:, 2:3] * end + basis[:, 3:4] * m1


@dataclass(frozen=True)
class Deviation:
    """Measured distances from a mesh to its smooth surface.

    Attributes
    ----------
    maximum : float
        Over every measured point.
    start_ring, end_ring : float
        Over the edge midpoints of the first and the last ring row.
    along : float
        Over the edge midpoints along the slices.
    """

    maximum: float
    start_ring: float
    end_ring: float
    along: float


_STENCILS: tuple[tuple[str, tuple[tuple[int, int], ...]], ...] = (
    ("ring", ((0, 0), (1, 0))),
    ("along", ((0, 0), (0, 1))),
    ("diagonal", ((0, 0), (1, 1))),
    ("centroid", ((0, 0), (1, 0), (1, 1))),
    ("centroid", ((0, 0), (1, 1), (0, 1))),
)
"""Measured points of each quad ``(k, r)``: corners as (slice step, row step), equal weights —
edge midpoints along the ring, along the slice and across, and both triangles' centroids."""


def segment_deviation(segment: Segment) -> Deviation:
    """:class:`Deviation` of one segment's strips (see the module docstring)."""
    grid = segment.grid
    rows, slices = grid.shape[:2]
    wrapped = np.concatenate([grid, grid[:, :1]], axis=1)  # (S, K + 1, 3)
    t_rows = np.linspace(0.0, 1.0, rows)
    k, r = np.meshgrid(np.arange(slices), np.arange(rows), indexing="xy")
    found: dict[str, list[FloatArray]] = {"ring": [], "along": [], "diagonal": [], "centroid": []}
    ring_rows: dict[str, FloatArray] = {}
    for name, corners in _STENCILS:
        last_row = rows - (1 if any(dr for _, dr in corners) else 0)
        kk, rr = k[:last_row].ravel(), r[:last_row].ravel()
        mesh = sum(wrapped[rr + dr, kk + dk] for dk, dr in corners) / len(corners)
        tau = sum(kk + dk for dk, _ in corners) / len(corners)
        t = sum(t_rows[rr + dr] for _, dr in corners) / len(corners)
        distance = np.linalg.norm(mesh - smooth_points(segment, tau, t), axis=1)
        found[name].append(distance)
        if name == "ring":
            ring_rows["start"] = distance[rr == 0]
            ring_rows["end"] = distance[rr == rows - 1]
    every = np.concatenate([d for ds in found.values() for d in ds])
    return Deviation(
        maximum=float(every.max()),
        start_ring=float(ring_rows["start"].max()),
        end_ring=float(ring_rows["end"].max()),
        along=float(np.concatenate(found["along"]).max()),
    )


def deviation(layout: JointLayout) -> Deviation:
    """The largest :class:`Deviation` over a joint's outer and inner surfaces."""
    parts = [segment_deviation(layout.outer)]
    if layout.inner is not None:
        parts.append(segment_deviation(layout.inner))
    return Deviation(*(max(getattr(p, f) for p in parts) for f in Deviation.__dataclass_fields__))


def resolve(
    spec: Spec,
    frame: JointFrame,
    make_layout: Callable[..., JointLayout],
    *,
    max_vertices: int,
) -> tuple[JointLayout, Deviation | None]:
    """The joint's layout with its counts resolved, and its measured deviation when a
    tolerance decided any of them (see the module docstring).

    Parameters
    ----------
    spec : Spec
    frame : JointFrame
    make_layout : callable
        ``make_layout(spec, frame, start_segments=, end_segments=, samples=)``
        (:func:`tubejoin.mesh.joint.joint_layout`).
    max_vertices : int
        No layout over this many vertices is built.

    Raises
    ------
    SpecError
        When the tolerance needs more than ``max_vertices`` vertices, or is not met after
        :data:`MAX_ROUNDS` builds.
    """
    tolerance = spec.tolerance
    counts = {
        "start_segments": spec.segments_at("start"),
        "end_segments": spec.segments_at("end"),
        "samples": spec.samples,
    }
    if tolerance is None:
        check_counts(spec, counts, max_vertices)
        return make_layout(spec, frame, **counts), None
    free = {
        "start_segments": spec.start.segments is None and not spec.fixed_segments,
        "end_segments": spec.end.segments is None and not spec.fixed_segments,
        "samples": not spec.fixed_samples,
    }
    for key, tube_end in (("start_segments", spec.start), ("end_segments", spec.end)):
        if free[key]:
            counts[key] = ring_segments(tube_end.outline, tolerance / 2.0)
    if free["samples"]:
        rings = make_layout(spec, frame, **{**counts, "samples": 2})
        counts["samples"] = samples_for_tolerance(rings, tolerance / 2.0)
    for _ in range(MAX_ROUNDS):
        check_counts(spec, counts, max_vertices)
        layout = make_layout(spec, frame, **counts)
        measured = deviation(layout)
        if measured.maximum <= tolerance or not any(free.values()):
            return layout, measured
        counts = raised(counts, free, measured, tolerance)
    raise SpecError(
        "tolerance",
        f"{spec.tolerance:g} not met after {MAX_ROUNDS} refinements (deviation "
        f"{measured.maximum:.3g}); give larger counts or a larger tolerance",
    )


def samples_for_tolerance(layout: JointLayout, tolerance: float) -> int:
    """Wang's bound over every slice of the layout's surfaces, plus the end row."""
    segments = [layout.outer] + ([layout.inner] if layout.inner is not None else [])
    intervals = max(
        int(wang_intervals(s.ends[0], s.tangents[0], s.ends[1], s.tangents[1], tolerance).max())
        for s in segments
    )
    return max(intervals + 1, 2)


def raised(
    counts: dict[str, int], free: dict[str, bool], measured: Deviation, tolerance: float
) -> dict[str, int]:
    """Counts raised where the measured error is over its share (see the module docstring)."""
    target = tolerance / 2.0
    errors = {
        "start_segments": measured.start_ring,
        "end_segments": measured.end_ring,
        "samples": measured.along,
    }
    over = {key for key, error in errors.items() if free[key] and error > target}
    if not over:  # each direction within its share, their sum not: refine every free one
        over = {key for key in counts if free[key]}
        errors = dict.fromkeys(counts, measured.maximum)
        target = tolerance
    result = dict(counts)
    for key in over:
        factor = math.sqrt(errors[key] / target) * 1.05
        intervals = counts[key] - (1 if key == "samples" else 0)
        result[key] = max(math.ceil(intervals * factor), intervals + 1) + (
            1 if key == "samples" else 0
        )
    return result


def check_counts(spec: Spec, counts: dict[str, int], max_vertices: int) -> None:
    """Refuse counts whose mesh could exceed ``max_vertices``, or whose pairing table would
    exceed :data:`tubejoin.limits.MAX_PAIRING_CELLS`, before anything is allocated.

    Raises
    ------
    SpecError
        Naming ``segments`` (or ``tolerance`` when it chose the counts) and the cap.
    """
    from ..limits import MAX_PAIRING_CELLS

    n0, n1, samples = counts["start_segments"], counts["end_segments"], counts["samples"]
    field = "tolerance" if spec.tolerance is not None else "segments"
    sizes = f"{n0} segments" if n0 == n1 else f"{n0} and {n1} segments"
    count = spec.vertex_bound(n0, n1, samples)
    if count > max_vertices:
        raise SpecError(
            field,
            f"{sizes} × {samples} samples make {count:,} vertices, more than the cap of "
            f"{max_vertices:,} (raise it with --max-vertices)",
            spec.source,
        )
    if not spec.identity_pairing(n0, n1) and n0 * n1 > MAX_PAIRING_CELLS:
        raise SpecError(
            field,
            f"pairing {n0} with {n1} ring vertices takes {n0 * n1:,} table cells, more than "
            f"{MAX_PAIRING_CELLS:,}; use fewer segments",
            spec.source,
        )
