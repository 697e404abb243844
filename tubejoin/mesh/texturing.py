r"""A tube's texture layout: where each vertex lies round its ring and along the centre curve.

This is the mesh stage's half of texture coordinates (the exporters' half is
:mod:`tubejoin.exchange.texture`, which states what a layout must provide). It reads a tube's
segments (:meth:`tubejoin.mesh.tube.TubeLayout.texture`), row by row in the order
:func:`~.segment.tube_rows` lays the rows out, so any profile, vertex counts and staircases
work:

* ``around`` of a ring vertex is its section's arc-length fraction from the seam (``k / N`` on a
  circle); a slice :math:`k` paired :math:`(i_k, j_k)` has at :math:`t_r` the blend
  :math:`h_{00}(t_r)\,f^A_{i_k} + h_{01}(t_r)\,f^B_{j_k}` of its two ends' fractions (the hermite
  weights of its end points). The inner wall faces the other way, so it takes :math:`(-f) \bmod 1`;
* ``along`` of a segment's row :math:`r` is the arc length
  :math:`s(t_r) = \int_0^{t_r} \lVert c'(t) \rVert\,dt` of the segment's centre curve :math:`c`
  (the hermite between its sections' centres under its bias rule; :func:`center_arc_length`),
  after the start sleeve's length :math:`e_s`, so that the first row is at 0 and the last at
  :math:`e_s + s(1) + e_e`;
* each wall's tile length is its mean perimeter (:math:`2\pi \bar r` for circles); caps and rims
  use the outer wall's, projected onto their plane with the section's seam as the first axis.

A closed loop (:func:`loop_texture`) has no caps; its last ring is its first turned by the frame
shift :math:`j` (last-ring vertex :math:`k` is first-ring vertex :math:`k - j \bmod N`), so:

* its length :math:`L` (the last row's ``along``) is the layout's period and the tile length is
  :math:`L / n`, :math:`n = \max(1, \operatorname{round}(L / \bar p))` for the mean perimeter
  :math:`\bar p`: :math:`v` runs from 0 to the whole number :math:`n` by arc length, the texels
  as near square as a whole number of tiles allows;
* ``around`` turns by :math:`\tau s / L` along the loop (mod 1), :math:`\tau \in [-\tfrac12,
  \tfrac12)` the turn from each last-ring vertex's fraction to its first-ring vertex's
  (:math:`-j / N` on a circle): at the closing ring :math:`u` is the first ring's again, and a
  texture that tiles shows no seam across the loop's closing ring.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from ..exchange.texture import TextureLayout
from ..geometry.hermite import hermite_basis, hermite_derivatives
from ..typed import FloatArray
from .sections import Section
from .segment import Segment, is_identity

ARC_LENGTH_INTERVALS = 4096
"""Trapezoid intervals (at least) over a centre curve for :func:`center_arc_length`; the rule's
error is :math:`O(h^2)`: on the bundled elbow 2 and 500 rows give the same length to 1e-9."""


def center_arc_length(segment: Segment) -> FloatArray:
    r"""Arc length of a segment's centre curve at its rows' parameters :math:`t_r = r / (S - 1)`.

    :math:`s(t_r) = \int_0^{t_r} \lVert c'(t) \rVert\,dt` by the trapezoid rule on a uniform grid
    that contains every :math:`t_r` (at least :data:`ARC_LENGTH_INTERVALS` intervals).

    Returns
    -------
    (S,) float
        Starts at 0, non-decreasing.
    """
    start, end = segment.start, segment.end
    m0, m1 = segment.bias.tangents(
        start.center[None], end.center[None], start.tangent, end.tangent
    )
    gaps = segment.samples - 1
    per_row = -(-ARC_LENGTH_INTERVALS // gaps)
    t = np.linspace(0.0, 1.0, gaps * per_row + 1)
    speed = np.linalg.norm(hermite_derivatives(start.center, m0[0], end.center, m1[0], t), axis=1)
    steps = (speed[1:] + speed[:-1]) / (2.0 * gaps * per_row)
    return np.concatenate([[0.0], np.cumsum(steps)])[::per_row]


def perimeter(section: Section) -> float:
    """:math:`2\\pi r` for a circle, else the perimeter of the sampled profile polygon."""
    if section.radius is not None:
        return 2.0 * np.pi * section.radius
    edges = np.roll(section.points, -1, axis=0) - section.points
    return float(np.linalg.norm(edges, axis=1).sum())


def segment_rows(segment: Segment) -> tuple[list[FloatArray], FloatArray]:
    """``around`` of every row of a segment (as :meth:`Segment.rows` lays them out) and the
    rows' ``along``, from 0 at the start ring."""
    start, end = segment.start.fractions, segment.end.fractions
    t = np.linspace(0.0, 1.0, segment.samples)
    weights = hermite_basis(t)
    slices = (
        weights[:, :1] * start[segment.pairs[:, 0]] + weights[:, 2:3] * end[segment.pairs[:, 1]]
    )
    around = list(slices)
    if not is_identity(segment.pairs, segment.start.count, segment.end.count):
        around = [start, *around[1:-1], end]
    return around, center_arc_length(segment)


