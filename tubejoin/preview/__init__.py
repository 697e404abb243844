"""Shaded pictures of a joint, run or fitting, optionally with its construction drawn over it.

The package, by topic: :mod:`.canvas` (the picture: projection, painter's order, Gouraud-shaded
triangles on an Agg canvas, PNG bytes; pictures of built meshes), :mod:`.shading` (the view and
the lighting), :mod:`.hidden` (which construction lines the surface hides) and :mod:`.overlays`
(the construction drawn over a mesh). The same input gives the same pixels and the same bytes.

matplotlib is an optional dependency (``pip install 'tubejoin[preview]'``); it is imported only
when a picture is drawn.
"""

from .canvas import (
    BACKGROUND,
    COLORBAR_BAND,
    COLORMAP,
    DPI,
    FILL,
    HIDDEN_ALPHA,
    TITLE_BAND,
    WASH,
    Image,
    PreviewUnavailable,
    encode_png,
    preview_png,
    render,
    render_joint,
    require_matplotlib,
)
from .hidden import HIDDEN_TEST_BUDGET, hidden_points
from .overlays import (
    MAX_SPLINES,
    Overlay,
    bridge_overlay,
    built_overlay,
    combine_overlays,
    construction_overlay,
    path_overlay,
    slices_overlay,
)
from .shading import (
    CREASE_DEGREES,
    MESH_COLOR,
    VIEWS,
    corner_normals,
    face_normals,
    lighting,
    view_matrix,
)
from .shading import shade as shade  # the old name of lighting

__all__ = [
    "BACKGROUND",
    "COLORBAR_BAND",
    "COLORMAP",
    "CREASE_DEGREES",
    "DPI",
    "FILL",
    "HIDDEN_ALPHA",
    "HIDDEN_TEST_BUDGET",
    "MAX_SPLINES",
    "MESH_COLOR",
    "TITLE_BAND",
    "VIEWS",
    "WASH",
    "Image",
    "Overlay",
    "PreviewUnavailable",
    "bridge_overlay",
    "built_overlay",
    "combine_overlays",
    "construction_overlay",
    "corner_normals",
    "encode_png",
    "face_normals",
    "hidden_points",
    "lighting",
    "path_overlay",
    "preview_png",
    "render",
    "render_joint",
    "require_matplotlib",
    "slices_overlay",
    "view_matrix",
]
