"""The pipeline: spec → rings/frames → slice splines → loft → check → export.

:func:`build` runs the geometric stages and the check and returns a :class:`Joint`; writing is
left to :meth:`Joint.export`, so a library user decides where bytes go.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from typing import Any

from .checks import CheckReport, check
from .errors import CheckFailed, OutputExists, SpecError
from .loft import loft_hollow, loft_solid
from .rings import JointFrame, joint_frame
from .slices import add_stubs, slice_grid
from .spec import Spec
from .typed import FloatArray, IntArray


@dataclass(frozen=True)
class Joint:
    """A built joint.

    Attributes
    ----------
    spec : Spec
    frame : JointFrame
        Both end frames and the resolved bias parameters.
    vertices : (n, 3) float
    faces : (m, 3) int
        Outward-wound triangles sharing vertices.
    groups : (m,) int
        Smoothing group of each face (walls, caps, rims), used for shading normals.
    report : CheckReport or None
        ``None`` only when built with ``check=False``.
    seconds : float
        Time spent building and checking.
    """

    spec: Spec
    frame: JointFrame
    vertices: FloatArray
    faces: IntArray
    groups: IntArray
    report: CheckReport | None
    seconds: float

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def metadata(self) -> dict[str, Any]:
        """What exporters record: ``name`` and ``units``."""
        return {"name": self.spec.name, "units": self.spec.units}

    def encode(self, fmt: str = "stl") -> bytes:
        """The joint's file contents in format ``fmt`` (``stl``, ``glb``, ``gltf``, ``obj``,
        ``ply``)."""
        from .exchange import Surface, encode, format_of

        surface = Surface(self.vertices, self.faces, self.groups)
        return encode(surface, format_of("", fmt), self.metadata)

    def export(
        self,
        path: str | os.PathLike[str],
        *,
        fmt: str | None = None,
        overwrite: bool = False,
    ) -> str:
        """Write the joint atomically to ``path``, the format taken from its extension.

        Raises
        ------
        OutputExists
            When ``path`` exists and ``overwrite`` is false.
        CheckFailed
            When the joint failed its check (a failed mesh is never written).

        Returns
        -------
        str
            The path written.
        """
        from .exchange import format_of, write_atomic

        if self.report is not None and not self.report.passed:
            raise CheckFailed(self.report, self.name)
        fmt = format_of(path, fmt)
        if not overwrite and os.path.exists(path):
            raise OutputExists(os.fspath(path))
        write_atomic(path, self.encode(fmt), overwrite=overwrite)
        return os.fspath(path)

    def to_trimesh(self) -> Any:
        """The joint as a ``trimesh.Trimesh`` (vertices and faces as built)."""
        import trimesh

        return trimesh.Trimesh(vertices=self.vertices, faces=self.faces, process=False)


def surface_grid(
    spec: Spec, frame: JointFrame, start_radius: float, end_radius: float
) -> FloatArray:
    """The ``(rows, segments, 3)`` grid of one surface of the joint, stubs included."""
    start_ring, end_ring = frame.rings(start_radius, end_radius, spec.segments)
    grid = slice_grid(
        start_ring,
        end_ring,
        frame.start_tangent,
        frame.end_tangent,
        frame.bias_kind,
        frame.bias_params,
        spec.samples,
    )
    return add_stubs(
        grid, frame.start_tangent, frame.end_tangent, spec.start.extend, spec.end.extend
    )


def build_mesh(spec: Spec) -> tuple[JointFrame, FloatArray, IntArray, IntArray]:
    """Frames, vertices, faces and smoothing groups of a joint, unchecked.

    Solid: one surface of radii ``start.radius → end.radius`` with flat caps (genus 0). Hollow:
    that outer surface and an inner one of radii ``r − wall`` built with the same frames and the
    same resolved bias parameters (so the exponential ``L`` is the outer one's), joined by rims
    (genus 1).
    """
    frame = joint_frame(spec)
    outer = surface_grid(spec, frame, spec.start.radius, spec.end.radius)
    if spec.wall is None:
        vertices, faces, groups = loft_solid(outer)
    else:
        inner = surface_grid(
            spec, frame, spec.start.radius - spec.wall, spec.end.radius - spec.wall
        )
        vertices, faces, groups = loft_hollow(outer, inner)
    return frame, vertices, faces, groups


MAX_VERTICES = 8_000_000
"""Default cap on a joint's vertex count, checked before anything is allocated."""


def check_size(spec: Spec, max_vertices: int = MAX_VERTICES) -> None:
    """Refuse a spec whose mesh would exceed ``max_vertices``, before allocating it.

    Raises
    ------
    SpecError
        Naming ``segments`` and the cap.
    """
    count = spec.vertex_count
    if count > max_vertices:
        raise SpecError(
            "segments",
            f"{spec.segments} segments × {spec.samples} samples make {count:,} vertices, more "
            f"than the cap of {max_vertices:,} (raise it with --max-vertices)",
            spec.source,
        )


def build(spec: Spec, *, check_mesh: bool = True, max_vertices: int = MAX_VERTICES) -> Joint:
    """Build a joint from a validated spec.

    Parameters
    ----------
    spec : Spec
        From :func:`tubejoin.load_spec` or :func:`tubejoin.spec.parse_spec`.
    check_mesh : bool
        Run the manifold3d check (default). The report is on :attr:`Joint.report`; a joint that
        failed it can be inspected but not exported.

    max_vertices : int
        Refuse (:class:`SpecError`) a joint with more vertices than this.

    Returns
    -------
    Joint
    """
    check_size(spec, max_vertices)
    started = time.perf_counter()
    frame, vertices, faces, groups = build_mesh(spec)
    report = check(vertices, faces, expected_genus=1 if spec.hollow else 0) if check_mesh else None
    return Joint(spec, frame, vertices, faces, groups, report, time.perf_counter() - started)
