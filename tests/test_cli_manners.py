"""Small things a user notices: check's messages, validate, completion, names, units, the starter
spec's layout, and library messages that speak the library's language."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

import tubejoin
from tubejoin.cli import main
from tubejoin.errors import OutputExists
from tubejoin.spec.starter import COMMENT_COLUMN, starter_spec
from tubejoin.text import quantity

ROOT = Path(__file__).resolve().parent.parent
SAMPLES = ROOT / "samples"
BAD = "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: -1}\n" + (
    "end: {center: [0, 0, 9], direction: [0, 0, -1], radius: 1}\n"
)


def test_check_says_what_is_wrong_with_a_file(tmp_path: Path) -> None:
    noise = bytes(range(256)) * 12
    (tmp_path / "noise.stl").write_bytes(noise)
    (tmp_path / "noise.bin").write_bytes(noise)
    (tmp_path / "folder").mkdir()
    (tmp_path / "spec.yaml").write_text(BAD)
    names = ("noise.stl", "noise.bin", "folder", "spec.yaml")
    files = [tmp_path / name for name in names]
    result = CliRunner().invoke(main, ["check", *map(str, files)])
    assert result.exit_code == 1
    lines = result.output.splitlines()
    assert lines == [
        f"{files[0]}: FAILED: not a mesh file: cannot read it as STL",
        f"{files[1]}: FAILED: not a mesh file: unknown extension .bin; expected one of .stl, "
        ".glb, .gltf, .obj, .ply, .3mf",
        f"{files[2]}: FAILED: is a directory",
        f"{files[3]}: FAILED: not a mesh file but a spec: build it with tubejoin build",
    ]


def test_an_unreadable_mesh_is_the_same_message_in_check_preview_and_bridge(
    tmp_path: Path,
) -> None:
    noise = tmp_path / "noise.stl"
    noise.write_bytes(bytes(range(256)) * 12)
    why = "not a mesh file: cannot read it as STL"
    check = CliRunner().invoke(main, ["check", str(noise)])
    assert (check.exit_code, check.output) == (1, f"{noise}: FAILED: {why}\n")
    for command, output in (("preview", "out.png"), ("bridge", "out.stl")):
        result = CliRunner().invoke(main, [command, str(noise), "-o", str(tmp_path / output)])
        assert (result.exit_code, result.output) == (2, f"tubejoin: error: {noise}: {why}\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["noise.stl"]


def test_check_help_and_json_list(tmp_path: Path) -> None:
    help_text = CliRunner().invoke(main, ["check", "--help"]).output
    assert "written" not in help_text
    assert "JSON list" in help_text
    joint = tubejoin.build(tubejoin.load_spec(SAMPLES / "elbow.yaml"))
    path = joint.export(tmp_path / "elbow.stl")
    result = CliRunner().invoke(main, ["check", path, "--json"])
    data = json.loads(result.output)
    assert isinstance(data, list) and data[0]["passed"] is True


def test_validate_reads_without_building(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)  # where a build would write elbow.stl
    (tmp_path / "bad.yaml").write_text(BAD)
    result = CliRunner().invoke(main, ["validate", str(SAMPLES / "batch.yaml"), str(tmp_path)])
    assert result.exit_code == 2
    lines = result.output.splitlines()
    assert len(lines) == 7  # six joints of the fittings file and the bad spec
    assert f"bad ({tmp_path / 'bad.yaml'}): invalid: start.radius: must be > 0, got -1" in lines
    assert f"elbow-90 ({SAMPLES / 'batch.yaml'}#4): ok" in lines
    ok = CliRunner().invoke(main, ["validate", str(SAMPLES / "elbow.yaml"), "--json"])
    assert ok.exit_code == 0
    assert json.loads(ok.output) == [
        {
            "name": "elbow",
            "source": str(SAMPLES / "elbow.yaml"),
            "status": "ok",
            "message": "valid",
        }
    ]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml"]  # nothing built


def test_batch_lines_do_not_repeat_the_source(tmp_path: Path) -> None:
    multi = tmp_path / "multi.yaml"
    multi.write_text(BAD.replace("radius: -1", "radius: 1") + "---\n" + BAD)
    result = CliRunner().invoke(main, ["batch", str(multi), "-o", str(tmp_path / "out")])
    assert result.exit_code == 1
    lines = [line for line in result.output.splitlines() if "invalid" in line]
    assert lines[0].startswith(f"{multi}#1: invalid: name: is required")
    assert f"({multi}#1)" not in lines[0]


@pytest.mark.parametrize("shell", ["bash", "zsh", "fish"])
def test_shell_completion_scripts(shell: str) -> None:
    environment = {**os.environ, "_TUBEJOIN_COMPLETE": f"{shell}_source"}
    script = subprocess.run(
        [sys.executable, "-m", "tubejoin"], env=environment, capture_output=True, text=True
    )
    assert script.returncode == 0 and "_TUBEJOIN_COMPLETE" in script.stdout
    readme = (ROOT / "docs" / "cli.md").read_text()
    assert f"_TUBEJOIN_COMPLETE={shell}_source tubejoin" in readme


def test_the_package_lists_its_lazy_names() -> None:
    names = dir(tubejoin)
    for name in ("build", "load_spec", "parse_spec", "Spec", "TubeEnd", "check", "SpecError"):
        assert name in names


def test_to_trimesh_carries_the_units() -> None:
    spec = tubejoin.parse_spec(
        {
            "units": "in",
            "segments": 8,
            "samples": 4,
            "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 1},
            "end": {"center": [0, 0, 5], "direction": [0, 0, -1], "radius": 1},
        }
    )
    assert tubejoin.build(spec).to_trimesh().units == "in"


def test_library_errors_name_the_parameter_and_the_cli_the_option(tmp_path: Path) -> None:
    assert "use overwrite=True to replace it" in str(OutputExists("x.stl"))
    spec = tubejoin.load_spec(SAMPLES / "elbow.yaml")
    with pytest.raises(tubejoin.SpecError, match=r"raise it with max_vertices=\)"):
        tubejoin.build(spec, max_vertices=100)
    target = tmp_path / "elbow.stl"
    target.write_bytes(b"")
    result = CliRunner().invoke(main, ["build", str(SAMPLES / "elbow.yaml"), "-o", str(target)])
    assert result.exit_code == 2
    assert "exists (use --overwrite to replace it)" in result.output
    result = CliRunner().invoke(
        main,
        [
            "build",
            str(SAMPLES / "elbow.yaml"),
            "--max-vertices",
            "100",
            "-o",
            str(tmp_path / "x.stl"),
        ],
    )
    assert "raise it with --max-vertices" in result.output


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (2885620.4, "2,885,600"),
        (18799.3, "18,799"),
        (9443.123, "9,443.1"),
        (0.012345678, "0.012346"),
        (-3.5, "-3.5"),
        (0.0, "0"),
        (99999.7, "100,000"),
    ],
)
def test_quantities_read_one_way(value: float, text: str) -> None:
    assert quantity(value) == text


def test_build_summary_volume_has_separators_and_units(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        main, ["build", str(SAMPLES / "elbow.yaml"), "-o", str(tmp_path / "e.stl")]
    )
    assert "volume 18,799 mm³" in result.output
    check = CliRunner().invoke(main, ["check", str(tmp_path / "e.stl")])
    assert "volume 18,799 (no units)" in check.output


@pytest.mark.parametrize("name", ["j", "joint", "elbow_90.v2"])
def test_starter_comments_are_aligned(name: str) -> None:
    text = starter_spec(name, f"{name}.yaml")
    columns = {
        line.index("#")
        for line in text.splitlines()
        if "#" in line and not line.lstrip().startswith("#")
    }
    assert columns == {COMMENT_COLUMN}
    assert tubejoin.parse_spec(yaml.safe_load(text)).name == name


def test_a_long_name_still_leaves_a_space_before_its_comment() -> None:
    text = starter_spec("a-much-longer-joint-name", "x.yaml")
    assert "name: a-much-longer-joint-name # " in text


def test_joint_picks_one_joint_of_a_fittings_file(tmp_path: Path) -> None:
    fittings = SAMPLES / "batch.yaml"
    refused = CliRunner().invoke(main, ["build", str(fittings), "-o", str(tmp_path)])
    assert refused.exit_code == 2
    assert "pick one with --joint NAME" in refused.output
    built = CliRunner().invoke(
        main, ["build", str(fittings), "--joint", "reducer-8-5", "-o", str(tmp_path)]
    )
    assert built.exit_code == 0, built.output
    assert (tmp_path / "reducer-8-5.stl").is_file()
    # the same joint as the batch builds it (the fittings defaults merged)
    out = tmp_path / "batch"
    CliRunner().invoke(main, ["batch", str(fittings), "-o", str(out), "-j", "1"])
    assert (out / "reducer-8-5.stl").read_bytes() == (tmp_path / "reducer-8-5.stl").read_bytes()
    missing = CliRunner().invoke(main, ["build", str(fittings), "--joint", "nope"])
    assert missing.exit_code == 2
    assert "holds no joint named 'nope'; it holds: elbow-30, elbow-45" in missing.output


def test_joint_picks_a_document_of_a_multi_document_file(tmp_path: Path) -> None:
    good = BAD.replace("radius: -1", "radius: 1")
    multi = tmp_path / "multi.yaml"
    multi.write_text("name: one\n" + good + "---\nname: two\n" + good.replace("9]", "12]"))
    result = CliRunner().invoke(main, ["build", str(multi), "--joint", "two", "-o", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "two.stl").is_file() and not (tmp_path / "one.stl").exists()


def test_preview_of_a_failing_joint_warns_and_draws(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    tight = tmp_path / "tight.yaml"
    tight.write_text(
        "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}\n"
        "end: {center: [5, 0, 5], direction: [-1, 0, 0], radius: 10}\nsegments: 16\nsamples: 8\n"
    )
    result = CliRunner().invoke(
        main, ["preview", str(tight), "-o", str(tmp_path / "t.png"), "--size", "64x48"]
    )
    assert result.exit_code == 0, result.output
    assert "warning: this joint fails its check: self-intersection: " in result.output
    assert "bends with radius" in result.output
    assert (tmp_path / "t.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
