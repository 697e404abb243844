"""The volume band: a joint's volume over its centreline estimate must lie in 0.5–1.5 unless the
spec, the library call or ``--volume-band`` says otherwise."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

import tubejoin
from tubejoin.checks.volume import check_volume
from tubejoin.cli import main
from tubejoin.errors import SpecError
from tubejoin.mesh.volume import accepted_band
from tubejoin.spec import DEFAULT_VOLUME_BAND, parse_spec

ELBOW = {
    "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
    "end": {"center": [40, 0, 40], "direction": [-1, 0, 0], "radius": 10},
    "segments": 24,
    "samples": 12,
}


@pytest.fixture(scope="module")
def clean_report() -> tubejoin.CheckReport:
    # the band applies where the exact self-intersection test did not run
    report = tubejoin.build(parse_spec(ELBOW), self_check=False).report
    assert report.passed and report.intersections is None
    return report


def test_the_default_band_is_half_to_one_and_a_half() -> None:
    assert DEFAULT_VOLUME_BAND == (0.5, 1.5)


@pytest.mark.parametrize(
    ("ratio", "passes"),
    [
        (0.4, False),
        (0.49, False),
        (0.5, True),
        (1.0, True),
        (1.5, True),
        (1.51, False),
        (1.7, False),
    ],
)
def test_the_band_is_pinned(
    clean_report: tubejoin.CheckReport, ratio: float, passes: bool
) -> None:
    # the same clean mesh against an estimate that puts its volume at `ratio` of it
    report = check_volume(clean_report, clean_report.volume / ratio, DEFAULT_VOLUME_BAND)
    assert report.passed is passes
    if not passes:
        (message,) = report.failures
        assert f"is {ratio:.2f} × its centreline estimate" in message
        assert "outside the volume band 0.5–1.5" in message
        assert "--volume-band" in message and "volume_band" in message


@pytest.mark.parametrize(
    ("band", "ratio", "passes"),
    [
        ((0.3, 2.0), 0.4, True),
        ((0.3, 2.0), 1.7, True),
        ((0.3, 2.0), 2.1, False),
        ("off", 0.01, True),
    ],
)
def test_a_wider_band_or_none(
    clean_report: tubejoin.CheckReport, band: object, ratio: float, passes: bool
) -> None:
    expected = clean_report.volume / ratio
    assert check_volume(clean_report, expected, accepted_band(band)).passed is passes


def test_spec_library_and_command_line_options(tmp_path: Path) -> None:
    # the elbow's ratio is about 1.0: a band of 1.2–2 makes it fail, off makes it pass again
    narrow = {**ELBOW, "volume_band": [1.2, 2]}
    unchecked = {"self_check": False}
    failed = tubejoin.build(parse_spec(narrow), **unchecked).report
    assert [f for f in failed.failures if "outside the volume band 1.2–2" in f]
    assert tubejoin.build(parse_spec(narrow), volume_band="off", **unchecked).report.passed
    assert tubejoin.build(parse_spec({**ELBOW, "volume_band": "off"}), **unchecked).report.passed
    assert not tubejoin.build(parse_spec(ELBOW), volume_band=(1.2, 2), **unchecked).report.passed
    # with the exact test, a mesh it passed is valid and the band does not refuse it
    assert tubejoin.build(parse_spec(narrow)).report.passed

    spec = tmp_path / "elbow.yaml"
    spec.write_text(
        "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}\n"
        "end: {center: [40, 0, 40], direction: [-1, 0, 0], radius: 10}\n"
        "segments: 24\nsamples: 12\n"
    )
    runner = CliRunner()
    result = runner.invoke(
        main,
        [
            "build",
            str(spec),
            "-o",
            str(tmp_path / "a.stl"),
            "--volume-band",
            "1.2,2",
            "--no-self-check",
        ],
    )
    assert result.exit_code == 1 and "outside the volume band 1.2–2" in result.output
    assert not (tmp_path / "a.stl").exists()
    result = runner.invoke(
        main,
        [
            "batch",
            str(spec),
            "-o",
            str(tmp_path / "out"),
            "-j",
            "1",
            "--volume-band",
            "1.2,2",
            "--no-self-check",
        ],
    )
    assert result.exit_code == 1 and "outside the volume band 1.2–2" in result.output
    result = runner.invoke(
        main,
        [
            "batch",
            str(spec),
            "-o",
            str(tmp_path / "out"),
            "-j",
            "1",
            "--volume-band",
            "off",
            "--no-self-check",
        ],
    )
    assert result.exit_code == 0, result.output
    result = runner.invoke(main, ["build", str(spec), "--volume-band", "2,1"])
    assert result.exit_code == 2 and "must have low < high, got [2, 1]" in result.output


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ([1, 0.5], r"volume_band: must have low < high, got \[1, 0.5\]"),
        ([-1, 2], r"volume_band\[0\]: must be >= 0, got -1"),
        ("of", "volume_band: must be \\[low, high\\] or off, got string 'of'"),
        ([1], "volume_band: must be \\[low, high\\] or off, got 1 number"),
    ],
)
def test_bad_bands_are_spec_errors(value: object, message: str) -> None:
    with pytest.raises(SpecError, match=message):
        parse_spec({**ELBOW, "volume_band": value})
