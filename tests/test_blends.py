"""Blended fittings against an independent rolling-ball construction (tests/rolling_ball.py):
fillet vertices on the ball envelope, no crease left across the blend, the volume between the
sharp union's and the union plus the region the balls sweep; refusals name the largest radius."""

from __future__ import annotations

import math
from dataclasses import replace

import manifold3d
import numpy as np
import pytest
from reference import bend_between, cylinder_between
from rolling_ball import (
    arc_angles,
    ball_centres,
    cubic_arc_error,
    curve_length,
    cylinder_distance,
    envelope_distance,
)

import tubejoin
from tubejoin.errors import SpecError
from tubejoin.geometry.bias import arc_bias
from tubejoin.geometry.hermite import hermite_points
from tubejoin.spec import parse_spec

SEGMENTS = 64
BALL = 3.0
STEP = 360.0 / SEGMENTS


def _main(radius=10.0, length=50.0):
    return {
        "name": "main",
        "path": [
            {"center": [-length, 0, 0], "tangent": [1, 0, 0], "radius": radius},
            {"center": [length, 0, 0], "tangent": [1, 0, 0], "radius": radius},
        ],
    }


def _branch(direction, radius, length=40.0):
    return {
        "name": "branch",
        "start": {"center": [0, 0, 0], "direction": direction, "radius": radius},
        "steps": [{"straight": length}],
    }


# name: (parts, B's axis, B's radius, s range along B of the crease)
FITTINGS = {
    "equal tee": ([_main(), _branch([0, 0, 1], 10.0)], [0, 0, 1], 10.0, (0, 40)),
    "reducing tee": ([_main(), _branch([0, 0, 1], 6.0)], [0, 0, 1], 6.0, (0, 40)),
    "wye 45": ([_main(length=60), _branch([1, 1, 0], 8.0, 50)], [1, 1, 0], 8.0, (0, 50)),
    "cross": (
        [
            _main(),
            {
                "name": "cross-run",
                "path": [
                    {"center": [0, -50, 0], "tangent": [0, 1, 0], "radius": 8},
                    {"center": [0, 50, 0], "tangent": [0, 1, 0], "radius": 8},
                ],
            },
        ],
        [0, 1, 0],
        8.0,
        (-50, 50),
    ),
}


def fitting(parts, blend=None, **extra):
    data = {"name": "blended", "parts": parts, "segments": SEGMENTS, "samples": 8, **extra}
    if blend is not None:
        data["blend"] = blend
    return parse_spec(data)


WALL = 1.5
CASES = [(name, wall) for name in sorted(FITTINGS) for wall in (None, WALL)]


@pytest.fixture(
    scope="module", params=CASES, ids=[f"{n}, {'hollow' if w else 'solid'}" for n, w in CASES]
)
def built(request):
    name, wall = request.param
    parts, axis, radius, s_range = FITTINGS[name]
    extra = {"wall": wall} if wall else {}
    sharp = tubejoin.build(fitting(parts, **extra))
    blended = tubejoin.build(fitting(parts, BALL, **extra))
    origin = [0, 0, 0]
    centers = ball_centres(origin, [1, 0, 0], 10.0, origin, axis, radius, BALL, s_range=s_range)
    return sharp, blended, centers, axis, radius, wall or 0.0


def _fillet_vertices(blended, centers, axis, radius, wall):
    """Vertices near the balls (not a port cap's centre) on none of the tubes' surfaces (outer
    and bore cylinders), nor on their facets (more than twice the chordal error
    r (1 - cos(pi/64)) = 0.012 off each)."""
    v = blended.vertices.astype(np.float64)
    keep = envelope_distance(v, centers, BALL + wall) < BALL
    for less in {0.0, wall}:
        for axis_, r in (([1, 0, 0], 10.0), (axis, radius)):
            keep &= np.abs(cylinder_distance(v, [0, 0, 0], axis_, r - less)) > 0.025
    return v[keep]


def test_blended_fitting_passes_its_check(built):
    sharp, blended, *_ = built
    assert blended.report.passed, blended.report.failures
    assert blended.report.genus == sharp.report.genus
    assert blended.report.bodies == 1


