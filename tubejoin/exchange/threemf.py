"""3MF (``.3mf``) through the 3MF Consortium's lib3mf: units, metadata, byte-identical output.

The model is written in the spec's units with the 3MF ``unit`` attribute set from them
(:data:`UNIT_NAMES`), the metadata ``Title`` (the joint's name) and ``Application``, one mesh
object and one build item. lib3mf gives every object, item and the build random production
UUIDs; they are set here from the mesh's bytes (:func:`content_uuids`), and lib3mf's zip entries
carry a fixed 1980 timestamp, so the same joint always gives the same bytes (measured: two builds
of the same spec in separate processes are identical).

Vertices are float32 in lib3mf, written with a fixed number of decimals
(:func:`decimal_precision`): enough that every coordinate reads back within one float32 step of
the part's largest coordinate (lib3mf formats at float32 precision, so a small coordinate may
move by one step; its default of 6 decimals would round a 10 mm joint in metre units to
micrometres). The arrays go to lib3mf's C
interface directly, not through its Python lists (which took 11 s for 1M triangles; this takes
about 1 s, nearly all in lib3mf's writer).
"""

from __future__ import annotations

import ctypes
import hashlib
import math
import os
import uuid
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from .._version import __version__
from ..typed import FloatArray, IntArray

if TYPE_CHECKING:
    from .surface import Surface

UNIT_NAMES = {"mm": "millimeter", "cm": "centimeter", "m": "meter", "in": "inch"}
"""Spec units → 3MF ``unit`` attribute values."""

READ_UNITS = {
    "micron": "um",
    "millimeter": "mm",
    "centimeter": "cm",
    "inch": "in",
    "foot": "ft",
    "meter": "m",
}
"""3MF ``unit`` attribute values → the short names ``tubejoin check`` prints."""

_LIB3MF_UNITS = {
    "micron": "MicroMeter",
    "millimeter": "MilliMeter",
    "centimeter": "CentiMeter",
    "inch": "Inch",
    "foot": "Foot",
    "meter": "Meter",
}

_NAMESPACE = uuid.UUID("6b4f1c2e-3a5d-5e0f-9b7a-0c1d2e3f4a5b")
"""Namespace of the name-based (version 5) UUIDs of :func:`content_uuids`."""


def _wrapper() -> Any:
    import lib3mf

    return lib3mf.get_wrapper()


def content_uuids(vertices: np.ndarray, faces: np.ndarray, name: str) -> tuple[str, str, str]:
    """UUIDs of the mesh object, the build item and the build, from the mesh's bytes and name.

    Version-5 UUIDs of the SHA-256 of the float32 vertices, uint32 faces and the name: the same
    joint always gets the same ones, different joints different ones.
    """
    digest = hashlib.sha256(vertices.tobytes() + faces.tobytes() + name.encode()).hexdigest()
    object_uuid, item_uuid, build_uuid = (
        str(uuid.uuid5(_NAMESPACE, f"{digest}/{part}")) for part in ("object", "item", "build")
    )
    return object_uuid, item_uuid, build_uuid


def decimal_precision(vertices: np.ndarray) -> int:
    r"""Decimals that keep every coordinate within half a float32 step of the largest:
    :math:`\lceil -\log_{10} (\varepsilon_{32} \max |x| / 2) \rceil`, between 6 and 12."""
    largest = float(np.abs(vertices).max()) if vertices.size else 1.0
    if not largest > 0:
        return 6
    wanted = math.ceil(-math.log10(float(np.finfo(np.float32).eps) * largest / 2.0))
    return min(max(wanted, 6), 12)


def export_3mf(surface: Surface, metadata: Mapping[str, Any]) -> bytes:
    """3MF bytes of a mesh (see the module docstring).

    Parameters
    ----------
    surface : Surface
    metadata : mapping
        ``name`` (the ``Title``) and ``units`` (a key of :data:`UNIT_NAMES`).
    """
    import lib3mf

    wrapper = _wrapper()
    name = str(metadata.get("name") or "joint")
    vertices = np.ascontiguousarray(surface.vertices, dtype="<f4")
    faces = np.ascontiguousarray(surface.faces, dtype="<u4")
    model = wrapper.CreateModel()
    unit = UNIT_NAMES[str(metadata.get("units", "mm"))]
    model.SetUnit(getattr(lib3mf.ModelUnit, _LIB3MF_UNITS[unit]))
    group = model.GetMetaDataGroup()
    group.AddMetaData("", "Title", name, "string", False)
    group.AddMetaData("", "Application", f"tubejoin {__version__}", "string", False)
    mesh = model.AddMeshObject()
    mesh.SetName(name)
    wrapper.checkError(
        mesh,
        wrapper.lib.lib3mf_meshobject_setgeometry(
            mesh._handle,
            ctypes.c_uint64(len(vertices)),
            (lib3mf.Position * len(vertices)).from_buffer(vertices),
            ctypes.c_uint64(len(faces)),
            (lib3mf.Triangle * len(faces)).from_buffer(faces),
        ),
    )
    object_uuid, item_uuid, build_uuid = content_uuids(vertices, faces, name)
    mesh.SetUUID(object_uuid)
    item = model.AddBuildItem(mesh, wrapper.GetIdentityTransform())
    item.SetUUID(item_uuid)
    model.SetBuildUUID(build_uuid)
    writer = model.QueryWriter("3mf")
    writer.SetDecimalPrecision(decimal_precision(vertices))
    needed = ctypes.c_uint64(0)
    write = wrapper.lib.lib3mf_writer_writetobuffer
    wrapper.checkError(writer, write(writer._handle, ctypes.c_uint64(0), needed, None))
    data = (ctypes.c_uint8 * needed.value)()
    wrapper.checkError(writer, write(writer._handle, needed, needed, data))
    return bytes(data)


