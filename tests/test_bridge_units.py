"""``tubejoin bridge`` keeps its input's units and placement: every file format in and out.

The files are written and read back independently of tubejoin (trimesh, hand-written OBJ and 3MF,
XML parsed here); the original vertices must come back where they were, in the output file's
own units and frame.
"""

from __future__ import annotations

import io
import json
import zipfile
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest
import trimesh
from bridge_meshes import elbow_pair
from click.testing import CliRunner
from handmade_3mf import write_3mf

from tubejoin.cli import main
from tubejoin.exchange import ExportOptions, Surface, encode

CORE = "{http://schemas.microsoft.com/3dmanufacturing/core/2015/02}"


def y_up(vertices: np.ndarray) -> np.ndarray:
    """+Z up turned +Y up, exactly: the rotation of −90° about x, (x, y, z) ↦ (x, z, −y)."""
    return np.stack([vertices[:, 0], vertices[:, 2], -vertices[:, 1]], axis=1)


def bridge(*arguments: str) -> dict:
    result = CliRunner().invoke(main, ["bridge", *map(str, arguments), "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.output)


def world(path: Path) -> np.ndarray:
    """A glTF file's vertices with its scene graph applied (metres, +Y up), by trimesh."""
    return np.asarray(trimesh.load(path, force="mesh", process=False).vertices)


def local(path: Path) -> tuple[np.ndarray, np.ndarray, dict]:
    """A one-mesh glTF file's stored POSITION data, its world transform and asset extras."""
    scene = trimesh.load(path, force="scene", process=False)
    (node,) = scene.graph.nodes_geometry
    matrix, name = scene.graph[node]
    with open(path, "rb") as stream:
        stream.seek(12)
        length = int.from_bytes(stream.read(4), "little")
        stream.read(4)
        extras = json.loads(stream.read(length))["asset"].get("extras", {})
    return np.asarray(scene.geometry[name].vertices), np.asarray(matrix), extras


def model_3mf(path: Path) -> tuple[str, np.ndarray]:
    """A 3MF file's ``unit`` and vertices, parsed from its XML."""
    with zipfile.ZipFile(io.BytesIO(path.read_bytes())) as package:
        model = ElementTree.fromstring(package.read("3D/3dmodel.model"))
    vertices = [[float(v.get(axis)) for axis in "xyz"] for v in model.iter(f"{CORE}vertex")]
    return model.get("unit", "millimeter"), np.array(vertices)


def write_obj(path: Path, vertices: np.ndarray, faces: np.ndarray) -> None:
    lines = [f"v {x!r} {y!r} {z!r}" for x, y, z in vertices.tolist()]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces.tolist()]
    path.write_text("\n".join(lines) + "\n")


def float32_step(vertices: np.ndarray) -> float:
    return float(np.finfo(np.float32).eps * np.abs(vertices).max())


STUBS_MM, FACES = elbow_pair()
STUBS_M = STUBS_MM / 1000.0


def test_a_y_up_metre_glb_bridges_in_place(tmp_path: Path) -> None:
    """The usual GLB: metres, +Y up, no node transform (as trimesh writes it)."""
    source, out = tmp_path / "stubs_m.glb", tmp_path / "out.glb"
    trimesh.Trimesh(y_up(STUBS_M), FACES, process=False).export(source)
    before = world(source)
    report = bridge(source, "-o", out)
    assert report["units"] == "m" and report["status"] == "ok"
    after = world(out)
    assert np.array_equal(after[: len(before)], before)  # same size, same orientation
    # the tubes lie where the stubs are: the output spans the stubs' box, not 1/1000 of it
    np.testing.assert_allclose(after.min(axis=0), before.min(axis=0), atol=1e-6)
    np.testing.assert_allclose(after.max(axis=0), before.max(axis=0), atol=1e-6)
    # and its volume is the bridged mm mesh's, in m³
    stl = tmp_path / "stubs.stl"
    trimesh.Trimesh(STUBS_MM, FACES, process=False).export(stl)
    in_mm = bridge(stl, "-o", tmp_path / "mm.stl")["volume"]
    closed = trimesh.load(out, force="mesh", process=False)
    closed.merge_vertices(merge_tex=True, merge_norm=True)  # the tubes carry texture seams
    assert closed.is_watertight
    assert closed.volume == pytest.approx(in_mm * 1e-9, rel=1e-5)


@pytest.mark.parametrize(("units", "scale"), [("mm", 1e-3), ("m", 1.0), ("in", 0.0254)])
def test_a_tubejoin_glb_keeps_its_data_and_root_node(tmp_path: Path, units, scale) -> None:
    source, out = tmp_path / "stubs.glb", tmp_path / "out.glb"
    source.write_bytes(encode(Surface(STUBS_MM, FACES), "glb", {"units": units, "name": "s"}))
    data, matrix, _ = local(source)
    assert np.allclose(matrix[:3, :3], scale * y_up(np.eye(3)).T)  # the input's root node
    report = bridge(source, "-o", out)
    assert report["units"] == units
    out_data, out_matrix, extras = local(out)
    assert np.array_equal(out_data[: len(data)], data)  # the stored numbers, bit for bit
    assert np.array_equal(out_matrix, matrix)
    assert (extras["units"], extras["frame"]) == (units, "metres")
    assert np.array_equal(world(out)[: len(data)], world(source))


def test_a_raw_glb_stays_raw(tmp_path: Path) -> None:
    source, out = tmp_path / "raw.glb", tmp_path / "out.glb"
    source.write_bytes(
        encode(
            Surface(STUBS_MM / 10, FACES), "glb", {"units": "cm"}, ExportOptions(gltf_frame="raw")
        )
    )
    data, _, _ = local(source)
    report = bridge(source, "-o", out)
    assert report["units"] == "cm"
    out_data, out_matrix, extras = local(out)
    assert np.array_equal(out_matrix, np.eye(4))
    assert (extras["units"], extras["frame"]) == ("cm", "raw")
    assert np.array_equal(out_data[: len(data)], data)
    # --gltf-frame metres asks for the root node instead
    placed = tmp_path / "placed.glb"
    bridge(source, "-o", placed, "--gltf-frame", "metres")
    assert np.array_equal(world(placed)[: len(data)], y_up(data) * 0.01)


def test_a_metre_obj_to_glb_and_3mf(tmp_path: Path) -> None:
    source = tmp_path / "stubs_m.obj"
    write_obj(source, STUBS_M, FACES)
    stored = STUBS_M.astype(np.float32).astype(np.float64)  # what a GLB holds
    glb = tmp_path / "out.glb"
    assert bridge(source, "-o", glb, "--units", "m")["units"] == "m"
    assert np.array_equal(world(glb)[: len(STUBS_M)], y_up(stored))
    threemf = tmp_path / "out.3mf"
    bridge(source, "-o", threemf, "--units", "m")
    unit, vertices = model_3mf(threemf)
    assert unit == "meter"
    np.testing.assert_allclose(vertices[: len(STUBS_M)], stored, rtol=0, atol=float32_step(stored))
    # without --units the numbers are millimetres, as documented: scaled by 1/1000 for glTF
    default = tmp_path / "mm.glb"
    assert bridge(source, "-o", default)["units"] == "mm"
    np.testing.assert_allclose(world(default)[: len(STUBS_M)], y_up(stored) / 1000, rtol=1e-6)


def test_a_3mf_keeps_its_unit(tmp_path: Path) -> None:
    inches = STUBS_MM / 25.4
    source, out = tmp_path / "stubs.3mf", tmp_path / "out.3mf"
    write_3mf(source, inches, FACES, unit="inch")
    report = bridge(source, "-o", out)
    assert report["units"] == "in"
    unit, vertices = model_3mf(out)
    assert unit == "inch"
    stored = inches.astype(np.float32).astype(np.float64)
    np.testing.assert_allclose(vertices[: len(inches)], stored, rtol=0, atol=float32_step(stored))
    # to glTF: inches scaled to metres
    glb = tmp_path / "out.glb"
    bridge(source, "-o", glb)
    np.testing.assert_allclose(world(glb)[: len(inches)], y_up(stored) * 0.0254, rtol=1e-6)


@pytest.mark.parametrize("fmt", ["stl", "obj", "ply"])
def test_formats_without_units_take_units(tmp_path: Path, fmt: str) -> None:
    source, out = tmp_path / f"stubs.{fmt}", tmp_path / f"out.{fmt}"
    trimesh.Trimesh(STUBS_MM / 10, FACES, process=False).export(source)
    before = np.asarray(trimesh.load(source, process=False).vertices)
    result = CliRunner().invoke(main, ["bridge", str(source), "-o", str(out), "--units", "cm"])
    assert result.exit_code == 0, result.output
    assert " cm³, genus 0" in result.output
    after = trimesh.load(out, process=False)
    after.merge_vertices(merge_tex=True, merge_norm=True)  # STL corners, OBJ normals
    assert after.is_watertight
    # every original vertex is in the output, unchanged
    originals = {tuple(v) for v in before.tolist()}
    assert originals <= {tuple(v) for v in np.asarray(after.vertices).tolist()}
    threemf = tmp_path / "out.3mf"
    bridge(source, "-o", threemf, "--units", "cm")
    assert model_3mf(threemf)[0] == "centimeter"


def test_units_a_file_declares_are_not_overridden(tmp_path: Path) -> None:
    source = tmp_path / "stubs.3mf"
    write_3mf(source, STUBS_MM, FACES)
    result = CliRunner().invoke(
        main, ["bridge", str(source), "-o", str(tmp_path / "o.stl"), "--units", "m"]
    )
    assert result.exit_code == 2
    assert "declares its units (mm); --units is for STL, OBJ and PLY files" in result.output
    microns = tmp_path / "microns.3mf"
    write_3mf(microns, STUBS_MM * 1000, FACES, unit="micron")
    result = CliRunner().invoke(main, ["bridge", str(microns), "-o", str(tmp_path / "o.stl")])
    assert result.exit_code == 2
    assert "its unit um is not one tubejoin writes (mm, cm, m, in)" in result.output
    assert not (tmp_path / "o.stl").exists()