def test_fillet_vertices_lie_on_the_ball_envelope(built):
    """Bound: the standard cubic arc's radial error at the crease's largest arc angle (computed
    here: 2.7e-4 R at the tees' 90°, 3.1e-3 R at the wye's 135°), plus float32 storage; with
    R = 3 that is below the thinner tube's chordal error r (1 - cos(pi/64)) (0.0096 at r = 8).
    A bore's fillet is the envelope of balls of radius R + w about the same centres, so the
    wall is w thick through the junction."""
    _, blended, centers, axis, radius, wall = built
    error = cubic_arc_error(arc_angles(centers, [1, 0, 0], [0, 0, 0], axis).max())
    assert error * BALL < radius * (1 - math.cos(math.pi / SEGMENTS))
    fillet = _fillet_vertices(blended, centers, axis, radius, wall)
    outer = envelope_distance(fillet, centers, BALL)
    on_outer = np.abs(outer) <= error * BALL + 1e-5
    assert on_outer.sum() > 4 * SEGMENTS
    if wall:
        bore = envelope_distance(fillet[~on_outer], centers, BALL + wall)
        assert np.abs(bore).max() <= error * (BALL + wall) + 1e-5
        assert len(bore) > 4 * SEGMENTS
    else:
        assert on_outer.all()


def test_no_crease_left_across_the_blend(built):
    _, blended, centers, *_, wall = built
    v, f = blended.vertices.astype(np.float64), blended.faces
    corners = v[f]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    area = np.linalg.norm(normals, axis=1)
    near = envelope_distance(corners.mean(axis=1), centers, BALL) < 0.5 * BALL + wall
    normals = normals / np.maximum(area, 1e-300)[:, None]
    edges = np.sort(np.stack([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]], 1).reshape(-1, 2), axis=1)
    face = np.repeat(np.arange(len(f)), 3)
    order = np.lexsort(edges.T[::-1])
    first, second = face[order[0::2]], face[order[1::2]]
    assert (edges[order[0::2]] == edges[order[1::2]]).all()
    keep = near[first] & near[second]
    cosine = np.clip(np.einsum("kc,kc->k", normals[first[keep]], normals[second[keep]]), -1, 1)
    assert keep.sum() > 1000
    assert np.degrees(np.arccos(cosine)).max() <= 2 * STEP


def test_volume_lies_between_the_sharp_union_and_the_swept_balls(built):
    """Solid: above the sharp union, below it plus the tube of radius R about the ball-centre
    curve. Hollow: the bore's balls (R + w) take away at most their own tube's volume."""
    sharp, blended, centers, *_, wall = built
    length = curve_length(centers)
    low = sharp.report.volume - (math.pi * (BALL + wall) ** 2 * length if wall else 0.0)
    assert low < blended.report.volume < sharp.report.volume + math.pi * BALL**2 * length


def _ports(parts):
    """``(centre, unit normal)`` of every open end of the test fittings' parts."""
    for part in parts:
        if "path" in part:
            ends = [part["path"][0], part["path"][-1]]
            for end in ends:
                yield np.array(end["center"], float), np.array(end["tangent"], float)
        else:
            normal = np.array(part["start"]["direction"], float)
            normal /= np.linalg.norm(normal)
            yield np.array(part["start"]["center"]) + part["steps"][0]["straight"] * normal, normal


def test_ports_keep_their_rings(built, request):
    """Every vertex of the sharp union on a port's face (its rings, and its cap's centre where
    it has one) is in the blended one, and no other, to 1e-12 (a zero coordinate comes out of
    the boolean as up to 1e-17)."""
    sharp, blended = (mesh.vertices.astype(np.float64) for mesh in built[:2])
    for center, normal in _ports(FITTINGS[request.node.callspec.params["built"][0]][0]):
        on = [v[np.abs((v - center) @ normal) < 1e-4] for v in (sharp, blended)]
        assert len(on[0]) >= SEGMENTS
        first, second = (p[np.lexsort(p.round(9).T)] for p in on)
        assert np.allclose(first, second, rtol=0, atol=1e-12)


def test_blend_zero_is_the_sharp_union_byte_for_byte():
    parts = FITTINGS["reducing tee"][0]
    sharp = tubejoin.build(fitting(parts)).encode("stl")
    assert tubejoin.build(fitting(parts, 0)).encode("stl") == sharp


