"""What every built mesh — a joint, a run, a fitting — offers: its name, metadata, encoding,
atomic export and a trimesh view. Subclasses are frozen dataclasses with ``spec`` (``name``,
``units``), ``vertices``, ``faces``, ``groups`` and ``report``."""

from __future__ import annotations

import os
from typing import Any

from ..errors import CheckFailed, OutputExists


class BuiltMesh:
    """Methods shared by :class:`~.joint.Joint`, :class:`~.run.Run` and
    :class:`~.parts.Assembly`."""

    spec: Any
    vertices: Any
    faces: Any
    groups: Any
    report: Any

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def part_count(self) -> int:
        """Parts of a fitting; 1 for a joint or a run."""
        return 1

    @property
    def port_count(self) -> int:
        """Open ends: 2 for a joint."""
        return 2

    @property
    def segment_count(self) -> int:
        """Segments (joints) the mesh is lofted from; an ``arc`` past 90° counts once per
        piece."""
        layout = getattr(self, "layout", None)
        pieces = getattr(layout, "outer_pieces", ())
        return len(pieces) or 1

    @property
    def counts(self) -> dict[str, int]:
        """``parts``, ``ports`` and ``segments``, as ``--json`` reports them."""
        return {
            "parts": self.part_count,
            "ports": self.port_count,
            "segments": self.segment_count,
        }

    @property
    def metadata(self) -> dict[str, Any]:
        """What exporters record: ``name`` and ``units``."""
        return {"name": self.spec.name, "units": self.spec.units}

    @property
    def crease(self) -> float | None:
        """Crease angle (degrees) at which exported normals split within a smoothing group
        (:attr:`tubejoin.exchange.Surface.crease`); ``None`` where the groups follow every
        crease (joints and runs)."""
        return None

    @property
    def texture(self) -> Any:
        """Texture layout of the mesh's vertices (:attr:`tubejoin.Joint.texture`); ``None``
        where there is none."""
        return None

    def encode(self, fmt: str = "stl", *, gltf_frame: str = "metres") -> bytes:
        """The mesh's file contents in format ``fmt`` (``stl``, ``glb``, ``gltf``, ``obj``,
        ``ply``, ``3mf``).

        ``gltf_frame="raw"`` writes glTF without the root node that scales to metres and turns
        +Z up into +Y up (:mod:`tubejoin.exchange.gltf`).

        Parameters
        ----------
        fmt : str
            A key of :data:`tubejoin.exchange.EXPORTERS`.
        gltf_frame : {"metres", "raw"}
            For glTF (``glb``, ``gltf``): scale to metres with +Y up, or the spec's coordinates
            as they are; ignored by the other formats.

        Returns
        -------
        bytes
        """
        from ..exchange import TEXTURED_FORMATS, ExportOptions, Surface, encode, format_of

        fmt = format_of("", fmt)
        options = ExportOptions(gltf_frame=gltf_frame)
        texture = self.texture if fmt in TEXTURED_FORMATS else None
        double = getattr(self, "double", False)  # float64 coordinates where the format can
        surface = Surface(
            self.vertices, self.faces, self.groups, texture, double=double, crease=self.crease
        )
        return encode(surface, fmt, self.metadata, options)

    def export(
        self,
        path: str | os.PathLike[str],
        *,
        fmt: str | None = None,
        overwrite: bool = False,
        gltf_frame: str = "metres",
    ) -> str:
        """Write the mesh atomically to ``path``, the format taken from its extension.

        Parameters
        ----------
        path : str or os.PathLike
            The file to write.
        fmt : str, optional
            A key of :data:`tubejoin.exchange.EXPORTERS`, for a path without a known extension;
            naming another format than a known extension's is an error.
        overwrite : bool
            Replace an existing file.
        gltf_frame : {"metres", "raw"}
            As for :meth:`encode`.

        Raises
        ------
        OutputExists
            When ``path`` exists and ``overwrite`` is false.
        CheckFailed
            When the mesh failed its check (a failed mesh is never written).

        Returns
        -------
        str
            The path written.
        """
        from ..exchange import format_of, write_atomic

        if self.report is not None and not self.report.passed:
            raise CheckFailed(self.report, self.name)
        fmt = format_of(path, fmt)
        if not overwrite and os.path.exists(path):
            raise OutputExists(os.fspath(path))
        write_atomic(path, self.encode(fmt, gltf_frame=gltf_frame), overwrite=overwrite)
        return os.fspath(path)

    def to_trimesh(self) -> Any:
        """The mesh as a ``trimesh.Trimesh``: vertices and faces as built, the spec's units."""
        import trimesh

        mesh = trimesh.Trimesh(vertices=self.vertices, faces=self.faces, process=False)
        mesh.units = self.spec.units
        return mesh
