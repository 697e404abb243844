r"""A *segment*: the lofted surface between two placed sections.

A segment joins start section :math:`A` (:math:`n_0` vertices) to end section :math:`B`
(:math:`n_1`) along a cyclic staircase of pairs :math:`(i_k, j_k)`, :math:`k = 0 \dots K - 1`
(:mod:`tubejoin.geometry.pairing`; :math:`\max(n_0, n_1) \le K \le n_0 + n_1`). Slice
:math:`k` is one biased hermite from :math:`A_{i_k}` to :math:`B_{j_k}` with the bias rule's
tangents (:mod:`tubejoin.geometry.bias`, :math:`d` the slice's own chord), sampled at
:math:`t_r = r / (S - 1)`. Its rows are

- row 0: the start ring :math:`A` itself (:math:`n_0` vertices),
- rows :math:`1 \dots S - 2`: one vertex per slice (:math:`K` each),
- row :math:`S - 1`: the end ring :math:`B` (:math:`n_1` vertices),

and its strips (:mod:`tubejoin.mesh.loft`) the staircases :math:`(i_k, k)` from row 0 to row 1,
the identity between interior rows and :math:`(k, j_k)` into the end ring — or :math:`(i_k,
j_k)` itself when :math:`S = 2`. So where consecutive slices share a ring vertex the first and
last strips get triangles, and the ring vertices are kept exactly. When :math:`n_0 = n_1` and
the staircase is the identity, this is the plain ``S × n`` grid.

Several segments make one tube when each one's end section is the next one's start
(:func:`tube_rows`): the shared ring is one row.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike

from ..geometry.bias import ResolvedBias
from ..geometry.staircase import IDENTITY, Staircase
from ..typed import FloatArray, IntArray
from .loft import TubeShape
from .sections import Section
from .slices import slice_grid


def is_identity(pairs: ArrayLike, start_count: int, end_count: int) -> bool:
    """Whether ``pairs`` is the identity staircase ``(k, k)`` of two equal rings."""
    pairs = np.asarray(pairs)
    return (
        start_count == end_count == len(pairs)
        and bool((pairs[:, 0] == np.arange(len(pairs))).all())
        and bool((pairs[:, 1] == pairs[:, 0]).all())
    )


def segment_staircases(
    pairs: ArrayLike, start_count: int, end_count: int, samples: int
) -> list[Staircase]:
    """The staircases of a segment's ``samples − 1`` strips.

    Parameters
    ----------
    pairs : (K, 2) int
    start_count, end_count : int
    samples : int

    Returns
    -------
    list of Staircase
        :data:`~tubejoin.geometry.staircase.IDENTITY` between interior rows, and for every
        strip of an identity segment.
    """
    pairs = np.asarray(pairs, dtype=np.int64)
    if is_identity(pairs, start_count, end_count):
        return [IDENTITY] * (samples - 1)
    if samples == 2:
        return [Staircase(pairs)]
    k = np.arange(len(pairs), dtype=np.int64)
    first = Staircase(np.stack([pairs[:, 0], k], axis=1))
    last = Staircase(np.stack([k, pairs[:, 1]], axis=1))
    return [first, *([IDENTITY] * (samples - 3)), last]


@dataclass(frozen=True, eq=False)
class Segment:
    """The surface between two placed sections (see the module docstring).

    Attributes
    ----------
    start, end : Section
    pairs : (K, 2) int
        The staircase, starting at ``(0, 0)``.
    bias : ResolvedBias
        The bias rule with its parameters resolved.
    samples : int
        :math:`S \\ge 2`, rows including both rings.
    """

    start: Section
    end: Section
    pairs: IntArray
    bias: ResolvedBias
    samples: int

    @property
    def slices(self) -> int:
        """:math:`K`, the number of slices."""
        return len(self.pairs)

    @cached_property
    def identity(self) -> bool:
        """Whether the staircase pairs vertex ``k`` with vertex ``k`` of two equal rings."""
        return is_identity(self.pairs, self.start.count, self.end.count)

    @cached_property
    def ends(self) -> tuple[FloatArray, FloatArray]:
        """:math:`A_{i_k}` and :math:`B_{j_k}`, ``(K, 3)`` each."""
        if self.identity:
            return self.start.vertices, self.end.vertices
        return self.start.vertices[self.pairs[:, 0]], self.end.vertices[self.pairs[:, 1]]

    @cached_property
    def tangents(self) -> tuple[FloatArray, FloatArray]:
        """Each slice's end tangents :math:`m_0, m_1`, ``(K, 3)`` each."""
        return self.bias.tangents(*self.ends, self.start.tangent, self.end.tangent)

    @cached_property
    def grid(self) -> FloatArray:
        """``(S, K, 3)``: every slice sampled (rows 0 and ``S − 1`` repeat shared ring
        vertices)."""
        return slice_grid(
            *self.ends,
            self.start.tangent,
            self.end.tangent,
            self.bias,
            self.samples,
        )

    def blend_areas(self, weights: ArrayLike) -> FloatArray:
        r"""Areas of the blended cross-sections :math:`a\,X + b\,Y` of the paired profiles.

        With :math:`X_k, Y_k` the 2D profile points of :math:`A_{i_k}` and :math:`B_{j_k}` in
        their own ring frames and :math:`X \times Y = x_X y_Y - y_X x_Y`, the polygon
        :math:`a X_k + b Y_k` has the area

        .. math:: \mathcal A(a, b) = a^2 \mathcal A_X + a b\,(C_{XY} + C_{YX})
                  + b^2 \mathcal A_Y, \qquad
                  C_{XY} = \tfrac12 \textstyle\sum_k X_k \times Y_{k+1},

        where :math:`\mathcal A_X, \mathcal A_Y` are the two ring polygons' areas (a vertex
        repeated by the staircase adds nothing). For two circles paired by the identity this
        is the area of the regular polygon of radius :math:`a r_0 + b r_1`.

        Parameters
        ----------
        weights : (s, 2) float
            :math:`(a, b)` per cross-section.

        Returns
        -------
        (s,) float
        """
        weights = np.asarray(weights, dtype=np.float64)
        a, b = weights[:, 0], weights[:, 1]
        start, end = self.start, self.end
        if start.circle and end.circle and self.identity:
            radius = a * start.radius + b * end.radius
            return 0.5 * start.count * np.sin(2.0 * np.pi / start.count) * radius**2
        x = self.start.points[self.pairs[:, 0]]
        y = self.end.points[self.pairs[:, 1]]

        def cross_sum(first: FloatArray, second: FloatArray) -> float:
            after = np.roll(second, -1, axis=0)
            return 0.5 * float(np.sum(first[:, 0] * after[:, 1] - first[:, 1] * after[:, 0]))

        mixed = cross_sum(x, y) + cross_sum(y, x)
        return a**2 * cross_sum(x, x) + a * b * mixed + b**2 * cross_sum(y, y)

    def ring_normals(self, samples: int) -> FloatArray:
        r"""Unit normals of the segment's rings at :math:`t = i / (S - 1)`: the direction of each
        ring's vector area :math:`\tfrac12 \sum_k P_k \times P_{k+1}` over the slices'
        points :math:`P_k(t)` (:func:`~.slices.slice_grid`), so the true plane of a ring that
        is carried sideways or tilted; a ring that degenerates (vector area below
        :math:`10^{-9}` of its largest) gives a zero row.

        Parameters
        ----------
        samples : int
            :math:`S \ge 2`.

        Returns
        -------
        (S, 3) float
        """
        grid = (
            self.grid  # the mesh's own rows, already sampled
            if samples == self.samples
            else slice_grid(
                *self.ends,
                self.start.tangent,
                self.end.tangent,
                self.bias,
                samples,
            )
        )
        grid = grid - grid.mean(axis=1, keepdims=True)
        area = 0.5 * np.cross(grid, np.roll(grid, -1, axis=1)).sum(axis=1)
        size = np.linalg.norm(area, axis=1)
        keep = size > 1e-9 * size.max()
        return np.where(keep[:, None], area / np.where(keep, size, 1.0)[:, None], 0.0)

    def rows(self) -> list[FloatArray]:
        """The segment's rows: the start ring, ``S − 2`` interior rows of ``K``, the end ring."""
        if self.identity:
            return list(self.grid)
        return [self.start.vertices, *self.grid[1:-1], self.end.vertices]

    def staircases(self) -> list[Staircase]:
        """The staircase of each of the ``S − 1`` strips (see :func:`segment_staircases`)."""
        if self.identity:
            return [IDENTITY] * (self.samples - 1)
        return segment_staircases(self.pairs, self.start.count, self.end.count, self.samples)


def tube_rows(
    segments: Sequence[Segment], *, start_extend: float = 0.0, end_extend: float = 0.0
) -> tuple[list[FloatArray], TubeShape]:
    """Rows and shape of the tube through consecutive segments, with optional sleeves.

    Segment ``s + 1`` starts at the section segment ``s`` ends at; that ring becomes one row.
    A sleeve of length :math:`e > 0` adds the first ring moved by :math:`-e\\,t_s` before the
    tube, or the last ring moved by :math:`+e\\,t_e` after it, joined by the identity.

    Returns
    -------
    rows : list of (n_r, 3) float
    shape : TubeShape
    """
    rows: list[FloatArray] = []
    staircases: list[Staircase] = []
    for number, segment in enumerate(segments):
        segment_rows = segment.rows()
        rows.extend(segment_rows if number == 0 else segment_rows[1:])
        staircases.extend(segment.staircases())
    if start_extend > 0:
        rows.insert(0, rows[0] - segments[0].start.tangent * start_extend)
        staircases.insert(0, IDENTITY)
    if end_extend > 0:
        rows.append(rows[-1] + segments[-1].end.tangent * end_extend)
        staircases.append(IDENTITY)
    return rows, TubeShape.of([len(row) for row in rows], staircases)
