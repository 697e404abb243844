r"""Resolution by tolerance: vertex counts from a distance bound, checked by measurement.

The mesh's **deviation** from its smooth surface is measured by :mod:`.deviation`.

Given ``tolerance`` :math:`\varepsilon`, :func:`resolve` picks the counts not given explicitly,
each direction getting half the tolerance (the errors add at a quad's centre):

- around each ring, :func:`tubejoin.geometry.profiles.segments_for_tolerance` (from each curved
  stretch's curvature radius :math:`\rho` and turning :math:`\theta`,
  :math:`\lceil \theta / (2 \arccos(1 - \varepsilon/2\rho)) \rceil`; a circle
  :math:`\lceil \pi / \arccos(1 - \varepsilon / 2r) \rceil`);
- along circular slices (``arc``), equal-angle steps on the largest
  (:func:`~tubejoin.geometry.arcs.arc_intervals`); along other slices, Wang's bound on a
  cubic's chord error, :func:`tubejoin.geometry.tolerance.slice_samples`:
  :math:`\lceil \sqrt{0.75\,M / (\varepsilon/2)} \rceil` intervals plus the end row, with
  :math:`M = \max(\lVert B - A - (2m_0 + m_1)/3 \rVert, \lVert A - B + (m_0 + 2m_1)/3
  \rVert)`, the largest over all slices of both surfaces.

The joint is then built and measured; while the deviation is over :math:`\varepsilon`, only the
count of each direction whose own edges are over :math:`\varepsilon/2` (or, when none is, every
free count: the two errors add inside the quads) is raised by
:math:`1.05\sqrt{\text{error}/\text{target}}` (chord errors fall with the square of the count).
The deviation need not fall every round (under ``normal`` or ``distance`` pairing the staircase
changes with the counts: a round may rise before the next one meets the tolerance), but once a
free count has doubled since the lowest deviation so far without lowering it (:func:`stalled`),
what is left is not a chord error that finer counts reduce, and the refinement stops with a
:class:`SpecError` naming the deviation reached (a 97-vertex triangle lofted to a 3-point one
through ``keys`` keeps 0.64 inside its fan triangles at any ``samples``).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from ..errors import SpecError
from ..geometry.arcs import arc_intervals, circular_slices, stands_for_circles
from ..geometry.profiles import segments_for_tolerance
from ..geometry.tolerance import slice_samples
from .deviation import Deviation, deviation
from .layout import JointLayout, joint_layout
from .segment import Segment

if TYPE_CHECKING:
    from ..spec import Spec
    from .rings import JointFrame

MAX_ROUNDS = 12
"""Builds tried before giving up on meeting a tolerance."""


def resolve(
    spec: Spec,
    frame: JointFrame,
    *,
    max_vertices: int,
) -> tuple[JointLayout, Deviation | None]:
    """The joint's layout with its counts resolved, and its measured deviation when a
    tolerance decided any of them (see the module docstring).

    Parameters
    ----------
    spec : Spec
    frame : JointFrame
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
        return joint_layout(spec, frame, **counts), None
    free = {
        "start_segments": spec.start.segments is None and not spec.fixed_segments,
        "end_segments": spec.end.segments is None and not spec.fixed_segments,
        "samples": not spec.fixed_samples,
    }
    for key, end in (("start_segments", "start"), ("end_segments", "end")):
        if free[key]:
            outline = getattr(spec, end).outline
            counts[key] = max(
                segments_for_tolerance(outline, tolerance / 2.0), spec.fewest_segments(end)
            )
    counts = shared_circle_counts(spec, counts, free)
    if free["samples"]:
        rings = joint_layout(spec, frame, **{**counts, "samples": 2})
        segments = [rings.outer] + ([rings.inner] if rings.inner is not None else [])
        counts["samples"] = max(estimated_samples(s, tolerance / 2.0) for s in segments)
    best: tuple[dict[str, int], Deviation] | None = None
    for _ in range(MAX_ROUNDS):
        check_counts(spec, counts, max_vertices)
        layout = joint_layout(spec, frame, **counts)
        measured = deviation(layout)
        if measured.maximum <= tolerance or not any(free.values()):
            return layout, measured
        if best is None or measured.maximum < best[1].maximum:
            best = (counts, measured)
        elif stalled(best[0], counts, free):
            raise SpecError(
                "tolerance",
                f"{tolerance:g} cannot be met: the deviation reached {best[1].maximum:.4g} "
                f"with {describe(best[0])} and {describe(counts)} did not lower it; give a "
                "larger tolerance or other counts",
                spec.source,
            )
        more = raised(counts, free, measured, tolerance)
        if more is None:  # the counts given explicitly limit the deviation
            return layout, measured
        counts = shared_circle_counts(spec, more, free)
    raise SpecError(
        "tolerance",
        f"{spec.tolerance:g} not met after {MAX_ROUNDS} refinements (deviation "
        f"{measured.maximum:.4g}); give larger counts or a larger tolerance",
        spec.source,
    )