def test_a_part_blend_overrides_the_fittings():
    parts = FITTINGS["reducing tee"][0]
    own = [parts[0], {**parts[1], "blend": BALL}]
    assert tubejoin.build(fitting(own, 1.0)).encode("stl") == tubejoin.build(
        fitting(parts, BALL)
    ).encode("stl")


def test_an_equal_tees_fillet_ends_where_the_tubes_touch():
    """Round an equal tee's branch the crease angle falls to 0 at the two points where the
    tubes touch (beside the main tube, where the branch's first ring meets it, here
    (0, ±10, 0)): the fillet is two pieces, one each side of the branch, ending close to them
    where the angle falls below a quarter of the ring's angular step; their end sections lie
    under the facets of one tube or the other (deeper than its chordal error), so no end face
    shows."""
    from tubejoin.mesh.blend import fitting_collars
    from tubejoin.mesh.collar import FLAT

    parts = [_main(), _branch([0, 0, 1], 10.0)]
    outside, inside = fitting_collars(fitting(parts, BALL), tubejoin.build(fitting(parts)).parts)
    assert not inside and len(outside) == 2
    step = 2 * math.pi / SEGMENTS
    touching = np.array([[0.0, 10.0, 0.0], [0.0, -10.0, 0.0]])
    chordal = 10.0 * (1 - math.cos(math.pi / SEGMENTS))
    sides = []
    for collar in outside:
        assert not collar.closed
        angle = collar.crease.angle
        assert angle.min() >= FLAT * step
        assert angle[[0, -1]].max() < 2 * FLAT * step
        assert math.degrees(angle.max()) == pytest.approx(90.0, abs=0.5)  # x = ±z, the front
        ends = collar.crease.contact_a[[0, -1]]
        gap = np.linalg.norm(ends[:, None] - touching[None], axis=2)
        assert gap.min(axis=1).max() < 0.5 and set(gap.argmin(axis=1)) == {0, 1}
        sides.append(np.sign(collar.crease.contact_a[:, 0].mean()))
        sunk = collar.polygons[[0, -1]].reshape(-1, 3)
        inside_main = 10.0 - np.hypot(sunk[:, 1], sunk[:, 2])
        inside_branch = np.where(sunk[:, 2] > 0, 10.0 - np.hypot(sunk[:, 0], sunk[:, 1]), -1)
        assert np.maximum(inside_main, inside_branch).min() > chordal
    assert sorted(sides) == [-1, 1]


def test_a_hollow_tees_branch_bore_stays_inside_the_main_bore_below_the_branch():
    """A bore is lengthened past its part's ports only: an equal tee's branch bore, starting on
    the main tube's axis, used to reach half a wall past it and cut a notch 0.062 deep into the
    main bore's wall beside the two points where the bores touch."""
    wall = 2.0
    built = tubejoin.build(fitting([_main(), _branch([0, 0, 1], 10.0)], wall=wall))
    assert built.report.passed
    v = built.vertices.astype(np.float64)
    below = v[v[:, 2] < -1e-9]  # under the branch's start plane: the main tube alone
    radial = np.hypot(below[:, 1], below[:, 2])
    bore = radial[radial < 10.0 - wall / 2]
    assert len(bore) >= SEGMENTS // 2
    assert bore.max() <= 10.0 - wall + 1e-5


def test_a_short_branch_is_refused_with_the_largest_radius_that_fits():
    parts = [_main(), _branch([0, 0, 1], 6.0, length=14.0)]
    with pytest.raises(SpecError, match="reach the end of a part") as raised:
        tubejoin.build(fitting(parts, 6.0))
    best = float(str(raised.value).rsplit(" ", 1)[1])
    assert 0 < best < 6.0
    assert tubejoin.build(fitting(parts, 0.98 * best)).report.passed
    with pytest.raises(SpecError):
        tubejoin.build(fitting(parts, 1.02 * best))