def _mesh_arrays(wrapper: Any, mesh: Any) -> tuple[FloatArray, IntArray]:
    """Vertices ``(n, 3)`` and triangles ``(m, 3)`` of a lib3mf mesh object, through its C
    interface."""
    import lib3mf

    lib = wrapper.lib
    vertices = np.zeros((mesh.GetVertexCount(), 3), dtype="<f4")
    triangles = np.zeros((mesh.GetTriangleCount(), 3), dtype="<u4")
    needed = ctypes.c_uint64(0)
    wrapper.checkError(
        mesh,
        lib.lib3mf_meshobject_getvertices(
            mesh._handle,
            ctypes.c_uint64(len(vertices)),
            needed,
            (lib3mf.Position * len(vertices)).from_buffer(vertices),
        ),
    )
    wrapper.checkError(
        mesh,
        lib.lib3mf_meshobject_gettriangleindices(
            mesh._handle,
            ctypes.c_uint64(len(triangles)),
            needed,
            (lib3mf.Triangle * len(triangles)).from_buffer(triangles),
        ),
    )
    return vertices.astype(np.float64), triangles.astype(np.int64)


def _affine(transform: Any) -> FloatArray:
    """A lib3mf transform as a ``(4, 3)`` matrix: :math:`p' = [p, 1]\\,M` (3MF's row vectors)."""
    return np.array([[transform.Fields[row][col] for col in range(3)] for row in range(4)])


def load_3mf(path: str | os.PathLike[str]) -> tuple[FloatArray, IntArray, str | None]:
    """Every build item's mesh of a 3MF file, with its transforms applied, and the model's units.

    Components objects are followed (their transforms composed). Duplicate vertices are not
    merged here.

    Returns
    -------
    vertices : (n, 3) float
    faces : (m, 3) int
    units : str or None
        A value of :data:`READ_UNITS`.

    Raises
    ------
    Exception
        Whatever lib3mf raises for a file that is not 3MF.
    """
    import lib3mf

    wrapper = _wrapper()
    model = wrapper.CreateModel()
    model.QueryReader("3mf").ReadFromFile(os.fspath(path))
    unit_names = {getattr(lib3mf.ModelUnit, v): k for k, v in _LIB3MF_UNITS.items()}
    units = READ_UNITS.get(unit_names.get(model.GetUnit(), ""))
    pieces: list[tuple[FloatArray, IntArray]] = []

    def add(resource: Any, matrix: FloatArray, depth: int) -> None:
        if depth > 32:
            raise ValueError("components nested deeper than 32 levels")
        if resource.IsMeshObject():
            mesh = model.GetMeshObjectByID(resource.GetResourceID())
            vertices, faces = _mesh_arrays(wrapper, mesh)
            pieces.append((vertices @ matrix[:3] + matrix[3], faces))
        elif resource.IsComponentsObject():
            components = model.GetComponentsObjectByID(resource.GetResourceID())
            for index in range(components.GetComponentCount()):
                component = components.GetComponent(index)
                inner = _affine(component.GetTransform())
                combined = np.vstack([inner[:3] @ matrix[:3], inner[3] @ matrix[:3] + matrix[3]])
                add(component.GetObjectResource(), combined, depth + 1)

    items = model.GetBuildItems()
    while items.MoveNext():
        item = items.GetCurrent()
        add(item.GetObjectResource(), _affine(item.GetObjectTransform()), 0)
    if not pieces:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64), units
    offsets = np.cumsum([0] + [len(v) for v, _ in pieces[:-1]])
    vertices = np.concatenate([v for v, _ in pieces])
    faces = np.concatenate([f + offset for (_, f), offset in zip(pieces, offsets, strict=True)])
    return vertices, faces, units


_RELATIONSHIPS = "{http://schemas.openxmlformats.org/package/2006/relationships}Relationship"
_START_PART = "http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"


def model_unit(path: str | os.PathLike[str]) -> str:
    """The ``unit`` attribute of a 3MF file's model (``millimeter`` when absent, as the 3MF core
    specification defaults), read from the root element alone.

    The model part is the target of the package's ``3dmodel`` start-part relationship in
    ``_rels/.rels``.
    """
    import zipfile
    from xml.etree import ElementTree

    with zipfile.ZipFile(path) as package:
        relations = ElementTree.fromstring(package.read("_rels/.rels"))
        targets = [
            r.get("Target", "")
            for r in relations.iter(_RELATIONSHIPS)
            if r.get("Type") == _START_PART
        ]
        part = (targets[0] if targets else "/3D/3dmodel.model").lstrip("/")
        with package.open(part) as stream:
            for _, element in ElementTree.iterparse(stream, events=("start",)):
                return str(element.get("unit", "millimeter"))
    return "millimeter"
