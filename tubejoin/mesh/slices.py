r"""Stage 3: one cubic hermite spline per slice, sampled into a grid of rows.

Slice :math:`k` runs from its start point :math:`A_k` to its end point :math:`B_k` (ring vertices
paired by the segment's staircase, :mod:`.segment`) with the end tangents of the joint's bias
rule (:mod:`tubejoin.geometry.bias`) and is sampled at :math:`t_i = i / (S - 1)`,
:math:`i = 0 \dots S - 1`.
"""

from __future__ import annotations

import numpy as np

from ..geometry.bias import ResolvedBias
from ..geometry.hermite import hermite_points
from ..typed import FloatArray


def slice_grid(
    start_ring: FloatArray,
    end_ring: FloatArray,
    start_tangent: FloatArray,
    end_tangent: FloatArray,
    bias: ResolvedBias,
    samples: int,
) -> FloatArray:
    """Sample every slice spline.

    Parameters
    ----------
    start_ring, end_ring : (N, 3) float
        :math:`A_k` and :math:`B_k`.
    start_tangent, end_tangent : (3,) float
        :math:`t_s` and :math:`t_e`, unit travel directions.
    bias : ResolvedBias
    samples : int
        :math:`S \\ge 2`, rings along the joint including both end rings.

    Returns
    -------
    (S, N, 3) float
        Row 0 is exactly ``start_ring`` and row ``S - 1`` exactly ``end_ring``.
    """
    m0, m1 = bias.tangents(start_ring, end_ring, start_tangent, end_tangent)
    grid = hermite_points(start_ring, m0, end_ring, m1, np.linspace(0.0, 1.0, samples))
    grid[0], grid[-1] = start_ring, end_ring  # exact, so the stubs and caps meet them exactly
    return grid