def test_blended_samples_lie_between_the_manifold3d_union_and_the_swept_balls():
    """The samples' volumes: above manifold3d's union of the (64-sided) cylinders and torus
    section, below it plus the tube of radius R about the ball-centre curve; genus 0."""
    n, s = SEGMENTS, math.sqrt(0.5)
    bend_start = np.array([40 * s, 40 * s, 0])
    bend_end = bend_start + 40 * np.array([s, -s, 0]) * (1 - s) + 40 * np.array([s, s, 0]) * s
    samples = {
        "tee-blended": (
            [
                cylinder_between([-60, 0, 0], [60, 0, 0], 10, n),
                cylinder_between([0] * 3, [0, 50, 0], 8, n),
            ],
            [0, 1, 0],
            8.0,
        ),
        "wye-blended": (
            [
                cylinder_between([-60, 0, 0], [100, 0, 0], 10, n),
                cylinder_between([0] * 3, bend_start, 8, n),
                bend_between(bend_start, [s, s, 0], [s, -s, 0], 40, 45, 8),
                cylinder_between(bend_end, bend_end + np.array([30.0, 0, 0]), 8, n),
            ],
            [1, 1, 0],
            8.0,
        ),
    }
    for name, (solids, axis, radius) in samples.items():
        built = tubejoin.build(tubejoin.load_spec(f"samples/{name}.yaml"))
        assert built.report.passed, (name, built.report.failures)
        assert built.report.genus == 0
        sharp = manifold3d.Manifold.batch_boolean(solids, manifold3d.OpType.Add).volume()
        centers = ball_centres(
            [0] * 3, [1, 0, 0], 10.0, [0] * 3, axis, radius, BALL, s_range=(0, 40)
        )
        swept = math.pi * BALL**2 * curve_length(centers)
        assert sharp < built.report.volume < sharp + swept, name


def test_a_square_part_is_refused():
    square = {"shape": "rectangle", "width": 8, "height": 8}
    parts = [
        _main(),
        {**_branch([0, 0, 1], 6.0), "steps": [{"reduce": {"length": 30, "profile": square}}]},
    ]
    with pytest.raises(SpecError, match="can only blend round tubes: part 'branch'"):
        tubejoin.build(fitting(parts, BALL))


def test_a_part_blend_that_cannot_roll_is_named_by_its_field():
    parts = [_main(), {**_branch([0, 0, 1], 6.0, length=14.0), "blend": 6.0}]
    with pytest.raises(SpecError, match=r"^parts\[1\]\.blend: parts 'main' and 'branch'"):
        tubejoin.build(fitting(parts))


def test_handrail_post_sample_adds_at_most_the_swept_balls_to_its_sharp_union():
    """A closed loop blended to a post: genus 1; the sharp union's volume is manifold3d's union
    of the loop's cylinders and half tori with the post (to 2e-3, their 256-sided bends), and
    blending adds between 0 and the tube of radius R about the ball-centre curve."""
    spec = tubejoin.load_spec("samples/handrail-post.yaml")
    built, sharp = tubejoin.build(spec), tubejoin.build(replace(spec, blend=0.0))
    assert built.report.passed, built.report.failures
    assert built.report.genus == sharp.report.genus == 1
    n = SEGMENTS
    solids = [
        cylinder_between([0, 0, 0], [300, 0, 0], 15, n),
        cylinder_between([300, 120, 0], [0, 120, 0], 15, n),
        bend_between([300, 0, 0], [1, 0, 0], [0, 1, 0], 60, 180, 15),
        bend_between([0, 120, 0], [-1, 0, 0], [0, -1, 0], 60, 180, 15),
        cylinder_between([150, 0, -200], [150, 0, 0], 12, n),
    ]
    union = manifold3d.Manifold.batch_boolean(solids, manifold3d.OpType.Add).volume()
    assert sharp.report.volume == pytest.approx(union, rel=2e-3)
    ball = spec.blend
    centers = ball_centres(
        [0, 0, 0], [1, 0, 0], 15.0, [150, 0, -200], [0, 0, 1], 12.0, ball, s_range=(0, 200)
    )
    added = built.report.volume - sharp.report.volume
    assert 0 < added < math.pi * ball**2 * curve_length(centers)


def _thin_branch_tee(ball: float, branch: float, **extra):
    return parse_spec(
        {
            "name": "thin-branch",
            "parts": [_main(), _branch([0, 1, 0], branch, 50.0)],
            "blend": ball,
            **extra,
        }
    )


