"""``tolerance`` on bends is the distance to the exact torus (issue 18).

Every expectation is measured with tests/reference.py's closed-form torus distance over every
vertex, edge midpoint and face centroid of the built mesh, never with tubejoin's own measure.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import reference

import tubejoin
from tubejoin.geometry.arcs import CUBIC_ERROR, bend_pieces
from tubejoin.spec import parse_spec


def elbow(degrees: float, bend: float, radius: float, **extra) -> dict:
    """A joint turning ``degrees`` from +z toward +x about the centre (bend, 0, 0)."""
    theta = math.radians(degrees)
    return {
        "name": "elbow",
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": radius},
        "end": {
            "center": [bend * (1 - math.cos(theta)), 0, bend * math.sin(theta)],
            "direction": [-math.sin(theta), 0, -math.cos(theta)],
            "radius": radius,
        },
        "bias": {"kind": "arc"},
        **extra,
    }


def torus_error(built, degrees: float, bend: float, radius: float) -> float:
    points = reference.mesh_sample_points(built.vertices, built.faces)
    distance = reference.torus_distance(
        points, [bend, 0, 0], [0, 1, 0], [-1, 0, 0], bend, radius, degrees
    )
    return float(distance.max())


def test_the_cubic_error_constant_bounds_the_measured_error_up_to_a_quarter_turn() -> None:
    theta = np.radians([5.0, 30.0, 60.0, 90.0])
    measured = reference.cubic_arc_error(theta) / theta**6
    assert measured.max() <= CUBIC_ERROR
    assert measured.min() == pytest.approx(1 / (2**11 * 27), rel=1e-3)


@pytest.mark.parametrize("theta", [0.3, 1.0, math.pi / 2, math.pi])
@pytest.mark.parametrize("tolerance", [1e-2, 1e-4])
def test_bend_pieces_meet_the_error_and_one_fewer_would_not(theta, tolerance) -> None:
    radius = 50.0
    pieces = bend_pieces(theta, radius, tolerance)
    assert radius * reference.cubic_arc_error(theta / pieces)[0] <= tolerance
    if pieces > math.ceil(theta / (math.pi / 2) - 1e-9):
        assert radius * reference.cubic_arc_error(theta / (pieces - 1))[0] > tolerance * 0.5


@pytest.mark.parametrize("degrees", [10, 45, 90, 135, 180])
@pytest.mark.parametrize("tolerance", [0.1, 0.01, 0.001])
def test_a_bend_is_within_its_tolerance_of_the_exact_torus(degrees, tolerance) -> None:
    bend, radius = (40.0, 10.0) if tolerance >= 0.01 else (4.0, 1.0)
    built = tubejoin.build(
        parse_spec(elbow(degrees, bend, radius, tolerance=tolerance)), check_mesh=False
    )
    error = torus_error(built, degrees, bend, radius)
    assert error <= tolerance
    assert built.deviation.maximum == pytest.approx(error, rel=1e-3, abs=tolerance * 1e-3)
    assert error > 0.5 * tolerance  # not wastefully fine


def test_the_r40_elbow_meets_0_01_in_at_most_11400_triangles() -> None:
    built = tubejoin.build(parse_spec(elbow(90, 40.0, 10.0, tolerance=0.01)), check_mesh=False)
    assert len(built.faces) <= 11_400
    assert torus_error(built, 90, 40.0, 10.0) <= 0.01


def test_without_a_tolerance_a_bend_keeps_todays_pieces_and_its_floor() -> None:
    built = tubejoin.build(
        parse_spec(elbow(90, 40.0, 10.0, segments=256, samples=129)), check_mesh=False
    )
    assert built.layout.outer_pieces == ()  # one cubic per slice up to 90°, as before
    error = torus_error(built, 90, 40.0, 10.0)
    assert error == pytest.approx(50 * reference.cubic_arc_error(math.pi / 2)[0], rel=0.02)


def test_a_hollow_u_turn_is_within_its_tolerance_of_both_tori_and_its_rims() -> None:
    spec = elbow(180, 30.0, 10.0, wall=2, tolerance=0.02)
    built = tubejoin.build(parse_spec(spec))
    assert built.report.passed
    points = reference.mesh_sample_points(built.vertices, built.faces)
    walls = [
        reference.torus_distance(points, [30, 0, 0], [0, 1, 0], [-1, 0, 0], 30.0, r, 180)
        for r in (10.0, 8.0)
    ]
    rims = []
    for centre in ([0, 0, 0], [60, 0, 0]):  # annuli 8 ≤ ρ ≤ 10 in the plane z = 0
        q = points - np.array(centre, dtype=float)
        rho = np.hypot(q[:, 0], q[:, 1])
        rims.append(np.hypot(q[:, 2], np.maximum(np.maximum(rho - 10, 8 - rho), 0)))
    distance = np.min([*walls, *rims], axis=0)
    assert 0.01 < distance.max() <= 0.02
    assert built.deviation.maximum == pytest.approx(distance.max(), rel=1e-3)
    assert len(built.layout.inner_pieces) == len(built.layout.outer_pieces) > 2
