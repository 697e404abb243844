"""Every file in ``tests/bad_specs/`` is refused: exit 2, one line naming the file and the
field, no traceback, nothing written."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from tubejoin.cli import main
from tubejoin.spec import load_spec

BAD = sorted((Path(__file__).parent / "bad_specs").glob("*.yaml"))


def expected_pattern(path: Path) -> str:
    first = path.read_text(encoding="utf-8").splitlines()[0]
    assert first.startswith("# expect: ")
    return first.removeprefix("# expect: ")


def refuse(tmp_path: Path, spec: Path, *extra: str) -> str:
    output = tmp_path / "out" / "joint.stl"
    output.parent.mkdir()
    result = CliRunner().invoke(main, ["build", str(spec), "-o", str(output), *extra])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert list(output.parent.iterdir()) == []
    lines = result.output.strip().splitlines()
    assert len(lines) == 1
    return lines[0]


@pytest.mark.parametrize("spec", BAD, ids=[path.stem for path in BAD])
def test_bad_spec_is_refused(tmp_path, spec):
    local = tmp_path / spec.name
    shutil.copy(spec, local)
    line = refuse(tmp_path, local)
    assert line.startswith(f"tubejoin: error: {local}: ")
    assert re.search(expected_pattern(spec), line), line


def test_corpus_is_there():
    assert len(BAD) >= 20


def test_oversized_file(tmp_path):
    spec = tmp_path / "huge.yaml"
    spec.write_text("# padding\n" * 120_000)
    line = refuse(tmp_path, spec)
    assert re.search(r"huge\.yaml: file is 1,200,000 bytes, more than the 1,048,576-byte", line)


def test_debug_shows_the_traceback(tmp_path):
    spec = BAD[0]
    result = CliRunner().invoke(
        main, ["build", str(spec), "--debug", "-o", str(tmp_path / "x.stl")]
    )
    assert result.exit_code != 0
    assert result.exception is not None and not isinstance(result.exception, SystemExit)


def test_yaml_12_numbers(tmp_path):
    spec = tmp_path / "numbers.yaml"
    spec.write_text(
        "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 1e1}\n"
        "end: {center: [0, 0, 30], direction: [0, 0, -1], radius: 5.0}\n"
        "segments: 0x10\nsamples: 8.0\nwall: 1e-3\n"
    )
    loaded = load_spec(spec)
    assert loaded.wall == pytest.approx(0.001)
    assert loaded.start.radius == 10.0
    assert (loaded.segments, loaded.samples) == (16, 8)


def test_max_vertices_raises_the_cap(tmp_path):
    spec = tmp_path / "fine.yaml"
    spec.write_text(
        "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}\n"
        "end: {center: [0, 0, 30], direction: [0, 0, -1], radius: 5}\n"
        "segments: 64\nsamples: 32\n"
    )
    line = refuse(tmp_path, spec, "--max-vertices", "1000")
    assert "cap of 1,000 (raise it with --max-vertices)" in line
