"""``diameter`` wherever a radius is given, and a ``steps`` item's own ``samples``.

A path port, a steps run's ``start`` and a ``reduce`` take ``diameter`` (twice the radius)
exactly as ``start``/``end`` do: instead of ``radius``, never both, validated the same way, in
the JSON Schema too. A step's ``samples`` (beside its kind: ``{straight: 30, samples: 2}``) is
the rings along it, as a port's is for the segment leaving it.
"""

from __future__ import annotations

import math
import re

import jsonschema
import pytest

from tubejoin.errors import SpecError
from tubejoin.mesh.build import build
from tubejoin.spec import parse_spec
from tubejoin.spec.schema import spec_schema


def path(first: dict, second: dict) -> dict:
    return {"path": [{"center": [0, 0, 0], **first}, {"center": [0, 0, 30], **second}]}


def steps(start: dict, *items: dict) -> dict:
    return {"start": {"center": [0, 0, 0], "direction": [0, 0, 1], **start}, "steps": list(items)}


SAME = {
    "path port": (
        path({"diameter": 20}, {"diameter": 12.5}),
        path({"radius": 10}, {"radius": 6.25}),
    ),
    "steps start": (
        steps({"diameter": 20}, {"straight": 30}),
        steps({"radius": 10}, {"straight": 30}),
    ),
    "reduce": (
        steps({"radius": 10}, {"reduce": {"length": 30, "diameter": 12.5}}),
        steps({"radius": 10}, {"reduce": {"length": 30, "radius": 6.25}}),
    ),
}


@pytest.mark.parametrize("where", list(SAME))
def test_a_diameter_is_twice_the_radius(where):
    by_diameter, by_radius = SAME[where]
    assert parse_spec(by_diameter) == parse_spec(by_radius)
    schema = jsonschema.Draft202012Validator(spec_schema())
    schema.validate(by_diameter)


BOTH = {
    "path[0].diameter": path({"radius": 10, "diameter": 20}, {"radius": 10}),
    "start.diameter": steps({"radius": 10, "diameter": 20}, {"straight": 30}),
    "steps[0].reduce.diameter": steps(
        {"radius": 10}, {"reduce": {"length": 30, "radius": 5, "diameter": 10}}
    ),
}


@pytest.mark.parametrize("field", list(BOTH))
def test_radius_and_diameter_together_are_refused_in_the_reader_and_the_schema(field):
    with pytest.raises(SpecError, match=f"^{re.escape(field)}: give radius or diameter"):
        parse_spec(BOTH[field])
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(BOTH[field], spec_schema())


@pytest.mark.parametrize(
    ("data", "message"),
    [
        (path({"diameter": -4}, {"radius": 1}), r"^path\[0\]\.diameter: must be > 0, got -4"),
        (steps({"diameter": "10"}, {"straight": 3}), r"^start\.diameter: must be a number"),
        (steps({}, {"straight": 3}), r"^start\.radius: is required \(or give diameter\)"),
        (
            steps({"radius": 2}, {"reduce": {"length": 3, "diameter": 0}}),
            r"^steps\[0\]\.reduce\.diameter: must be > 0, got 0",
        ),
    ],
)
def test_a_diameter_is_validated_as_a_radius_is(data, message):
    with pytest.raises(SpecError, match=message):
        parse_spec(data)


SEGMENTS = 16


def prism_volume(radius: float, length: float) -> float:
    """The volume of a straight run of ``SEGMENTS``-gon rings: the polygon's area × length."""
    return SEGMENTS / 2 * radius**2 * math.sin(2 * math.pi / SEGMENTS) * length


def test_a_low_poly_straight_step_needs_two_rings_as_a_path_does():
    straight = steps({"radius": 10}, {"straight": 30, "samples": 2})
    two_ports = path({"radius": 10, "samples": 2}, {"radius": 10})
    step_run, port_run = (
        build(parse_spec({**d, "segments": SEGMENTS})) for d in (straight, two_ports)
    )
    # two rings of 16 and two cap centres; 16 × 2 wall triangles and 16 in each cap
    assert len(step_run.vertices) == 2 * SEGMENTS + 2
    assert len(step_run.faces) == 2 * SEGMENTS + 2 * SEGMENTS
    assert step_run.report.passed
    assert step_run.report.volume == pytest.approx(prism_volume(10, 30), rel=1e-9)
    assert step_run.vertices.tolist() == port_run.vertices.tolist()


def test_each_step_has_its_own_samples_and_the_run_gives_the_rest():
    data = steps(
        {"radius": 10},
        {"straight": 30, "samples": 2},
        {"bend": {"angle": 90, "radius": 30, "toward": [1, 0, 0]}, "samples": 8},
        {"reduce": {"length": 20, "radius": 6}},
    )
    run = build(parse_spec({**data, "segments": SEGMENTS, "samples": 5}))
    # rings: 2 + 8 + 5 with the two shared ones counted once
    rings = 2 + 8 + 5 - 2
    assert len(run.vertices) == rings * SEGMENTS + 2
    assert len(run.faces) == 2 * SEGMENTS * (rings - 1) + 2 * SEGMENTS
    assert run.report.passed
    jsonschema.validate(data, spec_schema())


@pytest.mark.parametrize(
    ("item", "message"),
    [
        ({"straight": 30, "samples": 1}, r"^steps\[0\]\.samples: must be >= 2, got 1"),
        (
            {"straight": 30, "sample": 4},
            r"^steps\[0\]\.sample: unknown key; did you mean 'samples'",
        ),
        ({"samples": 4}, r"^steps\[0\]: must hold exactly one of straight, bend, reduce, got 0"),
        (
            {"straight": 30, "reduce": {"length": 3, "radius": 4}},
            r"^steps\[0\]: must hold exactly one of straight, bend, reduce, got 2",
        ),
    ],
)
def test_a_steps_samples_is_validated(item, message):
    with pytest.raises(SpecError, match=message):
        parse_spec(steps({"radius": 10}, item))
    if "samples" in item and len(item) == 2:
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate(steps({"radius": 10}, item), spec_schema())
