"""``tubejoin bridge``: joining the open ends of existing meshes, keeping their vertices."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import trimesh
from bridge_meshes import END_CENTRE, elbow_pair, hollow_stub, joined, placed, stub
from click.testing import CliRunner

import tubejoin
from tubejoin.cli import main
from tubejoin.errors import MeshError, SpecError
from tubejoin.mesh.boundary import boundary_loops, euler_characteristic
from tubejoin.mesh.bridge import Bridged, BridgeEnd, find_loops, locate_bridge_faces, plan
from tubejoin.mesh.output import BuiltMesh
from tubejoin.spec import parse_spec


def polygon_area(radius: float, sections: int) -> float:
    return 0.5 * sections * math.sin(2 * math.pi / sections) * radius**2


def canonical(faces: np.ndarray) -> set[tuple[int, int, int]]:
    """Faces as a set, each rotated to start at its smallest index (winding kept)."""
    faces = np.asarray(faces)
    shift = np.argmin(faces, axis=1)
    rolled = np.stack([np.roll(face, -s) for face, s in zip(faces, shift, strict=True)])
    return set(map(tuple, rolled.tolist()))


def elbow_spec(samples: int, sections: int = 16, wall: float | None = None):
    """The spec of the joint the two stubs' ports describe (samples/elbow.yaml's geometry)."""
    data = {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
        "end": {"center": list(END_CENTRE), "direction": [-1, 0, 0], "radius": 10},
        "segments": sections,
        "samples": samples,
    }
    if wall is not None:
        data["wall"] = wall
    return parse_spec(data, default_name="elbow")


def write_double_ply(path, vertices, faces) -> None:
    """A binary PLY with double coordinates, written here independently of tubejoin."""
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(vertices)}\n"
        "property double x\nproperty double y\nproperty double z\n"
        f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    records = np.zeros(len(faces), dtype=[("n", "u1"), ("v", "<i4", (3,))])
    records["n"], records["v"] = 3, faces
    path.write_bytes(header.encode() + np.asarray(vertices, "<f8").tobytes() + records.tobytes())


# --- loops ----------------------------------------------------------------------------------


def test_loops_follow_the_boundary_half_edges() -> None:
    vertices, faces = elbow_pair()
    loops = boundary_loops(faces)
    assert [len(loop) for loop in loops] == [16, 16]
    edges = {
        (a, b) for face in faces.tolist() for a, b in zip(face, face[1:] + face[:1], strict=True)
    }
    for loop in loops:
        assert loop[0] == loop.min()
        for a, b in zip(loop, np.roll(loop, -1), strict=True):
            assert (a, b) in edges and (b, a) not in edges
    # an open stub's loop runs clockwise seen from outside the hole: its reverse turns
    # counter-clockwise about +z, the cap's outward normal
    points = vertices[loops[0]]
    assert (
        np.cross(points - points.mean(0), np.roll(points, -1, 0) - points.mean(0))[:, 2].sum() < 0
    )


def test_loop_shape_and_list(tmp_path) -> None:
    vertices, faces = elbow_pair()
    loops = find_loops(vertices, faces)
    area = polygon_area(10, 16)
    perimeter = 16 * 2 * 10 * math.sin(math.pi / 16)
    first, second = (loop.shape for loop in loops)
    np.testing.assert_allclose(first.center, [0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(first.normal, [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(second.center, END_CENTRE, atol=1e-12)
    np.testing.assert_allclose(second.normal, [-1, 0, 0], atol=1e-12)
    assert first.radius == pytest.approx(math.sqrt(area / math.pi), rel=1e-12)
    assert first.circularity == pytest.approx(4 * math.pi * area / perimeter**2, rel=1e-12)
    assert first.planarity < 1e-12
    path = tmp_path / "pair.stl"
    trimesh.Trimesh(vertices, faces, process=False).export(path)
    result = CliRunner().invoke(main, ["bridge", str(path), "--list"])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert len(lines) == 2
    assert lines[1].startswith("loop 1: 16 vertices, center [40, ")
    assert "normal [-1.0000, 0.0000, 0.0000], radius 9.87165, circularity 0.9871" in lines[1]
    listed = json.loads(CliRunner().invoke(main, ["bridge", str(path), "--list", "--json"]).output)
    assert [entry["vertices"] for entry in listed] == [16, 16]
    # spelled as the spec's key and every other JSON of the project spells it
    assert listed[1]["center"] == pytest.approx([40, 0, 40], abs=1e-9)
    assert "centre" not in listed[1]


def test_euler_characteristic_of_stubs() -> None:
    # an open stub is a disc (χ = 1), a hollow stub with its far rim an annulus (χ = 0)
    assert euler_characteristic(elbow_pair()[1]) == 2
    assert euler_characteristic(elbow_pair(maker=hollow_stub)[1]) == 0


def test_touching_holes_name_the_vertex() -> None:
    faces = np.array([[0, 1, 2], [0, 3, 4]])
    with pytest.raises(MeshError, match=r"vertex 0 is where two holes touch"):
        boundary_loops(faces)


# --- the bridge -----------------------------------------------------------------------------


def test_stubs_at_90_degrees_bridge_exactly() -> None:
    vertices, faces = elbow_pair()
    before = vertices.copy()
    joint = tubejoin.bridge(vertices, faces)
    assert joint.report is not None and joint.report.passed, joint.report
    assert (joint.report.bodies, joint.report.genus) == (1, 0)
    # the original vertices, bit for bit and at the same indices; the original faces
    assert np.array_equal(joint.vertices[: len(vertices)], before)
    assert canonical(faces) <= canonical(joint.faces)
    result = trimesh.Trimesh(joint.vertices, joint.faces, process=False)
    assert result.is_watertight and result.is_winding_consistent
    assert result.euler_number == 2  # genus 0
    # the tube is the joint the ports describe: samples/elbow.yaml's geometry at 16 segments
    samples = joint.spec.samples
    reference = tubejoin.build(elbow_spec(samples))
    tube_rows = joint.vertices[len(vertices) :].reshape(samples - 2, 16, 3)
    grid = reference.vertices[:-2].reshape(samples, 16, 3)[1:-1]
    for row, expected in zip(tube_rows, grid, strict=True):
        # the same ring, starting at the same vertex (seams aligned: no twist)
        offset = np.argmin(np.linalg.norm(expected - row[0], axis=1))
        np.testing.assert_allclose(np.roll(expected, -offset, axis=0), row, atol=1e-9)
    # volume: two closed cylinders (their caps at the openings are planar) plus the elbow
    cylinders = 2 * polygon_area(10, 16) * 30
    assert joint.report.volume == pytest.approx(cylinders + reference.report.volume, rel=1e-7)


def test_hollow_stubs_bridge_outer_to_outer_and_bore_to_bore() -> None:
    vertices, faces = elbow_pair(maker=hollow_stub)
    loops, tubes = plan(vertices, faces)
    assert [loop.bore for loop in loops] == [False, True, False, True]
    assert [(t.start.loop, t.end.loop, t.inward) for t in tubes] == [
        (0, 2, False),
        (1, 3, True),
    ]
    joint = tubejoin.bridge(vertices, faces)
    assert joint.report is not None and joint.report.passed, joint.report
    assert (joint.report.bodies, joint.report.genus) == (1, 1)
    assert np.array_equal(joint.vertices[: len(vertices)], vertices)
    assert canonical(faces) <= canonical(joint.faces)
    # volume: two closed pipes plus the outer elbow minus the inner one (both built from specs)
    samples = tubes[0].spec.samples
    assert tubes[1].spec.samples == samples
    outer = tubejoin.build(elbow_spec(samples)).report.volume
    inner = tubejoin.build(
        parse_spec(
            {
                "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 8},
                "end": {"center": list(END_CENTRE), "direction": [-1, 0, 0], "radius": 8},
                "segments": 16,
                "samples": samples,
            },
            default_name="inner",
        )
    ).report.volume
    pipes = 2 * (polygon_area(10, 16) - polygon_area(8, 16)) * 30
    assert joint.report.volume == pytest.approx(pipes + outer - inner, rel=1e-7)


def test_flipped_stub_is_a_clear_error_never_inside_out(tmp_path) -> None:
    first = placed(stub(), [0, 0, 0], [0, 0, 1])
    second = placed(stub(), END_CENTRE, [-1, 0, 0])
    second.faces = second.faces[:, ::-1]
    vertices, faces = joined(first, second)
    with pytest.raises(MeshError, match=r"loops 0 and 1 cannot be bridged.*inside out"):
        tubejoin.bridge(vertices, faces)
    path = tmp_path / "flipped.stl"
    trimesh.Trimesh(vertices, faces, process=False).export(path)
    out = tmp_path / "out.stl"
    result = CliRunner().invoke(main, ["bridge", str(path), "-o", str(out)])
    assert result.exit_code == 2, result.output
    assert "flipped.stl: loops 0 and 1 cannot be bridged" in result.output
    assert not out.exists()
    # the whole mesh wound inward: the tube follows it, the result is inside out and refused
    whole = tmp_path / "inverted.stl"
    pair_vertices, pair_faces = elbow_pair()
    trimesh.Trimesh(pair_vertices, pair_faces[:, ::-1], process=False).export(whole)
    result = CliRunner().invoke(main, ["bridge", str(whole), "-o", str(out)])
    assert result.exit_code == 1, result.output
    assert "inside out" in result.output
    assert not out.exists()


@pytest.mark.parametrize("holes", [1, 3])
def test_other_loop_counts_list_the_loops(tmp_path, holes) -> None:
    meshes = [placed(stub(), [0, 0, 0], [0, 0, 1])]
    if holes == 3:
        meshes += [
            placed(stub(), END_CENTRE, [-1, 0, 0]),
            placed(stub(), [-40, 0, 40], [1, 0, 0]),
        ]
    vertices, faces = joined(*meshes)
    path = tmp_path / "holes.stl"
    trimesh.Trimesh(vertices, faces, process=False).export(path)
    out = tmp_path / "out.stl"
    result = CliRunner().invoke(main, ["bridge", str(path), "-o", str(out)])
    assert result.exit_code == 2, result.output
    assert f"has {holes} boundary {'loop' if holes == 1 else 'loops'};" in result.output
    assert "--loops" in result.output
    for index in range(holes):
        assert f"loop {index}: 16 vertices" in result.output
    assert not out.exists()
    listed = CliRunner().invoke(main, ["bridge", str(path), "--list"])
    assert listed.exit_code == 0
    assert len(listed.output.splitlines()) == holes
    if holes == 3:
        # two of three loops leave the third open
        result = CliRunner().invoke(main, ["bridge", str(path), "-o", str(out), "--loops", "0,1"])
        assert result.exit_code == 2
        assert "leaves loop 2 open" in result.output


def test_double_ply_in_gives_double_ply_out_bit_for_bit(tmp_path) -> None:
    vertices, faces = elbow_pair()
    # coordinates that float32 cannot hold
    turn = trimesh.transformations.rotation_matrix(0.3, [1, 2, 3])[:3, :3]
    vertices = vertices @ turn.T + [0.1, 0.2, 0.3]
    assert not np.array_equal(vertices.astype(np.float32), vertices)
    source, out = tmp_path / "stubs.ply", tmp_path / "bridged.ply"
    write_double_ply(source, vertices, faces)
    result = CliRunner().invoke(main, ["bridge", str(source), "-o", str(out), "--json"])
    assert result.exit_code == 0, result.output
    report = json.loads(result.output)
    assert report["precision"] == "float64"
    assert report["status"] == "ok" and report["genus"] == 0
    assert report["triangles_added"] == report["triangles"] - len(faces) > 0
    assert [tube["loops"] for tube in report["tubes"]] == [[0, 1]]
    assert all("center" in loop and "centre" not in loop for loop in report["loops"])
    assert b"property double x" in out.read_bytes()[:400]
    back = trimesh.load(out, process=False)
    assert np.array_equal(np.asarray(back.vertices)[: len(vertices)], vertices)
    assert canonical(faces) <= canonical(back.faces)
    assert back.is_watertight and back.volume > 0
    # OBJ with 17 significant digits: the same coordinates, bit for bit
    obj = tmp_path / "bridged.obj"
    result = CliRunner().invoke(main, ["bridge", str(source), "-o", str(obj), "--json"])
    assert result.exit_code == 0 and json.loads(result.output)["precision"] == "float64"
    written = np.array(
        [line.split()[1:] for line in obj.read_text().splitlines() if line.startswith("v ")],
        dtype=np.float64,
    )
    assert np.array_equal(written[: len(vertices)], vertices)
    # STL stores float32: the originals come back rounded, no more
    stl = tmp_path / "bridged.stl"
    assert CliRunner().invoke(main, ["bridge", str(source), "-o", str(stl)]).exit_code == 0
    check = CliRunner().invoke(main, ["check", str(stl)])
    assert check.exit_code == 0, check.output


def test_existing_output_and_options(tmp_path) -> None:
    vertices, faces = elbow_pair()
    source, out = tmp_path / "pair.stl", tmp_path / "out.obj"
    trimesh.Trimesh(vertices, faces, process=False).export(source)
    out.write_text("keep")
    result = CliRunner().invoke(main, ["bridge", str(source), "-o", str(out)])
    assert result.exit_code == 2 and "exists" in result.output
    assert out.read_text() == "keep"
    result = CliRunner().invoke(
        main, ["bridge", str(source), "-o", str(out), "--overwrite", "--samples", "5"]
    )
    assert result.exit_code == 0, result.output
    assert "16 slices × 5 samples" in result.output
    back = trimesh.load(out, process=False)
    assert len(back.faces) == len(faces) + 2 * 4 * 16
    for arguments, message in [
        (["--samples", "5", "--tolerance", "0.1"], "not both"),
        (["--loops", "0"], "two or four loop indices"),
        (["--loops", "0,5"], "no loop 5"),
        (["--bias", "wiggly"], "unknown bias rule"),
        (["--bias", "constant"], "--bias (bias.length): is required"),
        (["--bias", "arc:scale"], "'scale' is not NAME=VALUE"),
    ]:
        result = CliRunner().invoke(
            main, ["bridge", str(source), "-o", str(tmp_path / "x.stl"), *arguments]
        )
        assert result.exit_code == 2, (arguments, result.output)
        assert message in result.output, (arguments, result.output)
    result = CliRunner().invoke(main, ["bridge", str(source)])
    assert result.exit_code == 2 and "-o" in result.output
    # a rule's parameters: the constant rule's tangents are all 30 long
    arguments = ["-o", str(tmp_path / "c.stl"), "--bias", "constant:length=30", "--json"]
    result = CliRunner().invoke(main, ["bridge", str(source), *arguments])
    assert result.exit_code == 0, result.output
    assert json.loads(result.output)["tubes"][0]["bias"] == {"kind": "constant", "length": 30.0}


def test_sample_stubs(tmp_path) -> None:
    """samples/stubs.ply is what tests/bridge_meshes.py makes, and bridges to the elbow."""
    from bridge_meshes import SAMPLE_SECTIONS
    from conftest import SAMPLES

    path = SAMPLES / "stubs.ply"
    vertices, faces = elbow_pair(SAMPLE_SECTIONS)
    stored = trimesh.load(path, process=False)
    assert np.array_equal(np.asarray(stored.vertices), vertices)
    assert np.array_equal(np.asarray(stored.faces), faces)
    out = tmp_path / "bridged.ply"
    result = CliRunner().invoke(main, ["bridge", str(path), "-o", str(out), "--json"])
    assert result.exit_code == 0, result.output
    report = json.loads(result.output)
    assert (report["genus"], report["bodies"], report["precision"]) == (0, 1, "float64")
    samples = report["tubes"][0]["samples"]
    elbow = tubejoin.build(elbow_spec(samples, sections=32)).report.volume
    cylinders = 2 * polygon_area(10, 32) * 30
    assert report["volume"] == pytest.approx(cylinders + elbow, rel=1e-7)


@pytest.mark.parametrize("pairing", ["arclength", "normal", "distance"])
def test_16_to_24_vertex_loops(pairing) -> None:
    vertices, faces = elbow_pair((16, 24))
    _, (tube,) = plan(vertices, faces, pairing=pairing)
    assert 24 <= tube.slices <= 40
    steps = np.diff(np.vstack([tube.pairs, tube.pairs[:1]]), axis=0) % [16, 24]
    assert set(map(tuple, steps.tolist())) <= {(1, 0), (0, 1), (1, 1)}  # a cyclic staircase
    if pairing == "arclength":
        # the start ring's vertex i sits at fraction i/16, the end ring's j at j/24 (both
        # regular, seams aligned): no slice joins vertices further apart than one start step
        gap = np.abs(tube.pairs[:, 0] / 16 - tube.pairs[:, 1] / 24)
        assert np.minimum(gap, 1 - gap).max() <= 1 / 16 + 1e-12
    joint = tubejoin.bridge(vertices, faces, pairing=pairing)
    assert joint.report is not None and joint.report.passed, joint.report.failures
    assert (joint.report.bodies, joint.report.genus) == (1, 0)
    assert np.array_equal(joint.vertices[: len(vertices)], vertices)
    assert canonical(faces) <= canonical(joint.faces)
    result = trimesh.Trimesh(joint.vertices, joint.faces, process=False)
    assert result.is_watertight and result.is_winding_consistent and result.volume > 0
    # interior strips of 2 K triangles; the end strips lose one where a ring vertex is shared
    samples, slices = tube.spec.samples, tube.slices
    assert len(joint.faces) - len(faces) == 2 * slices * (samples - 2) + 16 + 24


def test_cli_pairing_and_tolerance(tmp_path) -> None:
    vertices, faces = elbow_pair((16, 24))
    source = tmp_path / "stubs.stl"
    trimesh.Trimesh(vertices, faces, process=False).export(source)
    out = tmp_path / "out.stl"
    result = CliRunner().invoke(
        main, ["bridge", str(source), "-o", str(out), "--pairing", "distance", "--json"]
    )
    assert result.exit_code == 0, result.output
    report = json.loads(result.output)
    assert report["pairing"] == report["tubes"][0]["pairing"] == "distance"
    assert report["tubes"][0]["vertices"] == [16, 24]
    assert 24 <= report["tubes"][0]["slices"] <= 40

    # --tolerance: Wang's bound for a cubic, n = ceil(sqrt(3/4 · M / tol)) rows apart, computed
    # here from the slices' Bézier control points under the linear bias
    vertices, faces = elbow_pair()
    _, (tube,) = plan(vertices, faces)
    a, b = vertices[tube.start.ring], vertices[tube.end.ring]
    d = np.linalg.norm(b - a, axis=1)[:, None]
    m0, m1 = d * [0.0, 0.0, 1.0], d * [1.0, 0.0, 0.0]
    second = np.maximum(
        np.linalg.norm(b - a - (2 * m0 + m1) / 3, axis=1),
        np.linalg.norm(a - b + (m0 + 2 * m1) / 3, axis=1),
    )
    for tolerance in (0.02, 0.5):
        expected = math.ceil(math.sqrt(0.75 * second.max() / tolerance)) + 1
        _, (tube,) = plan(vertices, faces, tolerance=tolerance)
        assert tube.spec.samples == expected
    trimesh.Trimesh(vertices, faces, process=False).export(source)
    result = CliRunner().invoke(
        main, ["bridge", str(source), "-o", str(out), "--overwrite", "--tolerance", "0.5"]
    )
    assert result.exit_code == 0, result.output
    assert f"16 slices × {expected} samples" in result.output


def test_library_bridge_leaves_its_inputs_alone_and_exports_double(tmp_path) -> None:
    vertices, faces = elbow_pair()
    vertices = vertices + 1e-9  # not representable in float32
    frozen_vertices, frozen_faces = vertices.copy(), faces.copy()
    frozen_vertices.flags.writeable = frozen_faces.flags.writeable = False
    joint = tubejoin.bridge(frozen_vertices, frozen_faces, precision="float64")
    assert np.array_equal(frozen_vertices, vertices) and np.array_equal(frozen_faces, faces)
    assert joint.double and joint.report.passed
    path = joint.export(tmp_path / "bridged.ply")
    back = trimesh.load(path, process=False)
    assert np.array_equal(np.asarray(back.vertices)[: len(vertices)], vertices)
    single = tubejoin.bridge(vertices, faces)
    assert not single.double
    back = trimesh.load(single.export(tmp_path / "single.ply"), process=False)
    stored = np.asarray(back.vertices)[: len(vertices)]
    assert np.array_equal(stored, vertices.astype(np.float32).astype(np.float64))


def test_two_holes_of_one_part_close_into_a_ring(tmp_path) -> None:
    """An elbow's wall without its caps (one part, two holes) bridged around: genus 1."""
    spec = parse_spec(
        {
            "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 5},
            "end": {"center": [40, 0, 40], "direction": [-1, 0, 0], "radius": 5},
            "segments": 24,
            "samples": 16,
        }
    )
    elbow = tubejoin.build(spec)
    wall = trimesh.Trimesh(elbow.vertices, elbow.faces[elbow.groups == 0], process=False)
    wall.remove_unreferenced_vertices()
    assert euler_characteristic(wall.faces) == 0
    ring = tubejoin.bridge(wall.vertices, wall.faces, bias="exponential")
    assert ring.report.passed, ring.report.failures
    assert ring.report.genus == 1
    assert trimesh.Trimesh(ring.vertices, ring.faces, process=False).euler_number == 0
    # the linear bias swings the tube through the elbow: refused, and the message says where
    path, out = tmp_path / "wall.stl", tmp_path / "ring.stl"
    wall.export(path)
    result = CliRunner().invoke(main, ["bridge", str(path), "-o", str(out)])
    assert result.exit_code == 1, result.output
    assert "self-intersection" in result.output and "tube 0 (loops 0–1) rows" in result.output
    assert not out.exists()


