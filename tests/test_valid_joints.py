"""Valid joints that were refused: ellipse walls thicker than the smallest curvature radius, sharp
rectangles with one vertex per corner, and sheared joints outside the old volume estimate."""

from __future__ import annotations

import math

import numpy as np
import pytest
from manifold3d import CrossSection, JoinType

import tubejoin
from tubejoin.geometry import profiles
from tubejoin.geometry.profiles import ProfileError, make_profile, sample
from tubejoin.spec import parse_spec


def dense_ellipse(width: float, height: float, count: int = 20000) -> np.ndarray:
    t = np.linspace(0.0, 2.0 * math.pi, count, endpoint=False)
    return np.stack([width / 2 * np.cos(t), height / 2 * np.sin(t)], axis=1)


def distance_to_polygon(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    a, b = polygon, np.roll(polygon, -1, axis=0)
    edge = b - a
    out = np.empty(len(points))
    for k, p in enumerate(points):
        t = np.clip(np.sum((p - a) * edge, axis=1) / np.sum(edge * edge, axis=1), 0, 1)
        out[k] = np.linalg.norm(p - a - t[:, None] * edge, axis=1).min()
    return out


# --- ellipse walls thicker than the smallest curvature radius -----------------------------------


@pytest.mark.parametrize(
    ("width", "height", "wall"), [(40, 10, 1.3), (10, 40, 1.3), (40, 10, 4.5), (30, 12, 3.0)]
)
def test_an_ellipse_offset_past_its_curvature_is_the_rounded_offset(
    width: float, height: float, wall: float
) -> None:
    assert wall > min(width, height) ** 2 / 4 / (max(width, height) / 2)  # past the curvature
    inner = profiles.offset(make_profile("ellipse", {"width": width, "height": height}), wall)
    # independently: manifold3d's inward offset of a dense ellipse polygon (round joins)
    reference = CrossSection([dense_ellipse(width, height).tolist()]).offset(
        -wall, JoinType.Round, 2.0, 2000
    )
    assert reference.num_contour() == 1
    assert inner.area() == pytest.approx(reference.area(), rel=1e-6)
    low, high = np.array(reference.bounds()).reshape(2, 2)
    points = sample(inner, 96)
    np.testing.assert_allclose(points.min(axis=0), low, atol=1e-5)
    np.testing.assert_allclose(points.max(axis=0), high, atol=1e-5)
    # every vertex (the two corners included) is exactly the wall from the outside
    distance = distance_to_polygon(points, dense_ellipse(width, height))
    np.testing.assert_allclose(distance, wall, atol=1e-5)
    assert abs(points[0, 1]) < 1e-12 * width and points[0, 0] > 0  # the seam on the +u ray
    assert profiles.corner_count(inner) == 2
    assert polygon_area(sample(inner, 4000)) == pytest.approx(inner.area(), rel=1e-5)


def polygon_area(points: np.ndarray) -> float:
    x, y = points[:, 0], points[:, 1]
    return float(0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def test_the_issues_ellipse_bore_is_37_4_by_7_4() -> None:
    inner = profiles.offset(make_profile("ellipse", {"width": 40, "height": 10}), 1.3)
    extent = np.ptp(sample(inner, 200), axis=0)
    # the corners where the parallel curve's branches cross: sin²τ = (w²a²/b² − b²)/(a² − b²)
    a, b, w = 20.0, 5.0, 1.3
    tau = math.asin(math.sqrt((w * w * a * a / (b * b) - b * b) / (a * a - b * b)))
    assert extent[0] == pytest.approx(2 * math.cos(tau) * (a * a - b * b) / a, rel=1e-12)
    assert extent[0] == pytest.approx(37.4, abs=0.01) and extent[1] == pytest.approx(7.4)


def test_an_ellipse_wall_refused_only_when_nothing_is_left() -> None:
    ellipse = make_profile("ellipse", {"width": 40, "height": 10})
    assert profiles.offset(ellipse, 4.99).area() > 0
    with pytest.raises(ProfileError, match=r"^wall: 5 leaves no inside: .* semi-axis is 5$"):
        profiles.offset(ellipse, 5.0)


def test_a_hollow_ellipse_pipe_with_the_thick_wall_builds() -> None:
    end = {"profile": {"shape": "ellipse", "width": 40, "height": 10}}
    spec = parse_spec(
        {
            "start": {"center": [0, 0, 0], "direction": [0, 0, 1], **end},
            "end": {"center": [0, 0, 30], "direction": [0, 0, -1], **end},
            "wall": 1.3,
            "segments": 200,
            "samples": 2,
        }
    )
    joint = tubejoin.build(spec)
    assert joint.report.passed, joint.report.failures
    reference = CrossSection([dense_ellipse(40, 10).tolist()]).offset(
        -1.3, JoinType.Round, 2.0, 2000
    )
    expected = (math.pi * 20 * 5 - reference.area()) * 30  # the wall's cross-section × length
    assert joint.report.volume == pytest.approx(expected, rel=2e-3)


CHAMFERED = [[0, 0], [10, 0], [10, 8], [9, 9], [0, 9]]  # a rectangle with one corner cut off


@pytest.mark.parametrize("first", range(5))
@pytest.mark.parametrize("wall", [1.0, 2.0, 3.0])
def test_a_points_offset_drops_the_edges_the_wall_uses_up(first: int, wall: float) -> None:
    # the 1.41-long chamfer is used up at a wall of 1/(2 − √2) = 1.71: beyond it the inner
    # profile is the rectangle the other four sides leave, as manifold3d's mitred offset says
    given = CHAMFERED[first:] + CHAMFERED[:first]
    inner = profiles.offset(make_profile("points", {"points": given}), wall)
    reference = CrossSection([given]).offset(-wall, JoinType.Miter, 100.0)
    assert reference.num_contour() == 1
    # manifold3d rounds its offsets to its own precision (3.1: about 2e-11 of the area)
    assert inner.area() == pytest.approx(reference.area(), rel=1e-9)
    assert len(inner.points) == (5 if wall < 1 / (2 - math.sqrt(2)) else 4)
    low, high = np.array(reference.bounds()).reshape(2, 2)
    np.testing.assert_allclose(np.min(inner.points, axis=0), low, atol=1e-9)
    np.testing.assert_allclose(np.max(inner.points, axis=0), high, atol=1e-9)


def test_a_chamfered_duct_with_the_thick_wall_builds() -> None:
    end = {"profile": {"shape": "points", "points": CHAMFERED}}
    spec = parse_spec(
        {
            "start": {"center": [0, 0, 0], "direction": [0, 0, 1], **end},
            "end": {"center": [0, 0, 20], "direction": [0, 0, -1], **end},
            "wall": 2.0,
            "segments": 5,
            "samples": 2,
        }
    )
    joint = tubejoin.build(spec)
    assert joint.report.passed, joint.report.failures
    assert joint.report.volume == pytest.approx((10 * 9 - 0.5 - 6 * 5) * 20, rel=1e-9)


# --- a sharp rectangle with one vertex per corner ----------------------------------------------


def test_a_sharp_rectangle_takes_as_many_segments_as_corners() -> None:
    rectangle = make_profile("rectangle", {"width": 30, "height": 20})
    assert profiles.minimum_segments(rectangle) == 4
    points = sample(rectangle, 4)
    assert points.tolist() == [[15, 10], [-15, 10], [-15, -10], [15, -10]]
    assert sample(rectangle, 5)[0].tolist() == [15, 0]  # with room, the seam point comes back
    with pytest.raises(ProfileError, match=r"^segments: 3 is fewer than the 4 vertices a "):
        sample(rectangle, 3)


def test_a_four_segment_square_duct_builds_with_its_exact_volume() -> None:
    end = {"profile": {"shape": "rectangle", "width": 30, "height": 20}}
    spec = parse_spec(
        {
            "start": {"center": [0, 0, 0], "direction": [0, 0, 1], **end},
            "end": {"center": [0, 0, 25], "direction": [0, 0, -1], **end},
            "segments": 4,
            "samples": 3,
        }
    )
    joint = tubejoin.build(spec)
    assert joint.report.passed, joint.report.failures
    assert len(joint.vertices) == 12
    assert joint.report.volume == pytest.approx(30 * 20 * 25, rel=1e-6)


# --- the volume band: the section's area times the centre's advance along its normal ------------


def regular_polygon_area(sides: int, radius: float) -> float:
    return 0.5 * sides * radius**2 * math.sin(2 * math.pi / sides)


def test_a_sheared_s_offset_is_its_ring_area_times_its_rise() -> None:
    # two r 10 circles 40 apart sideways and 15 along z: every ring is horizontal, so the solid
    # is a sheared prism, volume = the 16-gon's area × 15 (the old estimate, area × the centre
    # curve's length, put it at 0.32 of that and refused it)
    spec = parse_spec(
        {
            "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
            "end": {"center": [40, 0, 15], "direction": [0, 0, -1], "radius": 10},
            "segments": 16,
            "samples": 2,
        }
    )
    joint = tubejoin.build(spec)
    exact = regular_polygon_area(16, 10) * 15
    assert joint.report.passed, joint.report.failures
    assert joint.report.volume == pytest.approx(exact, rel=1e-6)
    assert joint.report.expected_volume == pytest.approx(exact, rel=1e-4)


def test_a_tilted_shear_keeps_its_estimate() -> None:
    # ends tilted by 30° about y and moved sideways: the rings stay parallel planes, so the
    # volume is the ring area times the distance between the planes along their normal
    normal = [math.sin(math.pi / 6), 0, math.cos(math.pi / 6)]
    end = [30.0, 12.0, 20.0]
    spec = parse_spec(
        {
            "start": {"center": [0, 0, 0], "direction": normal, "radius": 8},
            "end": {"center": end, "direction": [-x for x in normal], "radius": 8},
            "segments": 24,
            "samples": 2,
        }
    )
    joint = tubejoin.build(spec)
    exact = regular_polygon_area(24, 8) * float(np.dot(end, normal))
    assert joint.report.passed, joint.report.failures
    assert joint.report.volume == pytest.approx(exact, rel=1e-6)
    assert joint.report.expected_volume == pytest.approx(exact, rel=1e-4)


def test_a_two_row_elbow_is_estimated_along_its_chord() -> None:
    # samples: 2 lofts straight from ring to ring, whatever the centre curve does: the estimate
    # follows the rows (the old one, along the bulging curve, put this valid mesh at 0.21)
    spec = parse_spec(
        {
            "start": {
                "center": [-51.801732, -99.87261, -61.908416],
                "direction": [-0.363561, -0.905979, 0.216853],
                "radius": 23.2904,
                "segments": 4,
            },
            "end": {
                "center": [-181.429445, -95.314351, -106.55555],
                "direction": [0.095446, -0.92212, 0.374947],
                "radius": 18.349695,
                "segments": 64,
            },
            "samples": 2,
            "wall": 1.83497,
        }
    )
    joint = tubejoin.build(spec)
    assert joint.report.passed, joint.report.failures
    assert joint.report.volume / joint.report.expected_volume == pytest.approx(1.0, abs=0.06)
