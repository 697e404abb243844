r"""The size and orientation of a preview: a scale bar in spec units and the world axes.

A preview is orthographic, so one screen unit is one spec unit everywhere in the picture, and
a bar of a round length :math:`\ell` (:func:`nice_length`) drawn in the band under the object
tells its size. A small triad beside it shows where the world's :math:`x`, :math:`y` and
:math:`z` point: each axis :math:`e_i` is drawn along its screen projection
:math:`(M e_i)_{xy}`, so an axis pointing at the viewer is a dot.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..typed import FloatArray

AXES_BAND = 0.1
"""Share of the height kept free at the bottom for the scale bar and the axes."""
BAR_SHARE = 0.25
"""The scale bar is the round length nearest to this share of the picture's width."""
AXIS_COLORS = {"x": "#c0392b", "y": "#1e8449", "z": "#1f5fa8"}
"""The colour of each world axis in the triad (red, green, blue)."""
BAR_COLOR = "#202020"


def nice_length(target: float) -> float:
    r"""The round length :math:`m \cdot 10^k`, :math:`m \in \{1, 2, 5\}`, nearest to ``target``
    on a log scale (``target > 0``): ``nice_length(37) == 50``, ``nice_length(13) == 10``."""
    if not math.isfinite(target) or target <= 0.0:
        raise ValueError(f"target must be a positive length, got {target!r}")
    exponent = math.floor(math.log10(target))
    candidates = [m * 10.0**k for k in (exponent, exponent + 1) for m in (1.0, 2.0, 5.0)]
    return min(candidates, key=lambda length: abs(math.log(length / target)))


def length_label(length: float, units: str | None) -> str:
    """``"20 mm"``, ``"0.5 in"``, ``"100"`` (no unit): the bar's label."""
    text = f"{length:g}"
    return f"{text} {units}" if units else text


def draw_scale(
    axes: Any,
    matrix: FloatArray,
    xlim: tuple[float, float],
    ylim: tuple[float, float],
    units: str | None,
) -> float:
    """Draw the scale bar and the axes triad in the bottom band of ``axes`` (data coordinates
    are screen coordinates, one per spec unit); return the bar's length.

    Parameters
    ----------
    axes : matplotlib Axes
    matrix : (3, 3) float
        The view (:func:`~.shading.view_matrix`).
    xlim, ylim : (2,) float
        The axes' limits.
    units : str or None
        The spec's unit, written after the length.
    """
    width, height = xlim[1] - xlim[0], ylim[1] - ylim[0]
    length = nice_length(BAR_SHARE * width)
    y = ylim[0] + 0.5 * AXES_BAND * height
    x1 = xlim[1] - 0.05 * width
    x0 = x1 - length
    tick = 0.012 * height
    bar = dict(color=BAR_COLOR, linewidth=1.6, solid_capstyle="butt")
    axes.plot([x0, x1], [y, y], **bar)
    axes.plot([x0, x0], [y - tick, y + tick], **bar)
    axes.plot([x1, x1], [y - tick, y + tick], **bar)
    axes.text(
        (x0 + x1) / 2.0,
        y + 1.5 * tick,
        length_label(length, units),
        ha="center",
        va="bottom",
        fontsize=9,
        color=BAR_COLOR,
    )
    origin = np.array([xlim[0] + 0.06 * width, y])
    reach = 0.32 * AXES_BAND * height
    for row, name in enumerate("xyz"):
        step = matrix[:2, row] * reach
        tip = origin + step
        axes.plot(*np.stack([origin, tip]).T, color=AXIS_COLORS[name], linewidth=1.8)
        # beyond the tip; beside the origin for an axis that points at the viewer
        seen = np.hypot(*step) > 0.2 * reach
        label = origin + (step * 1.35 if seen else np.array([0.3, -0.3]) * reach)
        axes.text(*label, name, ha="center", va="center", fontsize=8, color=AXIS_COLORS[name])
    return length
