"""Is the mesh right: manifold3d's status, volume sign, bodies and genus (``manifold``), and no
self-intersection (``intersect``)."""

from .manifold import MAX_LISTED, CheckReport, as_stored, check, describe_faces, to_manifold

__all__ = ["MAX_LISTED", "CheckReport", "as_stored", "check", "describe_faces", "to_manifold"]
