"""A closed loop's texture coordinates: read back from its GLB and OBJ files, u runs round every
ring and v along the loop by arc length to a whole number of tiles, with both seams (round the
ring, and the closing ring) duplicated so no face stretches across one, and u continuous across
the closing ring whatever the loop's frame shift."""

from __future__ import annotations

import json
import math
import struct
from pathlib import Path

import numpy as np
import pytest
from conftest import sample_data
from test_export import NODE, VALIDATOR, assert_validator_clean
from test_loops_and_parts import carry, loop

import tubejoin
from tubejoin.spec import parse_spec

HANDRAIL_LENGTH = 2 * 300 + 2 * math.pi * 60  # two straights and two half turns of radius 60


def handrail() -> tubejoin.Run:
    return tubejoin.build(parse_spec(sample_data("handrail")))


def glb_texture(data: bytes) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positions ``(n, 3)``, texture coordinates ``(n, 2)`` (OpenGL's v, up) and faces ``(m, 3)``
    of a GLB's one primitive, read from its bytes."""
    (json_length,) = struct.unpack("<I", data[12:16])
    tree = json.loads(data[20 : 20 + json_length])
    binary = data[20 + json_length + 8 :]
    primitive = tree["meshes"][0]["primitives"][0]

    def accessor(index: int, dtype: str, width: int) -> np.ndarray:
        info = tree["accessors"][index]
        view = tree["bufferViews"][info["bufferView"]]
        start = view.get("byteOffset", 0) + info.get("byteOffset", 0)
        size = info["count"] * {"SCALAR": 1, "VEC2": 2, "VEC3": 3}[info["type"]]
        return np.frombuffer(binary, dtype=dtype, count=size, offset=start).reshape(-1, width)

    attributes = primitive["attributes"]
    assert "TEXCOORD_0" in attributes
    index_kind = tree["accessors"][primitive["indices"]]["componentType"]
    index_type = {5123: "<u2", 5125: "<u4"}[index_kind]
    uv = accessor(attributes["TEXCOORD_0"], "<f4", 2).astype(np.float64)
    uv[:, 1] = 1.0 - uv[:, 1]  # glTF stores 1 - v
    positions = accessor(attributes["POSITION"], "<f4", 3).astype(np.float64)
    return positions, uv, accessor(primitive["indices"], index_type, 3).astype(np.int64)


def obj_texture(data: bytes) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positions ``(n, 3)``, texture coordinates ``(k, 2)`` and each face's corners ``(m, 3, 2)``
    (position, texture coordinate; from 0) of an OBJ file."""
    lines = data.decode().splitlines()
    positions = np.array([line.split()[1:] for line in lines if line.startswith("v ")], float)
    uv = np.array([line.split()[1:] for line in lines if line.startswith("vt ")], float)
    corners = np.array(
        [[c.split("/")[:2] for c in line.split()[1:]] for line in lines if line.startswith("f ")],
        dtype=np.int64,
    )
    return positions, uv, corners - 1


def face_spans(face_uv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The u and v span of every face, from its corners' ``(m, 3, 2)`` texture coordinates."""
    return np.ptp(face_uv[..., 0], axis=1), np.ptp(face_uv[..., 1], axis=1)


def row_step(run: tubejoin.Run, tiles: float) -> float:
    """The largest v step between consecutive rings: the distance between their centroids (the
    closing ring back to the first included) over the loop's length per tile."""
    count = run.spec.segments
    centroids = run.vertices.reshape(-1, count, 3).mean(axis=1)
    steps = np.linalg.norm(np.roll(centroids, -1, axis=0) - centroids, axis=1)
    return float(steps.max() * tiles / steps.sum())


def uv_winding(positions_uv: np.ndarray) -> np.ndarray:
    """Twice the signed area of every face in texture space, from ``(m, 3, 2)`` corners."""
    a, b, c = positions_uv[:, 0], positions_uv[:, 1], positions_uv[:, 2]
    return (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])


def test_the_handrail_glb_and_obj_carry_texture_coordinates() -> None:
    run = handrail()
    _, glb_uv, glb_faces = glb_texture(run.encode("glb"))
    _, obj_uv, corners = obj_texture(run.encode("obj"))
    np.testing.assert_array_equal(corners[..., 0], run.faces)  # positions stay shared
    # both seams are duplicated: round the ring (one column per row and the closing ring's
    # corner) and the closing ring itself
    rows = len(run.vertices) // run.spec.segments
    assert len(glb_uv) == len(obj_uv) == len(run.vertices) + rows + 1 + run.spec.segments
    np.testing.assert_allclose(glb_uv[glb_faces], obj_uv[corners[..., 1]], atol=1e-6)


