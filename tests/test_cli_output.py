"""Where ``build`` writes (stdout, folders), ``build -``, ``init``'s checks, and ``check``'s
units and body count."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh
import yaml
from click.testing import CliRunner
from conftest import SAMPLES, box

import tubejoin
from tubejoin.cli import main
from tubejoin.cli.options import GLTF_FRAME_CHOICES
from tubejoin.exchange import GLTF_FRAMES

ELBOW = str(SAMPLES / "elbow.yaml")


@pytest.fixture
def runner() -> CliRunner:
    return CliRunner()


def test_stdout_piped_into_a_file_equals_the_file_byte_for_byte(tmp_path: Path) -> None:
    for fmt in ("stl", "glb", "3mf", "obj"):
        target = tmp_path / f"elbow.{fmt}"
        command = [sys.executable, "-m", "tubejoin", "build", ELBOW]
        piped = subprocess.run(
            [*command, "-o", "-", "--format", fmt], capture_output=True, check=True
        )
        subprocess.run([*command, "-o", str(target)], capture_output=True, check=True)
        assert piped.stdout == target.read_bytes(), fmt
        assert piped.stderr.decode().startswith("-: 4,096 triangles")  # the summary: stderr


def test_stdout_needs_a_format_and_refuses_binary_on_a_terminal(runner, monkeypatch) -> None:
    result = runner.invoke(main, ["build", ELBOW, "-o", "-"])
    assert result.exit_code == 2 and "-o - (standard output) needs --format" in result.output

    class Terminal:
        def isatty(self) -> bool:
            return True

        def write(self, data: bytes) -> None:
            raise AssertionError("nothing may be written")

        flush = write

    monkeypatch.setattr("tubejoin.cli.build.standard_output", Terminal)
    result = runner.invoke(main, ["build", ELBOW, "-o", "-", "--format", "glb"])
    assert result.exit_code == 2 and "refusing to write binary glb to a terminal" in result.output


def test_text_formats_may_go_to_a_terminal(runner) -> None:
    result = runner.invoke(main, ["build", ELBOW, "-o", "-", "--format", "obj", "--json"])
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith("# tubejoin elbow units=mm\no elbow\nv ")
    assert json.loads(result.stderr)["output"] == "-"


def test_folder_outputs_get_the_joint_name(runner, tmp_path: Path) -> None:
    folder = tmp_path / "out"
    folder.mkdir()
    result = runner.invoke(main, ["build", ELBOW, "-o", f"{folder}/"])
    assert result.exit_code == 0, result.output
    assert (folder / "elbow.stl").stat().st_size == 84 + 50 * 4096
    result = runner.invoke(main, ["build", ELBOW, "-o", str(folder), "--format", "glb"])
    assert result.exit_code == 0, result.output
    assert (folder / "elbow.glb").read_bytes()[:4] == b"glTF"
    assert result.output.startswith(f"{folder / 'elbow.glb'}: 4,096 triangles")
    result = runner.invoke(main, ["build", ELBOW, "-o", str(folder)])  # exists: refused
    assert result.exit_code == 2 and "exists" in result.output


def test_a_missing_folder_is_a_usage_error(runner, tmp_path: Path) -> None:
    result = runner.invoke(main, ["build", ELBOW, "-o", f"{tmp_path}/missing/"])
    assert result.exit_code == 2 and f"folder {tmp_path}/missing does not exist" in result.output
    assert list(tmp_path.iterdir()) == []


def test_format_must_agree_with_the_extension(runner, tmp_path: Path) -> None:
    result = runner.invoke(
        main, ["build", ELBOW, "-o", str(tmp_path / "e.glb"), "--format", "stl"]
    )
    assert result.exit_code == 2 and "contradicts the extension" in result.output
    result = runner.invoke(main, ["build", ELBOW, "-o", str(tmp_path / "e"), "--format", "ply"])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "e").read_bytes().startswith(b"ply\n")
    result = runner.invoke(main, ["build", ELBOW, "-o", "-", "--format", "step"])
    assert result.exit_code == 2 and "unknown format 'step'" in result.output


def test_gltf_frame_option(runner, tmp_path: Path) -> None:
    assert GLTF_FRAME_CHOICES == GLTF_FRAMES
    raw = tmp_path / "r.glb"
    result = runner.invoke(main, ["build", ELBOW, "-o", str(raw), "--gltf-frame", "raw"])
    assert result.exit_code == 0, result.output
    mesh = trimesh.load(raw, force="mesh", process=False)
    assert mesh.bounds[1][2] == pytest.approx(50.0)  # spec numbers, +Z up


def test_build_reads_the_spec_from_stdin(runner, tmp_path: Path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    data = yaml.safe_load(Path(ELBOW).read_text())
    del data["name"]
    result = runner.invoke(main, ["build", "-"], input=yaml.safe_dump(data))
    assert result.exit_code == 0, result.output
    assert (tmp_path / "joint.stl").stat().st_size == 84 + 50 * 4096  # named "joint"
    result = runner.invoke(main, ["build", "-", "-o", "x.stl"], input="start: 3\n")
    assert result.exit_code == 2
    assert result.output.startswith("tubejoin: error: <stdin>: ")
    assert not (tmp_path / "x.stl").exists()


def test_init_refuses_other_extensions_and_prints_to_stdout(runner, tmp_path: Path) -> None:
    for name in ("joint.txt", "joint", "joint.yaml.bak"):
        result = runner.invoke(main, ["init", str(tmp_path / name)])
        assert result.exit_code == 2 and "ends in .yaml or .yml" in result.output
    assert list(tmp_path.iterdir()) == []
    result = runner.invoke(main, ["init", str(tmp_path / "a.YML")])
    assert result.exit_code == 0, result.output
    result = runner.invoke(main, ["init", "-"])
    assert result.exit_code == 0
    assert result.output.startswith("# A tubejoin spec")
    spec = tmp_path / "printed.yaml"
    spec.write_text(result.output)
    joint = tubejoin.build(tubejoin.load_spec(spec))  # the printed starter is a valid spec
    assert joint.report.passed and joint.name == "joint"


def write_two_boxes(path: Path) -> str:
    v1, f1 = box([0, 0, 0], [1, 1, 1])
    v2, f2 = box([3, 0, 0], [4, 1, 1])
    mesh = trimesh.Trimesh(np.concatenate([v1, v2]), np.concatenate([f1, f2 + 8]), process=False)
    mesh.export(path)
    return str(path)


def test_check_bodies(runner, tmp_path: Path) -> None:
    plate = write_two_boxes(tmp_path / "plate.stl")
    result = runner.invoke(main, ["check", plate])
    assert result.exit_code == 1 and "2 separate bodies, expected 1" in result.output
    result = runner.invoke(main, ["check", plate, "--bodies", "2"])
    assert result.exit_code == 0, result.output
    assert "volume 2 (no units), 2 bodies" in result.output
    result = runner.invoke(main, ["check", plate, "--bodies", "3"])
    assert result.exit_code == 1 and "2 separate bodies, expected 3" in result.output
    result = runner.invoke(main, ["check", plate, "--any-bodies"])
    assert result.exit_code == 0, result.output
    result = runner.invoke(main, ["check", plate, "--any-bodies", "--bodies", "2"])
    assert result.exit_code == 2 and "exclude each other" in result.output


def test_check_units_come_from_the_file_or_the_option(runner, tmp_path: Path) -> None:
    joint = tubejoin.build(tubejoin.load_spec(ELBOW))
    volume = joint.report.volume
    for name, frame in (("e.glb", "metres"), ("r.glb", "raw")):
        joint.export(tmp_path / name, gltf_frame=frame)
    joint.export(tmp_path / "e.3mf")
    joint.export(tmp_path / "e.stl")
    files = [str(tmp_path / n) for n in ("e.glb", "r.glb", "e.3mf", "e.stl")]
    result = runner.invoke(main, ["check", *files, "--json"])
    assert result.exit_code == 0, result.output
    reports = json.loads(result.output)
    assert [r["units"] for r in reports] == ["m", "mm", "mm", None]
    assert reports[0]["volume"] == pytest.approx(volume * 1e-9, rel=1e-6)  # what viewers see
    assert [r["volume"] for r in reports[1:]] == pytest.approx([volume] * 3, rel=1e-6)
    result = runner.invoke(main, ["check", files[3], "--units", "in"])
    assert f"volume {volume:,.6g} in³" in result.output


def test_batch_writes_3mf_and_honours_gltf_frame(runner, tmp_path: Path) -> None:
    out = tmp_path / "out"
    arguments = ["batch", ELBOW, "-o", str(out), "-j", "1", "--format", "glb,3mf"]
    result = runner.invoke(main, [*arguments, "--gltf-frame", "raw"])
    assert result.exit_code == 0, result.output
    joint = tubejoin.build(tubejoin.load_spec(ELBOW))
    assert (out / "elbow.glb").read_bytes() == joint.encode("glb", gltf_frame="raw")
    assert (out / "elbow.3mf").read_bytes() == joint.encode("3mf")
