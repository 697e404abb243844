"""The plane pre-filter of the exact test changes no answer on crumpled meshes (issue 24).

:meth:`~tubejoin.checks.intersect.TriangleTests.intersecting` clears most pairs by proven float
signs (:func:`~tubejoin.checks.neighbours.beside_plane`) before the exact neighbour tests. Here
every pair of faces sharing a vertex id of a crumpled grid (small-integer and float32-rounded
coordinates: exact coplanar folds, collinear slivers, edges through the shared corner, many
shared-vertex crossings) is tested directly with the integer predicates, and the pairs found must
be the same.
"""

from __future__ import annotations

import numpy as np
import pytest

from tubejoin.checks.intersect import TriangleTests, self_intersections
from tubejoin.checks.predicates import orient2d_exact, orient3d_exact
from tubejoin.checks.triangles import triangle_pairs_intersect


def crumpled_grid(seed: int, size: int = 10) -> tuple[np.ndarray, np.ndarray]:
    """A ``size`` × ``size`` vertex grid, two triangles per cell, its points thrown about."""
    rng = np.random.default_rng(seed)
    i, j = np.meshgrid(np.arange(size), np.arange(size), indexing="ij")
    points = np.stack([i, j, np.zeros_like(i)], axis=-1).reshape(-1, 3).astype(np.float64)
    kind = seed % 4
    if kind == 0:  # small integers: exact coincidences everywhere
        points += rng.integers(-2, 3, size=points.shape)
    elif kind == 1:  # float32 values, a few folded right over
        points += rng.normal(scale=0.8, size=points.shape)
        points[rng.random(len(points)) < 0.1, 2] += rng.normal(scale=4.0)
        points = points.astype(np.float32).astype(np.float64)
    elif kind == 2:  # folded within a tilted plane, z rounded: signs the float filter must doubt
        points[:, :2] += rng.normal(scale=0.9, size=(len(points), 2))
        points[:, 2] = 0.1 * points[:, 0] + 0.3 * points[:, 1]
    else:  # flat, nearly flat, and vertices dropped on one another
        points[:, 2] = rng.integers(-1, 2, size=len(points)) * 2.0**-40
        points[rng.random(len(points)) < 0.15] = points[rng.integers(0, len(points))]
        points[:, :2] += rng.integers(-1, 2, size=(len(points), 2)) * 0.5
    corner = (i[:-1, :-1] * size + j[:-1, :-1]).ravel()
    faces = np.concatenate(
        [
            np.stack([corner, corner + size, corner + 1], axis=1),
            np.stack([corner + 1, corner + size, corner + size + 1], axis=1),
        ]
    )
    return points, faces


def neighbour_pairs(faces: np.ndarray) -> np.ndarray:
    """Every pair ``a < b`` of faces sharing at least one vertex id (brute force)."""
    common = (faces[:, None, :, None] == faces[None, :, None, :]).any(axis=(2, 3))
    a, b = np.nonzero(np.triu(common, 1))
    return np.stack([a, b], axis=1)


def direct(vertices: np.ndarray, faces: np.ndarray, pairs: np.ndarray) -> set[tuple[int, int]]:
    """The neighbour pairs that meet beyond their shared vertices, by the definitions."""
    found = set()
    for a, b in pairs.tolist():
        fa, fb = faces[a].tolist(), faces[b].tolist()
        shared = [x for x in fa if x in fb]
        if len(shared) == 3:
            hit = True
        elif len(shared) == 1:
            # the edge opposite the shared vertex, of either, meets the other face
            (w,) = shared
            opposite_a = [x for x in fa if x != w]
            opposite_b = [x for x in fb if x != w]
            p = vertices[[opposite_a + opposite_a[-1:]]]
            q = vertices[[opposite_b + opposite_b[-1:]]]
            hit = bool(
                triangle_pairs_intersect(p, vertices[[fb]])[0]
                or triangle_pairs_intersect(q, vertices[[fa]])[0]
            )
        else:
            # a fold: coplanar, both own corners strictly on one side of the shared edge
            u, v = (vertices[[x]] for x in shared)
            p = vertices[[next(x for x in fa if x not in shared)]]
            q = vertices[[next(x for x in fb if x not in shared)]]
            hit = orient3d_exact(u, v, p, q)[0] == 0 and any(
                int(orient2d_exact(u[:, keep], v[:, keep], p[:, keep])[0])
                * int(orient2d_exact(u[:, keep], v[:, keep], q[:, keep])[0])
                > 0
                for keep in ([1, 2], [0, 2], [0, 1])
            )
        if hit:
            found.add((a, b))
    return found


@pytest.mark.parametrize("seed", range(12))
def test_prefiltered_neighbour_pairs_are_the_direct_ones(seed: int) -> None:
    vertices, faces = crumpled_grid(seed)
    pairs = neighbour_pairs(faces)
    expected = direct(vertices, faces, pairs)
    assert expected, "a crumpled grid should have some neighbours meeting"
    for order in (pairs, pairs[:, ::-1]):
        found = TriangleTests(vertices, faces).intersecting(np.ascontiguousarray(order))
        assert {tuple(sorted(x)) for x in found.tolist()} == expected
    # and in the whole test: these pairs, with those sharing nothing
    every = {tuple(x) for x in self_intersections(vertices, faces).tolist()}
    assert every & {tuple(x) for x in pairs.tolist()} == expected
