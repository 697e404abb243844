"""tubejoin: procedural tube-joint meshes.

Two tube end rings are joined by one cubic hermite spline per slice whose tangents point along the
tubes' axes and whose lengths (the *bias*) follow a chosen rule (S. Williams, 2007, "automatically
biased tangents"). The slices are lofted into a watertight triangle mesh, checked with manifold3d
and exported to STL, glTF/GLB, OBJ or PLY.

>>> import tubejoin
>>> spec = tubejoin.load_spec("samples/elbow.yaml")      # doctest: +SKIP
>>> joint = tubejoin.build(spec)                          # doctest: +SKIP
>>> joint.report.volume, joint.report.genus               # doctest: +SKIP
>>> joint.export("elbow.glb")                             # doctest: +SKIP

A run or a fitting spec builds the same way, to a :class:`Run` or an :class:`Assembly`.

Heavy modules (numpy, trimesh, manifold3d) are imported on first use of these names, so the
command line starts fast.
"""

from importlib import import_module as _import_module
from typing import TYPE_CHECKING

from ._version import __version__

if TYPE_CHECKING:
    from .checks import CheckReport, check
    from .errors import (
        CheckFailed,
        CheckTooLarge,
        MeshError,
        OutputError,
        OutputExists,
        SpecError,
        TubejoinError,
    )
    from .mesh.bridge import bridge
    from .mesh.build import build
    from .mesh.joint import Joint
    from .mesh.parts import Assembly
    from .mesh.run import Run
    from .spec import Spec, TubeEnd, load_spec, parse_spec

_LAZY = {
    "load_spec": "spec",
    "parse_spec": "spec",
    "Spec": "spec",
    "TubeEnd": "spec",
    "build": "mesh.build",
    "bridge": "mesh.bridge",
    "Joint": "mesh.joint",
    "Run": "mesh.run",
    "Assembly": "mesh.parts",
    "check": "checks",
    "CheckReport": "checks",
    "SpecError": "errors",
    "CheckFailed": "errors",
    "CheckTooLarge": "errors",
    "MeshError": "errors",
    "OutputError": "errors",
    "OutputExists": "errors",
    "TubejoinError": "errors",
}

__all__ = [
    "Assembly",
    "CheckFailed",
    "CheckReport",
    "CheckTooLarge",
    "Joint",
    "MeshError",
    "OutputError",
    "OutputExists",
    "Run",
    "Spec",
    "SpecError",
    "TubeEnd",
    "TubejoinError",
    "__version__",
    "bridge",
    "build",
    "check",
    "load_spec",
    "parse_spec",
]


def __dir__() -> list[str]:
    """The documented names (:data:`__all__`), the lazily imported ones included (for ``dir()``
    and completion)."""
    return sorted(__all__)


def __getattr__(name: str) -> object:
    if name in _LAZY:
        return getattr(_import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module 'tubejoin' has no attribute {name!r}")
