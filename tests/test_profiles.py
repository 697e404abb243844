"""Profile shapes against independent expectations: exact areas and perimeters, corners present,
circles equal to today's rings, placement by length and turning, precise errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tubejoin.geometry import profiles
from tubejoin.geometry.frames import ring_points
from tubejoin.geometry.profiles import ProfileError, make_profile, sample, sampling


def polygon_area(points: np.ndarray) -> float:
    """Signed area, by the trapezoid formula over the edges."""
    x, y = points[:, 0], points[:, 1]
    return float(0.5 * np.sum((np.roll(x, -1) - x) * (np.roll(y, -1) + y)) * -1)


def perimeter_of(points: np.ndarray) -> float:
    return float(
        sum(math.dist(points[k], points[(k + 1) % len(points)]) for k in range(len(points)))
    )


# --- circles are today's rings ---------------------------------------------------------------


@pytest.mark.parametrize("count", [3, 16, 48, 97])
def test_circle_ring_is_bit_identical_to_ring_points(count: int) -> None:
    center, tangent = np.array([1.5, -2.0, 3.25]), np.array([0.0, 0.6, 0.8])
    seam = np.array([1.0, 0.0, 0.0])
    points = sample(make_profile("circle", {"radius": 12.5}), count)
    ring = profiles.to_ring(points, center, tangent, seam)
    assert np.array_equal(ring, ring_points(center, tangent, seam, 12.5, count))


def test_circle_fractions_and_normals() -> None:
    s = sampling(make_profile("circle", {"radius": 3.0}), 8)
    np.testing.assert_allclose(s.fractions, np.arange(8) / 8)
    np.testing.assert_allclose(s.normals, s.points / 3.0, atol=1e-15)
    assert not s.corners.any() and not s.normal_spread.any()


# --- exact areas and perimeters --------------------------------------------------------------


@pytest.mark.parametrize(
    ("shape", "params", "area", "perimeter"),
    [
        ("circle", {"radius": 2.0}, 4 * math.pi, 4 * math.pi),
        ("rectangle", {"width": 40, "height": 24}, 960.0, 128.0),
        (
            "rectangle",
            {"width": 40, "height": 24, "corner": 3},
            40 * 24 - (4 - math.pi) * 9,
            2 * 64 - (8 - 2 * math.pi) * 3,
        ),
        ("rectangle", {"width": 6, "height": 6, "corner": 3}, 9 * math.pi, 6 * math.pi),
        ("polygon", {"sides": 6, "radius": 10}, 1.5 * math.sqrt(3) * 100, 60.0),
        ("polygon", {"sides": 4, "radius": math.sqrt(2)}, 4.0, 8.0),
        ("points", {"points": [[0, 0], [4, 0], [4, 3]]}, 6.0, 12.0),
        ("points", {"points": [[0, 0], [0, 3], [4, 0]]}, 6.0, 12.0),  # clockwise given
    ],
)
def test_exact_area_and_perimeter(shape: str, params: dict, area: float, perimeter: float) -> None:
    profile = make_profile(shape, params)
    assert profile.area() == pytest.approx(area, rel=1e-12)
    assert profile.perimeter() == pytest.approx(perimeter, rel=1e-12)


def test_ellipse_area_and_perimeter() -> None:
    a, b = 20.0, 7.0
    ellipse = make_profile("ellipse", {"width": 2 * a, "height": 2 * b})
    assert ellipse.area() == pytest.approx(math.pi * a * b, rel=1e-14)
    # the trapezoid rule on a periodic integrand converges geometrically: an independent value
    tau = np.linspace(0, 2 * math.pi, 200_001)[:-1]
    speed = np.sqrt((a * np.sin(tau)) ** 2 + (b * np.cos(tau)) ** 2)
    assert ellipse.perimeter() == pytest.approx(speed.mean() * 2 * math.pi, rel=1e-13)


@pytest.mark.parametrize(
    ("shape", "params", "count", "rel"),
    [
        ("rectangle", {"width": 40, "height": 24, "corner": 3}, 400, 1e-3),
        ("ellipse", {"width": 40, "height": 20}, 400, 1e-3),
        ("polygon", {"sides": 7, "radius": 5}, 7, 1e-12),
        ("rectangle", {"width": 4, "height": 2}, 9, 1e-12),
    ],
)
def test_sampled_polygon_converges_to_the_exact_area(
    shape: str, params: dict, count: int, rel: float
) -> None:
    profile = make_profile(shape, params)
    points = sample(profile, count)
    assert polygon_area(points) == pytest.approx(profile.area(), rel=rel)
    assert polygon_area(points) <= profile.area() * (1 + 1e-12)  # inscribed in a convex shape
    assert perimeter_of(points) == pytest.approx(profile.perimeter(), rel=rel)


# --- placement -------------------------------------------------------------------------------


def test_seam_point_is_on_the_plus_u_ray() -> None:
    for shape, params, seam in [
        ("rectangle", {"width": 40, "height": 24, "corner": 3}, [20, 0]),
        ("rectangle", {"width": 40, "height": 24}, [20, 0]),
        ("ellipse", {"width": 10, "height": 4}, [5, 0]),
        ("polygon", {"sides": 5, "radius": 2}, [2, 0]),
        ("points", {"points": [[3, 1], [0, 2], [-1, -1]]}, [3, 1]),
        ("points", {"points": [[3, 1], [-1, -1], [0, 2]]}, [3, 1]),  # clockwise: first kept
    ]:
        assert sample(make_profile(shape, params), 12)[0].tolist() == seam


def test_sharp_corners_are_vertices_exactly() -> None:
    rectangle = sampling(make_profile("rectangle", {"width": 40, "height": 24}), 23)
    corners = {tuple(p) for p in rectangle.points[rectangle.corners].tolist()}
    assert corners == {(20.0, 12.0), (-20.0, 12.0), (-20.0, -12.0), (20.0, -12.0)}

    angles = 2 * math.pi * np.arange(6) / 6
    hexagon = sampling(make_profile("polygon", {"sides": 6, "radius": 10}), 20)
    expected = {(10 * math.cos(a), 10 * math.sin(a)) for a in angles}
    assert {tuple(p) for p in hexagon.points[hexagon.corners].tolist()} == expected

    given = [[0, 0], [5, 0], [5, 5], [2.5, 1], [0, 5]]  # non-convex
    star = sampling(make_profile("points", {"points": given}), 31)
    assert star.points[star.corners].tolist() == given
    assert star.corners.sum() == 5


def test_counter_clockwise_and_fractions_increase() -> None:
    for shape, params in [
        ("rectangle", {"width": 40, "height": 24, "corner": 3}),
        ("ellipse", {"width": 30, "height": 12}),
        ("points", {"points": [[0, 0], [0, 3], [4, 0]]}),
    ]:
        s = sampling(make_profile(shape, params), 40)
        assert polygon_area(s.points) > 0
        assert s.fractions[0] == 0 and np.all(np.diff(s.fractions) > 0) and s.fractions[-1] < 1
        # fraction = arc length along the polygon, to the chord error
        arc = np.cumsum(np.linalg.norm(np.diff(s.points, axis=0), axis=1))
        np.testing.assert_allclose(s.fractions[1:], arc / perimeter_of(s.points), atol=3e-3)


def test_rounded_corner_gets_vertices_by_turning_and_flat_sides_by_length() -> None:
    # 40 × 24, corner 3: each arc carries 3π/2/P + 1/4 of a total measure 2, the long side
    # (34 long) 34/P; P = 128 - (8 - 2π)·3
    profile = make_profile("rectangle", {"width": 40, "height": 24, "corner": 3})
    s = sampling(profile, 96)
    p = profile.perimeter()
    x, y = s.points[:, 0], s.points[:, 1]
    on_arc = (np.abs(x) > 17 + 1e-9) & (np.abs(y) > 9 + 1e-9)
    on_top = (y == 12) & (np.abs(x) < 17 - 1e-9)
    arc_share = (1.5 * math.pi / p + 0.25) / 2
    assert on_arc.sum() / 4 == pytest.approx(96 * arc_share, abs=1.5)
    assert on_top.sum() == pytest.approx(96 * 34 / p / 2, abs=1.5)
    assert on_arc.sum() / 4 > 0.8 * on_top.sum()  # a rounded corner is not starved


def test_runs_between_corners_get_vertices_by_length() -> None:
    # sharp 30 × 10 rectangle, perimeter 80: 80 vertices are 1 apart, whatever the runs
    s = sampling(make_profile("rectangle", {"width": 30, "height": 10}), 80)
    top = np.count_nonzero((s.points[:, 1] == 5) & (np.abs(s.points[:, 0]) < 15))
    right = np.count_nonzero((s.points[:, 0] == 15) & (np.abs(s.points[:, 1]) < 5))
    assert top == 30 - 1 and right == 10 - 1  # equal spacing 1 along each side
    np.testing.assert_allclose(np.linalg.norm(np.diff(s.points, axis=0), axis=1), 1.0)
    # 85: runs 5, 30, 10, 30, 5 get 6, 31, 11, 31, 6 intervals; a largest gap below 30/31 would
    # need ceil(5/g) + ceil(30/g) + ceil(10/g) + ... > 85 intervals
    s = sampling(make_profile("rectangle", {"width": 30, "height": 10}), 85)
    gaps = np.linalg.norm(np.roll(s.points, -1, axis=0) - s.points, axis=1)
    assert gaps.max() == pytest.approx(30 / 31) and gaps.min() == pytest.approx(5 / 6)


def test_corner_normals_bisect_their_sides() -> None:
    s = sampling(make_profile("rectangle", {"width": 2, "height": 2}), 8)
    root = math.sqrt(0.5)
    np.testing.assert_allclose(
        s.normals,
        [[1, 0], [root, root], [0, 1], [-root, root], [-1, 0], [-root, -root], [0, -1],
         [root, -root]],
        atol=1e-15,
    )  # fmt: skip
    np.testing.assert_allclose(s.normal_spread, [0, math.pi / 4] * 4)


def test_smooth_normals_are_perpendicular_to_the_curve() -> None:
    a, b = 15.0, 6.0
    s = sampling(make_profile("ellipse", {"width": 2 * a, "height": 2 * b}), 64)
    x, y = s.points.T
    np.testing.assert_allclose(x**2 / a**2 + y**2 / b**2, 1.0, rtol=1e-12)  # on the ellipse
    gradient = np.stack([x / a**2, y / b**2], axis=1)
    np.testing.assert_allclose(s.normals, gradient / np.linalg.norm(gradient, axis=1)[:, None])


def test_corner_counts_and_minimum_segments() -> None:
    cases = [
        ("circle", {"radius": 1}, 0, 3),
        ("ellipse", {"width": 3, "height": 1}, 0, 3),
        ("rectangle", {"width": 3, "height": 1, "corner": 0.2}, 0, 3),
        ("rectangle", {"width": 3, "height": 1}, 4, 5),
        ("polygon", {"sides": 8, "radius": 1}, 8, 8),
        ("points", {"points": [[0, 0], [1, 0], [2, 0], [1, 1]]}, 4, 4),
    ]
    for shape, params, corners, minimum in cases:
        profile = make_profile(shape, params)
        assert profiles.corner_count(profile) == corners
        assert profiles.minimum_segments(profile) == minimum
        assert len(sample(profile, minimum)) == minimum


def test_too_few_segments_names_both() -> None:
    octagon = make_profile("polygon", {"sides": 8, "radius": 1})
    with pytest.raises(ProfileError, match=r"^segments: 6 is fewer than the 8 vertices a polygon "
                       r"with 8 sharp corners needs$") as caught:  # fmt: skip
        sample(octagon, 6)
    assert caught.value.field == "segments"


# --- validation ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("shape", "params", "field", "message"),
    [
        ("hexagon", {}, "shape", "must be one of circle, ellipse, rectangle, polygon, points"),
        ("circle", {}, "radius", "is required for a circle"),
        ("circle", {"radius": -1}, "radius", r"must be > 0, got -1"),
        ("circle", {"radius": 1, "width": 2}, "width", "is not a parameter of a circle"),
        ("rectangle", {"width": 10, "height": 4, "corner": 2.5}, "corner",
         r"half the smaller side \(2\), got 2.5"),
        ("rectangle", {"width": 10, "height": 4, "corner": -1}, "corner", "got -1"),
        ("polygon", {"sides": 2, "radius": 1}, "sides", "integer ≥ 3, got 2"),
        ("polygon", {"sides": 4.5, "radius": 1}, "sides", "integer ≥ 3"),
        ("points", {"points": [[0, 0], [1, 1]]}, "points", "at least 3 distinct points, got 2"),
        ("points", {"points": [[0, 0], [1, 0], [2, 0]]}, "points", "intersects itself"),
        ("points", {"points": [[0, 0], [1, 0], [1, 0], [0, 1]]}, "points[2]", "repeats points"),
        ("points", {"points": [[0, 0], [1, "a"], [0, 1]]}, "points[1]", "pair of finite numbers"),
        ("points", {"points": [[0, 0], [2, 2], [2, 0], [0, 2]]}, "points",
         r"intersects itself: edge points\[0\]–points\[1\] meets edge points\[2\]–points\[3\]"),
        ("points", {"points": [[0, 0], [4, 0], [4, 4], [2, 0], [0, 4]]}, "points",
         "intersects itself"),  # touches an edge at a vertex
        ("points", {"points": [[0, 0], [4, 0], [2, 0], [2, 3]]}, "points", "intersects itself"),
    ],
)  # fmt: skip
def test_bad_profiles_are_one_line_errors(
    shape: str, params: dict, field: str, message: str
) -> None:
    with pytest.raises(ProfileError, match=message) as caught:
        make_profile(shape, params)
    assert caught.value.field == field
    assert "\n" not in str(caught.value) and str(caught.value).startswith(f"{field}: ")


def test_closing_point_is_dropped() -> None:
    profile = make_profile("points", {"points": [[0, 0], [1, 0], [0, 1], [0, 0]]})
    assert profile.points == ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0))


def test_parameter_tables_describe_every_shape() -> None:
    for name, shape in profiles.SHAPES.items():
        assert shape.name == name and shape.parameters
        for parameter in shape.parameters.values():
            assert parameter.description and parameter.kind in ("number", "integer", "points")
    assert profiles.SHAPES["circle"].parameters["radius"].diameter == "diameter"
    assert profiles.SHAPES["polygon"].parameters["radius"].diameter == "diameter"
    assert profiles.SHAPES["rectangle"].parameters["corner"].default == 0.0
