"""Runs and branches (issue 10): paths, turtle steps, closed loops, arcs split past 90°, parts.

Expectations are computed independently: exact torus and cylinder volumes, the centripetal
Catmull–Rom formula written out, manifold3d primitives (``Manifold.cylinder``, ``revolve``) and
their unions.
"""

from __future__ import annotations

import json
import math
import re
from typing import Any

import manifold3d
import numpy as np
import pytest
from conftest import build_data, sample_data
from reference import bend_between, cylinder_between, polygon_factor

import tubejoin
from tubejoin.errors import SpecError
from tubejoin.spec import parse_spec

R10 = {"radius": 10}


def build(data: dict[str, Any], **options: Any) -> Any:
    return tubejoin.build(parse_spec(data, default_name="test"), **options)


def run_rows(run: Any) -> np.ndarray:
    """The rows of an open solid run's single surface, ``(rows, N, 3)``."""
    segments = run.spec.segments
    return run.vertices[: run.chain.rows * segments].reshape(-1, segments, 3)


# --- path ---------------------------------------------------------------------------------


@pytest.mark.parametrize("bias", ["linear", "arc", {"kind": "exponential", "power": 1.5}])
def test_a_two_port_path_is_the_joint_with_end_direction_negated(bias: Any) -> None:
    joint = build_data(sample_data("elbow"), bias=bias)
    start, end = joint.spec.start, joint.spec.end
    run = build(
        {
            "path": [
                {"center": list(start.center), "tangent": list(start.direction), **R10},
                {"center": list(end.center), "tangent": [-c for c in end.direction], **R10},
            ],
            "segments": joint.spec.segments,
            "samples": joint.spec.samples,
            "bias": bias,
        }
    )
    assert run.vertices.shape == joint.vertices.shape
    np.testing.assert_allclose(run.vertices, joint.vertices, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(run.faces, joint.faces)


FOUR_PORTS = {
    "path": [
        {"center": [0, 0, 0], "tangent": [0, 0, 1], **R10},
        {"center": [0, 0, 60], **R10},
        {"center": [40, 10, 100], **R10},
        {"center": [100, 0, 110], "tangent": [1, 0, 0], "radius": 8},
    ],
    "segments": 48,
    "samples": 24,
}


def centripetal(p0: np.ndarray, p1: np.ndarray, p2: np.ndarray) -> np.ndarray:
    """Yuksel et al. 2011, written out: the tangent direction at p1."""
    d0, d1 = np.linalg.norm(p1 - p0) ** 0.5, np.linalg.norm(p2 - p1) ** 0.5
    m = (p1 - p0) / d0 - (p2 - p0) / (d0 + d1) + (p2 - p1) / d1
    return m / np.linalg.norm(m)


def test_a_four_port_run_passes_through_every_ring_with_g1_slices() -> None:
    run = build(FOUR_PORTS)
    assert run.report.passed, run.report.failures
    assert (run.report.genus, run.report.bodies) == (0, 1)
    centers = np.array([p["center"] for p in FOUR_PORTS["path"]], dtype=float)
    radii = [p["radius"] for p in FOUR_PORTS["path"]]
    tangents = [
        np.array([0.0, 0, 1]),
        centripetal(*centers[:3]),
        centripetal(*centers[1:]),
        np.array([1.0, 0, 0]),
    ]
    rows = run_rows(run)
    samples = FOUR_PORTS["samples"]
    for port in range(4):
        ring = rows[port * (samples - 1)]
        offsets = ring - centers[port]
        np.testing.assert_allclose(np.linalg.norm(offsets, axis=1), radii[port], atol=1e-9)
        np.testing.assert_allclose(offsets @ tangents[port], 0.0, atol=1e-9)
    # at every interior port the slices leave along the direction they arrived in
    segments = run.frames.segments
    for port in (1, 2):
        before, after = segments[port - 1], segments[port]
        ring = rows[port * (samples - 1)]
        _, arriving = before.bias.tangents(
            rows[(port - 1) * (samples - 1)], ring, before.start_tangent, before.end_tangent
        )
        leaving, _ = after.bias.tangents(
            ring, rows[(port + 1) * (samples - 1)], after.start_tangent, after.end_tangent
        )
        cosine = np.einsum("ij,ij->i", arriving, leaving) / (
            np.linalg.norm(arriving, axis=1) * np.linalg.norm(leaving, axis=1)
        )
        angle = np.arctan2(
            np.linalg.norm(np.cross(arriving, leaving), axis=1)
            / np.linalg.norm(arriving, axis=1)
            / np.linalg.norm(leaving, axis=1),
            cosine,
        )
        assert angle.max() < 1e-9
        np.testing.assert_allclose(
            arriving / np.linalg.norm(arriving, axis=1)[:, None],
            np.broadcast_to(tangents[port], arriving.shape),
            atol=1e-12,
        )


def test_end_ports_without_tangent_take_the_chord() -> None:
    data = {"path": [{"center": [0, 0, 0], **R10}, {"center": [30, 40, 0], **R10}]}
    run = build(data)
    np.testing.assert_allclose(run.chain.tangents, [[0.6, 0.8, 0], [0.6, 0.8, 0]], atol=1e-15)
    straight = math.pi * 100 * 50 * polygon_factor(64)
    assert run.report.volume == pytest.approx(straight, rel=1e-6)


def test_a_port_overrides_bias_and_samples_for_the_segment_leaving_it() -> None:
    data = {
        "path": [
            {"center": [0, 0, 0], "tangent": [0, 0, 1], **R10, "samples": 5},
            {"center": [40, 0, 40], "tangent": [1, 0, 0], **R10, "bias": "arc"},
            {"center": [80, 0, 0], "tangent": [0, 0, -1], **R10},
        ],
        "samples": 9,
    }
    run = build(data)
    assert run.chain.samples == (5, 9)
    assert run.chain.kinds == ("linear", "arc")
    assert run.chain.rows == 5 + 9 - 1


# --- steps --------------------------------------------------------------------------------


def steps_data(*steps: Any, **extra: Any) -> dict[str, Any]:
    return {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], **R10},
        "steps": list(steps),
        **extra,
    }