def test_four_loops_named_or_paired_as_annuli(tmp_path) -> None:
    vertices, faces = elbow_pair(maker=hollow_stub)
    path, out = tmp_path / "pipes.ply", tmp_path / "out.stl"
    trimesh.Trimesh(vertices, faces, process=False).export(path)
    result = CliRunner().invoke(
        main, ["bridge", str(path), "-o", str(out), "--loops", "0,2,1,3", "--json"]
    )
    assert result.exit_code == 0, result.output
    report = json.loads(result.output)
    assert [tube["loops"] for tube in report["tubes"]] == [[0, 2], [1, 3]]
    assert [tube["inward"] for tube in report["tubes"]] == [False, True]
    assert report["genus"] == 1
    # an outer loop named with a bore is refused, naming both
    result = CliRunner().invoke(
        main, ["bridge", str(path), "-o", str(out), "--overwrite", "--loops", "0,3,1,2"]
    )
    assert result.exit_code == 2 and "loops 0 and 3 cannot be bridged" in result.output
    # four solid stubs are not two annuli: the loops are listed and --loops asked for
    four = joined(
        *(placed(stub(), [x, 0, 0], [0, 0, 1]) for x in (0, 30)),
        *(placed(stub(), [x, 0, 60], [0, 0, -1]) for x in (0, 30)),
    )
    with pytest.raises(MeshError, match=r"has 4 boundary loops.*--loops.*loop 3: 16 vertices"):
        tubejoin.bridge(*four)
    # named in pairs they close into two separate bodies: refused, like every build
    pairs = tubejoin.bridge(*four, loops=[[0, 2], [1, 3]])
    assert pairs.report.failures == ["2 separate bodies, expected 1"]


