"""Exact decisions of the self-intersection test, against rational arithmetic.

The reference here (:func:`exact_meet`) computes crossing points with :class:`fractions.Fraction`
on the float coordinates as given; the code under test decides by orientation signs only.
"""

from __future__ import annotations

import itertools
from fractions import Fraction

import numpy as np
import pytest
import trimesh
from click.testing import CliRunner

from tubejoin.checks import check
from tubejoin.checks.intersect import self_intersections, triangle_pairs_intersect
from tubejoin.checks.predicates import (
    normals_and_minors,
    orient2d,
    orient3d,
    orient3d_exact,
    plane_sides,
)
from tubejoin.cli import main

EDGES = ((0, 1), (1, 2), (2, 0))


def _sub(a, b):
    return [x - y for x, y in zip(a, b, strict=False)]


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b, strict=False))


def _in_triangle(x, t, normal):
    """x in the plane of t: inside (boundary included)?"""
    signs = [_dot(normal, _cross(_sub(t[j], t[i]), _sub(x, t[i]))) for i, j in EDGES]
    return all(s >= 0 for s in signs) or all(s <= 0 for s in signs)


def _segments_meet_2d(a, b, c, d):
    def orient(p, q, r):
        return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])

    def on(p, q, r):
        return min(p[0], q[0]) <= r[0] <= max(p[0], q[0]) and min(p[1], q[1]) <= r[1] <= max(
            p[1], q[1]
        )

    o1, o2, o3, o4 = orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b)
    if o1 * o2 < 0 and o3 * o4 < 0:
        return True
    return any(
        o == 0 and on(p, q, r)
        for o, p, q, r in ((o1, a, b, c), (o2, a, b, d), (o3, c, d, a), (o4, c, d, b))
    )


def exact_meet(p, q) -> bool:
    """Rational reference: non-degenerate triangles ``p``, ``q`` (3 × 3) share a point?"""
    p = [[Fraction(float(x)) for x in row] for row in p]
    q = [[Fraction(float(x)) for x in row] for row in q]
    for one, other in ((p, q), (q, p)):
        normal = _cross(_sub(other[1], other[0]), _sub(other[2], other[0]))
        assert any(normal), "the reference takes non-degenerate triangles"
        drop = max(range(3), key=lambda k: abs(normal[k]))
        keep = [k for k in range(3) if k != drop]
        for i, j in EDGES:
            a, b = one[i], one[j]
            da, db = _dot(normal, _sub(a, other[0])), _dot(normal, _sub(b, other[0]))
            if da == 0 and db == 0:  # the edge lies in the other's plane
                if _in_triangle(a, other, normal) or _in_triangle(b, other, normal):
                    return True
                flat = [[v[k] for k in keep] for v in (a, b, *other)]
                if any(
                    _segments_meet_2d(flat[0], flat[1], flat[2 + k], flat[2 + m]) for k, m in EDGES
                ):
                    return True
            elif da * db <= 0:
                t = da / (da - db)
                x = [a[k] + (b[k] - a[k]) * t for k in range(3)]
                if _in_triangle(x, other, normal):
                    return True
    return False


FLAT = np.array([[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 4.0, 0.0]])


@pytest.mark.parametrize(
    ("other", "expected"),
    [
        # a corner exactly on the interior of FLAT, the rest above it
        ([[1, 1, 0], [1, 2, 1], [2, 1, 3]], True),
        # the same lifted by 2**-30: apart
        ([[1, 1, 2**-30], [1, 2, 1], [2, 1, 3]], False),
        # a corner exactly on FLAT's edge (0,0)-(4,0), the rest on one side
        ([[2, 0, 0], [2, -1, 1], [3, 0, 2]], True),
        ([[2, -(2**-30), 0], [2, -1, 1], [3, 0, 2]], False),
        # an edge of the other lying along FLAT's edge, outside it but touching at a point
        ([[4, 0, 0], [6, 0, 0], [5, 0, 1]], True),
        # crossing, and coplanar inside, and coplanar apart
        ([[0.5, 0.5, -1], [0.5, 0.5, 1], [1.5, 0.5, 1]], True),
        ([[0.2, 0.2, 0], [0.5, 0.2, 0], [0.2, 0.5, 0]], True),
        ([[3, 3, 0], [4, 3, 0], [3, 4, 0]], False),
        # coplanar, touching corner to edge only
        ([[2, 2, 0], [3, 3, 0], [2, 3, 0]], True),
    ],
)
def test_touching_counts_and_near_misses_do_not(other, expected):
    other = np.array(other, dtype=float)
    assert exact_meet(FLAT, other) is expected
    assert triangle_pairs_intersect(FLAT[None], other[None]).tolist() == [expected]
    assert triangle_pairs_intersect(other[None], FLAT[None]).tolist() == [expected]


