"""A fitting's texture coordinates, read back from its GLB and OBJ files: each part keeps its own
u (round its rings) and v (along its centre curve), on its outer wall and on its bore, and the
faces the union cuts near the junction interpolate them; no face stretches across a seam."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from conftest import sample_data
from test_export import NODE, VALIDATOR, assert_validator_clean
from test_loop_texture import glb_texture, obj_texture

import tubejoin
from tubejoin.spec import parse_spec

RADIUS, WALL = 10.0, 2.0


def tee() -> tubejoin.Assembly:
    fitting = tubejoin.build(parse_spec(sample_data("tee")))
    assert fitting.report.passed, fitting.report.failures
    return fitting


def corners_on_cylinder(
    positions: np.ndarray, faces: np.ndarray, axis: int, radius: float
) -> np.ndarray:
    """``(k, 2)`` (face, corner) of every wall face whose corners lie on the cylinder of
    ``radius`` about coordinate axis ``axis`` (through the origin): not the end faces, whose
    corners can all lie on its rim circle too."""
    others = [a for a in range(3) if a != axis]
    corner_points = positions[faces]
    radial = np.linalg.norm(corner_points[..., others], axis=2)
    on = np.all(np.abs(radial - radius) < 1e-4, axis=1)
    wall = np.ptp(corner_points[..., axis], axis=1) > 1e-6
    which = np.flatnonzero(on & wall)
    return np.stack(np.meshgrid(which, np.arange(3), indexing="ij"), axis=-1).reshape(-1, 2)


def angle_about(points: np.ndarray, axis: int) -> np.ndarray:
    """Turns (fraction of a full turn) about coordinate ``axis``, anticlockwise seen from +axis."""
    a, b = [(1, 2), (2, 0), (0, 1)][axis]
    return np.arctan2(points[:, b], points[:, a]) / (2 * math.pi)


def circular_spread(values: np.ndarray) -> float:
    """Largest distance (in turns) of ``values`` mod 1 from their circular mean."""
    mean = np.angle(np.exp(2j * np.pi * values).mean()) / (2 * np.pi)
    return float(np.abs((values - mean + 0.5) % 1.0 - 0.5).max())


@pytest.fixture(scope="module")
def tee_glb() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return glb_texture(tee().encode("glb", gltf_frame="raw"))


@pytest.mark.parametrize(
    ("axis", "radius", "start", "sign", "beyond"),
    [
        (0, RADIUS, -60.0, 1, 15.0),  # the main run's outer wall, both sides of the branch
        (0, RADIUS - WALL, -60.0, -1, 15.0),  # its bore, seen from inside: u turns the other way
        (1, RADIUS, 0.0, 1, 15.0),  # the branch's outer wall
        (1, RADIUS - WALL, 0.0, -1, 15.0),  # the branch's bore
    ],
    ids=["main outer", "main bore", "branch outer", "branch bore"],
)
def test_each_part_keeps_its_own_u_and_v(
    tee_glb: tuple[np.ndarray, np.ndarray, np.ndarray],
    axis: int,
    radius: float,
    start: float,
    sign: int,
    beyond: float,
) -> None:
    positions, uv, faces = tee_glb
    corners = corners_on_cylinder(positions, faces, axis, radius)
    points = positions[faces[corners[:, 0], corners[:, 1]]]
    far = np.abs(points[:, axis]) > beyond if axis == 0 else points[:, axis] > beyond
    assert far.sum() > 100
    corner_uv = uv[faces[corners[:, 0], corners[:, 1]]]
    # u is the fraction of the way round, from the part's seam, anticlockwise about its travel
    # direction outside (clockwise seen from the bore, where the surface faces the other way)
    assert circular_spread(corner_uv[far, 0] - sign * angle_about(points[far], axis)) < 1e-6
    # v is the arc length from the part's first ring over its circumference
    tile = 2 * math.pi * radius
    np.testing.assert_allclose(
        corner_uv[far, 1] * tile, points[far, axis] - start, rtol=0, atol=2e-4
    )


def test_the_faces_the_union_cuts_interpolate_their_parts(
    tee_glb: tuple[np.ndarray, np.ndarray, np.ndarray],
) -> None:
    """Near the branch the union has new vertices on the main tube's facets: their u is the
    linear interpolation of the facet's ring vertices (within a chord's sagitta of the angle),
    their v exactly the arc length along the main tube."""
    positions, uv, faces = tee_glb
    corners = corners_on_cylinder(positions, faces, 0, RADIUS)
    near = corners[np.abs(positions[faces[corners[:, 0], corners[:, 1]], 0]) < 10.0]
    points = positions[faces[near[:, 0], near[:, 1]]]
    corner_uv = uv[faces[near[:, 0], near[:, 1]]]
    off_ring = np.abs(np.linalg.norm(points[:, 1:], axis=1) - RADIUS) > 1e-6
    assert off_ring.sum() == 0  # every corner on the cylinder proper: ring vertices or its rows
    assert len(points) > 100
    tile = 2 * math.pi * RADIUS
    np.testing.assert_allclose(corner_uv[:, 1] * tile, points[:, 0] + 60.0, atol=2e-4)
    assert circular_spread(corner_uv[:, 0] - angle_about(points, 0)) < 1e-6


def test_new_vertices_on_facets_interpolate_u_linearly() -> None:
    """Where the reducing tee's branch (radius 6, along +z) cuts the main tube's facets (radius
    10, along x), the union's new vertices lie inside facets: their u is the facet's corners'
    interpolated, which differs from the angle they lie at only as a chord from its arc (never
    by a seam's jump, at least 1/64 turn); their v is the arc length."""
    fitting = tubejoin.build(parse_spec(sample_data("reducing-tee")))
    assert fitting.report.passed
    positions, uv, faces = glb_texture(fitting.encode("glb", gltf_frame="raw"))
    corner_points = positions[faces]  # (m, 3, 3)
    radial = np.linalg.norm(corner_points[..., 1:], axis=2)
    on_main = np.all((radial > 10 * math.cos(math.pi / 64) - 1e-6) & (radial < 10 + 1e-6), axis=1)
    main_wall = on_main & (np.ptp(corner_points[..., 0], axis=1) > 1e-6)
    new = main_wall[:, None] & (radial < 10 - 1e-6)  # corners inside a facet of the main tube
    assert new.sum() > 20
    points, corner_uv = corner_points[new], uv[faces][new]
    deviation = corner_uv[:, 0] - angle_about(points, 0)
    assert circular_spread(deviation) < 2e-5  # a chord point against its angle: O(turn³)
    tile = 2 * math.pi * 10
    np.testing.assert_allclose(corner_uv[:, 1] * tile, points[:, 0] + 50.0, atol=2e-4)


def test_no_face_spans_a_seam_and_every_format_agrees(tmp_path: Path) -> None:
    fitting = tee()
    _positions, uv, faces = glb_texture(fitting.encode("glb"))
    face_uv = uv[faces]
    assert np.ptp(face_uv[..., 0], axis=1).max() < 0.25  # a face across a seam would span ~1
    assert np.isfinite(uv).all()
    _obj_positions, obj_uv, obj_corners = obj_texture(fitting.encode("obj"))
    assert len(obj_corners) == len(fitting.faces)
    # the OBJ's corners carry the same coordinates as the GLB's, face by face
    np.testing.assert_allclose(obj_uv[obj_corners[..., 1]], face_uv, atol=1e-6)
    if NODE is not None and VALIDATOR is not None:
        output = tmp_path / "tee.glb"
        fitting.export(output)
        assert_validator_clean(output)


def test_a_fitting_of_solid_parts_and_a_loop_has_texture_coordinates() -> None:
    cross = tubejoin.build(parse_spec(sample_data("cross")))
    assert cross.report.passed
    _positions, uv, faces = glb_texture(cross.encode("glb"))
    assert len(uv) >= len(cross.vertices)
    assert np.isfinite(uv).all()
    assert np.ptp(uv[faces][..., 0], axis=1).max() < 0.5