@pytest.mark.parametrize(
    "options",
    [
        {"bias": "wiggly"},
        {"bias": {"kind": "constant"}},
        {"bias": {"kind": "exponential", "powr": 2}},
        {"bias": {"kind": "exponential", "power": -1}},
        {"bias": {"power": 2}},
        {"bias": 3},
        {"samples": 1},
        {"samples": 2.5},
        {"units": "ft"},
        {"name": "a b"},
    ],
)
def test_bad_options_are_named_as_a_spec_file_would_be(options: dict) -> None:
    """The tube's spec is built from value objects, and a bad option gets the message the same
    field would get in a spec file (parse_spec)."""
    vertices, faces = elbow_pair()
    data = {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
        "end": {"center": list(END_CENTRE), "direction": [-1, 0, 0], "radius": 10},
        **options,
    }
    with pytest.raises(SpecError) as from_file:
        parse_spec(data)
    with pytest.raises(SpecError) as from_bridge:
        tubejoin.bridge(vertices, faces, **options)
    assert (from_bridge.value.field, from_bridge.value.message) == (
        from_file.value.field,
        from_file.value.message,
    )


def test_tube_spec_is_the_spec_its_ends_describe() -> None:
    vertices, faces = elbow_pair()
    _, (tube,) = plan(vertices, faces, bias={"kind": "constant", "length": 30}, samples=9)
    start, end = tube.start, tube.end
    data = {
        "name": "bridge",
        "start": {"center": start.center.tolist(), "direction": start.direction.tolist()},
        "end": {"center": end.center.tolist(), "direction": end.direction.tolist()},
        "segments": 16,
        "samples": 9,
        "seam": (vertices[start.seam] - start.center).tolist(),
        "bias": {"kind": "constant", "length": 30},
    }
    data["start"]["radius"], data["end"]["radius"] = start.radius, end.radius
    assert tube.spec == parse_spec(data)
    # a Bias value is taken as it is
    _, (same,) = plan(vertices, faces, bias=tube.spec.bias, samples=9)
    assert same.spec == tube.spec


