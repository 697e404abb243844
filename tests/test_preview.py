"""Pictures: size, framing, shading, determinism, the construction overlay and the command."""

from __future__ import annotations

import io
import json
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from conftest import sample_data

import tubejoin
from tubejoin.cli import main
from tubejoin.geometry.bias import chord_lengths, slice_tangents
from tubejoin.geometry.frames import ring_points
from tubejoin.preview import (
    MAX_SPLINES,
    VIEWS,
    construction_overlay,
    encode_png,
    preview_png,
    render,
    render_joint,
    view_matrix,
)

pytest.importorskip("matplotlib")

SAMPLES = Path(__file__).resolve().parent.parent / "samples"
SIZE = (320, 240)
BACKGROUND = np.array([240, 240, 240])


@pytest.fixture(scope="module")
def elbow() -> tubejoin.Joint:
    return tubejoin.build(tubejoin.load_spec(SAMPLES / "elbow.yaml"))


@pytest.fixture(scope="module")
def picture(elbow: tubejoin.Joint) -> np.ndarray:
    return render_joint(elbow, size=SIZE)


def object_mask(image: np.ndarray) -> np.ndarray:
    """Pixels that differ from the background, ``(h, w)`` bool."""
    return np.abs(image[..., :3].astype(int) - BACKGROUND).max(axis=-1) > 6


def decode_png(data: bytes) -> np.ndarray:
    from matplotlib.image import imread

    return imread(io.BytesIO(data), format="png")


def test_render_has_the_requested_size(elbow: tubejoin.Joint) -> None:
    for width, height in [SIZE, (200, 300), (333, 97)]:
        image = render_joint(elbow, size=(width, height))
        assert image.shape == (height, width, 4)
        assert image.dtype == np.uint8
        assert decode_png(encode_png(image)).shape[:2] == (height, width)


def test_render_is_not_blank(picture: np.ndarray) -> None:
    assert picture[..., :3].std() > 20


def test_object_fills_a_sensible_share(picture: np.ndarray) -> None:
    mask = object_mask(picture)
    assert 0.25 < mask.mean() < 0.95
    rows, cols = np.nonzero(mask)
    height, width = mask.shape
    assert rows.min() > 0 and cols.min() > 0  # framed, not cut off
    assert rows.max() < height - 1 and cols.max() < width - 1
    span = max((rows.max() - rows.min()) / height, (cols.max() - cols.min()) / width)
    assert 0.8 < span < 0.95


def test_shading_varies(picture: np.ndarray) -> None:
    mask = object_mask(picture)
    grey = picture[..., :3].astype(int).sum(axis=-1)[mask]
    assert len(np.unique(grey)) > 40
    assert np.percentile(grey, 95) - np.percentile(grey, 5) > 90


def test_same_input_gives_the_same_bytes(elbow: tubejoin.Joint) -> None:
    first = preview_png(elbow, size=SIZE, view="front")
    again = preview_png(tubejoin.build(elbow.spec), size=SIZE, view="front")
    assert first == again
    assert first.startswith(b"\x89PNG")
    assert b"tIME" not in first and b"Software" not in first


def test_every_view_renders_differently(elbow: tubejoin.Joint) -> None:
    pictures = {view: render_joint(elbow, size=SIZE, view=view) for view in VIEWS}
    for image in pictures.values():
        assert 0.1 < object_mask(image).mean() < 0.95
    assert len({image.tobytes() for image in pictures.values()}) == len(VIEWS)


