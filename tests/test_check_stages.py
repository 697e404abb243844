"""The check stops at the first failing stage, and a report's genus is per body (issue 25 §6, §7).

Behaviour, not time: the exact self-intersection test is replaced by one that fails the test if
called, and the pairs tested are counted.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import trimesh
from click.testing import CliRunner

from tubejoin.checks import check, intersect
from tubejoin.checks.broad import box_pairs
from tubejoin.checks.manifold import MAX_LISTED
from tubejoin.cli import main


def candidate_count(vertices, faces) -> int:
    """How many box-overlapping pairs the broad phase hands on."""
    triangles = np.asarray(vertices, dtype=np.float64)[np.asarray(faces, dtype=np.int64)]
    return sum(len(pairs) for pairs in box_pairs(triangles.min(axis=1), triangles.max(axis=1)))


def _never(*args, **kwargs):
    raise AssertionError("the self-intersection test ran on a mesh that had already failed")


def _box():
    mesh = trimesh.creation.box()
    return np.asarray(mesh.vertices, float), np.asarray(mesh.faces)


def _torus():
    mesh = trimesh.creation.annulus(0.5, 1.0, 1.0, sections=24)
    return np.asarray(mesh.vertices, float) + np.array([5.0, 0.0, 0.0]), np.asarray(mesh.faces)


def _two_bodies():
    (v1, f1), (v2, f2) = _box(), _torus()
    return np.concatenate([v1, v2]), np.concatenate([f1, f2 + len(v1)])


@pytest.mark.parametrize(
    ("case", "options", "message"),
    [
        ("inside-out", {}, "inside out"),
        ("genus", {"expected_genus": 1}, "genus 0, expected 1"),
        ("bodies", {}, "2 separate bodies, expected 1"),
    ],
)
def test_a_mesh_that_failed_an_earlier_stage_is_not_tested_for_intersection(
    monkeypatch, case, options, message
):
    vertices, faces = _two_bodies() if case == "bodies" else _box()
    if case == "inside-out":
        faces = faces[:, ::-1]
    monkeypatch.setattr(intersect, "self_intersections", _never)
    report = check(vertices, faces, **options)
    assert report.failures == [next(f for f in report.failures if message in f)]
    assert report.intersections is None


def test_a_mesh_that_passed_the_earlier_stages_is_tested(monkeypatch):
    calls = []
    real = intersect.self_intersections
    monkeypatch.setattr(
        intersect, "self_intersections", lambda *a, **k: calls.append(1) or real(*a, **k)
    )
    report = check(*_box(), expected_genus=0)
    assert report.passed and report.intersections == 0 and calls == [1]


def _crossing_spheres():
    """Two dense spheres through each other, as one mesh: hundreds of crossing pairs."""
    a = trimesh.creation.icosphere(subdivisions=4)
    b = trimesh.creation.icosphere(subdivisions=4)
    b.apply_translation([0.7, 0.31, 0.17])
    vertices = np.concatenate([a.vertices, b.vertices])
    return vertices, np.concatenate([a.faces, b.faces + len(a.vertices)])


def test_a_heavily_self_intersecting_mesh_stops_at_the_listed_pairs(monkeypatch):
    vertices, faces = _crossing_spheres()
    every = intersect.self_intersections(vertices, faces)
    assert len(every) > 10 * MAX_LISTED
    tested = []
    real = intersect.TriangleTests.intersecting
    monkeypatch.setattr(
        intersect.TriangleTests,
        "intersecting",
        lambda self, pairs: tested.append(len(pairs)) or real(self, pairs),
    )
    report = check(vertices, faces, expected_bodies=None)
    assert report.intersections_at_least
    assert MAX_LISTED <= report.intersections < len(every)
    assert len(report.intersecting_faces) == MAX_LISTED
    assert {tuple(p) for p in report.intersecting_faces} <= {tuple(p) for p in every.tolist()}
    assert (
        f"self-intersection: at least {report.intersections:,} triangle pairs"
        in (report.failures[0])
    )
    assert sum(tested) < candidate_count(vertices, faces)


def test_a_mesh_with_few_pairs_gives_their_exact_count():
    vertices, faces = _crossing_spheres()
    every = intersect.self_intersections(vertices, faces)
    found = intersect.self_intersections(vertices, faces, limit=len(every) + 1)
    assert found.tolist() == every.tolist()


def test_two_bodies_report_genus_per_body_not_minus_one(tmp_path):
    vertices, faces = _two_bodies()
    report = check(vertices, faces, expected_bodies=None, expected_genus=0)
    assert report.genus is None
    assert sorted(report.body_genus) == [0, 1]  # a box and a torus
    assert report.passed  # the genus of several bodies is not compared
    path = tmp_path / "two.stl"
    trimesh.Trimesh(vertices, faces, process=False).export(path)
    text = CliRunner().invoke(main, ["check", "--any-bodies", str(path)])
    assert text.exit_code == 0, text.output
    assert "2 bodies, genus " in text.output and "(per body)" in text.output
    assert "genus -1" not in text.output
    data = CliRunner().invoke(main, ["check", "--any-bodies", "--json", str(path)])
    (result,) = json.loads(data.output)
    assert result["genus"] is None and sorted(result["body_genus"]) == [0, 1]
    assert check(*_box()).body_genus == [0]
