"""3MF: units, metadata, byte-identical output, and reading it back (lib3mf, trimesh, check)."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest
import trimesh
from click.testing import CliRunner
from conftest import SAMPLES, build_data, sample_data

import tubejoin
from tubejoin.cli import main
from tubejoin.exchange.threemf import load_3mf
from tubejoin.text import quantity

CORE = "{http://schemas.microsoft.com/3dmanufacturing/core/2015/02}"


def model_xml(data: bytes) -> ElementTree.Element:
    """The model part of a 3MF package, parsed independently of lib3mf."""
    with zipfile.ZipFile(__import__("io").BytesIO(data)) as package:
        return ElementTree.fromstring(package.read("3D/3dmodel.model"))


@pytest.mark.parametrize(
    ("units", "unit"), [("mm", "millimeter"), ("cm", "centimeter"), ("m", "meter"), ("in", "inch")]
)
def test_unit_title_and_application(units: str, unit: str) -> None:
    joint = build_data(sample_data("elbow"), units=units, segments=8, samples=4)
    model = model_xml(joint.encode("3mf"))
    assert model.get("unit") == unit
    metadata = {m.get("name"): m.text for m in model.iter(f"{CORE}metadata")}
    assert metadata["Title"] == "elbow"
    assert metadata["Application"] == f"tubejoin {tubejoin.__version__}"
    vertices = model.findall(f".//{CORE}vertex")
    triangles = model.findall(f".//{CORE}triangle")
    assert (len(vertices), len(triangles)) == (len(joint.vertices), len(joint.faces))


def test_two_builds_in_separate_processes_are_byte_identical(tmp_path: Path) -> None:
    first = tmp_path / "a.3mf"
    command = [sys.executable, "-m", "tubejoin", "build", str(SAMPLES / "skew.yaml")]
    subprocess.run([*command, "-o", str(first)], check=True, capture_output=True)
    second = tubejoin.build(tubejoin.load_spec(SAMPLES / "skew.yaml")).encode("3mf")
    assert first.read_bytes() == second
    with zipfile.ZipFile(first) as package:  # fixed timestamps, no random UUIDs
        assert {info.date_time for info in package.infolist()} == {
            (1980, 0, 0, 0, 0, 0)
        }  # lib3mf's zero DOS date
    other = tubejoin.build(tubejoin.load_spec(SAMPLES / "elbow.yaml")).encode("3mf")
    uuids = {element.get("{http://schemas.microsoft.com/3dmanufacturing/production/2015/06}UUID")
             for element in model_xml(second).iter()} - {None}  # fmt: skip
    others = {element.get("{http://schemas.microsoft.com/3dmanufacturing/production/2015/06}UUID")
              for element in model_xml(other).iter()} - {None}  # fmt: skip
    assert len(uuids) == 3 and not uuids & others


def test_lib3mf_and_trimesh_read_the_same_triangles_and_volume(tmp_path: Path) -> None:
    joint = build_data(  # metre units: small numbers, which need more decimals than lib3mf's 6
        sample_data("hollow-elbow"),
        units="m",
        start={"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 0.01},
        end={"center": [0.04, 0, 0.04], "direction": [-1, 0, 0], "radius": 0.01},
        wall=0.002,
        segments=24,
        samples=10,
    )
    path = tmp_path / "h.3mf"
    joint.export(path)
    vertices, faces, units = load_3mf(path)
    assert units == "m" and len(faces) == len(joint.faces)
    # fixed decimals (and lib3mf's float32 formatting): within a float32 step of the largest
    stored = joint.vertices.astype(np.float32).astype(np.float64)
    step = np.finfo(np.float32).eps * np.abs(stored).max()
    np.testing.assert_allclose(vertices, stored, rtol=0, atol=step)
    via_trimesh = trimesh.load(path, force="mesh", process=False)
    via_trimesh.merge_vertices()
    assert len(via_trimesh.faces) == len(joint.faces)
    assert via_trimesh.volume == pytest.approx(joint.report.volume, rel=1e-6)


def test_check_and_preview_read_3mf(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    joint = build_data(sample_data("elbow"), units="in", segments=16, samples=6)
    path = tmp_path / "e.3mf"
    joint.export(path)
    result = CliRunner().invoke(main, ["check", str(path)])
    assert result.exit_code == 0, result.output
    assert f"volume {quantity(joint.report.volume)} in³, 1 body, genus 0" in result.output
    picture = tmp_path / "e.png"
    result = CliRunner().invoke(
        main, ["preview", str(path), "-o", str(picture), "--size", "64x48"]
    )
    assert result.exit_code == 0, result.output
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