@pytest.mark.parametrize("view", sorted(VIEWS))
def test_view_matrices_are_rotations(view: str) -> None:
    matrix = view_matrix(view)
    np.testing.assert_allclose(matrix @ matrix.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(matrix) == pytest.approx(1.0)


def test_bad_arguments_are_refused(elbow: tubejoin.Joint) -> None:
    with pytest.raises(ValueError, match="unknown view 'back'"):
        render(elbow.vertices, elbow.faces, view="back")
    with pytest.raises(ValueError, match="at least 16×16"):
        render(elbow.vertices, elbow.faces, size=(8, 200))
    with pytest.raises(ValueError, match="non-empty"):
        render(elbow.vertices, np.zeros((0, 3), dtype=int))


def test_render_leaves_its_inputs_untouched(elbow: tubejoin.Joint) -> None:
    vertices, faces = elbow.vertices.copy(), elbow.faces.copy()
    vertices.setflags(write=False)
    faces.setflags(write=False)
    render(vertices, faces, size=SIZE)
    np.testing.assert_array_equal(vertices, elbow.vertices)
    np.testing.assert_array_equal(faces, elbow.faces)


def coloured(image: np.ndarray) -> int:
    """Pixels greener or redder than blue: never on the blue-grey surface."""
    r, g, b = (image[..., i].astype(int) for i in range(3))
    return int(np.count_nonzero((g > b + 12) | (r > b + 12)))


def end_rings(frame, radius: float, segments: int) -> tuple[np.ndarray, np.ndarray]:
    """A joint's start and end circle rings of ``radius``, placed on its frame."""
    return (
        ring_points(frame.start_center, frame.start_tangent, frame.start_seam, radius, segments),
        ring_points(frame.end_center, frame.end_tangent, frame.end_seam, radius, segments),
    )


def test_show_splines_adds_coloured_pixels(elbow: tubejoin.Joint, picture: np.ndarray) -> None:
    assert coloured(picture) == 0
    overlaid = render_joint(elbow, size=SIZE, show_splines=True)
    assert overlaid.shape == picture.shape
    assert coloured(overlaid) > 300


def test_overlay_follows_the_bias_rule(elbow: tubejoin.Joint) -> None:
    overlay = construction_overlay(elbow)
    assert 2 <= len(overlay.curves) <= MAX_SPLINES
    assert len(overlay.loops) == 2 and len(overlay.dashed) == 1
    start, end = end_rings(elbow.frame, 10.0, elbow.spec.segments)
    step = elbow.spec.segments // len(overlay.curves)
    # linear: every slice's bias is its own length, and its spline runs from A_k to B_k
    chords = chord_lengths(start[::step], end[::step])
    np.testing.assert_allclose(overlay.curve_values, chords)
    for curve, a, b in zip(overlay.curves, start[::step], end[::step], strict=True):
        np.testing.assert_allclose(curve[[0, -1]], [a, b], atol=1e-9)


def test_overlay_arrows_are_the_tangents() -> None:
    joint = tubejoin.build(tubejoin.load_spec(SAMPLES / "paper-exponential.yaml"))
    frame = joint.frame
    overlay = construction_overlay(joint)
    start, end = end_rings(frame, 10.0, 16)
    m0, m1 = slice_tangents(
        "exponential", start, end, frame.start_tangent, frame.end_tangent, frame.bias.params
    )
    np.testing.assert_allclose(overlay.arrow_vectors * 3.0, np.vstack([m0, m1]))
    np.testing.assert_allclose(overlay.arrow_tails[:16], start)
    np.testing.assert_allclose(overlay.arrow_tails[16:] + overlay.arrow_vectors[16:], end)
    low, high = overlay.value_range()
    assert high > 2 * low  # the exponential rule spreads the biases apart


def test_hollow_joint_shows_its_bore() -> None:
    joint = tubejoin.build(tubejoin.load_spec(SAMPLES / "hollow-elbow.yaml"))
    image = render_joint(joint, size=SIZE)
    assert 0.25 < object_mask(image).mean() < 0.95


# --- the command -------------------------------------------------------------------------------


def run(*args: str) -> object:
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


def test_cli_writes_the_png(tmp_path: Path) -> None:
    target = tmp_path / "elbow.png"
    args = [str(SAMPLES / "elbow.yaml"), "-o", str(target), "--size", "320x240"]
    result = run("preview", *args, "--view", "side")
    assert result.exit_code == 0, result.output
    assert "320×240 side view" in result.output
    assert decode_png(target.read_bytes()).shape[:2] == (240, 320)

    result = run("preview", *args)
    assert result.exit_code == 2
    assert "exists (use --overwrite to replace it)" in result.output
    result = run("preview", *args, "--overwrite", "--show-splines")
    assert result.exit_code == 0, result.output


def test_cli_default_output_is_the_spec_name(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    result = run("preview", str(SAMPLES / "reducer.yaml"), "--size", "64x48")
    assert result.exit_code == 0, result.output
    assert (tmp_path / "reducer.png").exists()


def test_cli_renders_a_mesh_file(tmp_path: Path, elbow: tubejoin.Joint) -> None:
    mesh = elbow.export(tmp_path / "elbow.glb")
    target = tmp_path / "from-mesh.png"
    result = run("preview", mesh, "-o", str(target), "--size", "320x240")
    assert result.exit_code == 0, result.output
    assert 0.25 < object_mask(decode_png(target.read_bytes()) * 255).mean() < 0.95

    result = run("preview", mesh, "-o", str(tmp_path / "x.png"), "--show-splines")
    assert result.exit_code == 2
    assert "elbow.glb: the mesh is closed (no boundary loops): nothing to bridge" in result.output
    assert not (tmp_path / "x.png").exists()


def test_a_gltf_in_metres_y_up_is_drawn_the_way_its_spec_is(
    tmp_path: Path, elbow: tubejoin.Joint
) -> None:
    # the default GLB carries a root node turning +Z up into glTF's +Y up: the picture must
    # be the one of the STL (the spec's own numbers), not the elbow tipped over
    masks = []
    for name in ("elbow.stl", "elbow.glb"):
        target = tmp_path / f"{name}.png"
        mesh = elbow.export(tmp_path / name)
        args = ["-o", str(target), "--size", "160x120", "--view", "front", "--no-scale"]
        result = run("preview", mesh, *args)  # the bars differ: 20 mm, 0.02 m
        assert result.exit_code == 0, result.output
        masks.append(object_mask(decode_png(target.read_bytes()) * 255))
    assert (masks[0] == masks[1]).mean() > 0.99


def test_cli_draws_a_bridge_over_the_open_mesh(tmp_path: Path) -> None:
    stubs = str(SAMPLES / "stubs.ply")
    plain, drawn = tmp_path / "plain.png", tmp_path / "drawn.png"
    assert run("preview", stubs, "-o", str(plain), "--size", "320x240").exit_code == 0
    result = run("preview", stubs, "-o", str(drawn), "--size", "320x240", "--show-splines")
    assert result.exit_code == 0, result.output
    before = decode_png(plain.read_bytes())[..., :3].astype(float)
    after = decode_png(drawn.read_bytes())[..., :3].astype(float)
    # the splines run through the empty space between the stubs: new coloured pixels there
    coloured = (after.max(axis=2) - after.min(axis=2)) > 0.3
    was_coloured = (before.max(axis=2) - before.min(axis=2)) > 0.3
    assert (coloured & ~was_coloured).sum() > 200
    result = run("preview", stubs, "-o", str(tmp_path / "x.png"), "--loops", "0,1")
    assert result.exit_code == 2 and "--loops goes with --show-splines" in result.output


def test_cli_refuses_bad_input(tmp_path: Path) -> None:
    spec = tmp_path / "bad.yaml"
    spec.write_text("name: bad\nstart: {center: [0, 0, 0]}\n")
    result = run("preview", str(spec), "-o", str(tmp_path / "bad.png"))
    assert result.exit_code == 2
    assert result.output.startswith("tubejoin: error:")
    garbage = tmp_path / "garbage.stl"
    garbage.write_bytes(b"not a mesh")
    result = run("preview", str(garbage), "-o", str(tmp_path / "garbage.png"))
    assert result.exit_code == 2
    assert "garbage.stl" in result.output
    result = run("preview", str(SAMPLES / "elbow.yaml"), "--size", "big")
    assert result.exit_code == 2
    assert "WIDTHxHEIGHT" in result.output
    assert not list(tmp_path.glob("*.png"))


def test_cli_without_matplotlib(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    result = run("preview", str(SAMPLES / "elbow.yaml"), "-o", str(tmp_path / "e.png"))
    assert result.exit_code == 2
    assert result.output.strip() == (
        "tubejoin: error: preview needs matplotlib: pip install 'tubejoin[preview]'"
    )
    assert not (tmp_path / "e.png").exists()


def test_batch_preview_writes_a_picture_beside_each_output(tmp_path: Path) -> None:
    from tubejoin.mesh.build import build
    from tubejoin.preview import preview_png
    from tubejoin.spec import load_spec

    out = tmp_path / "out"
    args = ["batch", str(SAMPLES / "reducer.yaml"), "-o", str(out), "-j", "1", "--preview"]
    result = CliRunner().invoke(main, [*args, "--format", "stl,glb"])
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in out.iterdir()) == ["reducer.glb", "reducer.png", "reducer.stl"]
    expected = preview_png(build(load_spec(SAMPLES / "reducer.yaml")))
    assert (out / "reducer.png").read_bytes() == expected
    # the picture is an output like the others: resumed, skipped when present
    (out / "reducer.png").unlink()
    result = CliRunner().invoke(main, [*args, "--format", "stl,glb", "--json"])
    assert json.loads(result.stdout)["joints"][0]["message"] == (
        "wrote reducer.png; kept existing reducer.stl, reducer.glb"
    )


def test_batch_preview_without_matplotlib_is_a_usage_error(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    out = tmp_path / "out"
    args = ["batch", str(SAMPLES / "reducer.yaml"), "-o", str(out), "--preview"]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 2
    assert "preview needs matplotlib: pip install 'tubejoin[preview]'" in result.output
    assert not out.exists()


def test_preview_writes_only_png(tmp_path: Path) -> None:
    out = tmp_path / "e.jpg"
    result = CliRunner().invoke(main, ["preview", str(SAMPLES / "elbow.yaml"), "-o", str(out)])
    assert result.exit_code == 2 and "pictures are written as .png" in result.output
    assert not out.exists()


def test_construction_behind_the_surface_is_found_for_dimming() -> None:
    from tubejoin.preview import hidden_points

    # one triangle in the plane z = 0 (screen coordinates; larger z is nearer the viewer)
    triangle = np.array([[[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 4.0, 0.0]]])
    points = np.array(
        [
            [1.0, 1.0, -1.0],  # behind the triangle
            [1.0, 1.0, 1.0],  # in front of it
            [3.0, 3.0, -1.0],  # behind its plane but beside it
            [1.0, 1.0, -1e-9],  # on it (within the margin): visible
        ]
    )
    assert hidden_points(points, triangle).tolist() == [True, False, False, False]


def test_a_bridged_mesh_draws_its_tubes_construction(tmp_path) -> None:
    from tubejoin.exchange.load import load_mesh
    from tubejoin.mesh.bridge import bridge
    from tubejoin.preview import built_overlay

    vertices, faces = load_mesh(SAMPLES / "stubs.ply", keep_order=True)
    bridged = bridge(vertices, faces)
    overlay = built_overlay(bridged)
    assert len(overlay.loops) == 2 * len(bridged.tubes)  # each tube's two end loops
    assert overlay.curves


def test_a_blended_fitting_draws_its_fillet_slices() -> None:
    """--show-splines on a blended tee: beyond each part's construction, evenly chosen fillet
    slices coloured by the radius of the circle through each one's ends and middle (the ball's,
    3, to the cubic's arc error), and the two contact curves; the sharp tee draws none."""
    from tubejoin.preview import built_overlay

    data = sample_data("tee-blended")
    blended = tubejoin.build(tubejoin.parse_spec(data))
    sharp = tubejoin.build(tubejoin.parse_spec({**data, "blend": 0}))
    (fillet,) = blended.fillets
    drawn, plain = built_overlay(blended), built_overlay(sharp)
    assert sharp.fillets == ()
    extra = len(drawn.curves) - len(plain.curves)
    assert 24 <= extra <= 48  # evenly round the crease
    radii = drawn.curve_values[len(plain.curves) :]
    np.testing.assert_allclose(radii, 3.0, rtol=1e-3)
    assert len(drawn.loops) == len(plain.loops) + 2
    np.testing.assert_array_equal(drawn.loops[-2], fillet[:, 0])
    np.testing.assert_array_equal(drawn.loops[-1], fillet[:, -1])


def test_an_equal_tees_fillet_pieces_draw_their_contact_curves_open() -> None:
    """An equal tee's fillet is two pieces ending where the tubes touch: each contact curve is
    drawn out and back along itself, never closed by a chord across the main tube."""
    from tubejoin.preview import built_overlay

    data = sample_data("tee-blended")
    data["parts"][1]["start"]["radius"] = 10
    blended = tubejoin.build(tubejoin.parse_spec(data))
    assert blended.fillets_closed == (False, False)
    drawn = built_overlay(blended)
    for fillet, loops in zip(blended.fillets, (drawn.loops[-4:-2], drawn.loops[-2:]), strict=True):
        for contact, loop in zip((fillet[:, 0], fillet[:, -1]), loops, strict=True):
            np.testing.assert_array_equal(loop, np.concatenate([contact, contact[::-1]]))
