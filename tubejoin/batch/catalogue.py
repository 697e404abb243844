"""A batch's catalogue: ``index.html`` of every joint in a report, and the assets beside it.

The page lists each joint (its preview picture, name, status, triangles, volume, genus, source
spec, the message of a joint that failed and links to its spec file and every file written),
filters by status, searches by name, sorts by any column and opens a joint in the 3-D viewer of
:mod:`tubejoin.preview.page`. It loads nothing from the network and works from ``file://``:
the scripts and the spec texts are inline; the thumbnails are the ``--preview`` pictures,
lazy-loaded; each mesh is a small classic script in ``catalogue/`` (``mesh-K.js``) added only
when a joint is opened — browsers run classic scripts from ``file://`` but refuse ``fetch``
and ES modules there.

Paths in a report are as the batch was given them; a relative one is looked up from the
current folder, then from the report's folder, as it is and then by its file name alone.
"""

from __future__ import annotations

import html
import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any
from urllib.parse import quote

from ..exchange import write_atomic
from ..results import PROBLEMS, STATUSES
from ..spec import AnySpec
from ..text import counted
from .plan import file_items

if TYPE_CHECKING:
    from ..preview import Overlay

CATALOGUE_ASSETS = "catalogue"
"""The folder beside ``index.html`` that holds the meshes' scripts."""

MESH_ORDER = ("stl", "ply", "obj", "3mf", "glb", "gltf")
"""Which written file a joint's 3-D view shows, first found first: spec units before glTF's
metres (the viewer frames whatever it is given)."""

SPEC_LIMIT = 200_000
"""Spec files longer than this many characters are not shown beside the view."""

COLUMNS = (
    ("Picture", None),
    ("Name", "text"),
    ("Status", "text"),
    ("Triangles", "number"),
    ("Volume", "number"),
    ("Genus", "number"),
    ("Source", "text"),
    ("Message", "text"),
    ("Files", None),
)
"""The table's columns and how each sorts (``None``: not sortable)."""


def _locate(path: str, folders: Sequence[Path]) -> Path | None:
    """The file ``path`` names: absolute, or the first of ``folders`` it exists in, first as
    the path, then by its file name alone (a report kept in the batch's output folder, read
    from elsewhere)."""
    candidate = Path(path)
    if candidate.is_absolute():
        return candidate if candidate.is_file() else None
    for relative in (candidate, Path(candidate.name)):
        for folder in folders:
            if (folder / relative).is_file():
                return (folder / relative).resolve()
    return None


def _spec_file(source: str) -> str:
    """The file of a report's ``source`` (``file#index`` names a document of a file)."""
    head, sep, tail = source.rpartition("#")
    return head if sep and tail.isdigit() else source


def _href(target: Path, page_folder: Path) -> str:
    """A relative URL from the page's folder to ``target``."""
    return quote(Path(os.path.relpath(target, page_folder)).as_posix())


def _number(value: Any, digits: int) -> tuple[str, str]:
    """``(sort key, shown text)`` of a count or a measure; blanks for ``None``."""
    if value is None:
        return "", ""
    return repr(float(value)), f"{value:,.{digits}f}"


def _mesh_payload(path: Path, name: str, spec: AnySpec | None = None) -> dict[str, Any]:
    """The viewer's payload of one written mesh file, +Z up (:func:`~.exchange.load.z_up`),
    with the ports and centre curve of ``spec`` over it (:func:`_overlay`)."""
    from ..exchange.load import declared_units, load_mesh, z_up
    from ..preview.page import mesh_payload

    vertices, faces = load_mesh(path, keep_order=True)
    units = declared_units(path)
    overlay = None if spec is None else _overlay(spec, units, len(faces))
    return mesh_payload(z_up(path, vertices), faces, name=name, units=units, overlay=overlay)


