"""Reading mesh files back, for ``tubejoin check``, ``preview`` and ``bridge``.

Each format is a function ``path -> (vertices, faces)`` registered in :data:`LOADERS` under the
file extension it owns, as :data:`tubejoin.exchange.EXPORTERS` registers the writers; the
extensions :func:`load_mesh` reads (:data:`MESH_SUFFIXES`) are that table's keys. STL, glTF/GLB,
OBJ and PLY are read by trimesh (glTF with its scene graph applied, so in metres and +Y up like
any viewer shows them), 3MF by lib3mf (build items' transforms applied).
:func:`declared_units` says what unit a file's coordinates are in, when the file says so.
"""

from __future__ import annotations

import json
import os
import struct
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..errors import TubejoinError
from ..typed import FloatArray, IntArray


class MeshLoadError(TubejoinError):
    """A file could not be read as a triangle mesh."""

    exit_code = 1


Loader = Callable[[str], tuple[FloatArray, IntArray]]
"""``path -> (vertices (n, 3) float, faces (m, 3) int)`` as the file stores them, duplicates not
merged; raises :class:`MeshLoadError` for a file the format cannot read."""


def _trimesh_mesh(source: str) -> tuple[FloatArray, IntArray]:
    import trimesh

    mesh = trimesh.load(source, force="mesh", process=False)
    vertices = np.asarray(getattr(mesh, "vertices", np.zeros((0, 3))), dtype=np.float64)
    faces = np.asarray(getattr(mesh, "faces", np.zeros((0, 3))), dtype=np.int64)
    return vertices.reshape(-1, 3), faces


def _load_obj(source: str) -> tuple[FloatArray, IntArray]:
    """Vertices and faces of every object of an OBJ file, through trimesh's parser alone.

    ``trimesh.load`` would wrap an OBJ with ``vt`` lines in texture visuals, whose copy needs
    Pillow; only the geometry is wanted here, so the parsed arrays are stacked directly.
    """
    from trimesh.exchange.obj import load_obj

    with open(source, "rb") as stream:
        parsed = load_obj(stream, skip_materials=True)
    parts = list(parsed.get("geometry", {}).values()) or [parsed]
    vertices = [np.asarray(part["vertices"], dtype=np.float64).reshape(-1, 3) for part in parts]
    offsets = np.cumsum([0] + [len(v) for v in vertices[:-1]])
    faces = [
        np.asarray(part["faces"], dtype=np.int64).reshape(-1, 3) + offset
        for part, offset in zip(parts, offsets, strict=True)
    ]
    return np.concatenate(vertices), np.concatenate(faces)


def _reading(name: str, read: Callable[[str], tuple[FloatArray, IntArray]]) -> Loader:
    """A loader of format ``name`` that reports any failure of ``read`` as ``not a mesh file:
    cannot read it as NAME (why)``."""

    def load(source: str) -> tuple[FloatArray, IntArray]:
        try:
            return read(source)
        except Exception as error:
            # an ImportError is trimesh reaching for an optional decoder, not the file's fault
            detail = "" if isinstance(error, ImportError) else f" ({error})"
            raise MeshLoadError(f"not a mesh file: cannot read it as {name}{detail}") from None

    return load


def _3mf(source: str) -> tuple[FloatArray, IntArray]:
    from .threemf import load_3mf

    try:
        vertices, faces, _ = load_3mf(source)
    except Exception as error:
        raise MeshLoadError(f"cannot read as 3MF: {error}") from None
    return vertices, faces


LOADERS: dict[str, Loader] = {
    "stl": _reading("STL", _trimesh_mesh),
    "glb": _reading("GLB", _trimesh_mesh),
    "gltf": _reading("GLTF", _trimesh_mesh),
    "obj": _reading("OBJ", _load_obj),
    "ply": _reading("PLY", _trimesh_mesh),
    "3mf": _3mf,
}
"""Format name (the file extension, lower case) → loader; the same names as
:data:`tubejoin.exchange.EXPORTERS`, so every file tubejoin writes it reads back."""

MESH_SUFFIXES = tuple(f".{name}" for name in LOADERS)
"""The extensions :func:`load_mesh` reads."""

GLTF_SUFFIXES = (".glb", ".gltf")
"""The extensions of glTF files, whose coordinates are metres and +Y up (glTF 2.0 §3.4)."""