def test_bridge_returns_a_bridged_mesh_with_its_tubes(tmp_path) -> None:
    vertices, faces = elbow_pair(maker=hollow_stub)
    _, tubes = plan(vertices, faces)
    bridged = tubejoin.bridge(vertices, faces, name="pipes", units="cm")
    assert isinstance(bridged, Bridged) and isinstance(bridged, BuiltMesh)
    assert not isinstance(bridged, tubejoin.Joint)
    assert [t.to_dict() for t in bridged.tubes] == [t.to_dict() for t in tubes]
    assert all(isinstance(end, BridgeEnd) for t in bridged.tubes for end in (t.start, t.end))
    assert bridged.spec is bridged.tubes[0].spec
    assert (bridged.name, bridged.metadata) == ("pipes", {"name": "pipes", "units": "cm"})
    assert np.array_equal(np.unique(bridged.groups), [0, 1, 2])
    assert bridged.to_trimesh().units == "cm"
    assert bridged.export(tmp_path / "pipes.glb").endswith("pipes.glb")


def test_failures_are_located_by_tube_rows_and_slices() -> None:
    """A face of strip r along slice k joins rings r and r + 1 between ring vertices k and k + 1
    (two stubs of 16: the identity staircase); the locator names exactly those."""
    vertices, faces = elbow_pair()
    _, (tube,) = plan(vertices, faces, samples=6)
    assert np.array_equal(tube.pairs, np.stack([np.arange(16)] * 2, axis=1))
    bridged = tubejoin.bridge(vertices, faces, samples=6, check_mesh=False)
    block = np.flatnonzero(bridged.groups == 1)
    corners = bridged.faces[block]
    # each corner's ring (row) and its vertex around the ring (column), from the indices alone
    interior = corners - len(vertices)
    row = np.where(interior >= 0, 1 + interior // 16, 0)
    column = np.where(interior >= 0, interior % 16, 0)
    for number, ring in ((0, tube.start.ring), (5, tube.end.ring)):
        on = np.isin(corners, ring)
        row[on] = number
        column[on] = np.argsort(ring)[np.searchsorted(np.sort(ring), corners[on])]
    strip = row.min(axis=1)
    along_5 = np.all((column == 5) | (column == 6), axis=1)
    chosen = block[along_5 & np.isin(strip, [2, 3])]
    assert len(chosen) == 4  # two triangles per quad, two strips
    message = locate_bridge_faces(bridged.groups, bridged.tubes, [*chosen, 4, 3], bridged.layouts)
    assert message == "tube 0 (loops 0–1) rows 2–4, slices 5–5; original faces 3, 4"
    across_seam = block[np.all((column == 15) | (column == 0), axis=1) & (strip == 0)]
    assert locate_bridge_faces(bridged.groups, bridged.tubes, across_seam, bridged.layouts) == (
        "tube 0 (loops 0–1) rows 0–1, slices 15–15"
    )


def test_each_bridged_tube_is_a_tube_layout_open_at_both_ends() -> None:
    """A bridged tube is built as every form is, through one TubeLayout: its wall (no caps),
    whose faces, mapped to the bridged mesh's vertices, are the tube's face block; whose grids
    are the declared ones; whose ring rows are the input's own vertices; between bores, wound
    inward and its texture mirrored."""
    from tubejoin.checks.structure import verify
    from tubejoin.mesh.bridge import bridge

    mesh = placed(hollow_stub(), [0, 0, 0], [0, 0, 1])
    other = placed(hollow_stub(), END_CENTRE, [-1, 0, 0])
    vertices, faces = joined(mesh, other)
    bridged = bridge(vertices, faces, samples=7)
    assert bridged.report.passed
    assert len(bridged.layouts) == 2 and {layout.inward for layout in bridged.layouts} == {
        False,
        True,
    }
    for number, (layout, index) in enumerate(zip(bridged.layouts, bridged.indices, strict=True)):
        assert layout.open_ends
        rows, tube_faces, _ = layout.mesh()
        np.testing.assert_array_equal(
            bridged.faces[bridged.groups == number + 1], index[tube_faces]
        )
        np.testing.assert_array_equal(bridged.vertices[index], rows)
        tube = bridged.tubes[number]
        np.testing.assert_array_equal(rows[: len(tube.start.ring)], vertices[tube.start.ring])
        for grid in layout.structure().grids:
            assert verify(grid, tube_faces)
        around = layout.texture().around
        first = np.linalg.norm(np.diff(rows[: len(tube.start.ring)], axis=0), axis=1)
        fraction = (
            first[0]
            / np.linalg.norm(
                np.roll(rows[: len(tube.start.ring)], -1, axis=0) - rows[: len(tube.start.ring)],
                axis=1,
            ).sum()
        )
        expected = (-fraction) % 1.0 if layout.inward else fraction
        assert around[1] == pytest.approx(expected, abs=1e-12)