def _overlay(spec: AnySpec, units: str | None, triangles: int) -> Overlay | None:
    """The construction ``tubejoin view`` draws over a joint (:func:`~.preview.built_overlay`:
    its ports, end rings and centre curves), of ``spec`` rebuilt without its check, in the
    mesh file's ``units`` (spec units when the file declares none: a glTF file's metres are
    :math:`s_{spec} / s_{file}` times the spec's numbers, :data:`METRES_PER_UNIT`).

    ``None`` when it cannot be drawn on the file: the spec no longer builds, or builds to
    another number of triangles than ``triangles`` (it changed since the batch), or the file's
    units are not known.
    """
    from ..errors import TubejoinError
    from ..exchange.gltf import METRES_PER_UNIT
    from ..mesh.build import build
    from ..preview import Overlay, built_overlay

    scale = 1.0
    if units is not None and units != spec.units:
        if units not in METRES_PER_UNIT:
            return None
        scale = METRES_PER_UNIT[spec.units] / METRES_PER_UNIT[units]
    try:
        built = build(spec, check_mesh=False)
    except TubejoinError:
        return None
    if len(built.faces) != triangles:
        return None
    drawn = built_overlay(built)
    return Overlay(
        loops=[loop * scale for loop in drawn.loops],
        dashed=[line * scale for line in drawn.dashed],
    )


class _Assets:
    """The meshes and specs a page refers to, each once, however many joints share it."""

    def __init__(
        self, page_folder: Path, search: Sequence[Path], on_mesh: Callable[[Path], None] | None
    ) -> None:
        self.page_folder, self.search, self.on_mesh = page_folder, search, on_mesh
        self.links = True
        self.max_mesh_bytes: int | None = None
        self.meshes: dict[Path, str] = {}
        self.specs: dict[str, str] = {}
        self.spec_keys: dict[Path, str] = {}
        self.joints: dict[Path, dict[tuple[str, int | None], AnySpec]] = {}

    def joint_spec(self, entry: Mapping[str, Any]) -> AnySpec | None:
        """The validated spec of a report entry, read from its ``source`` as the batch read it
        (:func:`~.plan.file_items`: a document or a fittings file's joint, defaults merged);
        ``None`` when the file is gone or the joint is not in it or not valid."""
        source = str(entry.get("source", ""))
        path = _locate(_spec_file(source), self.search)
        if path is None:
            return None
        if path not in self.joints:
            items = file_items(path, self.page_folder, ())
            self.joints[path] = {
                (item.name, item.index): item.spec for item in items if item.spec is not None
            }
        _, sep, tail = source.rpartition("#")
        index = int(tail) if sep and tail.isdigit() else None
        return self.joints[path].get((str(entry.get("name", "")), index))

    def mesh(self, outputs: Iterable[str], entry: Mapping[str, Any] | None = None) -> str | None:
        """The key of the script of the first mesh of ``outputs`` (:data:`MESH_ORDER`), written
        when first asked for, with the construction of ``entry``'s spec over it when it has one
        (:func:`_overlay`); ``None`` when there is none or it cannot be read."""
        from ..exchange.load import MeshLoadError
        from ..preview.page import inline_json

        found = [p for p in (_locate(o, self.search) for o in outputs) if p is not None]
        by_format = {p.suffix.lower().lstrip("."): p for p in found}
        path = next((by_format[fmt] for fmt in MESH_ORDER if fmt in by_format), None)
        if path is None or path in self.meshes:
            return None if path is None else self.meshes[path] or None
        try:
            spec = None if entry is None else self.joint_spec(entry)
            payload = inline_json(_mesh_payload(path, path.stem, spec))
        except MeshLoadError:
            self.meshes[path] = ""
            return None
        key = f"mesh-{sum(map(bool, self.meshes.values()))}"
        script = f"TubejoinCatalogue.loaded({inline_json(key)},{payload});\n"
        if self.max_mesh_bytes is not None and len(script) > self.max_mesh_bytes:
            self.meshes[path] = ""
            return None
        self.meshes[path] = key
        if self.on_mesh is not None:
            self.on_mesh(path)
        target = self.page_folder / CATALOGUE_ASSETS / f"{key}.js"
        write_atomic(target, script.encode("utf-8"), overwrite=True)
        return key

    def spec(self, source: str) -> str:
        path = _locate(_spec_file(source), self.search)
        if path is None:
            return ""
        if path not in self.spec_keys:
            key = self.spec_keys[path] = str(len(self.spec_keys))
            try:
                text = path.read_text(encoding="utf-8", errors="replace")
            except OSError:
                text = ""
            header = f"# {path.name}\n"
            self.specs[key] = header + text if len(text) <= SPEC_LIMIT else header + "(too long)"
        return self.spec_keys[path]


