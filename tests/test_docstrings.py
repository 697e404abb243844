"""Every public function and method documents its parameters in a numpydoc ``Parameters``
section, and docs/api.md names every public name.

Public: the names in ``__all__`` of ``tubejoin`` and of each subpackage that declares an
``__all__`` (``tubejoin.spec``, ``checks``, ``exchange``, ``batch``, ``preview``); a subpackage
without one (``geometry``, ``mesh``, ``cli``) is internal. A public class's public methods are
those not starting with ``_`` that a class of tubejoin defines (its own or a tubejoin base's,
such as ``BuiltMesh.export`` on ``Joint``), not those it inherits from ``object``, dataclasses,
``Enum``, ``Exception`` or another library; a dataclass field holding a callable is an
attribute (documented under ``Attributes``), not a method. A docstring's Sphinx reference to a
full ``tubejoin.`` name (``:func:`tubejoin.mesh.layout...```) must name something that exists.
"""

from __future__ import annotations

import ast
import dataclasses
import importlib
import inspect
import pkgutil
import re
from dataclasses import is_dataclass
from types import ModuleType

import pytest
from doc_examples import ROOT, blocks

import tubejoin

_HEADER = re.compile(r"^(\S[^\n]*)\n-{3,}$", re.MULTILINE)
_ENTRY = re.compile(r"^(\*{0,2}\w+(?:\s*,\s*\*{0,2}\w+)*)\s*(?::|$)")


def public_modules() -> list[ModuleType]:
    """``tubejoin`` and its subpackages that declare ``__all__``."""
    modules = [tubejoin]
    for info in pkgutil.iter_modules(tubejoin.__path__):
        if info.ispkg:
            module = importlib.import_module(f"tubejoin.{info.name}")
            if hasattr(module, "__all__"):
                modules.append(module)
    return modules


def public_functions() -> list[tuple[str, object]]:
    found = []
    for module in public_modules():
        for name in module.__all__:
            value = getattr(module, name)
            if inspect.isfunction(value):
                found.append((f"{module.__name__}.{name}", value))
    return found


def public_methods() -> list[tuple[str, object]]:
    """``(name, method)`` of every public method of every public class (each class once, under
    the first public name it is found by): plain, class and static methods."""
    found, seen = [], set()
    for module in public_modules():
        for name in module.__all__:
            value = getattr(module, name)
            if not inspect.isclass(value) or value in seen:
                continue
            seen.add(value)
            fields = {f.name for f in dataclasses.fields(value)} if is_dataclass(value) else set()
            taken: set[str] = set()
            for klass in value.__mro__:
                if not klass.__module__.startswith("tubejoin"):
                    continue
                for attribute, raw in vars(klass).items():
                    if attribute.startswith("_") or attribute in taken | fields:
                        continue
                    taken.add(attribute)
                    function = getattr(raw, "__func__", raw)
                    if inspect.isfunction(function):
                        found.append((f"{module.__name__}.{name}.{attribute}", raw))
    return found


def documented_parameters(docstring: str) -> set[str] | None:
    """The names a numpydoc ``Parameters`` section lists (``None`` without one): each entry is
    a line at the section's own indentation, ``name : type`` or ``a, b : type``."""
    headers = list(_HEADER.finditer(docstring))
    for index, header in enumerate(headers):
        if header.group(1).strip() != "Parameters":
            continue
        end = headers[index + 1].start() if index + 1 < len(headers) else len(docstring)
        names: set[str] = set()
        for line in docstring[header.end() : end].splitlines():
            entry = _ENTRY.match(line)
            if entry and not line[:1].isspace():
                names |= {part.strip() for part in entry.group(1).split(",")}
        return names
    return None


def _signature_names(function: object, *, method: bool = False) -> list[str]:
    """The parameter names of a function or, with ``method``, of a class's attribute (a plain,
    class or static method), its ``self`` or ``cls`` left out."""
    names = []
    parameters = list(
        inspect.signature(getattr(function, "__func__", function)).parameters.values()
    )
    if method and not isinstance(function, staticmethod):
        parameters = parameters[1:]
    for parameter in parameters:
        prefix = {parameter.VAR_POSITIONAL: "*", parameter.VAR_KEYWORD: "**"}.get(
            parameter.kind, ""
        )
        names.append(prefix + parameter.name)
    return names


def test_the_public_subpackages_are_found() -> None:
    names = {module.__name__ for module in public_modules()}
    assert {"tubejoin", "tubejoin.spec", "tubejoin.batch", "tubejoin.checks"} <= names
    assert not {"tubejoin.geometry", "tubejoin.mesh", "tubejoin.cli"} & names


FUNCTIONS = public_functions()


def _undocumented(name: str, parameters: list[str], docstring: str) -> None:
    if not parameters:
        return
    documented = documented_parameters(docstring)
    assert documented is not None, f"{name}: no numpydoc Parameters section"
    missing = [p for p in parameters if p not in documented and p.lstrip("*") not in documented]
    assert missing == [], f"{name}: parameters not documented: {missing}"


@pytest.mark.parametrize(("name", "function"), FUNCTIONS, ids=[name for name, _ in FUNCTIONS])
def test_every_public_function_documents_its_parameters(name: str, function: object) -> None:
    _undocumented(name, _signature_names(function), inspect.getdoc(function) or "")


