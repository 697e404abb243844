"""Sections: any closed profile at either end, staircases between different vertex counts."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest

import tubejoin
from tubejoin.mesh.loft import TubeShape, strip_faces, tube_faces
from tubejoin.mesh.segment import loft_rings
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


def test_loft_between_given_rings_keeps_their_vertices_and_closes_with_caps() -> None:
    import manifold3d

    start, end = ring(10.0, 16, 0.0), ring(8.0, 24, 30.0)
    # a monotone staircase: every 2 start vertices meet 3 end vertices (i, j, both)
    block = [(0, 0), (0, 1), (1, 2)]
    pairs = np.array([(i + 2 * b, j + 3 * b) for b in range(8) for i, j in block])
    up = np.array([0.0, 0.0, 1.0])
    vertices, faces = loft_rings(start, end, up, up, pairs, samples=6)
    np.testing.assert_array_equal(vertices[:16], start)
    np.testing.assert_array_equal(vertices[-24:], end)
    assert len(vertices) == 16 + 4 * 24 + 24
    # close the open tube with two fans and check it is a solid of genus 0
    n = len(vertices)
    centres = np.array([[0.0, 0, 0], [0, 0, 30.0]])
    k16, k24 = np.arange(16), np.arange(24)
    start_cap = np.stack([np.full(16, n), (k16 + 1) % 16, k16], 1)
    end_cap = np.stack([np.full(24, n + 1), n - 24 + k24, n - 24 + (k24 + 1) % 24], 1)
    mesh = manifold3d.Manifold(
        manifold3d.Mesh(
            vert_properties=np.concatenate([vertices, centres]).astype(np.float32),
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
