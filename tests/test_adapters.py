"""Printed adapters (``fit``): the mesh is measured, never read back.

Radii, depths, steps, chamfers, barbs and tapers come from the written vertices (float32, as
STL stores them) in the adapter's own axis frame; sleeve volumes from manifold3d's cut of the
mesh against Pappus' theorem on the wall profile written out here from the issue's formulas;
printability against a brute-force measurement over every vertex and face.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import manifold3d
import numpy as np
import pytest
import trimesh
import yaml
from click.testing import CliRunner
from reference import circle_curve, polygon_factor, section_volume

import tubejoin
from tubejoin.cli import main
from tubejoin.errors import SpecError
from tubejoin.spec import parse_spec

SAMPLES = Path(__file__).parent.parent / "samples"
FITTED_SAMPLES = ("vacuum-35-to-32", "hose-barb-19", "pvc-socket-reducer")

SOCKET = {"socket": 32, "clearance": 0.3, "depth": 25, "stop": 2, "chamfer": 1}
SPIGOT = {"spigot": 19, "depth": 30, "barbs": {"count": 3, "height": 1.2, "length": 6}}


def adapter(start_fit: dict, end_fit: dict, **top: Any) -> dict[str, Any]:
    """An adapter along +z: the start ring at z = 0, the end ring at z = 40."""
    return {
        "name": "adapter",
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "fit": start_fit},
        "end": {"center": [0, 0, 40], "direction": [0, 0, -1], "fit": end_fit},
        "wall": 2,
        "segments": 48,
        "samples": 8,
        **top,
    }


def written(data: dict[str, Any]) -> trimesh.Trimesh:
    """The STL tubejoin writes for ``data``, read back by trimesh (vertices merged)."""
    joint = tubejoin.build(tubejoin.parse_spec(data))
    assert joint.report.passed, joint.report.failures
    return trimesh.load(trimesh.util.wrap_as_stream(joint.encode("stl")), file_type="stl")


def levels(mesh: trimesh.Trimesh, low: float, high: float) -> dict[float, list[float]]:
    """Distinct vertex radii (about the z axis) at each distinct z in ``[low, high]``."""
    v = np.asarray(mesh.vertices, dtype=np.float64)
    keep = (v[:, 2] >= low - 1e-4) & (v[:, 2] <= high + 1e-4)
    z = np.round(v[keep, 2], 4)
    r = np.hypot(v[keep, 0], v[keep, 1])
    found: dict[float, list[float]] = {}
    for level in np.unique(z):
        radii = np.sort(r[z == level])
        groups = np.split(radii, np.flatnonzero(np.diff(radii) > 1e-4) + 1)
        found[float(level)] = [float(g.mean()) for g in groups]
    return found


def close(values: list[float], expected: list[float], tol: float = 1e-5) -> bool:
    return len(values) == len(expected) and bool(
        np.allclose(sorted(values), sorted(expected), atol=tol)
    )


def test_socket_radii_depth_stop_and_chamfer_are_the_fit() -> None:
    mesh = written(adapter(SOCKET, SPIGOT))
    bore, wall = (32 + 0.3) / 2, 2.0
    found = levels(mesh, -25, 0)
    assert sorted(found) == [-25.0, -24.0, 0.0]  # mouth, chamfer's end, bottom: exact rings
    assert float(np.asarray(mesh.vertices)[:, 2].min()) == pytest.approx(-25, abs=1e-5)
    assert close(found[-25.0], [bore + 1, bore + wall])  # lead-in at the mouth, outer surface
    assert close(found[-24.0], [bore])
    assert close(found[0.0], [bore - 2, bore, bore + wall])  # the stop steps the bore by 2
    # the chamfer: 1 long, 1 deep, 45°
    rise = found[-25.0][0] - found[-24.0][0]
    assert math.degrees(math.atan2(rise, 1.0)) == pytest.approx(45, abs=1e-3)


def test_spigot_barbs_counted_from_the_radius_maxima_along_the_axis() -> None:
    mesh = written(adapter(SOCKET, SPIGOT))
    found = levels(mesh, 40, 70)
    assert max(found) == pytest.approx(70)  # mouth at depth 30 past the ring
    outer = {z: max(r) for z, r in found.items()}
    crests = [z for z, r in outer.items() if r > 9.5 + 1e-3]
    assert len(crests) == 3
    assert [outer[z] - 9.5 for z in crests] == pytest.approx([1.2] * 3, abs=1e-5)
    for z in crests:  # each crest steps back to the base at the same z ...
        assert min(r for r in found[z] if r > 7.5 + 1e-3) == pytest.approx(9.5, abs=1e-5)
        # ... and rose from the base 6 toward the mouth
        assert close([r for r in found[round(z + 6, 4)] if r > 7.5 + 1e-3], [9.5])
    assert close(found[70.0], [9.5, 7.5])  # the mouth: hose diameter, bore = outer − 2·wall


def test_tapers_measured_between_mouth_and_bottom() -> None:
    socket = {"socket": 20, "depth": 20, "taper": 1.0}
    spigot = {"spigot": 16, "depth": 30, "taper": 2.0}
    mesh = written(adapter(socket, spigot))
    start, end = levels(mesh, -20, 0), levels(mesh, 40, 70)
    bore_mouth, bore_bottom = min(start[-20.0]), min(start[0.0])
    assert bore_mouth == pytest.approx((20 + 0.2) / 2, abs=1e-5)  # default clearance 0.2 mm
    angle = math.degrees(math.atan((bore_mouth - bore_bottom) / 20))
    assert angle == pytest.approx(1.0, abs=1e-4)
    outer_mouth, outer_ring = max(end[70.0]), max(end[40.0])
    assert outer_mouth == pytest.approx(8.0, abs=1e-5)  # spigot clearance 0 by default
    assert math.degrees(math.atan((outer_ring - outer_mouth) / 30)) == pytest.approx(2, abs=1e-4)


def test_default_clearance_is_in_millimetres_whatever_the_units() -> None:
    data = adapter({"socket": 1.0, "depth": 1}, {"spigot": 0.75, "depth": 1}, units="in")
    data["wall"] = 0.08
    mesh = written(data)
    assert min(levels(mesh, -1, -1)[-1.0]) == pytest.approx((1 + 0.2 / 25.4) / 2, abs=1e-6)


def pappus(points: list[tuple[float, float]]) -> float:
    """Volume of the closed wall polygon ``(s, r)`` revolved about the axis: 2π r̄ A."""
    p = np.asarray(points, dtype=np.float64)
    s, r = p[:, 0], p[:, 1]
    s1, r1 = np.roll(s, -1), np.roll(r, -1)
    cross = s * r1 - s1 * r
    area = 0.5 * cross.sum()
    centroid_r = ((r + r1) * cross).sum() / (6 * area)
    return abs(2 * math.pi * centroid_r * area)


def sleeve_cut(vertices: np.ndarray, faces: np.ndarray, normal, offset: float) -> float:
    mesh = manifold3d.Mesh(
        vert_properties=np.asarray(vertices, dtype=np.float32),
        tri_verts=np.asarray(faces, dtype=np.uint32),
    )
    return manifold3d.Manifold(mesh).trim_by_plane(normal, offset).volume()


def test_sleeve_volumes_are_pappus_of_the_revolved_wall_profile() -> None:
    socket = {**SOCKET, "taper": 0.5}
    joint = tubejoin.build(tubejoin.parse_spec(adapter(socket, SPIGOT)))
    factor = polygon_factor(48)  # the rings are inscribed regular 48-gons
    b = lambda s: 16.15 - (25 - s) * math.tan(math.radians(0.5))  # noqa: E731 — bore(s)
    socket_wall = [(25, b(25) + 2), (0, b(0) + 2), (0, b(0) - 2), (0, b(0)), (24, b(24))]
    socket_wall.append((25, b(25) + 1))
    barbs = []
    for start in (30, 20, 10):  # pitch 30 / 3, each rising 1.2 over 6 toward the ring
        barbs += [(start, 9.5), (start - 6, 10.7), (start - 6, 9.5)]
    spigot_wall = [*barbs, (0, 9.5), (0, 7.5), (30, 7.5)]
    cut = sleeve_cut(joint.vertices, joint.faces, (0, 0, -1), 1e-7)
    assert cut == pytest.approx(pappus(socket_wall) * factor, rel=1e-6)
    cut = sleeve_cut(joint.vertices, joint.faces, (0, 0, 1), 40 + 1e-7)
    assert cut == pytest.approx(pappus(spigot_wall) * factor, rel=1e-6)


def brute_printability(vertices: np.ndarray, faces: np.ndarray, up) -> tuple[float, float]:
    """Every vertex against every face (trimesh's closest points), every face's slope."""
    corners = vertices[faces]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    areas = np.linalg.norm(normals, axis=1) / 2
    normals = normals / np.linalg.norm(normals, axis=1, keepdims=True)
    at = np.zeros_like(vertices)
    for f, face in enumerate(faces):
        for v in face:
            at[v] += normals[f] * areas[f]
    at /= np.linalg.norm(at, axis=1, keepdims=True)
    thinnest = math.inf
    for v, point in enumerate(vertices):
        back = normals @ at[v] <= -0.5
        if not back.any():
            continue
        q = trimesh.triangles.closest_point(corners[back], np.repeat(point[None], back.sum(), 0))
        behind = (q - point) @ at[v] < 0
        if behind.any():
            thinnest = min(thinnest, float(np.linalg.norm(q - point, axis=1)[behind].min()))
    height = vertices @ up
    steepest = 0.0
    for f, face in enumerate(faces):
        if np.all(height[face] <= height.min() + 1e-9):
            continue  # on the bed
        down = -float(normals[f] @ up)
        if down > 0:
            steepest = max(steepest, math.degrees(math.asin(min(1.0, down))))
    return thinnest, steepest


def test_printability_matches_brute_force_on_a_small_adapter() -> None:
    socket = {"socket": 10, "depth": 5, "stop": 1, "chamfer": 0.5, "taper": 2}
    spigot = {
        "spigot": 6,
        "depth": 5,
        "chamfer": 0.3,
        "barbs": {"count": 1, "height": 0.5, "length": 2},
    }
    data = adapter(socket, spigot, wall=1.2, segments=10, samples=4)
    data["end"]["center"] = [4, 0, 12]
    data["end"]["direction"] = [-0.3, 0, -1]
    joint = tubejoin.build(tubejoin.parse_spec(data))
    vertices = np.asarray(joint.vertices, dtype=np.float32).astype(np.float64)
    from tubejoin.checks.printability import printability

    measured = printability(vertices, joint.faces, np.array([0.0, 0.0, 1.0]))
    thinnest, steepest = brute_printability(
        vertices, np.asarray(joint.faces), np.array([0, 0, 1.0])
    )
    assert measured.thinnest_wall == pytest.approx(thinnest, rel=1e-12)
    assert measured.overhang == pytest.approx(steepest, abs=1e-9)
    # the thinnest spot is a chamfered lip: wall − chamfer at a mouth, within the polygon's cos
    assert min(1.2 - 0.5, 1.2 - 0.3) * math.cos(math.pi / 10) - 1e-9 <= thinnest <= 0.9 + 1e-9
    assert steepest == pytest.approx(90.0)  # the stop's shoulder faces straight down


def ring_radii(data: dict[str, Any], key: str) -> tuple[float, float]:
    """A fitted end's ring radii, outer and inner, from the issue's formulas."""
    fit, wall = data[key]["fit"], data[key].get("wall", data["wall"])
    slope = math.tan(math.radians(fit.get("taper", 0)))
    depth = fit.get("depth", 1.5 * fit.get("socket", fit.get("spigot")))
    if "socket" in fit:
        bore = (fit["socket"] + fit.get("clearance", 0.2)) / 2 - depth * slope
        return bore + wall, bore - fit.get("stop", 0)
    outer = (fit["spigot"] - fit.get("clearance", 0)) / 2 + depth * slope
    return outer, outer - wall


def profile_volume(data: dict[str, Any], key: str) -> float:
    """Pappus volume of an end's whole sleeve wall (repeated points add nothing)."""
    fit, wall = data[key]["fit"], data[key].get("wall", data["wall"])
    depth = fit["depth"]
    slope = math.tan(math.radians(fit.get("taper", 0)))
    ch = fit.get("chamfer", 0)
    if "socket" in fit:
        b = lambda s: (fit["socket"] + fit.get("clearance", 0.2)) / 2 - (depth - s) * slope  # noqa: E731
        points = [(depth, b(depth) + wall), (0, b(0) + wall), (0, b(0) - fit.get("stop", 0))]
        points += [(0, b(0)), (depth - ch, b(depth - ch)), (depth, b(depth) + ch)]
    else:
        o = lambda s: (fit["spigot"] - fit.get("clearance", 0)) / 2 + (depth - s) * slope  # noqa: E731
        points = [(depth, o(depth) - ch), (depth - ch, o(depth - ch))]
        barbs = fit.get("barbs")
        if barbs:
            pitch = (depth - ch) / barbs["count"]
            for k in range(barbs["count"]):
                top = depth - ch - k * pitch
                bottom = top - barbs["length"]
                points += [
                    (top, o(top)),
                    (bottom, o(bottom) + barbs["height"]),
                    (bottom, o(bottom)),
                ]
        points += [(0, o(0)), (0, o(0) - wall), (depth, o(depth) - wall)]
    return pappus(points)


@pytest.mark.parametrize("name", FITTED_SAMPLES)
def test_fitted_sample_volume_is_transition_plus_sleeves(name: str) -> None:
    data = yaml.safe_load((SAMPLES / f"{name}.yaml").read_text())
    joint = tubejoin.build(tubejoin.load_spec(SAMPLES / f"{name}.yaml"))
    assert joint.report.passed, joint.report.failures
    assert (joint.report.genus, joint.report.bodies) == (1, 1)
    n, s = data["segments"], data["samples"]
    (r0, i0), (r1, i1) = ring_radii(data, "start"), ring_radii(data, "end")
    rings = {key: {k: v for k, v in data[key].items() if k != "fit"} for key in ("start", "end")}

    def transition(a: float, b: float) -> float:
        ends = {"start": {**rings["start"], "radius": a}, "end": {**rings["end"], "radius": b}}
        return section_volume(
            {**data, **ends},
            circle_curve(a),
            circle_curve(b),
            m=n,
            steps=s,
            mean_radius=(r0 + r1) / 2,
        )

    body = transition(r0, r1) - transition(i0, i1)
    sleeves = (profile_volume(data, "start") + profile_volume(data, "end")) * polygon_factor(n)
    assert joint.report.volume == pytest.approx(body + sleeves, rel=1e-6)


def test_aquarium_tee_sample_matches_a_manifold3d_union_of_revolved_profiles() -> None:
    data = yaml.safe_load((SAMPLES / "aquarium-6mm-tee.yaml").read_text())
    n, wall = data["segments"], data["wall"]
    fit = data["parts"][0]["start"]["fit"]
    depth, ch, barbs = fit["depth"], fit["chamfer"], fit["barbs"]
    outer_r = fit["spigot"] / 2
    pitch = (depth - ch) / barbs["count"]
    outline = [(0.0, depth), (outer_r - ch, depth), (outer_r, depth - ch)]
    for k in range(barbs["count"]):
        top = depth - ch - k * pitch
        bottom = top - barbs["length"]
        outline += [(outer_r, top), (outer_r + barbs["height"], bottom), (outer_r, bottom)]
    outline += [(outer_r, 0.0), (0.0, 0.0)]
    outline = [p for i, p in enumerate(outline) if i == 0 or p != outline[i - 1]]
    # (x = radius, y = distance behind the ring), counter-clockwise
    sleeve = manifold3d.Manifold.revolve(manifold3d.CrossSection([outline[::-1]]), n)
    bore_r = outer_r - wall

    def placed(solid: Any, ring: list[float], outward: list[float]) -> Any:
        """``solid`` built along +z from a ring at the origin, moved to point ``outward``."""
        axis = np.asarray(outward, float)
        turn = trimesh.geometry.align_vectors([0, 0, 1], axis)
        return solid.transform(turn[:3, :4] @ np.eye(4)).translate(ring)

    def cylinder(a, b, radius):
        a, b = np.asarray(a, float), np.asarray(b, float)
        length = float(np.linalg.norm(b - a))
        body = manifold3d.Manifold.cylinder(length, radius, radius, n)
        return placed(body, a, (b - a) / length)

    ports = [([-12, 0, 0], [-1, 0, 0]), ([12, 0, 0], [1, 0, 0]), ([0, 12, 0], [0, 1, 0])]
    solids = [placed(sleeve, ring, out) for ring, out in ports]
    solids += [
        cylinder([-12, 0, 0], [12, 0, 0], outer_r),
        cylinder([0, 0, 0], [0, 12, 0], outer_r),
    ]
    margin = depth + 1.0
    bores = [cylinder(np.array(r) + margin * np.array(o), r, bore_r) for r, o in ports]
    bores += [cylinder([-12, 0, 0], [12, 0, 0], bore_r), cylinder([0, -1, 0], [0, 12, 0], bore_r)]
    add = manifold3d.OpType.Add
    expected = manifold3d.Manifold.batch_boolean(solids, add) - manifold3d.Manifold.batch_boolean(
        bores, add
    )
    fitting = tubejoin.build(tubejoin.load_spec(SAMPLES / "aquarium-6mm-tee.yaml"))
    assert fitting.report.passed, fitting.report.failures
    assert (fitting.report.genus, fitting.report.bodies) == (2, 1)
    assert fitting.report.volume == pytest.approx(expected.volume(), rel=2e-3)


BAD = [
    ({"start": {"radius": 5}}, "start.fit: give fit or radius/diameter/profile, not both"),
    ({"start": {"diameter": 10}}, "start.fit: give fit or radius/diameter/profile, not both"),
    (
        {"start": {"profile": {"shape": "rectangle", "width": 9, "height": 9}}},
        "start.fit: give fit or radius/diameter/profile, not both",
    ),
    ({"start": {"extend": 5}}, "start.fit: give fit or extend"),
    ({"wall": None}, "start.fit: needs a wall"),
    ({"start": {"fit": {**SOCKET, "stop": 2.5}}}, "start.fit.stop: 2.5 is wider than the wall"),
    ({"start": {"fit": {"socket": 2, "stop": 1.5}}}, "start.fit.stop: leaves no bore"),
    ({"start": {"fit": {**SOCKET, "chamfer": 30}}}, "start.fit.chamfer: 30 is not shorter"),
    ({"start": {"fit": {**SOCKET, "chamfer": 2}}}, "start.fit.chamfer: 2 cuts through the wall"),
    ({"end": {"fit": {**SPIGOT, "depth": 17}}}, "end.fit.barbs: 3 × length 6 do not fit"),
    ({"end": {"fit": {"spigot": 4}}}, "wall: 2 leaves no bore in the spigot"),
    ({"end": {"fit": {**SPIGOT, "stop": 1}}}, "end.fit.stop: is for a socket"),
    ({"start": {"fit": {**SOCKET, "barbs": SPIGOT["barbs"]}}}, "start.fit.barbs: are for a"),
    ({"start": {"fit": {"socket": 3, "spigot": 3}}}, "start.fit: needs exactly one of"),
    ({"start": {"fit": {**SOCKET, "taper": 45}}}, "start.fit.taper: must be <= 30"),
    ({"start": {"fit": {**SOCKET, "depth": -1}}}, "start.fit.depth: must be >= 0"),
    ({"end": {"fit": {**SPIGOT, "barbs": {"count": 0, "height": 1, "length": 1}}}}, "barbs.count"),
    (
        {"end": {"fit": {**SPIGOT, "barbs": {"count": 3, "height": 12, "length": 3}}}},
        "end.fit.barbs.height: 12 is more than the length 3: a ridge rising steeper than 45°",
    ),
    ({"start": {"fit": {**SOCKET, "grip": 1}}}, "start.fit.grip: unknown key"),
    ({"min_wall": 0}, "min_wall: must be > 0"),
]


@pytest.mark.parametrize(("change", "message"), BAD, ids=[m for _, m in BAD])
def test_bad_fit_is_a_one_line_error_naming_the_field(change: dict, message: str) -> None:
    data = adapter(SOCKET, SPIGOT)
    for key, value in change.items():
        if isinstance(value, dict) and key in data:
            data[key] = {**data[key], **value}
        else:
            data[key] = value
    data = {k: v for k, v in data.items() if v is not None}
    with pytest.raises(SpecError) as raised:
        tubejoin.parse_spec(data)
    assert message in str(raised.value)
    assert "\n" not in str(raised.value)


def test_build_reports_printability_warns_and_strict_refuses(tmp_path: Path) -> None:
    spec = tmp_path / "adapter.yaml"
    spec.write_text(yaml.safe_dump(adapter(SOCKET, SPIGOT)))
    out = tmp_path / "adapter.stl"
    runner = CliRunner()
    result = runner.invoke(main, ["build", str(spec), "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert "thinnest wall 1 mm, overhang 90°" in result.output
    assert "warning" not in result.output
    result = runner.invoke(main, ["build", str(spec), "-o", str(out), "--overwrite", "--json"])
    printable = json.loads(result.stdout)["printability"]
    assert printable["thinnest_wall"] == pytest.approx(1.0, abs=1e-5)  # the lip: 2 − 1 chamfer
    assert printable["min_wall"] == 0.8
    assert printable["overhang"] == pytest.approx(90.0)
    result = runner.invoke(
        main, ["build", str(spec), "-o", str(out), "--overwrite", "--min-wall", "1.5"]
    )
    assert result.exit_code == 0
    assert "warning: adapter: thinnest wall 1 mm" in result.stderr
    strict = tmp_path / "strict.stl"
    result = runner.invoke(
        main, ["build", str(spec), "-o", str(strict), "--min-wall", "1.5", "--strict"]
    )
    assert result.exit_code == 1
    assert "is under min_wall 1.5 mm" in result.stderr
    assert not strict.exists()


def test_batch_reports_printability_warns_and_strict_refuses(tmp_path: Path) -> None:
    thin = tmp_path / "thin.yaml"  # the spec's own min_wall, over the 1 mm lip
    thin.write_text(yaml.safe_dump(adapter(SOCKET, SPIGOT, name="thin", min_wall=1.5)))
    plain = tmp_path / "plain.yaml"  # the default 0.8 mm, unless --min-wall
    plain.write_text(yaml.safe_dump(adapter(SOCKET, SPIGOT, name="plain")))
    runner = CliRunner()
    report = tmp_path / "report.json"
    args = ["batch", str(thin), str(plain), "-j", "1", "--report", str(report)]
    result = runner.invoke(main, [*args, "-o", str(tmp_path / "out")])
    assert result.exit_code == 0, result.output
    (line,) = result.stderr.splitlines()  # one warning, for the thin joint only
    assert line.startswith(f"thin ({thin}): warning: thinnest wall 1 mm at [")
    assert line.endswith("] is under min_wall 1.5 mm")
    entries = {e["name"]: e for e in json.loads(report.read_text())["joints"]}
    assert entries["thin"]["printability"]["min_wall"] == 1.5
    assert entries["thin"]["printability"]["thinnest_wall"] == pytest.approx(1.0, abs=1e-5)
    assert entries["thin"]["warnings"] == [result.stderr.split(": warning: ")[1].strip()]
    assert entries["plain"]["printability"]["min_wall"] == 0.8
    assert "warnings" not in entries["plain"]

    out = tmp_path / "strict"
    result = runner.invoke(main, [*args, "-o", str(out), "--min-wall", "1.2", "--strict"])
    assert result.exit_code == 1
    entries = {e["name"]: e for e in json.loads(report.read_text())["joints"]}
    assert {e["status"] for e in entries.values()} == {"failed"}
    assert "is under min_wall 1.2 mm" in entries["plain"]["message"]
    assert entries["plain"]["printability"]["min_wall"] == 1.2
    assert not list(out.iterdir())


def test_plain_build_reports_no_printability(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        main, ["build", str(SAMPLES / "elbow.yaml"), "-o", str(tmp_path / "e.stl"), "--json"]
    )
    assert "printability" not in json.loads(result.stdout)


def test_3mf_carries_the_part_name_and_units(tmp_path: Path) -> None:
    import zipfile

    out = tmp_path / "hose.3mf"
    result = CliRunner().invoke(
        main, ["build", str(SAMPLES / "hose-barb-19.yaml"), "-o", str(out)]
    )
    assert result.exit_code == 0, result.output
    model = zipfile.ZipFile(out).read("3D/3dmodel.model").decode()
    assert 'unit="millimeter"' in model
    assert 'name="hose-barb-19"' in model


def test_texture_runs_along_the_axis_through_the_sleeves() -> None:
    """A straight adapter's ``along`` in its sleeves and rings is the distance from the start
    mouth, z + depth (inside the transition it is the centre curve's, row by row)."""
    joint = tubejoin.build(tubejoin.parse_spec(adapter(SOCKET, SPIGOT)))
    texture = joint.texture
    assert len(texture.along) == len(joint.vertices)
    z = joint.vertices[:, 2]
    sleeves = (z <= 1e-9) | (z >= 40 - 1e-9)
    assert sleeves.sum() > len(z) / 3
    assert np.allclose(texture.along[sleeves], z[sleeves] + 25, atol=1e-9)
    for fmt in ("glb", "gltf", "obj", "ply", "3mf"):
        assert joint.encode(fmt)


def test_preview_section_cuts_away_half_through_the_axis(tmp_path: Path) -> None:
    from tubejoin.preview.section import cut_built

    joint = tubejoin.build(tubejoin.load_spec(SAMPLES / "hose-barb-19.yaml"))
    vertices, faces = cut_built(joint, "front")  # the front view looks from −y: y < 0 is cut
    assert vertices[:, 1].min() >= -1e-6
    half = manifold3d.Manifold(
        manifold3d.Mesh(
            vert_properties=vertices.astype(np.float32), tri_verts=faces.astype(np.uint32)
        )
    )
    assert half.volume() == pytest.approx(joint.report.volume / 2, rel=1e-6)
    out = tmp_path / "cut.png"
    command = ["preview", str(SAMPLES / "hose-barb-19.yaml"), "--section", "-o", str(out)]
    result = CliRunner().invoke(main, [*command, "--size", "64x48"])
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("sample", ["tee", "handrail"])
def test_preview_section_cuts_runs_and_fittings_through_their_first_port(sample: str) -> None:
    """A run given by a ``path`` (here a closed loop) stands on its first port (centre, travel
    tangent), as a fitting does on its first part's (both raised AttributeError): the cut keeps
    the half behind the plane, a closed solid smaller than the whole."""
    from tubejoin.mesh.printing import standing
    from tubejoin.preview.section import cut_built

    built = tubejoin.build(tubejoin.load_spec(SAMPLES / f"{sample}.yaml"))
    first = built.spec.parts[0] if sample == "tee" else built.spec
    origin, up = standing(built.spec)
    np.testing.assert_array_equal(origin, first.ports[0].center)
    np.testing.assert_array_equal(up, first.ports[0].tangent)
    vertices, faces = cut_built(built, "front")
    assert vertices[:, 1].min() >= -1e-6
    half = manifold3d.Manifold(
        manifold3d.Mesh(
            vert_properties=vertices.astype(np.float32), tri_verts=faces.astype(np.uint32)
        )
    )
    assert half.status() == manifold3d.Error.NoError
    assert 0.2 * built.report.volume < half.volume() < 0.9 * built.report.volume


def test_a_fit_on_one_end_keeps_the_other_ends_extend(tmp_path: Path) -> None:
    """A socket at the start and a plain end with ``extend: 10``: the plain end's sleeve is in the
    mesh (it reaches z = 70), in every format (the OBJ's texture layout counts its rows)."""
    spec = parse_spec(
        {
            "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "fit": {"socket": 35}},
            "end": {"center": [0, 0, 60], "direction": [0, 0, -1], "radius": 15, "extend": 10},
            "wall": 2,
            "segments": 32,
            "samples": 8,
        }
    )
    joint = tubejoin.build(spec)
    assert joint.report.passed, joint.report.failures
    stored = joint.vertices.astype(np.float32)
    assert float(stored[:, 2].max()) == pytest.approx(70.0, abs=1e-5)
    assert float(stored[:, 2].min()) == pytest.approx(-1.5 * 35, abs=1e-5)  # the socket's mouth
    for fmt in ("obj", "glb", "stl"):
        joint.export(tmp_path / f"joint.{fmt}")
    assert joint.report.volume == pytest.approx(joint.report.expected_volume, rel=1e-5)