def test_touching_pairs_in_a_mesh_are_reported():
    # two tetrahedra: one's apex exactly on the other's face, sharing no vertex index
    base = np.array([[0, 0, 0], [4, 0, 0], [0, 4, 0], [0, 0, -4]], float)
    apex = np.array([[1, 1, 0], [1, 1, 3], [3, 1, 3], [1, 3, 3]], float)
    faces = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]])
    vertices = np.concatenate([base, apex])
    pairs = self_intersections(vertices, np.concatenate([faces, faces + 4]))
    # the apex (vertex 4) is on face 0 (z = 0) of the first; faces 4, 5, 7 use vertex 4
    assert pairs.tolist() == [[0, 4], [0, 5], [0, 7]]
    # listed the other way round (the boxes touch only at z = 0, in either order)
    pairs = self_intersections(np.concatenate([apex, base]), np.concatenate([faces, faces + 4]))
    assert pairs.tolist() == [[0, 4], [1, 4], [3, 4]]


def _float32(points):
    return np.asarray(points, dtype=np.float32).astype(np.float64)


def _on_tilted_plane(xy, lift=0.0):
    """Points on z = x / 4 + y / 8 + lift: exact in float32 for these dyadic values."""
    xy = np.asarray(xy, dtype=float)
    return np.c_[xy, xy[:, 0] / 4 + xy[:, 1] / 8 + lift]


def test_near_coplanar_slivers_are_decided_exactly():
    sliver = _on_tilted_plane([[-1.0, 0.0], [1.0, 2**-7], [1.0, -(2**-7)]])
    lift = 2.0**-23  # 1.2e-7, exactly representable next to these coordinates
    for offset in (lift, -lift):
        crossing = _on_tilted_plane([[0.0, -1.0], [2**-7, 1.0], [-(2**-7), 1.0]], offset)
        assert np.array_equal(_float32(crossing), crossing)
        assert exact_meet(sliver, crossing) is False
        assert triangle_pairs_intersect(sliver[None], crossing[None]).tolist() == [False]
    # moved to touch: exactly coplanar, crossing
    crossing = _on_tilted_plane([[0.0, -1.0], [2**-7, 1.0], [-(2**-7), 1.0]])
    assert exact_meet(sliver, crossing) is True
    assert triangle_pairs_intersect(sliver[None], crossing[None]).tolist() == [True]
    # and rotated, rounded to float32: whatever the rounding made of it, the answer is exact
    rotation = trimesh.transformations.rotation_matrix(0.7, [1, 2, 3])[:3, :3]
    for offset in (lift, 0.0, -lift):
        crossing = _on_tilted_plane([[0.0, -1.0], [2**-7, 1.0], [-(2**-7), 1.0]], offset)
        p, q = _float32(sliver @ rotation.T), _float32(crossing @ rotation.T)
        assert triangle_pairs_intersect(p[None], q[None]).tolist() == [exact_meet(p, q)]


def test_random_pairs_match_the_rational_reference():
    rng = np.random.default_rng(7)
    # small integer grids make many exactly coplanar, collinear and touching pairs
    p = rng.integers(0, 4, size=(3000, 3, 3)).astype(float)
    q = rng.integers(0, 4, size=(3000, 3, 3)).astype(float)
    area_p = np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    area_q = np.linalg.norm(np.cross(q[:, 1] - q[:, 0], q[:, 2] - q[:, 0]), axis=1)
    p, q = p[(area_p > 0) & (area_q > 0)][:1500], q[(area_p > 0) & (area_q > 0)][:1500]
    expected = [exact_meet(a, b) for a, b in zip(p, q, strict=False)]
    assert 0.2 < np.mean(expected) < 0.8
    assert triangle_pairs_intersect(p, q).tolist() == expected
    # the same pairs scaled by a float32 factor and shifted: still exact
    scale, shift = np.float32(0.1), np.float32(1000.0)
    p2, q2 = _float32(p * scale + shift), _float32(q * scale + shift)
    expected2 = [exact_meet(a, b) for a, b in zip(p2[:300], q2[:300], strict=False)]
    assert triangle_pairs_intersect(p2[:300], q2[:300]).tolist() == expected2


