r"""Deviation: the measured distance from a mesh to the smooth surface it approximates.

The mesh approximates a *smooth surface* :math:`S(\sigma, t)`: between two consecutive slices the
slice's two ends move along the exact start and end profiles, and at every :math:`\sigma` the
surface is the biased hermite between them under the joint's bias rule. Under ``arclength``
pairing the rings share their arc-length fractions (:func:`~.sections.matched_sections`), so the
slices are one to one, both ends are at one fraction for every :math:`\sigma`, and the surface
is that of the continuous correspondence, the same for every count
(:func:`tubejoin.geometry.tolerance.staircase_surface`); for ``arc`` slices lying on one circle the
slice is that circle, so a bend between equal circles is measured against the exact torus. Mesh
vertices lie on it by construction (an ``arc`` cubic's within its error,
:mod:`tubejoin.geometry.arcs`), except a ring's vertices at another ring's fractions, which are
on its own polygon's sides, within its chord error of the profile. A joint lofted from pieces
is measured piece by piece (:func:`tube_deviation`). The **deviation** (:func:`deviation`) is
the largest distance from it over every wall quad's edge midpoints (along the ring, along the
slice and across) and both triangles' centroids: from each point, Gauss–Newton steps
(:func:`~tubejoin.geometry.tolerance.surface_distance`) start at the surface point of the same
parameters (the corners' parameters combined as the point combines the corners) and move to the
nearest one. Stopping at the start would give an upper bound, but a staircase's fan triangles lie
along the surface away from their parameters' point: on ``samples/square-to-round.yaml`` with
``tolerance: 0.1`` the upper bound asked for 152,000 triangles, the distance for 18,656. The
upper bound still saves the work: only the points whose bound exceeds the largest distance
found so far are stepped (:func:`~tubejoin.geometry.tolerance.largest_distances`, the same
maxima), and a segment that is a torus section (:func:`segment_torus`) is measured in closed
form (:func:`~tubejoin.geometry.arcs.torus_distance`) — 0.054 → 0.018 s on
``samples/elbow.yaml``, 0.14 → 0.007 s on ``samples/arc-elbow.yaml``. Caps, rims and sleeves are
flat or straight: their deviation is the ring's, measured on the ring rows.

This is the one measurement of a mesh's distance from its surface: :mod:`.resolution` and
:mod:`.run_resolution` raise counts until it is within the tolerance, and a build reports it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ..geometry.arcs import circular_slices, stands_for_circles, torus_distance
from ..geometry.path import circular_bend
from ..geometry.tolerance import Placement, largest_distances, staircase_surface
from ..typed import FloatArray
from .layout import JointLayout
from .segment import Segment
from .tube import TubeLayout


def segment_surface(segment: Segment) -> Callable[[FloatArray], FloatArray]:
    r"""The smooth surface :math:`S(\sigma, t)` of a segment, slice :math:`k` at
    :math:`\sigma = k / K` (:func:`tubejoin.geometry.tolerance.staircase_surface`)."""
    start, end = segment.start, segment.end
    return staircase_surface(
        start.outline,
        end.outline,
        Placement(start.center, start.tangent, start.seam),
        Placement(end.center, end.tangent, end.seam),
        segment.pairs,
        start.fractions,
        end.fractions,
        segment.bias,
    )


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
    ("vertex", ((0, 0),)),
    ("ring", ((0, 0), (1, 0))),
    ("along", ((0, 0), (0, 1))),
    ("diagonal", ((0, 0), (1, 1))),
    ("centroid", ((0, 0), (1, 0), (1, 1))),
    ("centroid", ((0, 0), (1, 1), (0, 1))),
)
"""Measured points of each quad ``(k, r)``: corners as (slice step, row step), equal weights —
its first corner (the vertices: an ``arc`` slice's lie on its cubic, off the circle), edge
midpoints along the ring, along the slice and across, and both triangles' centroids."""


def segment_deviation(segment: Segment, *, iterations: int = 8) -> Deviation:
    """:class:`Deviation` of one segment's strips (see the module docstring): the distance of
    each measured point from the nearest surface point, after at most ``iterations``
    Gauss–Newton steps from its own parameters (0: the distance to the surface point of the same
    parameters, an upper bound)."""
    grid = segment.grid
    rows, slices = grid.shape[:2]
    wrapped = np.concatenate([grid, grid[:, :1]], axis=1)  # (S, K + 1, 3)
    t_rows = np.linspace(0.0, 1.0, rows)
    k, r = np.meshgrid(np.arange(slices), np.arange(rows), indexing="xy")
    meshes, guesses, names, first_rows = [], [], [], []
    for name, corners in _STENCILS:
        last_row = rows - (1 if any(dr for _, dr in corners) else 0)
        kk, rr = k[:last_row].ravel(), r[:last_row].ravel()
        meshes.append(sum(wrapped[rr + dr, kk + dk] for dk, dr in corners) / len(corners))
        tau = sum(kk + dk for dk, _ in corners) / len(corners)
        t = sum(t_rows[rr + dr] for _, dr in corners) / len(corners)
        guesses.append(np.stack([tau / slices, t], axis=1))
        names.append(np.full(len(kk), name))
        first_rows.append(rr)
    names_of, row_of = np.concatenate(names), np.concatenate(first_rows)
    ring = names_of == "ring"
    groups = np.stack(
        [
            np.ones(len(names_of), dtype=bool),
            ring & (row_of == 0),
            ring & (row_of == rows - 1),
            names_of == "along",
        ]
    )
    points = np.concatenate(meshes)
    torus = segment_torus(segment) if iterations > 0 else None
    if torus is not None:  # the nearest surface point in closed form
        distance = torus_distance(points, *torus)
        return Deviation(*(float(distance[group].max()) for group in groups))
    largest = largest_distances(
        points, np.concatenate(guesses), segment_surface(segment), groups, iterations=iterations
    )
    return Deviation(*map(float, largest))


def segment_torus(
    segment: Segment,
) -> tuple[FloatArray, FloatArray, FloatArray, float, float, float] | None:
    """The torus section a segment's surface is, when it is one: slices standing for circles
    (:func:`~tubejoin.geometry.arcs.stands_for_circles`) between two equal circles on a
    planar circular bend, every slice on its circle (the torus's parallels).

    Parameters
    ----------
    segment : Segment

    Returns
    -------
    tuple or None
        The arguments of :func:`~tubejoin.geometry.arcs.torus_distance` after the points, else
        ``None``.
    """
    start, end = segment.start, segment.end
    if not stands_for_circles(segment.bias) or start.radius is None or end.radius is None:
        return None
    if abs(start.radius - end.radius) > 1e-12 * start.radius:
        return None
    bend = circular_bend(start.center, start.tangent, end.center, end.tangent)
    if bend is None:
        return None
    a, b = segment.ends
    if not circular_slices(a, b, start.tangent, end.tangent)[0].all():
        return None
    theta, bend_radius, toward = bend
    return start.center, start.tangent, toward, bend_radius, theta, float(start.radius)


def surface_deviation(segments: Sequence[Segment], *, iterations: int = 8) -> Deviation:
    """:class:`Deviation` of one surface lofted from consecutive ``segments`` (a split bend's
    pieces, a run's segments; :func:`joined`)."""
    return joined([segment_deviation(segment, iterations=iterations) for segment in segments])


def joined(parts: Sequence[Deviation]) -> Deviation:
    """The :class:`Deviation` of consecutive segments' own: the first one's start ring, the
    last one's end ring, the largest of the rest."""
    return Deviation(
        maximum=max(p.maximum for p in parts),
        start_ring=parts[0].start_ring,
        end_ring=parts[-1].end_ring,
        along=max(p.along for p in parts),
    )


def widest(parts: Sequence[Deviation]) -> Deviation:
    """Each field's largest over ``parts`` (a tube's outer and inner surfaces)."""
    return Deviation(*(max(getattr(p, f) for p in parts) for f in Deviation.__dataclass_fields__))


def tube_deviation(tube: TubeLayout, *, iterations: int = 8) -> Deviation:
    """The largest :class:`Deviation` over a tube's outer and inner surfaces, each measured
    on the segments it is lofted from (:func:`surface_deviation`)."""
    surfaces = [tube.outer] + ([tube.inner] if tube.inner is not None else [])
    return widest([surface_deviation(surface, iterations=iterations) for surface in surfaces])


def deviation(layout: JointLayout, *, iterations: int = 8) -> Deviation:
    """The largest :class:`Deviation` over a joint's outer and inner surfaces, on the segments
    the mesh is lofted from (a split ``arc`` joint's pieces; :func:`tube_deviation`)."""
    return tube_deviation(layout.tube, iterations=iterations)
