r"""Stage 3: one cubic hermite spline per slice, sampled into a grid of rings.

Slice :math:`k` runs from start-ring vertex :math:`A_k` to end-ring vertex :math:`B_k` with the end
tangents of the joint's bias rule (:mod:`tubejoin.geometry.bias`) and is sampled at
:math:`t_i = i / (S - 1)`, :math:`i = 0 \dots S - 1`. Optional straight stubs continue each tube
behind its ring: a row :math:`A_k - t_s\,e_s` before the joint and :math:`B_k + t_e\,e_e` after it.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..geometry.bias import slice_tangents
from ..geometry.hermite import hermite_points
from ..typed import FloatArray


def slice_grid(
    start_ring: FloatArray,
    end_ring: FloatArray,
    start_tangent: FloatArray,
    end_tangent: FloatArray,
    bias_kind: str,
    bias_params: Mapping[str, float | None],
    samples: int,
) -> FloatArray:
    """Sample every slice spline.

    Parameters
    ----------
    start_ring, end_ring : (N, 3) float
        :math:`A_k` and :math:`B_k`.
    start_tangent, end_tangent : (3,) float
        :math:`t_s` and :math:`t_e`, unit travel directions.
    bias_kind : str
    bias_params : mapping
        Resolved rule parameters.
    samples : int
        :math:`S \\ge 2`, rings along the joint including both end rings.

    Returns
    -------
    (S, N, 3) float
        Row 0 is exactly ``start_ring`` and row ``S - 1`` exactly ``end_ring``.
    """
    m0, m1 = slice_tangents(
        bias_kind, start_ring, end_ring, start_tangent, end_tangent, bias_params
    )
    grid = hermite_points(start_ring, m0, end_ring, m1, np.linspace(0.0, 1.0, samples))
    grid[0], grid[-1] = start_ring, end_ring  # exact, so the stubs and caps meet them exactly
    return grid


def add_stubs(
    grid: FloatArray,
    start_tangent: FloatArray,
    end_tangent: FloatArray,
    start_extend: float,
    end_extend: float,
) -> FloatArray:
    """Prepend and append straight stub rows where the extend lengths are positive.

    Parameters
    ----------
    grid : (S, N, 3) float
    start_tangent, end_tangent : (3,) float
    start_extend, end_extend : float
        Stub lengths :math:`e_s, e_e \\ge 0`; zero adds no row.

    Returns
    -------
    (S + [e_s > 0] + [e_e > 0], N, 3) float
    """
    rows = [grid]
    if start_extend > 0:
        rows.insert(0, grid[:1] - start_tangent * start_extend)
    if end_extend > 0:
        rows.append(grid[-1:] + end_tangent * end_extend)
    return np.concatenate(rows) if len(rows) > 1 else grid
