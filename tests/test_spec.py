"""Spec loading: every field validated, errors that name the file, the field and the value."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

import tubejoin
from tubejoin.errors import SpecError
from tubejoin.spec import parse_spec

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
        SpecError, match="fittings file of several joints; build it with tubejoin batch"
    ):
        tubejoin.load_spec(path)


def test_missing_file_names_the_file(tmp_path: Path) -> None:
    with pytest.raises(SpecError, match=r"nope\.yaml: cannot read"):
        tubejoin.load_spec(tmp_path / "nope.yaml")


def test_parse_spec_without_a_name_needs_one() -> None:
    with pytest.raises(SpecError, match="name: is required"):
        parse_spec({"start": {}, "end": {}})


def test_vertex_count_is_known_before_building(tmp_path: Path) -> None:
    spec = tubejoin.load_spec(write(tmp_path, GOOD + "segments: 10\nsamples: 7\nwall: 1\n"))
    assert spec.vertex_count == 2 * 10 * 7
    joint = tubejoin.build(spec)
    assert len(joint.vertices) == spec.vertex_count


def test_vertex_cap_is_checked_before_allocation(tmp_path: Path) -> None:
    spec = tubejoin.load_spec(write(tmp_path, GOOD + "segments: 100000\nsamples: 100000\n"))
    with pytest.raises(
        SpecError,
        match=r"segments: .* more than the cap of 8,000,000 \(raise it with --max-vertices\)",
    ):
        tubejoin.build(spec)
