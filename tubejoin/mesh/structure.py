"""The quad grids a loft is made of, declared to the structured self-intersection certificate.

The loft (:mod:`.loft`) lays a tube's rows out as strips; where consecutive rows have one size
and are joined by identity strips they form a quad grid, periodic round the ring, which
:mod:`tubejoin.checks.structured` proves free of self-intersection without testing pairs. A
solid tube adds its caps (a fan's centre corners coincide), a hollow one its inner grid and rims
(periodic in rows too), a closed loop its closing strip.
"""

from __future__ import annotations

from functools import lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np

from ..geometry.staircase import IDENTITY, Staircase
from ..typed import IntArray
from .loft import TubeShape, read_only, strip_faces, tube_faces

if TYPE_CHECKING:
    from ..checks.structured import MeshStructure


def _strip_offsets(shape: TubeShape) -> IntArray:
    """Index of each strip's first face in :func:`tube_faces`, then the face count."""
    strips = tube_faces(shape)[1]
    counts = np.bincount(strips, minlength=len(shape.sizes) - 1)
    return np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)


def _grid_runs(shape: TubeShape) -> list[tuple[int, int]]:
    """Maximal row ranges ``[r0, r1]`` joined by identity strips between rows of one size."""
    runs, first = [], 0
    for strip in range(len(shape.sizes) - 1):
        plain = (
            shape.staircases[strip].is_identity and shape.sizes[strip] == shape.sizes[strip + 1]
        )
        if not plain:
            if strip > first:
                runs.append((first, strip))
            first = strip + 1
    if len(shape.sizes) - 1 > first:
        runs.append((first, len(shape.sizes) - 1))
    return runs


def _run_grid(
    shape: TubeShape, run: tuple[int, int], face_offset: int, *, reverse: bool = False
) -> tuple[IntArray, IntArray]:
    """Vertex rows ``(rows, N)`` and quad faces ``(rows - 1, N, 2)`` of one identity run
    (``reverse``: rows in the opposite order, for a tube wound inward)."""
    first, last = run
    size = shape.sizes[first]
    rows = np.arange(first, last + 1)
    vertices = shape.starts[rows][:, None] + np.arange(size)
    quad = face_offset + _strip_offsets(shape)[rows[:-1]][:, None, None]
    faces = quad + 2 * np.arange(size)[None, :, None] + np.arange(2)
    if reverse:
        return vertices[::-1], faces[::-1]
    return vertices, faces


@lru_cache(maxsize=32)
def solid_structure(shape: TubeShape, start_fan: bool, end_fan: bool) -> MeshStructure:
    """The quad grids of :func:`solid_faces`, for the self-intersection certificate
    (:mod:`tubejoin.checks.structured`).

    Each run of identity strips between rows of one size is a grid, periodic around the rows;
    a fan cap at a run's end is one more grid row, collapsed to the centre vertex (quad row 0
    or the last: ``bands`` start patch rows there). Strips with staircases and triangulated
    caps are not declared (the check tests them in general).
    """
    from ..checks.structured import Grid, MeshStructure

    count, walls = shape.vertex_count, len(tube_faces(shape)[0])
    start_cap = walls
    end_cap = walls + (shape.sizes[0] if start_fan else shape.sizes[0] - 2)
    end_center = count + int(start_fan)
    last_row = len(shape.sizes) - 1
    grids = []
    for run in _grid_runs(shape):
        vertices, faces = _run_grid(shape, run, 0)
        size = vertices.shape[1]
        k = np.arange(size)
        bands: list[int] = []
        if start_fan and run[0] == 0:
            cap = np.full((1, size, 2), -1, dtype=np.int64)
            cap[0, :, 0] = start_cap + k
            vertices = np.concatenate([np.full((1, size), count), vertices])
            faces = np.concatenate([cap, faces])
            bands.append(1)
        if end_fan and run[1] == last_row:
            cap = np.full((1, size, 2), -1, dtype=np.int64)
            cap[0, :, 0] = end_cap + k
            vertices = np.concatenate([vertices, np.full((1, size), end_center)])
            faces = np.concatenate([faces, cap])
            bands.append(len(faces) - 1)
        grids.append(Grid(read_only(vertices), read_only(faces), bands=tuple(bands)))
    return MeshStructure(tuple(grids))


@lru_cache(maxsize=32)
def loop_structure(shape: TubeShape) -> MeshStructure:
    """The quad grids of a closed loop's tube (:func:`~.chain_layout.loop_faces`): the identity
    runs of ``shape`` short of its last row, which the loop re-indexes onto the first.

    The closing strip (last row → first) is not declared, so the check tests it in general; the
    face numbering is :func:`tube_faces`', which the loop keeps.
    """
    from ..checks.structured import Grid, MeshStructure

    last_row = len(shape.sizes) - 1
    grids = []
    for first, last in _grid_runs(shape):
        last = min(last, last_row - 1)
        if last > first:
            vertices, faces = _run_grid(shape, (first, last), 0)
            grids.append(Grid(read_only(vertices), read_only(faces)))
    return MeshStructure(tuple(grids))


