"""The pages themselves: the README's shape and set-up commands, the index, the spec reference
being current, and the comparison rules of the doc test (tests/doc_examples.py)."""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from doc_examples import (
    ROOT,
    Command,
    blocks,
    commands,
    line_matches,
    output_matches,
    pages,
)

README = ROOT / "README.md"
DOCS = ROOT / "docs"


def test_the_readme_is_short_and_opens_with_the_gallery_picture() -> None:
    lines = README.read_text(encoding="utf-8").splitlines()
    assert len(lines) <= 250
    first_picture = next(i for i, line in enumerate(lines) if line.startswith("!["))
    assert first_picture < 15


def test_the_readme_set_up_is_the_two_commands_ci_runs() -> None:
    readme = README.read_text(encoding="utf-8")
    install = next(b for b in blocks(README) if b.language == "console")
    (first, *_) = commands(install)
    assert first.command == "tubejoin build samples/elbow.yaml --overwrite"
    assert "$ pip install . && tubejoin build samples/elbow.yaml --overwrite" in install.text
    assert "```sh\npip install '.[test]' && pytest\n```" in readme
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert "install --quiet '.[test]'" in ci
    assert re.search(r"^\s+pytest$", ci, re.MULTILINE)


def test_the_first_set_up_command_can_be_run_again(tmp_path) -> None:
    (first, *_) = commands(next(b for b in blocks(README) if b.language == "console"))
    shutil.copytree(ROOT / "samples", tmp_path / "samples")
    environment = {
        **os.environ,
        "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}",
    }
    for _ in range(2):
        ran = subprocess.run(
            ["bash", "-c", first.command], cwd=tmp_path, env=environment, capture_output=True
        )
        assert ran.returncode == 0, ran.stderr
    assert (tmp_path / "elbow.stl").stat().st_size == 84 + 50 * 4096


def test_every_readme_and_docs_link_to_a_local_file_resolves() -> None:
    for page in pages():
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", page.read_text(encoding="utf-8")):
            if target.startswith(("http://", "https://")):
                continue
            assert (page.parent / target).exists(), f"{page.name}: {target}"


def test_the_index_lists_every_page() -> None:
    index = (DOCS / "index.md").read_text(encoding="utf-8")
    for page in DOCS.glob("*.md"):
        if page.name != "index.md":
            assert f"]({page.name})" in index, f"docs/index.md does not list {page.name}"


