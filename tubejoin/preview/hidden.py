"""Hidden lines of a preview: which construction points and lines lie behind the surface."""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np

from ..typed import BoolArray, FloatArray, IntArray
from .shading import project

HIDDEN_TEST_BUDGET = 200_000_000
"""Most point-in-triangle tests spent on finding hidden construction lines; beyond it (meshes
of millions of triangles) every line is drawn opaque."""


def hidden_points(points: FloatArray, triangles: FloatArray, chunk: int = 256) -> BoolArray:
    r"""Which screen-space ``points`` lie behind the surface.

    A point :math:`(x, y, z)` is hidden when it falls inside the screen projection of a
    triangle (barycentric coordinates :math:`\lambda_i \ge 0`) whose depth there,
    :math:`\sum_i \lambda_i z_i`, is nearer the viewer (larger :math:`z`) by more than a
    thousandth of the scene's size (so lines on the surface, like the end rings, stay
    visible).

    Parameters
    ----------
    points : (k, 3) float
        Screen coordinates (``world @ matrix.T``).
    triangles : (t, 3, 3) float
        The front-facing triangles' corners in screen coordinates.
    chunk : int
        Points tested at a time (memory: ``chunk × t`` floats per array).

    Returns
    -------
    (k,) bool
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    hidden = np.zeros(len(points), dtype=bool)
    if not len(triangles) or len(points) * len(triangles) > HIDDEN_TEST_BUDGET:
        return hidden
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    e1, e2 = (b - a)[:, :2], (c - a)[:, :2]
    det = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    usable = np.abs(det) > 1e-12
    a, e1, e2, det = a[usable], e1[usable], e2[usable], det[usable]
    dz1, dz2 = (b - triangles[:, 0])[usable, 2], (c - triangles[:, 0])[usable, 2]
    extent = float(np.ptp(triangles.reshape(-1, 3), axis=0).max())
    margin = 1e-3 * max(extent, 1e-12)
    for start in range(0, len(points), chunk):
        block = points[start : start + chunk]
        d = block[:, None, :2] - a[None, :, :2]  # (p, t, 2)
        u = (d[..., 0] * e2[:, 1] - d[..., 1] * e2[:, 0]) / det
        v = (e1[:, 0] * d[..., 1] - e1[:, 1] * d[..., 0]) / det
        inside = (u >= 0) & (v >= 0) & (u + v <= 1)
        surface = a[:, 2] + u * dz1 + v * dz2
        hidden[start : start + chunk] = (inside & (surface > block[:, None, 2] + margin)).any(1)
    return hidden


def visible_runs(
    polylines: Sequence[FloatArray], matrix: FloatArray, triangles: FloatArray
) -> tuple[list[FloatArray], BoolArray, IntArray]:
    """The polylines cut where they pass behind the surface or come out again: the runs'
    screen points ``(n_i, 2)``, whether each run is hidden (:func:`hidden_points` of its
    segments' midpoints) and the polyline it comes from."""
    pieces = [np.reshape(line, (-1, 3)) for line in polylines]
    starts = np.vstack([p[:-1] for p in pieces])
    ends = np.vstack([p[1:] for p in pieces])
    owner = np.repeat(np.arange(len(pieces)), [len(p) - 1 for p in pieces])
    hidden = hidden_points(((starts + ends) / 2.0) @ matrix.T, triangles)
    cut = np.flatnonzero((np.diff(owner) != 0) | (np.diff(hidden) != 0)) + 1
    bounds = np.concatenate([[0], cut, [len(owner)]])
    runs = [
        project(np.vstack([starts[low:high], ends[high - 1 : high]]), matrix)
        for low, high in itertools.pairwise(bounds)
    ]
    return runs, hidden[bounds[:-1]], owner[bounds[:-1]]
