"""Spec loading: every field validated, errors that name the file, the field and the value."""

from __future__ import annotations

import textwrap
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import tubejoin
from tubejoin.errors import SpecError
from tubejoin.spec import Bias, Spec, TubeEnd, default_name, parse_spec

GOOD = """
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
end:   {center: [40, 0, 40], direction: [-1, 0, 0], radius: 10}
"""


def write(tmp_path: Path, text: str, name: str = "joint.yaml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def test_defaults(tmp_path: Path) -> None:
    spec = tubejoin.load_spec(write(tmp_path, GOOD, "my elbow.yaml"))
    assert spec.name == "my-elbow"  # the file's stem, made a valid name
    assert (spec.units, spec.segments, spec.samples, spec.twist) == ("mm", 64, 32, 0.0)
    assert spec.bias.kind == "linear" and spec.wall is None and spec.seam is None
    assert spec.start.extend == 0.0
    assert spec.source.endswith("my elbow.yaml")


def test_directions_are_normalised(tmp_path: Path) -> None:
    spec = tubejoin.load_spec(write(tmp_path, GOOD.replace("[0, 0, 1]", "[0, 0, 5]")))
    assert spec.start.direction == (0.0, 0.0, 1.0)


def test_full_spec(tmp_path: Path) -> None:
    text = (
        GOOD
        + """
name: fitting_01.b
units: in
segments: 12
samples: 5.0
seam: [0, 1, 0]
twist: -15
bias: {kind: exponential, power: 3, mix: 0.5, reference_length: 12, scale: 1.5}
wall: 1e-1
"""
    )
    spec = tubejoin.load_spec(write(tmp_path, text))
    assert spec.name == "fitting_01.b" and spec.units == "in"
    assert spec.samples == 5 and isinstance(spec.samples, int)
    assert spec.bias.params == {"power": 3.0, "mix": 0.5, "reference_length": 12.0, "scale": 1.5}
    assert spec.wall == pytest.approx(0.1)  # YAML 1.1 would hand "1e-1" over as a string


BAD = [
    (
        "end:\n  center: [40, 0, 40]\n  direction: [-1, 0, 0]\n  radius: -1",
        "end.radius: must be > 0, got -1",
    ),
    (
        "start: {center: [0, 0, 0], direction: [0, 0, 0], radius: 10}",
        r"start.direction: must not be a zero-length vector",
    ),
    (
        "start: {center: [0, 0], direction: [0, 0, 1], radius: 10}",
        r"start.center: must be a list of 3 numbers",
    ),
    (
        "start: {center: [0, 0, .nan], direction: [0, 0, 1], radius: 10}",
        r"start.center\[2\]: must be finite",
    ),
    (
        "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: .inf}",
        r"start.radius: must be finite",
    ),
    (
        "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: yes}",
        r"start.radius: must be a number, got string 'yes'",
    ),
    (
        "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10, extend: -2}",
        r"start.extend: must be >= 0, got -2",
    ),
    ("start: {centre: [0, 0, 0], direction: [0, 0, 1], radius: 10}", r"start.centre: unknown key"),
    ("segments: 2", "segments: must be >= 3, got 2"),
    ("segments: 64.5", "segments: must be an integer, got 64.5"),
    ("samples: 1", "samples: must be >= 2, got 1"),
    ("colour: red", "colour: unknown key"),
    ("units: furlongs", "units: must be one of mm, cm, m, in"),
    ("bias: {kind: [1]}", "bias.kind: unknown bias rule \\[1\\]"),
    ("seam: [1.5e308, 1.5e308, 0]", "seam: is too long to normalise"),
    ("bias: {kind: spline}", "bias.kind: unknown bias rule 'spline'; expected one of: linear"),
    ("bias: {kind: constant}", "bias.length: is required"),
    ("bias: {kind: linear, power: 2}", "bias.power: unknown key"),
    ("bias: {kind: exponential, mix: 2}", "bias.mix: must be <= 1, got 2"),
    ("bias: {scale: 0}", "bias.scale: must be > 0, got 0"),
    ("wall: 10", r"wall: must be smaller than both radii \(10, 10\), got 10"),
    ("seam: [0, 0, 3]", "seam: must not be parallel to start.direction"),
    ("name: ../up", "name: must match"),
    ("name: 12", "name: must be a string"),
    (
        "end: {center: [0, 0, 0], direction: [-1, 0, 0], radius: 10}",
        "end.center: coincides with start.center",
    ),
    ("twist: 1:30", "twist: must be a number, got string '1:30'"),
]


@pytest.mark.parametrize(("override", "message"), BAD, ids=[m for _, m in BAD])
def test_bad_fields_are_named_with_their_value(
    tmp_path: Path, override: str, message: str
) -> None:
    path = write(tmp_path, _merge(GOOD, override))
    with pytest.raises(SpecError, match=message) as caught:
        tubejoin.load_spec(path)
    assert str(caught.value).startswith(str(path) + ": ")
    assert "\n" not in str(caught.value)


def _merge(base: str, override: str) -> str:
    keys = {line.split(":")[0] for line in override.splitlines() if line and not line[0].isspace()}
    kept = [line for line in base.strip().splitlines() if line.split(":")[0] not in keys]
    return "\n".join([*kept, override]) + "\n"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("start: &a {center: [0, 0, 0]}\nend: *a\n", "aliases"),
        ("a: 1\na: 2\n", "duplicate key 'a'"),
        ("start: !!python/object:os.system {}\n", "line 1"),
        ("start: [unclosed\n", "line"),
        ("- just\n- a list\n", "the spec must be a mapping"),
        ("---\n" + GOOD + "---\n" + GOOD, "holds 2 YAML documents"),
    ],
)
def test_malformed_files(tmp_path: Path, text: str, message: str) -> None:
    with pytest.raises(SpecError, match=message):
        tubejoin.load_spec(write(tmp_path, text))


