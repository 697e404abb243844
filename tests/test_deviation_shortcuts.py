"""The two shortcuts of the deviation measurement give what measuring every point gives: the
bounded refinement (:func:`tubejoin.geometry.tolerance.largest_distances`) and the closed-form
torus distance of a bend (:func:`tubejoin.geometry.arcs.torus_distance`)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import reference
from conftest import sample_data, with_changes

import tubejoin
from tubejoin.geometry.arcs import torus_distance
from tubejoin.geometry.tolerance import largest_distances, surface_distance
from tubejoin.mesh import deviation
from tubejoin.spec import parse_spec


def _built(name: str, **changes: float) -> tubejoin.Joint:
    data = with_changes(sample_data(name), **changes)
    return tubejoin.build(parse_spec(data), check_mesh=False)


@pytest.mark.parametrize("name", ["square-to-round", "elbow", "arc-elbow"])
def test_bounded_refinement_gives_the_maxima_of_every_point_refined(name: str) -> None:
    segment = _built(name).layout.outer
    grid = segment.grid  # (rows, slices, 3)
    rows, slices = grid.shape[:2]
    rng = np.random.default_rng(7)
    r, k = np.meshgrid(np.arange(rows - 1), np.arange(slices), indexing="ij")
    r, k = r.ravel(), k.ravel()
    # quad centres, a little off the mesh: the guesses are the quads' own parameters
    points = (grid[r, k] + grid[r + 1, (k + 1) % slices]) / 2
    points = points + rng.normal(scale=0.01, size=points.shape)
    guesses = np.stack([(k + 0.5) / slices, (r + 0.5) / (rows - 1)], axis=1)
    groups = np.stack([np.ones(len(r), bool), r == 0, rng.random(len(r)) < 0.3, k % 7 == 0])
    surface = deviation.segment_surface(segment)
    every = surface_distance(points, guesses, surface, iterations=8)
    largest = largest_distances(points, guesses, surface, groups, iterations=8, chunk=64)
    assert largest == pytest.approx([every[g].max() for g in groups], rel=1e-12)


def test_torus_distance_is_the_reference_torus_section_distance() -> None:
    rng = np.random.default_rng(3)
    start, tangent, toward = np.array([1.0, 2, 3]), np.array([0.0, 0, 1]), np.array([1.0, 0, 0])
    bend, tube, degrees = 40.0, 10.0, 135.0
    points = start + rng.uniform(-60, 100, size=(4000, 3))
    ours = torus_distance(points, start, tangent, toward, bend, math.radians(degrees), tube)
    axis = np.cross(tangent, toward)
    exact = reference.torus_distance(
        points, start + bend * toward, axis, -toward, bend, tube, degrees, ends=False
    )
    assert ours == pytest.approx(exact, rel=1e-9, abs=1e-9)


def test_a_bend_measured_in_closed_form_is_the_gauss_newton_measurement(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    tube = _built("arc-elbow", wall=2.0).layout.tube  # both walls tori
    segments = [*tube.outer, *tube.inner]
    assert all(deviation.segment_torus(s) is not None for s in segments)
    closed = [deviation.segment_deviation(s) for s in segments]
    monkeypatch.setattr(deviation, "segment_torus", lambda segment: None)
    iterated = [deviation.segment_deviation(s, iterations=12) for s in segments]
    for ours, theirs in zip(closed, iterated, strict=True):
        assert ours.maximum == pytest.approx(theirs.maximum, rel=1e-6)
        assert ours.start_ring == pytest.approx(theirs.start_ring, rel=1e-6)
        assert ours.along == pytest.approx(theirs.along, rel=1e-6, abs=1e-12)
