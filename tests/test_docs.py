"""Every example of README.md and docs/*.md runs as the page shows it (tests/doc_examples.py
holds the conventions): specs are built and pass their check, console commands print the lines
shown and exit as they show, Python blocks run and print the lines their ``# prints:``
comments show.

Exit status: a console command whose shown lines hold an error or a verdict other than ok
(``tubejoin: error: ...``, ``<file>: FAILED: ...``, ``<joint> (<file>): invalid|failed|error:
...``) must exit non-zero; every other command must exit 0 (:attr:`doc_examples.Command.fails`).
"""

from __future__ import annotations

import contextlib
import io
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from doc_examples import ROOT, blocks, commands, output_matches, pages, printed_lines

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


def spec_problems(text: str, folder: Path, name: str = "block") -> list[str]:
    """What is wrong with a spec file's text: each joint that does not validate, and each that
    builds to a mesh failing its check (its failures, joined); empty for a good example."""
    path = folder / f"{name}.yaml"
    path.write_text(text, encoding="utf-8")
    problems = []
    for item in file_items(path, folder / "out", ["stl"]):
        if item.error:
            problems.append(item.error)
            continue
        assert item.spec is not None
        report = tubejoin.build(item.spec).report
        assert report is not None
        if report.volume <= 0 or not report.passed:
            problems.append(f"{item.name}: check failed: " + "; ".join(report.failures))
    return problems


@pytest.mark.parametrize("page", PAGES, ids=_ids)
def test_every_yaml_block_is_a_spec_that_builds_and_passes_its_check(
    page: Path, folder: Path
) -> None:
    for number, block in enumerate(b for b in blocks(page) if b.language == "yaml"):
        where = f"{_ids(page)}:{block.line}"
        if block.fragment:
            yaml.safe_load(block.text)
            continue
        problems = spec_problems(block.text, folder, f"block-{number}")
        assert problems == [], f"{where}: " + "\n".join(problems)


FOLDED_ELBOW = """\
name: folded
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
end: {center: [40, 0, 40], direction: [1, 0, 0], radius: 10}
segments: 64
samples: 32
"""


def test_a_spec_whose_mesh_fails_its_check_is_a_problem(folder: Path) -> None:
    # the end direction reversed folds the elbow back through itself: it validates and builds,
    # and only the check says it is wrong, which is what the yaml test must not let through
    (problem,) = spec_problems(FOLDED_ELBOW, folder)
    assert problem.startswith("folded: check failed: ")
    assert "hint: end.direction points away from the start ring" in problem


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
            where = f"{_ids(page)}:{command.line}: $ {command.command}\n"
            assert output_matches(command.expected, printed), (
                where + "shown:\n  " + "\n  ".join(command.expected) + "\n"
                "printed:\n  " + "\n  ".join(printed)
            )
            assert (ran.returncode != 0) == command.fails, (
                where
                + f"exit status {ran.returncode}, but the page shows "
                + ("a failure" if command.fails else "no error or failed verdict")
            )


@pytest.mark.parametrize("page", PAGES, ids=_ids)
def test_every_python_block_runs_and_prints_the_lines_shown(page: Path, folder: Path) -> None:
    for block in (b for b in blocks(page) if b.language == "python"):
        where = f"{_ids(page)}:{block.line}"
        code = compile(block.text, where, "exec")
        if block.fragment:
            continue
        namespace: dict[str, object] = {"__name__": "__doc_example__"}
        with contextlib.redirect_stdout(io.StringIO()) as captured:
            exec(code, namespace)
        text = captured.getvalue()
        printed = [line.rstrip() for line in text.rstrip("\n").split("\n")] if text else []
        expected = printed_lines(block)
        assert output_matches(expected, printed), (
            where + ": shown (# prints:):\n  " + "\n  ".join(expected) + "\n"
            "printed:\n  " + "\n  ".join(printed)
        )
