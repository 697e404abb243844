"""A union declares the meshes its faces come from (tubejoin.checks.proven): the checker skips
the pairs of two faces of one mesh it has itself found free of self-intersection, on exactly
those coordinates, and the answer is the one without the declaration."""

from __future__ import annotations

import numpy as np
import pytest

import tubejoin
from tubejoin.checks import as_stored
from tubejoin.checks.intersect import self_intersections
from tubejoin.checks.proven import is_proven, proven_clusters
from tubejoin.checks.structure import MeshStructure


def _tube(offset, segments=24, rows=6, radius=5.0, length=40.0, along=0):
    """A closed tube mesh (capped cylinder) along axis ``along``, shifted by ``offset``."""
    angle = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    z = np.linspace(0, length, rows)
    ring = np.stack([radius * np.cos(angle), radius * np.sin(angle)], axis=1)
    points = np.concatenate(
        [np.column_stack([np.tile(ring, (rows, 1)), np.repeat(z, segments)]), [[0, 0, 0]]]
    )
    points = np.concatenate([points, [[0, 0, length]]])
    faces = []
    for r in range(rows - 1):
        for k in range(segments):
            a, b = r * segments + k, r * segments + (k + 1) % segments
            c, d = b + segments, a + segments
            faces += [[a, b, c], [a, c, d]]
    bottom, top = rows * segments, rows * segments + 1
    for k in range(segments):
        faces.append([bottom, (k + 1) % segments, k])
        last = (rows - 1) * segments
        faces.append([top, last + k, last + (k + 1) % segments])
    order = np.roll(np.arange(3), -along)
    return points[:, order] + np.asarray(offset, float), np.array(faces, dtype=np.int64)


def _together(*meshes):
    vertices, faces, start = [], [], 0
    for v, f in meshes:
        vertices.append(v)
        faces.append(f + start)
        start += len(v)
    return np.concatenate(vertices), np.concatenate(faces)


def test_a_union_of_checked_parts_declares_them_and_finds_the_same_pairs():
    """The aquarium tee: its union keeps 60 % of its faces from its parts unchanged; the
    declared test finds what the plain one finds (nothing), and the parts' pairs are skipped."""
    built = tubejoin.build(tubejoin.load_spec("samples/aquarium-6mm-tee.yaml"))
    assert built.report.passed
    parts = tuple((as_stored(part.vertices), part.faces) for part in built.parts)
    assert all(is_proven(*part) for part in parts)
    stored = as_stored(built.vertices)
    clusters = proven_clusters(stored, built.faces, parts)
    kept = np.bincount(clusters[clusters >= 0], minlength=len(parts))
    assert (kept > 100).all() and kept.sum() > 0.5 * len(built.faces)
    declared = self_intersections(stored, built.faces, structure=MeshStructure(parts=parts))
    assert len(declared) == 0 == len(self_intersections(stored, built.faces))


def test_crossing_proven_parts_are_still_found_crossing():
    """Two tubes, each free of self-intersection, put through each other: declaring both
    skips only each tube's own pairs; every crossing pair is found, as without."""
    first, second = _tube([0, 0, 0]), _tube([-20, 0, 20], along=2)
    for mesh in (first, second):
        assert len(self_intersections(*mesh)) == 0  # remembered
    vertices, faces = _together(first, second)
    clusters = proven_clusters(vertices, faces, (first, second))
    np.testing.assert_array_equal(clusters, np.repeat([0, 1], [len(first[1]), len(second[1])]))
    plain = self_intersections(vertices, faces)
    declared = self_intersections(vertices, faces, structure=MeshStructure(parts=(first, second)))
    assert len(plain) > 0
    np.testing.assert_array_equal(declared, plain)
    limited = self_intersections(
        vertices, faces, structure=MeshStructure(parts=(first, second)), limit=5
    )
    np.testing.assert_array_equal(limited, self_intersections(vertices, faces, limit=5))


@pytest.mark.parametrize("how", ["never checked", "moved since", "self-intersecting"])
def test_a_part_the_checker_did_not_prove_is_not_used(how):
    """Only meshes the checker itself found free of self-intersection count: one it never
    checked, one changed since (a vertex moved by one float32 step), or one that failed."""
    radius = {"never checked": 4.1, "moved since": 4.2, "self-intersecting": 4.3}[how]
    vertices, faces = _tube([0, 0, 0], radius=radius)  # a mesh no other test checks
    if how == "moved since":
        assert len(self_intersections(vertices, faces)) == 0
        assert is_proven(vertices, faces)
        vertices = vertices.copy()
        vertices[3, 0] = np.nextafter(vertices[3, 0], np.inf)
    if how == "self-intersecting":
        vertices = vertices.copy()
        vertices[0] = [-8.0, 0.0, 0.0]  # a ring vertex pulled through the opposite wall
        assert len(self_intersections(vertices, faces)) > 0
    assert not is_proven(vertices, faces)
    clusters = proven_clusters(vertices, faces, [(vertices, faces)])
    assert (clusters == -1).all()
