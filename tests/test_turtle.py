"""The turtle walks plain step records: geometry that needs no spec."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

import tubejoin
from tubejoin.geometry.turtle import TurtleError, TurtleStep, walk

GEOMETRY = Path(tubejoin.__file__).parent / "geometry"


def test_a_straight_a_quarter_bend_and_a_reduce_land_where_the_circle_says() -> None:
    steps = [
        TurtleStep("straight", length=10.0),
        TurtleStep("bend", angle=90.0, bend_radius=20.0, toward=(1.0, 0.0, 0.0)),
        TurtleStep("reduce", length=5.0, size=3.0),
    ]
    path = walk((0, 0, 0), (0, 0, 1), 5.0, steps)
    expected = [[0, 0, 0], [0, 0, 10], [20, 0, 30], [25, 0, 30]]
    np.testing.assert_allclose(path.centers, expected, atol=1e-12)
    np.testing.assert_allclose(path.tangents[-1], [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(path.radii, [5, 5, 5, 3])
    assert path.kinds == ("straight", "bend", "reduce")
    assert path.steps == (0, 1, 2)
    assert path.outlines == (None, None, None, None)


def test_a_half_turn_is_two_arc_pieces_of_one_step() -> None:
    half = TurtleStep("bend", angle=180.0, bend_radius=10.0, toward=(0.0, 1.0, 0.0))
    path = walk((0, 0, 0), (1, 0, 0), 2.0, [half])
    assert path.kinds == ("bend", "bend")
    assert path.steps == (0, 0)
    np.testing.assert_allclose(path.centers[-1], [0, 20, 0], atol=1e-12)
    np.testing.assert_allclose(path.tangents[-1], [-1, 0, 0], atol=1e-12)


def test_roll_turns_the_previous_bend_plane() -> None:
    first = TurtleStep("bend", angle=90.0, bend_radius=10.0, toward=(0.0, 1.0, 0.0))
    rolled = TurtleStep("bend", angle=90.0, bend_radius=10.0, roll=90.0)
    path = walk((0, 0, 0), (1, 0, 0), 2.0, [first, rolled])
    # After the first bend the turtle travels +y with its bend normal -x; rolled 90° about +y
    # the normal is +z, so the second bend ends 10 along y and 10 up.
    np.testing.assert_allclose(path.centers[-1], [10, 20, 10], atol=1e-12)
    np.testing.assert_allclose(path.tangents[-1], [0, 0, 1], atol=1e-12)


def test_a_toward_along_the_travel_direction_is_a_turtle_error_naming_the_step() -> None:
    steps = [
        TurtleStep("straight", length=1.0),
        TurtleStep("bend", angle=45.0, bend_radius=5.0, toward=(0.0, 0.0, 2.0)),
    ]
    with pytest.raises(TurtleError, match="parallel to the travel direction") as raised:
        walk((0, 0, 0), (0, 0, 1), 1.0, steps)
    assert (raised.value.step, raised.value.kind, raised.value.field) == (1, "bend", "toward")


def test_a_first_bend_without_toward_is_a_turtle_error() -> None:
    with pytest.raises(TurtleError, match="required for the first bend"):
        walk((0, 0, 0), (0, 0, 1), 1.0, [TurtleStep("bend", angle=45.0, bend_radius=5.0)])


def test_the_spec_steps_walk_as_their_records() -> None:
    from tubejoin.spec.run import Bend, Reduce, Straight

    spec_steps = [Straight(10.0), Bend(90.0, 20.0, toward=(1, 0, 0)), Reduce(5.0, radius=3.0)]
    records = [step.turtle_step() for step in spec_steps]
    given = walk((0, 0, 0), (0, 0, 1), 5.0, spec_steps)
    plain = walk((0, 0, 0), (0, 0, 1), 5.0, records)
    np.testing.assert_array_equal(given.centers, plain.centers)
    assert given.kinds == plain.kinds


def _imported_modules(source: Path) -> set[str]:
    """The absolute names of the modules ``source`` (a file of the tubejoin package) imports."""
    package = ["tubejoin", *source.relative_to(GEOMETRY.parent).with_suffix("").parts[:-1]]
    names = set()
    for node in ast.walk(ast.parse(source.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else []
            names.add(".".join([*base, *([node.module] if node.module else [])]))
    return names


def test_geometry_imports_nothing_from_spec() -> None:
    offenders = {
        f"{source.relative_to(GEOMETRY)}: {name}"
        for source in sorted(GEOMETRY.rglob("*.py"))
        for name in _imported_modules(source)
        if name == "tubejoin.spec" or name.startswith("tubejoin.spec.")
    }
    assert offenders == set()
