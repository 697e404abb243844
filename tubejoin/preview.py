r"""Shaded pictures of a joint, optionally with its construction drawn over it.

The mesh is projected orthographically with a fixed view matrix, back faces are culled and the
rest are drawn far-to-near (painter's order) as Gouraud-shaded 2D triangles (matplotlib's
``tripcolor``) on an Agg canvas, each corner lit from its crease-aware normal under a headlight
and a key light. No 3D axes, no global pyplot state: the same input gives the same pixels and,
through :func:`encode_png`, the same bytes.

The intensity at a corner, interpolated across its face, is

.. math:: I = a + k_h \max(0, n \cdot v) + k_k \max(0, n \cdot \ell)
          + k_s \max(0, n \cdot h)^{p},

with :math:`v` the view direction (toward the viewer), :math:`\ell` the key light (upper left,
in front), :math:`h` the key light's half vector and :math:`n` the corner's normal: the area
weighted vertex normal where it is within :data:`CREASE_DEGREES` of the face normal, else the face
normal (so caps and rims stay flat and walls look smooth).

matplotlib is an optional dependency (``pip install 'tubejoin[preview]'``); it is imported only
when a picture is drawn.
"""

from __future__ import annotations

import io
import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import TubejoinError
from .geometry.hermite import normalize
from .typed import BoolArray, FloatArray, IntArray

if TYPE_CHECKING:
    from .mesh.bridge import Tube
    from .mesh.joint import Joint
    from .mesh.parts import Assembly
    from .mesh.rings import JointFrame
    from .mesh.run import Run

Image = NDArray[np.uint8]
"""An ``(height, width, 4)`` RGBA picture."""

DPI = 100
"""Fixed resolution of the canvas; sizes are given in pixels."""
BACKGROUND = "#f0f0f0"
MESH_COLOR = (0.55, 0.66, 0.80)
"""Base colour of the surface (a light steel blue), lit by :func:`shade`."""
FILL = 0.88
"""Share of the image's limiting dimension that the framed object spans."""
CREASE_DEGREES = 35.0
"""Corners whose smoothed normal is further than this from the face normal are shaded flat."""
WASH = 0.45
"""Under an overlay the surface keeps this share of its darkness."""
COLORMAP = "viridis"
COLORBAR_BAND = 0.12
"""Share of the width kept free on the right for an overlay's colour bar."""
TITLE_BAND = 0.1
"""Share of the height kept free at the top for a title."""
MAX_SPLINES = 24
"""At most this many slice splines are drawn by :func:`construction_overlay`."""
_SHADING = {"ambient": 0.22, "head": 0.48, "key": 0.38, "specular": 0.18, "shininess": 24.0}

VIEWS: dict[str, tuple[tuple[float, float, float], tuple[float, float, float]]] = {
    "iso": ((1.0, -1.0, 1.0), (0.0, 0.0, 1.0)),
    "front": ((0.0, -1.0, 0.0), (0.0, 0.0, 1.0)),
    "side": ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
    "top": ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0)),
}
"""View name → (direction toward the viewer, world up hint). ``+z`` is up except from the top."""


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


@dataclass(frozen=True)
class Overlay:
    """Construction drawn over the shaded mesh, in world coordinates.

    Attributes
    ----------
    curves : sequence of (p, 3) float
        Open polylines coloured by ``curve_values`` (the slice splines).
    curve_values : (len(curves),) float
    loops : sequence of (q, 3) float
        Closed polylines drawn dark (the end rings).
    dashed : sequence of (r, 3) float
        Open polylines drawn dark and dashed (the centre curve).
    arrow_tails, arrow_vectors : (a, 3) float
        Arrows from ``tail`` to ``tail + vector``, coloured by ``arrow_values``.
    arrow_values : (a,) float
    label : str
        The colour bar's label.
    """

    curves: Sequence[FloatArray] = ()
    curve_values: FloatArray = field(default_factory=lambda: np.zeros(0))
    loops: Sequence[FloatArray] = ()
    dashed: Sequence[FloatArray] = ()
    arrow_tails: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))
    arrow_vectors: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))
    arrow_values: FloatArray = field(default_factory=lambda: np.zeros(0))
    label: str = ""

    def points(self) -> FloatArray:
        """Every point the overlay draws, ``(k, 3)``, for framing."""
        parts = [*self.curves, *self.loops, *self.dashed]
        parts += [self.arrow_tails, self.arrow_tails + self.arrow_vectors]
        return np.concatenate([np.reshape(p, (-1, 3)) for p in parts])

    def value_range(self) -> tuple[float, float]:
        """Smallest and largest value coloured, ``(0, 1)`` when there is none."""
        values = np.concatenate([self.curve_values, self.arrow_values])
        if values.size == 0:
            return 0.0, 1.0
        low, high = float(values.min()), float(values.max())
        spread = max(high - low, 1e-6 * max(abs(high), 1.0))
        return (low, high) if high > low else (low - spread, high + spread)


