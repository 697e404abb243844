r"""Shaded pictures of a joint, optionally with its construction drawn over it.

The mesh is projected orthographically with a fixed view matrix, back faces are culled and the
rest are drawn far-to-near (painter's order) as Gouraud-shaded 2D triangles (matplotlib's
``tripcolor``) on an Agg canvas, each corner lit from its crease-aware normal under a headlight
and a key light. No 3D axes, no global pyplot state: the same input gives the same pixels and,
through :func:`encode_png`, the same bytes.

matplotlib is an optional dependency (``pip install 'tubejoin[preview]'``); it is imported only
when a picture is drawn.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import TubejoinError
from ..typed import FloatArray
from .axes import AXES_BAND, draw_scale
from .hidden import visible_runs
from .overlays import Overlay, built_overlay
from .shading import MESH_COLOR, corner_normals, face_normals, lighting, project, view_matrix

if TYPE_CHECKING:
    from ..mesh.joint import Joint
    from ..mesh.parts import Assembly
    from ..mesh.run import Run

Image = NDArray[np.uint8]
"""An ``(height, width, 4)`` RGBA picture."""

DPI = 100
"""Fixed resolution of the canvas; sizes are given in pixels."""
BACKGROUND = "#f0f0f0"
FILL = 0.88
"""Share of the image's limiting dimension that the framed object spans."""
WASH = 0.45
"""Under an overlay the surface keeps this share of its darkness."""
COLORMAP = "viridis"
COLORBAR_BAND = 0.12
"""Share of the width kept free on the right for an overlay's colour bar."""
TITLE_BAND = 0.1
"""Share of the height kept free at the top for a title."""
HIDDEN_ALPHA = 0.2
"""Opacity of construction lines behind the surface (those in front are opaque)."""


class PreviewUnavailable(TubejoinError, ImportError):
    """matplotlib is not installed (exit code 2: the command cannot be used as installed)."""

    exit_code = 2
    message = "preview needs matplotlib: pip install 'tubejoin[preview]'"

    def __init__(self) -> None:
        super().__init__(self.message)


def require_matplotlib() -> Any:
    """The ``matplotlib`` module.

    Raises
    ------
    PreviewUnavailable
        When it is not installed.
    """
    try:
        import matplotlib
    except ImportError:
        raise PreviewUnavailable() from None
    return matplotlib


def _frame_limits(
    points: FloatArray,
    width: int,
    height: int,
    *,
    fill: float = FILL,
    right: float = 0.0,
    top: float = 0.0,
    bottom: float = 0.0,
) -> tuple[tuple[float, float], tuple[float, float]]:
    """Axis limits, at equal aspect, that centre 2D ``points`` ``(k, 2)`` in the image less a
    band of ``right`` of its width and ``top`` and ``bottom`` of its height, spanning ``fill``
    of that box's limiting dimension."""
    low, high = points.min(axis=0), points.max(axis=0)
    center = (low + high) / 2.0
    extent = np.maximum(high - low, 1e-9)
    box_width, box_height = width * (1.0 - right), height * (1.0 - top - bottom)
    half_x = max(extent[0], extent[1] * box_width / box_height) / (2.0 * fill)
    half_y = half_x * box_height / box_width
    x0, y0 = center[0] - half_x, center[1] - half_y
    span_y = 2.0 * half_y / (1.0 - top - bottom)
    y0 -= span_y * bottom
    return (x0, x0 + 2.0 * half_x / (1.0 - right)), (y0, y0 + span_y)


