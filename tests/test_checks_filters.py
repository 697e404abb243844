"""Tests with teeth for the broad phase and the orientation filter (issue 25, section 8).

Each is written to fail on a realistic one-line mistake: boxes that only touch dropped before the
exact test (``<=`` → ``<``), a float32 box's lower corner rounded the wrong way, an error bound
100 × too small, the exact fallback left out (the 3-D filter's rows inside its bound are in
``test_exact.py::test_orientation_filter_agrees_with_integers``).
"""

from __future__ import annotations

import numpy as np
import pytest

from tubejoin.checks.broad import box_pairs
from tubejoin.checks.intersect import TriangleTests, self_intersections
from tubejoin.checks.predicates import orient2d, orient2d_exact

# P's corner (1, 0, 0) touches the interior of Q, which lies in the plane x = 1: their boxes
# meet only in that plane (P's largest x is Q's smallest and largest)
TOUCHING = np.array(
    [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, -1, -1], [1, 1, -1], [1, 0, 2]], dtype=float
)


def _far_faces(count: int):
    """Small triangles far from TOUCHING, so that the two faces are a few pairs of many."""
    x = 100.0 + 3.0 * np.arange(count, dtype=float)
    corners = np.stack([x, np.zeros(count), np.zeros(count)], axis=1)
    vertices = np.concatenate([corners, corners + np.eye(3)[1], corners + np.eye(3)[2]])
    faces = np.stack([np.arange(count), count + np.arange(count), 2 * count + np.arange(count)], 1)
    return vertices, faces


def test_triangles_touching_in_their_boxes_common_face_are_found():
    assert self_intersections(TOUCHING, [[0, 1, 2], [3, 4, 5]]).tolist() == [[0, 1]]
    moved = TOUCHING.copy()
    moved[1, 0] = np.nextafter(1.0, 0.0)  # the corner a hair short of Q's plane: apart
    assert self_intersections(moved, [[0, 1, 2], [3, 4, 5]]).tolist() == []


def test_touching_boxes_reach_the_exact_test_in_a_large_mesh_too():
    """A few pairs of a large mesh take the path that gathers only their triangles."""
    far_vertices, far_faces = _far_faces(40)
    vertices = np.concatenate([TOUCHING, far_vertices])
    faces = np.concatenate([[[0, 1, 2], [3, 4, 5]], far_faces + len(TOUCHING)])
    assert TriangleTests(vertices, faces).intersecting(np.array([[0, 1]])).tolist() == [[0, 1]]
    # either face first: each of the box test's two bounds is the tight one once
    assert len(TriangleTests(vertices, faces).intersecting(np.array([[1, 0]]))) == 1
    assert self_intersections(vertices, faces).tolist() == [[0, 1]]


def test_float32_boxes_hold_their_float64_boxes_for_non_integer_corners():
    """Boxes whose faces touch at coordinates float32 cannot hold (0.1 rounds up, 0.7 down)."""
    lower = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.0, 0.7], [0.0, 0.3, 0.0]])
    upper = np.array([[0.1, 1.0, 0.7], [1.0, 1.0, 1.0], [1.0, 1.0, 1.0], [1.0, 1.0, 1.0]])
    upper[3, 1] = 0.3  # a flat box in y = 0.3
    lower[0, 1] = 0.3  # box 0 starts there
    got = sorted(map(tuple, np.concatenate(list(box_pairs(lower, upper))).tolist()))
    assert got == _brute_pairs(lower, upper)
    assert (0, 1) in got and (0, 2) in got and (0, 3) in got


@pytest.mark.parametrize("count", [50, 400])
def test_box_pairs_of_touching_non_integer_boxes_match_brute_force(count):
    rng = np.random.default_rng(count)
    lower = rng.uniform(-3.0, 3.0, (count, 3))
    upper = lower + rng.uniform(0.0, 1.5, (count, 3))
    # make many touch exactly: half the boxes are copies of another moved along one axis until
    # their lower face lies on its upper face
    other = rng.integers(0, count, count)
    axis = rng.integers(0, 3, count)
    rows = np.arange(count)[::2]
    other, axis = other[rows], axis[rows]
    first_lower, first_upper = lower.copy(), upper.copy()
    lower[rows], upper[rows] = first_lower[other], first_upper[other]
    span = first_upper[other, axis] - first_lower[other, axis]
    lower[rows, axis] = first_upper[other, axis]
    upper[rows, axis] = lower[rows, axis] + span
    got = sorted(map(tuple, np.concatenate(list(box_pairs(lower, upper, chunk=97))).tolist()))
    expected = _brute_pairs(lower, upper)
    assert got == expected
    touching_only = sum(
        bool(((lower[i] <= upper[j]) & (lower[j] <= upper[i])).all())
        and bool(((lower[i] == upper[j]) | (lower[j] == upper[i])).any())
        for i, j in expected
    )
    assert touching_only > count // 10


def _brute_pairs(lower, upper):
    i, j = np.triu_indices(len(lower), k=1)
    overlap = ((lower[i] <= upper[j]) & (lower[j] <= upper[i])).all(axis=1)
    return sorted(zip(i[overlap].tolist(), j[overlap].tolist(), strict=True))


ROWS = 40_000


def test_orient2d_filter_agrees_with_integers_on_rows_inside_its_bound():
    rng = np.random.default_rng(7)
    scale = 10.0 ** rng.uniform(-3, 4, (ROWS, 1))
    a, b = rng.normal(size=(ROWS, 2)) * scale, rng.normal(size=(ROWS, 2)) * scale
    c = a + rng.uniform(-1, 2, (ROWS, 1)) * (b - a)
    u, v = b - a, c - a
    left, right = u[:, 0] * v[:, 1], u[:, 1] * v[:, 0]
    exact = orient2d_exact(a, b, c)
    wrong = np.sign(left - right).astype(np.int8) != exact
    assert (np.abs(left - right) <= 4.5e-16 * (np.abs(left) + np.abs(right))).mean() > 0.5
    assert wrong.sum() > 1000
    assert (wrong & (np.abs(left - right) > 4.5e-18 * (np.abs(left) + np.abs(right)))).sum() > 100
    assert orient2d(a, b, c).tolist() == exact.tolist()
