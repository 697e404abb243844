"""``tubejoin check`` on known-good and known-bad meshes."""

from __future__ import annotations

import json

import numpy as np
import pytest
import trimesh
from click.testing import CliRunner
from conftest import box

from tubejoin.cli import main
from tubejoin.mesh.build import build
from tubejoin.spec import load_spec


def write(path, vertices, faces):
    trimesh.Trimesh(vertices=vertices, faces=faces, process=False).export(path)
    return str(path)


def two_boxes(offset):
    v1, f1 = box([0, 0, 0], [2, 2, 2])
    v2, f2 = box(np.add([0, 0, 0], offset), np.add([2, 2, 2], offset))
    return np.concatenate([v1, v2]), np.concatenate([f1, f2 + 8])


@pytest.fixture
def meshes(tmp_path):
    vertices, faces = box([0, 0, 0], [1, 1, 1])
    return {
        "good": write(tmp_path / "good.stl", vertices, faces),
        "open": write(tmp_path / "open.stl", vertices, faces[1:]),
        "inside-out": write(tmp_path / "inside-out.ply", vertices, faces[:, ::-1]),
        "two-bodies": write(tmp_path / "two.obj", *two_boxes([5, 0, 0])),
        "crossing": write(tmp_path / "crossing.stl", *two_boxes([1, 1.2, 1.3])),
    }


@pytest.mark.parametrize(
    ("name", "options", "message"),
    [
        ("open", [], r"manifold3d status"),
        ("inside-out", [], r"inside out"),
        ("two-bodies", [], r"2 separate bodies"),
        # two bodies fail first (the self-intersection test is not run); accepted, they cross
        ("crossing", [], r"FAILED: 2 separate bodies, expected 1$"),
        ("crossing", ["--any-bodies"], r"self-intersection: \d+ triangle pairs, faces \d+"),
    ],
)
def test_bad_mesh_fails(meshes, name, options, message):
    result = CliRunner().invoke(main, ["check", *options, meshes[name]])
    assert result.exit_code == 1, result.output
    assert "FAILED" in result.output
    assert pytest.importorskip("re").search(message, result.output), result.output


def test_good_mesh_and_json(meshes):
    result = CliRunner().invoke(main, ["check", meshes["good"]])
    assert result.exit_code == 0, result.output
    assert "ok" in result.output
    result = CliRunner().invoke(main, ["check", "--json", meshes["good"], meshes["open"]])
    assert result.exit_code == 1
    reports = json.loads(result.output)
    assert [r["passed"] for r in reports] == [True, False]
    assert reports[0]["intersections"] == 0


def test_unreadable_file_is_a_failure(tmp_path, meshes):
    junk = tmp_path / "junk.stl"
    junk.write_bytes(b"\x00\x01 not a mesh")
    result = CliRunner().invoke(main, ["check", meshes["good"], str(junk)])
    assert result.exit_code == 1
    lines = result.output.strip().splitlines()
    assert len(lines) == 2
    assert lines[1] == f"{junk}: FAILED: holds no triangles"
    assert "Traceback" not in result.output


@pytest.mark.parametrize("fmt", ["stl", "glb", "obj", "ply"])
def test_built_samples_pass(tmp_path, fmt):
    built = build(load_spec("samples/hollow-elbow.yaml"))
    path = built.export(tmp_path / f"joint.{fmt}")
    result = CliRunner().invoke(main, ["check", path])
    assert result.exit_code == 0, result.output
    assert "genus 1" in result.output


def test_looping_joint_fails_build_and_writes_nothing(tmp_path):
    spec = tmp_path / "loop.yaml"
    spec.write_text(
        "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}\n"
        "end: {center: [40, 0, 40], direction: [-1, 0, 0], radius: 10}\n"
        "segments: 24\nsamples: 16\nbias: {kind: constant, length: 400}\n"
    )
    output = tmp_path / "loop.stl"
    result = CliRunner().invoke(main, ["build", str(spec), "-o", str(output)])
    assert result.exit_code == 1
    assert "self-intersection" in result.output and "wall slices" in result.output
    assert not output.exists()
    result = CliRunner().invoke(main, ["build", str(spec), "-o", str(output), "--no-self-check"])
    assert result.exit_code == 0 and output.exists()


def test_volume_far_from_the_centreline_estimate_fails():
    from tubejoin.checks import check
    from tubejoin.checks.volume import check_volume
    from tubejoin.spec import DEFAULT_VOLUME_BAND as BAND

    vertices, faces = box([0, 0, 0], [1, 1, 1])
    report = check(vertices, faces, self_check=False)  # the band stands in for the exact test
    assert check_volume(report, 3.0, None).passed  # a band turned off
    assert check_volume(check(vertices, faces), 3.0, BAND).passed  # the exact test passed it
    assert check_volume(report, 1.0, BAND).passed
    failed = check_volume(report, 3.0, BAND)
    assert failed.expected_volume == 3.0
    assert "0.33 × its centreline estimate" in failed.failures[0]


def test_check_without_the_self_check_says_so(tmp_path):
    built = build(load_spec("samples/reducer.yaml"))
    path = built.export(tmp_path / "joint.stl")
    result = CliRunner().invoke(main, ["check", path, "--no-self-check"])
    assert result.exit_code == 0, result.output
    assert result.output.strip().endswith("genus 0, self-intersection not checked")
