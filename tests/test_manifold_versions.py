"""What changed in manifold3d 4: a mesh that is not a manifold raises instead of carrying a
status, and ``triangulate`` returns zero-area ears for a vertex on a straight side. Both must
leave tubejoin's answers as they were with manifold3d 3."""

from __future__ import annotations

import json

import manifold3d
import numpy as np
import pytest
import trimesh
from click.testing import CliRunner
from conftest import box, build_data

from tubejoin.checks import as_stored, check
from tubejoin.cli import main
from tubejoin.mesh.loft import polygon_cap_faces


def test_an_open_mesh_is_reported_not_raised() -> None:
    vertices, faces = box([0, 0, 0], [1, 1, 1])
    report = check(vertices, faces[1:])
    assert report.status == "NotManifold"
    assert not report.passed
    assert report.failures == ["manifold3d status NotManifold (not a closed, oriented 2-manifold)"]


def test_check_goes_on_past_a_mesh_manifold3d_refuses(tmp_path) -> None:
    vertices, faces = box([0, 0, 0], [1, 1, 1])
    paths = []
    for name, mesh_faces in (("good", faces), ("open", faces[1:]), ("good2", faces)):
        path = tmp_path / f"{name}.stl"
        trimesh.Trimesh(vertices, mesh_faces, process=False).export(path)
        paths.append(str(path))
    result = CliRunner().invoke(main, ["check", *paths])
    assert result.exit_code == 1, result.output
    lines = result.output.splitlines()
    assert len([line for line in lines if line.startswith(paths[0])]) == 1
    assert any(line.startswith(paths[1]) and "NotManifold" in line for line in lines), lines
    assert any(line.startswith(paths[2]) for line in lines), lines
    reports = json.loads(CliRunner().invoke(main, ["check", "--json", *paths]).output)
    assert [report["passed"] for report in reports] == [True, False, True]
    assert reports[1]["status"] == "NotManifold"


def boundary_edges(faces: np.ndarray) -> set[tuple[int, int]]:
    """Directed edges of ``faces`` whose reverse is not an edge too."""
    edges = {
        (int(a), int(b)) for f in faces for a, b in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0]))
    }
    return {edge for edge in edges if edge[::-1] not in edges}


@pytest.mark.parametrize("facing_travel", [True, False])
def test_a_cap_with_a_zero_area_ear_is_wound_as_the_ring(monkeypatch, facing_travel) -> None:
    # a square with vertex 1 on its bottom side; the triangulation manifold3d 4 gives, with the
    # ear (0, 1, 2) of zero area, wound as the rest (counter-clockwise)
    profile = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]])
    triangulation = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 4]])
    monkeypatch.setattr(manifold3d, "triangulate", lambda polygons: triangulation)
    faces = polygon_cap_faces(profile, 10, facing_travel=facing_travel)
    ring = {(10 + k, 10 + (k + 1) % 5) for k in range(5)}
    expected = ring if facing_travel else {edge[::-1] for edge in ring}
    assert boundary_edges(faces) == expected
    assert len(faces) == 3
    # and no triangle is flat: one would touch the wall face meeting the ring at vertex 1
    corners = profile[faces - 10]
    ab, ac = corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
    areas = (ab[:, 0] * ac[:, 1] - ab[:, 1] * ac[:, 0]) / 2
    assert np.sort(np.abs(areas)).tolist() == [1.0, 1.0, 2.0]


def test_a_triangle_end_with_a_vertex_on_a_side_builds_a_closed_solid() -> None:
    # segments: 4 on a triangle puts one ring vertex on a straight side: the cap's zero-area ear
    data = {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
        "end": {
            "center": [0, 0, 30],
            "direction": [0, 0, -1],
            "profile": {"shape": "polygon", "sides": 3, "radius": 11},
        },
        "segments": 4,
        "samples": 2,
    }
    joint = build_data(data)
    assert joint.report.passed, joint.report.failures
    mesh = trimesh.Trimesh(joint.vertices, joint.faces, process=False)
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert mesh.volume > 0
    # the check measures the mesh as written (float32 coordinates)
    stored = trimesh.Trimesh(as_stored(joint.vertices), joint.faces, process=False)
    assert joint.report.volume == pytest.approx(stored.volume, rel=1e-9)
