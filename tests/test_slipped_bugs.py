"""Assertions for bugs that once slipped past every test: a hollow exponential joint's inner
surface must use the outer surface's ``L``; batch reports list joints by name, identically
whatever ``-j`` is and on a rerun."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from conftest import build_data, sample_data, with_changes
from reference import (
    hermite,
    joint_volume,
    polygon_factor,
    seam_start,
    tangents,
    transported_seam,
    unit,
)

from tubejoin.cli import main

SEGMENTS, SAMPLES = 128, 64


@pytest.fixture(scope="module")
def hollow_exponential() -> tuple[dict, object]:
    data = with_changes(
        sample_data("elbow"),
        wall=2,
        bias={"kind": "exponential"},
        segments=SEGMENTS,
        samples=SAMPLES,
    )
    return data, build_data(data)


def test_hollow_exponential_joint_passes_with_the_reference_volume(hollow_exponential) -> None:
    data, joint = hollow_exponential
    assert joint.report.passed, joint.report.failures
    assert joint.report.genus == 1
    expected = joint_volume(data) * polygon_factor(SEGMENTS)
    assert joint.report.volume == pytest.approx(expected, rel=1e-3)


def inner_grid(data: dict, reference_length: float) -> np.ndarray:
    """The reference inner surface's ``(samples, segments, 3)`` points: rings of radius
    ``r - wall`` joined by hermites whose exponential bias uses ``reference_length``."""
    start, end = data["start"], data["end"]
    c0, c1 = np.asarray(start["center"], float), np.asarray(end["center"], float)
    t_s = unit(np.asarray(start["direction"], float))
    t_e = -unit(np.asarray(end["direction"], float))
    u0, u1 = seam_start(data, t_s), transported_seam(data)
    v0, v1 = np.cross(t_s, u0), np.cross(t_e, u1)
    phi = 2 * np.pi * np.arange(SEGMENTS) / SEGMENTS
    cos, sin = np.cos(phi)[:, None], np.sin(phi)[:, None]
    r0, r1 = start["radius"] - data["wall"], end["radius"] - data["wall"]
    a = c0 + r0 * (cos * u0 + sin * v0)
    b = c1 + r1 * (cos * u1 + sin * v1)
    params = {"reference_length": reference_length}
    m0, m1 = tangents("exponential", params, a, b, t_s, t_e, 0.0)
    return hermite(a, m0, b, m1, np.linspace(0.0, 1.0, SAMPLES))


def nearest_distances(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    return np.array([np.linalg.norm(vertices - p, axis=1).min() for p in points.reshape(-1, 3)])


def test_hollow_inner_surface_uses_the_outer_reference_length(hollow_exponential) -> None:
    data, joint = hollow_exponential
    outer_l = 3 * (data["start"]["radius"] + data["end"]["radius"]) / 2  # 30
    inner_l = 3 * (data["start"]["radius"] + data["end"]["radius"] - 2 * data["wall"]) / 2
    picked = (slice(None, None, 7), slice(None, None, 9))  # a spread of samples and slices
    right = inner_grid(data, outer_l)[picked]
    wrong = inner_grid(data, inner_l)[picked]
    assert nearest_distances(right, joint.vertices).max() < 1e-6
    # the bug's surface is measurably elsewhere, so the assertion above can tell them apart
    assert nearest_distances(wrong[1:-1], joint.vertices).max() > 0.1


def specs(folder: Path, count: int = 10) -> Path:
    folder.mkdir()
    for index in range(count):
        # names whose order differs from the order of the files and of their build times
        name = f"joint-{(index * 7) % count:02d}"
        (folder / f"file-{index:02d}.yaml").write_text(
            f"name: {name}\nsegments: {12 + 4 * (count - index)}\nsamples: 6\n"
            "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 5}\n"
            f"end: {{center: [{10 + index}, 0, 20], direction: [-1, 0, 0], radius: 5}}\n"
        )
    return folder


def report_without_times(path: Path) -> dict:
    data = json.loads(path.read_text())
    for joint in data["joints"]:
        joint.pop("seconds")
    data["summary"].pop("seconds")
    data["summary"].pop("jobs")
    return data


def test_report_rows_are_by_name_and_identical_across_jobs_and_reruns(tmp_path: Path) -> None:
    source = specs(tmp_path / "specs")
    reports = []
    for run, jobs in enumerate(["1", "2", "2"]):
        out = tmp_path / f"out-{run}"
        report = tmp_path / f"report-{run}.json"
        arguments = ["batch", str(source), "-o", str(out), "-j", jobs, "--report", str(report)]
        result = CliRunner().invoke(main, arguments)
        assert result.exit_code == 0, result.output
        data = report_without_times(report)
        names = [joint["name"] for joint in data["joints"]]
        assert names == [f"joint-{i:02d}" for i in range(10)]
        for joint in data["joints"]:
            joint["outputs"] = [Path(p).name for p in joint["outputs"]]
        data["summary"].pop("outdir")
        reports.append(data)
    assert reports[0] == reports[1] == reports[2]
    # a rerun over the same folder: every row skipped, still by name
    rerun = tmp_path / "rerun.json"
    arguments = ["batch", str(source), "-o", str(tmp_path / "out-0"), "--report", str(rerun)]
    assert CliRunner().invoke(main, [*arguments, "-j", "2"]).exit_code == 0
    rows = report_without_times(rerun)["joints"]
    assert [row["name"] for row in rows] == [f"joint-{i:02d}" for i in range(10)]
    assert {row["status"] for row in rows} == {"skipped"}
