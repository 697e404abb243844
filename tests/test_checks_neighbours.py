"""Faces that share a vertex or an edge are tested exactly too (issue 25, section 2).

Expectations come from rational arithmetic (:class:`fractions.Fraction`) on the coordinates as
given, or from hand-built configurations whose answer is plain.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from tubejoin.checks.intersect import self_intersections
from tubejoin.checks.structured import Grid, MeshStructure

FLAT = [[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 4.0, 0.0]]


def pairs_of(vertices, faces, **options):
    return self_intersections(np.asarray(vertices, float), np.asarray(faces), **options).tolist()


@pytest.mark.parametrize(
    ("others", "expected"),
    [
        # the edge opposite the shared corner 0 pierces FLAT at (1, 1, 0)
        ([[1, 1, -1], [1, 1, 1]], True),
        # the same edge lifted clear of FLAT's plane: only the shared corner in common
        ([[1, 1, 2**-30], [1, 1, 1]], False),
        # touching: the opposite edge ends exactly on FLAT's interior
        ([[1, 1, 0], [1, 1, 1]], True),
        # coplanar, inside FLAT's angle at the shared corner: overlapping interiors
        ([[1, 0.5, 0], [0.5, 1, 0]], True),
        # coplanar, outside FLAT's angle: only the corner in common
        ([[-1, -0.5, 0], [-0.5, -1, 0]], False),
        # coplanar, the opposite edge crosses FLAT although both its ends are outside it
        ([[5, 1, 0], [1, 5, 0]], True),
    ],
)
def test_pairs_sharing_one_vertex_are_tested(others, expected):
    vertices = [*FLAT, *others]
    faces = [[0, 1, 2], [0, 3, 4]]
    assert pairs_of(vertices, faces) == ([[0, 1]] if expected else [])


@pytest.mark.parametrize(
    ("apex", "expected"),
    [
        ([1.0, 1.0, 0.0], True),  # folded onto FLAT across the shared edge 0–1
        ([1.0, -1.0, 0.0], False),  # the other side: a flat continuation
        ([1.0, 1.0, 2**-40], False),  # out of the plane: they meet in the edge only
        ([6.0, 0.0, 0.0], False),  # collinear with the edge: a segment on its line
    ],
)
def test_pairs_sharing_an_edge_are_tested_for_a_fold(apex, expected):
    vertices = [*FLAT, apex]
    faces = [[0, 1, 2], [1, 0, 3]]
    assert pairs_of(vertices, faces) == ([[0, 1]] if expected else [])


def test_the_issue_pair_rounded_to_float32_is_found():
    """Like faces 198 and 205 of the issue's fitting (vertex 78 2.4e-6 below face 198's plane),
    at a scale where float32 keeps that offset."""
    w = np.array([-0.6, -0.9, 0.1])
    a, b = w + np.array([1.0, 0.0, 0.0]), w + np.array([0.0, 0.0, 1.0])
    # corner 79 well above the plane of (w, a, b), corner 78 just below it, inside the angle
    normal = np.cross(a - w, b - w)
    normal /= np.linalg.norm(normal)
    inside = w + 0.3 * (a - w) + 0.3 * (b - w)
    vertices = np.array([w, a, b, inside + 0.0246 * normal, inside - 2.4e-6 * normal])
    vertices = vertices.astype(np.float32).astype(np.float64)
    assert pairs_of(vertices, [[0, 1, 2], [0, 3, 4]]) == [[0, 1]]
    lifted = vertices.copy()
    lifted[4] = (inside + 2.4e-6 * normal).astype(np.float32)
    assert pairs_of(lifted, [[0, 1, 2], [0, 3, 4]]) == []


def _fraction_segment_meets_triangle(a, b, t) -> bool:
    """Rational reference: does segment ``ab`` meet the non-degenerate triangle ``t``?"""
    a, b = ([Fraction(float(x)) for x in p] for p in (a, b))
    t = [[Fraction(float(x)) for x in p] for p in t]

    def sub(p, q):
        return [x - y for x, y in zip(p, q, strict=True)]

    def cross(p, q):
        return [p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]]

    def dot(p, q):
        return sum(x * y for x, y in zip(p, q, strict=True))

    normal = cross(sub(t[1], t[0]), sub(t[2], t[0]))
    da, db = dot(normal, sub(a, t[0])), dot(normal, sub(b, t[0]))
    if da * db > 0:
        return False
    assert da != 0 or db != 0, "the generator below makes no coplanar pairs"
    s = da / (da - db)
    x = [p + (q - p) * s for p, q in zip(a, b, strict=True)]
    signs = [dot(normal, cross(sub(t[(i + 1) % 3], t[i]), sub(x, t[i]))) for i in range(3)]
    return all(v >= 0 for v in signs) or all(v <= 0 for v in signs)


def test_random_near_coplanar_neighbours_match_rational_reference():
    """Pairs sharing one vertex, the opposite edge within float32 rounding of the other's plane."""
    rng = np.random.default_rng(25)
    count = 400
    w = rng.normal(size=(count, 3)) * 50
    u, v = rng.normal(size=(count, 3)), rng.normal(size=(count, 3))
    normal = np.cross(u, v)
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    # the second face's corners: in the first's angle, just off its plane on either side
    inside = w + rng.uniform(0.05, 0.45, (count, 1)) * u + rng.uniform(0.05, 0.45, (count, 1)) * v
    far = inside + normal * rng.choice([-1.0, 1.0], (count, 1)) * rng.uniform(0.1, 1, (count, 1))
    near = inside + normal * rng.normal(size=(count, 1)) * 1e-5
    points = np.stack([w, w + u, w + v, far, near], axis=1).astype(np.float32).astype(float)
    found, expected = [], []
    for k in range(count):
        p, q = points[k, :3], points[k, [0, 3, 4]]
        found.append(pairs_of(points[k], [[0, 1, 2], [0, 3, 4]]) == [[0, 1]])
        expected.append(
            _fraction_segment_meets_triangle(points[k, 3], points[k, 4], p)
            or _fraction_segment_meets_triangle(points[k, 1], points[k, 2], q)
        )
    assert found == expected
    assert 0.2 < np.mean(expected) < 0.8  # both answers well represented


