"""Errors a spec causes are found when it is read, naming the field, not escaping from the mesh.

A ring of ``segments`` vertices holds a profile only when it can pin every sharp corner and the
seam point (a 5-gon needs 5; a sharp rectangle its 4 corners, the seam on one of them). That
holds for every section of a run (path ports, ``reduce`` steps) and for the bore of a hollow
one (a rounded corner shallower than the wall is sharp inside), so ``validate`` refuses them
with exit 2.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from click.testing import CliRunner

from tubejoin.cli import main
from tubejoin.errors import SpecError
from tubejoin.geometry.profiles import ProfileError, make_profile
from tubejoin.mesh.build import build
from tubejoin.mesh.pairing import pair_sections
from tubejoin.mesh.sections import place_section
from tubejoin.spec import parse_spec

PENTAGON = {"shape": "polygon", "sides": 5, "radius": 10}
ROUNDED = {"shape": "rectangle", "width": 20, "height": 10, "corner": 1.05}

PATH = {"path": [{"center": [0, 0, 0], "radius": 10}, {"center": [0, 0, 20], "profile": PENTAGON}]}
STEPS = {
    "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
    "steps": [{"straight": 10}, {"reduce": {"length": 20, "profile": PENTAGON}}],
}
PARTS = {
    "parts": [
        {"name": "a", **PATH},
        {
            "name": "b",
            "start": {"center": [0, 0, 0], "direction": [1, 0, 0], "radius": 5},
            "end": {"center": [20, 0, 0], "direction": [-1, 0, 0], "radius": 5},
        },
    ]
}
BORE = {
    "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "profile": ROUNDED},
    "end": {"center": [0, 0, 30], "direction": [0, 0, -1], "radius": 6},
    "wall": 1.13,
}
BORE_OF_A_RUN = {
    "path": [
        {"center": [0, 0, 0], "profile": ROUNDED},
        {"center": [0, 0, 30], "profile": ROUNDED},
    ],
    "wall": 1.13,
}
PENTAGON_NEEDS = "segments 4 is fewer than the 5 vertices a polygon with 5 sharp corners needs"
BORE_NEEDS = (
    "offset by the wall 1.13, segments 3 is fewer than the 4 vertices a rectangle with 4 sharp "
    "corners needs"
)

CASES = {  # the spec, the ring count too coarse for it, the refusal
    "path": (PATH, 4, f"path[1].profile: {PENTAGON_NEEDS}"),
    "steps": (STEPS, 4, f"steps[1].reduce.profile: {PENTAGON_NEEDS}"),
    "parts": (PARTS, 4, f"parts[0].path[1].profile: {PENTAGON_NEEDS}"),
    "bore": (BORE, 3, f"start.profile: {BORE_NEEDS}"),
    "bore-distance": ({**BORE, "pairing": "distance"}, 3, f"start.profile: {BORE_NEEDS}"),
    "bore-of-a-run": (BORE_OF_A_RUN, 3, f"path[0].profile: {BORE_NEEDS}"),
}


@pytest.mark.parametrize("name", list(CASES))
def test_a_ring_too_coarse_for_its_profile_is_refused_by_validate(tmp_path, name):
    data, segments, message = CASES[name]
    spec = tmp_path / f"{name}.yaml"
    spec.write_text(json.dumps({**data, "segments": segments}))  # JSON is YAML, without aliases
    result = CliRunner().invoke(main, ["validate", str(spec)])
    assert result.exit_code == 2, result.output
    assert result.output.startswith(f"{name} ({spec}): invalid: {message}"), result.output
    built = CliRunner().invoke(main, ["build", str(spec), "-o", str(tmp_path / "x.stl")])
    assert built.exit_code == 2, built.output
    assert "unexpected" not in built.output and "keys" not in built.output
    assert not (tmp_path / "x.stl").exists()


@pytest.mark.parametrize("name", list(CASES))
def test_the_same_specs_with_enough_segments_are_accepted(name):
    # 5 vertices hold the pentagon and the sharp-cornered bore: the refusal is the count's
    parse_spec({**CASES[name][0], "segments": 5})


def test_a_wall_too_thick_for_a_runs_profile_is_refused_when_read():
    data = {**BORE_OF_A_RUN, "wall": 5}
    with pytest.raises(SpecError, match=r"^wall: 5 is too thick for path\[0\]\.profile: "):
        parse_spec(data)


def sections(count: int) -> tuple:
    coarse = place_section(make_profile("rectangle", {"width": 20, "height": 10}), count, *AXES)
    circle = place_section(make_profile("circle", {"radius": 6}), 6, *AXES)
    return coarse, circle


AXES = ((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), (1.0, 0.0, 0.0))


def test_staircase_does_not_call_a_coarse_ring_a_keys_error():
    coarse, circle = sections(3)  # a sharp rectangle needs 4
    with pytest.raises(ProfileError, match=r"^segments: 3 is fewer") as raised:
        pair_sections(coarse, circle, "distance")
    assert not isinstance(raised.value, SpecError)


def test_staircase_names_the_key_that_is_outside_the_rings():
    coarse, circle = sections(8)
    with pytest.raises(SpecError, match=r"^keys\[0\]: \[9, 0\] is outside the rings") as raised:
        pair_sections(coarse, circle, "distance", keys=[(9, 0)])
    assert raised.value.field == "keys[0]"
    pairs = pair_sections(coarse, circle, "distance", keys=[(2, 1)])
    assert any(np.array_equal(pair, (2, 1)) for pair in pairs)


UPWARD = {"angle": 90, "radius": 5, "toward": [0, 0, 3]}
"""A bend whose centre would lie along the travel direction (+z): there is none."""


@pytest.mark.parametrize(
    ("steps", "field"),
    [
        (
            {"steps": [{"bend": {"angle": 90, "radius": 5, "toward": [0, 0, 3]}}]},
            "steps[0].bend.toward",
        ),
        ({"bend": {"angle": 90, "radius": 5, "toward": [0, 0, 3]}}, "bend.toward"),
    ],
)
def test_a_bend_toward_along_the_travel_is_refused_when_read(steps, field):
    data = {"start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 2}, **steps}
    with pytest.raises(SpecError, match=rf"^{re.escape(field)}: is parallel to the travel"):
        parse_spec(data)


COARSE_TOLERANCE = {
    "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "profile": {**ROUNDED, "corner": 1}},
    "end": {"center": [0, 0, 30], "direction": [0, 0, -1], "profile": {**ROUNDED, "corner": 1}},
    "tolerance": 20,
}


def test_a_tolerance_chooses_no_fewer_vertices_than_the_bore_needs():
    # a 20 × 10 rectangle with corners of 1 pins only its seam; its offset by 2 is a sharp
    # 16 × 6 rectangle pinning its 4 corners (the seam on one): more than a tolerance of 20 asks
    solid = parse_spec(COARSE_TOLERANCE)
    assert solid.fewest_segments("start") == 3
    hollow = parse_spec({**COARSE_TOLERANCE, "wall": 2})
    assert hollow.fewest_segments("start") == hollow.fewest_segments("end") == 4
    joint = build(hollow, check_mesh=False)
    assert joint.layout.outer.start.count == joint.layout.inner.start.count == 4
    assert joint.layout.outer.end.count == joint.layout.inner.end.count == 4


KEYED = {
    "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
    "end": {"center": [0, 0, 40], "direction": [0, 0, -1], "radius": 8},
    "keys": [[0, 0], [20, 30]],
    "tolerance": 5,  # alone it asks for a few vertices a ring
    "samples": 4,
}


def test_a_tolerance_gives_the_rings_the_vertices_their_keys_name():
    spec = parse_spec(KEYED)
    assert (spec.fewest_segments("start"), spec.fewest_segments("end")) == (21, 31)
    joint = build(spec, check_mesh=False)
    assert (joint.layout.outer.start.count, joint.layout.outer.end.count) == (21, 31)
    assert [20, 30] in joint.layout.outer.pairs.tolist()


def test_a_key_outside_a_ring_of_given_count_is_refused_when_read_despite_the_tolerance():
    data = {**KEYED, "start": {**KEYED["start"], "segments": 16}}
    with pytest.raises(
        SpecError, match=r"^keys\[1\]: \[20, 30\] is outside the rings \(16 start vertices\)$"
    ):
        parse_spec(data)
