"""Formats: what each writes, that it reads back as the same solid, and atomic writes."""

from __future__ import annotations

import json
import os
import shutil
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh
from conftest import ROOT, SPEC_SAMPLES, build_data, sample_data

import tubejoin
from tubejoin.errors import CheckFailed, OutputExists, SpecError
from tubejoin.exchange import EXPORTERS, write_atomic
from tubejoin.exchange.load import LOADERS, MESH_SUFFIXES
from tubejoin.exchange.texture import split_for_shading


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


METRES = {"mm": 0.001, "cm": 0.01, "m": 1.0, "in": 0.0254}  # glTF 2.0 §3.4: the unit is 1 m


def read_back(path: Path, units: str) -> trimesh.Trimesh:
    """The mesh trimesh reads from ``path``, scene graph applied, in the spec's units."""
    mesh = trimesh.load(path, force="mesh", process=False)
    if path.suffix in (".glb", ".gltf"):  # metres, +Y up: back to the spec's units
        mesh.apply_scale(1.0 / METRES[units])
    mesh.merge_vertices(merge_tex=True, merge_norm=True)
    return mesh


@pytest.mark.parametrize("fmt", ["stl", "glb", "gltf", "obj", "ply", "3mf"])
def test_every_format_reads_back_with_trimesh_to_the_same_volume(tmp_path: Path, fmt: str) -> None:
    joint = build_data(sample_data("hollow-elbow"), units="cm", segments=32, samples=12)
    path = tmp_path / f"j.{fmt}"
    joint.export(path)
    mesh = read_back(path, "cm")
    assert len(mesh.faces) == len(joint.faces)
    report = tubejoin.check(mesh.vertices, mesh.faces, expected_genus=1)
    assert report.passed, report.failures
    # the joint's own volume is that of its float32-rounded vertices, as every format stores them
    assert report.volume == pytest.approx(joint.report.volume, rel=1e-6)


def test_glb_is_in_metres_and_y_up_and_raw_keeps_the_spec_numbers(tmp_path: Path) -> None:
    joint = build_data(sample_data("elbow"), segments=16, samples=6)
    stored = joint.vertices.astype(np.float32).astype(np.float64)
    low, high = stored.min(axis=0), stored.max(axis=0)  # mm, +Z up: x -10…40, z 0…50
    joint.export(tmp_path / "m.glb")
    joint.export(tmp_path / "r.glb", gltf_frame="raw")
    viewed = trimesh.load(tmp_path / "m.glb", force="mesh", process=False)
    # +Z up becomes +Y up, +Y becomes -Z (a rotation, not a mirror), and mm become m
    expected_low = np.array([low[0], low[2], -high[1]]) * 0.001
    expected_high = np.array([high[0], high[2], -low[1]]) * 0.001
    np.testing.assert_allclose(viewed.bounds, [expected_low, expected_high], rtol=1e-6)
    assert viewed.bounds[1][1] == pytest.approx(0.050, rel=1e-6)  # the bend rises 50 mm along +Y
    raw = trimesh.load(tmp_path / "r.glb", force="mesh", process=False)
    np.testing.assert_allclose(raw.bounds, [low, high], rtol=1e-6)


def _glb_tree(data: bytes) -> dict:
    magic, version, length = struct.unpack("<4sII", data[:12])
    assert (magic, version, length) == (b"glTF", 2, len(data))
    (json_length,) = struct.unpack("<I", data[12:16])
    return json.loads(data[20 : 20 + json_length])


def test_glb_carries_normals_uvs_and_a_core_pbr_material() -> None:
    joint = build_data(sample_data("elbow"), segments=16, samples=6)
    tree = _glb_tree(joint.encode("glb"))
    primitive = tree["meshes"][0]["primitives"][0]
    assert set(primitive["attributes"]) == {"POSITION", "NORMAL", "TEXCOORD_0"}
    normal = tree["accessors"][primitive["attributes"]["NORMAL"]]
    assert (normal["type"], normal["componentType"]) == ("VEC3", 5126)
    assert normal["count"] == tree["accessors"][primitive["attributes"]["POSITION"]]["count"]
    material = tree["materials"][primitive["material"]]
    pbr = material["pbrMetallicRoughness"]
    assert pbr["metallicFactor"] == 0.0 and pbr["roughnessFactor"] == 0.5
    assert pbr["baseColorTexture"] == {"index": 0, "texCoord": 0}
    assert "extensionsUsed" not in tree and "extensions" not in material
    root, child = tree["nodes"]
    assert root["scale"] == [0.001] * 3 and child == {"name": "elbow-mesh", "mesh": 0}
    np.testing.assert_allclose(root["rotation"], [-np.sqrt(0.5), 0, 0, np.sqrt(0.5)])
    assert tree["scenes"][0]["nodes"] == [0] and root["children"] == [1]


@pytest.mark.parametrize(("units", "scale"), [("cm", 0.01), ("m", 1.0), ("in", 0.0254)])
def test_gltf_root_scale_follows_the_units(units: str, scale: float) -> None:
    joint = build_data(sample_data("elbow"), units=units, segments=8, samples=4)
    tree = json.loads(joint.encode("gltf"))
    assert tree["nodes"][0]["scale"] == [scale] * 3
    raw = json.loads(joint.encode("gltf", gltf_frame="raw"))
    assert "scale" not in raw["nodes"][0] and "rotation" not in raw["nodes"][0]
    assert raw["asset"]["extras"]["frame"] == "raw"