def test_degenerate_triangles_are_their_edges():
    flat = np.array([[[0, 0, 0], [2, 0, 0], [0, 2, 0]]] * 3, float)
    collinear = np.array(
        [
            [[1, -1, 0], [1, 1, 0], [1, 3, 0]],  # a segment through the triangle, coplanar
            [[1, 1, -1], [1, 1, 1], [1, 1, 3]],  # a segment piercing it
            [[3, 3, -1], [3, 3, 1], [3, 3, 3]],  # a segment beside it
        ],
        float,
    )
    assert triangle_pairs_intersect(flat, collinear).tolist() == [True, True, False]
    # two collinear "triangles" on skew lines do not meet; on crossing lines they do
    skew = np.array([[[0, 0, 0], [1, 0, 0], [2, 0, 0]]], float)
    above = np.array([[[1, -1, 1], [1, 0, 1], [1, 1, 1]]], float)
    across = np.array([[[1, -1, 0], [1, 0, 0], [1, 1, 0]]], float)
    assert triangle_pairs_intersect(skew, above).tolist() == [False]
    assert triangle_pairs_intersect(skew, across).tolist() == [True]


ROWS = 40_000


def _nearly_coplanar(rng, rows: int = ROWS):
    """Rows a, b, c, d with d on the plane abc up to float64 rounding, at varied scales."""
    scale = 10.0 ** rng.uniform(-3, 4, (rows, 1, 1))
    a, b, c = (rng.normal(size=(rows, 3)) * scale[:, 0] for _ in range(3))
    s, t = rng.uniform(-1, 2, (rows, 1)), rng.uniform(-1, 2, (rows, 1))
    d = a + s * (b - a) + t * (c - a)
    return a, b, c, d


def _float_and_permanent(a, b, c, d):
    """The filter's inputs, restated: float determinant and permanent (same order of terms)."""
    u, v, w = b - a, c - a, d - a
    value = (
        (u[:, 1] * v[:, 2] - u[:, 2] * v[:, 1]) * w[:, 0]
        + (u[:, 2] * v[:, 0] - u[:, 0] * v[:, 2]) * w[:, 1]
        + (u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]) * w[:, 2]
    )
    au, av, aw = np.abs(u), np.abs(v), np.abs(w)
    permanent = (
        (au[:, 1] * av[:, 2] + au[:, 2] * av[:, 1]) * aw[:, 0]
        + (au[:, 2] * av[:, 0] + au[:, 0] * av[:, 2]) * aw[:, 1]
        + (au[:, 0] * av[:, 1] + au[:, 1] * av[:, 0]) * aw[:, 2]
    )
    return value, permanent


def _fraction_orient3d(a, b, c, d) -> int:
    a, b, c, d = ([Fraction(float(x)) for x in p] for p in (a, b, c, d))
    u = [y - x for x, y in zip(a, b, strict=True)]
    v = [y - x for x, y in zip(a, c, strict=True)]
    w = [y - x for x, y in zip(a, d, strict=True)]
    det = (
        (u[1] * v[2] - u[2] * v[1]) * w[0]
        + (u[2] * v[0] - u[0] * v[2]) * w[1]
        + (u[0] * v[1] - u[1] * v[0]) * w[2]
    )
    return (det > 0) - (det < 0)


def test_orientation_filter_agrees_with_integers():
    # float32 rows: d lands off the plane abc by float32 rounding (outside the filter's bound)
    rng = np.random.default_rng(3)
    base = rng.normal(size=(2000, 4, 3)).astype(np.float32).astype(np.float64)
    a, b, c, d = base[:, 0], base[:, 1], base[:, 2], base[:, 3]
    weights = rng.dirichlet([1, 1, 1], size=2000)
    d = _float32(weights[:, :1] * a + weights[:, 1:2] * b + weights[:, 2:] * c)
    d[::2] = base[::2, 3]
    assert orient3d(a, b, c, d).tolist() == orient3d_exact(a, b, c, d).tolist()
    assert (orient3d(a, b, c, d) == 0).sum() < 2000
    # float64 rows with d on the plane up to float64 rounding: inside the bound
    rng = np.random.default_rng(2025)
    a, b, c, d = _nearly_coplanar(rng)
    exact = orient3d_exact(a, b, c, d)
    value, permanent = _float_and_permanent(a, b, c, d)
    # most rows are inside the bound 1e-15 · permanent, and on a good share of them the float
    # sign is wrong: only the exact fallback gets them right
    inside = np.abs(value) <= 1e-15 * permanent
    assert inside.mean() > 0.5
    wrong = np.sign(value).astype(np.int8) != exact
    assert wrong.sum() > 1000
    # rows a bound 100 × too small would trust: outside 1e-17 · P, inside 1e-15 · P
    assert (wrong & (np.abs(value) > 1e-17 * permanent)).sum() > 100
    assert orient3d(a, b, c, d).tolist() == exact.tolist()
    # the same rows through the per-triangle form the intersection test uses
    normal, minors = normals_and_minors(np.stack([a, b, c], axis=1))
    sides = plane_sides(normal, minors, a, b, c, d[:, None, :])[:, 0]
    assert sides.tolist() == exact.tolist()
    # and the integer reference itself against rational arithmetic, on rows it disagrees on
    sample = np.flatnonzero(wrong)[:200]
    assert [_fraction_orient3d(a[k], b[k], c[k], d[k]) for k in sample] == exact[sample].tolist()

    # 2-D: collinear points exactly
    xy = np.array([[0.1, 0.1], [0.3, 0.3], [0.7, 0.7]])
    assert orient2d(xy[:1], xy[1:2], xy[2:]).tolist() == [
        int(np.sign((Fraction(0.3) - Fraction(0.1)) ** 2 - (Fraction(0.3) - Fraction(0.1)) ** 2))
        or _sign2(*xy)
    ]


