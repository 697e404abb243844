"""The public facade: :func:`build` dispatches a validated spec to the builder of its form.

It lives above every builder (:mod:`.joint`, :mod:`.run`, :mod:`.parts`), which import nothing
from here. Adding a form touches only :data:`BUILDERS`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ..limits import MAX_VERTICES
from ..spec import Spec
from ..spec.run import PartsSpec, RunSpec
from .output import BuiltMesh


def _joint(spec: Spec, **options: Any) -> BuiltMesh:
    from .joint import build_joint

    return build_joint(spec, **options)


def _run(spec: RunSpec, **options: Any) -> BuiltMesh:
    from .run import build_run

    return build_run(spec, **options)


def _fitting(spec: PartsSpec, **options: Any) -> BuiltMesh:
    from .parts import build_parts

    return build_parts(spec, **options)


BUILDERS: dict[type, Callable[..., BuiltMesh]] = {
    Spec: _joint,
    RunSpec: _run,
    PartsSpec: _fitting,
}
"""The builder of each spec type: a joint, a run, a fitting (each imported when first used,
so a joint's build loads no run or fitting code)."""


def build(
    spec: Spec | RunSpec | PartsSpec,
    *,
    check_mesh: bool = True,
    max_vertices: int = MAX_VERTICES,
    self_check: bool = True,
    volume_band: tuple[float, float] | str | None = None,
) -> BuiltMesh:
    """Build a joint, a run or a fitting from a validated spec.

    Parameters
    ----------
    spec : Spec, RunSpec or PartsSpec
        From :func:`tubejoin.load_spec` or :func:`tubejoin.spec.parse_spec`; a joint gives a
        :class:`~.joint.Joint`, a run a :class:`~.run.Run`, a fitting an
        :class:`~.parts.Assembly`, all with the same ``vertices``, ``faces``, ``report``,
        ``encode`` and ``export``.
    check_mesh : bool
        Run the check (default): manifold3d status, volume sign, bodies, genus and, unless
        ``self_check`` is false, self-intersection (without it, the volume against its
        centreline estimate stands in), all on the vertices rounded to float32 as STL, glTF and
        PLY store them.
        The report is on ``report``; a mesh that failed it can be inspected but not exported.
    max_vertices : int
        Refuse (:class:`SpecError`) a mesh with more vertices than this.
    self_check : bool
        Look for intersecting faces. Skipping it is faster but unsafe: a mesh that passes
        through itself is then written.
    volume_band : (low, high) or "off", optional
        Accepted range of the volume over its centreline estimate where the self-intersection
        test is skipped, instead of the spec's
        ``volume_band`` (default :data:`tubejoin.spec.DEFAULT_VOLUME_BAND`); ``"off"`` skips
        that check, for a joint pinched on purpose.

    Returns
    -------
    Joint, Run or Assembly

    Raises
    ------
    SpecError
        For too many vertices, or values so large that the geometry is not finite.
    """
    builder = next((make for kind, make in BUILDERS.items() if isinstance(spec, kind)), None)
    if builder is None:
        raise TypeError(f"not a spec: {type(spec).__name__}")
    return builder(
        spec,
        check_mesh=check_mesh,
        max_vertices=max_vertices,
        self_check=self_check,
        volume_band=volume_band,
    )
