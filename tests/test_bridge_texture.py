"""A bridged mesh's texture coordinates and declared grids: each tube is textured as a joint's
wall (u round its loops, v by arc length along it, mirrored inside a bore), the input's faces
are projected without splitting its vertices, and the tubes' interior rows are declared to the
structured certificate, which changes no verdict."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import trimesh
from bridge_meshes import elbow_pair, hollow_stub
from test_export import NODE, VALIDATOR, assert_validator_clean
from test_fitting_texture import angle_about, circular_spread
from test_loop_texture import glb_texture, obj_texture

import tubejoin
from tubejoin.checks import MAX_LISTED, as_stored, check
from tubejoin.mesh.bridge import bridge
from tubejoin.spec import parse_spec

SECTIONS = 32


def corner_uv_of_tube(bridged, number: int) -> tuple[np.ndarray, np.ndarray]:
    """Positions ``(k, 3)`` and texture coordinates ``(k, 2)`` of every corner of tube
    ``number``'s faces, read back from the GLB (matched to the mesh's faces by position)."""
    positions, uv, faces = glb_texture(bridged.encode("glb", gltf_frame="raw"))
    mine = bridged.groups == number + 1
    np.testing.assert_allclose(
        positions[faces[mine]], bridged.vertices[bridged.faces[mine]], atol=1e-5
    )
    return positions[faces[mine]].reshape(-1, 3), uv[faces[mine]].reshape(-1, 2)


def test_a_tube_is_textured_round_its_loops_and_along_its_length() -> None:
    vertices, faces = elbow_pair(sections=(SECTIONS, SECTIONS))
    bridged = bridge(vertices, faces, samples=24)
    assert bridged.report.passed
    points, uv = corner_uv_of_tube(bridged, 0)
    tile = 2 * SECTIONS * 10.0 * math.sin(math.pi / SECTIONS)  # the 32-gon loops' perimeter
    # the start loop lies in z = 0, the tube leaving it along +z: u is the angle about +z
    start = np.abs(points[:, 2]) < 1e-6
    assert start.sum() > SECTIONS
    assert circular_spread(uv[start, 0] - angle_about(points[start], 2)) < 1e-6
    np.testing.assert_allclose(uv[start, 1], 0.0, atol=1e-9)
    # the end loop (x = 40, the tube arriving along +x): u is the angle about +x
    end = np.abs(points[:, 0] - 40.0) < 1e-6
    assert end.sum() > SECTIONS
    centred = points[end] - [40.0, 0.0, 40.0]
    assert circular_spread(uv[end, 0] - angle_about(centred, 0)) < 1e-6
    # v at the end loop: the tube's length (by its rows' centroids) over the loops' perimeter
    rows = bridged.vertices[bridged.indices[0][SECTIONS:-SECTIONS]].reshape(-1, SECTIONS, 3)
    centroids = np.concatenate([[[0.0, 0.0, 0.0]], rows.mean(axis=1), [[40.0, 0.0, 40.0]]])
    length = np.linalg.norm(np.diff(centroids, axis=0), axis=1).sum()
    assert 40 * math.sqrt(2) < length < 20 * math.pi  # between the chord and the quarter circle
    np.testing.assert_allclose(uv[end, 1] * tile, length, rtol=1e-9)
    assert np.ptp(uv.reshape(-1, 3, 2)[..., 0], axis=1).max() < 0.2  # no face across the seam


def test_a_tube_between_bores_reads_unmirrored_from_inside() -> None:
    vertices, faces = elbow_pair(sections=(SECTIONS, SECTIONS), maker=hollow_stub)
    bridged = bridge(vertices, faces, samples=16)
    assert bridged.report.passed
    inward = [number for number, tube in enumerate(bridged.tubes) if tube.inward]
    outward = [number for number, tube in enumerate(bridged.tubes) if not tube.inward]
    assert len(inward) == len(outward) == 1
    for number, sign in ((outward[0], 1), (inward[0], -1)):
        points, uv = corner_uv_of_tube(bridged, number)
        start = np.abs(points[:, 2]) < 1e-6
        assert circular_spread(uv[start, 0] - sign * angle_about(points[start], 2)) < 1e-6


def test_the_inputs_vertices_stay_one_each_and_first(tmp_path: Path) -> None:
    vertices, faces = elbow_pair(sections=(SECTIONS, SECTIONS))
    bridged = bridge(vertices, faces, samples=12)
    positions, _, _ = obj_texture(bridged.encode("obj"))
    np.testing.assert_allclose(positions[: len(vertices)], vertices, atol=1e-6)
    glb_positions, glb_uv, glb_faces = glb_texture(bridged.encode("glb", gltf_frame="raw"))
    input_faces = bridged.groups == 0
    # the input's faces are projected on its two longest box sides (x and z), one (u, v) per
    # vertex, at the tubes' density
    corners = glb_faces[input_faces].reshape(-1)
    points = glb_positions[corners]
    low = vertices.min(axis=0)
    tile = 2 * SECTIONS * 10.0 * math.sin(math.pi / SECTIONS)
    np.testing.assert_allclose(glb_uv[corners], (points - low)[:, [0, 2]] / tile, atol=1e-5)
    assert len(np.unique(corners)) == len(vertices)  # the GLB splits none of the input's vertices
    if NODE is not None and VALIDATOR is not None:
        output = tmp_path / "bridged.glb"
        bridged.export(output)
        assert_validator_clean(output)


def elbow_wall() -> tuple[np.ndarray, np.ndarray]:
    """An elbow's wall without its caps: one part with two holes, which a linear bias bridges
    through the elbow itself (a self-intersecting ring) and an exponential one around it."""
    elbow = tubejoin.build(
        parse_spec(
            {
                "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 5},
                "end": {"center": [40, 0, 40], "direction": [-1, 0, 0], "radius": 5},
                "segments": 24,
                "samples": 16,
            }
        )
    )
    wall = trimesh.Trimesh(elbow.vertices, elbow.faces[elbow.groups == 0], process=False)
    wall.remove_unreferenced_vertices()
    return np.asarray(wall.vertices), np.asarray(wall.faces)


@pytest.mark.parametrize(
    ("case", "bias", "passes"),
    [
        ("elbow", "linear", True),
        ("hollow", "linear", True),
        ("ring", "exponential", True),
        ("ring", "linear", False),
    ],
)
def test_declared_grids_change_no_verdict(case: str, bias: str, passes: bool) -> None:
    """The bridged check with the tubes' grids declared and the same check of the same stored
    mesh without them agree: verdict, genus and intersecting pairs (counted up to
    ``MAX_LISTED``, where the check stops looking)."""
    if case == "ring":
        vertices, faces = elbow_wall()
    else:
        maker = {"maker": hollow_stub} if case == "hollow" else {}
        vertices, faces = elbow_pair(sections=(SECTIONS, SECTIONS), **maker)
    bridged = bridge(vertices, faces, samples=16, bias=bias)
    assert bridged.report.passed is passes
    plain = check(as_stored(bridged.vertices), bridged.faces, expected_genus=bridged.report.genus)
    assert (plain.passed, min(plain.intersections, MAX_LISTED), plain.genus) == (
        bridged.report.passed,
        min(bridged.report.intersections, MAX_LISTED),
        bridged.report.genus,
    )
    assert passes or bridged.report.intersections >= MAX_LISTED
