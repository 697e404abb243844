"""Every sample builds, passes its check and has the volume an independent method expects."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import JOINT_SAMPLES, SAMPLES, SPEC_SAMPLES, build_data, sample_data, with_changes
from independent import verdict
from reference import (
    arclength_curve,
    circle_curve,
    ellipse_points,
    joint_volume,
    polygon_factor,
    polyline_curve,
    section_volume,
    square_to_circle_curves,
)

import tubejoin

EXPECTED_SAMPLES = {
    "elbow",
    "arc-elbow",
    "s-offset",
    "reducer",
    "hollow-elbow",
    "u-turn",
    "skew",
    "paper-linear",
    "paper-exponential",
    *(
        "square-to-round",
        "oval-to-round",
        "hex-to-round",
        "lowpoly-16-24",
        "adapter-32-25",
    ),
    *("vacuum-35-to-32", "hose-barb-19", "pvc-socket-reducer"),
}


def polygon(sides: int, radius: float) -> np.ndarray:
    angles = 2 * np.pi * np.arange(sides) / sides
    return radius * np.stack([np.cos(angles), np.sin(angles)], axis=1)


SECTION_SAMPLES = {
    # name: (the continuous joint's volume by an independent construction, relative tolerance)
    "square-to-round": (
        lambda d: (
            section_volume(d, *square_to_circle_curves(60, 50))
            - section_volume(d, *square_to_circle_curves(58.5, 48.5))
        ),
        1e-3,
    ),
    "oval-to-round": (
        lambda d: section_volume(d, arclength_curve(ellipse_points(60, 30)), circle_curve(20)),
        2e-3,
    ),
    "hex-to-round": (
        lambda d: section_volume(d, polyline_curve(polygon(6, 12)), circle_curve(10)),
        2e-3,
    ),
    "lowpoly-16-24": (
        lambda d: section_volume(
            d, polyline_curve(polygon(16, 10)), polyline_curve(polygon(24, 10))
        ),
        4e-3,
    ),
    "adapter-32-25": (
        lambda d: (
            section_volume(d, circle_curve(16), circle_curve(12.5))
            - section_volume(d, circle_curve(14), circle_curve(9.5))
        ),
        1e-3,
    ),
}
"""Samples whose ends are not two equal circles. The tolerance covers the mesh's inscribed
polygons (a 96-gon has 0.07% less area than its circle) and the staircase's discrete pairing;
the lowpoly rings are their own polygons, paired vertex to vertex rather than at equal
fractions."""
FITTED_SAMPLES = {
    p.stem
    for p in JOINT_SAMPLES
    if {"fit"} & {*sample_data(p.stem)["start"], *sample_data(p.stem)["end"]}
}
"""Adapters with fitted ends, whose volume test_adapters.py measures (transition + sleeves)."""
CIRCLE_SAMPLES = [
    p for p in JOINT_SAMPLES if p.stem not in SECTION_SAMPLES and p.stem not in FITTED_SAMPLES
]
ROUND_ENDED_SAMPLES = [
    p
    for p in JOINT_SAMPLES
    if not {"profile", "segments", "fit"}
    & {*sample_data(p.stem)["start"], *sample_data(p.stem)["end"]}
]
"""Joint samples with a circle at both ends: their mesh is the reference's own polyhedron."""