@lru_cache(maxsize=32)
def hollow_structure(
    outer: TubeShape,
    inner: TubeShape,
    start_rim: Staircase = IDENTITY,
    end_rim: Staircase = IDENTITY,
) -> MeshStructure:
    """The quad grids of :func:`hollow_faces` (see :func:`solid_structure`).

    When both tubes are single identity runs of one size and the rims are identity staircases,
    the whole wall is one grid periodic in rows too: ``[inner last … inner 0, outer 0 … outer
    last]``, the start rim between inner 0 and outer 0 and the end rim wrapping from outer last
    to inner last. Otherwise each identity run (the inner one in reverse row order, so that its
    faces wind like the outer ones) and each identity rim is a grid of its own.
    """
    from ..checks.structured import Grid, MeshStructure

    offset = outer.vertex_count
    outer_walls, inner_walls = len(tube_faces(outer)[0]), len(tube_faces(inner)[0])
    rims = outer_walls + inner_walls
    start_size, end_size = outer.sizes[0], outer.sizes[-1]
    start_pairs = start_rim.pairs(start_size)
    start_rim_faces = len(strip_faces(0, 0, start_pairs)[0])
    outer_runs, inner_runs = _grid_runs(outer), _grid_runs(inner)
    last_outer, last_inner = len(outer.sizes) - 1, len(inner.sizes) - 1
    single = (
        outer_runs == [(0, last_outer)]
        and inner_runs == [(0, last_inner)]
        and start_rim.is_identity
        and end_rim.is_identity
        and start_size == end_size == inner.sizes[0]
    )
    k = np.arange(start_size)
    rim = 2 * k[:, None] + np.arange(2)
    inner_vertices, inner_faces = (
        _run_grid(inner, inner_runs[0], outer_walls, reverse=True)
        if (inner_runs)
        else (None, None)
    )
    if single:
        outer_vertices, outer_faces = _run_grid(outer, outer_runs[0], 0)
        vertices = np.concatenate([offset + inner_vertices, outer_vertices])
        faces = np.concatenate(
            [inner_faces, (rims + rim)[None], outer_faces, (rims + start_rim_faces + rim)[None]]
        )
        rows = len(inner_vertices)
        bands = (rows - 1, rows, len(faces) - 1)
        grid = Grid(read_only(vertices), read_only(faces), True, True, bands)
        return MeshStructure((grid,))
    grids = []
    for run in outer_runs:
        vertices, faces = _run_grid(outer, run, 0)
        grids.append(Grid(read_only(vertices), read_only(faces)))
    for run in inner_runs:
        vertices, faces = _run_grid(inner, run, outer_walls, reverse=True)
        grids.append(Grid(read_only(offset + vertices), read_only(faces)))
    ends = (
        (start_rim, 0, int(inner.starts[0]), rims, start_size, True),
        (
            end_rim,
            int(outer.starts[-2]),
            int(inner.starts[-2]),
            rims + start_rim_faces,
            end_size,
            False,
        ),
    )
    for staircase, outer_row, inner_row, first, size, inward_first in ends:
        if not staircase.is_identity or inner.sizes[0 if inward_first else -1] != size:
            continue
        ring = np.arange(size)
        pair = [offset + inner_row + ring, outer_row + ring]
        vertices = np.stack(pair if inward_first else pair[::-1])
        faces = first + 2 * ring[None, :, None] + np.arange(2)
        grids.append(Grid(read_only(vertices), read_only(faces)))
    return MeshStructure(tuple(grids))


def open_structure(shape: TubeShape, inward: bool) -> Any:
    """The quad grids of a tube open at both ends (a bridged tube's wall,
    :func:`shape_grids` in its own numbering; ``inward``: wound toward its axis)."""
    from ..checks.structured import MeshStructure

    count = int(sum(shape.sizes))
    return MeshStructure(tuple(shape_grids(shape, np.arange(count), 0, reverse=inward)))


def shape_grids(
    shape: TubeShape, vertex_index: IntArray, face_offset: int, *, reverse: bool = False
) -> list[Any]:
    """The identity runs of a tube laid out as ``shape`` (faces in :func:`tube_faces`' order
    from ``face_offset``) whose vertices are ``vertex_index[i]`` for the loft's vertex ``i``: one
    :class:`~tubejoin.checks.structured.Grid` each, periodic round the rows (``reverse``: a tube
    wound inward, its faces each reversed).

    Parameters
    ----------
    shape : TubeShape
    vertex_index : (n,) int
        The mesh's vertex for each of the loft's.
    face_offset : int
    reverse : bool
    """
    from ..checks.structured import Grid

    grids = []
    for run in _grid_runs(shape):
        vertices, faces = _run_grid(shape, run, face_offset, reverse=reverse)
        grids.append(Grid(read_only(vertex_index[vertices]), read_only(faces)))
    return grids