def merge_vertices(
    vertices: FloatArray, faces: IntArray, *, keep_order: bool = False
) -> tuple[FloatArray, IntArray]:
    """Merge vertices with exactly equal coordinates (an STL stores each corner separately).

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    keep_order : bool
        Keep the distinct vertices in the order of their first appearance (so a mesh without
        duplicates keeps its indices) instead of sorted.

    Returns
    -------
    vertices : (u, 3) float
        The distinct vertices, sorted or in first-appearance order; their coordinates are the
        input's, bit for bit.
    faces : (m, 3) int
        Re-indexed into them.
    """
    unique, first, inverse = np.unique(vertices, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.reshape(-1)
    if keep_order:
        order = np.argsort(first, kind="stable")
        rank = np.empty_like(order)
        rank[order] = np.arange(len(order))
        unique, inverse = vertices[first[order]], rank[inverse]
    return unique, inverse[faces].astype(np.int64)


def load_mesh(
    path: str | os.PathLike[str], *, keep_order: bool = False
) -> tuple[FloatArray, IntArray]:
    """Vertices and faces of an STL, GLB/glTF, OBJ, PLY or 3MF file, duplicate vertices merged.

    ``keep_order`` is passed to :func:`merge_vertices`.

    Raises
    ------
    MeshLoadError
        For a missing, unreadable or non-mesh file.
    """
    source = os.fspath(path)
    suffix = Path(source).suffix.lower()
    if os.path.isdir(source):
        raise MeshLoadError("is a directory")
    if not os.path.isfile(source):
        raise MeshLoadError("no such file")
    if suffix in (".yaml", ".yml"):
        raise MeshLoadError("not a mesh file but a spec: build it with tubejoin build")
    if suffix not in MESH_SUFFIXES:
        raise MeshLoadError(
            f"not a mesh file: unknown extension {suffix or '(none)'}; expected one of "
            + ", ".join(MESH_SUFFIXES)
        )
    vertices, faces = LOADERS[suffix[1:]](source)
    if faces.ndim != 2 or faces.shape[1] != 3 or not len(faces):
        raise MeshLoadError("holds no triangles")
    return merge_vertices(vertices, faces, keep_order=keep_order)


def stores_double(path: str | os.PathLike[str]) -> bool:
    """Whether a mesh file stores its vertex coordinates in double precision: a PLY whose
    header declares ``x`` as ``double`` (or ``float64``). STL and glTF store float32.
    """
    if os.fspath(path).lower().endswith(".ply"):
        with open(path, "rb") as stream:
            header = stream.read(4096).split(b"end_header", 1)[0]
        return any(
            line.split()[1:3] in ([b"double", b"x"], [b"float64", b"x"])
            for line in header.splitlines()
            if line.startswith(b"property")
        )
    return False


def _gltf_tree(path: Path) -> dict:
    """The JSON tree of a ``.gltf`` or ``.glb`` file (only the header and JSON chunk are read)."""
    with open(path, "rb") as stream:
        head = stream.read(20)
        if head[:4] == b"glTF":
            (length,) = struct.unpack("<I", head[12:16])
            text = stream.read(length)
        else:
            text = head + stream.read()
    tree = json.loads(text)
    return tree if isinstance(tree, dict) else {}


def _gltf_extras(path: Path) -> dict:
    """``asset.extras`` of a glTF/GLB file (tubejoin records ``units``, ``name`` and ``frame``
    there); empty for an unreadable file or none."""
    try:
        extras = _gltf_tree(path).get("asset", {}).get("extras", {})
    except Exception:
        return {}
    return extras if isinstance(extras, dict) else {}


def declared_units(path: str | os.PathLike[str]) -> str | None:
    """The unit of a mesh file's coordinates, as the file declares it, or ``None``.

    * 3MF: the model's ``unit`` attribute (``mm``, ``cm``, ``m``, ``in``, ``um``, ``ft``);
    * glTF/GLB: metres (glTF 2.0 §3.4: coordinates after the scene graph are metres), except a
      file tubejoin wrote with ``--gltf-frame raw``, whose ``asset.extras`` say its numbers are
      in the spec's ``units``;
    * STL, OBJ, PLY: ``None`` (the formats have no units).

    An unreadable file gives ``None`` (:func:`load_mesh` reports why it cannot be read).
    """
    source = Path(path)
    suffix = source.suffix.lower()
    try:
        if suffix == ".3mf":
            from .threemf import READ_UNITS, model_unit

            return READ_UNITS.get(model_unit(source))
        if suffix in GLTF_SUFFIXES:
            extras = _gltf_extras(source)
            if extras.get("frame") == "raw":
                units = extras.get("units")
                return str(units) if isinstance(units, str) else None
            return "m"
    except Exception:
        return None
    return None


def z_up(path: str | os.PathLike[str], vertices: FloatArray) -> FloatArray:
    """Vertices of a loaded mesh turned into tubejoin's +Z-up frame, for drawing.

    glTF is +Y up (glTF 2.0 §3.4), so a glTF/GLB file's coordinates after its scene graph are
    turned by +90° about x, :math:`(x, y, z) \\mapsto (x, -z, y)` — the inverse of the root
    node's rotation that tubejoin writes by default. A file written with ``--gltf-frame raw``
    (``asset.extras.frame == "raw"``) holds the spec's +Z-up numbers and is returned as it is,
    as are the other formats, which have no declared up axis.

    Parameters
    ----------
    path : path-like
        The file the vertices came from.
    vertices : (n, 3) float

    Returns
    -------
    (n, 3) float
    """
    if Path(path).suffix.lower() not in GLTF_SUFFIXES:
        return vertices
    if _gltf_extras(Path(path)).get("frame") == "raw":
        return vertices
    return np.stack([vertices[:, 0], -vertices[:, 2], vertices[:, 1]], axis=1)


def _tubejoin_root_unit(matrix: FloatArray) -> str | None:
    r"""The unit ``u`` whose root node tubejoin writes with ``--gltf-frame metres`` when
    ``matrix`` (a mesh's ``(4, 4)`` world transform) is that node's
    :math:`s_u R_x(-90°)` (:data:`~tubejoin.exchange.gltf.METRES_PER_UNIT`), else ``None``.

    The comparison allows :math:`10^{-9} s_u` per entry, far below float32's resolution, for a
    quaternion written with fewer digits by another tool.
    """
    from .gltf import METRES_PER_UNIT

    turn = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
    for unit, scale in METRES_PER_UNIT.items():
        expected = np.eye(4)
        expected[:3, :3] = scale * turn
        if np.allclose(matrix, expected, rtol=0.0, atol=1e-9 * scale):
            return unit
    return None


def _gltf_local(source: str) -> tuple[FloatArray, IntArray, str] | None:
    """The mesh data of a glTF/GLB file of one mesh placed as tubejoin places it (a root node
    of :func:`_tubejoin_root_unit`), in that unit; ``None`` for any other file."""
    import trimesh

    try:
        scene = trimesh.load(source, force="scene", process=False)
        (node,) = scene.graph.nodes_geometry
        matrix, name = scene.graph[node]
        mesh = scene.geometry[name]
        unit = _tubejoin_root_unit(np.asarray(matrix, dtype=np.float64))
        vertices = np.asarray(mesh.vertices, dtype=np.float64).reshape(-1, 3)
        faces = np.asarray(mesh.faces, dtype=np.int64).reshape(-1, 3)
    except Exception:
        return None
    if unit is None or not len(faces):
        return None
    return vertices, faces, unit


def load_placed(
    path: str | os.PathLike[str], *, keep_order: bool = False
) -> tuple[FloatArray, IntArray, str | None, str | None]:
    """A mesh file's vertices in tubejoin's frame (+Z up, in the file's units), so that writing
    them back with those units and frame places them as the file did.

    * glTF/GLB of one mesh under tubejoin's root node (``--gltf-frame metres``, any unit): the
      mesh data as stored, bit for bit, in that node's unit, frame ``metres``;
    * other glTF/GLB: the scene graph applied (metres, +Y up) and turned +Z up by :func:`z_up`
      (a permutation and a negation: exact), in metres, frame ``metres``; a file written with
      ``--gltf-frame raw`` as it is, in its recorded units, frame ``raw``;
    * 3MF: build items' transforms applied, the model's unit; STL, OBJ, PLY: as stored, no
      units. Their frame is ``None``.

    Parameters
    ----------
    path : path-like
    keep_order : bool
        Passed to :func:`merge_vertices`.

    Returns
    -------
    vertices : (n, 3) float
    faces : (m, 3) int
    units : str or None
        As :func:`declared_units` names them.
    gltf_frame : {"metres", "raw"} or None
        For glTF/GLB files: the ``--gltf-frame`` that writes the vertices back in place.

    Raises
    ------
    MeshLoadError
        As :func:`load_mesh`.
    """
    source = os.fspath(path)
    gltf = Path(source).suffix.lower() in GLTF_SUFFIXES
    local = _gltf_local(source) if gltf and os.path.isfile(source) else None
    if local is not None:
        vertices, faces, unit = local
        return (*merge_vertices(vertices, faces, keep_order=keep_order), unit, "metres")
    vertices, faces = load_mesh(source, keep_order=keep_order)
    frame = None
    if gltf:
        frame = "raw" if _gltf_extras(Path(source)).get("frame") == "raw" else "metres"
    return z_up(source, vertices), faces, declared_units(source), frame