def render(
    vertices: ArrayLike,
    faces: ArrayLike,
    *,
    size: tuple[int, int] = (1024, 768),
    view: str = "iso",
    overlay: Overlay | None = None,
    title: str | None = None,
    color: tuple[float, float, float] = MESH_COLOR,
    scale: bool = False,
    units: str | None = None,
) -> Image:
    """A shaded picture of a triangle mesh.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
        Outward-wound triangles; faces turned away from the viewer are not drawn.
    size : (width, height) int
        In pixels.
    view : str
        A key of :data:`VIEWS`.
    overlay : Overlay, optional
        Drawn over the mesh, which is then shown lighter; its values get a colour bar.
    title : str, optional
        A line of text in the top left corner.
    color : (3,) float
        The surface's base RGB colour in ``[0, 1]``.
    scale : bool
        Draw a scale bar and the world axes in a band under the object
        (:func:`~.axes.draw_scale`).
    units : str, optional
        The coordinates' unit, written on the scale bar.

    Returns
    -------
    (height, width, 4) uint8
        RGBA pixels.

    Raises
    ------
    ValueError
        For an unknown view, a size below 16 pixels or a mesh without faces.
    PreviewUnavailable
        When matplotlib is not installed.
    """
    width, height = (int(s) for s in size)
    if width < 16 or height < 16:
        raise ValueError(f"size must be at least 16×16 pixels, got {width}×{height}")
    matrix = view_matrix(view)
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    if faces.ndim != 2 or faces.shape[1] != 3 or len(faces) == 0:
        raise ValueError(f"faces must be a non-empty (m, 3) array, got shape {faces.shape}")
    require_matplotlib()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    screen = vertices @ matrix.T
    facing = face_normals(vertices, faces) @ matrix[2] > 0.0
    visible = faces[facing]
    order = np.argsort(screen[visible, 2].mean(axis=1), kind="stable")  # far first
    visible = visible[order]
    corners = lighting(corner_normals(vertices, faces)[facing][order], matrix)

    framed = screen[:, :2]
    if overlay is not None:
        framed = np.vstack([framed, project(overlay.points(), matrix)])
    figure = Figure(figsize=(width / DPI, height / DPI), dpi=DPI, facecolor=BACKGROUND)
    canvas = FigureCanvasAgg(figure)
    axes = figure.add_axes((0.0, 0.0, 1.0, 1.0))
    axes.set_axis_off()
    axes.set_facecolor(BACKGROUND)
    xlim, ylim = _frame_limits(
        framed,
        width,
        height,
        right=0.0 if overlay is None else COLORBAR_BAND,
        top=0.0 if not title else TITLE_BAND,
        bottom=AXES_BAND if scale else 0.0,
    )
    axes.set_xlim(*xlim)
    axes.set_ylim(*ylim)
    ramp = _ramp(color, WASH if overlay is not None else 1.0)
    flat = screen[visible][:, :, :2].reshape(-1, 2)
    axes.tripcolor(
        flat[:, 0],
        flat[:, 1],
        np.arange(len(flat)).reshape(-1, 3),
        corners.reshape(-1),
        shading="gouraud",
        cmap=ramp,
        vmin=0.0,
        vmax=1.0,
        rasterized=False,
    )
    if overlay is not None:
        _draw_overlay(figure, axes, overlay, matrix, screen[visible])
    if scale:
        draw_scale(axes, matrix, xlim, ylim, units)
    if title:
        axes.text(
            0.02,
            0.97,
            title,
            transform=axes.transAxes,
            ha="left",
            va="top",
            fontsize=11,
            color="#333333",
        )
    canvas.draw()
    image = np.asarray(canvas.buffer_rgba()).copy()
    return _fit(image, width, height)


def _ramp(color: tuple[float, float, float], wash: float) -> Any:
    """A colour map from black to ``color`` at intensity 1, washed toward white by ``1 − wash``."""
    from matplotlib.colors import LinearSegmentedColormap

    level = np.linspace(0.0, 1.0, 256)[:, None]
    rgb = np.clip(level * np.asarray(color)[None, :], 0.0, 1.0)
    return LinearSegmentedColormap.from_list("shade", 1.0 - wash * (1.0 - rgb))


def _add_lines(
    axes: Any,
    polylines: Sequence[FloatArray],
    matrix: FloatArray,
    triangles: FloatArray,
    colors: Any,
    **style: Any,
) -> None:
    """``polylines`` drawn opaque in front of the surface and faint behind it."""
    from matplotlib.collections import LineCollection
    from matplotlib.colors import to_rgba_array

    runs, hidden, owner = visible_runs(polylines, matrix, triangles)
    rgba = to_rgba_array(colors)
    rgba = rgba[owner] if len(rgba) > 1 else np.repeat(rgba, len(owner), axis=0)
    rgba[hidden, 3] *= HIDDEN_ALPHA
    axes.add_collection(LineCollection(runs, colors=rgba, **style))


