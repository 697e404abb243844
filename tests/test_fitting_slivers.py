"""A fitting whose union has slivers that cross their neighbours once rounded (issue 25, §2).

The stored (float32) mesh must be clean: the build collapses the slivers and re-checks, and the
file it writes passes the brute-force reference of ``conftest`` (independent of tubejoin's
checks), which tests faces sharing one vertex too.
"""

from __future__ import annotations

from importlib.metadata import version

import numpy as np
import pytest
import yaml
from conftest import brute_force_intersections

import tubejoin
from tubejoin.checks.intersect import self_intersections
from tubejoin.exchange.load import load_mesh
from tubejoin.mesh.parts import build_parts
from tubejoin.spec import parse_spec

ISSUE_FITTING = """
parts:
- name: main
  path:
  - {center: [6.6, 101.3, -5.3], tangent: [-0.1, -1.0, 0.1], radius: 13.422}
  - {center: [-6.635978, -101.3428, 5.326235], tangent: [-0.065, -0.996, 0.052], radius: 13.422}
- name: p1
  path:
  - {center: [-5.05508, -77.199763, 4.057358], tangent: [0, -1, -1], radius: 11}
  - {center: [-25.8, -101.6, -20.3], radius: 11}
segments: 16
samples: 8
"""


def spec():
    return parse_spec(yaml.safe_load(ISSUE_FITTING), default_name="fitting")


@pytest.mark.skipif(
    int(version("manifold3d").split(".")[0]) < 4,
    reason="the premise holds for manifold3d 4's union; 3.x unions this spec without the sliver",
)
def test_the_unrepaired_union_crosses_itself_once_rounded():
    """The premise: the union as manifold3d 4 returns it, rounded to float32, is not clean."""
    built = build_parts(spec(), check_mesh=False)
    stored = built.vertices.astype(np.float32).astype(np.float64)
    assert len(self_intersections(stored, built.faces)) > 0
    assert len(brute_force_intersections(stored, built.faces)) > 0


def test_the_issue_fitting_builds_a_clean_file(tmp_path):
    built = tubejoin.build(spec())
    assert built.report.passed, built.report.failures
    path = tmp_path / "fitting.stl"
    built.export(str(path))
    vertices, faces = load_mesh(path)
    assert len(faces) == len(built.faces)
    assert brute_force_intersections(vertices, faces).tolist() == []
    assert self_intersections(vertices, faces).tolist() == []
    # the repair moved nothing by more than float32 rounding: volume within 1e-6 of the union's
    solids = [part.report.volume for part in built.parts]
    assert built.report.volume < sum(solids)
    unrepaired = build_parts(spec(), check_mesh=False)
    assert abs(built.report.volume - _volume(unrepaired.vertices, unrepaired.faces)) < (
        1e-6 * built.report.volume
    )


def _volume(vertices, faces):
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)
