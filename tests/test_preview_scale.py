"""The preview's scale bar and axes (issue 21): a round length in spec units, measured against
the picture of a tube of known length, and the axes in their colours."""

from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import tubejoin
from tubejoin.cli import main
from tubejoin.preview import render_joint
from tubejoin.preview.axes import AXES_BAND, nice_length

pytest.importorskip("matplotlib")

LENGTH = 40.0
SIZE = (640, 480)
BACKGROUND = np.array([240, 240, 240])
TUBE = f"""\
name: straight
units: mm
segments: 24
samples: 6
start: {{center: [0, 0, 0], direction: [0, 0, 1], radius: 5}}
end: {{center: [0, 0, {LENGTH}], direction: [0, 0, -1], radius: 5}}
"""


@pytest.fixture(scope="module")
def tube(tmp_path_factory: pytest.TempPathFactory) -> tubejoin.Joint:
    path = tmp_path_factory.mktemp("scale") / "straight.yaml"
    path.write_text(TUBE)
    return tubejoin.build(tubejoin.load_spec(path))


def longest_dark_run(image: np.ndarray) -> int:
    """The longest horizontal run of near-black pixels on any row."""
    dark = image[..., :3].astype(int).max(axis=-1) < 80
    best = 0
    for row in dark:  # a few hundred rows of a test picture
        edges = np.flatnonzero(np.diff(np.concatenate([[0], row.astype(int), [0]])))
        if len(edges):
            best = max(best, int((edges[1::2] - edges[::2]).max()))
    return best


def test_nice_lengths_are_one_two_five_times_a_power_of_ten() -> None:
    assert [nice_length(t) for t in (1, 1.4, 1.5, 3, 3.3, 7, 8, 13, 37, 0.04)] == [
        1,
        1,
        2,
        2,
        5,
        5,
        10,
        10,
        50,
        0.05,
    ]
    with pytest.raises(ValueError, match="positive length"):
        nice_length(0)


def test_the_scale_bar_measures_the_tube(tube: tubejoin.Joint) -> None:
    image = render_joint(tube, size=SIZE, view="front", scale=True)
    height = SIZE[1]
    band = round(height * (1 - AXES_BAND))
    body = np.abs(image[:band, :, :3].astype(int) - BACKGROUND).max(axis=-1) > 6
    rows = np.flatnonzero(body.any(axis=1))
    pixels_per_mm = (rows.max() - rows.min() + 1) / LENGTH  # the tube is 40 mm tall on screen
    # the tube, centred, stays above the band: the band's middle is background
    middle = image[band:, int(0.35 * SIZE[0]) : int(0.65 * SIZE[0]), :3].astype(int)
    assert np.abs(middle - BACKGROUND).max() <= 6
    bar_mm = longest_dark_run(image[band:]) / pixels_per_mm
    round_mm = 10 ** math.floor(math.log10(bar_mm))
    mantissa = bar_mm / round_mm
    assert min(abs(mantissa - m) / m for m in (1, 2, 5, 10)) < 0.04, bar_mm
    assert 0.12 * SIZE[0] < longest_dark_run(image[band:]) < 0.45 * SIZE[0]


def test_the_axes_are_drawn_in_their_colours(tube: tubejoin.Joint) -> None:
    plain = render_joint(tube, size=SIZE, view="iso")
    drawn = render_joint(tube, size=SIZE, view="iso", scale=True)
    corner = drawn[-int(SIZE[1] * AXES_BAND) :, : SIZE[0] // 4, :3].astype(int)
    red = (corner[..., 0] > corner[..., 2] + 60).sum()
    green = (corner[..., 1] > corner[..., 0] + 40).sum()
    blue = (corner[..., 2] > corner[..., 0] + 60).sum()
    assert min(red, green, blue) > 10
    corner = plain[-int(SIZE[1] * AXES_BAND) :, : SIZE[0] // 4, :3].astype(int)
    assert np.abs(corner - BACKGROUND).max() <= 6


def test_preview_draws_the_scale_unless_told_not_to(tmp_path: Path) -> None:
    from matplotlib.image import imread

    spec = tmp_path / "straight.yaml"
    spec.write_text(TUBE)
    runs = {}
    for extra in ([], ["--no-scale"]):
        target = tmp_path / f"p{len(extra)}.png"
        args = ["preview", str(spec), "-o", str(target), "--size", "320x240", *extra]
        result = CliRunner().invoke(main, args)
        assert result.exit_code == 0, result.output
        image = (imread(io.BytesIO(target.read_bytes())) * 255).astype(np.uint8)
        runs[bool(extra)] = longest_dark_run(image[-24:, 192:])  # right of the tall tube
    assert runs[False] > 40 and runs[True] == 0