def _row(entry: Mapping[str, Any], assets: _Assets) -> str:
    """One ``<tr>`` of the table."""
    esc = html.escape
    name, status = str(entry.get("name", "")), str(entry.get("status", ""))
    source, message = str(entry.get("source", "")), str(entry.get("message", ""))
    outputs = [str(o) for o in entry.get("outputs") or ()]
    problem = status in {problem.value for problem in PROBLEMS}
    located = f"{source}: {message}" if problem else ""
    mesh = assets.mesh(outputs, entry)
    spec = assets.spec(source)
    picture = next((p for p in outputs if p.lower().endswith(".png")), None)
    picture_path = None if picture is None else _locate(picture, assets.search)
    image = ""
    if picture_path is not None:
        src = _href(picture_path, assets.page_folder)
        image = f'<img loading="lazy" decoding="async" src="{src}" alt="{esc(name)}"'
        image += ' width="160" height="120">'
    links = []
    for output in outputs if assets.links else ():
        path = _locate(output, assets.search)
        if path is not None:
            links.append(f'<a href="{_href(path, assets.page_folder)}">{esc(path.name)}</a>')
    label = f'<button class="open" type="button">{esc(name)}</button>' if mesh else esc(name)
    cells = [f'<td class="picture">{image}</td>', f"<td>{label}</td>"]
    cells.append(f'<td class="status-{esc(status)}">{esc(status)}</td>')
    for key, digits in (("triangles", 0), ("volume", 1), ("genus", 0)):
        value, text = _number(entry.get(key), digits)
        cells.append(f'<td class="number" data-v="{value}">{text}</td>')
    spec_path = _locate(_spec_file(source), assets.search) if assets.links else None
    if spec_path is not None:
        href = _href(spec_path, assets.page_folder)
        cells.append(f'<td><a href="{href}">{esc(source)}</a></td>')
    else:
        cells.append(f"<td>{esc(source)}</td>")
    cells.append(f'<td class="message">{esc(message if problem else "")}</td>')
    cells.append(f"<td>{' '.join(links)}</td>")
    data = f' data-name="{esc(name)}" data-status="{esc(status)}" data-spec="{spec}"'
    if mesh:
        data += f' data-mesh="{mesh}"'
    if located:
        data += f' data-message="{esc(located)}"'
    return f"<tr{data}>{''.join(cells)}</tr>"


def _summary_line(summary: Mapping[str, Any]) -> str:
    joints = int(summary.get("joints", 0) or 0)
    counts = ", ".join(f"{summary[s.value]} {s.value}" for s in STATUSES if summary.get(s.value))
    triangles = summary.get("triangles")
    seconds = summary.get("seconds")
    parts = [counted(joints, "joint") + (f": {counts}" if counts else "")]
    if triangles is not None:
        parts.append(counted(int(triangles), "triangle"))
    if seconds is not None:
        parts.append(f"{float(seconds):.1f} s")
    return "; ".join(parts)