def view_matrix(view: str) -> FloatArray:
    """The orthographic view of name ``view``.

    Returns
    -------
    (3, 3) float
        Rows: screen right, screen up and the direction toward the viewer, so ``points @ M.T``
        gives screen ``x``, ``y`` and a depth that grows toward the viewer.

    Raises
    ------
    ValueError
        For a name not in :data:`VIEWS`.
    """
    if view not in VIEWS:
        raise ValueError(f"unknown view {view!r}; expected one of: {', '.join(VIEWS)}")
    toward, up = (np.asarray(v, dtype=np.float64) for v in VIEWS[view])
    toward = normalize(toward)
    right = normalize(np.cross(up, toward))
    return np.stack([right, np.cross(toward, right), toward])


def face_normals(vertices: FloatArray, faces: NDArray[np.integer]) -> FloatArray:
    """Area-weighted (unnormalised) face normals ``(m, 3)`` of outward-wound triangles."""
    a, b, c = (vertices[faces[:, i]] for i in range(3))
    return np.cross(b - a, c - a)


def corner_normals(
    vertices: FloatArray, faces: NDArray[np.integer], *, crease_degrees: float = CREASE_DEGREES
) -> FloatArray:
    """Unit shading normal of each face corner.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int

    Returns
    -------
    (m, 3, 3) float
        ``[f, i]`` is the normal at corner ``i`` of face ``f``: the area-weighted vertex normal,
        or the face normal where they differ by more than ``crease_degrees``.
    """
    weighted = face_normals(vertices, faces)
    flat = normalize(weighted)
    summed = np.zeros_like(vertices)
    for i in range(3):
        np.add.at(summed, faces[:, i], weighted)
    smooth = normalize(summed)[faces]
    keep = np.einsum("fij,fj->fi", smooth, flat) >= np.cos(np.radians(crease_degrees))
    return np.where(keep[..., None], smooth, flat[:, None, :])


def shade(normals: FloatArray, matrix: FloatArray) -> FloatArray:
    """Light intensity of unit ``normals`` ``(..., 3)`` seen through view ``matrix`` ``(3, 3)``.

    Returns
    -------
    (...) float
        In ``[0, 1]``; see the module docstring for the formula.
    """
    toward = matrix[2]
    key = normalize(-0.45 * matrix[0] + 0.65 * matrix[1] + 0.6 * toward)
    half = normalize(key + toward)
    s = _SHADING
    head = np.clip(normals @ toward, 0.0, None)
    lit = np.clip(normals @ key, 0.0, None)
    gloss = np.clip(normals @ half, 0.0, None) ** s["shininess"]
    intensity = s["ambient"] + s["head"] * head + s["key"] * lit + s["specular"] * gloss
    return np.clip(intensity, 0.0, 1.0)


def _frame_limits(
    points: FloatArray,
    width: int,
    height: int,
    *,
    fill: float = FILL,
    right: float = 0.0,
    top: float = 0.0,
) -> tuple[tuple[float, float], tuple[float, float]]:
    """Axis limits, at equal aspect, that centre 2D ``points`` ``(k, 2)`` in the image less a
    band of ``right`` of its width and ``top`` of its height, spanning ``fill`` of that box's
    limiting dimension."""
    low, high = points.min(axis=0), points.max(axis=0)
    centre = (low + high) / 2.0
    extent = np.maximum(high - low, 1e-9)
    box_width, box_height = width * (1.0 - right), height * (1.0 - top)
    half_x = max(extent[0], extent[1] * box_width / box_height) / (2.0 * fill)
    half_y = half_x * box_height / box_width
    x0, y0 = centre[0] - half_x, centre[1] - half_y
    return (x0, x0 + 2.0 * half_x / (1.0 - right)), (y0, y0 + 2.0 * half_y / (1.0 - top))


