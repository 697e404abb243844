"""docs/troubleshooting.md covers every failure the code can report, found in the code itself,
so that a new kind of failure without its entry on the page fails here.

- The check's failures: every message the checker and the builders put into a
  :class:`~tubejoin.checks.CheckReport`'s ``failures`` (and the ``hint:`` lines added to them),
  every reason a mesh file cannot be read (``MeshLoadError``: ``tubejoin check``'s ``FAILED``
  lines) and every reason a mesh cannot be bridged (``MeshError``). Each is found in the
  source as a string or f-string template (:func:`failure_templates`), and the page must quote
  it as one inline code span, each value written ``…`` (or as an example value).
- The exit codes: each :class:`~tubejoin.errors.TubejoinError` class with its ``exit_code``, a
  signal's ``128 + N`` and a closed pipe's 141, each a row of the page's exit-code table.
- The batch statuses (:class:`~tubejoin.results.Status`), each named on the page, and those
  that fail a batch (``PROBLEMS``) said to.
"""

from __future__ import annotations

import ast
import importlib
import pkgutil
import re
import signal
from dataclasses import dataclass

import pytest
from doc_examples import ROOT

import tubejoin
from tubejoin.errors import TubejoinError
from tubejoin.results import PROBLEMS, STATUSES

PAGE = ROOT / "docs" / "troubleshooting.md"
PACKAGE = ROOT / "tubejoin"
FAILURE_LISTS = ("failures", "hints")
"""Lists whose ``append`` adds a line to a check's failures."""
MESH_ERRORS = ("MeshError", "MeshLoadError")
"""Exceptions whose messages are a mesh file's or a bridge's failure."""
_SPAN = re.compile(r"`([^`]+)`")
_FENCED = re.compile(r"^```.*?^```$", re.MULTILINE | re.DOTALL)
_PLACEHOLDER = "\0"


@dataclass(frozen=True)
class Template:
    """A failure message as the source writes it: constant text, ``\\0`` for each value."""

    text: str
    where: str

    def pattern(self) -> re.Pattern[str]:
        """The message with any text (``…``, or a value) for each value."""
        parts = [re.escape(re.sub(r"\s+", " ", part)) for part in self.text.split(_PLACEHOLDER)]
        return re.compile(".*?".join(parts), re.DOTALL)


def _template(node: ast.expr, assigned: dict[str, ast.expr]) -> str | None:
    """The text of a string expression, ``\\0`` for each value it formats; ``None`` when it is
    not built from string literals (a list of failures passed on, ``*report.failures``)."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return node.value
    if isinstance(node, ast.JoinedStr):
        return "".join(
            part.value if isinstance(part, ast.Constant) else _PLACEHOLDER for part in node.values
        )
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add):
        left, right = _template(node.left, assigned), _template(node.right, assigned)
        if left is None and right is None:
            return None
        return (left or _PLACEHOLDER) + (right or _PLACEHOLDER)
    if isinstance(node, ast.Name) and node.id in assigned:
        return _template(assigned[node.id], assigned)
    return None


def _messages(node: ast.AST) -> list[ast.expr]:
    """The failure messages one node of a function adds."""
    if isinstance(node, ast.Call):
        function = node.func
        if (
            isinstance(function, ast.Attribute)
            and function.attr == "append"
            and isinstance(function.value, ast.Name)
            and function.value.id in FAILURE_LISTS
        ):
            return node.args[:1]
        name = getattr(function, "id", getattr(function, "attr", None))
        if name in MESH_ERRORS:
            return node.args[:1]
        if name == "CheckReport" and len(node.args) > 7 and isinstance(node.args[7], ast.List):
            return list(node.args[7].elts)
        for keyword in node.keywords:
            if keyword.arg == "failures" and isinstance(keyword.value, ast.List):
                return list(keyword.value.elts)
            if keyword.arg == "failures" and isinstance(keyword.value, ast.ListComp):
                return [keyword.value.elt]
    return []


def failure_templates() -> list[Template]:
    """Every failure message template of the package's source (see the module docstring): what
    ``failures.append``/``hints.append`` add, the lists given as ``failures=`` or to
    ``CheckReport``, what a ``*_failures`` function returns, and the message of each
    ``MeshError``/``MeshLoadError`` raised."""
    found: list[Template] = []
    for path in sorted(PACKAGE.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for function in ast.walk(tree):
            if not isinstance(function, ast.FunctionDef | ast.AsyncFunctionDef):
                continue
            assigned = {
                target.id: node.value
                for node in ast.walk(function)
                if isinstance(node, ast.Assign)
                for target in node.targets
                if isinstance(target, ast.Name)
            }
            messages: list[ast.expr] = []
            for node in ast.walk(function):
                messages += _messages(node)
                if (
                    function.name.endswith("_failures")
                    and isinstance(node, ast.Return)
                    and isinstance(node.value, ast.List)
                ):
                    messages += node.value.elts
            for message in messages:
                text = _template(message, assigned)
                if text is not None and re.search(r"[a-z]", text):  # not a bare "…: …"
                    template = Template(text, f"{path.relative_to(ROOT)}:{message.lineno}")
                    if template not in found:  # a nested function is walked twice
                        found.append(template)
    return found


TEMPLATES = failure_templates()


def _spans() -> list[str]:
    """The page's inline code spans (fenced blocks left out), each on one line."""
    text = _FENCED.sub("", PAGE.read_text(encoding="utf-8"))
    return [" ".join(span.split()) for span in _SPAN.findall(text)]


