"""Meshes that would not fit in memory are refused before anything is allocated."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import trimesh
import yaml
from click.testing import CliRunner
from conftest import SAMPLES

import tubejoin
from tubejoin.checks import memory
from tubejoin.cli import main
from tubejoin.errors import CheckTooLarge, SpecError
from tubejoin.spec import parse_spec


@pytest.fixture
def little_memory(monkeypatch):
    """Pretend 100 MiB are available."""
    monkeypatch.setattr(memory, "available_bytes", lambda: 100 * 2**20)


def test_estimates_grow_with_the_mesh():
    assert memory.build_peak_bytes(1_000_000) == 1_000_000 * memory.CHECK_BYTES_PER_VERTEX
    assert memory.build_peak_bytes(1_000_000, check=False) < memory.build_peak_bytes(1_000_000)
    assert memory.check_peak_bytes(2_000_000) == 2_000_000 * memory.CHECK_BYTES_PER_FACE


def test_a_joint_too_large_for_memory_is_refused_with_the_estimate(little_memory):
    data = yaml.safe_load((SAMPLES / "elbow.yaml").read_text())
    big = parse_spec({**data, "segments": 512, "samples": 512}, default_name="big")
    with pytest.raises(CheckTooLarge, match=r"vertices\) need about 0\.3 GiB .* 0\.1 GiB"):
        tubejoin.build(big)
    assert issubclass(CheckTooLarge, SpecError) and CheckTooLarge.exit_code == 2


def test_cli_build_and_batch_refuse_before_building(little_memory, tmp_path: Path):
    spec = tmp_path / "big.yaml"
    spec.write_text(
        "segments: 512\nsamples: 512\n"
        "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}\n"
        "end: {center: [40, 0, 40], direction: [-1, 0, 0], radius: 10}\n"
    )
    runner = CliRunner()
    result = runner.invoke(main, ["build", str(spec), "-o", str(tmp_path / "big.stl")])
    assert result.exit_code == 2
    assert "GiB" in result.output and len(result.output.strip().splitlines()) == 1
    assert not (tmp_path / "big.stl").exists()
    result = runner.invoke(main, ["batch", str(spec), "-o", str(tmp_path / "out"), "--json"])
    joint = json.loads(result.stdout)["joints"][0]
    assert joint["status"] == "invalid" and "GiB" in joint["message"]


def test_cli_check_refuses_a_mesh_it_cannot_check(monkeypatch, tmp_path: Path):
    mesh = trimesh.creation.icosphere(subdivisions=3)
    path = tmp_path / "sphere.stl"
    mesh.export(path)
    monkeypatch.setattr(memory, "available_bytes", lambda: 1000)
    result = CliRunner().invoke(main, ["check", str(path)])
    assert result.exit_code == 2
    assert "1,280 triangles need about" in result.output
