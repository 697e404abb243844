"""Sections: any closed profile at either end, staircases between different vertex counts."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest
from conftest import wall_probes

import tubejoin
from tubejoin.geometry.profiles import sampling
from tubejoin.mesh.loft import TubeShape, strip_faces, tube_faces
from tubejoin.spec import parse_spec

CIRCLE_MESHES = json.loads((Path(__file__).parent / "data" / "circle_meshes.json").read_text())
"""Every bundled circle joint and some variants (each bias rule, hollow with twist and seam,
sleeves, 3 segments × 2 samples) with the SHA-256 of the mesh tubejoin built for them before
sections existed (commit 7cc0bfa): float64 vertices, int64 faces and groups, then the STL."""


def mesh_digest(joint: tubejoin.Joint) -> str:
    digest = hashlib.sha256()
    digest.update(np.ascontiguousarray(joint.vertices, dtype="<f8").tobytes())
    digest.update(np.ascontiguousarray(joint.faces, dtype="<i8").tobytes())
    digest.update(np.ascontiguousarray(joint.groups, dtype="<i8").tobytes())
    digest.update(joint.encode("stl"))
    return digest.hexdigest()


@pytest.mark.parametrize("name", sorted(CIRCLE_MESHES))
def test_circle_joints_build_byte_identically_to_before(name: str) -> None:
    case = CIRCLE_MESHES[name]
    joint = tubejoin.build(parse_spec(case["spec"]), check_mesh=False)
    assert mesh_digest(joint) == case["digest"]


def test_a_strip_gets_triangles_where_slices_share_a_ring_vertex() -> None:
    # rows of 2 and 3 vertices: (0,0) -> (0,1) keeps the lower vertex, (0,1) -> (1,2) advances
    # both, (1,2) -> (0,0) (= (2,3) cyclically) advances both
    faces, steps = strip_faces(0, 10, np.array([[0, 0], [0, 1], [1, 2]]))
    assert faces.tolist() == [[0, 11, 10], [0, 1, 12], [0, 12, 11], [1, 0, 10], [1, 10, 12]]
    assert steps.tolist() == [0, 1, 1, 2, 2]


def ring(radius: float, count: int, z: float) -> np.ndarray:
    angles = 2 * np.pi * np.arange(count) / count
    return np.stack([radius * np.cos(angles), radius * np.sin(angles), np.full(count, z)], 1)


def open_tube(start, end, start_tangent, end_tangent, pairs, *, samples):
    """The wall of a tube between two given rings (as a bridged tube is laid out)."""
    from tubejoin.geometry.bias import LINEAR
    from tubejoin.mesh.sections import given_section
    from tubejoin.mesh.segment import Segment
    from tubejoin.mesh.tube import TubeLayout

    segment = Segment(
        given_section(start, start_tangent),
        given_section(end, end_tangent),
        pairs,
        LINEAR,
        samples,
    )
    vertices, faces, _ = TubeLayout((segment,), open_ends=True).mesh()
    return vertices, faces


def test_loft_between_given_rings_keeps_their_vertices_and_closes_with_caps() -> None:
    import manifold3d

    start, end = ring(10.0, 16, 0.0), ring(8.0, 24, 30.0)
    # a monotone staircase: every 2 start vertices meet 3 end vertices (i, j, both)
    block = [(0, 0), (0, 1), (1, 2)]
    pairs = np.array([(i + 2 * b, j + 3 * b) for b in range(8) for i, j in block])
    up = np.array([0.0, 0.0, 1.0])
    vertices, faces = open_tube(start, end, up, up, pairs, samples=6)
    np.testing.assert_array_equal(vertices[:16], start)
    np.testing.assert_array_equal(vertices[-24:], end)
    assert len(vertices) == 16 + 4 * 24 + 24
    # close the open tube with two fans and check it is a solid of genus 0
    n = len(vertices)
    centers = np.array([[0.0, 0, 0], [0, 0, 30.0]])
    k16, k24 = np.arange(16), np.arange(24)
    start_cap = np.stack([np.full(16, n), (k16 + 1) % 16, k16], 1)
    end_cap = np.stack([np.full(24, n + 1), n - 24 + k24, n - 24 + (k24 + 1) % 24], 1)
    mesh = manifold3d.Manifold(
        manifold3d.Mesh(
            vert_properties=np.concatenate([vertices, centers]).astype(np.float32),
            tri_verts=np.concatenate([faces, start_cap, end_cap]).astype(np.uint32),
        )
    )
    assert mesh.status() == manifold3d.Error.NoError
    assert mesh.genus() == 0
    assert mesh.volume() > 0


def test_tube_faces_are_cached_per_shape() -> None:
    pairs = np.array([[0, 0], [0, 1], [1, 2]])
    shape = TubeShape.of([2, 3], [pairs])
    assert tube_faces(shape)[0] is tube_faces(TubeShape.of([2, 3], [pairs.copy()]))[0]


# --- joints between sections ----------------------------------------------------------------

STRAIGHT = {
    "start": {"center": [0, 0, 0], "direction": [0, 0, 1]},
    "end": {"center": [0, 0, 50], "direction": [0, 0, -1]},
    "samples": 6,
}


def joint_of(data: dict, **changes) -> tubejoin.Joint:
    spec = parse_spec({**data, **changes})
    joint = tubejoin.build(spec)
    assert joint.report.passed, joint.report.failures
    return joint


def mesh_volume(vertices: np.ndarray, faces: np.ndarray) -> float:
    """Divergence theorem in float64: Σ a · (b × c) / 6 over the outward triangles."""
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def shoelace(points: np.ndarray) -> float:
    x, y = points[:, 0], points[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def rounded_rectangle_distance(points: np.ndarray, w: float, h: float, c: float) -> np.ndarray:
    """Signed distance from an axis-aligned rounded rectangle (negative inside)."""
    q = np.abs(points) - [w / 2 - c, h / 2 - c]
    outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
    return outside + np.minimum(np.maximum(q[:, 0], q[:, 1]), 0.0) - c


@pytest.mark.parametrize("pairing", ["arclength", "normal", "distance"])
def test_straight_rectangle_joint_is_its_ring_polygon_times_its_length(pairing: str) -> None:
    w, h, c, length = 40.0, 24.0, 3.0, 50.0
    rectangle = {"shape": "rectangle", "width": w, "height": h, "corner": c}
    data = {
        **STRAIGHT,
        "start": {**STRAIGHT["start"], "profile": rectangle},
        "end": {**STRAIGHT["end"], "profile": rectangle},
        "segments": 48,
        "pairing": pairing,
    }
    joint = joint_of(data)
    ring = joint.vertices[:48]
    np.testing.assert_array_equal(ring[:, 2], 0.0)
    polygon = shoelace(ring[:, :2])
    assert mesh_volume(joint.vertices, joint.faces) == pytest.approx(polygon * length, rel=1e-9)
    # the polygon is inscribed in the exact rounded rectangle: short of its area by at most
    # the perimeter times the largest sagitta of a ring edge
    exact = w * h - (4 - np.pi) * c**2
    midpoints = (ring[:, :2] + np.roll(ring[:, :2], -1, axis=0)) / 2
    sagitta = -rounded_rectangle_distance(midpoints, w, h, c).min()
    perimeter = 2 * (w + h) - (8 - 2 * np.pi) * c
    assert 0 <= exact - polygon <= perimeter * sagitta
    assert joint.report.genus == 0 and len(joint.layout.outer.pairs) == 48


PROFILES = {
    "rectangle": {"shape": "rectangle", "width": 40, "height": 24},
    "rounded": {"shape": "rectangle", "width": 40, "height": 24, "corner": 3},
    "polygon": {"shape": "polygon", "sides": 6, "radius": 14},
    "ellipse": {"shape": "ellipse", "width": 30, "height": 16},
    "points": {
        "shape": "points",
        "points": [[12, 0], [12, 9], [-8, 9], [-8, -9], [4, -9], [4, 0]],
    },
}
CORNERS = {
    "rectangle": [[20, 12], [-20, 12], [-20, -12], [20, -12]],
    "polygon": [[14 * np.cos(a), 14 * np.sin(a)] for a in np.radians([0, 60, 120, 180, 240, 300])],
    "points": PROFILES["points"]["points"],
}


@pytest.mark.parametrize("name", sorted(CORNERS))
def test_every_sharp_corner_is_a_mesh_vertex_on_the_end_plane(name: str) -> None:
    # the end ring at z = 50 has travel direction +z and seam +x, so (u, v) = (x, y)
    data = {
        **STRAIGHT,
        "start": {**STRAIGHT["start"], "radius": 10},
        "end": {**STRAIGHT["end"], "profile": PROFILES[name]},
        "segments": 36,
    }
    joint = joint_of(data)
    on_plane = joint.vertices[np.abs(joint.vertices[:, 2] - 50) < 1e-12][:, :2]
    for corner in CORNERS[name]:
        assert np.min(np.linalg.norm(on_plane - corner, axis=1)) < 1e-12, corner


SQUARE = {"shape": "rectangle", "width": 40, "height": 40}


def test_normal_pairing_fans_each_square_side_to_the_circle_points_facing_it() -> None:
    n1 = 32
    data = {
        **STRAIGHT,
        "start": {**STRAIGHT["start"], "profile": SQUARE},
        "end": {**STRAIGHT["end"], "radius": 12, "segments": n1},
        "segments": 20,
        "pairing": "normal",
    }
    joint = joint_of(data)
    square = joint.vertices[:20, :2]
    step = np.pi / n1 + 1e-9
    for i, j in joint.layout.outer.pairs:
        x, y = square[i]
        phi = 2 * np.pi * j / n1  # circle vertex j faces the angle phi
        if abs(abs(x) - 20) < 1e-9 and abs(abs(y) - 20) < 1e-9:  # a corner: its quarter arc
            middle = np.arctan2(y, x)
            assert abs(np.angle(np.exp(1j * (phi - middle)))) <= np.pi / 4 + step
        else:  # a side: the circle point facing the side's normal
            sides = {0.0: x - 20, np.pi / 2: y - 20, np.pi: x + 20, -np.pi / 2: y + 20}
            normal = next(angle for angle, gap in sides.items() if abs(gap) < 1e-9)
            assert abs(np.angle(np.exp(1j * (phi - normal)))) <= step, (i, j)


@pytest.mark.parametrize("pairing", ["arclength", "normal", "distance"])
def test_16_to_24_circles_make_24_to_40_slices_and_a_watertight_solid(pairing: str) -> None:
    data = {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10, "segments": 16},
        "end": {"center": [40, 0, 40], "direction": [-1, 0, 0], "radius": 10, "segments": 24},
        "pairing": pairing,
        "samples": 24,
    }
    joint = joint_of(data)
    slices = len(joint.layout.outer.pairs)
    assert joint.report.status == "NoError" and joint.report.genus == 0
    assert joint.report.bodies == 1
    if pairing == "arclength":
        # both rings at the union of the fractions k/16 and k/24: 32 one-to-one slices, each
        # ring still its own polygon (the 16-gon's other 16 vertices on its sides)
        assert slices == 32
        assert np.array_equal(joint.layout.outer.pairs, np.stack([np.arange(32)] * 2, axis=1))
        start = joint.vertices[:32]
        radii = np.linalg.norm(start[:, [0, 1]], axis=1)
        assert np.count_nonzero(np.isclose(radii, 10, atol=1e-12)) == 16  # its own vertices
        assert shoelace(start[:, :2]) == pytest.approx(8 * 100 * np.sin(2 * np.pi / 16))
        assert len(joint.vertices) == 24 * 32  # 24 rows; flat caps triangulated, no centre
        return
    assert 24 <= slices <= 40
    np.testing.assert_allclose(np.linalg.norm(joint.vertices[:16, [0, 1]], axis=1), 10)
    assert len(joint.vertices) == 16 + 22 * slices + 24 + 2


def distance_to_outline(name: str, points: np.ndarray) -> np.ndarray:
    """Distance of ``(k, 2)`` points from the exact outer profile ``PROFILES[name]``: from the
    nearest edge of its polygon, a dense one (20,000 points, from the curve's own formula) for
    a curved profile."""
    import reference

    if name == "ellipse":
        corners = reference.ellipse_points(30, 16)
    elif name == "rounded":
        corners = reference.rounded_rectangle_points(40, 24, 3)
    elif name == "circle":
        corners = reference.ellipse_points(20, 20)
    else:
        corners = np.asarray(CORNERS[name], dtype=float)
    a, ab = corners, np.roll(corners, -1, axis=0) - corners
    along = np.einsum("pkj,kj->pk", points[:, None] - a, ab) / np.einsum("kj,kj->k", ab, ab)
    nearest = a + np.clip(along, 0, 1)[..., None] * ab
    return np.linalg.norm(points[:, None] - nearest, axis=2).min(axis=1)


HOLLOW_PROFILES = {**PROFILES, "circle": {"shape": "circle", "radius": 10}}


@pytest.mark.parametrize("name", sorted(HOLLOW_PROFILES))
def test_hollow_joint_of_each_profile_has_genus_1_and_its_wall_offset_inward(name: str) -> None:
    wall = 1.5
    data = {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 12},
        "end": {"center": [0, 0, 50], "direction": [0, 0, -1], "profile": HOLLOW_PROFILES[name]},
        "segments": 40,
        "samples": 8,
        "wall": wall,
    }
    joint = joint_of(data)
    assert joint.report.genus == 1 and joint.report.bodies == 1
    layout = joint.layout
    inner_ring = layout.inner.end.vertices
    # the inner end ring: its own 40 vertices (and, sampled at the circle's fractions too, more
    # on the sides between them), on the end plane, each own vertex `wall` inside
    assert layout.inner.end.segments == layout.outer.end.segments == 40
    assert len(inner_ring) == len(layout.inner.start.vertices) >= 40
    np.testing.assert_allclose(inner_ring[:, 2], 50.0, atol=1e-12)
    own = sampling(layout.inner.end.outline, 40).points
    assert shoelace(inner_ring[:, :2]) == pytest.approx(shoelace(own), rel=1e-12)
    kept = np.linalg.norm(inner_ring[:, None, :2] - own[None], axis=2).min(axis=1) < 1e-9
    assert kept.sum() == 40
    inner_ring = inner_ring[kept]
    distance = distance_to_outline(name, inner_ring[:, :2])
    if name == "points":
        # the L's reflex corner (4, 0) is mitred: its inner vertex (2.5, 1.5) is w·√2 from it
        reflex = np.all(np.abs(inner_ring[:, :2] - [4 - wall, wall]) < 1e-9, axis=1)
        assert reflex.sum() == 1
        assert distance[reflex][0] == pytest.approx(wall * np.sqrt(2), abs=1e-9)
        distance = distance[~reflex]
    np.testing.assert_allclose(distance, wall, atol=1e-9 if name in CORNERS else 2e-6)
    # and inside it, not outside: the inner ring encloses less area
    assert shoelace(inner_ring[:, :2]) < shoelace(layout.outer.end.vertices[:, :2])
    # vertex 0 on the seam ray +u (= +x here) for every shape but points (its first point)
    if name != "points":
        assert abs(inner_ring[0, 1]) < 1e-12 and inner_ring[0, 0] > 0


def arc_elbow(**changes) -> dict:
    import yaml

    data = yaml.safe_load((Path(__file__).parent.parent / "samples/arc-elbow.yaml").read_text())
    data.pop("segments"), data.pop("samples")
    return {**data, **changes}


def test_tolerance_on_the_arc_elbow_is_met_measured_and_near_the_fewest_vertices() -> None:
    from tubejoin.mesh.layout import joint_layout
    from tubejoin.mesh.resolution import deviation
    from tubejoin.mesh.rings import joint_frame

    tolerance = 0.01
    spec = parse_spec(arc_elbow(tolerance=tolerance))
    joint = tubejoin.build(spec)
    assert joint.report.passed, joint.report.failures
    layout = joint.layout
    n, samples = layout.start_segments, layout.samples
    assert layout.end_segments == n
    assert joint.deviation.maximum <= tolerance
    # against the exact torus (bend radius 40, tube radius 10): within the tolerance plus the
    # arc rule's own error, 2.7e-4 × the slice's bend radius, at vertices, edge midpoints and
    # centroids of the wall
    points = wall_probes(joint)
    axis = np.hypot(points[:, 0] - 40, points[:, 2])
    off_torus = np.abs(np.hypot(axis - 40, points[:, 1]) - 10)
    assert np.all(off_torus <= tolerance + 2.75e-4 * axis)
    # the fewest vertices that meet it: for each ring count, the fewest samples
    frame = joint_frame(spec)

    def meets(count: int, rows: int) -> bool:
        trial = joint_layout(spec, frame, start_segments=count, end_segments=count, samples=rows)
        return deviation(trial).maximum <= tolerance

    def fewest_samples(count: int) -> int:
        low, high = samples // 2, 2 * samples  # (samples // 2 never meets it: asserted below)
        while low < high:
            middle = (low + high) // 2
            low, high = (low, middle) if meets(count, middle) else (middle + 1, high)
        return low

    fewest = min(count * fewest_samples(count) for count in (int(n * f) for f in (0.8, 1, 1.25)))
    assert n * samples <= 1.5 * fewest
    assert not meets(int(n / 1.5), samples) and not meets(n, samples // 2)


def test_explicit_counts_win_over_the_tolerance() -> None:
    joint = tubejoin.build(parse_spec(arc_elbow(tolerance=0.01, samples=20)))
    assert joint.layout.samples == 20 and joint.layout.start_segments > 64
    joint = tubejoin.build(parse_spec(arc_elbow(tolerance=0.5, segments=48)))
    assert joint.layout.start_segments == 48 and joint.layout.end_segments == 48


def test_build_json_reports_the_counts_and_the_measured_deviation(tmp_path: Path) -> None:
    import yaml
    from click.testing import CliRunner

    from tubejoin.cli import main

    spec = tmp_path / "elbow.yaml"
    spec.write_text(yaml.safe_dump(arc_elbow(tolerance=0.05)))
    result = CliRunner().invoke(main, ["build", str(spec), "-o", str(tmp_path / "e.stl")])
    assert result.exit_code == 0, result.output
    assert ", deviation 0.0" in result.output and "segments 4" in result.output
    result = CliRunner().invoke(
        main, ["build", str(spec), "-o", str(tmp_path / "e.stl"), "--overwrite", "--json"]
    )
    report = json.loads(result.output)
    assert report["start_segments"] == report["end_segments"] >= 3
    assert report["samples"] >= 2
    assert 0 < report["deviation"] <= 0.05


def test_keys_pin_pairs_on_the_staircase() -> None:
    data = {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10, "segments": 16},
        "end": {"center": [0, 0, 40], "direction": [0, 0, -1], "radius": 8, "segments": 24},
        "keys": [[4, 9], [12, 15]],
        "samples": 4,
    }
    pinned = joint_of(data).layout.outer.pairs.tolist()
    free = joint_of({**data, "keys": None}).layout.outer.pairs.tolist()
    assert [4, 9] in pinned and [12, 15] in pinned
    assert [4, 9] not in free  # the arclength staircase pairs 4 with 6
    with pytest.raises(tubejoin.SpecError, match=r"keys\[1\]: \[3, 30\] is outside the rings"):
        parse_spec({**data, "keys": [[0, 0], [3, 30]]})


def test_a_radius_may_be_a_diameter_anywhere_but_not_both() -> None:
    polygon = {"shape": "polygon", "sides": 6, "diameter": 24}
    spec = parse_spec(
        {
            "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "diameter": 20},
            "end": {"center": [0, 0, 40], "direction": [0, 0, -1], "profile": polygon},
        }
    )
    assert spec.start.radius == 10.0 and spec.end.profile.params["radius"] == 12.0
    circle = {"shape": "circle", "radius": 5, "diameter": 10}
    with pytest.raises(
        tubejoin.SpecError, match=r"end\.profile\.diameter: give radius or diameter"
    ):
        parse_spec({**spec_data(), "end": {**spec_data()["end"], "profile": circle}})


def spec_data() -> dict:
    return {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
        "end": {"center": [0, 0, 40], "direction": [0, 0, -1]},
    }


def test_sections_from_python_value_objects() -> None:
    from tubejoin.spec import Profile, Spec, TubeEnd

    end = TubeEnd((0, 0, 40), (0, 0, -1), profile=Profile("ellipse", {"width": 30, "height": 16}))
    spec = Spec("oval", TubeEnd((0, 0, 0), (0, 0, 1), 10), end, segments=32, samples=4)
    joint = tubejoin.build(spec)
    assert joint.report.passed and joint.layout.end_segments == 32
    # the ellipse's ring also carries the circle's fractions (k/32), on its own polygon
    assert len(joint.layout.outer.end.vertices) > 32
    with pytest.raises(tubejoin.SpecError, match="radius: is required"):
        TubeEnd((0, 0, 0), (0, 0, 1))
