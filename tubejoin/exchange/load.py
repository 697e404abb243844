"""Reading mesh files back, for ``tubejoin check``."""

from __future__ import annotations

import os

import numpy as np

from ..errors import TubejoinError
from ..typed import FloatArray, IntArray


class MeshLoadError(TubejoinError):
    """A file could not be read as a triangle mesh."""

    exit_code = 1


def merge_vertices(vertices: FloatArray, faces: IntArray) -> tuple[FloatArray, IntArray]:
    """Merge vertices with exactly equal coordinates (an STL stores each corner separately).

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int

    Returns
    -------
    vertices : (u, 3) float
        The distinct vertices, sorted.
    faces : (m, 3) int
        Re-indexed into them.
    """
    unique, inverse = np.unique(vertices, axis=0, return_inverse=True)
    return unique, inverse.reshape(-1)[faces].astype(np.int64)


def load_mesh(path: str | os.PathLike[str]) -> tuple[FloatArray, IntArray]:
    """Vertices and faces of an STL, GLB/glTF, OBJ or PLY file, duplicate vertices merged.

    Raises
    ------
    MeshLoadError
        For a missing, unreadable or non-mesh file.
    """
    import trimesh

    source = os.fspath(path)
    if not os.path.isfile(source):
        raise MeshLoadError("no such file")
    try:
        mesh = trimesh.load(source, force="mesh", process=False)
    except Exception as error:
        raise MeshLoadError(f"cannot read as a mesh: {type(error).__name__}: {error}") from None
    vertices = np.asarray(getattr(mesh, "vertices", np.zeros((0, 3))), dtype=np.float64)
    faces = np.asarray(getattr(mesh, "faces", np.zeros((0, 3))), dtype=np.int64)
    if faces.ndim != 2 or faces.shape[1] != 3 or not len(faces):
        raise MeshLoadError("holds no triangles")
    return merge_vertices(vertices.reshape(-1, 3), faces)