def test_unknown_gltf_frame_is_refused() -> None:
    joint = build_data(sample_data("elbow"), segments=8, samples=4)
    with pytest.raises(SpecError, match=r"gltf_frame: must be one of metres, raw"):
        joint.encode("glb", gltf_frame="y-up")


def test_obj_shares_positions_and_indexes_uvs_and_normals_separately() -> None:
    joint = build_data(sample_data("hollow-elbow"), segments=16, samples=6)
    lines = joint.encode("obj").decode().splitlines()
    kinds = [line.split(" ", 1)[0] for line in lines]
    assert kinds.count("v") == len(joint.vertices)  # positions stay shared
    assert kinds.count("f") == len(joint.faces)
    count = kinds.count("vt")
    assert count == kinds.count("vn") > len(joint.vertices)  # split at seams, caps and rims
    corners = np.array(
        [[c.split("/") for c in line.split()[1:]] for line in lines if line.startswith("f ")],
        dtype=int,
    )  # (m, 3 corners, v/vt/vn)
    np.testing.assert_array_equal(corners[:, :, 0] - 1, joint.faces)
    assert corners[:, :, 1:].max() == count and corners[:, :, 1:].min() == 1
    normals = np.array([line.split()[1:] for line in lines if line.startswith("vn ")], float)
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-6)


def test_obj_with_uvs_reads_back_without_pillow(tmp_path: Path) -> None:
    # a base install has no Pillow, which trimesh's texture visuals need: our own OBJ files
    # (they carry vt lines) must still read in `check` and `bridge`
    joint = build_data(sample_data("hollow-elbow"), segments=16, samples=6)
    path = tmp_path / "h.obj"
    joint.export(path)
    script = (
        "import sys\n"
        "class NoPillow:\n"
        "    def find_spec(self, name, path=None, target=None):\n"
        "        if name.split('.')[0] == 'PIL': raise ImportError('no Pillow')\n"
        "sys.meta_path.insert(0, NoPillow())\n"
        "from tubejoin.exchange.load import load_mesh\n"
        "v, f = load_mesh(sys.argv[1])\n"
        "print(len(v), len(f))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script, str(path)], capture_output=True, text=True, check=False
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == [str(len(joint.vertices)), str(len(joint.faces))]


def test_ply_carries_unit_outward_vertex_normals(tmp_path: Path) -> None:
    joint = build_data(sample_data("reducer"), segments=24, samples=8)
    path = tmp_path / "r.ply"
    joint.export(path)
    header = path.read_bytes().split(b"end_header")[0].decode()
    assert "property float nx" in header and "property float nz" in header
    mesh = trimesh.load(path, process=False)
    normals = np.asarray(mesh.vertex_normals)
    assert len(mesh.vertices) == len(joint.vertices)  # shared: the PLY is closed as it is
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-6)
    # inner rings of the wall (not on a cap): the normal is radial in x-y, like the surface's
    middle = (mesh.vertices[:, 2] > 1) & (mesh.vertices[:, 2] < 29)
    radial = mesh.vertices[middle, :2] / np.linalg.norm(mesh.vertices[middle, :2], axis=1)[:, None]
    xy = normals[middle, :2] / np.linalg.norm(normals[middle, :2], axis=1)[:, None]
    np.testing.assert_allclose(xy, radial, atol=1e-5)
    assert np.all(normals[middle, 2] > 0)  # the reducer narrows along +z: normals tilt up


def test_every_format_written_has_a_reader_in_the_one_table_of_loaders() -> None:
    assert list(LOADERS) == list(EXPORTERS)
    assert tuple(f".{name}" for name in EXPORTERS) == MESH_SUFFIXES


def test_shading_normals_are_smooth_on_walls_and_flat_on_caps() -> None:
    joint = build_data(sample_data("reducer"), segments=24, samples=8)
    shaded = split_for_shading(joint.vertices, joint.faces, joint.groups)
    vertices, faces, normals = shaded.vertices, shaded.faces, shaded.normals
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


def assert_validator_clean(output: Path) -> None:
    """The Khronos validator reports no issue of any severity on a glTF or GLB file."""
    result = subprocess.run(
        [NODE, str(ROOT / "tests/gltf_validate.mjs"), str(VALIDATOR), str(output)],
        capture_output=True,
        text=True,
        check=True,
    )
    issues = json.loads(result.stdout)
    assert (issues["numErrors"], issues["numWarnings"]) == (0, 0), issues["messages"]
    assert (issues["numInfos"], issues["numHints"]) == (0, 0), issues["messages"]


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
        assert_validator_clean(output)
    assert (
        "NORMAL" in _glb_tree(outputs[0].read_bytes())["meshes"][0]["primitives"][0]["attributes"]
    )


def test_exports_are_deterministic(tmp_path: Path) -> None:
    for fmt in ("stl", "glb", "gltf", "obj", "ply", "3mf"):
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
