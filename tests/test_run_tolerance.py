"""``tolerance`` in runs and fittings, and the deviation reported without one (issue 18).

Distances come from tests/reference.py's closed forms (exact torus, cylinder), measured over
every vertex, edge midpoint and face centroid of the built mesh.
"""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import numpy as np
import pytest
import reference
import yaml
from click.testing import CliRunner
from conftest import SAMPLES

import tubejoin
from tubejoin.cli import main
from tubejoin.errors import SpecError
from tubejoin.spec import parse_spec
from tubejoin.spec.schema import spec_schema


def sample_points(built) -> np.ndarray:
    return reference.mesh_sample_points(built.vertices, built.faces)


@pytest.mark.parametrize("degrees", [10, 120, 200, 350])
@pytest.mark.parametrize("tolerance", [0.1, 0.01, 0.001])
def test_a_bend_step_is_within_its_tolerance_of_the_exact_torus(degrees, tolerance) -> None:
    scale = 200.0 * tolerance  # the same counts at every tolerance: sizes stay small
    bend, radius = 0.2 * scale, 0.05 * scale
    spec = {
        "name": "bend",
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": radius},
        "bend": {"angle": degrees, "radius": bend, "toward": [1, 0, 0]},
        "tolerance": tolerance,
    }
    built = tubejoin.build(parse_spec(spec), check_mesh=False)
    distance = reference.torus_distance(
        sample_points(built), [bend, 0, 0], [0, 1, 0], [-1, 0, 0], bend, radius, degrees
    )
    assert distance.max() <= tolerance
    assert distance.max() > 0.5 * tolerance
    assert built.deviation.maximum == pytest.approx(distance.max(), rel=1e-3)


PIPE = {
    "name": "pipe",
    "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
    "steps": [
        {"straight": 20},
        {"bend": {"angle": 90, "radius": 30, "toward": [1, 0, 0]}},
        {"straight": 20},
        {"bend": {"angle": 90, "radius": 30, "roll": 90}, "tolerance": 0.01},
        {"straight": 20},
    ],
    "tolerance": 0.05,
}


def pipe_distances(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distances from the exact pipe: everywhere, and from the second bend alone."""
    second = reference.torus_distance(
        points, [50, 30, 50], [0, 0, 1], [0, -1, 0], 30, 10, 90, ends=False
    )
    pieces = [
        reference.cylinder_distance(points, [0, 0, 0], [0, 0, 20], 10, ends=False),
        reference.torus_distance(
            points, [30, 0, 20], [0, 1, 0], [-1, 0, 0], 30, 10, 90, ends=False
        ),
        reference.cylinder_distance(points, [30, 0, 50], [50, 0, 50], 10, ends=False),
        second,
        reference.cylinder_distance(points, [80, 30, 50], [80, 50, 50], 10, ends=False),
        reference.disc_distance(points, [0, 0, 0], [0, 0, 1], 10),
        reference.disc_distance(points, [80, 50, 50], [0, 1, 0], 10),
    ]
    return np.min(pieces, axis=0), second


def test_a_steps_pipe_meets_its_tolerances_step_by_step() -> None:
    built = tubejoin.build(parse_spec(PIPE), check_mesh=False)
    points = sample_points(built)
    everywhere, second = pipe_distances(points)
    assert everywhere.max() <= 0.05
    near_second = second <= everywhere + 1e-12  # the points the second bend is nearest to
    assert second[near_second].max() <= 0.01
    assert built.deviation.maximum == pytest.approx(everywhere.max(), rel=1e-3)


def test_given_samples_and_segments_are_kept_under_a_tolerance() -> None:
    spec = {
        **PIPE,
        "segments": 40,
        "steps": [{**PIPE["steps"][0], "samples": 3}, *PIPE["steps"][1:]],
    }
    built = tubejoin.build(parse_spec(spec), check_mesh=False)
    assert built.spec.segments == 40
    assert built.chain.samples[0] == 3


def test_a_fitting_with_a_tolerance_is_within_it_of_its_parts() -> None:
    spec = {
        "name": "cross",
        "tolerance": 0.02,
        "parts": [
            {
                "name": "main",
                "start": {"center": [-30, 0, 0], "direction": [1, 0, 0], "radius": 10},
                "steps": [{"straight": 60}],
            },
            {
                "name": "branch",
                "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 8},
                "steps": [{"straight": 25}],
            },
        ],
    }
    built = tubejoin.build(parse_spec(spec))
    assert built.report.passed
    points = sample_points(built)
    distance = np.minimum(
        reference.cylinder_distance(points, [-30, 0, 0], [30, 0, 0], 10),
        reference.cylinder_distance(points, [0, 0, 0], [0, 0, 25], 8),
    )
    assert distance.max() <= 0.02
    assert all(part.deviation.maximum <= 0.02 for part in built.parts)


def test_a_run_tolerance_that_is_not_positive_names_its_field() -> None:
    with pytest.raises(SpecError, match=r"steps\[1\]\.tolerance"):
        parse_spec({**PIPE, "steps": [PIPE["steps"][0], {"straight": 5, "tolerance": 0}]})


def test_the_schema_takes_tolerance_in_runs_and_their_steps() -> None:
    jsonschema.validate(PIPE, spec_schema())
    path = {
        "name": "p",
        "tolerance": 0.1,
        "path": [
            {"center": [0, 0, 0], "radius": 5, "tolerance": 0.05},
            {"center": [0, 0, 9], "radius": 5},
        ],
    }
    jsonschema.validate(path, spec_schema())
    run = parse_spec(path)
    assert run.tolerances() == (0.05, 0.1)  # one per port: the last one's leaves no segment
    built = tubejoin.build(run, check_mesh=False)
    distance = reference.cylinder_distance(sample_points(built), [0, 0, 0], [0, 0, 9], 5)
    assert distance.max() <= 0.05
    assert built.deviation.maximum == pytest.approx(distance.max(), rel=1e-3)


def test_a_bend_reports_its_deviation_from_the_torus_without_a_tolerance(tmp_path: Path) -> None:
    source = SAMPLES / "arc-elbow.yaml"
    result = CliRunner().invoke(
        main, ["build", str(source), "-o", str(tmp_path / "e.stl"), "--json"]
    )
    assert result.exit_code == 0, result.output
    reported = json.loads(result.output)["deviation"]
    built = tubejoin.build(parse_spec(yaml.safe_load(source.read_text())), check_mesh=False)
    exact = reference.torus_distance(
        sample_points(built), [40, 0, 0], [0, 1, 0], [-1, 0, 0], 40, 10, 90
    )
    assert reported == pytest.approx(exact.max(), rel=1e-3)
    assert reported > 0.013  # the cubic's floor, 2.7e-4 of the outer slice's radius 50


def test_a_closed_arc_loop_is_within_its_tolerance_of_the_torus() -> None:
    angles = np.arange(4) * np.pi / 2
    ports = [
        {
            "center": [40 * np.cos(a), 40 * np.sin(a), 0],
            "radius": 5,
            "tangent": [-np.sin(a), np.cos(a), 0],
        }
        for a in angles
    ]
    loop = {"name": "ring", "closed": True, "tolerance": 0.05, "bias": "arc", "path": ports}
    built = tubejoin.build(parse_spec(loop))
    assert built.report.passed
    distance = reference.torus_distance(
        sample_points(built), [0, 0, 0], [0, 0, 1], [1, 0, 0], 40, 5, 360 - 1e-9
    )
    assert 0.025 < distance.max() <= 0.05
    assert built.deviation.maximum == pytest.approx(distance.max(), rel=1e-3)