def test_straight_bend_straight_has_the_exact_volume() -> None:
    data = steps_data(
        {"straight": 100},
        {"bend": {"angle": 90, "radius": 30, "toward": [1, 0, 0]}},
        {"straight": 50},
        segments=256,
        samples=256,
    )
    run = build(data, self_check=False)
    exact = math.pi * 10**2 * (100 + 30 * math.pi / 2 + 50)
    assert run.report.volume == pytest.approx(exact, rel=5e-4)
    # the bend ends where the exact circle puts it, travelling +x
    np.testing.assert_allclose(run.chain.centers[-1], [30 + 50, 0, 130], atol=1e-9)
    np.testing.assert_allclose(run.chain.tangents[-1], [1, 0, 0], atol=1e-12)


@pytest.mark.parametrize("angle", [45, 135, 180])
def test_a_bend_is_its_torus_section(angle: float) -> None:
    data = steps_data(
        {"bend": {"angle": angle, "radius": 30, "toward": [0, 1, 0]}}, segments=256, samples=256
    )
    run = build(data, self_check=False)
    assert run.chain.segment_count == math.ceil(angle / 90)
    torus = math.pi * 10**2 * 30 * math.radians(angle)
    assert run.report.volume == pytest.approx(torus, rel=5e-4)
    # manifold3d's revolve of the same circle agrees too
    reference = bend_between([0, 0, 0], [0, 0, 1], [0, 1, 0], 30, angle, 10).volume()
    assert run.report.volume == pytest.approx(reference, rel=5e-4)


def test_the_short_form_is_one_elbow() -> None:
    short = build(
        {
            "start": {"center": [0, 0, 0], "direction": [0, 0, 1], **R10},
            "bend": {"angle": 90, "radius": 40, "toward": [-1, 0, 0]},
        }
    )
    arc = build_data(sample_data("arc-elbow"), segments=64, samples=32)
    # the arc-elbow bends toward +x; this one toward -x: its mirror image
    mirrored = short.vertices * [-1, 1, 1]
    assert short.report.volume == pytest.approx(arc.report.volume, rel=1e-9)
    assert np.abs(np.sort(mirrored[:, 0]) - np.sort(arc.vertices[:, 0])).max() < 1e-9


