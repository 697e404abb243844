"""The ``arclength`` pairing's intended surface does not depend on the vertex counts: the point
at arc-length fraction s of one profile joins the point at fraction s of the other (issue 18).

Every ring of a transition is sampled at the union of the rings' own fractions (a fraction a
ring lacks on its own polygon's side), so the slices are one to one; here the mesh is measured
against the continuous surface written again in ``reference.py`` (arc length along a polyline,
the linear-bias hermite), never tubejoin's own.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import build_data
from reference import (
    circle_curve,
    distance_to_surface,
    mesh_sample_points,
    polyline_curve,
    straight_transition,
)

HALF, RADIUS, LENGTH = 60.0, 50.0, 150.0
SQUARE = polyline_curve([(HALF, 0), (HALF, HALF), (-HALF, HALF), (-HALF, -HALF), (HALF, -HALF)])
SURFACE = straight_transition(SQUARE, circle_curve(RADIUS), LENGTH)
"""The intended surface: the exact square into the exact circle."""


def regular_polygon(sides: int, radius: float) -> np.ndarray:
    angles = 2 * np.pi * np.arange(sides) / sides
    return radius * np.stack([np.cos(angles), np.sin(angles)], axis=1)


def between_rings(circle_vertices: int) -> object:
    """The surface between the square and the circle's own ring polygon (the mesh's rings)."""
    return straight_transition(
        SQUARE, polyline_curve(regular_polygon(circle_vertices, RADIUS)), LENGTH
    )


def square_to_round(**fields) -> dict:
    return {
        "start": {
            "center": [0, 0, 0],
            "direction": [0, 0, 1],
            "profile": {"shape": "rectangle", "width": 2 * HALF, "height": 2 * HALF},
        },
        "end": {"center": [0, 0, LENGTH], "direction": [0, 0, -1], "radius": RADIUS},
        **fields,
    }


def square_fraction(points: np.ndarray) -> np.ndarray:
    """Arc-length fraction from the seam (HALF, 0) of points on the square's boundary."""
    x, y = points[:, 0], points[:, 1]
    right, top, left = np.isclose(x, HALF), np.isclose(y, HALF), np.isclose(x, -HALF)
    bottom = np.where(right, 8 * HALF + y, 5 * HALF + x + HALF)
    along = np.where(
        right & (y >= 0),
        y,
        np.where(top, HALF + (HALF - x), np.where(left, 3 * HALF + (HALF - y), bottom)),
    )
    return np.mod(along / (8 * HALF), 1.0)


def circle_fraction(points: np.ndarray) -> np.ndarray:
    return np.mod(np.arctan2(points[:, 1], points[:, 0]) / (2 * np.pi), 1.0)


def polygon_fraction(points: np.ndarray, sides: int) -> np.ndarray:
    """Arc-length fraction from the seam of points on the regular ``sides``-gon of ``RADIUS``
    with a vertex on +x: the side a point is on, and how far along it."""
    corners = regular_polygon(sides, RADIUS)
    side = np.floor(circle_fraction(points) * sides + 1e-9).astype(int) % sides
    along = np.linalg.norm(points[:, :2] - corners[side], axis=1)
    length = np.linalg.norm(corners[1] - corners[0])
    return np.mod((side + along / length) / sides, 1.0)