def test_tiny_and_huge_directions_are_normalised(tmp_path: Path) -> None:
    text = GOOD.replace("[0, 0, 1]", "[0, 0, 1e-300]") + "seam: [1e200, 1e200, 0]\n"
    spec = tubejoin.load_spec(write(tmp_path, text))
    assert spec.start.direction == (0.0, 0.0, 1.0)
    assert spec.seam == pytest.approx((2**-0.5, 2**-0.5, 0.0))


def test_null_means_the_default(tmp_path: Path) -> None:
    text = GOOD + "segments: null\nsamples: null\nunits: null\nname: null\ntwist: null\n"
    spec = tubejoin.load_spec(write(tmp_path, text, "nulls.yaml"))
    assert (spec.segments, spec.samples, spec.units, spec.name, spec.twist) == (
        64,
        32,
        "mm",
        "nulls",
        0.0,
    )


def test_a_fittings_file_points_to_batch(tmp_path: Path) -> None:
    path = write(tmp_path, "joints:\n  - name: a\n", "fittings.yaml")
    with pytest.raises(
        SpecError,
        match="fittings file of several joints; pick one with --joint NAME, or build them all",
    ):
        tubejoin.load_spec(path)


def test_missing_file_names_the_file(tmp_path: Path) -> None:
    with pytest.raises(SpecError, match=r"nope\.yaml: cannot read"):
        tubejoin.load_spec(tmp_path / "nope.yaml")


def test_parse_spec_without_a_name_is_named_joint() -> None:
    data = {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 2], "radius": 5},
        "end": {"center": [0, 0, 30], "direction": [0, 0, -1], "radius": 5},
    }
    spec = parse_spec(data)
    assert spec.name == "joint" and spec.source is None
    assert spec.start.direction == (0.0, 0.0, 1.0)
    assert parse_spec(data, default_name="given").name == "given"


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("segmnets: 64", r"segmnets: unknown key; did you mean 'segments'\? \(expected one of"),
        (
            "start: {center: [0, 0, 0], direction: [0, 0, 1], raduis: 10}",
            "start.raduis: unknown key; did you mean 'radius'",
        ),
        (
            "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10, diameter: 20}",
            "start.diameter: give radius or diameter, not both",
        ),
        ("bias: {kind: arcc}", "bias.kind: unknown bias rule 'arcc'; did you mean 'arc'"),
        ("bias: {kind: exponential, powr: 3}", "bias.powr: unknown key; did you mean 'power'"),
        ("units: mmm", "units: must be one of mm, cm, m, in; got string 'mmm' .did you mean 'mm'"),
        (
            "start: {center: [0, 0], direction: [0, 0, 1], radius: 10}",
            "start.center: must be a list of 3 numbers, got 2 numbers$",
        ),
        ("seam: [1, 0, 0, 0]", "seam: must be a list of 3 numbers, got 4 numbers$"),
        ("seam: [1, x]", "seam: must be a list of 3 numbers, got a list of 2 items$"),
        ("seam: 1", "seam: must be a list of 3 numbers, got int 1$"),
    ],
)
def test_typos_get_a_hint(tmp_path: Path, override: str, message: str) -> None:
    path = write(tmp_path, _merge(GOOD, override))
    with pytest.raises(SpecError, match=message):
        tubejoin.load_spec(path)