def tube_coordinates(
    segments: list[Segment],
    start_extend: float,
    end_extend: float,
    fitted: tuple[FloatArray | None, FloatArray | None] = (None, None),
) -> tuple[FloatArray, FloatArray]:
    """``around`` and ``along`` of every vertex of a tube's rows (:func:`~.segment.tube_rows`'s
    order: a shared ring is one row; sleeves repeat the end rings). ``fitted``: the fitted
    sleeves' ``(m, 2)`` polylines :math:`(s, r)` at each end (:mod:`.fitted`), whose rows lie at
    ``along`` :math:`L - s` before the start ring and :math:`s` past the end ring."""
    arounds: list[FloatArray] = []
    alongs: list[FloatArray] = []
    start_fit, end_fit = fitted
    offset = start_extend if start_fit is None else float(start_fit[0, 0])
    for number, segment in enumerate(segments):
        around, along = segment_rows(segment)
        for row in range(0 if number == 0 else 1, len(around)):  # a shared ring is one row
            arounds.append(around[row])
            alongs.append(np.full(len(around[row]), offset + along[row]))
        offset += along[-1]
    if start_extend > 0:
        arounds.insert(0, arounds[0])
        alongs.insert(0, np.zeros(len(arounds[0])))
    if end_extend > 0:
        arounds.append(arounds[-1])
        alongs.append(np.full(len(arounds[-1]), offset + end_extend))
    if start_fit is not None:
        depth, first = float(start_fit[0, 0]), arounds[0]
        arounds[:0] = [first] * (len(start_fit) - 1)
        alongs[:0] = [np.full(len(first), depth - s) for s in start_fit[:-1, 0]]
    if end_fit is not None:
        last = arounds[-1]
        arounds.extend([last] * (len(end_fit) - 1))
        alongs.extend(np.full(len(last), offset + s) for s in end_fit[-2::-1, 0])
    return np.concatenate(arounds), np.concatenate(alongs)


def end_planes(
    first: Section, last: Section, start_extend: float, end_extend: float
) -> tuple[FloatArray, FloatArray]:
    r"""The planes ``(origin, u axis, v axis)`` of the start and end caps (or rims): at the
    sleeves' ends, the seam first, :math:`\hat a \times \hat b` facing out of the solid."""
    start_v, end_v = np.cross(first.tangent, first.seam), np.cross(last.tangent, last.seam)
    return (
        np.stack([first.center - first.tangent * start_extend, first.seam, -start_v]),
        np.stack([last.center + last.tangent * end_extend, last.seam, end_v]),
    )


def mean_perimeter(segments: list[Segment]) -> float:
    """The mean perimeter of a tube's sections (each segment's two ends)."""
    return float(np.mean([perimeter(s.start) + perimeter(s.end) for s in segments]) / 2.0)


def surface_texture(
    outer: list[Segment],
    inner: list[Segment] | None = None,
    *,
    start_extend: float = 0.0,
    end_extend: float = 0.0,
    sleeves: Any = None,
) -> TextureLayout:
    """The :class:`~tubejoin.exchange.texture.TextureLayout` of a capped tube (solid) or of two
    tubes joined by rims (hollow), lofted by :func:`~.loft.loft_solid` or
    :func:`~.loft.loft_hollow` from :func:`~.segment.tube_rows` of these segments.

    Vertex order: the outer tube's rows, then the fan centres of circle caps (solid) or the
    inner tube's rows (hollow); groups: wall, start cap, end cap — or outer wall, inner wall,
    start rim, end rim. ``sleeves``: the fitted sleeves (:class:`~.fitted.Sleeves`), if any,
    whose caps or rims lie at their mouths.
    """
    extend = (start_extend, end_extend)
    fitted = (None, None) if sleeves is None else sleeves.profiles("outer")
    around, along = tube_coordinates(outer, *extend, fitted)
    first, last = outer[0].start, outer[-1].end
    outer_tile = mean_perimeter(outer)
    depths = [e if f is None else float(f[0, 0]) for e, f in zip(extend, fitted, strict=True)]
    start_plane, end_plane = end_planes(first, last, *depths)
    if inner is None:
        fans = int(first.circle) + int(last.circle)
        ends = [0.0] * int(first.circle) + [along[-1]] * int(last.circle)
        return TextureLayout(
            around=np.concatenate([around, np.zeros(fans)]),
            along=np.concatenate([along, ends]),
            tile=np.full(3, outer_tile),
            planes={1: start_plane, 2: end_plane},
        )
    inner_fitted = (None, None) if sleeves is None else sleeves.profiles("inner")
    inner_around, inner_along = tube_coordinates(inner, *extend, inner_fitted)
    return TextureLayout(
        around=np.concatenate([around, (-inner_around) % 1.0]),
        along=np.concatenate([along, inner_along]),
        tile=np.array([outer_tile, mean_perimeter(inner), outer_tile, outer_tile]),
        planes={2: start_plane, 3: end_plane},
    )


