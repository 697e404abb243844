"""A boolean is not a number: ``radius: true`` is refused, never read as 1.

YAML reads ``true``/``yes``-less ``on`` as a boolean, and Python's ``bool`` is an ``int``, so a
reader that only asked ``isinstance(value, int | float)`` would take ``radius: true`` as a
radius of 1. Every number of every sample spec, and of specs using each optional field, is
replaced by ``true`` in turn; each must be refused naming that very field.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml

from tubejoin.errors import SpecError
from tubejoin.spec import parse_spec

SAMPLES = Path(__file__).parent.parent / "samples"
SPEC_SAMPLES = [path for path in sorted(SAMPLES.glob("*.yaml")) if path.stem != "batch"]

EVERY_FIELD = {
    "joint": {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "diameter": 20, "extend": 1},
        "end": {
            "center": [0, 30, 30],
            "direction": [0, -1, 0],
            "profile": {"shape": "rectangle", "width": 16, "height": 12, "corner": 2},
            "segments": 24,
            "wall": 1,
        },
        "segments": 16,
        "samples": 8,
        "twist": 10,
        "bias": {"kind": "constant", "length": 20},
        "wall": 1,
        "pairing": "distance",
        "keys": [[0, 0], [4, 6]],
        "tolerance": 0.5,
        "volume_band": [0.4, 2],
    },
    "points": {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
        "end": {
            "center": [0, 0, 30],
            "direction": [0, 0, -1],
            "profile": {"shape": "points", "points": [[-8, -8], [8, -8], [0, 8]]},
        },
        "bias": {"kind": "exponential", "scale": 1.2},
    },
    "path": {
        "path": [
            {"center": [0, 0, 0], "diameter": 20, "samples": 4, "bias": {"kind": "arc"}},
            {"center": [0, 0, 40], "tangent": [0, 1, 1], "radius": 10},
            {"center": [0, 40, 60], "profile": {"shape": "polygon", "sides": 6, "radius": 10}},
        ],
        "segments": 12,
    },
    "steps": {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "diameter": 20},
        "steps": [
            {"straight": 30, "samples": 2},
            {"bend": {"angle": 90, "radius": 30, "toward": [1, 0, 0]}, "samples": 6},
            {"bend": {"angle": 45, "radius": 30, "roll": 90}},
            {"reduce": {"length": 20, "diameter": 12}},
            {"reduce": {"length": 20, "profile": {"shape": "ellipse", "width": 12, "height": 8}}},
        ],
        "wall": 1,
    },
}


def numbers(data: Any, path: str = "") -> Iterator[tuple[list[Any], str]]:
    """The keys leading to every number of ``data`` (not booleans), and the field's path as the
    spec's messages write it (``start.center[0]``, ``steps[1].bend.angle``)."""
    items = data.items() if isinstance(data, dict) else enumerate(data)
    for key, value in items:
        where = f"{path}[{key}]" if isinstance(key, int) else f"{path}.{key}".lstrip(".")
        if isinstance(value, bool):
            continue
        if isinstance(value, int | float):
            yield [key], where
        elif isinstance(value, dict | list):
            for keys, field in numbers(value, where):
                yield [key, *keys], field


def with_true(data: Any, keys: list[Any]) -> Any:
    """A copy of ``data`` with the value at ``keys`` replaced by ``True``."""
    copy = yaml.safe_load(yaml.safe_dump(data))
    place = copy
    for key in keys[:-1]:
        place = place[key]
    place[keys[-1]] = True
    return copy


def cases() -> Iterator[Any]:
    """Each field once (``path[i].center[j]`` for every port and coordinate is one field)."""
    specs = {path.stem: yaml.safe_load(path.read_text()) for path in SPEC_SAMPLES}
    seen = set()
    for name, data in {**EVERY_FIELD, **specs}.items():
        for keys, field in numbers(data):
            kind = (next(iter(data)), re.sub(r"\[[0-9]+\]", "[i]", field))
            if kind not in seen:
                seen.add(kind)
                yield pytest.param(data, keys, field, id=f"{name}:{field}")


@pytest.mark.parametrize("name", list(EVERY_FIELD))
def test_the_specs_of_every_field_are_valid(name):
    parse_spec(EVERY_FIELD[name])


@pytest.mark.parametrize(("data", "keys", "field"), list(cases()))
def test_a_boolean_is_refused_wherever_a_number_is_read(data, keys, field):
    with pytest.raises(SpecError) as raised:
        parse_spec(with_true(data, keys))
    error = raised.value
    # a fitting's shared counts are read in each part: parts[0].segments for segments
    assert error.field == field or error.field.endswith(f".{field}"), (error.field, field)
    assert error.message.endswith("got boolean True"), error.message
