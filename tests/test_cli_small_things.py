"""Small manners of the command line: a missing input, an empty spec, counts in words, an
output under a file, and advice only where it can help."""

from __future__ import annotations

from pathlib import Path

import pytest
import trimesh
from click.testing import CliRunner

from tubejoin.cli import main

SAMPLES = Path(__file__).parent.parent / "samples"

MISSING = {
    "validate": ["validate", "{missing}.yaml"],
    "build": ["build", "{missing}.yaml", "-o", "out.stl"],
    "batch": ["batch", "{missing}.yaml", "-o", "out"],
    "preview": ["preview", "{missing}.yaml", "-o", "out.png"],
    "check": ["check", "{missing}.stl"],
    "check --json": ["check", "--json", "{missing}.stl"],
    "bridge": ["bridge", "{missing}.stl", "-o", "out.stl"],
}


@pytest.mark.parametrize("command", list(MISSING))
def test_a_missing_input_is_one_line_and_exit_2_in_every_command(tmp_path, command):
    missing = tmp_path / "missing"
    arguments = [a.replace("{missing}", str(missing)) for a in MISSING[command]]
    arguments = [str(tmp_path / a) if a.startswith("out") else a for a in arguments]
    result = CliRunner().invoke(main, arguments)
    assert result.exit_code == 2, result.output
    lines = result.output.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"tubejoin: error: {missing}."), lines
    assert "no such file" in lines[0].lower()
    assert list(tmp_path.iterdir()) == []


def test_check_refuses_a_missing_file_before_checking_the_others(tmp_path):
    good = tmp_path / "good.stl"
    trimesh.creation.box().export(good)
    result = CliRunner().invoke(main, ["check", str(good), str(tmp_path / "typo.stl")])
    assert result.exit_code == 2
    assert result.output == f"tubejoin: error: {tmp_path / 'typo.stl'}: no such file\n"


@pytest.mark.parametrize("text", ["", "# only a comment\n", "---\n---\n"])
@pytest.mark.parametrize("command", ["build", "preview"])
def test_an_empty_spec_says_so_and_suggests_no_joint_name(tmp_path, text, command):
    spec = tmp_path / "empty.yaml"
    spec.write_text(text)
    result = CliRunner().invoke(main, [command, str(spec), "-o", str(tmp_path / "x.png")])
    assert result.exit_code == 2
    assert result.output == (
        f"tubejoin: error: {spec}: holds no YAML documents (it is empty, or only comments)\n"
    )


def test_one_boundary_loop_is_singular(tmp_path):
    box = trimesh.creation.box()
    box.faces = box.faces[1:]  # one triangle's hole: one loop of 3 edges
    mesh = tmp_path / "open.stl"
    box.export(mesh)
    result = CliRunner().invoke(main, ["bridge", str(mesh), "-o", str(tmp_path / "out.stl")])
    assert result.exit_code == 2
    assert f"{mesh}: the mesh has 1 boundary loop; bridging needs 2" in result.output


@pytest.mark.parametrize("under", ["hose.stl/x.stl", "hose.stl/", "hose.stl/deeper/x.stl"])
def test_an_output_under_a_file_says_it_is_a_file(tmp_path, under):
    (tmp_path / "hose.stl").write_bytes(b"solid\n")
    output = f"{tmp_path}/{under}"
    result = CliRunner().invoke(main, ["build", str(SAMPLES / "elbow.yaml"), "-o", output])
    assert result.exit_code == 2
    assert (
        result.output
        == f"tubejoin: error: {output}: {tmp_path}/hose.stl is a file, not a folder\n"
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["hose.stl"]


def test_an_output_in_a_missing_folder_still_says_it_does_not_exist(tmp_path):
    output = f"{tmp_path}/nowhere/x.stl"
    result = CliRunner().invoke(main, ["build", str(SAMPLES / "elbow.yaml"), "-o", output])
    assert (
        result.output == f"tubejoin: error: {output}: folder {tmp_path}/nowhere does not exist\n"
    )


EXPECTED_FORMATS = "stl, glb, gltf, obj, ply, 3mf"


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (
            ["build", "{spec}", "--format", "xyz"],
            f"--format: unknown format 'xyz'; expected one of: {EXPECTED_FORMATS}",
        ),
        (
            ["build", "{spec}", "-o", "{out}/", "--format", "xyz"],
            f"--format: unknown format 'xyz'; expected one of: {EXPECTED_FORMATS}",
        ),
        (
            ["batch", "{spec}", "-o", "{out}", "--format", "stl,xyz"],
            "--format: unknown format 'xyz'; expected a comma-separated list of: "
            + EXPECTED_FORMATS,
        ),
    ],
    ids=["build", "build into a folder", "batch"],
)
def test_an_unknown_format_option_is_one_line_naming_the_option(
    tmp_path, monkeypatch, arguments, message
):
    (tmp_path / "out").mkdir()
    monkeypatch.chdir(tmp_path)
    spec, out = str(SAMPLES / "elbow.yaml"), str(tmp_path / "out")
    arguments = [a.replace("{spec}", spec).replace("{out}", out) for a in arguments]
    result = CliRunner().invoke(main, arguments)
    assert result.exit_code == 2
    assert result.output == f"tubejoin: error: {message}\n"
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["out"]


STRAIGHT = (
    "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}\n"
    "end: {center: [0, 0, 40], direction: [0, 0, -1], radius: 10}\n"
    "segments: 16\nsamples: 8\n"
)
WIDEN = "widen the band"


def build_failure(tmp_path: Path, extra: str, *options: str) -> str:
    spec = tmp_path / "joint.yaml"
    spec.write_text(STRAIGHT + extra)
    result = CliRunner().invoke(
        main, ["build", str(spec), "-o", str(tmp_path / "x.stl"), *options]
    )
    assert result.exit_code == 1, result.output
    return result.output


def test_a_half_turn_twist_is_not_told_to_widen_the_band(tmp_path):
    # every slice passes through the axis: it self-intersects, which no band can pass
    output = build_failure(tmp_path, "twist: 180\n")
    assert "self-intersection" in output
    assert "outside the volume band" not in output  # the exact test ran: no band
    assert WIDEN not in output


def test_a_joint_failing_only_the_band_is_told_it_may_widen_it(tmp_path):
    # a plain straight tube, its volume exactly its estimate (ratio 1), outside the band 2–3
    output = build_failure(tmp_path, "volume_band: [2, 3]\n", "--no-self-check")
    assert "is 1.00 × its centreline estimate" in output
    assert "self-intersection" not in output
    assert f"(a folded or inside-out loft; for a joint pinched on purpose {WIDEN}" in output
