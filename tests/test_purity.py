"""Public geometry functions leave their inputs untouched (inputs are made read-only)."""

from __future__ import annotations

import numpy as np

from tubejoin.exchange.texture import split_for_shading
from tubejoin.geometry import bias, frames, hermite
from tubejoin.mesh import loft, sections, segment, slices, tube


def frozen(array) -> np.ndarray:
    array = np.array(array, dtype=np.float64)
    array.flags.writeable = False
    return array


def test_geometry_functions_do_not_mutate_their_inputs() -> None:
    rng = np.random.default_rng(0)
    a, b = frozen(rng.normal(size=(6, 3))), frozen(rng.normal(size=(6, 3)) + np.array([0.0, 0, 9]))
    t_s, t_e = frozen([0, 0, 1.0]), frozen([1.0, 0, 0])
    seam = frozen([1.0, 0, 0])
    t = frozen(np.linspace(0, 1, 5))
    hermite.hermite_basis(t)
    hermite.hermite_points(a, a, b, b, t)
    hermite.hermite_derivatives(a, a, b, b, t)
    hermite.biased_tangent(a, frozen(np.ones(6)))
    hermite.normalize(a)
    for kind in bias.RULES:
        params = bias.resolve_bias(kind, {"length": 3.0}, mean_radius=1.0).params
        bias.slice_tangents(kind, a, b, t_s, t_e, params)
    frames.default_seam(t_s)
    frames.project_to_plane(a, t_s)
    frames.rotate_about(a, t_s, 0.3)
    frames.minimal_rotation(t_s, t_e)
    points = frozen(np.stack([np.cos(t), np.sin(t), t], axis=1))
    frames.rotation_minimizing_frames(points, frozen(hermite.normalize(points)), seam)
    frames.ring_points(frozen([0, 0, 0.0]), t_s, seam, 2.0, 8)
    grid = frozen(slices.slice_grid(a, b, t_s, t_e, bias.LINEAR, 4))
    shape = loft.TubeShape.of([6] * 4, [None] * 3)
    vertices, faces, groups = loft.loft_solid(list(grid), shape)
    loft.loft_hollow(list(grid), shape, [frozen(row * 0.5) for row in grid], shape)
    square = frozen(np.array([[1.0, 0], [1, 1], [0, 1], [0, 0]])[::-1].copy())
    loft.polygon_cap_faces(square, 0, facing_travel=True)
    pairs = frozen(np.array([[0, 0], [0, 1], [1, 2], [2, 2]]))
    ends = sections.given_section(a[:3], t_s), sections.given_section(b[:3], t_e)
    steps = pairs.astype(np.int64)
    steps.flags.writeable = False
    tube.TubeLayout((segment.Segment(*ends, steps, bias.LINEAR, 3),), open_ends=True).mesh()
    split_for_shading(frozen(vertices), faces, groups)


def test_cached_face_grids_are_read_only() -> None:
    shape = loft.TubeShape.of([8] * 4, [None] * 3)
    faces, groups = loft.solid_faces(shape, loft.FAN, loft.FAN)
    assert not faces.flags.writeable and not groups.flags.writeable
    again = loft.TubeShape.of([8] * 4, [None] * 3)
    assert loft.solid_faces(again, loft.FAN, loft.FAN)[0] is faces  # built once per shape