@pytest.mark.parametrize("fmt", ["glb", "obj"])
def test_no_handrail_face_stretches_across_a_seam(fmt: str) -> None:
    run = handrail()
    count = run.spec.segments
    if fmt == "glb":
        _, uv, faces = glb_texture(run.encode("glb"))
        face_uv = uv[faces]
    else:
        _, uv, corners = obj_texture(run.encode("obj"))
        face_uv = uv[corners[..., 1]]
    du, dv = face_spans(face_uv)
    assert du.max() == pytest.approx(1 / count, abs=1e-6)  # one segment round
    tiles = round(float(face_uv[..., 1].max()))
    assert dv.max() <= row_step(run, tiles) * (1 + 1e-3)  # one row along
    assert np.all(uv_winding(face_uv) > 0)  # not mirrored, no face folded back


def test_handrail_v_runs_by_arc_length_to_a_whole_number_of_tiles() -> None:
    run = handrail()
    positions, uv, _ = glb_texture(run.encode("glb"))
    tiles = round(HANDRAIL_LENGTH / (2 * math.pi * 15))  # square texels, to a whole number
    assert uv[:, 1].min() == 0.0 and uv[:, 1].max() == pytest.approx(tiles, abs=1e-6)
    # on the first straight (y = 0, x from 0 to 300) the arc length is x; on the second
    # (y = 120, x from 300 back to 0) it is 300 + 60π + (300 - x)
    x, y = positions[:, 0], positions[:, 1]
    first = (np.abs(y) <= 15.001) & (x > 0.5) & (x < 299.5)
    second = (np.abs(y - 120) <= 15.001) & (x > 0.5) & (x < 299.5)
    assert first.sum() > 100 and second.sum() > 100
    scale = tiles / HANDRAIL_LENGTH
    np.testing.assert_allclose(uv[first, 1], x[first] * scale, atol=2e-4 * tiles)
    arc = 300 + 60 * math.pi + (300 - x[second])
    np.testing.assert_allclose(uv[second, 1], arc * scale, atol=2e-4 * tiles)


def test_a_twisted_loop_keeps_u_continuous_across_its_closing_ring() -> None:
    run = loop({"radius": 10})  # its frames close with a shift of whole segments
    count = run.spec.segments
    assert run.frames.shift != 0
    positions, uv, faces = glb_texture(run.encode("glb"))
    face_uv = uv[faces]
    du, dv = face_spans(face_uv)
    tiles = round(float(uv[:, 1].max()))
    assert du.max() == pytest.approx(1 / count, abs=1e-6)
    assert dv.max() <= row_step(run, tiles) * (1 + 1e-3)
    assert np.all(uv_winding(face_uv) > 0)
    # where the loop closes, each point has one u on both sides (mod the seam's whole turn)
    start = np.isclose(uv[:, 1], 0.0)
    close = np.isclose(uv[:, 1], tiles, atol=1e-5)
    assert start.sum() == close.sum() == count + 1
    distance = np.linalg.norm(positions[close][:, None] - positions[start][None], axis=2)
    same = distance.argmin(axis=1)  # the first ring's copy at each closing-ring copy's point
    assert distance.min(axis=1).max() < 1e-4
    gap = (uv[close, 0] - uv[start][same, 0]) % 1.0
    np.testing.assert_allclose(np.minimum(gap, 1.0 - gap), 0.0, atol=1e-6)
    # v is the arc length along the centre curve, computed independently, per tile
    length = sum(carry(run, k, run.frames.seams[k])[0] for k in range(run.chain.segment_count))
    assert tiles == round(length / (2 * math.pi * 10))
    assert run.texture.period == pytest.approx(length, rel=1e-6)


def test_a_loop_of_one_ellipse_has_continuous_texture_coordinates() -> None:
    run = loop({"profile": {"shape": "ellipse", "width": 24, "height": 12}})
    _, uv, corners = obj_texture(run.encode("obj"))
    face_uv = uv[corners[..., 1]]
    du, dv = face_spans(face_uv)
    fractions = run.tube.outer[0].start.fractions
    assert du.max() <= np.diff(np.append(fractions, 1.0)).max() + 1e-6
    assert dv.max() <= row_step(run, round(float(uv[:, 1].max()))) * (1 + 1e-3)
    assert np.all(uv_winding(face_uv) > 0)


@pytest.mark.skipif(NODE is None or VALIDATOR is None, reason="glTF validator not found")
@pytest.mark.parametrize("which", ["handrail", "twisted"])
@pytest.mark.parametrize("suffix", [".glb", ".gltf"])
def test_a_loop_with_texture_coordinates_passes_the_khronos_validator(
    tmp_path: Path, which: str, suffix: str
) -> None:
    run = handrail() if which == "handrail" else loop({"radius": 10})
    output = tmp_path / f"loop{suffix}"
    run.export(output)
    assert_validator_clean(output)