def _fillet_probes(joint, centers, ball: float, branch: float) -> np.ndarray:
    """Centroids and edge midpoints of the faces whose vertices are all near the ball envelope
    and off both tubes' cylinders (the fillet's own faces)."""
    v = joint.vertices.astype(np.float64)
    keep = np.abs(envelope_distance(v, centers, ball)) < 1.0
    for axis, radius in (([1, 0, 0], 10.0), ([0, 1, 0], branch)):
        keep &= np.abs(cylinder_distance(v, [0, 0, 0], axis, radius)) > 0.05
    faces = joint.faces[keep[joint.faces].all(axis=1)]
    corners = v[faces]
    edges = [corners[:, [k, (k + 1) % 3]].mean(axis=1) for k in range(3)]
    return np.concatenate([corners.mean(axis=1), *edges])


@pytest.mark.parametrize("tolerance", [0.05, 0.01])
def test_a_tolerance_sets_the_fillets_resolution(tolerance: float) -> None:
    """A ball of radius 6 on a branch of radius 2: following the tubes' rings alone, the
    fillet's faces were 0.071 and 0.012 from the envelope at these tolerances; with the
    fillet's rows and columns chosen for the tolerance every centroid and edge midpoint is
    within it (less the cubic's own arc error, 2.7e-4 R = 0.0016 at this 90° crease)."""
    ball, branch = 6.0, 2.0
    joint = tubejoin.build(_thin_branch_tee(ball, branch, tolerance=tolerance))
    assert joint.report.passed, joint.report.failures
    centers = ball_centres(
        [0, 0, 0], [1, 0, 0], 10.0, [0, 0, 0], [0, 1, 0], branch, ball, s_range=(0, 50)
    )
    probes = _fillet_probes(joint, centers, ball, branch)
    assert len(probes) > 1000
    distance = np.abs(envelope_distance(probes, centers, ball))
    assert distance.max() <= tolerance
    assert distance.max() > 0.2 * tolerance  # not wildly finer than asked


def test_a_ball_larger_than_the_branch_passes_the_volume_check() -> None:
    """The union's volume is at most the parts' and the collars' together: a ball of radius
    12 on a branch of radius 3 adds more than the parts overlap (the band without the collars
    refused this valid fitting)."""
    sharp = tubejoin.build(_thin_branch_tee(0.0, 3.0, segments=64, samples=8))
    joint = tubejoin.build(_thin_branch_tee(12.0, 3.0, segments=64, samples=8))
    assert joint.report.passed, joint.report.failures
    parts = [part.report.volume for part in joint.parts]
    assert joint.report.volume > sum(parts) > sharp.report.volume


def arc_error(angle: float, bias: str = "arc", samples: int = 2001) -> float:
    """Largest radial error, over R, of one hermite slice for an arc of ``angle`` (radians)
    under ``bias`` (``"arc"`` or ``"linear"``), made as the fillet makes its slices."""
    p0, p1 = np.array([[1.0, 0, 0]]), np.array([[np.cos(angle), np.sin(angle), 0]])
    chord = float(np.linalg.norm(p1 - p0))
    beta = arc_bias(chord, angle) if bias == "arc" else chord
    m0, m1 = np.array([[0, beta, 0]]), beta * np.array([[-np.sin(angle), np.cos(angle), 0]])
    points = hermite_points(p0, m0, p1, m1, np.linspace(0, 1, samples))
    return float(np.abs(np.linalg.norm(points.reshape(-1, 3), axis=1) - 1).max())


def test_the_arc_bias_errors_the_fillet_docstring_cites() -> None:
    """:mod:`tubejoin.geometry.fillet`: ``arc`` is off by 2.7e-4 R at 90° and 3.1e-3 R at 135°,
    ``linear`` by 4.3e-2 R and 0.19 R; the ``arc`` error is the standard cubic arc's."""
    for degrees, arc, linear in [(90, 2.7e-4, 4.3e-2), (135, 3.1e-3, 0.19)]:
        angle = math.radians(degrees)
        assert arc_error(angle) == pytest.approx(arc, rel=0.02)
        assert arc_error(angle, "linear") == pytest.approx(linear, rel=0.02)
        assert arc_error(angle) == pytest.approx(cubic_arc_error(angle), rel=1e-3)
