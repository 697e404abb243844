"""A failed joint says why when the spec shows it: a bend tighter than the tube, overlapping
tubes, tangents much longer than the chord; the failure's location is kept."""

from __future__ import annotations

import copy
import re
from typing import Any

import pytest

import tubejoin

ELBOW: dict[str, Any] = {
    "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
    "end": {"center": [40, 0, 40], "direction": [-1, 0, 0], "radius": 10},
    "segments": 32,
    "samples": 16,
}


def failures(**changes: Any) -> list[str]:
    data = copy.deepcopy(ELBOW)
    data.update(changes)
    return tubejoin.build(tubejoin.parse_spec(data)).report.failures


def test_a_bend_tighter_than_the_tube() -> None:
    found = failures(end={"center": [5, 0, 5], "direction": [-1, 0, 0], "radius": 10})
    assert found[0].startswith("self-intersection: ") and "wall slices" in found[0]
    assert any(
        re.fullmatch(
            r"hint: the centre line bends with radius [\d.]+ at t = [\d.]+, smaller than the "
            r"tube radius 10: the inner wall folds",
            line,
        )
        for line in found
    ), found
    overlap = (
        "hint: the ring centres are 7.07 apart, less than the two radii together (10 + 10): "
        "the tubes overlap"
    )
    assert overlap in found


def test_the_bend_radius_is_the_torus_radius_of_an_arc_elbow() -> None:
    # an arc-bias elbow from (0,0,0) to (40,0,40) is a quarter torus of bend radius 40: with a
    # tube of radius 45 the inner wall folds, and the hint gives that radius
    tube = {"radius": 45}
    found = failures(
        bias="arc",
        start={**ELBOW["start"], **tube},
        end={**ELBOW["end"], **tube},
    )
    assert any("bends with radius 40 at t = " in line for line in found), found


def test_tangents_much_longer_than_the_chord() -> None:
    found = failures(bias={"kind": "constant", "length": 500})
    assert found[0].startswith("self-intersection: ")
    # the chord is 40·√2 = 56.6: 500 / 56.6 = 8.8
    assert "hint: tangents 9× the chord: the slices loop (a smaller bias length or scale)" in found


@pytest.mark.parametrize("length", [100.0, 160.0])
def test_no_loop_hint_within_three_chords(length: float) -> None:
    found = failures(bias={"kind": "constant", "length": length})
    assert not any("the slices loop" in line for line in found)


def test_a_passing_joint_has_no_hints() -> None:
    assert failures() == []
