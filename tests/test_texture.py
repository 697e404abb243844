"""Texture coordinates: u round the rings with the seam duplicated, v along the centre curve,
planar caps and rims at the same texel density, nothing mirrored, and what the files store."""

from __future__ import annotations

import json
import struct

import numpy as np
import pytest
from conftest import build_data, sample_data

import tubejoin
from tubejoin.exchange.texture import split_for_shading


def shaded(joint):
    return split_for_shading(joint.vertices, joint.faces, joint.groups, joint.texture)


def uv_winding(mesh) -> np.ndarray:
    """Twice the signed area of every face in texture space (positive: counter-clockwise)."""
    a, b, c = (mesh.uv[mesh.faces[:, i]] for i in range(3))
    return (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])


@pytest.mark.parametrize("name", ["elbow", "hollow-elbow", "s-offset"])
def test_u_runs_round_every_ring_with_the_seam_duplicated(name: str) -> None:
    joint = build_data(sample_data(name), segments=12, samples=5)
    mesh = shaded(joint)
    n = joint.spec.segments
    walls = (0, 1) if joint.spec.hollow else (0,)
    in_wall = np.isin(joint.groups, walls)
    copies = np.unique(mesh.faces[in_wall])
    grid = mesh.source[copies]
    u = mesh.uv[copies, 0]
    ring = grid // n  # rows of every wall (an inner grid follows the outer one)
    for row in np.unique(ring):
        values = np.sort(u[ring == row])
        np.testing.assert_allclose(values, np.arange(n + 1) / n, atol=1e-12)
    seam = copies[grid % n == 0]
    assert sorted(set(mesh.uv[seam, 0])) == [0.0, 1.0]  # vertex 0: once at u = 0, once at 1
    wall_u = mesh.uv[mesh.faces[in_wall], 0]
    assert np.ptp(wall_u, axis=1).max() == pytest.approx(1 / n)  # no face smears across


def test_u_follows_the_angle_round_the_start_ring() -> None:
    joint = build_data(sample_data("elbow"), segments=16, samples=5)  # seam +x, travel +z
    mesh = shaded(joint)
    wall = np.unique(mesh.faces[joint.groups == 0])
    first_ring = wall[mesh.source[wall] < 16]
    x, y = mesh.vertices[first_ring, 0], mesh.vertices[first_ring, 1]
    angle = np.arctan2(y, x) % (2 * np.pi) / (2 * np.pi)
    u = mesh.uv[first_ring, 0]
    np.testing.assert_allclose(np.where(u == 1.0, 1.0, angle), u, atol=1e-12)


def test_v_times_the_mean_circumference_is_the_arc_length_of_a_bend() -> None:
    # the arc elbow's centre curve is a quarter circle of radius 40 about (40, 0, 0)
    joint = build_data(sample_data("arc-elbow"), segments=48, samples=24)
    mesh = shaded(joint)
    wall = np.unique(mesh.faces[joint.groups == 0])
    row = mesh.source[wall] // 48
    circumference = 2 * np.pi * 10
    rows = np.unique(row)
    v = np.array([mesh.uv[wall[row == r], 1].mean() for r in rows])
    spread = np.array([np.ptp(mesh.uv[wall[row == r], 1]) for r in rows])
    assert spread.max() == 0.0  # every vertex of a ring has the same v
    centers = np.array([joint.vertices[r * 48 : (r + 1) * 48].mean(axis=0) for r in rows])
    offsets = centers - [40, 0, 0]
    angle = np.arctan2(offsets[:, 2], -offsets[:, 0])  # 0 at the start ring, π/2 at the end
    arc = 40 * angle
    assert v[0] == 0.0
    np.testing.assert_allclose((v[1:] - v[0]) * circumference, arc[1:] - arc[0], rtol=1e-3)
    assert (v[-1] - v[0]) * circumference == pytest.approx(40 * np.pi / 2, rel=1e-3)


def test_stubs_extend_v_by_their_length() -> None:
    joint = build_data(sample_data("s-offset"), segments=12, samples=6)
    extend_start, extend_end = joint.spec.start.extend, joint.spec.end.extend
    assert extend_start > 0 and extend_end > 0
    mesh = shaded(joint)
    circumference = np.pi * (joint.spec.start.radius + joint.spec.end.radius)
    wall = np.unique(mesh.faces[joint.groups == 0])
    row = mesh.source[wall] // 12
    v = np.array([mesh.uv[wall[row == r], 1][0] for r in np.unique(row)]) * circumference
    assert v[0] == 0.0
    assert v[1] == pytest.approx(extend_start, rel=1e-12)
    assert v[-1] - v[-2] == pytest.approx(extend_end, rel=1e-12)


def test_caps_are_planar_at_the_wall_texel_density() -> None:
    joint = build_data(sample_data("elbow"), segments=16, samples=5)
    mesh = shaded(joint)
    cap = np.unique(mesh.faces[joint.groups == 1])  # the start cap: z = 0, facing -z
    circumference = 2 * np.pi * 10
    x, y = mesh.vertices[cap, 0], mesh.vertices[cap, 1]
    # axes: the seam +x and (-z) × x = -y, so that the texture is not mirrored seen from outside
    np.testing.assert_allclose(mesh.uv[cap] * circumference, np.stack([x, -y], 1), atol=1e-12)


@pytest.mark.parametrize("name", ["elbow", "hollow-elbow", "skew", "u-turn"])
def test_no_face_is_mirrored_in_texture_space(name: str) -> None:
    joint = build_data(sample_data(name), segments=16, samples=8)
    assert np.all(uv_winding(shaded(joint)) > 0)


