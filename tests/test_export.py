"""Formats: what each writes, that it reads back as the same solid, and atomic writes."""

from __future__ import annotations

import json
import os
import shutil
import struct
import subprocess
from pathlib import Path

import numpy as np
import pytest
import trimesh
from conftest import ROOT, SPEC_SAMPLES, build_data, sample_data

import tubejoin
from tubejoin.errors import CheckFailed, OutputExists, SpecError
from tubejoin.exchange import write_atomic
from tubejoin.exchange.normals import split_by_groups


@pytest.fixture(scope="module")
def hollow() -> tubejoin.Joint:
    return build_data(sample_data("hollow-elbow"), segments=32, samples=12)


def test_binary_stl_reads_back_watertight_with_outward_normals(tmp_path: Path, hollow) -> None:
    path = tmp_path / "j.stl"
    hollow.export(path)
    data = path.read_bytes()
    assert not data.startswith(b"solid")  # never mistaken for ASCII STL
    (count,) = struct.unpack("<I", data[80:84])
    assert count == len(hollow.faces) and len(data) == 84 + 50 * count
    mesh = trimesh.load(path, file_type="stl", process=False)
    mesh.merge_vertices()
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert mesh.volume == pytest.approx(hollow.report.volume, rel=1e-5)
    report = tubejoin.check(mesh.vertices, mesh.faces, expected_genus=1)
    assert report.passed, report.failures
    # stored facet normals point away from the solid: along the face's outward winding
    records = np.frombuffer(data[84:], dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    winding = np.cross(
        records["v"][:, 1] - records["v"][:, 0], records["v"][:, 2] - records["v"][:, 0]
    )
    assert np.all(np.einsum("ij,ij->i", records["n"], winding) > 0)


@pytest.mark.parametrize("suffix", [".glb", ".gltf", ".obj", ".ply"])
def test_formats_read_back_as_the_same_solid(tmp_path: Path, hollow, suffix: str) -> None:
    path = tmp_path / f"j{suffix}"
    hollow.export(path)
    mesh = trimesh.load(path, force="mesh", process=False)
    mesh.merge_vertices()
    report = tubejoin.check(mesh.vertices, mesh.faces, expected_genus=1)
    assert report.passed, report.failures
    assert report.volume == pytest.approx(hollow.report.volume, rel=1e-5)


def test_gltf_has_normals_units_and_the_name(tmp_path: Path) -> None:
    joint = build_data(sample_data("elbow"), units="in", segments=16, samples=6)
    path = tmp_path / "j.gltf"
    joint.export(path)
    tree = json.loads(path.read_text())
    assert tree["asset"]["extras"] == {"units": "in", "name": "elbow"}
    assert tree["asset"]["version"] == "2.0"
    primitive = tree["meshes"][0]["primitives"][0]
    assert "NORMAL" in primitive["attributes"]
    assert tree["buffers"][0]["uri"].startswith("data:application/octet-stream;base64,")


def test_shading_normals_are_smooth_on_walls_and_flat_on_caps() -> None:
    joint = build_data(sample_data("reducer"), segments=24, samples=8)
    vertices, faces, normals = split_by_groups(joint.vertices, joint.faces, joint.groups)
    cap_vertices = np.unique(faces[joint.groups == 1])
    np.testing.assert_allclose(
        normals[cap_vertices], np.tile([0, 0, -1.0], (len(cap_vertices), 1)), atol=1e-12
    )
    wall_vertices = np.unique(faces[joint.groups == 0])
    first_ring = wall_vertices[np.isclose(vertices[wall_vertices, 2], 0.0)]
    radial = vertices[first_ring] / np.linalg.norm(vertices[first_ring], axis=1, keepdims=True)
    # the reducer narrows, so the wall normal tilts toward +z; but it is radial in x-y
    xy = normals[first_ring, :2] / np.linalg.norm(normals[first_ring, :2], axis=1, keepdims=True)
    np.testing.assert_allclose(xy, radial[:, :2], atol=1e-9)
    assert len(vertices) == len(joint.vertices) + 2 * 24  # each ring used by a cap is split once


def _validator() -> Path | None:
    env = os.environ.get("TUBEJOIN_GLTF_VALIDATOR")
    candidates = [Path(env)] if env else []
    candidates += [
        ROOT / ".ci/node/node_modules/gltf-validator",
        ROOT / "node_modules/gltf-validator",
    ]
    return next((c for c in candidates if (c / "index.js").exists()), None)


VALIDATOR = _validator()
NODE = shutil.which("node")


@pytest.mark.skipif(
    NODE is None or VALIDATOR is None,
    reason="glTF validator not found: needs node and "
    "`npm install --prefix .ci/node gltf-validator` (or TUBEJOIN_GLTF_VALIDATOR=<package dir>); "
    ".ci/run installs it",
)
@pytest.mark.parametrize("path", SPEC_SAMPLES, ids=lambda p: p.stem)
def test_khronos_validator_reports_no_errors_and_no_warnings(tmp_path: Path, path: Path) -> None:
    joint = tubejoin.build(tubejoin.load_spec(path))
    outputs = [tmp_path / f"{joint.name}.glb", tmp_path / f"{joint.name}.gltf"]
    for output in outputs:
        joint.export(output)
        result = subprocess.run(
            [NODE, str(ROOT / "tests/gltf_validate.mjs"), str(VALIDATOR), str(output)],
            capture_output=True,
            text=True,
            check=True,
        )
        issues = json.loads(result.stdout)
        assert (issues["numErrors"], issues["numWarnings"]) == (0, 0), issues["messages"]
        assert (issues["numInfos"], issues["numHints"]) == (0, 0), issues["messages"]


def test_exports_are_deterministic(tmp_path: Path) -> None:
    for fmt in ("stl", "glb", "gltf", "obj", "ply"):
        first = build_data(sample_data("skew"), segments=16, samples=6).encode(fmt)
        second = build_data(sample_data("skew"), segments=16, samples=6).encode(fmt)
        assert first == second, fmt


def test_export_refuses_to_overwrite_and_leaves_the_file(tmp_path: Path, hollow) -> None:
    path = tmp_path / "j.stl"
    path.write_bytes(b"keep me")
    with pytest.raises(OutputExists):
        hollow.export(path)
    assert path.read_bytes() == b"keep me"
    hollow.export(path, overwrite=True)
    assert path.stat().st_size == 84 + 50 * len(hollow.faces)


def test_unknown_format_is_a_usage_error(tmp_path: Path, hollow) -> None:
    with pytest.raises(SpecError, match=r"unknown format 'step'"):
        hollow.export(tmp_path / "j.step")


def test_a_joint_that_failed_its_check_cannot_be_exported(tmp_path: Path) -> None:
    joint = build_data(sample_data("elbow"), segments=8, samples=4)
    broken = tubejoin.Joint(
        joint.spec,
        joint.frame,
        joint.vertices,
        joint.faces[:-1],
        joint.groups[:-1],
        tubejoin.check(joint.vertices, joint.faces[:-1]),
        0.0,
    )
    with pytest.raises(CheckFailed, match="status NotManifold"):
        broken.export(tmp_path / "j.stl")
    assert list(tmp_path.iterdir()) == []


def test_write_atomic_leaves_no_temporary_file_behind_on_failure(tmp_path: Path) -> None:
    class Boom(bytes):
        pass

    target = tmp_path / "out.stl"
    with pytest.raises(TypeError):
        write_atomic(target, object())  # type: ignore[arg-type]
    assert list(tmp_path.iterdir()) == []
    write_atomic(target, Boom(b"abc"))
    assert target.read_bytes() == b"abc"
    assert [p.name for p in tmp_path.iterdir()] == ["out.stl"]