def test_unrelated_key_gets_no_guess(tmp_path: Path) -> None:
    with pytest.raises(SpecError) as caught:
        tubejoin.load_spec(write(tmp_path, _merge(GOOD, "colour: red")))
    assert "did you mean" not in str(caught.value)


# --- the value objects validate themselves, with the messages of the YAML path ---------------

START = TubeEnd((0, 0, 0), (0, 0, 1), 10)
END = TubeEnd((40, 0, 40), (-1, 0, 0), 10)

LIBRARY_CASES = [
    # (a spec built in Python, the same spec's override in YAML, the message of both)
    (
        lambda: Spec("x", START, TubeEnd((0, 0, 30), (0, 0, -1), -5)),
        "end: {center: [0, 0, 30], direction: [0, 0, -1], radius: -5}",
        "end.radius: must be > 0, got -5",
    ),
    (
        lambda: Spec("x", TubeEnd((0, 0), (0, 0, 1), 10), END),
        "start: {center: [0, 0], direction: [0, 0, 1], radius: 10}",
        "start.center: must be a list of 3 numbers, got 2 numbers",
    ),
    (
        lambda: Spec("x", TubeEnd((0, 0, 0), (0, 0, 0), 10), END),
        "start: {center: [0, 0, 0], direction: [0, 0, 0], radius: 10}",
        "start.direction: must not be a zero-length vector, got [0, 0, 0]",
    ),
    (
        lambda: Spec("x", TubeEnd((0, 0, 0), (0, 0, 1), 10, extend=-2), END),
        "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10, extend: -2}",
        "start.extend: must be >= 0, got -2",
    ),
    (
        lambda: Spec("x", TubeEnd((0, 0, float("nan")), (0, 0, 1), 10), END),
        "start: {center: [0, 0, .nan], direction: [0, 0, 1], radius: 10}",
        "start.center[2]: must be finite, got nan",
    ),
    (lambda: Spec("x", START, END, segments=2), "segments: 2", "segments: must be >= 3, got 2"),
    (
        lambda: Spec("x", START, END, segments=64.5),
        "segments: 64.5",
        "segments: must be an integer, got 64.5",
    ),
    (lambda: Spec("x", START, END, samples=1), "samples: 1", "samples: must be >= 2, got 1"),
    (
        lambda: Spec("x", START, END, units="furlongs"),
        "units: furlongs",
        "units: must be one of mm, cm, m, in; got string 'furlongs'",
    ),
    (
        lambda: Spec("x", START, END, wall=10),
        "wall: 10",
        "wall: must be smaller than both radii (10, 10), got 10",
    ),
    (lambda: Spec("x", START, END, wall=-1), "wall: -1", "wall: must be > 0, got -1"),
    (
        lambda: Spec("x", START, END, seam=(0, 0, 3)),
        "seam: [0, 0, 3]",
        "seam: must not be parallel to start.direction, got [0.0, 0.0, 1.0]",
    ),
    (
        lambda: Spec("../up", START, END),
        "name: ../up",
        "name: must match [A-Za-z0-9._-]+ and not be only dots, got '../up'",
    ),
    (
        lambda: Spec("x", START, END, twist="1:30"),
        "twist: '1:30'",
        "twist: must be a number, got string '1:30'",
    ),
    (
        lambda: Spec("x", START, TubeEnd((0, 0, 0), (-1, 0, 0), 10)),
        "end: {center: [0, 0, 0], direction: [-1, 0, 0], radius: 10}",
        "end.center: coincides with start.center [0.0, 0.0, 0.0]",
    ),
    (
        lambda: Spec("x", START, END, bias=Bias("constant")),
        "bias: {kind: constant}",
        "bias.length: is required",
    ),
    (
        lambda: Spec("x", START, END, bias=Bias("exponential", {"mix": 2})),
        "bias: {kind: exponential, mix: 2}",
        "bias.mix: must be <= 1, got 2",
    ),
    (
        lambda: Spec("x", START, END, bias=Bias("linear", {"scale": 0})),
        "bias: {scale: 0}",
        "bias.scale: must be > 0, got 0",
    ),
    (
        lambda: Spec("x", START, END, bias="spline"),
        "bias: spline",
        "bias.kind: unknown bias rule 'spline'; expected one of: linear, exponential",
    ),
]


