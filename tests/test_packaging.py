"""The dependency bounds CI tests: ``.ci/lowest.txt`` pins exactly the lower bounds of
``pyproject.toml``, so the lowest-versions run tests what the project declares."""

from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_the_lowest_constraints_are_the_bounds_pyproject_declares() -> None:
    spec = importlib.util.spec_from_file_location("lowest", ROOT / ".ci" / "lowest.py")
    assert spec is not None and spec.loader is not None
    lowest = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(lowest)
    expected = lowest.lowest(ROOT / "pyproject.toml")
    assert (ROOT / ".ci" / "lowest.txt").read_text() == expected, (
        "run: python .ci/lowest.py > .ci/lowest.txt"
    )
    pins = dict(line.split("==") for line in expected.splitlines()[1:])
    assert {"numpy", "trimesh", "manifold3d", "click", "pyyaml", "lib3mf"} <= pins.keys()