def test_inner_wall_tiles_by_its_own_circumference() -> None:
    joint = build_data(sample_data("hollow-elbow"), segments=16, samples=5)
    layout = joint.texture
    radius, wall = joint.spec.start.radius, joint.spec.wall
    np.testing.assert_allclose(
        layout.tile, 2 * np.pi * np.array([radius, radius - wall, radius, radius])
    )


def _glb_accessor(data: bytes, index: int) -> np.ndarray:
    (json_length,) = struct.unpack("<I", data[12:16])
    tree = json.loads(data[20 : 20 + json_length])
    binary = data[20 + json_length + 8 :]
    accessor = tree["accessors"][index]
    view = tree["bufferViews"][accessor["bufferView"]]
    width = {"VEC2": 2, "VEC3": 3}[accessor["type"]]
    chunk = binary[view["byteOffset"] : view["byteOffset"] + view["byteLength"]]
    return np.frombuffer(chunk, dtype="<f4").reshape(-1, width)


def test_files_store_the_coordinates_glTF_with_v_flipped_obj_as_they_are() -> None:
    joint = build_data(sample_data("hollow-elbow"), segments=12, samples=5)
    mesh = shaded(joint)
    data = joint.encode("glb")
    (json_length,) = struct.unpack("<I", data[12:16])
    attributes = json.loads(data[20 : 20 + json_length])["meshes"][0]["primitives"][0]
    texcoord = _glb_accessor(data, attributes["attributes"]["TEXCOORD_0"])
    np.testing.assert_allclose(texcoord[:, 0], mesh.uv[:, 0], atol=1e-6)
    np.testing.assert_allclose(texcoord[:, 1], 1 - mesh.uv[:, 1], atol=1e-6)  # origin top left
    lines = joint.encode("obj").decode().splitlines()
    vt = np.array([line.split()[1:] for line in lines if line.startswith("vt ")], float)
    np.testing.assert_allclose(vt, mesh.uv, atol=1e-6)


PROFILE_REDUCER = {
    "name": "rect-to-round",
    "start": {
        "center": [0, 0, 0],
        "direction": [0, 0, 1],
        "profile": {"shape": "rectangle", "width": 16, "height": 10, "corner": 2},
        "segments": 24,
    },
    "end": {"center": [40, 0, 40], "direction": [-1, 0, 0], "radius": 6, "segments": 16},
    "samples": 10,
    "bias": "arc",
}


@pytest.mark.parametrize("wall", [None, 1.0])
def test_profiles_with_different_vertex_counts_get_the_same_layout_rules(wall) -> None:
    from tubejoin.spec import parse_spec

    data = dict(PROFILE_REDUCER, **({"wall": wall} if wall else {}))
    joint = tubejoin.build(parse_spec(data))
    assert joint.report.passed, joint.report.failures
    mesh = shaded(joint)
    assert np.all(uv_winding(mesh) > 0)  # nothing mirrored, no face across the seam backwards
    walls = (0, 1) if wall else (0,)
    wall_u = mesh.uv[mesh.faces[np.isin(joint.groups, walls)], 0]
    assert np.ptp(wall_u, axis=1).max() < 0.2  # staircase faces span a step, not the seam
    start = joint.layout.outer.start
    first_ring = np.unique(mesh.faces[joint.groups == 0])
    first_ring = first_ring[mesh.source[first_ring] < start.count]
    u = mesh.uv[first_ring, 0] % 1.0  # the seam copy at u = 1 is vertex 0 again
    np.testing.assert_allclose(u, start.fractions[mesh.source[first_ring]], atol=1e-12)
    cap_group = 2 if wall else 1  # the start cap (or rim) lies in z = 0, facing -z
    cap = np.unique(mesh.faces[joint.groups == cap_group])
    tile = joint.texture.tile[cap_group]
    expected = np.stack([mesh.vertices[cap, 0], -mesh.vertices[cap, 1]], axis=1) / tile
    np.testing.assert_allclose(mesh.uv[cap], expected, atol=1e-12)


def last_ring_v(joint) -> float:
    mesh = shaded(joint)
    wall = np.unique(mesh.faces[joint.groups == 0])
    return float(mesh.uv[wall, 1].max())


def test_an_arc_u_turn_split_in_pieces_runs_v_along_the_half_circle() -> None:
    data = {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 8},
        "end": {"center": [40, 0, 0], "direction": [0, 0, 1], "radius": 8},
        "bias": "arc",
        "segments": 16,
        "samples": 12,
    }
    from tubejoin.spec import parse_spec

    joint = tubejoin.build(parse_spec(data, default_name="u"), self_check=False)
    assert joint.segment_count == 2  # lofted from two quarter turns
    length = last_ring_v(joint) * 2 * np.pi * 8
    assert length == pytest.approx(np.pi * 20, rel=1e-3)  # half a circle of bend radius 20
    assert np.all(uv_winding(shaded(joint)) > 0)


def test_an_open_run_runs_v_along_its_whole_centre_line() -> None:
    from tubejoin.spec import parse_spec

    run = tubejoin.build(parse_spec(sample_data("pipe-run")))
    straights = 80 + 60 + 60 + 40 + 50 + 30  # the reducer's centre is straight too
    bends = 3 * 30 * np.pi / 2 + 30 * np.pi / 4
    # ten segments; each section radius 10 but the reducer's end, 6
    tile = 2 * np.pi * (9 * 10 + (10 + 6) / 2) / 10
    assert run.texture.tile[0] == pytest.approx(tile, rel=1e-12)
    assert last_ring_v(run) * tile == pytest.approx(straights + bends, rel=1e-3)
    mesh = shaded(run)
    assert np.all(uv_winding(mesh) > 0)
    assert np.ptp(mesh.uv[mesh.faces[run.groups == 0], 0], axis=1).max() == pytest.approx(1 / 64)