RUNS, BATCH = "test_runs.py::test_", "test_batch.py::test_"
BLENDS = "test_blends.py::test_"
OTHER_SAMPLES = {
    # every sample that is not a joint, and the test asserting its volume and genus against an
    # independent expectation (continuous volumes, manifold3d unions of primitives)
    "pipe-run.yaml": RUNS + "pipe_run_sample_volume_is_cylinders_torus_sections_and_the_reducer",
    "handrail.yaml": RUNS + "handrail_sample_is_two_straights_and_two_half_turns",
    "tee.yaml": RUNS + "samples_of_fittings_match_manifold3d_unions",
    "reducing-tee.yaml": RUNS + "samples_of_fittings_match_manifold3d_unions",
    "cross.yaml": RUNS + "samples_of_fittings_match_manifold3d_unions",
    "wye-45.yaml": RUNS + "samples_of_fittings_match_manifold3d_unions",
    "batch.yaml": BATCH + "sample_fittings_file",
    "aquarium-6mm-tee.yaml": "test_adapters.py::"
    "test_aquarium_tee_sample_matches_a_manifold3d_union_of_revolved_profiles",
    "tee-blended.yaml": BLENDS
    + "blended_samples_lie_between_the_manifold3d_union_and_the_swept_balls",
    "handrail-post.yaml": BLENDS
    + "handrail_post_sample_adds_at_most_the_swept_balls_to_its_sharp_union",
    "wye-blended.yaml": BLENDS
    + "blended_samples_lie_between_the_manifold3d_union_and_the_swept_balls",
    "stubs.ply": "test_samples.py::"
    "test_stubs_sample_bridges_to_two_prisms_and_the_reference_elbow",
}


def test_the_sample_set_is_complete() -> None:
    assert {p.stem for p in SPEC_SAMPLES} >= EXPECTED_SAMPLES


def test_every_sample_file_has_a_test_of_its_volume_and_genus() -> None:
    from test_adapters import FITTED_SAMPLES as MEASURED

    assert set(MEASURED) == FITTED_SAMPLES
    joints = {p.name for p in JOINT_SAMPLES}
    assert {p.name for p in SAMPLES.iterdir()} - joints == set(OTHER_SAMPLES)
    assert not joints & set(OTHER_SAMPLES)
    for test in set(OTHER_SAMPLES.values()):
        module, name = test.split("::")
        assert f"def {name}(" in (Path(__file__).parent / module).read_text(), test


def _radius(end: dict) -> float:
    return end["radius"] if "radius" in end else end["diameter"] / 2


@pytest.mark.parametrize("path", ROUND_ENDED_SAMPLES, ids=lambda p: p.stem)
def test_round_ended_sample_is_the_reference_polyhedron(path: Path) -> None:
    """The mesh of two circles is the reference's grid of ``segments × samples`` points of the
    slice hermites (:func:`reference.section_volume` with the spec's own counts), to float32."""
    data = yaml.safe_load(path.read_text())
    joint = tubejoin.build(tubejoin.load_spec(path))
    n, s = data["segments"], data["samples"]
    start, end = data["start"], data["end"]
    mean = (_radius(start) + _radius(end)) / 2  # the inner surface keeps the outer's bias

    def solid(r0: float, r1: float) -> float:
        return section_volume(
            data, circle_curve(r0), circle_curve(r1), m=n, steps=s, mean_radius=mean
        )

    expected = solid(_radius(start), _radius(end))
    hollow = "wall" in data or "wall" in start
    if hollow:
        walls = [end_data.get("wall", data.get("wall")) for end_data in (start, end)]
        expected -= solid(_radius(start) - walls[0], _radius(end) - walls[1])
    assert joint.report.volume == pytest.approx(expected, rel=1e-6)
    truth = verdict(joint.vertices, joint.faces, genus=1 if hollow else 0, intersections=False)
    assert truth.valid, truth.problems
    assert (joint.report.genus, joint.report.bodies) == (truth.genus, 1)
    assert truth.volume == pytest.approx(expected, rel=1e-6)


