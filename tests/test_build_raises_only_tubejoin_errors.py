"""Whatever spec the generators draw, ``build`` returns or raises a :class:`TubejoinError`.

A spec that would make the build fail for a reason of its own (a ring too coarse for its
profile's corners, a wall too thick for a profile) must be refused as a ``SpecError`` naming the
field when it is read, not escape from the mesh code as a ``ProfileError``. The joint generator
is :func:`test_properties.specs`; the sections, paths, steps and fittings here reuse its vectors
and bias rules, with small counts and profiles of many corners so the coarse-ring refusals are
reached.
"""

from __future__ import annotations

import re

from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from test_properties import bias, direction, specs, vector

from tubejoin.errors import SpecError, TubejoinError
from tubejoin.mesh.build import build
from tubejoin.spec import parse_spec

size = st.floats(4, 12)
run_bias = bias.filter(lambda rule: rule["kind"] != "catmull-rom")


@st.composite
def profiles(draw):
    """A profile mapping of every shape, sized about ``size``; corners up to 8."""
    shape = draw(st.sampled_from(["circle", "ellipse", "rectangle", "polygon", "points"]))
    if shape == "circle":
        return {"shape": "circle", "diameter": 2 * draw(size)}
    if shape == "ellipse":
        return {"shape": "ellipse", "width": 2 * draw(size), "height": 2 * draw(size)}
    if shape == "rectangle":
        width, height = 2 * draw(size), 2 * draw(size)
        corner = draw(st.sampled_from([0.0, 0.1, 0.5, 1.0])) * min(width, height) / 2
        return {"shape": "rectangle", "width": width, "height": height, "corner": corner}
    if shape == "polygon":
        return {"shape": "polygon", "sides": draw(st.integers(3, 8)), "radius": draw(size)}
    half = draw(size)
    return {"shape": "points", "points": [[-half, -half], [half, -half], [0, half]]}


@st.composite
def sections(draw):
    """A circle given as ``radius`` or ``diameter``, or (half the time) a profile."""
    form = draw(st.sampled_from(["radius", "diameter", "profile", "profile"]))
    if form == "profile":
        return {"profile": draw(profiles())}
    radius = draw(size)
    return {form: 2 * radius if form == "diameter" else radius}


def counts(draw, data):
    """Small ``segments`` and ``samples`` (fewer segments than some profiles' corners), and
    sometimes a wall."""
    data["segments"] = draw(st.integers(3, 8))
    data["samples"] = draw(st.integers(2, 6))
    if draw(st.booleans()):
        data["wall"] = draw(st.floats(0.2, 3))
    return data


@st.composite
def joints(draw):
    """:func:`test_properties.specs` with profile ends and small counts, or a coarse tolerance
    choosing them."""
    data = draw(specs())
    for key in ("start", "end"):
        del data[key]["radius"]
        data[key].update(draw(sections()))
    data.pop("wall", None)
    data = counts(draw, data)
    if draw(st.integers(0, 3)) == 0:  # the counts chosen by a coarse tolerance instead
        del data["segments"], data["samples"]
        data["tolerance"] = draw(st.sampled_from([2.0, 5.0, 20.0]))
    return data


@st.composite
def paths(draw):
    """A path of 2–4 ports along +z with drawn sections, sideways offsets and samples."""
    ports = []
    for index in range(draw(st.integers(2, 4))):
        center = [*draw(vector)[:2], 40.0 * index]
        port = {"center": center, **draw(sections())}
        if draw(st.booleans()):
            port["samples"] = draw(st.integers(2, 6))
        ports.append(port)
    return counts(draw, {"path": ports, "bias": draw(run_bias)})


@st.composite
def steps(draw):
    """A turtle run from a drawn start ring: straights, bends and reduces, a reduce last."""
    radius = draw(size)
    start = {"center": draw(vector), "direction": draw(direction).copy()}
    start["direction"][2] = 1.0  # never zero
    start[draw(st.sampled_from(["radius", "diameter"]))] = radius
    items = []
    for _ in range(draw(st.integers(0, 2))):
        kind = draw(st.sampled_from(["straight", "bend", "reduce"]))
        if kind == "straight":
            items.append({"straight": draw(st.floats(5, 30))})
        elif kind == "bend":
            bend = {"angle": draw(st.floats(10, 170)), "radius": draw(st.floats(15, 40))}
            if not any("bend" in item for item in items):
                bend["toward"] = [1.0, 0.0, 0.0]
            items.append({"bend": bend})
        else:
            items.append({"reduce": {"length": draw(st.floats(10, 40)), **draw(sections())}})
    items.append({"reduce": {"length": draw(st.floats(10, 40)), **draw(sections())}})
    return counts(draw, {"start": start, "steps": items, "bias": draw(run_bias)})


@st.composite
def fittings(draw):
    """Two or three parts (runs and joints) sharing the top-level counts and wall."""
    parts = []
    for index in range(draw(st.integers(2, 3))):
        part = draw(st.one_of(paths(), steps(), joints()))
        for key in ("segments", "samples", "wall"):
            part.pop(key, None)
        parts.append({"name": f"p{index}", **part})
    return counts(draw, {"parts": parts})


def builds_or_refuses(data):
    try:
        spec = parse_spec(data, default_name="prop")
    except SpecError as error:
        assert str(error)
        event(f"refused: {re.sub(r'[0-9]+', 'i', error.field)}")
        return
    try:
        built = build(spec)
    except TubejoinError as error:
        assert str(error)
        event(f"build refused: {type(error).__name__}")
        return
    event(f"built; check {'passed' if built.report.passed else 'failed'}")


PROPERTY = settings(
    max_examples=80,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)


@PROPERTY
@given(joints())
def test_a_joint_builds_or_raises_a_tubejoin_error(data):
    builds_or_refuses(data)


@PROPERTY
@given(paths())
def test_a_path_builds_or_raises_a_tubejoin_error(data):
    builds_or_refuses(data)


@PROPERTY
@given(steps())
def test_steps_build_or_raise_a_tubejoin_error(data):
    builds_or_refuses(data)


@settings(PROPERTY, max_examples=30)
@given(fittings())
def test_a_fitting_builds_or_raises_a_tubejoin_error(data):
    builds_or_refuses(data)
