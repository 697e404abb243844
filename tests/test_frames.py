"""Ring layout and frame transport: seam, counter-clockwise order, RMF for U-turns and skew."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import build_data, sample_data, with_changes
from reference import transported_seam

from tubejoin.geometry.frames import (
    default_seam,
    minimal_rotation,
    ring_points,
    rotate_about,
    rotation_minimizing_frames,
)
from tubejoin.mesh.rings import joint_frame
from tubejoin.spec import parse_spec


def frame_of(data: dict) -> object:
    return joint_frame(parse_spec(data, default_name="t"))


def test_default_seam_is_x_for_a_z_tube_and_perpendicular_always() -> None:
    np.testing.assert_allclose(default_seam([0, 0, 1]), [1, 0, 0])
    np.testing.assert_allclose(default_seam([1, 0, 0]), [0, 1, 0])
    rng = np.random.default_rng(3)
    for direction in rng.normal(size=(20, 3)):
        seam = default_seam(direction)
        assert abs(seam @ direction) < 1e-12
        assert np.linalg.norm(seam) == pytest.approx(1.0)


def test_ring_vertices_run_counter_clockwise_about_the_tangent_from_the_seam() -> None:
    ring = ring_points([0, 0, 5], [0, 0, 1], [1, 0, 0], 2.0, 8)
    np.testing.assert_allclose(ring[0], [2, 0, 5])
    np.testing.assert_allclose(ring[2], [0, 2, 5], atol=1e-12)  # +90° about +z is +y
    # the same ring about -z runs the other way
    flipped = ring_points([0, 0, 5], [0, 0, -1], [1, 0, 0], 2.0, 8)
    np.testing.assert_allclose(flipped[2], [0, -2, 5], atol=1e-12)


def test_rotate_about_is_counter_clockwise() -> None:
    np.testing.assert_allclose(
        rotate_about([1.0, 0, 0], [0, 0, 1.0], math.pi / 2), [0, 1, 0], atol=1e-15
    )


def test_minimal_rotation_maps_source_to_target() -> None:
    rng = np.random.default_rng(5)
    for a, b in rng.normal(size=(10, 2, 3)):
        a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
        np.testing.assert_allclose(minimal_rotation(a, b) @ a, b, atol=1e-12)
    np.testing.assert_allclose(
        minimal_rotation([0, 0, 1.0], [0, 0, -1.0]) @ [0, 0, 1], [0, 0, -1], atol=1e-12
    )


def test_rmf_on_a_circle_keeps_the_in_plane_normal() -> None:
    # planar circle: the RMF of a planar curve is its in-plane normal (up to sign)
    s = np.linspace(0, 1.5 * np.pi, 400)
    points = np.stack([np.cos(s), np.sin(s), np.zeros_like(s)], axis=1)
    tangents = np.stack([-np.sin(s), np.cos(s), np.zeros_like(s)], axis=1)
    frames = rotation_minimizing_frames(points, tangents, np.array([0.0, 0.0, 1.0]))
    np.testing.assert_allclose(frames, np.tile([0, 0, 1.0], (400, 1)), atol=1e-9)
    radial = rotation_minimizing_frames(points, tangents, points[0])
    np.testing.assert_allclose(radial, points, atol=1e-5)


def test_rmf_on_a_helix_matches_the_analytic_frame() -> None:
    # helix (cos s, sin s, c s): the RMF rotates against the Frenet frame at rate torsion·|r'|
    c, n = 0.5, 4000
    s = np.linspace(0, 4 * np.pi, n)
    points = np.stack([np.cos(s), np.sin(s), c * s], axis=1)
    speed = math.sqrt(1 + c * c)
    tangents = np.stack([-np.sin(s), np.cos(s), np.full_like(s, c)], axis=1) / speed
    normal = np.stack([-np.cos(s), -np.sin(s), np.zeros_like(s)], axis=1)
    binormal = np.cross(tangents, normal)
    torsion_rate = c / (1 + c * c) * speed  # torsion times ds/dparameter
    angle = -torsion_rate * s
    expected = np.cos(angle)[:, None] * normal + np.sin(angle)[:, None] * binormal
    frames = rotation_minimizing_frames(points, tangents, normal[0])
    np.testing.assert_allclose(frames, expected, atol=2e-5)


def test_elbow_end_seam_and_vertex_correspondence() -> None:
    frame = frame_of(sample_data("elbow"))
    np.testing.assert_allclose(frame.end_seam, [0, 0, -1], atol=1e-9)
    joint = build_data(sample_data("elbow"))
    grid = joint.vertices[: 64 * 32].reshape(32, 64, 3)
    np.testing.assert_allclose(grid[-1, 0], [40, 0, 30], atol=1e-9)  # inner side meets inner side
    np.testing.assert_allclose(grid[-1, 16], [40, 10, 40], atol=1e-9)  # +y meets +y
    # planar bend: slice k stays in its plane y = A_k.y (a twisted correspondence would not)
    np.testing.assert_allclose(grid[:, :, 1], np.broadcast_to(grid[0, :, 1], (32, 64)), atol=1e-9)


def test_u_turn_carries_the_frame_without_a_flip() -> None:
    data = sample_data("u-turn")
    frame = frame_of(data)
    np.testing.assert_allclose(frame.end_tangent, [0, 0, -1])
    np.testing.assert_allclose(frame.end_seam, [-1, 0, 0], atol=1e-9)
    np.testing.assert_allclose(frame.end_seam, transported_seam(data), atol=1e-3)
    joint = build_data(data)
    grid = joint.vertices[: 64 * 48].reshape(48, 64, 3)
    lengths = np.linalg.norm(grid[-1] - grid[0], axis=1)
    assert lengths[0] == pytest.approx(40 - 2 * 8)  # inner slice joins the two inner sides
    assert lengths[32] == pytest.approx(40 + 2 * 8)  # outer slice joins the outer sides


def test_skewed_joint_follows_the_rmf_not_the_single_rotation() -> None:
    data = sample_data("skew")
    frame = frame_of(data)
    expected = transported_seam(data)
    np.testing.assert_allclose(frame.end_seam, expected, atol=1e-3)
    single = minimal_rotation(frame.start_tangent, frame.end_tangent) @ frame.start_seam
    difference = math.degrees(math.acos(np.clip(single @ frame.end_seam, -1, 1)))
    assert difference > 10  # the single rotation would visibly twist this joint
    assert abs(frame.end_seam @ frame.end_tangent) < 1e-12


def test_twist_turns_the_end_ring_counter_clockwise_about_t_e() -> None:
    data = sample_data("skew")
    plain = frame_of(data)
    twisted = frame_of(with_changes(data, twist=90))
    np.testing.assert_allclose(
        twisted.end_seam, np.cross(plain.end_tangent, plain.end_seam), atol=1e-12
    )
    np.testing.assert_allclose(
        twisted.end_seam, transported_seam(with_changes(data, twist=90)), atol=1e-3
    )


def test_end_frame_does_not_depend_on_mesh_resolution() -> None:
    coarse = frame_of(with_changes(sample_data("skew"), samples=4))
    fine = frame_of(with_changes(sample_data("skew"), samples=200))
    np.testing.assert_array_equal(coarse.end_seam, fine.end_seam)


def test_catmull_rom_center_curve_still_ends_in_the_end_plane() -> None:
    data = with_changes(sample_data("skew"), bias={"kind": "catmull-rom"})
    frame = frame_of(data)
    assert abs(frame.end_seam @ frame.end_tangent) < 1e-12
    np.testing.assert_allclose(frame.end_seam, transported_seam(data), atol=2e-3)


def test_explicit_seam_is_projected_into_the_start_plane() -> None:
    data = with_changes(sample_data("elbow"), seam=[0, 1, 5])
    frame = frame_of(data)
    np.testing.assert_allclose(frame.start_seam, [0, 1, 0], atol=1e-12)