def _sign2(a, b, c):
    a, b, c = ([Fraction(float(x)) for x in v] for v in (a, b, c))
    value = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return (value > 0) - (value < 0)


def _write(path, mesh):
    mesh.export(path)
    return str(path)


@pytest.mark.parametrize("sections", [96, 256])
def test_long_cylinders_pass_check(tmp_path, sections):
    cylinder = trimesh.creation.cylinder(radius=3, height=300, sections=sections)
    result = CliRunner().invoke(main, ["check", _write(tmp_path / "c.stl", cylinder)])
    assert result.exit_code == 0, result.output
    assert "no self-intersection" in result.output


def test_thin_plate_passes_check():
    plate = trimesh.creation.box(extents=(300, 200, 0.4))
    report = check(plate.vertices, plate.faces)
    assert report.passed and report.intersections == 0


def _alpha_path(lift: float, samples: int = 400) -> np.ndarray:
    """A planar loop crossing itself once at the origin (t = ±1), the t > 0 strand lifted."""
    t = np.linspace(-1.6, 1.6, samples)
    x, y = 40 * (t**2 - 1), 20 * (t**3 - t)
    z = lift * (1 + np.tanh(4 * t)) / 2
    return np.stack([x, y, z], axis=1)


@pytest.mark.parametrize(("lift", "passes"), [(0.0, False), (4.2, True)])
def test_self_crossing_sweep_fails_and_lifted_clear_passes(tmp_path, lift, passes):
    from shapely.geometry import Point

    circle = Point(0, 0).buffer(2.0, quad_segs=8)  # radius 2: the strands need a lift above 4
    tube = trimesh.creation.sweep_polygon(circle, _alpha_path(lift))
    result = CliRunner().invoke(main, ["check", _write(tmp_path / "loop.stl", tube)])
    if passes:
        assert result.exit_code == 0, result.output
    else:
        assert result.exit_code == 1
        assert "self-intersection" in result.output


def test_swept_tube_with_sliver_caps_passes():
    from shapely.geometry import Point

    circle = Point(0, 0).buffer(10.0, quad_segs=256)  # 1,024 vertices: long sliver caps
    angle = np.linspace(0, np.pi / 2, 33)
    path = np.stack([100 * np.cos(angle), 100 * np.sin(angle), np.zeros_like(angle)], axis=1)
    tube = trimesh.creation.sweep_polygon(circle, path)
    vertices = tube.vertices.astype(np.float32).astype(np.float64)  # as an STL stores them
    report = check(vertices, tube.faces)
    assert report.passed, report.failures


def test_all_twelve_sign_combinations_are_symmetric():
    # swapping the two triangles of a pair, or rotating their corners, never changes the answer
    rng = np.random.default_rng(11)
    p = rng.integers(0, 3, size=(400, 3, 3)).astype(float)
    q = rng.integers(0, 3, size=(400, 3, 3)).astype(float)
    base = triangle_pairs_intersect(p, q)
    for roll in itertools.product(range(3), repeat=2):
        assert (
            triangle_pairs_intersect(np.roll(p, roll[0], axis=1), np.roll(q, roll[1], axis=1))
            == base
        ).all()
    assert (triangle_pairs_intersect(q, p) == base).all()


def test_plane_sides_of_a_triangle_whose_minors_underflow_are_exact() -> None:
    # double-precision input (a PLY): edges of 1e-170 make the float normal's products
    # underflow to zero, though the point is plainly above the plane
    from tubejoin.checks.predicates import normals_and_minors, orient3d_exact, plane_sides

    triangle = np.array([[[0.0, 0.0, 0.0], [1e-170, 0.0, 0.0], [0.0, 1e-170, 0.0]]])
    points = np.array([[[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [5e-171, 5e-171, 0.0]]])
    normal, minors = normals_and_minors(triangle)
    signs = plane_sides(normal, minors, *triangle.transpose(1, 0, 2), points)
    a, b, c = (np.repeat(triangle[:, k], 3, axis=0) for k in range(3))
    expected = orient3d_exact(a, b, c, points[0])
    assert expected.tolist() == [1, -1, 0]
    assert signs[0].tolist() == expected.tolist()