def catalogue_page(report: Mapping[str, Any], assets: _Assets) -> str:
    """The HTML of ``index.html`` for ``report`` (a batch's JSON report)."""
    from ..preview.page import NO_ICON, asset_text, inline_json, inline_script, three_version

    esc = html.escape
    summary = report.get("summary") or {}
    rows = "\n".join(_row(entry, assets) for entry in report.get("joints") or ())
    cols = "".join(
        f'<col class="{label.lower()}">'
        if label in ("Picture", "Status")
        else f'<col class="{"number" if kind == "number" else ""}">'
        for label, kind in COLUMNS
    )
    heads = "".join(
        f'<th data-sort="{kind}">{label}</th>' if kind else f"<th>{label}</th>"
        for label, kind in COLUMNS
    )
    options = "".join(f'<option value="{s.value}">{s.value}</option>' for s in STATUSES)
    title = "tubejoin catalogue"
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f"{NO_ICON}\n<title>{title}</title>\n<style>\n{asset_text('page.css')}\n</style>\n</head>\n<body>\n"
        f'<header><h1>{title}</h1><p class="summary" id="summary">'
        f"{esc(_summary_line(summary))}</p>"
        f'<span class="note">three.js {three_version()}</span></header>\n'
        '<div class="controls"><label>Status <select id="status"><option value="">all</option>'
        f"{options}</select></label>"
        '<label>Name <input id="search" type="search" placeholder="search"></label>'
        '<span id="shown"></span></div>\n'
        f'<table id="joints"><colgroup>{cols}</colgroup>'
        f"<thead><tr>{heads}</tr></thead>\n<tbody>\n{rows}\n</tbody></table>\n"
        '<section id="joint" hidden><div class="bar"><strong id="joint-name"></strong>'
        '<button id="joint-close" type="button">Close</button></div>'
        '<div class="body"><div id="joint-view" class="view"></div>'
        '<div><pre id="joint-message"></pre><pre id="joint-spec" class="spec"></pre></div>'
        "</div></section>\n"
        f'<script type="application/json" id="specs">{inline_json(assets.specs)}</script>\n'
        f"{inline_script('three.min.js', run=False)}\n{inline_script('viewer.js', run=False)}\n"
        f"{inline_script('catalogue.js')}\n</body>\n</html>\n"
    )


def write_catalogue(
    report: Mapping[str, Any],
    folder: str | os.PathLike[str],
    *,
    report_folder: str | os.PathLike[str] | None = None,
    on_mesh: Callable[[Path], None] | None = None,
    links: bool = True,
    max_mesh_bytes: int | None = None,
) -> Path:
    """Write ``folder/index.html`` of ``report`` and the meshes' scripts it opens.

    Parameters
    ----------
    report : mapping
        A batch's JSON report (:func:`~tubejoin.batch.report`).
    folder : path-like
        Created when missing; ``index.html`` and ``catalogue/`` in it are replaced.
    report_folder : path-like, optional
        Where relative paths are looked up after the current folder.
    on_mesh : callable, optional
        Called with each mesh file as it is converted (progress).
    links : bool
        Link each joint's written files and its spec file (when found); ``False`` for a page
        published without them (``docs/build_catalogue.py``).
    max_mesh_bytes : int, optional
        A mesh whose script would be larger is left out: its joint shows its picture, not a
        3-D view (to keep a published page small).

    Returns
    -------
    Path
        The ``index.html`` written. Every file is written atomically, the page last; mesh
        scripts of an earlier page that this one does not use are removed after it.
    """
    page_folder = Path(folder).resolve()
    (page_folder / CATALOGUE_ASSETS).mkdir(parents=True, exist_ok=True)
    search = [Path.cwd()] + ([Path(report_folder).resolve()] if report_folder else [])
    assets = _Assets(page_folder, search, on_mesh)
    assets.links, assets.max_mesh_bytes = links, max_mesh_bytes
    page = catalogue_page(report, assets)
    index = page_folder / "index.html"
    write_atomic(index, page.encode("utf-8"), overwrite=True)
    written = {f"{key}.js" for key in assets.meshes.values() if key}
    for stale in (page_folder / CATALOGUE_ASSETS).glob("mesh-*.js"):
        if stale.name not in written:  # a previous, larger catalogue's
            stale.unlink()
    return index