@pytest.mark.parametrize(
    ("make", "override", "message"), LIBRARY_CASES, ids=[m for _, _, m in LIBRARY_CASES]
)
def test_a_spec_built_in_python_obeys_the_file_rules(
    tmp_path: Path, make: Any, override: str, message: str
) -> None:
    path = write(tmp_path, _merge(GOOD, override))
    with pytest.raises(SpecError) as from_file:
        tubejoin.load_spec(path)
    assert str(from_file.value).startswith(f"{path}: {message}")
    with pytest.raises(SpecError) as from_python:
        make()
    # the value object names the field by its own name (radius); inside a Spec, its path
    field = message.split(": ", 1)[0]
    assert from_python.value.message == from_file.value.message
    assert field.endswith(from_python.value.field) and from_python.value.field
    assert isinstance(from_python.value, ValueError)


def test_build_of_a_library_spec_with_a_negative_radius_is_refused() -> None:
    with pytest.raises(SpecError, match=r"^radius: must be > 0, got -5$"):
        tubejoin.build(Spec("x", START, end=TubeEnd((0, 0, 30), (0, 0, -1), -5)))


def test_replace_revalidates() -> None:
    spec = Spec("x", START, END, wall=2)
    with pytest.raises(SpecError, match="wall: must be smaller than both radii"):
        replace(spec, wall=20)


def test_value_objects_store_canonical_values() -> None:
    end = TubeEnd([0, 0, 30], np.array([0.0, 0.0, -4.0]), 5)
    assert end.center == (0.0, 0.0, 30.0) and isinstance(end.center, tuple)
    assert end.direction == (0.0, 0.0, -1.0) and end.radius == 5.0
    assert isinstance(end.radius, float)
    spec = Spec("x", START, end, segments=16.0, seam=(2, 0, 0), bias="arc")
    assert spec.segments == 16 and isinstance(spec.segments, int)
    assert spec.seam == (1.0, 0.0, 0.0) and spec.bias == Bias("arc")
    assert Bias("exponential", {"power": 3, "mix": None}).params == {"power": 3.0}


def test_a_python_spec_builds_like_the_file(tmp_path: Path) -> None:
    from_file = tubejoin.load_spec(write(tmp_path, GOOD, "x.yaml"))
    spec = Spec("x", START, TubeEnd((40, 0, 40), (-2, 0, 0), 10))
    assert replace(from_file, source=None) == spec
    joint = tubejoin.build(spec)
    assert joint.report.passed
    np.testing.assert_array_equal(joint.vertices, tubejoin.build(from_file).vertices)


@pytest.mark.parametrize(
    ("file_name", "name"),
    [
        ("my elbow.yaml", "my-elbow"),
        ("mön elbow.yaml", "mon-elbow"),
        ("Ångström_tee.v2.yml", "Angstrom_tee.v2"),
        ("ﬁtting (copy).yaml", "fitting-copy"),
        ("弯头.yaml", "joint"),
        ("...yaml", "joint"),
    ],
)
def test_default_names(file_name: str, name: str) -> None:
    assert default_name(file_name) == name


def test_vertex_count_is_known_before_building(tmp_path: Path) -> None:
    spec = tubejoin.load_spec(write(tmp_path, GOOD + "segments: 10\nsamples: 7\nwall: 1\n"))
    assert spec.vertex_count == 2 * 10 * 7
    joint = tubejoin.build(spec)
    assert len(joint.vertices) == spec.vertex_count


def test_vertex_cap_is_checked_before_allocation(tmp_path: Path) -> None:
    spec = tubejoin.load_spec(write(tmp_path, GOOD + "segments: 100000\nsamples: 100000\n"))
    with pytest.raises(
        SpecError,
        match=r"segments: .* more than the cap of 12,000,000 \(raise it with max_vertices=\)",
    ):
        tubejoin.build(spec)


def test_an_integer_too_large_for_a_float_is_a_spec_error(tmp_path: Path) -> None:
    huge = "1" + "0" * 400
    path = tmp_path / "huge.yaml"
    path.write_text(
        f"start: {{center: [0, 0, 0], direction: [0, 0, 1], radius: {huge}}}\n"
        "end: {center: [0, 0, 30], direction: [0, 0, -1], radius: 5}\n"
    )
    with pytest.raises(
        SpecError,
        match=r"start\.radius: is too large for a number, got an "
        r"integer of 401 digits",
    ):
        tubejoin.load_spec(path)
    with pytest.raises(SpecError, match=r"^center\[1\]: is too large"):
        TubeEnd((0, 10**400, 0), (0, 0, 1), 5)
