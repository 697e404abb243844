"""The command line: summaries, JSON, exit codes, nothing written on failure, init and schema."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest
import yaml
from click.testing import CliRunner
from conftest import SAMPLES, SPEC_SAMPLES

import tubejoin
from tubejoin.cli import main
from tubejoin.spec.schema import spec_schema


@pytest.fixture
def runner() -> CliRunner:
    return CliRunner()


def test_build_writes_the_default_output_and_a_summary(
    runner: CliRunner, tmp_path: Path, monkeypatch
) -> None:
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(main, ["build", str(SAMPLES / "elbow.yaml")])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "elbow.stl").stat().st_size == 84 + 50 * 4096
    line = result.output.strip()
    assert "\n" not in line
    assert line.startswith(
        "elbow.stl: 4,096 triangles, 2,050 vertices, volume 18,799 mm³, genus 0,"
    )


def test_build_json(runner: CliRunner, tmp_path: Path) -> None:
    out = tmp_path / "h.glb"
    result = runner.invoke(
        main, ["build", str(SAMPLES / "hollow-elbow.yaml"), "-o", str(out), "--json"]
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    expected = tubejoin.build(tubejoin.load_spec(SAMPLES / "hollow-elbow.yaml"))
    assert data["name"] == "hollow-elbow" and data["output"] == str(out)
    assert data["triangles"] == len(expected.faces) and data["vertices"] == len(expected.vertices)
    assert data["volume"] == pytest.approx(expected.report.volume)
    assert data["area"] == pytest.approx(expected.report.area)
    assert data["genus"] == 1 and data["status"] == "ok" and data["seconds"] > 0
    assert out.read_bytes()[:4] == b"glTF"


def test_existing_output_is_a_usage_error_and_stays_untouched(
    runner: CliRunner, tmp_path: Path
) -> None:
    out = tmp_path / "e.stl"
    out.write_bytes(b"precious")
    result = runner.invoke(main, ["build", str(SAMPLES / "elbow.yaml"), "-o", str(out)])
    assert result.exit_code == 2
    assert "exists (use --overwrite to replace it)" in result.output
    assert out.read_bytes() == b"precious"
    result = runner.invoke(
        main, ["build", str(SAMPLES / "elbow.yaml"), "-o", str(out), "--overwrite"]
    )
    assert result.exit_code == 0 and out.stat().st_size == 84 + 50 * 4096


def test_bad_spec_exits_2_with_one_line_and_writes_nothing(
    runner: CliRunner, tmp_path: Path
) -> None:
    spec = tmp_path / "bad.yaml"
    spec.write_text(
        "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}\n"
        "end: {center: [40, 0, 40], direction: [-1, 0, 0], radius: -1}\n"
    )
    result = runner.invoke(main, ["build", str(spec), "-o", str(tmp_path / "bad.stl")])
    assert result.exit_code == 2
    assert result.output == f"tubejoin: error: {spec}: end.radius: must be > 0, got -1\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml"]


def test_unknown_output_format_is_a_usage_error(runner: CliRunner, tmp_path: Path) -> None:
    result = runner.invoke(
        main, ["build", str(SAMPLES / "elbow.yaml"), "-o", str(tmp_path / "x.step")]
    )
    assert result.exit_code == 2 and "unknown format 'step'" in result.output
    assert list(tmp_path.iterdir()) == []


def test_a_failed_check_exits_1_and_writes_nothing(
    runner: CliRunner, tmp_path: Path, monkeypatch
) -> None:
    from tubejoin.checks import check
    from tubejoin.mesh import joint as joint_module

    def open_mesh_check(vertices, faces, **kwargs):
        return check(vertices, faces[:-1], **kwargs)  # as if a face were missing

    monkeypatch.setattr(joint_module, "check", open_mesh_check)
    out = tmp_path / "e.stl"
    result = runner.invoke(main, ["build", str(SAMPLES / "elbow.yaml"), "-o", str(out)])
    assert result.exit_code == 1
    assert "mesh check failed: manifold3d status NotManifold" in result.output
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_missing_output_folder_is_a_usage_error(runner: CliRunner, tmp_path: Path) -> None:
    out = tmp_path / "nowhere" / "e.stl"
    result = runner.invoke(main, ["build", str(SAMPLES / "elbow.yaml"), "-o", str(out)])
    assert result.exit_code == 2
    assert result.output == f"tubejoin: error: {out}: folder {out.parent} does not exist\n"
    assert not out.parent.exists()


def test_max_vertices(runner: CliRunner, tmp_path: Path) -> None:
    result = runner.invoke(
        main,
        [
            "build",
            str(SAMPLES / "elbow.yaml"),
            "-o",
            str(tmp_path / "e.stl"),
            "--max-vertices",
            "1000",
        ],
    )
    assert result.exit_code == 2 and "more than the cap of 1,000" in result.output


def test_init_writes_a_commented_spec_that_builds(runner: CliRunner, tmp_path: Path) -> None:
    path = tmp_path / "pipe.yaml"
    result = runner.invoke(main, ["init", str(path)])
    assert result.exit_code == 0, result.output
    text = path.read_text()
    assert text.count("#") > 10 and "name: pipe" in text
    assert tubejoin.build(tubejoin.load_spec(path)).report.passed
    assert runner.invoke(main, ["init", str(path)]).exit_code == 2  # not overwritten


def test_schema_is_valid_and_accepts_every_sample(runner: CliRunner) -> None:
    result = runner.invoke(main, ["schema"])
    assert result.exit_code == 0
    schema = json.loads(result.output)
    assert schema == spec_schema()
    validator = jsonschema.Draft202012Validator(schema)
    validator.check_schema(schema)
    for path in SPEC_SAMPLES:
        validator.validate(yaml.safe_load(path.read_text()))
    with pytest.raises(jsonschema.ValidationError):
        validator.validate(
            {"start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": -1}, "end": {}}
        )
    with pytest.raises(jsonschema.ValidationError):
        bad_bias = yaml.safe_load((SAMPLES / "elbow.yaml").read_text())
        bad_bias["bias"] = {"kind": "constant"}  # missing length
        validator.validate(bad_bias)


@pytest.mark.parametrize("command", [[], ["build"], ["init"], ["schema"]])
def test_help_on_every_command(runner: CliRunner, command: list[str]) -> None:
    result = runner.invoke(main, [*command, "--help"])
    assert result.exit_code == 0 and "Usage:" in result.output


def test_version(runner: CliRunner) -> None:
    result = runner.invoke(main, ["--version"])
    assert result.output.strip() == f"tubejoin, version {tubejoin.__version__}"


def test_help_imports_no_heavy_module() -> None:
    code = (
        "import sys; from tubejoin.cli import main\n"
        "heavy = {'numpy', 'trimesh', 'manifold3d', 'yaml'} & set(sys.modules)\n"
        "print(sorted(heavy))"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == "[]"


def test_unexpected_errors_are_one_line_unless_debug(
    runner: CliRunner, tmp_path: Path, monkeypatch
) -> None:
    from tubejoin.mesh import joint as joint_module

    def broken(spec, **options):
        raise RuntimeError("kaboom")

    monkeypatch.setattr(joint_module, "build_mesh", broken)
    args = ["build", str(SAMPLES / "elbow.yaml"), "-o", str(tmp_path / "e.stl")]
    result = runner.invoke(main, args)
    assert result.exit_code == 1
    assert (
        result.output
        == "tubejoin: error: unexpected RuntimeError: kaboom (run with --debug for details)\n"
    )
    result = runner.invoke(main, [*args, "--debug"])
    assert isinstance(result.exception, RuntimeError)


def test_a_tolerance_a_given_count_keeps_from_being_met_is_a_warning(tmp_path) -> None:
    """segments: 64 kept with tolerance 0.001: the ring alone is 0.012 from its circle, so the
    build says so on stderr (and still writes the mesh, exit 0); met, it says nothing."""
    spec = (SAMPLES / "elbow.yaml").read_text().replace("samples: 32", "tolerance: 0.001")
    (tmp_path / "t.yaml").write_text(spec)
    runner = CliRunner()
    result = runner.invoke(
        main, ["build", str(tmp_path / "t.yaml"), "-o", str(tmp_path / "t.stl")]
    )
    assert result.exit_code == 0, result.output
    assert "warning: elbow: deviation 0.0125 mm is over the tolerance 0.001" in result.stderr
    assert (tmp_path / "t.stl").exists()
    met = spec.replace("tolerance: 0.001", "tolerance: 0.05")
    (tmp_path / "m.yaml").write_text(met)
    result = runner.invoke(
        main, ["build", str(tmp_path / "m.yaml"), "-o", str(tmp_path / "m.stl")]
    )
    assert result.exit_code == 0 and "warning" not in result.stderr