def guesses(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return circle_fraction(points), points[:, 2] / LENGTH


def wall_faces(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    z = vertices[faces][:, :, 2]
    return faces[~((z == 0).all(axis=1) | (z == LENGTH).all(axis=1))]


def test_rings_of_different_counts_share_their_fractions_and_slices_follow_them() -> None:
    data = square_to_round(samples=12)
    data["start"]["segments"], data["end"]["segments"] = 50, 70
    joint = build_data(data)
    assert joint.report.passed, joint.report.failures
    vertices = joint.vertices
    start = vertices[vertices[:, 2] == 0]
    end = vertices[vertices[:, 2] == LENGTH]
    start_fractions = np.sort(square_fraction(start))
    end_fractions = np.sort(polygon_fraction(end, 70))
    # each ring keeps its own 50 or 70 vertices and takes the other's fractions: the union,
    # on its own polygon (the circle's ring still encloses the 70-gon's area)
    assert len(start) == len(end)
    assert 70 < len(start) <= 50 + 70 - 1  # the seam is shared
    assert np.abs(start_fractions - end_fractions).max() < 1e-9
    own_circle = np.arange(70) / 70
    assert np.abs(end_fractions[:, None] - own_circle[None, :]).min(axis=0).max() < 1e-12
    corners = np.array([1, 3, 5, 7]) / 8
    assert np.abs(start_fractions[:, None] - corners[None, :]).min(axis=0).max() < 1e-12
    ordered = end[np.argsort(circle_fraction(end))]
    x, y = ordered[:, 0], ordered[:, 1]
    area = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    assert area == pytest.approx(0.5 * 70 * RADIUS**2 * np.sin(2 * np.pi / 70), rel=1e-12)
    # every vertex (ring or slice) lies on the continuous surface between the two rings: slice
    # k is the hermite of the points at one fraction on both, not of a staircase's neighbours
    on_surface = distance_to_surface(between_rings(70), vertices, *guesses(vertices))
    assert on_surface.max() < 1e-9


@pytest.mark.parametrize("tolerance", [0.05, 0.01, 0.002])
def test_meshes_at_each_tolerance_lie_within_it_of_one_surface(tolerance: float) -> None:
    """Every vertex, edge midpoint and face centroid of the wall within ``tolerance`` of the
    count-independent surface, so two tolerances' meshes are within the sum of each other."""
    joint = build_data(square_to_round(tolerance=tolerance))
    assert joint.report.passed, joint.report.failures
    points = mesh_sample_points(joint.vertices, wall_faces(joint.vertices, joint.faces))
    distance = distance_to_surface(SURFACE, points, *guesses(points), iterations=5)
    assert distance.max() <= tolerance
    assert distance.max() > 0.5 * tolerance  # the counts are not wildly finer than needed
    # the reported deviation is measured against the same surface
    assert joint.deviation.maximum == pytest.approx(distance.max(), rel=1e-6)


def test_a_run_samples_every_ring_at_the_same_fractions() -> None:
    """A straight ``path`` square → circle → hexagon: one set of fractions for all three rings
    (a shared ring cannot differ between its two segments), and the first segment's vertices on
    the same continuous surface as the joint's."""
    square = {"shape": "rectangle", "width": 2 * HALF, "height": 2 * HALF}
    run = build_data(
        {
            "path": [
                {"center": [0, 0, 0], "tangent": [0, 0, 1], "profile": square},
                {"center": [0, 0, LENGTH], "tangent": [0, 0, 1], "radius": RADIUS},
                {
                    "center": [0, 0, 2 * LENGTH],
                    "tangent": [0, 0, 1],
                    "profile": {"shape": "polygon", "sides": 6, "radius": 40},
                },
            ],
            "segments": 40,
            "samples": 6,
        }
    )
    assert run.report.passed, run.report.failures
    vertices = run.vertices
    rings = [vertices[vertices[:, 2] == z] for z in (0, LENGTH, 2 * LENGTH)]
    fractions = [
        np.sort(square_fraction(rings[0])),
        np.sort(polygon_fraction(rings[1], 40)),
        np.sort(circle_fraction(rings[2])),  # not the hexagon's arc length: its seam and corners
    ]
    assert len(rings[0]) == len(rings[1]) == len(rings[2]) > 40
    assert np.abs(fractions[0] - fractions[1]).max() < 1e-9
    # the hexagon's corners (every sixth of a turn) are among its ring's vertices
    assert np.abs(fractions[2][:, None] - np.arange(6)[None, :] / 6).min(axis=0).max() < 1e-12
    first = vertices[vertices[:, 2] <= LENGTH]
    assert distance_to_surface(between_rings(40), first, *guesses(first)).max() < 1e-9
