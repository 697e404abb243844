r"""Stage 4: loft sampled slices into a closed triangle mesh.

The grid's rows are rings counter-clockwise about the travel direction and rows advance along it,
so the quad :math:`(i, k), (i, k{+}1), (i{+}1, k{+}1), (i{+}1, k)` has its normal pointing away
from the tube axis. Each quad becomes the two triangles :math:`(a, b, c)` and :math:`(a, c, d)`.
Face index arrays depend only on the grid's shape; they are built once per shape (cached,
read-only) and reused.

Solid joints get flat caps: a fan around a centre vertex at each end, facing :math:`-t_s` and
:math:`+t_e`. Hollow joints join the outer and the inner surface (wound inward) with annular rims.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..typed import FloatArray, IntArray


def _read_only(array: IntArray) -> IntArray:
    array.flags.writeable = False
    return array


def tube_faces(rows: int, segments: int) -> IntArray:
    """Triangles of a ``rows × segments`` grid closed around each row.

    Parameters
    ----------
    rows, segments : int
        Vertex ``(i, k)`` has index ``i * segments + k``.

    Returns
    -------
    (2 (rows - 1) segments, 3) int
        Wound outward for rings counter-clockwise about a travel direction along which the rows
        advance.
    """
    k = np.arange(segments)
    base = (np.arange(rows - 1) * segments)[:, None]
    a = base + k
    b = base + (k + 1) % segments
    c = b + segments
    d = a + segments
    quads = np.stack([a, b, c, a, c, d], axis=-1).reshape(-1, 3)
    return quads.astype(np.int64)


def fan_faces(ring_start: int, centre: int, segments: int, *, facing_travel: bool) -> IntArray:
    """A fan closing one ring around a centre vertex.

    Parameters
    ----------
    ring_start : int
        Index of the ring's vertex 0; the ring's vertices are consecutive.
    centre : int
        Index of the centre vertex.
    segments : int
    facing_travel : bool
        Whether the fan faces along the travel direction (end cap) or against it (start cap).

    Returns
    -------
    (segments, 3) int
    """
    k = np.arange(segments)
    here, after = ring_start + k, ring_start + (k + 1) % segments
    centres = np.full(segments, centre)
    order = (centres, here, after) if facing_travel else (centres, after, here)
    return np.stack(order, axis=-1).astype(np.int64)


def rim_faces(
    outer_start: int, inner_start: int, segments: int, *, facing_travel: bool
) -> IntArray:
    """An annulus between an outer ring and the inner ring of the same frame.

    Returns
    -------
    (2 segments, 3) int
    """
    k = np.arange(segments)
    o, o_next = outer_start + k, outer_start + (k + 1) % segments
    i, i_next = inner_start + k, inner_start + (k + 1) % segments
    if facing_travel:
        faces = np.stack([o, o_next, i_next, o, i_next, i], axis=-1)
    else:
        faces = np.stack([o, i_next, o_next, o, i, i_next], axis=-1)
    return faces.reshape(-1, 3).astype(np.int64)


def _stack(parts: list[IntArray]) -> tuple[IntArray, IntArray]:
    """Concatenate face blocks; block ``j``'s faces get smoothing group ``j``."""
    faces = np.concatenate(parts)
    groups = np.repeat(np.arange(len(parts)), [len(part) for part in parts])
    return _read_only(faces), _read_only(groups.astype(np.int64))


@lru_cache(maxsize=32)
def solid_faces(rows: int, segments: int) -> tuple[IntArray, IntArray]:
    """Faces of a capped solid over a ``rows × segments`` grid plus two centre vertices.

    Vertex layout: the grid row-major, then the start centre (``rows·segments``) and the end
    centre (``rows·segments + 1``).

    Returns
    -------
    faces : (2 (rows - 1) segments + 2 segments, 3) int, read-only
    groups : (len(faces),) int, read-only
        Smoothing groups: 0 wall, 1 start cap, 2 end cap.
    """
    grid = rows * segments
    return _stack(
        [
            tube_faces(rows, segments),
            fan_faces(0, grid, segments, facing_travel=False),
            fan_faces(grid - segments, grid + 1, segments, facing_travel=True),
        ]
    )


@lru_cache(maxsize=32)
def hollow_faces(rows: int, segments: int) -> tuple[IntArray, IntArray]:
    """Faces of a hollow joint over an outer then an inner ``rows × segments`` grid.

    Returns
    -------
    faces : (4 (rows - 1) segments + 4 segments, 3) int, read-only
    groups : (len(faces),) int, read-only
        Smoothing groups: 0 outer wall, 1 inner wall, 2 start rim, 3 end rim.
    """
    grid = rows * segments
    last = grid - segments
    return _stack(
        [
            tube_faces(rows, segments),
            tube_faces(rows, segments)[:, ::-1] + grid,
            rim_faces(0, grid, segments, facing_travel=False),
            rim_faces(last, grid + last, segments, facing_travel=True),
        ]
    )


def loft_solid(grid: FloatArray) -> tuple[FloatArray, IntArray, IntArray]:
    """A closed, outward-wound solid from a grid of rings, with flat end caps.

    Parameters
    ----------
    grid : (R, N, 3) float

    Returns
    -------
    vertices : (R N + 2, 3) float
    faces : (2 (R - 1) N + 2 N, 3) int
    groups : (len(faces),) int
        Smoothing groups (see :func:`solid_faces`).
    """
    rows, segments, _ = grid.shape
    centres = grid[[0, -1]].mean(axis=1)
    vertices = np.concatenate([grid.reshape(-1, 3), centres])
    return (vertices, *solid_faces(rows, segments))


def loft_hollow(outer: FloatArray, inner: FloatArray) -> tuple[FloatArray, IntArray, IntArray]:
    """A closed hollow joint from outer and inner grids of the same shape and frames.

    Parameters
    ----------
    outer, inner : (R, N, 3) float

    Returns
    -------
    vertices : (2 R N, 3) float
    faces : (4 (R - 1) N + 4 N, 3) int
    groups : (len(faces),) int
        Smoothing groups (see :func:`hollow_faces`).
    """
    rows, segments, _ = outer.shape
    vertices = np.concatenate([outer.reshape(-1, 3), inner.reshape(-1, 3)])
    return (vertices, *hollow_faces(rows, segments))
