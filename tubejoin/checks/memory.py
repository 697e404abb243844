"""How much memory building and checking a mesh takes, estimated before anything is allocated.

The peak of ``build`` with the full check is manifold3d's copy of the mesh (its halfedge
structure) plus the mesh arrays, the float32-rounded copy that is checked and the check's own
work; all grow linearly with the mesh. The constants are peaks measured above the imports
(``VmHWM``, ``benchmarks/run.py``'s method) on joints of 0.26 to 2 million vertices, rounded up.
"""

from __future__ import annotations

from ..errors import CheckTooLarge

BUILD_BYTES_PER_VERTEX = 240
"""Peak bytes per vertex of building a joint without checking it (measured: 205)."""

CHECK_BYTES_PER_VERTEX = 1150
"""Peak bytes per vertex of building a joint and checking it fully (measured: 940 to 985)."""

CHECK_BYTES_PER_FACE = 600
"""Peak bytes per face of checking a mesh already in memory (manifold3d and the self-check)."""


def build_peak_bytes(vertices: int, *, check: bool = True) -> int:
    """Estimated peak memory of building (and, with ``check``, checking) a joint.

    Parameters
    ----------
    vertices : int
        The joint's vertex count (``Spec.vertex_count``).
    check : bool
    """
    return vertices * (CHECK_BYTES_PER_VERTEX if check else BUILD_BYTES_PER_VERTEX)


def check_peak_bytes(faces: int) -> int:
    """Estimated extra peak memory of :func:`~tubejoin.checks.check` on a loaded mesh."""
    return faces * CHECK_BYTES_PER_FACE


def available_bytes() -> int | None:
    """Memory the system can give without swapping (Linux ``MemAvailable``); ``None`` when
    unknown (other systems), and then nothing is refused."""
    try:
        with open("/proc/meminfo", encoding="ascii") as info:
            for line in info:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None


def _gib(count: int) -> str:
    return f"{count / 2**30:.1f} GiB"


def ensure_fits(needed: int, what: str, advice: str, source: str | None = None) -> None:
    """Raise :class:`~tubejoin.errors.CheckTooLarge` when ``needed`` bytes exceed the
    memory available now.

    Parameters
    ----------
    needed : int
        The estimate (:func:`build_peak_bytes`, :func:`check_peak_bytes`).
    what : str
        What needs it, e.g. ``"600×400 segments × samples (240,002 vertices)"``.
    advice : str
        What the user can do about it.
    source : str, optional
        The spec file, for the message.
    """
    available = available_bytes()
    if available is None or needed <= available:
        return
    raise CheckTooLarge(
        f"{what} need about {_gib(needed)} to build and check, more than the "
        f"{_gib(available)} of memory available; {advice}",
        source,
    )