def test_roll_turns_the_bend_plane_about_the_travel_direction() -> None:
    # first bend in the xz plane toward +x; rolled 90° (counter-clockwise about +x, the travel
    # direction then) the next bend turns toward +y
    run = build(
        steps_data(
            {"bend": {"angle": 90, "radius": 30, "toward": [1, 0, 0]}},
            {"bend": {"angle": 90, "radius": 30, "roll": 90}},
        )
    )
    np.testing.assert_allclose(run.chain.tangents[-1], [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(run.chain.centers[-1], [60, 30, 30], atol=1e-9)
    assert run.report.passed


def test_pipe_run_sample_volume_is_cylinders_torus_sections_and_the_reducer() -> None:
    data = sample_data("pipe-run")
    run = build(data)
    assert run.report.passed and run.report.genus == 0
    straights = 80 + 60 + 60 + 40 + 50
    bends = 30 * math.pi / 2 * 3 + 30 * math.pi / 4
    body = math.pi * 10**2 * (straights + bends)
    # the straight reducer: V = ∫ π ρ(t)² z'(t) dt with linear bias β = d (every slice's chord)
    length, r0, r1 = 30.0, 10.0, 6.0
    d = math.hypot(length, r0 - r1)
    nodes, weights = np.polynomial.legendre.leggauss(12)
    t = (nodes + 1) / 2
    rho = (2 * t**3 - 3 * t**2 + 1) * r0 + (-2 * t**3 + 3 * t**2) * r1
    dz = d * (6 * t**2 - 6 * t + 1) + length * (6 * t - 6 * t**2)
    reducer = float(np.sum(weights / 2 * math.pi * rho**2 * dz))
    expected = (body + reducer) * polygon_factor(data["segments"])
    assert run.report.volume == pytest.approx(expected, rel=1e-3)


# --- closed loops -------------------------------------------------------------------------


def circle_ports(count: int, radius: float = 40.0) -> list[dict[str, Any]]:
    angles = 2 * math.pi * np.arange(count) / count
    return [{"center": [radius * math.cos(a), radius * math.sin(a), 0.0], **R10} for a in angles]


def test_a_closed_circular_loop_is_the_torus_without_seam_twist() -> None:
    run = build(
        {"path": circle_ports(4), "closed": True, "bias": "arc", "segments": 256, "samples": 64},
        self_check=False,
    )
    assert run.report.passed, run.report.failures
    assert (run.report.genus, run.report.bodies) == (1, 1)
    assert run.report.volume == pytest.approx(2 * math.pi**2 * 40 * 10**2, rel=1e-3)
    # the frame carried round the loop comes back to the start frame
    assert abs(run.frames.mismatch) < 1e-9 and run.frames.shift == 0


def test_a_non_planar_loop_spreads_its_mismatch_and_closes_exactly() -> None:
    angles = 2 * math.pi * np.arange(6) / 6
    ports = [
        {
            "center": [50 * math.cos(a), 50 * math.sin(a), 20 * (math.sin(a) + math.sin(2 * a))],
            **R10,
        }
        for a in angles
    ]
    run = build({"path": ports, "closed": True, "segments": 32, "samples": 16})
    assert run.report.passed, run.report.failures
    assert run.report.genus == 1
    assert abs(run.frames.mismatch) > 1e-3  # the transported frame does come back turned …
    assert abs(run.frames.mismatch) <= math.pi / 32 + 1e-12  # … by less than one vertex step
    # … and the arrival ring, built from the corrected carried frame, is the start ring
    from tubejoin.mesh.chain_layout import chain_sections

    sections = chain_sections(run.chain, run.frames, 32)
    arrival = sections[-1].vertices
    start = np.roll(sections[0].vertices, run.frames.shift, axis=0)
    assert np.abs(arrival - start).max() < 1e-9 * 10
    seam = run.frames.seams
    turn = np.arctan2(
        np.dot(run.chain.tangents[0], np.cross(seam[-1], seam[0])), np.dot(seam[-1], seam[0])
    )
    step = 2 * math.pi / 32
    assert abs(turn - step * round(turn / step)) < 1e-9


def test_handrail_sample_is_two_straights_and_two_half_turns() -> None:
    data = sample_data("handrail")
    run = build(data)
    assert run.report.passed and run.report.genus == 1
    exact = math.pi * 15**2 * (2 * 300 + 2 * math.pi * 60)
    assert run.report.volume == pytest.approx(exact * polygon_factor(64), rel=1e-3)
    assert run.chain.segment_count == 6  # each half turn split on its circle


# --- arcs past 90° --------------------------------------------------------------------------


def test_an_arc_u_turn_joint_is_the_half_torus() -> None:
    data = {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 8},
        "end": {"center": [40, 0, 0], "direction": [0, 0, 1], "radius": 8},
        "bias": "arc",
        "segments": 256,
        "samples": 256,
    }
    joint = build(data, self_check=False)
    half_torus = math.pi * 8**2 * math.pi * 20
    assert joint.report.volume == pytest.approx(half_torus, rel=5e-4)
    assert joint.segment_count == 2
    # every ring vertex lies on the torus of bend radius 20 about (20, 0, 0), axis y
    grid = joint.vertices[: 256 * 256].reshape(256, 256, 3)
    axis_distance = np.hypot(grid[..., 0] - 20, grid[..., 2])
    tube_distance = np.hypot(axis_distance - 20, grid[..., 1])
    assert np.max(np.abs(tube_distance - 8)) < 2.75e-4 * 28


def test_an_arc_joint_of_ninety_degrees_or_less_is_one_segment() -> None:
    joint = build_data(sample_data("arc-elbow"))
    assert joint.segment_count == 1 and joint.layout.outer_pieces == ()


# --- parts ----------------------------------------------------------------------------------

TEE = {
    "parts": [
        {
            "name": "main",
            "path": [
                {"center": [-60, 0, 0], "tangent": [1, 0, 0], **R10},
                {"center": [60, 0, 0], "tangent": [1, 0, 0], **R10},
            ],
        },
        {
            "name": "branch",
            "start": {"center": [0, 0, 0], "direction": [0, 1, 0], **R10},
            "steps": [{"straight": 50}],
        },
    ],
    "segments": 128,
    "samples": 4,
}


def test_an_equal_tee_is_the_union_of_two_cylinders() -> None:
    tee = build(TEE)
    assert tee.report.passed, tee.report.failures
    assert (tee.report.genus, tee.report.bodies) == (0, 1)
    union = cylinder_between([-60, 0, 0], [60, 0, 0], 10, 128) + cylinder_between(
        [0, 0, 0], [0, 50, 0], 10, 128
    )
    assert tee.report.volume == pytest.approx(union.volume(), rel=1e-3)
    assert (tee.part_count, tee.port_count, tee.segment_count) == (2, 3, 2)


def rim_faces(vertices: np.ndarray, faces: np.ndarray, centre, normal) -> np.ndarray:
    """Faces lying in the plane through ``centre`` perpendicular to ``normal``."""
    heights = (vertices[faces] - np.asarray(centre, float)) @ np.asarray(normal, float)
    return np.flatnonzero(np.abs(heights).max(axis=1) < 1e-6)


def test_a_hollow_tee_is_genus_two_with_three_annular_ports() -> None:
    tee = build({**TEE, "wall": 2})
    report = tee.report
    assert report.passed, report.failures
    assert (report.genus, report.bodies) == (2, 1)
    n = 128
    for centre, normal in [
        ([-60, 0, 0], [1, 0, 0]),
        ([60, 0, 0], [1, 0, 0]),
        ([0, 50, 0], [0, 1, 0]),
    ]:
        rim = rim_faces(tee.vertices, tee.faces, centre, normal)
        corners = tee.vertices[tee.faces[rim]].reshape(-1, 3)
        distance = np.linalg.norm(corners - centre, axis=1)
        assert distance.min() == pytest.approx(8.0, abs=1e-6)
        assert distance.max() == pytest.approx(10.0, abs=1e-6)
        a, b, c = (tee.vertices[tee.faces[rim]][:, i] for i in range(3))
        area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum()
        annulus = 0.5 * n * math.sin(2 * math.pi / n) * (10**2 - 8**2)
        assert area == pytest.approx(annulus, rel=1e-9)
    solid = cylinder_between([-60, 0, 0], [60, 0, 0], 10, n) + cylinder_between(
        [0, 0, 0], [0, 50, 0], 10, n
    )
    bores = cylinder_between([-61, 0, 0], [61, 0, 0], 8, n) + cylinder_between(
        [0, -1, 0], [0, 51, 0], 8, n
    )
    assert report.volume == pytest.approx((solid - bores).volume(), rel=1e-3)


def test_every_part_is_checked_before_the_union() -> None:
    data = {
        "parts": [
            TEE["parts"][0],
            {  # folds back on itself: this part fails its own check
                "name": "folded",
                "start": {"center": [0, 0, 0], "direction": [0, 1, 0], **R10},
                "end": {"center": [0, 5, 0], "direction": [0, 1, 0], **R10},
            },
        ]
    }
    fitting = build(data)
    assert not fitting.report.passed
    assert all(f.startswith("part folded: ") for f in fitting.report.failures)
    assert len(fitting.faces) == 0


def test_a_branch_through_the_far_wall_is_built_as_the_union_says(tmp_path) -> None:
    # the arm starts beyond the main tube's far side and passes through both walls
    data = {
        "parts": [
            TEE["parts"][0],
            {
                "name": "through",
                "start": {"center": [0, -15, 0], "direction": [0, 1, 0], "radius": 6},
                "steps": [{"straight": 65}],
            },
        ],
        "wall": 1.5,
        "segments": 64,
        "samples": 4,
    }
    fitting = build(data)
    assert fitting.port_count == 4  # both of the arm's ends are outside the main tube
    assert fitting.report.passed, fitting.report.failures
    assert fitting.report.genus == 3
    path = tmp_path / "through.stl"
    fitting.export(path)
    vertices, faces = __import__("tubejoin.exchange.load", fromlist=["load_mesh"]).load_mesh(path)
    assert tubejoin.check(vertices, faces, expected_genus=3).passed


def test_samples_of_fittings_match_manifold3d_unions() -> None:
    n = 64

    def hollow(pieces: list[tuple[Any, Any, float]], wall: float, bends=()):
        solids = [cylinder_between(a, b, r, n) for a, b, r in pieces]
        bores = []
        for a, b, r in pieces:
            a, b = np.asarray(a, float), np.asarray(b, float)
            step = (b - a) / np.linalg.norm(b - a) * wall
            bores.append(cylinder_between(a - step, b + step, r - wall, n))
        for bend in bends:
            solids.append(bend_between(*bend))
            start, tangent, toward, bend_radius, degrees, r = bend
            bores.append(bend_between(start, tangent, toward, bend_radius, degrees, r - wall))
        op = manifold3d.OpType.Add
        return manifold3d.Manifold.batch_boolean(solids, op) - manifold3d.Manifold.batch_boolean(
            bores, op
        )

    expectations = {
        "tee": (hollow([([-60, 0, 0], [60, 0, 0], 10), ([0, 0, 0], [0, 50, 0], 10)], 2), 2),
        "reducing-tee": (
            hollow([([-50, 0, 0], [50, 0, 0], 10), ([0, 0, 0], [0, 0, 40], 6)], 1.5),
            2,
        ),
        "cross": (hollow([([-50, 0, 0], [50, 0, 0], 10), ([0, -50, 0], [0, 50, 0], 8)], 2), 3),
    }
    # the wye: main, then a branch at 45°, a 45° bend of radius 40 back to +x, a straight
    s = math.sqrt(0.5)
    bend_start = np.array([40 * s, 40 * s, 0])
    bend_end = bend_start + 40 * np.array([s, -s, 0]) * (1 - s) + 40 * np.array([s, s, 0]) * s
    expectations["wye-45"] = (
        hollow(
            [
                ([-60, 0, 0], [100, 0, 0], 10),
                ([0, 0, 0], bend_start, 8),
                (bend_end, bend_end + np.array([30.0, 0, 0]), 8),
            ],
            1.5,
            bends=[(bend_start, [s, s, 0], [s, -s, 0], 40, 45, 8)],
        ),
        2,
    )
    for name, (expected, genus) in expectations.items():
        fitting = tubejoin.build(tubejoin.load_spec(f"samples/{name}.yaml"))
        assert fitting.report.passed, (name, fitting.report.failures)
        assert fitting.report.genus == genus, name
        assert fitting.report.volume == pytest.approx(expected.volume(), rel=2e-3), name


# --- spec errors --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("data", "field", "message"),
    [
        (
            steps_data({"bend": {"angle": 90, "radius": 5, "toward": [1, 0, 0]}}),
            "steps[0].bend.radius",
            "bend radius 5 is smaller than the tube radius 10",
        ),
        (
            {
                "start": {"center": [0, 0, 0], "direction": [0, 0, 1], **R10},
                "bend": {"angle": 90, "radius": 5, "toward": [1, 0, 0]},
            },
            "bend.radius",
            "bend radius 5 is smaller than the tube radius 10",
        ),
        (
            steps_data(
                {"reduce": {"length": 10, "radius": 4}},
                {"bend": {"angle": 90, "radius": 3, "toward": [1, 0, 0]}},
            ),
            "steps[1].bend.radius",
            "bend radius 3 is smaller than the tube radius 4",
        ),
        (
            steps_data({"bend": {"angle": 90, "radius": 30, "roll": 10}}),
            "steps[0].bend.toward",
            "is required for the first bend",
        ),
        (steps_data({"bent": {"angle": 90}}), "steps[0].bent", "did you mean 'bend'"),
        (steps_data({"straight": -3}), "steps[0].straight", "must be > 0"),
        (
            {**FOUR_PORTS, "bias": "catmull-rom"},
            "bias",
            "catmull-rom tangents are off the tube axes",
        ),
        ({"path": circle_ports(4), "closed": True, "wall": 1}, "wall", "closed loop"),
        ({"path": circle_ports(1)}, "path", "needs at least 2 ports"),
        (
            {"path": [{"center": [0, 0, 0], **R10}, {"center": [0, 0, 0], **R10}]},
            "path[1].center",
            "coincides with path[0].center",
        ),
        ({"path": [{"center": [0, 0, 0], "radus": 1}]}, "path[0].radus", "did you mean 'radius'"),
        (
            {
                "parts": [
                    {"name": "a", **steps_data({"straight": 5})},
                    {"name": "A", **steps_data({"straight": 5})},
                ]
            },
            "parts[1].name",
            "repeats the name",
        ),
        (
            {"parts": [steps_data({"bend": {"angle": 90, "radius": 5, "toward": [1, 0, 0]}})]},
            "parts[0].steps[0].bend.radius",
            "bend radius 5 is smaller",
        ),
    ],
)
def test_bad_runs_are_one_line_errors_naming_the_field(
    data: dict[str, Any], field: str, message: str
) -> None:
    with pytest.raises(SpecError, match=re.escape(message)) as raised:
        parse_spec(data)
    assert raised.value.field == field
    assert "\n" not in str(raised.value)


