"""Any spec either builds a joint that passes every check, or is refused clearly."""

from __future__ import annotations

import numpy as np
import pytest
from click.testing import CliRunner
from conftest import brute_force_intersections
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from independent import verdict

from tubejoin.checks import check
from tubejoin.cli import main
from tubejoin.errors import CheckFailed, SpecError
from tubejoin.exchange.load import load_mesh
from tubejoin.mesh.build import build
from tubejoin.spec import parse_spec

coordinate = st.floats(-50, 50, allow_nan=False)
vector = st.lists(coordinate, min_size=3, max_size=3)
direction = st.lists(st.floats(-1, 1, allow_nan=False), min_size=3, max_size=3)
bias = st.one_of(
    st.sampled_from(["linear", "exponential", "catmull-rom", "arc"]).map(lambda k: {"kind": k}),
    st.floats(0.1, 200).map(lambda length: {"kind": "constant", "length": length}),
)


@st.composite
def specs(draw):
    radius = draw(st.floats(1, 15))
    end_radius = draw(st.floats(1, 15))
    data = {
        "start": {"center": draw(vector), "direction": draw(direction), "radius": radius},
        "end": {"center": draw(vector), "direction": draw(direction), "radius": end_radius},
        "segments": draw(st.integers(8, 24)),
        "samples": draw(st.integers(4, 16)),
        "bias": draw(bias),
        "twist": draw(st.floats(-90, 90)),
    }
    if draw(st.booleans()):
        data["wall"] = draw(st.floats(0.1, 1.2)) * min(radius, end_radius) / 1.2 * 0.99
    return data


@settings(
    max_examples=120, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(specs())
def test_any_spec_builds_a_valid_joint_or_is_refused(data):
    """Accepted joints are valid and refused ones invalid, by a check sharing no code with
    tubejoin's (:mod:`independent`: manifold3d asked directly, exact triangle tests on the
    float32 mesh, pairs sharing a vertex included)."""
    try:
        spec = parse_spec(data, default_name="prop")
        joint = build(spec)
    except SpecError as error:
        assert str(error)
        return
    report = joint.report
    truth = verdict(joint.vertices, joint.faces, genus=1 if spec.hollow else 0)
    if report.passed:
        assert truth.valid, (truth.problems, truth.crossing_shared[:5], data)
        assert report.volume == pytest.approx(truth.volume, rel=1e-9)
        assert len(brute_force_intersections(joint.vertices, joint.faces)) == 0
        return
    assert not truth.valid, (report.failures, data)


VALID_BUT_OUTSIDE_THE_BAND = {
    # found by the property test above, once refused by the volume band alone; independently
    # valid closed manifolds of one body (the exponential one bulges to 2.6× its estimate)
    "sheared-arc": {
        "start": {
            "center": [-0.4, -50, -22.77],
            "direction": [-0.9126, 1, -0.7778],
            "radius": 1.5,
        },
        "end": {"center": [0, 0, 0], "direction": [1, -0.7778, 0], "radius": 1},
        "segments": 12,
        "samples": 12,
        "bias": {"kind": "arc"},
        "twist": -68,
    },
    "exponential-drop": {
        "start": {"center": [-32.9, -1.5, 50], "direction": [1, 0, 0], "radius": 4.3},
        "end": {"center": [-17.9, -25.6, -17.9], "direction": [0, 0, -1], "radius": 1},
        "segments": 8,
        "samples": 13,
        "bias": {"kind": "exponential"},
    },
}


@pytest.mark.parametrize("name", sorted(VALID_BUT_OUTSIDE_THE_BAND))
def test_valid_joints_outside_the_old_volume_band_pass(name: str) -> None:
    data = VALID_BUT_OUTSIDE_THE_BAND[name]
    joint = build(parse_spec(data, default_name=name))
    assert verdict(joint.vertices, joint.faces, genus=0).valid
    assert joint.report.passed, joint.report.failures


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(specs())
def test_the_cli_never_leaves_an_invalid_file(tmp_path_factory, data):
    import yaml

    folder = tmp_path_factory.mktemp("prop")
    spec = folder / "prop.yaml"
    spec.write_text(yaml.safe_dump(data))
    output = folder / "prop.stl"
    result = CliRunner().invoke(main, ["build", str(spec), "-o", str(output)])
    assert result.exit_code in (0, 1, 2), result.output
    assert "Traceback" not in result.output
    if result.exit_code:
        assert not output.exists()
        return
    vertices, faces = load_mesh(output)
    assert check(vertices, faces, expected_genus=1 if "wall" in data else 0).passed
    assert not isinstance(result.exception, (CheckFailed, SpecError))
    assert np.isfinite(vertices).all()


@settings(
    max_examples=15,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(specs())
def test_a_spec_validate_accepts_builds_or_fails_its_check_with_a_message(tmp_path_factory, data):
    import yaml

    folder = tmp_path_factory.mktemp("validate")
    spec = folder / "prop.yaml"
    spec.write_text(yaml.safe_dump(data))
    validated = CliRunner().invoke(main, ["validate", str(spec)])
    assert validated.exit_code in (0, 2) and "Traceback" not in validated.output
    if validated.exit_code == 2:
        assert validated.output.startswith(f"prop ({spec}): invalid: ")
        return
    assert validated.output == f"prop ({spec}): ok\n"
    # accepted: the build never raises anything but a size refusal, and a failure says why
    try:
        joint = build(parse_spec(yaml.safe_load(spec.read_text()), default_name="prop"))
    except SpecError as error:
        assert "vertices" in str(error) or "overflows" in str(error), error
        return
    report = joint.report
    assert report.passed or (report.failures and all(report.failures))