def _spec_reference():
    spec = importlib.util.spec_from_file_location("spec_reference", DOCS / "spec_reference.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["spec_reference"] = module
    spec.loader.exec_module(module)
    return module


def test_the_spec_reference_is_generated_from_the_current_schema() -> None:
    page = (DOCS / "spec-reference.md").read_text(encoding="utf-8")
    assert page == _spec_reference().page(), (
        "docs/spec-reference.md is stale: run python docs/spec_reference.py"
    )


def test_every_spec_reference_note_belongs_to_a_field() -> None:
    module = _spec_reference()
    fields = module.noted_fields()
    for form, notes in module.NOTES.items():
        assert set(notes) <= fields[form], f"{form}: notes on fields that do not exist"


def test_the_spec_reference_lists_every_field_of_the_schema() -> None:
    from tubejoin.spec.schema import spec_schema

    page = (DOCS / "spec-reference.md").read_text(encoding="utf-8")
    for form in spec_schema()["oneOf"]:
        for key in form["properties"]:
            assert f"| `{key}` |" in page


EVERY_COMMAND_TAKES = ("--debug", "--help")
"""Options docs/cli.md names once for every command rather than in each command's synopsis."""


def _synopses() -> dict[str, str]:
    """docs/cli.md's synopsis (its first fenced block): each command's lines, by its name
    (``""`` for the group's own ``tubejoin --version``)."""
    block = next(b for b in blocks(DOCS / "cli.md") if b.language == "")
    synopses: dict[str, str] = {}
    name = None
    for line in block.text.splitlines():
        if line.startswith("tubejoin "):
            word = line.split()[1]
            name = "" if word.startswith("-") else word
            synopses[name] = ""
        assert name is not None, line
        synopses[name] += line + "\n"
    return synopses


def _long_options(command, context) -> list[str]:
    """Every long spelling of ``command``'s options, ``--help`` included."""
    import click

    return [
        spelling
        for parameter in command.get_params(context)
        if isinstance(parameter, click.Option)
        for spelling in parameter.opts + parameter.secondary_opts
        if spelling.startswith("--")
    ]


def test_the_cli_page_names_every_command_and_option() -> None:
    import click

    from tubejoin.cli import main

    page = (DOCS / "cli.md").read_text(encoding="utf-8")
    synopses = _synopses()
    context = click.Context(main)
    commands = {name: main.get_command(context, name) for name in main.list_commands(context)}
    assert set(synopses) == {"", *commands}, "docs/cli.md's synopsis lists other commands"
    for name, command in {"": main, **commands}.items():
        for option in _long_options(command, context):
            if option in EVERY_COMMAND_TAKES:
                assert f"`{option}`" in page, (
                    f"docs/cli.md does not say all commands take {option}"
                )
                continue
            shown = re.search(rf"{re.escape(option)}(?![\w-])", synopses[name])
            where = f"tubejoin {name} {option}".replace("  ", " ")
            assert shown, f"docs/cli.md's synopsis leaves out {where}"


def test_the_cli_page_names_every_field_of_build_json(tmp_path) -> None:
    import json

    from click.testing import CliRunner

    from tubejoin.cli import main

    spec = tmp_path / "straight.yaml"
    spec.write_text(
        "name: straight\nsegments: 12\nsamples: 6\n"
        "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 4}\n"
        "end: {center: [0, 0, 20], direction: [0, 0, -1], radius: 4}\n"
    )
    result = CliRunner().invoke(main, ["build", str(spec), "-o", str(tmp_path), "--json"])
    assert result.exit_code == 0, result.output
    page = (DOCS / "cli.md").read_text(encoding="utf-8")
    listed = re.search(r"with `--json` an object with `([^`]*)`", page)
    assert listed, "docs/cli.md does not list build --json's fields"
    fields = re.split(r",\s*", listed.group(1))
    assert fields == list(json.loads(result.output)), "docs/cli.md's build --json fields"


@pytest.mark.parametrize(
    ("shown", "printed", "matches"),
    [
        ("deviation 0.00974 mm, 0.42 s", "deviation 0.009738 mm, 1.9 s", True),
        ("deviation 0.0099 mm", "deviation 0.009738 mm", False),
        ("volume 1.8799e-05 m³", "volume 0.000018799 m³", False),
        ("volume 0.000018799 m³", "volume 0.000018799 m³", True),
        ("volume 18,799 mm³", "volume 18799 mm³", False),
        ("volume 37,437.2 mm³", "volume 37,437 mm³", False),
        ("radius 9.97", "radius 9.96788", True),
        ("4,096 triangles", "4,097 triangles", False),
        ("elbow.stl: ok", "elbow.stl: FAILED", False),
        ("32 samples, 0.02 s", "32 samples, 12.5 s", True),
        ("tee: ... triangles, volume 9", "tee: 3,988 triangles, volume 9", True),
        ("tee: ... triangles, volume 9", "tee: 3,988 triangles, volume 8", False),
        ("tee: ..., volume 9", "tee: 3,988 triangles, volume 9", False),
    ],
)
def test_a_printed_line_matches_to_the_digits_shown(shown, printed, matches) -> None:
    assert line_matches(shown, printed) is matches


def test_an_ellipsis_line_stands_for_any_lines() -> None:
    assert output_matches(["a", "...", "z 1"], ["a", "b", "c", "z 1"])
    assert output_matches(["a", "..."], ["a"])
    assert not output_matches(["a", "...", "z"], ["a", "b"])
    assert not output_matches(["a"], ["a", "b"])


@pytest.mark.parametrize(
    ("shown", "fails"),
    [
        (["tubejoin: error: elbow.stl: exists (use --overwrite to replace it)"], True),
        (["samples/stubs.ply: FAILED: manifold3d status NotManifold"], True),
        (["bad (specs/bad.yaml): invalid: start.radius: must be > 0, got -1", "batch: 8"], True),
        (["elbow.stl: ok: 4,096 triangles, volume 18,799 (no units), 1 body, genus 0"], False),
        (["hose-barb-19 (samples/hose-barb-19.yaml): ok"], False),
        (["elbow.stl: 4,096 triangles, 2,050 vertices, volume 18,799 mm³"], False),
        (["warning: thinnest wall 1 mm is under min_wall 1.5 mm", "hose.stl: ..."], False),
        ([], False),
    ],
)
def test_a_command_showing_an_error_or_failed_verdict_must_fail(shown, fails) -> None:
    assert Command("tubejoin ...", shown, 1).fails is fails


def test_a_python_block_shows_what_it_prints_in_prints_comments() -> None:
    from doc_examples import Block, printed_lines

    text = "x = 1\nprint(x)  # prints: 1\n# prints: a line, ... words\nprint('# not')\n"
    assert printed_lines(Block("python", text, 1, False)) == ["1", "a line, ... words"]
    assert printed_lines(Block("python", "print(2)  # 2\n", 1, False)) == []
