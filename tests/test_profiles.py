"""Profile shapes against independent expectations: exact areas and perimeters, corners present,
circles equal to today's rings, placement by length and turning, precise errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tubejoin.geometry import profiles
from tubejoin.geometry.frames import ring_points
from tubejoin.geometry.polygon2d import first_crossing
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
        ("rectangle", {"width": 3, "height": 1}, 4, 4),  # the seam may be a corner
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


# --- offset ------------------------------------------------------------------------------------


def dense_outline(profile, count: int = 4000) -> np.ndarray:
    return sample(profile, count)


def distance_to_polygon(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Distance of each point from a closed polygon's edges, independently of the code."""
    a, b = polygon, np.roll(polygon, -1, axis=0)
    edge = b - a
    out = np.full(len(points), np.inf)
    for chunk in np.array_split(np.arange(len(points)), max(1, len(points) // 1000)):
        p = points[chunk, None, :]
        t = np.clip(np.sum((p - a) * edge, axis=-1) / np.sum(edge * edge, axis=-1), 0, 1)
        out[chunk] = np.linalg.norm(p - a - t[..., None] * edge, axis=-1).min(axis=1)
    return out


@pytest.mark.parametrize(
    ("shape", "params", "wall", "area"),
    [
        ("circle", {"radius": 12}, 2.0, math.pi * 100),
        ("rectangle", {"width": 40, "height": 24, "corner": 3}, 1.5,
         37 * 21 - (4 - math.pi) * 1.5**2),
        ("rectangle", {"width": 40, "height": 24, "corner": 1}, 1.5, 37 * 21),  # corner → sharp
        ("rectangle", {"width": 40, "height": 24}, 2.0, 36 * 20),
        ("polygon", {"sides": 6, "radius": 10}, 1.0,
         2 * math.sqrt(3) * (5 * math.sqrt(3) - 1) ** 2),  # apothem 5√3 − 1
    ],
)  # fmt: skip
def test_offsets_by_formula(shape: str, params: dict, wall: float, area: float) -> None:
    inner = profiles.offset(make_profile(shape, params), wall)
    assert inner.area() == pytest.approx(area, rel=1e-12)
    assert sample(inner, 40)[0, 1] == 0 and sample(inner, 40)[0, 0] > 0  # seam on the +u ray


@pytest.mark.parametrize(
    ("shape", "params", "wall"),
    [
        ("rectangle", {"width": 40, "height": 24, "corner": 3}, 1.5),
        ("ellipse", {"width": 40, "height": 20}, 2.0),
        ("ellipse", {"width": 12, "height": 30}, 2.0),
        ("polygon", {"sides": 5, "radius": 10}, 1.0),
        ("points", {"points": [[0, 0], [10, 0], [10, 10], [5, 2], [0, 10]]}, 0.5),
    ],
)
def test_inner_profile_is_the_wall_away_from_the_outer(
    shape: str, params: dict, wall: float
) -> None:
    outer = make_profile(shape, params)
    inner = profiles.offset(outer, wall)
    probes = sample(inner, 120)
    distance = distance_to_polygon(probes, dense_outline(outer))
    tolerance = 1e-5 * math.sqrt(outer.area())
    assert distance.min() == pytest.approx(wall, abs=tolerance)
    if shape != "points":  # a mitre at a reflex corner is farther than the wall from its vertex
        assert distance.max() == pytest.approx(wall, abs=tolerance)
    # the inner profile's exact area against its own sampled polygon
    assert polygon_area(sample(inner, 4000)) == pytest.approx(inner.area(), rel=1e-5)


def test_points_offset_is_manifolds_mitred_offset() -> None:
    from manifold3d import CrossSection, JoinType

    given = [[0, 0], [10, 0], [10, 10], [5, 2], [0, 10]]
    inner = profiles.offset(make_profile("points", {"points": given}), 0.5)
    reference = CrossSection([given]).offset(-0.5, JoinType.Miter, 100.0)
    assert reference.num_contour() == 1
    assert inner.area() == pytest.approx(reference.area(), rel=1e-9)
    assert len(inner.points) == 5 and inner.points[0] == pytest.approx((0.5, 0.5))


def test_ellipse_offset_area_is_steiners() -> None:
    a, b, w = 20.0, 10.0, 2.0
    ellipse = make_profile("ellipse", {"width": 2 * a, "height": 2 * b})
    inner = profiles.offset(ellipse, w)
    assert inner.area() == pytest.approx(
        math.pi * a * b - w * ellipse.perimeter() + math.pi * w**2
    )
    assert inner.perimeter() == pytest.approx(ellipse.perimeter() - 2 * math.pi * w)
    assert sample(inner, 16)[0].tolist() == [a - w, 0.0]


@pytest.mark.parametrize(
    ("shape", "params", "wall", "message"),
    [
        ("circle", {"radius": 2}, 2.0, "leaves no inside: the circle's radius is 2"),
        ("rectangle", {"width": 10, "height": 4}, 2.0, "the rectangle's smaller side is 4"),
        ("polygon", {"sides": 4, "radius": 2}, 1.5, "apothem"),
        ("ellipse", {"width": 20, "height": 10}, 5.0, "the ellipse.s smaller semi-axis is 5"),
        ("points", {"points": [[0, 0], [10, 0], [10, 10], [5, 2], [0, 10]]}, 3.0, "no inside"),
        ("circle", {"radius": 2}, -1.0, "must be > 0"),
    ],
)
def test_offsets_that_vanish_are_errors(
    shape: str, params: dict, wall: float, message: str
) -> None:
    with pytest.raises(ProfileError, match=message) as caught:
        profiles.offset(make_profile(shape, params), wall)
    assert caught.value.field == "wall" and "\n" not in str(caught.value)


def test_points_offset_that_splits_is_an_error() -> None:
    # a dumbbell: two 10 × 10 squares joined by a 1-wide neck; a 0.75 wall pinches the neck
    given = [[0, 0], [10, 0], [10, 4.5], [14, 4.5], [14, 0], [24, 0], [24, 10], [14, 10],
             [14, 5.5], [10, 5.5], [10, 10], [0, 10]]  # fmt: skip
    with pytest.raises(ProfileError, match=r"wall: 0\.75 is too thick"):
        profiles.offset(make_profile("points", {"points": given}), 0.75)
    assert len(profiles.offset(make_profile("points", {"points": given}), 0.25).points) == 12


# --- resolution by tolerance ---------------------------------------------------------------------


@pytest.mark.parametrize(("radius", "tolerance"), [(10, 0.05), (10, 0.001), (0.5, 0.2), (1, 3)])
def test_circle_segments_for_tolerance_is_the_formula(radius: float, tolerance: float) -> None:
    count = profiles.segments_for_tolerance(make_profile("circle", {"radius": radius}), tolerance)
    cosine = 1 - tolerance / radius
    expected = max(3, math.ceil(math.pi / math.acos(cosine))) if cosine > -1 else 3
    assert count == expected
    assert radius * (1 - math.cos(math.pi / count)) <= tolerance * (1 + 1e-12)


def exact_rounded_rectangle(width: float, height: float, corner: float) -> np.ndarray:
    """A dense outline by explicit formulas: four arcs and the sides between them."""
    x, y, c = width / 2 - corner, height / 2 - corner, corner
    parts = []
    for k, (cx, cy) in enumerate([(x, y), (-x, y), (-x, -y), (x, -y)]):
        angle = np.linspace(k * math.pi / 2, (k + 1) * math.pi / 2, 2000)
        parts.append(np.stack([cx + c * np.cos(angle), cy + c * np.sin(angle)], axis=1))
    return np.concatenate(parts)


@pytest.mark.parametrize("tolerance", [0.1, 0.01])
def test_rounded_rectangle_segments_for_tolerance_meet_it(tolerance: float) -> None:
    profile = make_profile("rectangle", {"width": 40, "height": 24, "corner": 3})
    count = profiles.segments_for_tolerance(profile, tolerance)
    exact = exact_rounded_rectangle(40, 24, 3)
    assert distance_to_polygon(exact, sample(profile, count)).max() <= tolerance
    assert distance_to_polygon(exact, sample(profile, count - 1)).max() > tolerance
    # the four quarter arcs alone need 4·ceil((π/2) / (2 acos(1 − tol/3))) intervals
    needed = 4 * math.ceil(math.pi / 2 / (2 * math.acos(1 - tolerance / 3)))
    assert count >= needed


def test_ellipse_segments_for_tolerance_meet_it() -> None:
    profile = make_profile("ellipse", {"width": 40, "height": 8})
    count = profiles.segments_for_tolerance(profile, 0.01)
    t = np.linspace(0, 2 * math.pi, 8000)
    exact = np.stack([20 * np.cos(t), 4 * np.sin(t)], axis=1)
    assert distance_to_polygon(exact, sample(profile, count)).max() <= 0.01
    assert distance_to_polygon(exact, sample(profile, count - 1)).max() > 0.01
    assert profiles.chord_error(profile, count) <= 0.01


def test_flat_profiles_need_only_their_corners() -> None:
    for shape, params, count in [
        ("rectangle", {"width": 4, "height": 3}, 4),  # the seam may be a corner
        ("polygon", {"sides": 7, "radius": 3}, 7),
        ("points", {"points": [[0, 0], [3, 0], [0, 3]]}, 3),
    ]:
        assert profiles.segments_for_tolerance(make_profile(shape, params), 1e-6) == count


def test_points_at_fractions_are_on_the_profile() -> None:
    profile = make_profile("rectangle", {"width": 40, "height": 24, "corner": 3})
    s = sampling(profile, 48)
    points, _ = profiles.points_at(profile, s.fractions)
    np.testing.assert_allclose(points, s.points, atol=1e-12)
    half = profiles.points_at(profile, [0.5])[0][0]
    np.testing.assert_allclose(half, [-20, 0], atol=1e-12)  # halfway round is the −u side


def test_profile_functions_do_not_mutate_their_inputs() -> None:
    fractions = np.linspace(0, 0.9, 5)
    fractions.flags.writeable = False
    given = np.array([[0.0, 0], [4, 0], [0, 3]])
    given.flags.writeable = False
    profile = make_profile("points", {"points": given.tolist()})
    profiles.points_at(profile, fractions)
    points = sample(profile, 6)
    points.flags.writeable = False
    profiles.to_ring(points, np.zeros(3), np.array([0.0, 0, 1]), np.array([1.0, 0, 0]))


# --- any valid profile gives a valid ring -------------------------------------------------------


def on_rectangle_boundary(points: np.ndarray, width: float, height: float, corner: float):
    """Distance of each point from the rounded rectangle's boundary, by its explicit form."""
    x, y = (
        np.abs(points[:, 0]) - (width / 2 - corner),
        np.abs(points[:, 1]) - (height / 2 - corner),
    )
    outside = np.hypot(np.maximum(x, 0), np.maximum(y, 0)) + np.minimum(np.maximum(x, y), 0)
    return np.abs(outside - corner)


def simple(points: np.ndarray) -> bool:
    try:
        make_profile("points", {"points": points.tolist()})
    except ProfileError:
        return False
    return True


@settings(max_examples=60, deadline=None, derandomize=True)
@given(
    st.floats(0.5, 80),
    st.floats(0.5, 80),
    st.floats(0, 1),
    st.integers(5, 200),
)
def test_any_rectangle_gives_a_simple_ccw_ring_on_its_boundary(
    width: float, height: float, share: float, count: int
) -> None:
    corner = share * min(width, height) / 2
    s = sampling(make_profile("rectangle", {"width": width, "height": height,
                                            "corner": corner}), count)  # fmt: skip
    scale = max(width, height)
    assert on_rectangle_boundary(s.points, width, height, corner).max() <= 1e-12 * scale
    assert polygon_area(s.points) > 0 and simple(s.points)
    assert s.points[0].tolist() == [width / 2, 0.0]
    assert np.all(np.diff(s.fractions) > 0) and 0 <= s.fractions[-1] < 1
    np.testing.assert_allclose(np.linalg.norm(s.normals, axis=1), 1.0)
    if corner == 0:
        assert s.corners.sum() == 4


@settings(max_examples=40, deadline=None, derandomize=True)
@given(st.floats(0.5, 50), st.floats(0.5, 50), st.integers(3, 120))
def test_any_ellipse_gives_a_ring_on_it(width: float, height: float, count: int) -> None:
    s = sampling(make_profile("ellipse", {"width": width, "height": height}), count)
    x, y = s.points.T
    np.testing.assert_allclose((2 * x / width) ** 2 + (2 * y / height) ** 2, 1.0, rtol=1e-12)
    assert polygon_area(s.points) > 0 and simple(s.points)
    assert np.all(np.diff(s.fractions) > 0)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(st.integers(3, 12), st.floats(0.1, 50), st.integers(0, 60))
def test_any_polygon_keeps_its_vertices(sides: int, radius: float, extra: int) -> None:
    s = sampling(make_profile("polygon", {"sides": sides, "radius": radius}), sides + extra)
    angles = 2 * math.pi * np.arange(sides) / sides
    expected = radius * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    assert np.array_equal(s.points[s.corners], expected)
    assert polygon_area(s.points) == pytest.approx(
        sides / 2 * radius**2 * math.sin(2 * math.pi / sides)
    )


def crossing_by_hand(points: list[tuple[int, int]]) -> bool:
    """Whether a closed polygon with integer vertices touches itself, in exact integer arithmetic
    over every pair of edges."""
    n = len(points)

    def orient(o, s, t) -> int:
        return (s[0] - o[0]) * (t[1] - o[1]) - (s[1] - o[1]) * (t[0] - o[0])

    def on(o, s, t) -> bool:  # t on the closed segment o–s, given collinear
        return min(o[0], s[0]) <= t[0] <= max(o[0], s[0]) and min(o[1], s[1]) <= t[1] <= max(
            o[1], s[1]
        )

    for a in range(n):
        for b in range(a + 1, n):
            p1, q1, p2, q2 = points[a], points[(a + 1) % n], points[b], points[(b + 1) % n]
            if b == a + 1 or (a == 0 and b == n - 1):  # neighbours: only folding back counts
                e1 = (q1[0] - p1[0], q1[1] - p1[1])
                e2 = (q2[0] - p2[0], q2[1] - p2[1])
                if e1[0] * e2[1] - e1[1] * e2[0] == 0 and e1[0] * e2[0] + e1[1] * e2[1] < 0:
                    return True
                continue
            d1, d2 = orient(p2, q2, p1), orient(p2, q2, q1)
            d3, d4 = orient(p1, q1, p2), orient(p1, q1, q2)
            if d1 * d2 < 0 and d3 * d4 < 0:
                return True
            if (d1 == 0 and on(p2, q2, p1)) or (d2 == 0 and on(p2, q2, q1)):
                return True
            if (d3 == 0 and on(p1, q1, p2)) or (d4 == 0 and on(p1, q1, q2)):
                return True
    return False


@settings(max_examples=300, deadline=None, derandomize=True)
@given(st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=3, max_size=9))
def test_self_intersection_sweep_agrees_with_every_pair_exactly(points: list) -> None:
    distinct = all(points[k] != points[(k + 1) % len(points)] for k in range(len(points)))
    if not distinct or len(set(points)) < 3 or points[0] == points[-1]:
        return
    found = first_crossing(np.array(points, dtype=np.float64))
    assert (found is not None) == crossing_by_hand(points)