def render(
    vertices: ArrayLike,
    faces: ArrayLike,
    *,
    size: tuple[int, int] = (1024, 768),
    view: str = "iso",
    overlay: Overlay | None = None,
    title: str | None = None,
    color: tuple[float, float, float] = MESH_COLOR,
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
    corners = shade(corner_normals(vertices, faces)[facing][order], matrix)

    framed = screen[:, :2]
    if overlay is not None:
        framed = np.vstack([framed, _project(overlay.points(), matrix)])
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


def _project(points: FloatArray, matrix: FloatArray) -> FloatArray:
    """Screen ``x, y`` ``(k, 2)`` of world ``points`` ``(k, 3)``."""
    return np.reshape(points, (-1, 3)) @ matrix[:2].T


HIDDEN_ALPHA = 0.2
"""Opacity of construction lines behind the surface (those in front are opaque)."""

HIDDEN_TEST_BUDGET = 200_000_000
"""Most point-in-triangle tests spent on finding hidden construction lines; beyond it (meshes
of millions of triangles) every line is drawn opaque."""


def hidden_points(points: FloatArray, triangles: FloatArray, chunk: int = 256) -> BoolArray:
    r"""Which screen-space ``points`` lie behind the surface.

    A point :math:`(x, y, z)` is hidden when it falls inside the screen projection of a
    triangle (barycentric coordinates :math:`\lambda_i \ge 0`) whose depth there,
    :math:`\sum_i \lambda_i z_i`, is nearer the viewer (larger :math:`z`) by more than a
    thousandth of the scene's size (so lines on the surface, like the end rings, stay
    visible).

    Parameters
    ----------
    points : (k, 3) float
        Screen coordinates (``world @ matrix.T``).
    triangles : (t, 3, 3) float
        The front-facing triangles' corners in screen coordinates.
    chunk : int
        Points tested at a time (memory: ``chunk × t`` floats per array).

    Returns
    -------
    (k,) bool
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    hidden = np.zeros(len(points), dtype=bool)
    if not len(triangles) or len(points) * len(triangles) > HIDDEN_TEST_BUDGET:
        return hidden
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    e1, e2 = (b - a)[:, :2], (c - a)[:, :2]
    det = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    usable = np.abs(det) > 1e-12
    a, e1, e2, det = a[usable], e1[usable], e2[usable], det[usable]
    dz1, dz2 = (b - triangles[:, 0])[usable, 2], (c - triangles[:, 0])[usable, 2]
    extent = float(np.ptp(triangles.reshape(-1, 3), axis=0).max())
    margin = 1e-3 * max(extent, 1e-12)
    for start in range(0, len(points), chunk):
        block = points[start : start + chunk]
        d = block[:, None, :2] - a[None, :, :2]  # (p, t, 2)
        u = (d[..., 0] * e2[:, 1] - d[..., 1] * e2[:, 0]) / det
        v = (e1[:, 0] * d[..., 1] - e1[:, 1] * d[..., 0]) / det
        inside = (u >= 0) & (v >= 0) & (u + v <= 1)
        surface = a[:, 2] + u * dz1 + v * dz2
        hidden[start : start + chunk] = (inside & (surface > block[:, None, 2] + margin)).any(1)
    return hidden


def _runs(
    polylines: Sequence[FloatArray], matrix: FloatArray, triangles: FloatArray
) -> tuple[list[FloatArray], BoolArray, IntArray]:
    """The polylines cut where they pass behind the surface or come out again: the runs'
    screen points ``(n_i, 2)``, whether each run is hidden (:func:`hidden_points` of its
    segments' midpoints) and the polyline it comes from."""
    pieces = [np.reshape(line, (-1, 3)) for line in polylines]
    starts = np.vstack([p[:-1] for p in pieces])
    ends = np.vstack([p[1:] for p in pieces])
    owner = np.repeat(np.arange(len(pieces)), [len(p) - 1 for p in pieces])
    hidden = hidden_points(((starts + ends) / 2.0) @ matrix.T, triangles)
    cut = np.flatnonzero((np.diff(owner) != 0) | (np.diff(hidden) != 0)) + 1
    bounds = np.concatenate([[0], cut, [len(owner)]])
    runs = [
        _project(np.vstack([starts[low:high], ends[high - 1 : high]]), matrix)
        for low, high in itertools.pairwise(bounds)
    ]
    return runs, hidden[bounds[:-1]], owner[bounds[:-1]]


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

    runs, hidden, owner = _runs(polylines, matrix, triangles)
    rgba = to_rgba_array(colors)
    rgba = rgba[owner] if len(rgba) > 1 else np.repeat(rgba, len(owner), axis=0)
    rgba[hidden, 3] *= HIDDEN_ALPHA
    axes.add_collection(LineCollection(runs, colors=rgba, **style))


def _draw_overlay(
    figure: Any, axes: Any, overlay: Overlay, matrix: FloatArray, triangles: FloatArray
) -> None:
    """Draw ``overlay`` on ``axes`` (lines behind the surface faint, see
    :func:`hidden_points`; ``triangles`` are the front-facing ones, ``(t, 3, 3)`` on screen)
    and its colour bar on ``figure``."""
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
        tails = _project(overlay.arrow_tails, matrix)
        vectors = _project(overlay.arrow_vectors, matrix)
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
    so equal pixels give equal bytes."""
    require_matplotlib()
    from matplotlib.image import imsave

    buffer = io.BytesIO()
    imsave(buffer, image, format="png", metadata={"Software": None})
    return buffer.getvalue()


def construction_overlay(joint: Joint, *, max_splines: int = MAX_SPLINES) -> Overlay:
    """The construction of ``joint``'s outer surface, from its frame and bias rule.

    Parameters
    ----------
    joint : Joint
    max_splines : int
        Every ``k``-th slice spline is drawn, ``k`` the smallest divisor of the number of slices
        (``segments`` for two circles of one count; the staircase's length otherwise) with
        ``slices / k <= max_splines``, so the drawn slices are evenly spaced.

    Returns
    -------
    Overlay
        The slice splines (coloured by their mean bias :math:`(\\lVert m_0 \\rVert +
        \\lVert m_1 \\rVert)/2`), both end rings, the centre curve (dashed) and, for each drawn
        slice, its end tangents as arrows from :math:`A_k` to :math:`A_k + m_{0,k}/3` and from
        :math:`B_k - m_{1,k}/3` to :math:`B_k` (the Bézier handles of the hermite), coloured by
        their length :math:`\\lVert m \\rVert`.
    """
    spec, frame = joint.spec, joint.frame
    if joint.layout is None:
        from .mesh.joint import joint_layout

        outer = joint_layout(spec, frame).outer
    else:
        outer = joint.layout.outer
    start, end = outer.ends
    step = _even_step(outer.slices, max_splines)
    return slices_overlay(
        start[::step],
        end[::step],
        frame,
        rings=[outer.start.vertices, outer.end.vertices],
        samples=max(outer.samples, 48),
        units=spec.units,
    )


def slices_overlay(
    start: FloatArray,
    end: FloatArray,
    frame: JointFrame,
    *,
    rings: Sequence[FloatArray],
    samples: int = 48,
    units: str = "mm",
) -> Overlay:
    """The slice splines from ``start[k]`` to ``end[k]`` under ``frame``'s bias rule, their
    end tangents, the centre curve and ``rings``, as :func:`construction_overlay` describes.

    Parameters
    ----------
    start, end : (k, 3) float
        The drawn slices' end points.
    frame : JointFrame
    rings : sequence of (q, 3) float
        Closed polylines drawn dark.
    samples : int
        Points per drawn spline.
    units : str
        For the colour bar's label.

    Returns
    -------
    Overlay
    """
    from .geometry.bias import slice_tangents
    from .mesh.slices import slice_grid

    args = (frame.start_tangent, frame.end_tangent, frame.bias_kind, frame.bias_params)
    grid = slice_grid(start, end, *args, samples)
    m0, m1 = slice_tangents(frame.bias_kind, start, end, *args[:2], frame.bias_params)
    length0, length1 = np.linalg.norm(m0, axis=1), np.linalg.norm(m1, axis=1)
    centre, _ = frame.centre_curve(96)
    return Overlay(
        curves=list(np.swapaxes(grid, 0, 1)),
        curve_values=(length0 + length1) / 2.0,
        loops=list(rings),
        dashed=[centre],
        arrow_tails=np.vstack([start, end - m1 / 3.0]),
        arrow_vectors=np.vstack([m0, m1]) / 3.0,
        arrow_values=np.concatenate([length0, length1]),
        label=f"bias |m| ({units})",
    )


def path_overlay(run: Run) -> Overlay:
    """The construction of a run: each segment's centre curve (dashed), every ring, and each
    ring's travel tangent as an arrow one radius long, coloured by the ring's radius."""
    from .mesh.chain import chain_sections

    chain = run.chain
    sections = chain_sections(chain, run.frames, run.spec.segments)
    return Overlay(
        loops=[section.vertices for section in sections],
        dashed=[frame.centre_curve(96)[0] for frame in run.frames.segments],
        arrow_tails=chain.centers,
        arrow_vectors=chain.tangents * chain.radii[:, None],
        arrow_values=chain.radii,
        label=f"radius ({run.spec.units})",
    )


def built_overlay(built: Joint | Run | Assembly) -> Overlay:
    """:func:`construction_overlay` of a joint, :func:`path_overlay` of a run, and both laid
    together for a fitting's parts."""
    from .mesh.joint import Joint
    from .mesh.run import Run

    if isinstance(built, Joint):
        return construction_overlay(built)
    if isinstance(built, Run):
        return path_overlay(built)
    return combine_overlays([built_overlay(part) for part in built.parts])


def combine_overlays(overlays: Sequence[Overlay]) -> Overlay:
    """One overlay drawing everything of ``overlays`` (the first one's label)."""
    return Overlay(
        curves=[curve for overlay in overlays for curve in overlay.curves],
        curve_values=np.concatenate([overlay.curve_values for overlay in overlays]),
        loops=[loop for overlay in overlays for loop in overlay.loops],
        dashed=[line for overlay in overlays for line in overlay.dashed],
        arrow_tails=np.concatenate([overlay.arrow_tails for overlay in overlays]),
        arrow_vectors=np.concatenate([overlay.arrow_vectors for overlay in overlays]),
        arrow_values=np.concatenate([overlay.arrow_values for overlay in overlays]),
        label=overlays[0].label if overlays else "",
    )


def bridge_overlay(
    vertices: FloatArray, tubes: Sequence[Tube], *, max_splines: int = MAX_SPLINES
) -> Overlay:
    """The construction of a bridge (:func:`tubejoin.mesh.bridge.plan`) over its mesh.

    Parameters
    ----------
    vertices : (n, 3) float
        The original mesh's vertices.
    tubes : sequence of Tube
    max_splines : int
        At most this many slices of each tube are drawn, evenly spaced along its staircase.

    Returns
    -------
    Overlay
        Per tube: the drawn slices (as :func:`construction_overlay`), both loops and the centre
        curve.
    """
    overlays = []
    for tube in tubes:
        count = len(tube.pairs)
        drawn = np.unique(
            np.linspace(0, count, min(count, max_splines), endpoint=False).astype(int)
        )
        pairs = tube.pairs[drawn]
        overlays.append(
            slices_overlay(
                vertices[tube.start.ring[pairs[:, 0]]],
                vertices[tube.end.ring[pairs[:, 1]]],
                tube.frame,
                rings=[vertices[tube.start.ring], vertices[tube.end.ring]],
                samples=max(tube.spec.samples, 48),
                units=tube.spec.units,
            )
        )
    return combine_overlays(overlays)


def _even_step(count: int, most: int) -> int:
    """The smallest divisor ``k`` of ``count`` with ``count / k <= most``."""
    step = max(1, -(-count // most))
    while count % step:
        step += 1
    return step


def render_joint(
    joint: Joint | Run | Assembly,
    *,
    size: tuple[int, int] = (1024, 768),
    view: str = "iso",
    show_splines: bool = False,
    title: str | None = None,
) -> Image:
    """:func:`render` of a built joint, run or fitting, with its construction
    (:func:`built_overlay`) if ``show_splines``.

    Returns
    -------
    (height, width, 4) uint8
    """
    overlay = built_overlay(joint) if show_splines else None
    return render(joint.vertices, joint.faces, size=size, view=view, overlay=overlay, title=title)


def preview_png(
    joint: Joint | Run | Assembly,
    *,
    size: tuple[int, int] = (1024, 768),
    view: str = "iso",
    show_splines: bool = False,
) -> bytes:
    """PNG bytes of :func:`render_joint`; what a batch run writes beside each output."""
    return encode_png(render_joint(joint, size=size, view=view, show_splines=show_splines))
