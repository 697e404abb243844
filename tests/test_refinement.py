"""Tolerance refinement: a first estimate that misses is refined until the measured deviation
meets the tolerance (checked here against an independent surface), and a refinement that cannot
converge stops at the first round that does not improve."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import wall_probes
from reference import hermite, seam_start, tangents, transported_seam, unit

import tubejoin
import tubejoin.mesh.resolution as resolution
from tubejoin.errors import SpecError, TubejoinError
from tubejoin.spec import parse_spec

PAPER = {
    "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
    "end": {"center": [25, 0, 25], "direction": [-1, 0, 0], "radius": 10},
    "bias": {"kind": "exponential"},
}


def reference_surface(data: dict):
    """The continuous joint between two equal circles (identity pairing): ``surface(φ, t)``,
    the slice from angle φ on the start circle to φ on the end circle, at t; (k,) × (k,) →
    (k, 3)."""
    c0, c1 = np.array(data["start"]["center"], float), np.array(data["end"]["center"], float)
    t_s = unit(np.array(data["start"]["direction"], float))
    t_e = -unit(np.array(data["end"]["direction"], float))
    radius = data["start"]["radius"]
    u0, u1 = seam_start(data, t_s), transported_seam(data)
    v0, v1 = np.cross(t_s, u0), np.cross(t_e, u1)
    bias = dict(data.get("bias", {"kind": "linear"}))
    kind = bias.pop("kind")

    def surface(phi: np.ndarray, t: np.ndarray) -> np.ndarray:
        cos, sin = np.cos(phi)[:, None], np.sin(phi)[:, None]
        a = c0 + radius * (cos * u0 + sin * v0)
        b = c1 + radius * (cos * u1 + sin * v1)
        m0, m1 = tangents(kind, bias, a, b, t_s, t_e, radius)
        # the reference basis, one point per row: hermite of the unit controls gives the weights
        w = hermite(*np.eye(4), t)  # (k, 4): h00, h10, h01, h11
        return w[:, :1] * a + w[:, 1:2] * m0 + w[:, 2:3] * b + w[:, 3:] * m1

    return surface


def distance_to_surface(surface, points: np.ndarray) -> np.ndarray:
    """Upper bounds on each point's distance from ``surface``: the nearest of a coarse
    parameter grid, then of a fine grid around it (spacing 0.01 mm or finer)."""
    coarse_phi, coarse_t = np.meshgrid(
        2 * np.pi * np.arange(256) / 256, np.linspace(0, 1, 129), indexing="ij"
    )
    grid = surface(coarse_phi.ravel(), coarse_t.ravel())
    best = np.empty(len(points), dtype=np.int64)
    for chunk in np.array_split(np.arange(len(points)), max(1, len(points) // 64)):
        gap = np.linalg.norm(points[chunk, None, :] - grid[None], axis=2)
        best[chunk] = gap.argmin(axis=1)
    offsets = np.linspace(-2, 2, 33)
    d_phi, d_t = np.meshgrid(offsets * 2 * np.pi / 256, offsets / 128, indexing="ij")
    phi = coarse_phi.ravel()[best][:, None] + d_phi.ravel()[None]
    t = np.clip(coarse_t.ravel()[best][:, None] + d_t.ravel()[None], 0, 1)
    fine = surface(phi.ravel(), t.ravel()).reshape(len(points), -1, 3)
    return np.linalg.norm(fine - points[:, None, :], axis=2).min(axis=1)


def test_a_tolerance_missed_by_the_first_estimate_is_refined_until_met() -> None:
    tolerance = 0.5
    rounds: list[float] = []
    measure = resolution.deviation

    def counted(layout, **options):
        rounds.append(measure(layout, **options).maximum)
        return measure(layout, **options)

    spec = parse_spec({**PAPER, "tolerance": tolerance})
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(resolution, "deviation", counted)
        joint = tubejoin.build(spec, check_mesh=False)
    # the a-priori counts miss it (else this would not test the refinement), the next meet it
    assert len(rounds) == 2 and rounds[0] > tolerance >= rounds[1]
    layout = joint.layout
    assert (layout.start_segments, layout.samples) == (17, 10)
    # independently: the mesh's wall is within the tolerance of the continuous joint
    surface = reference_surface(PAPER)
    distance = distance_to_surface(surface, wall_probes(joint))
    assert distance.max() <= tolerance
    assert distance.max() == pytest.approx(joint.deviation.maximum, abs=0.02)
    # and the first estimate was not (so a resolver that skipped the measurement would fail)
    first = tubejoin.build(parse_spec({**PAPER, "segments": 15, "samples": 9}), check_mesh=False)
    assert distance_to_surface(surface, wall_probes(first)).max() > tolerance


SLIVER = {  # a triangle of 97 vertices lofted to a 3-point triangle: the fans keep 0.64
    "start": {
        "center": [0.0, 0.0, 0.0],
        "direction": [-0.472515, 0.398142, 0.786265],
        "profile": {
            "shape": "points",
            "points": [[15.7751, 0], [-7.88755, 12.62008], [-7.88755, -12.62008]],
        },
        "segments": 97,
    },
    "end": {
        "center": [-16.705665, 42.134077, 25.611982],
        "direction": [0.300003, 0.881556, 0.364496],
        "profile": {
            "shape": "points",
            "points": [[29.81266, 0], [-14.90633, 23.85013], [-14.90633, -23.85013]],
        },
        "segments": 3,
    },
    "keys": [[7, 0], [14, 0], [46, 1], [57, 1]],
    "tolerance": 0.125437,
    "twist": 675.495,
}


def test_a_refinement_that_cannot_converge_stops_when_a_round_does_not_improve() -> None:
    rounds: list[tuple[int, float]] = []
    measure = resolution.deviation

    def counted(layout, **options):
        found = measure(layout, **options)
        rounds.append((layout.samples, found.maximum))
        return found

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(resolution, "deviation", counted)
        with pytest.raises(SpecError) as caught:
            tubejoin.build(parse_spec(SLIVER))
    error = caught.value
    assert isinstance(error, TubejoinError) and error.field == "tolerance"
    # only samples is free; the segments were given: the deviation stays inside the fans
    assert [samples for samples, _ in rounds] == [34, 85, 201]
    assert rounds[2][1] >= rounds[1][1] > SLIVER["tolerance"]
    reached = f"{rounds[1][1]:.4g}"
    assert error.message == (
        f"0.125437 cannot be met: the deviation reached {reached} with 97 and 3 segments × 85 "
        "samples and 97 and 3 segments × 201 samples did not lower it; give a larger "
        "tolerance or other counts"
    )
    assert "\n" not in str(error) and math.isclose(float(reached), 0.6434, abs_tol=1e-4)


def test_a_round_that_rises_before_the_tolerance_is_met_does_not_stop_it() -> None:
    # a circle to a sharp 80 × 164 rectangle, normal pairing: the second round's staircase is
    # worse than the first, the third meets the tolerance
    data = {
        "start": {
            "center": [0, 0, 0],
            "direction": [-0.417106, -0.209683, -0.884339],
            "radius": 25.9135,
        },
        "end": {
            "center": [-53.913806, -81.737817, -29.344548],
            "direction": [0.259623, 0.816293, -0.516005],
            "profile": {"shape": "rectangle", "width": 80.1668, "height": 164.37809},
        },
        "pairing": "normal",
        "tolerance": 5.0,
    }
    rounds: list[float] = []
    measure = resolution.deviation

    def counted(layout, **options):
        found = measure(layout, **options)
        rounds.append(found.maximum)
        return found

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(resolution, "deviation", counted)
        joint = tubejoin.build(parse_spec(data), check_mesh=False)
    assert len(rounds) == 3 and rounds[1] > rounds[0] > 5.0 >= rounds[2]
    assert joint.deviation.maximum == rounds[2]