def test_the_failure_templates_are_found() -> None:
    texts = {template.text for template in TEMPLATES}
    assert "mesh has no triangles" in texts  # a CheckReport's list
    assert "genus \0, expected \0" in texts  # failures.append
    assert "hint: start.direction points away from the end ring" in texts  # hints.append
    assert "part \0: \0" in texts  # failures=[... for ...]
    assert any(t.startswith("union volume ") for t in texts)  # a *_failures function
    assert any(t.startswith("volume \0 is \0 × its centreline estimate") for t in texts)
    assert "holds no triangles" in texts and "is a directory" in texts  # MeshLoadError
    assert "the mesh is closed (no boundary loops): nothing to bridge" in texts  # MeshError
    assert len(TEMPLATES) >= 30


@pytest.mark.parametrize("template", TEMPLATES, ids=lambda t: t.where)
def test_every_failure_message_is_quoted_on_the_troubleshooting_page(template: Template) -> None:
    pattern = template.pattern()
    assert any(pattern.fullmatch(span) for span in _spans()), (
        f"{template.where}: docs/troubleshooting.md quotes no "
        f"`{template.text.replace(_PLACEHOLDER, '…')}` (each value as …): say what it means "
        "and what to change"
    )


def _error_classes() -> list[type[TubejoinError]]:
    for info in pkgutil.walk_packages(tubejoin.__path__, "tubejoin."):
        if info.name.endswith("__main__"):
            continue
        try:
            importlib.import_module(info.name)
        except ImportError:  # an optional dependency (Dask) missing
            continue
    found, todo = [], [TubejoinError]
    while todo:
        kind = todo.pop()
        found.append(kind)
        todo += kind.__subclasses__()
    return sorted(found, key=lambda kind: kind.__name__)


def _exit_rows() -> dict[int, str]:
    """The exit-code table of the page: each code with its row."""
    rows = {}
    for line in PAGE.read_text(encoding="utf-8").splitlines():
        cells = [cell.strip() for cell in line.strip().strip("|").split("|")]
        if line.startswith("|") and re.fullmatch(r"\d+(?:, \d+)*", cells[0]):
            for code in cells[0].split(", "):
                rows[int(code)] = line
    return rows


def test_every_exit_code_is_in_the_table_with_the_errors_that_give_it() -> None:
    rows = _exit_rows()
    for kind in _error_classes():
        if kind.__module__.startswith("tubejoin"):
            row = rows.get(kind.exit_code, "")
            assert f"`{kind.__name__}`" in row, (
                f"{kind.__module__}.{kind.__name__} (exit {kind.exit_code}) is not in the "
                "exit-code table's row of its code"
            )
    for signum in (signal.SIGINT, signal.SIGTERM, signal.SIGPIPE):
        assert 128 + signum in rows, f"exit code {128 + signum} ({signum.name}) is not listed"
    assert 0 in rows


def test_every_batch_status_is_explained_and_the_problems_said_to_fail() -> None:
    text = PAGE.read_text(encoding="utf-8")
    for status in STATUSES:
        assert f"| `{status.value}` |" in text, f"status {status.value} has no row"
    problems = ", ".join(f"`{status.value}`" for status in PROBLEMS)
    assert f"{problems} fail the batch" in " ".join(text.split())
