"""Interactive 3-D pages of a mesh: one self-contained HTML file that works offline.

A page carries everything it needs inline: the vendored three.js bundle
(``assets/three.min.js``, its version in ``assets/three.json``, its MIT licence in
``assets/LICENSE-three.txt``), tubejoin's viewer script (``assets/viewer.js``), the style sheet
and the mesh itself, as base64 little-endian ``float32`` positions and ``uint16`` or
``uint32`` triangle indices. Browsers refuse ES modules and ``fetch`` from ``file://`` URLs,
so nothing is loaded from elsewhere: the page asks for no URL at all and opens the same from
a folder, an e-mail attachment or a static web server.

:func:`mesh_payload` makes the mesh's JSON, :func:`viewer_page` the page of one mesh; the batch
catalogue (:mod:`tubejoin.batch.catalogue`) puts many payloads behind one page with
:func:`inline_script` and :func:`asset_text`.
"""

from __future__ import annotations

import base64
import functools
import html
import json
from collections.abc import Mapping, Sequence
from importlib import resources
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .overlays import Overlay

THREE_ASSETS = ("three.min.js", "LICENSE-three.txt", "three.json")
"""The vendored three.js files in ``tubejoin/preview/assets`` (rebuilt by
``.ci/vendor-three.sh`` from a pinned release)."""


@functools.cache
def asset_text(name: str) -> str:
    """The text of one file of ``tubejoin/preview/assets`` (package data)."""
    return resources.files(__package__).joinpath("assets", name).read_text(encoding="utf-8")


def three_version() -> str:
    """The version of the vendored three.js, e.g. ``"0.187.0"``."""
    return str(json.loads(asset_text("three.json"))["version"])


def _base64(array: ArrayLike, dtype: str) -> str:
    return base64.b64encode(np.ascontiguousarray(array, dtype=dtype).tobytes()).decode("ascii")


def _polylines(lines: Sequence[ArrayLike]) -> list[list[float]]:
    """Each ``(p, 3)`` polyline as a flat list of float32-rounded coordinates."""
    return [np.asarray(line, dtype=np.float32).reshape(-1).round(5).tolist() for line in lines]


def mesh_payload(
    vertices: ArrayLike,
    faces: ArrayLike,
    *,
    name: str,
    units: str | None = None,
    overlay: Overlay | None = None,
    spec: str | None = None,
) -> dict[str, Any]:
    """What the viewer draws: a mesh, its construction and its spec, as JSON-ready data.

    Parameters
    ----------
    vertices : (n, 3) float
        +Z up.
    faces : (m, 3) int
        Outward-wound triangles.
    name : str
    units : str, optional
        The unit of the coordinates, shown beside the name.
    overlay : Overlay, optional
        Its loops (ports, end rings) and dashed lines (the centre curve) are drawn over the
        mesh; the other parts are left out.
    spec : str, optional
        The spec's text, shown beside the view.

    Returns
    -------
    dict
        ``name``, ``units``, ``positions`` (base64 float32, ``3n``), ``indices`` (base64
        ``3m``, uint16 for meshes of up to 65,536 vertices, else uint32: ``index_bytes``),
        ``loops`` and ``lines`` (flat coordinate lists), ``spec``.
    """
    vertices = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
    faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    index_type = "<u2" if len(vertices) <= 1 << 16 else "<u4"
    return {
        "name": name,
        "units": units or "",
        "positions": _base64(vertices, "<f4"),
        "indices": _base64(faces, index_type),
        "index_bytes": int(index_type[-1]),
        "loops": [] if overlay is None else _polylines(overlay.loops),
        "lines": [] if overlay is None else _polylines(overlay.dashed),
        "spec": spec or "",
    }


NO_ICON = '<link rel="icon" href="data:,">'
"""An empty inline icon: without one, a browser asks a web server for ``/favicon.ico`` and logs
its 404 as a console error."""


def inline_json(data: Any) -> str:
    """``data`` as JSON safe inside a ``<script>`` element in any tokenizer state: every ``<``
    written as ``\\u003c``, so neither ``</script`` nor ``<!--`` can end or change it."""
    return json.dumps(data, separators=(",", ":")).replace("<", "\\u003c")


def inline_script(name: str, *, run: bool = True) -> str:
    """An asset as an inline classic ``<script>`` element; with ``run=False`` as one the
    browser keeps as text (``type="text/plain"``, ``class="deferred"``) without compiling it,
    for a page to run when first needed (the catalogue's viewer, on the first joint opened)."""
    if run:
        return f"<script>\n{asset_text(name)}\n</script>"
    return f'<script type="text/plain" class="deferred">\n{asset_text(name)}\n</script>'


def viewer_page(payload: Mapping[str, Any], *, title: str | None = None) -> str:
    """A self-contained HTML page that shows one :func:`mesh_payload` in 3-D.

    Orbit with the left button, pan with the right (or shift), zoom with the wheel; the
    toolbar resets the view and toggles the wireframe and the construction.
    """
    heading = html.escape(title or str(payload["name"]))
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f"{NO_ICON}\n<title>{heading}</title>\n"
        f"<style>\n{asset_text('page.css')}\n</style>\n</head>\n"
        '<body class="single">\n'
        f'<header><h1>{heading}</h1><span class="note">tubejoin viewer · three.js '
        f"{three_version()}</span></header>\n"
        '<main class="viewer-page"><div id="view" class="view"></div>'
        '<pre id="spec" class="spec"></pre></main>\n'
        f'<script type="application/json" id="mesh">{inline_json(dict(payload))}</script>\n'
        f"{inline_script('three.min.js')}\n{inline_script('viewer.js')}\n"
        "<script>TubejoinViewer.page('view', 'spec', 'mesh');</script>\n"
        "</body>\n</html>\n"
    )