def _fan(turns: float, columns: int = 32):
    """A cap fan: apex, one ring of ``columns`` corners sweeping ``turns`` times around it,
    declared as a grid with a collapsed row (faces ``(apex, r_j+1, r_j)`` as the contract asks)."""
    angle = 2 * np.pi * turns * np.arange(columns) / columns
    radius = 1.0 + 0.5 * np.arange(columns) / columns  # a flat spiral: no corners coincide
    ring = np.stack([radius * np.cos(angle), radius * np.sin(angle), np.zeros(columns)], axis=1)
    vertices = np.vstack([[0.0, 0.0, 0.0], ring])
    j = np.arange(columns)
    faces = np.stack([np.zeros(columns, int), 1 + (j + 1) % columns, 1 + j], axis=1)
    grid = Grid(
        vertices=np.stack([np.zeros(columns, int), 1 + j]),
        faces=np.stack([j, np.full(columns, -1)], axis=1)[None],
    )
    return vertices, faces, MeshStructure((grid,))


def test_a_fan_sweeping_twice_around_its_apex_is_found_with_the_structure():
    vertices, faces, structure = _fan(2.0)
    plain = pairs_of(vertices, faces)
    assert len(plain) >= 16  # every sector overlaps the one a turn later
    assert [0, 16] in plain
    assert pairs_of(vertices, faces, structure=structure) == plain


def test_a_fan_sweeping_once_is_clean_with_and_without_the_structure():
    vertices, faces, structure = _fan(1.0)
    assert pairs_of(vertices, faces) == []
    assert pairs_of(vertices, faces, structure=structure) == []
