"""The layout contract of the structured certificate: the quad grids a mesh builder declares.

A mesh builder that knows its layout declares it as a :class:`MeshStructure`: quad grids of vertex
indices (:class:`Grid`) and, per quad, the ids of the faces that tile it.
:func:`~.structured.certify` proves most face pairs of the grids apart without testing them. A
layout that declares nothing, or declares it wrongly, is only slower — never wrong.

**What a layout must declare to get the fast path.** One :class:`Grid` per quad grid:

* ``vertices`` ``(R, C)``: vertex ids, row ``i`` a ring or strip, columns periodic around it
  (``periodic_columns``) and rows optionally periodic (``periodic_rows``, e.g. a hollow wall's
  inner rows, rim, outer rows, rim). A row may be *collapsed* — one vertex repeated, a cap's centre
  — but two adjacent rows may not, and every other vertex id appears once in the grid.
* ``faces`` ``(Q, C', 2)``: the face ids of quad ``(i, j)`` with corners ``V[i, j], V[i, j+1],
  V[i+1, j+1], V[i+1, j]`` (``Q = R`` rows when periodic, else ``R - 1``; ``C' = C`` columns when
  periodic, else ``C - 1``), ``-1`` for none. A full quad holds two faces split along a diagonal,
  a quad with a collapsed side one face; every face wound like the corners as listed
  (anticlockwise in (column, row) order, seen from the side its normal points to).
* ``bands``: quad rows where a new patch row must start (caps, rims, sleeves, segment joins): rows
  whose normals turn sharply from the row before.

Everything is checked once per grid object (:func:`verify`); a grid that does not match the faces
warns (``RuntimeWarning``) and is treated as undeclared. Faces in no valid grid go to the general
broad phase with every partner. Staircase strips between rings of different vertex counts and
triangulated caps of non-circular profiles are not quad grids: they are simply not declared.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from ..typed import FloatArray, IntArray

__all__ = ["Grid", "MeshStructure", "verify"]


@dataclass(frozen=True, eq=False)
class Grid:
    """A quad grid of a mesh (see the module docstring for the exact contract).

    Attributes
    ----------
    vertices : (R, C) int
        Vertex ids.
    faces : (Q, C', 2) int
        Face ids of each quad, ``-1`` for none.
    periodic_rows, periodic_columns : bool
    bands : tuple of int
        Quad rows where a patch row must start.
    """

    vertices: IntArray
    faces: IntArray
    periodic_rows: bool = False
    periodic_columns: bool = True
    bands: tuple[int, ...] = ()


@dataclass(frozen=True, eq=False)
class MeshStructure:
    """The grids a mesh is made of; faces in none of them are tested in general.

    Attributes
    ----------
    grids : tuple of Grid
    parts : tuple of ((n, 3) float, (m, 3) int)
        Meshes (stored vertices, faces) whose faces this mesh may keep unchanged, as a union
        keeps its parts': two faces of one of them are not tested against each other if the
        checker itself found it free of self-intersection (:mod:`.proven`).
    """

    grids: tuple[Grid, ...] = ()
    parts: tuple[tuple[FloatArray, IntArray], ...] = ()


_VERIFIED: dict[int, tuple[Grid, int, bool]] = {}


def verify(grid: Grid, faces: IntArray) -> bool:
    """Whether ``grid`` matches ``faces`` as the module docstring requires (cached per grid).

    Warns (``RuntimeWarning``) when it does not: the grid's faces are then tested in general.
    """
    known = _VERIFIED.get(id(grid))
    if known is not None and known[0] is grid and known[1] == len(faces):
        return known[2]
    problem = _problem(grid, faces)
    if problem:
        warnings.warn(
            f"a declared mesh grid does not match its faces ({problem}); testing them in general",
            RuntimeWarning,
            stacklevel=3,
        )
    if len(_VERIFIED) > 64:
        _VERIFIED.clear()
    _VERIFIED[id(grid)] = (grid, len(faces), not problem)
    return not problem


def _problem(grid: Grid, faces: IntArray) -> str:
    v, f = np.asarray(grid.vertices), np.asarray(grid.faces)
    if v.ndim != 2 or f.ndim != 3 or f.shape[2] != 2:
        return "shapes"
    rows, columns = v.shape
    quad_rows = rows if grid.periodic_rows else rows - 1
    quad_columns = columns if grid.periodic_columns else columns - 1
    if f.shape[:2] != (quad_rows, quad_columns) or quad_rows < 1 or quad_columns < 1:
        return f"faces {f.shape[:2]} for vertices {v.shape}"
    if v.min() < 0 or f.max() >= len(faces) or f.min() < -1:
        return "ids out of range"
    collapsed = (v == v[:, :1]).all(axis=1)
    after = np.roll(collapsed, -1) if grid.periodic_rows else np.r_[collapsed[1:], False]
    if (collapsed & after).any():
        return "two adjacent collapsed rows"
    ids = np.concatenate([v[~collapsed].ravel(), v[collapsed, 0]])
    if len(np.bincount(ids)) and np.bincount(ids).max() > 1:
        return "a vertex appears twice"
    used = f[f >= 0]
    if len(used) and np.bincount(used).max() > 1:
        return "a face is declared twice"
    # corners c_0..c_3 of each quad; a face must be a corner triangle (c_k, c_k+1, c_k+2)
    below = v[:quad_rows]
    above = np.roll(v, -1, axis=0)[:quad_rows]
    corners = [
        below[:, :quad_columns],
        np.roll(below, -1, axis=1)[:, :quad_columns],
        np.roll(above, -1, axis=1)[:, :quad_columns],
        above[:, :quad_columns],
    ]
    corners = [x.reshape(-1) for x in corners]
    quads = f.reshape(-1, 2)
    distinct = sum((corners[k] != corners[(k + 1) % 4]).astype(np.int64) for k in range(4))
    count = (quads >= 0).sum(axis=1)
    if ((distinct == 4) & (count != 2)).any() or ((distinct == 3) & (count != 1)).any():
        return "a quad not tiled by its faces"
    if (distinct < 3).any():
        return "a degenerate quad"
    wrong = "a face not wound like its quad's corners, or not one of its corner triangles"
    full = distinct == 4
    corner_of = []
    for side in range(2):
        face = faces[np.maximum(quads[:, side], 0)]
        position, found = [], []
        for i in range(3):
            x = face[:, i]
            hits = [x == corner for corner in corners]
            found.append(hits[0] | hits[1] | hits[2] | hits[3])
            position.append(hits[1] * 1 + hits[2] * 2 + hits[3] * 3)
        # a rotation of (k, k+1, k+2): steps around the quad of 1, 1 and 2 in some rotation
        steps = [(position[(i + 1) % 3] - position[i]) % 4 for i in range(3)]
        good = found[0] & found[1] & found[2]
        good &= (steps[0] > 0) & (steps[1] > 0) & (steps[2] > 0)
        good &= (steps[0] + steps[1] + steps[2]) == 4
        if not good[full].all():
            return wrong
        corner_of.append(6 - position[0] - position[1] - position[2])  # the corner it misses
    # the two faces of a full quad split it along a diagonal: they miss opposite corners
    if not ((corner_of[0] - corner_of[1]) % 4 == 2)[full].all():
        return wrong
    # quads with a collapsed side: their one face, up to rotation, is the corner triangle
    # (or either one) with three distinct corners
    degenerate = np.flatnonzero(~full)
    if len(degenerate):
        cs = np.stack([corner[degenerate] for corner in corners], axis=1)
        face = _canonical(faces[quads[degenerate].max(axis=1)])
        ok = np.zeros(len(degenerate), dtype=bool)
        for k in range(4):
            t = cs[:, [k, (k + 1) % 4, (k + 2) % 4]]
            proper = (t[:, 0] != t[:, 1]) & (t[:, 1] != t[:, 2]) & (t[:, 0] != t[:, 2])
            ok |= proper & (_canonical(t) == face).all(axis=1)
        if not ok.all():
            return wrong
    return ""


def _canonical(triangles: IntArray) -> IntArray:
    """Triangles ``(k, 3)`` rotated (orientation kept) to start at their smallest id."""
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    at_a = (a <= b) & (a <= c)
    at_b = ~at_a & (b <= c)
    return np.stack(
        [
            np.where(at_a, a, np.where(at_b, b, c)),
            np.where(at_a, b, np.where(at_b, c, a)),
            np.where(at_a, c, np.where(at_b, a, b)),
        ],
        axis=1,
    )
