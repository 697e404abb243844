"""Every example of README.md and docs/*.md runs as the page shows it (tests/doc_examples.py
holds the conventions): specs are built and checked, console commands print the lines shown,
Python blocks run."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from doc_examples import ROOT, blocks, commands, output_matches, pages

import tubejoin
from tubejoin.batch import file_items

PAGES = pages()


def _ids(path: Path) -> str:
    return str(path.relative_to(ROOT))


@pytest.fixture
def folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A temporary working folder holding a copy of samples/."""
    shutil.copytree(ROOT / "samples", tmp_path / "samples")
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.parametrize("page", PAGES, ids=_ids)
def test_every_yaml_block_is_a_spec_that_builds_and_passes_its_check(
    page: Path, folder: Path
) -> None:
    for number, block in enumerate(b for b in blocks(page) if b.language == "yaml"):
        where = f"{_ids(page)}:{block.line}"
        if block.fragment:
            yaml.safe_load(block.text)
            continue
        path = folder / f"block-{number}.yaml"
        path.write_text(block.text, encoding="utf-8")
        items = file_items(path, folder / "out", ["stl"])
        assert [item.error for item in items if item.error] == [], where
        for item in items:
            assert item.spec is not None
            joint = tubejoin.build(item.spec)
            assert joint.report.volume > 0, where


def _environment() -> dict[str, str]:
    environment = dict(os.environ)
    environment["PATH"] = os.pathsep.join([str(Path(sys.executable).parent), environment["PATH"]])
    environment["COLUMNS"] = "99"
    environment.pop("TUBEJOIN_DEBUG", None)
    return environment


@pytest.mark.parametrize("page", PAGES, ids=_ids)
def test_every_console_command_prints_the_lines_shown(page: Path, folder: Path) -> None:
    environment = _environment()
    for block in (b for b in blocks(page) if b.language == "console"):
        assert not block.fragment, f"{_ids(page)}:{block.line}: a console block is always run"
        for command in commands(block):
            ran = subprocess.run(
                ["bash", "-c", command.command],
                cwd=folder,
                env=environment,
                stdin=subprocess.DEVNULL,
                stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT,
                text=True,
                timeout=300,
            )
            printed = [line.rstrip() for line in ran.stdout.rstrip("\n").split("\n") if ran.stdout]
            assert output_matches(command.expected, printed), (
                f"{_ids(page)}:{command.line}: $ {command.command}\n"
                "shown:\n  " + "\n  ".join(command.expected) + "\n"
                "printed:\n  " + "\n  ".join(printed)
            )


@pytest.mark.parametrize("page", PAGES, ids=_ids)
def test_every_python_block_runs(page: Path, folder: Path) -> None:
    namespace: dict[str, object] = {"__name__": "__doc_example__"}
    for block in (b for b in blocks(page) if b.language == "python"):
        where = f"{_ids(page)}:{block.line}"
        code = compile(block.text, where, "exec")
        if not block.fragment:
            exec(code, namespace)