def _draw_overlay(
    figure: Any, axes: Any, overlay: Overlay, matrix: FloatArray, triangles: FloatArray
) -> None:
    """Draw ``overlay`` on ``axes`` (lines behind the surface faint, see
    :func:`~.hidden.hidden_points`; ``triangles`` are the front-facing ones, ``(t, 3, 3)`` on
    screen) and its colour bar on ``figure``."""
    from matplotlib import colormaps
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    norm = Normalize(*overlay.value_range())
    cmap = colormaps[COLORMAP]
    if overlay.curves:
        colors = cmap(norm(overlay.curve_values))
        _add_lines(axes, overlay.curves, matrix, triangles, colors, linewidths=1.3)
    dark = "#202020"
    if overlay.loops:
        closed = [np.vstack([loop, loop[:1]]) for loop in overlay.loops]
        _add_lines(axes, closed, matrix, triangles, dark, linewidths=1.6)
    if overlay.dashed:
        _add_lines(
            axes,
            overlay.dashed,
            matrix,
            triangles,
            dark,
            linewidths=1.0,
            linestyles=(0, (6, 3)),
        )
    if len(overlay.arrow_tails):
        tails = project(overlay.arrow_tails, matrix)
        vectors = project(overlay.arrow_vectors, matrix)
        axes.quiver(
            tails[:, 0],
            tails[:, 1],
            vectors[:, 0],
            vectors[:, 1],
            overlay.arrow_values,
            cmap=cmap,
            norm=norm,
            angles="xy",
            scale_units="xy",
            scale=1.0,
            width=0.0025,
            headwidth=3.5,
            headlength=4.5,
            headaxislength=4.0,
            edgecolor=dark,
            linewidth=0.3,
        )
    bar = figure.add_axes((0.92, 0.18, 0.018, 0.64))
    colorbar = figure.colorbar(ScalarMappable(norm=norm, cmap=cmap), cax=bar)
    colorbar.set_label(overlay.label, fontsize=8)
    colorbar.ax.tick_params(labelsize=7)


def _fit(image: Image, width: int, height: int) -> Image:
    """Crop or pad (with the background) ``image`` to exactly ``height × width``."""
    from matplotlib.colors import to_rgba

    out = np.empty((height, width, 4), dtype=np.uint8)
    out[:] = np.round(np.asarray(to_rgba(BACKGROUND)) * 255).astype(np.uint8)
    h, w = min(height, image.shape[0]), min(width, image.shape[1])
    out[:h, :w] = image[:h, :w]
    return out


def encode_png(image: Image) -> bytes:
    """PNG bytes of an RGBA ``image`` ``(h, w, 4)`` uint8, without time or software metadata,
    so equal pixels give equal bytes.

    Parameters
    ----------
    image : (h, w, 4) uint8
        An RGBA picture (:func:`render`).
    """
    require_matplotlib()
    from matplotlib.image import imsave

    buffer = io.BytesIO()
    imsave(buffer, image, format="png", metadata={"Software": None})
    return buffer.getvalue()


def render_joint(
    joint: Joint | Run | Assembly,
    *,
    size: tuple[int, int] = (1024, 768),
    view: str = "iso",
    show_splines: bool = False,
    title: str | None = None,
    scale: bool = False,
) -> Image:
    """:func:`render` of a built joint, run or fitting, with its construction
    (:func:`built_overlay`) if ``show_splines`` and a scale bar in its spec's units if
    ``scale``.

    Parameters
    ----------
    joint : Joint, Run or Assembly
        The built joint.
    size : (int, int)
        Width and height in pixels.
    view : str
        A key of :data:`VIEWS`.
    show_splines : bool
        Draw the construction (:func:`built_overlay`) over the mesh.
    title : str or None
        A line of text at the top.
    scale : bool
        Draw a scale bar in the spec's units and the x, y, z axes under the object.

    Returns
    -------
    (height, width, 4) uint8
    """
    overlay = built_overlay(joint) if show_splines else None
    units = getattr(joint.spec, "units", None)
    return render(
        joint.vertices,
        joint.faces,
        size=size,
        view=view,
        overlay=overlay,
        title=title,
        scale=scale,
        units=units,
    )


def preview_png(
    joint: Joint | Run | Assembly,
    *,
    size: tuple[int, int] = (1024, 768),
    view: str = "iso",
    show_splines: bool = False,
) -> bytes:
    """PNG bytes of :func:`render_joint`; what a batch run writes beside each output.

    Parameters
    ----------
    joint, size, view, show_splines
        As for :func:`render_joint`.
    """
    return encode_png(render_joint(joint, size=size, view=view, show_splines=show_splines))
