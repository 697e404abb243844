"""The public surface: the names the package documents, and only those, each resolving."""

from __future__ import annotations

import importlib

import pytest

import tubejoin
import tubejoin.spec

DOCUMENTED = {
    "Assembly",
    "CheckFailed",
    "CheckReport",
    "CheckTooLarge",
    "Joint",
    "MeshError",
    "OutputError",
    "OutputExists",
    "Run",
    "Spec",
    "SpecError",
    "TubeEnd",
    "TubejoinError",
    "__version__",
    "bridge",
    "build",
    "check",
    "load_spec",
    "parse_spec",
}

SPEC_MODULES = ("fields", "model", "parse", "reading", "run", "schema", "starter")


def test_dir_of_the_package_lists_exactly_the_documented_names() -> None:
    assert dir(tubejoin) == sorted(DOCUMENTED)
    assert set(tubejoin.__all__) == DOCUMENTED
    assert not {"Any", "annotations", "import_module", "TYPE_CHECKING"} & set(dir(tubejoin))


@pytest.mark.parametrize("name", ["tubejoin.exchange", "tubejoin.mesh.bridge"])
def test_dir_of_a_subpackage_with_all_lists_its_names(name: str) -> None:
    module = importlib.import_module(name)
    assert dir(module) == sorted(module.__all__)
    assert all(getattr(module, public) is not None for public in module.__all__)


def test_no_package_shows_its_typing_imports_in_dir() -> None:
    import pkgutil

    for info in pkgutil.walk_packages(tubejoin.__path__, "tubejoin."):
        module = importlib.import_module(info.name) if info.ispkg else None
        if module is not None and hasattr(module, "__all__"):
            leaked = {"Any", "annotations", "TYPE_CHECKING"} & set(dir(module))
            assert not leaked, f"dir({info.name}) shows {sorted(leaked)}"


@pytest.mark.parametrize("name", sorted(DOCUMENTED))
def test_each_documented_name_resolves(name: str) -> None:
    assert getattr(tubejoin, name) is not None


def test_runs_and_fittings_build_to_the_package_types() -> None:
    from tubejoin.mesh.parts import Assembly
    from tubejoin.mesh.run import Run

    assert tubejoin.Run is Run
    assert tubejoin.Assembly is Assembly


def test_an_unknown_name_is_an_attribute_error() -> None:
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        tubejoin.nothing  # noqa: B018


def test_the_spec_package_exports_the_run_value_objects() -> None:
    from tubejoin.spec import run

    for name in ("RunSpec", "PartsSpec", "Port", "Straight", "Bend", "Reduce", "AnySpec"):
        assert name in tubejoin.spec.__all__
        assert getattr(tubejoin.spec, name) is getattr(run, name)


@pytest.mark.parametrize("module", ["", *SPEC_MODULES])
def test_every_name_in_a_spec_modules_all_resolves(module: str) -> None:
    imported = importlib.import_module("tubejoin.spec" + (f".{module}" if module else ""))
    names = imported.__all__
    assert len(names) == len(set(names))
    missing = [name for name in names if not hasattr(imported, name)]
    assert missing == []
