"""Open pipe stubs made with trimesh, for the bridge tests and ``samples/stubs.ply``."""

from __future__ import annotations

import numpy as np
import trimesh


def _open_top(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """``mesh`` (spanning z in [−length, 0]) without the faces lying in the plane z = 0."""
    top = (np.abs(mesh.vertices[mesh.faces][:, :, 2]) < 1e-9).all(axis=1)
    opened = trimesh.Trimesh(mesh.vertices, mesh.faces[~top], process=False)
    opened.remove_unreferenced_vertices()
    return opened


def stub(radius: float = 10.0, length: float = 30.0, sections: int = 16) -> trimesh.Trimesh:
    """A cylinder along z from −length to 0, open at z = 0 and capped at z = −length."""
    closed = trimesh.creation.cylinder(radius=radius, height=length, sections=sections)
    closed.apply_translation([0, 0, -length / 2])
    return _open_top(closed)


def hollow_stub(
    outer: float = 10.0, inner: float = 8.0, length: float = 30.0, sections: int = 16
) -> trimesh.Trimesh:
    """A pipe of radii ``inner`` < ``outer`` from z = −length to 0, its rim at z = 0 cut away
    (an outer and an inner loop) and its far rim kept."""
    closed = trimesh.creation.annulus(r_min=inner, r_max=outer, height=length, sections=sections)
    closed.apply_translation([0, 0, -length / 2])
    return _open_top(closed)


def placed(mesh: trimesh.Trimesh, origin, direction) -> trimesh.Trimesh:
    """``mesh`` turned so that +z points along ``direction`` and moved to ``origin``."""
    transform = trimesh.geometry.align_vectors([0, 0, 1], np.asarray(direction, float))
    transform[:3, 3] = origin
    moved = mesh.copy()
    moved.apply_transform(transform)
    return moved


def joined(*meshes: trimesh.Trimesh) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and faces of several meshes in one array pair."""
    offsets = np.cumsum([0] + [len(m.vertices) for m in meshes[:-1]])
    vertices = np.concatenate([m.vertices for m in meshes])
    faces = np.concatenate([m.faces + o for m, o in zip(meshes, offsets, strict=True)])
    return vertices, faces


END_CENTRE = (40.0, 0.0, 40.0)
"""The second stub's opening in the 90° pairs: the first opens at the origin facing +z, the
second at END_CENTRE facing −x (the geometry of ``samples/elbow.yaml``)."""


def elbow_pair(sections=(16, 16), maker=stub) -> tuple[np.ndarray, np.ndarray]:
    """Two open stubs at 90°."""
    return joined(
        placed(maker(sections=sections[0]), [0, 0, 0], [0, 0, 1]),
        placed(maker(sections=sections[1]), END_CENTRE, [-1, 0, 0]),
    )


SAMPLE_SECTIONS = (32, 32)
"""``samples/stubs.ply``: two 32-sided stubs of radius 10 and length 30 at 90°."""


def write_sample(path) -> None:
    """Write ``samples/stubs.ply`` (double-precision binary PLY) from :func:`elbow_pair`."""
    from tubejoin.exchange import Surface, encode, write_atomic

    vertices, faces = elbow_pair(SAMPLE_SECTIONS)
    surface = Surface(vertices, faces, double=True)
    write_atomic(path, encode(surface, "ply", {"name": "stubs"}), overwrite=True)


if __name__ == "__main__":  # python tests/bridge_meshes.py regenerates the sample
    from pathlib import Path

    write_sample(Path(__file__).resolve().parent.parent / "samples" / "stubs.ply")
