"""Exported normals split at creases (a fitting's junction) and stay smooth along its tubes.

The GLB is read back here by hand (its JSON and binary chunks), and the expectations are plain
geometry: a face's own normal beside a crease, the cylinder's radial direction along a tube.
"""

from __future__ import annotations

import json
import struct

import numpy as np
import pytest
from conftest import build_data, sample_data

import tubejoin
from tubejoin.exchange.texture import split_for_shading
from tubejoin.spec import parse_spec


def read_glb(data: bytes) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """POSITION, NORMAL and the triangles of a one-primitive GLB."""
    (json_length,) = struct.unpack("<I", data[12:16])
    tree = json.loads(data[20 : 20 + json_length])
    binary = data[20 + json_length + 8 :]
    primitive = tree["meshes"][0]["primitives"][0]

    def accessor(index: int, dtype: str, width: int) -> np.ndarray:
        view = tree["bufferViews"][tree["accessors"][index]["bufferView"]]
        chunk = binary[view["byteOffset"] : view["byteOffset"] + view["byteLength"]]
        return np.frombuffer(chunk, dtype=dtype).reshape(-1, width)

    positions = accessor(primitive["attributes"]["POSITION"], "<f4", 3).astype(np.float64)
    normals = accessor(primitive["attributes"]["NORMAL"], "<f4", 3).astype(np.float64)
    faces = accessor(primitive["indices"], "<u4", 3).astype(np.int64)
    return positions, normals, faces


def unit(vectors: np.ndarray) -> np.ndarray:
    return vectors / np.linalg.norm(vectors, axis=-1, keepdims=True)


def degrees_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.degrees(np.arccos(np.clip(np.sum(unit(a) * unit(b), axis=-1), -1.0, 1.0)))


def creased_faces(positions: np.ndarray, faces: np.ndarray, angle: float) -> np.ndarray:
    """Faces with an edge across which the neighbouring face turns by more than ``angle``
    (vertices matched by position, as the GLB splits them)."""
    _, welded = np.unique(positions, axis=0, return_inverse=True)
    welded = welded.reshape(-1)[faces]
    corners = positions[faces]
    normal = unit(np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]))
    edges = {}
    for face, (a, b, c) in enumerate(welded.tolist()):
        for edge in ((a, b), (b, c), (c, a)):
            edges.setdefault(frozenset(edge), []).append(face)
    creased = np.zeros(len(faces), dtype=bool)
    for sharing in edges.values():
        if len(sharing) == 2 and degrees_between(*normal[sharing]) > angle:
            creased[sharing] = True
    return creased


@pytest.mark.parametrize("name", ["tee", "reducing-tee"])
def test_faces_beside_a_tee_junction_keep_their_own_normals(name: str) -> None:
    fitting = tubejoin.build(parse_spec(sample_data(name)))
    positions, normals, faces = read_glb(fitting.encode("glb"))
    corners = positions[faces]
    own = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    junction = creased_faces(positions, faces, 45.0)
    assert junction.sum() >= 32  # both sides of the crease, all round
    off = degrees_between(normals[faces[junction]], own[junction][:, None, :])
    # smooth within each side (a 64-gon's facets turn 5.6°), not averaged across the crease
    # (up to 81° before, the normals averaged over both walls)
    assert off.max() < 8.0, off.max()


@pytest.mark.parametrize("segments", [64, 8])
def test_a_fitting_s_tubes_stay_smooth(segments: int) -> None:
    """Away from the junction the main run's normals are the cylinder's radial directions (the
    angle-weighted mean of a regular polygon's facets), also for an 8-sided run whose facets
    turn 45°: more than the default crease angle, but a smooth tube."""
    fitting = tubejoin.build(parse_spec({**sample_data("tee"), "segments": segments}))
    positions, normals, faces = read_glb(fitting.encode("glb"))
    # the root node is mm → m and +Z → +Y: the mesh data is in the spec's frame
    corners = positions[faces]
    own = unit(np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]))
    x, y, z = np.moveaxis(corners, -1, 0)
    wall = (np.abs(own[:, 0]) < 0.1)[:, None] & np.isclose(np.hypot(y, z), 10.0)
    main = wall & (np.abs(x) > 25.0)  # the main run's outer wall, away from the branch
    assert main.sum() >= 2 * segments
    radial = np.stack([np.zeros(main.sum()), y[main], z[main]], axis=1)
    assert degrees_between(normals[faces][main], radial).max() < 0.5


def test_a_smooth_elbow_is_split_as_before() -> None:
    """No crease on a smooth joint: the same vertex copies and normals with a crease angle as
    by its groups alone (the 64 × 32 elbow's counts: 32 rows of 65 round its wall, the seam
    column twice, and two flat caps of 64 and a centre)."""
    joint = build_data(sample_data("elbow"))
    by_groups = split_for_shading(joint.vertices, joint.faces, joint.groups, joint.texture)
    creased = split_for_shading(
        joint.vertices, joint.faces, joint.groups, joint.texture, crease=30.0
    )
    assert len(creased.vertices) == len(by_groups.vertices) == 32 * 65 + 2 * 64 + 2
    assert np.array_equal(creased.normals, by_groups.normals)
    assert np.array_equal(creased.faces, by_groups.faces)


def test_a_cube_in_one_group_splits_into_its_six_faces() -> None:
    """Every edge of a cube is a 90° crease: 4 copies per side, each with the side's normal."""
    import trimesh

    from tubejoin.exchange.normals import crease_fans

    cube = trimesh.creation.box()
    vertices = np.array(cube.vertices)
    faces = np.array(cube.faces)
    groups = np.zeros(len(faces), dtype=np.int64)
    for array in (vertices, faces, groups):
        array.flags.writeable = False  # and nothing is changed in place
    fans = crease_fans(vertices, faces, groups, 30.0)
    assert fans.shape == faces.shape and fans.max() == 2  # three sides meet at each corner
    shaded = split_for_shading(vertices, faces, groups, crease=30.0)
    assert len(shaded.vertices) == 24
    np.testing.assert_allclose(
        shaded.normals[shaded.faces],
        np.repeat(np.asarray(cube.face_normals)[:, None, :], 3, axis=1),
        atol=1e-12,
    )
    # a crease angle above 90° keeps the cube smooth: one copy per corner, as by groups
    assert len(split_for_shading(vertices, faces, groups, crease=100.0).vertices) == 8
