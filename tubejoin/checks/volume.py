"""Is the volume the one asked for: a built mesh's volume against its centreline estimate, and
finite geometry at all.

A built mesh's volume :math:`V` is compared with its centreline estimate :math:`V_c` (the
cross-sections swept along the centre curve, :mod:`tubejoin.mesh.volume`); a ratio
:math:`V / V_c` outside the accepted band (the spec's ``volume_band``, by default
:data:`tubejoin.spec.DEFAULT_VOLUME_BAND`) fails the check. A loft that folds into a bow-tie or
turns inside out passes through itself, which the exact self-intersection test finds; the band
is what still catches it when that test is skipped (``self_check=False``), and it refuses a
valid solid that is not the joint asked for: a waist pinched to a sliver (a twist that collapses
the rings) or slices that bulge far outside the sections.

The band arrives validated (the caller validates it as a spec field is validated), so this
module imports nothing from the spec.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..errors import SpecError
from ..text import quantity
from ..typed import FloatArray
from .manifold import CheckReport


def check_volume(
    report: CheckReport, expected: float, band: tuple[float, float] | None
) -> CheckReport:
    """``report`` with ``expected_volume`` set and, when the exact self-intersection test did
    not run (``report.intersections`` is ``None``: ``self_check=False``, or an earlier stage
    failed), a failure when the volume over ``expected`` lies outside ``band``.

    A loft that folds passes through itself, and the exact test finds that; a mesh it passed
    is a valid solid, which the band never refuses (a bulging or pinched joint is still the
    mesh its spec describes). Without the exact test the band is the guard against folds.

    Parameters
    ----------
    report : CheckReport
    expected : float
        The centreline estimate :math:`V_c`.
    band : (low, high) or None
        The accepted ratio, ``0 <= low < high`` (validated by the caller); ``None`` (a band
        turned ``off``) only records ``expected``.

    Returns
    -------
    CheckReport
    """
    report = replace(report, expected_volume=expected)
    if band is None or report.status != "NoError" or not expected > 0:
        return report
    if report.intersections is not None:
        return report
    ratio = report.volume / expected
    low, high = band
    if not low <= ratio <= high:
        # widening the band cannot pass a mesh that fails another check too (a twist of 180°
        # also self-intersects), so the advice is given only when the band is all that failed
        widen = (
            "; for a joint pinched on purpose widen the band: volume_band in the spec, "
            "--volume-band"
        )
        message = (
            f"volume {quantity(report.volume)} is {ratio:.2f} × its centreline estimate "
            f"{quantity(expected)}, outside the volume band {low:g}–{high:g} (a folded or "
            f"inside-out loft{'' if report.failures else widen})"
        )
        report = replace(report, failures=[*report.failures, message])
    return report


def require_finite(vertices: FloatArray, what: str, source: str | None) -> None:
    """Refuse geometry that overflowed (values so large the vertices are not finite).

    Raises
    ------
    SpecError
        ``"the <what>'s geometry overflows …"``, naming ``source``.
    """
    if not np.isfinite(vertices).all():
        raise SpecError(
            "",
            f"the {what}'s geometry overflows (non-finite vertices); use smaller values",
            source,
        )