def test_toward_along_the_travel_direction_is_an_error() -> None:
    with pytest.raises(SpecError, match="parallel to the travel direction") as raised:
        build(steps_data({"bend": {"angle": 90, "radius": 30, "toward": [0, 0, 2]}}))
    assert raised.value.field == "steps[0].bend.toward"


# --- command line -------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("sample", "counts"),
    [
        ("elbow", {"parts": 1, "ports": 2, "segments": 1}),
        ("pipe-run", {"parts": 1, "ports": 11, "segments": 10}),
        ("handrail", {"parts": 1, "ports": 4, "segments": 6}),
        ("tee", {"parts": 2, "ports": 3, "segments": 2}),
    ],
)
def test_build_json_reports_parts_ports_and_segments(tmp_path, sample: str, counts) -> None:
    import json

    from click.testing import CliRunner

    from tubejoin.cli import main

    out = tmp_path / f"{sample}.stl"
    result = CliRunner().invoke(
        main, ["build", f"samples/{sample}.yaml", "-o", str(out), "--json"]
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert {key: data[key] for key in counts} == counts
    assert data["status"] == "ok" and out.exists()


@pytest.mark.parametrize("form", ["joint", "path", "steps", "parts"])
def test_init_writes_a_starter_of_every_form_that_builds(tmp_path, form: str) -> None:
    from click.testing import CliRunner

    from tubejoin.cli import main

    path = tmp_path / f"{form}-starter.yaml"
    result = CliRunner().invoke(main, ["init", str(path), "--form", form])
    assert result.exit_code == 0, result.output
    assert tubejoin.build(tubejoin.load_spec(path)).report.passed


def test_batch_builds_runs_and_fittings_and_names_a_bad_bend(tmp_path) -> None:
    import json

    from click.testing import CliRunner

    from tubejoin.cli import main

    fittings = tmp_path / "fittings.yaml"
    fittings.write_text(
        """
defaults: {segments: 32, samples: 8}
joints:
  - {name: run, path: [{center: [0, 0, 0], radius: 5}, {center: [0, 0, 30], radius: 5}]}
  - {name: u, start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 5},
     bend: {angle: 180, radius: 20, toward: [1, 0, 0]}}
  - {name: tee, wall: 1, parts: [{path: [{center: [-30, 0, 0], radius: 5},
                                        {center: [30, 0, 0], radius: 5}]},
                                 {start: {center: [0, 0, 0], direction: [0, 1, 0], radius: 4},
                                  steps: [{straight: 20}]}]}
  - {name: tight, start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 5},
     bend: {angle: 90, radius: 3, toward: [1, 0, 0]}}
"""
    )
    out = tmp_path / "out"
    report_path = tmp_path / "report.json"
    args = ["batch", str(fittings), "-o", str(out), "--report", str(report_path)]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 1  # one invalid joint
    report = json.loads(report_path.read_text())
    statuses = {entry["name"]: entry["status"] for entry in report["joints"]}
    assert statuses == {"run": "ok", "u": "ok", "tee": "ok", "tight": "invalid"}
    tight = next(entry for entry in report["joints"] if entry["name"] == "tight")
    assert "bend radius 3 is smaller than the tube radius 5" in tight["message"]
    assert sorted(p.name for p in out.iterdir()) == ["run.stl", "tee.stl", "u.stl"]


# --- sections at ports ------------------------------------------------------------------------


def test_a_closed_loop_of_one_ellipse_has_the_pappus_volume() -> None:
    # V = A · 2π R for a section of area A = π a b swept round a circle of radius R
    angles = np.arange(4) * math.pi / 2
    ellipse = {"shape": "ellipse", "width": 20, "height": 12}
    ports = [
        {"center": [40 * math.cos(a), 40 * math.sin(a), 0], "profile": ellipse} for a in angles
    ]
    run = build({"path": ports, "closed": True, "bias": "arc", "segments": 128, "samples": 32})
    assert run.report.passed, run.report.failures
    assert run.report.genus == 1
    assert run.report.volume == pytest.approx(math.pi * 10 * 6 * 2 * math.pi * 40, rel=1e-3)


def test_a_path_from_a_square_duct_to_a_round_pipe_is_one_hollow_mesh() -> None:
    square = {"shape": "rectangle", "width": 20, "height": 20, "corner": 3}
    data = {
        "path": [
            {"center": [0, 0, 0], "tangent": [0, 0, 1], "profile": square},
            {"center": [0, 0, 60], "radius": 10},
            {"center": [40, 0, 100], "tangent": [1, 0, 0], "radius": 10},
        ],
        "segments": 48,
        "samples": 16,
        "wall": 1.5,
    }
    run = build(data)
    assert run.report.passed, run.report.failures
    assert (run.report.genus, run.report.bodies) == (1, 1)
    # the first ring is the rounded square, in the plane z = 0
    first = run.vertices[:48]
    np.testing.assert_allclose(first[:, 2], 0.0, atol=1e-12)
    assert np.abs(first[:, :2]).max() == pytest.approx(10.0, abs=1e-9)
    with pytest.raises(SpecError, match="closed loop's ports share one section"):
        parse_spec({**data, "wall": None, "closed": True})


def test_a_reduce_to_a_profile_continues_as_that_prism() -> None:
    # two runs that differ only by 20 more of straight after reducing to a rounded rectangle:
    # their volumes differ by that prism, A · 20, A = w h − (4 − π) c² (exact rounded rectangle)
    rectangle = {"shape": "rectangle", "width": 16, "height": 12, "corner": 2}

    def run(straight: float) -> Any:
        return build(
            steps_data(
                {"straight": 30},
                {"reduce": {"length": 40, "profile": rectangle}},
                {"straight": straight},
                {"bend": {"angle": 90, "radius": 30, "toward": [1, 0, 0]}},
                segments=96,
                samples=16,
            )
        )

    short, long = run(30), run(50)
    assert short.report.passed and long.report.passed, long.report.failures
    area = 16 * 12 - (4 - math.pi) * 2**2
    assert long.report.volume - short.report.volume == pytest.approx(area * 20, rel=2e-3)
    # the last ring is the 16 × 12 rectangle, in the plane across the final travel direction +x
    # (every ring of the run is sampled at the union of the circle's and the rectangle's
    # arc-length fractions: 96 of each, some shared)
    x = long.vertices[:, 0]
    last = long.vertices[x > x.max() - 1e-9]
    assert 96 < len(last) < 2 * 96
    assert sorted(np.ptp(last[:, 1:], axis=0)) == pytest.approx([12, 16], abs=1e-9)


U_TURN = {
    "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 8},
    "end": {"center": [40, 0, 0], "direction": [0, 0, 1], "radius": 8},
    "segments": 48,
    "samples": 24,
    "bias": {"kind": "arc"},
}


@pytest.mark.parametrize(
    "walls",
    [
        {"wall": 2},  # an arc past 90°: the bore must follow the split pieces, as the wall does
        {"start": {"wall": 2}, "end": {"wall": 2}},  # per-end walls make the part hollow too
    ],
)
def test_a_hollow_joint_part_is_the_hollow_joint(walls: dict[str, Any]) -> None:
    data = {
        **U_TURN,
        **{key: value for key, value in walls.items() if key == "wall"},
        "start": {**U_TURN["start"], **walls.get("start", {})},
        "end": {**U_TURN["end"], **walls.get("end", {})},
    }
    joint = build(data)
    fitting = build({"parts": [{"name": "u", **data}]})
    assert joint.report.passed and joint.report.genus == 1
    assert fitting.report.passed, fitting.report.failures
    assert fitting.report.genus == 1  # two ports: one through-bore
    # the union less the lengthened bore is the joint's own hollow solid (same inner surface)
    assert fitting.report.volume == pytest.approx(joint.report.volume, rel=1e-6)


def test_the_volume_band_reaches_runs_and_fittings() -> None:
    run = steps_data({"straight": 40}, {"bend": {"angle": 90, "radius": 30, "toward": [1, 0, 0]}})
    assert build(run).report.passed
    for data in (run, {"parts": [{"name": "r", **run}]}):
        # the true ratio is about 1; the band applies where the exact test is skipped
        report = build(data, volume_band=(0.1, 0.5), self_check=False).report
        assert not report.passed
        assert any("outside the volume band 0.1–0.5" in failure for failure in report.failures)


@pytest.mark.parametrize("radius", [10.0, 30.0])  # clear of itself, and crossing at the hub
def test_a_closed_loop_declares_its_grids_with_the_same_answer(radius: float) -> None:
    from tubejoin.checks.intersect import self_intersections

    ports = [{**port, "radius": radius} for port in circle_ports(4, radius=25.0)]
    run = build({"path": ports, "closed": True, "bias": "arc", "segments": 24, "samples": 12})
    structure = run.tube.structure()
    assert structure is not None and len(structure.grids) >= 1
    vertices = run.vertices.astype(np.float32).astype(np.float64)
    fast = self_intersections(vertices, run.faces, structure=structure)
    plain = self_intersections(vertices, run.faces)
    np.testing.assert_array_equal(fast, plain)
    assert (len(plain) == 0) == (radius < 25.0)
    assert run.report.passed == (radius < 25.0)


# --- one layout: however a circle is spelled -----------------------------------------------

CIRCLE_SPELLINGS = [
    {"radius": 10},
    {"diameter": 20},
    {"profile": {"shape": "circle", "diameter": 20}},
    {"profile": {"shape": "circle", "radius": 10}},
]


def two_ports(section: dict[str, Any]) -> dict[str, Any]:
    ports = [
        {"center": [0, 0, 0], "tangent": [0, 0, 1], **section},
        {"center": [40, 0, 40], "tangent": [1, 0, 0], **section},
    ]
    return {"path": ports, "segments": 24, "samples": 12}


@pytest.mark.parametrize("section", CIRCLE_SPELLINGS, ids=lambda s: json.dumps(s))
def test_a_circle_port_declares_its_grids_however_it_is_spelled(section: dict[str, Any]) -> None:
    run = build(two_ports(section))
    reference = build(two_ports({"radius": 10}))
    assert run.report.passed, run.report.failures
    structure = run.tube.structure()
    assert structure is not None and len(structure.grids) >= 1
    assert run.encode("stl") == reference.encode("stl")
    assert run.encode("glb") == reference.encode("glb")


def test_a_run_failure_says_where_in_the_runs_own_terms() -> None:
    ports = [{**port, "radius": 30.0} for port in circle_ports(4, radius=25.0)]
    run = build({"path": ports, "closed": True, "bias": "arc", "segments": 24, "samples": 12})
    assert not run.report.passed
    (failure,) = [f for f in run.report.failures if f.startswith("self-intersection")]
    where = re.findall(
        r"wall segment (\d+) between ports (\d+) and (\d+), slices (\d+)–(\d+), "
        r"rows (\d+)–(\d+)",
        failure,
    )
    assert where, failure
    for k, i, j, first_slice, last_slice, first_row, last_row in where:
        assert int(k) == int(i) and int(j) == (int(i) + 1) % 4  # no arc is split here
        assert 0 <= int(first_slice) <= int(last_slice) < 24
        assert 0 <= int(first_row) < int(last_row) <= 11
    assert "faces 0, 1" not in failure  # located, not listed


def test_a_hollow_steps_run_names_its_walls_and_steps() -> None:
    tube = build(
        {
            "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
            "steps": [
                {"straight": 20},
                {"bend": {"angle": 90, "radius": 30, "toward": [1, 0, 0]}},
                {"straight": 20},
            ],
            "wall": 2,
            "segments": 16,
            "samples": 8,
        },
        check_mesh=False,
    ).tube
    walls = len(tube.wall_faces()[0][1])
    faces = np.array([0, walls + 1])
    text = tube.locate(faces, np.zeros(2 * walls, dtype=np.int64))
    assert text == (
        "outer wall segment 0 (steps[0]), slices 0–0, rows 0–1; "
        "inner wall segment 0 (steps[0]), slices 0–0, rows 0–1"
    )
