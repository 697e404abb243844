"""Closed loops spread their seam mismatch by arc length and, for a profile without rotational
symmetry, in full; a fitting's expected genus counts its closed loops and its volume lies between
its largest part's and the sum of its parts'."""

from __future__ import annotations

import math

import numpy as np
import pytest
from reference import hermite, hermite_dt, tangents, unit

import tubejoin
from tubejoin.spec import parse_spec

ANGLES = np.radians([0.0, 35.0, 150.0, 200.0, 290.0])  # uneven: segments of very unequal length


def loop_ports(section: dict) -> list[dict]:
    return [
        {"center": [60 * math.cos(a), 45 * math.sin(a), 25 * math.sin(2 * a)], **section}
        for a in ANGLES
    ]


def loop(section: dict, segments: int = 32) -> tubejoin.Run:
    data = {"path": loop_ports(section), "closed": True, "bias": "linear"}
    run = tubejoin.build(parse_spec({**data, "segments": segments, "samples": 12}))
    assert run.report.passed, run.report.failures
    return run


def carry(run: tubejoin.Run, index: int, seam: np.ndarray, steps: int = 4000):
    """Independently, along segment ``index``'s centre curve: its arc length, and ``seam``
    carried by projection transport to the segment's end."""
    chain = run.chain
    first, last = chain.ends(index)
    c0, c1 = chain.centers[first], chain.centers[last]
    m0, m1 = tangents("linear", {}, c0, c1, chain.tangents[first], chain.tangents[last], 10.0)
    ts = np.linspace(0.0, 1.0, steps + 1)
    points = hermite(c0, m0, c1, m1, ts)
    for tangent in unit(hermite_dt(c0, m0, c1, m1, ts))[1:]:
        seam = unit(seam - np.dot(seam, tangent) * tangent)
    return float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum()), seam


def angle_about(axis: np.ndarray, source: np.ndarray, target: np.ndarray) -> float:
    return math.atan2(np.dot(axis, np.cross(source, target)), np.dot(source, target))


def transported(run: tubejoin.Run) -> tuple[np.ndarray, np.ndarray]:
    """Per segment: the centre curve's arc length, and the angle (about the end tangent) from
    the built start seam carried by projection transport to the built end seam."""
    chain, seams = run.chain, run.frames.seams
    lengths, turns = [], []
    for index in range(chain.segment_count):
        length, seam = carry(run, index, seams[index])
        lengths.append(length)
        turns.append(angle_about(chain.tangents[chain.ends(index)[1]], seam, seams[index + 1]))
    return np.array(lengths), np.array(turns)


def test_a_closed_loop_spreads_its_mismatch_by_arc_length() -> None:
    run = loop({"radius": 10})
    lengths, turns = transported(run)
    assert lengths.max() > 2.5 * lengths.min()  # the spread by length differs from per segment
    mismatch = run.frames.mismatch
    assert abs(mismatch) > 0.02
    # each segment turns its seam beyond the transported frame by its share of the length
    np.testing.assert_allclose(turns, mismatch * lengths / lengths.sum(), atol=2e-4)


def test_a_closed_loop_of_an_ellipse_takes_its_whole_mismatch() -> None:
    ellipse = {"profile": {"shape": "ellipse", "width": 24, "height": 12}}
    run = loop(ellipse)
    # the start seam carried once round the loop comes back turned by the holonomy; an
    # ellipse ring turned by 2π/32 is not the same ring, so all of it is taken off
    seam = run.frames.seams[0]
    for index in range(run.chain.segment_count):
        seam = carry(run, index, seam)[1]
    holonomy = angle_about(run.chain.tangents[0], seam, run.frames.seams[0])
    assert abs(holonomy) > math.pi / 32  # more than a 32-gon's symmetry would leave
    assert run.frames.shift == 0
    assert run.frames.mismatch == pytest.approx(holonomy, abs=1e-3)
    np.testing.assert_allclose(run.frames.seams[-1], run.frames.seams[0], atol=1e-9)
    # the last ring closes onto the first: the mesh's first ring is the ellipse itself
    from tubejoin.mesh.chain_layout import chain_sections

    sections = chain_sections(run.chain, run.frames, 32)
    np.testing.assert_allclose(sections[-1].vertices, sections[0].vertices, atol=1e-9)
    np.testing.assert_array_equal(run.vertices[:32], sections[0].vertices)


# --- fittings ------------------------------------------------------------------------------------

RING = {  # a closed ring of radius 40 (tube radius 10) with a straight stub out of its side
    "parts": [
        {
            "name": "ring",
            "path": [
                {"center": [40 * math.cos(a), 40 * math.sin(a), 0], "radius": 10}
                for a in np.arange(4) * math.pi / 2
            ],
            "closed": True,
            "bias": "arc",
        },
        {
            "name": "stub",
            "path": [
                {"center": [40, 0, 0], "tangent": [1, 0, 0], "radius": 6},
                {"center": [90, 0, 0], "tangent": [1, 0, 0], "radius": 6},
            ],
        },
    ],
    "segments": 48,
    "samples": 16,
}


def euler_genus(faces: np.ndarray) -> int:
    """Genus of a closed connected triangle mesh from V − E + F = 2 − 2g, counted here."""
    edges = np.sort(faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    vertices, edge_count = len(np.unique(faces)), len(np.unique(edges, axis=0))
    chi = vertices - edge_count + len(faces)
    assert chi % 2 == 0
    return (2 - chi) // 2


def test_a_solid_fitting_with_a_closed_loop_has_the_loops_genus() -> None:
    fitting = tubejoin.build(parse_spec(RING))
    assert fitting.report.passed, fitting.report.failures
    assert fitting.report.bodies == 1
    assert fitting.report.genus == 1 == euler_genus(np.asarray(fitting.faces))


def test_a_fittings_union_lies_between_its_largest_part_and_the_sum() -> None:
    from tubejoin.mesh.parts import _volume_failures

    fitting = tubejoin.build(parse_spec(RING))
    ring, stub = (part.report.volume for part in fitting.parts)
    # independently: the ring is nearly the torus 2π² R r², the stub the 6-radius cylinder
    assert ring == pytest.approx(2 * math.pi**2 * 40 * 10**2, rel=0.02)
    assert stub == pytest.approx(math.pi * 6**2 * 50, rel=0.01)
    union = fitting.report.volume
    assert ring < union < ring + stub  # the stub's first 10 or so lie inside the ring
    assert _volume_failures(union, [ring, stub], hollow=False) == []
    # a union smaller than its largest part lost something: refused even if above the smallest
    between = (ring + stub) / 2
    assert stub < between < ring
    (failure,) = _volume_failures(between, [ring, stub], hollow=False)
    assert f"outside {ring:.6g}–{ring + stub:.6g}" in failure
    assert _volume_failures(ring + stub * 1.01, [ring, stub], hollow=False)