def test_stubs_sample_bridges_to_two_prisms_and_the_reference_elbow(tmp_path: Path) -> None:
    """samples/stubs.ply: two closed 32-gon stubs of radius 10 and length 30, open at the elbow's
    ends; bridged with 24 rows, the result is the two prisms plus the reference polyhedron of the
    elbow between their rings (its flat caps are the prisms' open ends, so they cancel)."""
    import json

    import trimesh
    from click.testing import CliRunner

    from tubejoin.cli import main

    out = tmp_path / "bridged.ply"
    command = ["bridge", str(SAMPLES / "stubs.ply"), "-o", str(out), "--samples", "24", "--json"]
    result = CliRunner().invoke(main, command)
    assert result.exit_code == 0, result.output
    report = json.loads(result.output)
    elbow = {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
        "end": {"center": [40, 0, 40], "direction": [-1, 0, 0], "radius": 10},
    }
    prism = 0.5 * 32 * 10**2 * math.sin(2 * math.pi / 32) * 30
    ring = circle_curve(10)
    expected = 2 * prism + section_volume(elbow, ring, ring, m=32, steps=24)
    written = trimesh.load(out, process=False)
    assert written.volume == pytest.approx(expected, rel=1e-9)
    assert report["volume"] == pytest.approx(expected, rel=1e-9)
    truth = verdict(written.vertices, written.faces, genus=0)
    assert truth.valid, truth.problems
    assert (report["genus"], report["bodies"]) == (0, 1)


@pytest.mark.parametrize("name", sorted(SECTION_SAMPLES))
def test_section_sample_builds_and_matches_its_continuous_volume(name: str) -> None:
    data = sample_data(name)
    joint = tubejoin.build(tubejoin.load_spec(SAMPLES / f"{name}.yaml"))
    report = joint.report
    assert report.passed, report.failures
    assert report.status == "NoError" and report.bodies == 1
    hollow = "wall" in data or "wall" in data["start"]
    assert report.genus == (1 if hollow else 0)
    expected, tolerance = SECTION_SAMPLES[name]
    assert report.volume == pytest.approx(expected(data), rel=tolerance)


@pytest.mark.parametrize("path", CIRCLE_SAMPLES, ids=lambda p: p.stem)
def test_sample_builds_and_matches_the_continuous_volume(path: Path) -> None:
    data = yaml.safe_load(path.read_text())
    joint = tubejoin.build(tubejoin.load_spec(path))
    report = joint.report
    assert report.passed, report.failures
    assert report.status == "NoError"
    assert report.bodies == 1
    assert report.genus == (1 if "wall" in data else 0)
    # the continuous surface's volume (divergence theorem, independent re-statement of the
    # method), shrunk by the inscribed polygon's share of the circle
    expected = joint_volume(data) * polygon_factor(data.get("segments", 64))
    assert report.volume == pytest.approx(expected, rel=3e-3)


def test_arc_elbow_is_a_torus_section() -> None:
    # bend radius R = 40, tube radius r = 10: V = π r² · (π/2) · R, within 0.1% when fine
    joint = build_data(sample_data("arc-elbow"), segments=512, samples=256)
    torus = math.pi * 10**2 * (math.pi / 2) * 40
    assert joint.report.volume == pytest.approx(torus, rel=1e-3)
    # ... and every ring vertex of every sample lies on that torus
    grid = joint.vertices[: 512 * 256].reshape(256, 512, 3)
    axis_distance = np.hypot(grid[..., 0] - 40, grid[..., 2])
    tube_distance = np.hypot(axis_distance - 40, grid[..., 1])
    # a cubic arc's radius is off by at most 0.027%; the outermost slice has radius 50
    assert np.max(np.abs(tube_distance - 10)) < 2.75e-4 * 50


def test_hollow_arc_elbow_with_sleeves_has_the_annular_torus_volume() -> None:
    joint = build_data(sample_data("hollow-elbow"), segments=512, samples=256)
    annulus = math.pi * (10**2 - 8**2)
    expected = annulus * (math.pi / 2) * 40 + annulus * (10 + 10)
    assert joint.report.volume == pytest.approx(expected, rel=1e-3)
    assert joint.report.genus == 1