def loop_texture(segments: list[Segment], shift: int) -> TextureLayout:
    """The :class:`~tubejoin.exchange.texture.TextureLayout` of a closed loop's wall (see the
    module docstring): its rows short of the last (:meth:`~.tube.TubeLayout.mesh`), one group.

    Parameters
    ----------
    segments : list of Segment
        The loop's segments, the last one's end section the first one's start turned.
    shift : int
        The frame shift :math:`j` (:func:`~.chain_layout.loop_faces`).
    """
    around, along = tube_coordinates(segments, 0.0, 0.0)
    count = segments[0].start.count
    length = float(along[-1])
    last = around[-count:]
    coincident = (np.arange(count) - shift) % count  # first-ring vertex of each last-ring one
    turns = (around[coincident] - last + 0.5) % 1.0 - 0.5
    twist = float(np.angle(np.exp(2j * np.pi * turns).mean()) / (2.0 * np.pi))
    closing = np.empty(count)
    closing[coincident] = (last + twist) % 1.0
    rows = slice(0, len(around) - count)
    tiles = max(1, round(length / mean_perimeter(segments)))
    return TextureLayout(
        around=(around[rows] + twist * along[rows] / length) % 1.0,
        along=along[rows],
        tile=np.array([length / tiles]),
        period=length,
        closing=np.concatenate([closing, np.zeros(len(around) - 2 * count)]),
    )


def bore_texture(solid: TextureLayout, margin: float) -> TextureLayout:
    r"""The texture of a fitting's bore — a solid tube whose wall becomes the fitting's inner wall
    once subtracted — from its own solid layout: ``around`` mirrored, :math:`a \mapsto -a \bmod
    1`, so the coordinates are not mirrored seen from inside the fitting (as a hollow tube's
    inner wall, :func:`surface_texture`), and ``along`` shifted back by the ``margin`` its
    sleeves reach past the part's, so :math:`v` runs with the part's outer wall."""
    return replace(solid, around=(-solid.around) % 1.0, along=solid.along - margin)


def ring_fractions(points: FloatArray) -> tuple[FloatArray, float]:
    """``(n,)`` arc-length fraction of each vertex of a closed ring ``(n, 3)`` from vertex 0,
    and the ring's perimeter."""
    edges = np.linalg.norm(np.roll(points, -1, axis=0) - points, axis=1)
    perimeter = float(edges.sum())
    return np.concatenate([[0.0], np.cumsum(edges)[:-1]]) / perimeter, perimeter


def given_texture(segment: Segment, rows: list[FloatArray], inward: bool) -> TextureLayout:
    r"""The texture of a tube between two given rings (a bridged tube, open at both ends:
    :attr:`~.tube.TubeLayout.open_ends`), from its ``rows`` (start ring, interior rows of one
    vertex per slice, end ring).

    ``around`` of a ring vertex is its arc-length fraction round its ring from vertex 0 (the
    seam), and slice :math:`k` of an interior row :math:`r` of :math:`S` takes

    .. math:: a = a_{i_k} + \tfrac{r}{S - 1}\,\big((a_{j_k} - a_{i_k} + \tfrac12) \bmod 1 -
       \tfrac12\big) \pmod 1,

    its start and end vertices' fractions blended the short way round (a given ring's seam need
    not face the other's); ``along`` is the arc length of the rows' centroids from the start
    ring; one texture unit spans the mean of the two rings' perimeters, so texels are square.
    Wound ``inward`` (between bores), ``around`` is mirrored, :math:`a \mapsto -a \bmod 1`, so
    the texture is not mirrored seen from inside.
    """
    start_points, end_points = rows[0], rows[-1]
    (start_around, start_perimeter), (end_around, end_perimeter) = (
        ring_fractions(start_points),
        ring_fractions(end_points),
    )
    samples, slices = segment.samples, segment.slices
    first, last = start_around[segment.pairs[:, 0]], end_around[segment.pairs[:, 1]]
    turn = (last - first + 0.5) % 1.0 - 0.5
    steps = np.arange(1, samples - 1)[:, None] / (samples - 1)
    interior = ((first + steps * turn) % 1.0).reshape(-1)
    around = np.concatenate([start_around, interior, end_around])
    inner = np.concatenate(rows[1:-1]) if samples > 2 else np.zeros((0, 3))
    interior_points = inner.reshape(-1, slices, 3)
    centroids = np.concatenate(
        [start_points.mean(0)[None], interior_points.mean(1), end_points.mean(0)[None]]
    )
    row_along = np.concatenate(
        [[0.0], np.cumsum(np.linalg.norm(np.diff(centroids, axis=0), axis=1))]
    )
    along = np.concatenate(
        [
            np.full(len(start_points), row_along[0]),
            np.repeat(row_along[1:-1], slices),
            np.full(len(end_points), row_along[-1]),
        ]
    )
    if inward:
        around = (-around) % 1.0
    tile = (start_perimeter + end_perimeter) / 2.0  # the rings' mean perimeter
    return TextureLayout(around=around, along=along, tile=np.array([tile]))
