"""Shared fixtures: the bundled samples and small builders."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

import tubejoin
from tubejoin.spec import parse_spec

ROOT = Path(__file__).resolve().parent.parent
SAMPLES = ROOT / "samples"
SPEC_SAMPLES = sorted(
    p for p in SAMPLES.glob("*.yaml") if "joints" not in yaml.safe_load(p.read_text())
)
JOINT_SAMPLES = [p for p in SPEC_SAMPLES if "end" in yaml.safe_load(p.read_text())]
"""Samples of one joint (``start``/``end``); the others are runs and fittings (issue 10)."""


def sample_data(name: str) -> dict[str, Any]:
    """A sample spec as plain data (parsed independently of tubejoin's loader)."""
    return yaml.safe_load((SAMPLES / f"{name}.yaml").read_text())


def with_changes(data: dict[str, Any], **changes: Any) -> dict[str, Any]:
    """A deep copy of ``data`` with top-level keys replaced (``None`` removes a key)."""
    result = copy.deepcopy(data)
    for key, value in changes.items():
        if value is None:
            result.pop(key, None)
        else:
            result[key] = value
    return result


def build_data(data: dict[str, Any], **changes: Any) -> tubejoin.Joint:
    """Build a joint from plain spec data."""
    return tubejoin.build(parse_spec(with_changes(data, **changes), default_name="test"))


def wall_probes(joint: tubejoin.Joint) -> np.ndarray:
    """Vertices, edge midpoints and centroids of the wall triangles (group 0): the points a
    deviation from the smooth wall is measured at."""
    walls = joint.faces[joint.groups == 0]
    corners = joint.vertices[walls]
    midpoints = ((corners + np.roll(corners, 1, axis=1)) / 2).reshape(-1, 3)
    return np.concatenate([joint.vertices[np.unique(walls)], midpoints, corners.mean(axis=1)])


@pytest.fixture
def elbow_data() -> dict[str, Any]:
    return sample_data("elbow")


def box(low, high):
    """A closed, outward-wound axis-aligned box: ``(8, 3)`` vertices and ``(12, 3)`` faces."""
    low, high = np.asarray(low, float), np.asarray(high, float)
    corners = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    vertices = low + corners * (high - low)
    faces = np.array(
        [
            [0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5],
            [0, 4, 5], [0, 5, 1], [2, 3, 7], [2, 7, 6],
            [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3],
        ]
    )  # fmt: skip
    return vertices, faces


def brute_force_intersections(vertices, faces):
    """Every pair of faces that meet beyond the vertices they share, by testing all pairs.

    Independent of :mod:`tubejoin.checks.intersect`: two non-coplanar triangles meet iff an edge of
    one crosses the other, tested with signed tetrahedron volumes; two sharing one vertex meet
    elsewhere iff the edge of one opposite that vertex crosses the other. Coplanar pairs and pairs
    sharing an edge are not handled (the meshes used here have none that meet).
    """
    v = np.asarray(vertices, float)
    f = np.asarray(faces)
    a, b = np.triu_indices(len(f), k=1)
    common = (f[a][:, :, None] == f[b][:, None, :]).any(axis=2)  # corners of f[a] in f[b]
    shared = common.sum(axis=1)
    hit = np.zeros(len(a), bool)
    for first, second in ((a, b), (b, a)):
        tri = v[f[second]]
        for i, j in ((0, 1), (1, 2), (2, 0)):
            p, q = v[f[first][:, i]], v[f[first][:, j]]
            hit |= (shared == 0) & _segment_hits_triangle(p, q, tri)
    # one shared vertex: each face's edge opposite it against the other face
    single = np.flatnonzero(shared == 1)
    fa, fb = f[a[single]], f[b[single]]
    for one, other in ((fa, fb), (fb, fa)):
        mine = ~(one[:, :, None] == other[:, None, :]).any(axis=2)
        ends = one[mine].reshape(-1, 2)
        hit[single] |= _segment_hits_triangle(v[ends[:, 0]], v[ends[:, 1]], v[other])
    return np.stack([a[hit], b[hit]], axis=1)


def _volume(a, b, c, d):
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a)


def _segment_hits_triangle(p, q, tri):
    x, y, z = tri[:, 0], tri[:, 1], tri[:, 2]
    sp, sq = _volume(x, y, z, p), _volume(x, y, z, q)
    normal = np.linalg.norm(np.cross(y - x, z - x), axis=1)
    tolerance = 1e-9 * normal * np.linalg.norm(q - p, axis=1)
    sp, sq = (np.where(np.abs(s) <= tolerance, 0.0, s) for s in (sp, sq))
    crosses = sp * sq <= 0
    crosses &= ~((sp == 0) & (sq == 0))
    e1, e2, e3 = _volume(p, q, x, y), _volume(p, q, y, z), _volume(p, q, z, x)
    inside = ((e1 >= 0) & (e2 >= 0) & (e3 >= 0)) | ((e1 <= 0) & (e2 <= 0) & (e3 <= 0))
    return crosses & inside