def test_straight_reducer_matches_its_frustum_sum_and_its_hermite_profile() -> None:
    data = sample_data("reducer")
    joint = tubejoin.build(
        tubejoin.load_spec(Path(__file__).parent.parent / "samples/reducer.yaml")
    )
    n, s = data["segments"], data["samples"]
    r0, r1, length = 10.0, 5.0, 30.0
    d = math.hypot(length, r0 - r1)  # every slice has the same length: linear bias β = d
    t = np.linspace(0, 1, s)
    radius = (2 * t**3 - 3 * t**2 + 1) * r0 + (-2 * t**3 + 3 * t**2) * r1
    height = d * (2 * t**3 - 3 * t**2 + t) + length * (3 * t**2 - 2 * t**3)
    # exact for the mesh: the rings are similar coaxial polygons, so each band is a frustum
    area = 0.5 * n * math.sin(2 * math.pi / n) * radius**2
    frustums = np.diff(height) / 3 * (area[:-1] + area[1:] + np.sqrt(area[:-1] * area[1:]))
    assert joint.report.volume == pytest.approx(frustums.sum(), rel=1e-7)  # float32-checked
    # the continuous profile: V = ∫ π ρ(t)² z'(t) dt (Gauss–Legendre is exact for polynomials)
    nodes, weights = np.polynomial.legendre.leggauss(12)
    tt = (nodes + 1) / 2
    rho = (2 * tt**3 - 3 * tt**2 + 1) * r0 + (-2 * tt**3 + 3 * tt**2) * r1
    dz = d * (6 * tt**2 - 6 * tt + 1) + length * (6 * tt - 6 * tt**2)
    profile = float(np.sum(weights / 2 * math.pi * rho**2 * dz))
    assert joint.report.volume == pytest.approx(profile * polygon_factor(n), rel=2e-3)


@pytest.mark.parametrize("kind", ["linear", "exponential", "arc", "constant", "catmull-rom"])
def test_each_bias_rule_gives_the_volume_of_its_own_formula(kind: str) -> None:
    bias = {"kind": kind, **({"length": 45.0} if kind == "constant" else {})}
    data = with_changes(sample_data("elbow"), bias=bias, segments=128, samples=64)
    joint = build_data(data)
    expected = joint_volume(data) * polygon_factor(128)
    assert joint.report.volume == pytest.approx(expected, rel=1e-3)


def test_bias_rules_give_measurably_different_elbows() -> None:
    volumes = {
        kind: build_data(sample_data("elbow"), bias={"kind": kind}).report.volume
        for kind in ("linear", "exponential", "arc", "catmull-rom")
    }
    values = sorted(volumes.values())
    assert min(b / a - 1 for a, b in itertools.pairwise(values)) > 0.01


def test_stubs_add_straight_sleeves() -> None:
    data = sample_data("elbow")
    plain = build_data(data).report.volume
    data["start"]["extend"], data["end"]["extend"] = 12.0, 5.0
    sleeved = build_data(data)
    polygon = 0.5 * 64 * math.sin(2 * math.pi / 64) * 10**2
    assert sleeved.report.volume - plain == pytest.approx(
        polygon * 17, rel=1e-6
    )  # float32-checked
    grid = sleeved.vertices[: 64 * 34].reshape(34, 64, 3)
    np.testing.assert_allclose(grid[0, :, 2], -12.0)  # start sleeve continues behind along -z
    np.testing.assert_allclose(grid[-1, :, 0], 45.0)  # end sleeve continues along +x


def test_reversed_end_direction_folds_the_joint() -> None:
    # the paper's printed sign (the end tube's outward axis as the tangent) makes the slices
    # arrive backwards: the joint is no longer the elbow the spec describes
    data = sample_data("elbow")
    good = build_data(data).report.volume
    data["end"]["direction"] = [1, 0, 0]
    data["end"]["center"] = [40, 0, 40]
    folded = build_data(data)
    assert not folded.report.passed
    failures = " ".join(folded.report.failures)
    expected = ("self-intersection", "inside out", "outside the volume band 0.5")
    assert any(reason in failures for reason in expected)
    assert "hint: end.direction points away from the start ring" in failures
    assert abs(folded.report.volume / good - 1) > 0.05