METHODS = public_methods()


@pytest.mark.parametrize(("name", "method"), METHODS, ids=[name for name, _ in METHODS])
def test_every_public_method_documents_its_parameters(name: str, method: object) -> None:
    function = getattr(method, "__func__", method)
    _undocumented(name, _signature_names(method, method=True), inspect.getdoc(function) or "")


def test_the_public_methods_are_found() -> None:
    names = {name for name, _ in METHODS}
    assert {"tubejoin.Joint.export", "tubejoin.Spec.vertex_bound"} <= names
    assert "tubejoin.batch.InProcessExecutor.submit" in names
    assert not any(name.rpartition(".")[2].startswith("_") for name in names)
    assert "tubejoin.batch.Workers.lost" not in names  # a field, in Attributes
    assert "tubejoin.BuildResult.get" not in names  # Mapping's, not tubejoin's


def test_the_parser_reads_numpydoc_entries() -> None:
    doc = "Summary.\n\nParameters\n----------\na, b : int\n    Two.\n**rest\n    More.\n\n" + (
        "Returns\n-------\nc : int\n"
    )
    assert documented_parameters(doc) == {"a", "b", "**rest"}
    assert documented_parameters("Summary only.") is None


def test_the_api_page_names_every_public_name() -> None:
    page = (ROOT / "docs" / "api.md").read_text(encoding="utf-8")
    for module in public_modules():
        assert f"### `{module.__name__}`" in page
        for name in module.__all__:
            assert f"| `{name}` |" in page, f"docs/api.md does not list {module.__name__}.{name}"


def api_table_names(page: str) -> dict[str, list[str]]:
    """The names each ``### `module``` table of docs/api.md lists, by module."""
    tables: dict[str, list[str]] = {}
    module = None
    for line in page.splitlines():
        heading = re.match(r"### `(tubejoin[\w.]*)`$", line)
        if heading:
            module = heading.group(1)
            tables.setdefault(module, [])
        elif line.startswith("## "):
            module = None
        elif module and (row := re.match(r"\| `(\w+)` \|", line)):
            tables[module].append(row.group(1))
    return tables


def example_identifiers(text: str) -> set[str]:
    """Every identifier a piece of Python code uses: names, attributes and imported names (not
    words in its comments or strings)."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.Name):
            found.add(node.id)
        elif isinstance(node, ast.Attribute):
            found.add(node.attr)
        elif isinstance(node, ast.alias):
            found |= {node.name.rpartition(".")[2], node.asname or node.name}
    return found


def test_every_public_name_is_used_in_a_runnable_example_of_the_api_page() -> None:
    page = ROOT / "docs" / "api.md"
    tables = api_table_names(page.read_text(encoding="utf-8"))
    assert set(tables) == {module.__name__ for module in public_modules()}
    used: set[str] = set()
    for block in blocks(page):
        if block.language == "python" and not block.fragment:
            used |= example_identifiers(block.text)
    unused = [f"{module}.{name}" for module, names in tables.items() for name in names]
    unused = [name for name in unused if name.rpartition(".")[2] not in used]
    assert unused == [], "no runnable example of docs/api.md uses " + ", ".join(unused)


def test_the_identifiers_of_an_example_are_its_code_not_its_comments() -> None:
    code = "import numpy as np\nfrom a.b import c\nx = np.d(c.e)  # f\ny = 'g'\n"
    assert example_identifiers(code) == {"numpy", "np", "c", "x", "d", "e", "y"}


_REFERENCE = re.compile(r":(?:func|meth|class|mod|data|attr|exc|obj):`~?(tubejoin(?:\.\w+)+)`")


def _set_in_init(value: object, name: str) -> bool:
    init = getattr(value, "__init__", None) if inspect.isclass(value) else None
    if not inspect.isfunction(init) or not init.__module__.startswith("tubejoin"):
        return False
    try:
        return f"self.{name} =" in inspect.getsource(init)
    except OSError:  # a dataclass's generated __init__
        return False


def _resolves(target: str) -> bool:
    """Whether a dotted name is a module of tubejoin and attributes under it (a dataclass
    field, an annotated name or an attribute a class's ``__init__`` sets counting as one)."""
    parts = target.split(".")
    for split in range(len(parts), 0, -1):
        try:
            value: object = importlib.import_module(".".join(parts[:split]))
        except ImportError:
            continue
        break
    for part in parts[split:]:
        if hasattr(value, part):
            value = getattr(value, part)
            continue
        declared = {**getattr(value, "__dataclass_fields__", {}), **inspect.get_annotations(value)}
        if part not in declared and not _set_in_init(value, part):
            return False
        value = None
    return True


def test_every_cross_reference_to_a_tubejoin_name_in_the_code_resolves() -> None:
    # a docstring naming a function that was renamed or removed sends a reader nowhere
    broken = []
    for path in sorted((ROOT / "tubejoin").rglob("*.py")):
        for target in _REFERENCE.findall(path.read_text(encoding="utf-8")):
            if not _resolves(target):
                broken.append(f"{path.relative_to(ROOT)}: {target}")
    assert broken == []
    assert not _resolves("tubejoin.mesh.joint.centreline_volume")