def shared_circle_counts(
    spec: Spec, counts: dict[str, int], free: dict[str, bool]
) -> dict[str, int]:
    """Two circle ends whose counts the tolerance chooses get the larger of the two: under
    ``arclength`` pairing (without keys) their rings then share their fractions and pair one to
    one, where two counts would give each ring the other's fractions too
    (:func:`~.sections.matched_sections`), up to their sum (a reducer from radius 10 to 6 at
    ``tolerance: 0.05``: 45 and 35 vertices made rings of 75)."""
    keys = ("start_segments", "end_segments")
    if (
        spec.pairing != "arclength"
        or spec.keys
        or not (spec.start.circle and spec.end.circle)
        or not all(free[key] for key in keys)
    ):
        return counts
    larger = max(counts[key] for key in keys)
    return {**counts, **dict.fromkeys(keys, larger)}


def estimated_samples(segment: Segment, tolerance: float) -> int:
    """Rows along a segment's slices for a chord error within ``tolerance``: for slices that
    stand for circles and lie on them, equal-angle steps on the largest one
    (:func:`~tubejoin.geometry.arcs.arc_intervals`, the cubic being near-uniform in angle),
    else Wang's bound (:func:`~tubejoin.geometry.tolerance.slice_samples`); the end row
    included."""
    a, b = segment.ends
    if stands_for_circles(segment.bias):
        start, end = segment.start.tangent, segment.end.tangent
        circular, theta, radius, _ = circular_slices(a, b, start, end)
        if circular.all():
            return arc_intervals(theta, radius, tolerance) + 1
    return slice_samples(a, segment.tangents[0], b, segment.tangents[1], tolerance)


STALL_GROWTH = 2.0
"""Refinement stops when a free count has grown this much since the best deviation so far
without lowering it: a chord error would have fallen to a quarter."""


def stalled(best: dict[str, int], counts: dict[str, int], free: dict[str, bool]) -> bool:
    """Whether some free count's intervals are :data:`STALL_GROWTH` times those at ``best``
    (the counts of the lowest deviation so far); the rounds in between may rise and fall, as
    a staircase changes with the counts."""
    return any(
        free[key]
        and counts[key] - (key == "samples") >= STALL_GROWTH * (best[key] - (key == "samples"))
        for key in counts
    )


def describe(counts: dict[str, int]) -> str:
    """``"97 and 3 segments × 201 samples"``, as :func:`check_counts` names counts."""
    n0, n1 = counts["start_segments"], counts["end_segments"]
    sizes = f"{n0} segments" if n0 == n1 else f"{n0} and {n1} segments"
    return f"{sizes} × {counts['samples']} samples"


def raised(
    counts: dict[str, int], free: dict[str, bool], measured: Deviation, tolerance: float
) -> dict[str, int] | None:
    """Counts raised where the measured error is over its share (see the module docstring),
    or ``None`` when raising a free count cannot help: a count given explicitly already makes
    more than its share of the error.
    """
    target = tolerance / 2.0
    errors = {
        "start_segments": measured.start_ring,
        "end_segments": measured.end_ring,
        "samples": measured.along,
    }
    if any(not free[key] and error > tolerance for key, error in errors.items()):
        return None  # a given count alone is over the whole tolerance
    over = {key for key, error in errors.items() if free[key] and error > target}
    if not over:
        if any(not free[key] and error > target for key, error in errors.items()):
            return None
        # each direction within its share, their sum not: refine every free one
        over = {key for key in counts if free[key]}
        errors = dict.fromkeys(counts, measured.maximum)
        target = tolerance
    result = dict(counts)
    for key in over:
        factor = min(math.sqrt(errors[key] / target) * 1.05, 4.0)
        intervals = counts[key] - (1 if key == "samples" else 0)
        result[key] = max(math.ceil(intervals * factor), intervals + 1) + (
            1 if key == "samples" else 0
        )
    return result


def check_counts(spec: Spec, counts: dict[str, int], max_vertices: int) -> None:
    """Refuse counts whose mesh could exceed ``max_vertices``, or the memory available to
    build and check it (:mod:`tubejoin.checks.memory`, raising
    :class:`~tubejoin.errors.CheckTooLarge`), or whose pairing table would exceed
    :data:`tubejoin.limits.MAX_PAIRING_CELLS`, before anything is allocated.

    Raises
    ------
    SpecError
        Naming ``segments`` (or ``tolerance`` when it chose the counts) and the cap.
    """
    from ..limits import MAX_PAIRING_CELLS

    n0, n1, samples = counts["start_segments"], counts["end_segments"], counts["samples"]
    field = "tolerance" if spec.tolerance is not None else "segments"
    sizes = describe(counts).removesuffix(f" × {samples} samples")
    count = spec.vertex_bound(n0, n1, samples)
    if count > max_vertices:
        raise SpecError(
            field,
            f"{sizes} × {samples} samples make {count:,} vertices, more than the cap of "
            f"{max_vertices:,} (raise it with max_vertices=)",
            spec.source,
        )
    from ..checks.memory import build_peak_bytes, ensure_fits

    ensure_fits(
        build_peak_bytes(count),
        f"{sizes} × {samples} samples ({count:,} vertices)",
        "use fewer segments or samples",
        spec.source,
    )
    if not spec.identity_pairing(n0, n1) and n0 * n1 > MAX_PAIRING_CELLS:
        raise SpecError(
            field,
            f"pairing {n0} with {n1} ring vertices takes {n0 * n1:,} table cells, more than "
            f"{MAX_PAIRING_CELLS:,}; use fewer segments",
            spec.source,
        )
