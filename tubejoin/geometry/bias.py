r"""Bias rules: how long the end tangents of each slice spline are.

Every slice ``k`` runs from start-ring vertex :math:`A_k` to end-ring vertex :math:`B_k`. Its
tangents point along the tubes' travel directions — :math:`t_s` (``start.direction``) and
:math:`t_e` (``-end.direction``), both unit — and their length, the *bias* :math:`\beta_k`, is
computed separately (S. Williams, 2007, "automatically biased tangents"):

.. math:: m_{0,k} = t_s\,\beta_k, \qquad m_{1,k} = t_e\,\beta_k,
          \qquad d_k = \lVert B_k - A_k \rVert .

**Sign convention.** Each spec ``direction`` points out of its own tube toward the joint. The
source paper prints the second tangent as ``normalize(p2 - p3) * |p2 - p1|`` (the second tube's
outward axis); with the hermite basis of :mod:`~.hermite` that makes the joint arrive
backwards and fold. tubejoin uses the travel direction ``normalize(p3 - p2)``, as the method's
reference implementation does, so :math:`t_e = -\,\text{end.direction}`.

Every rule's tangents are multiplied by ``scale`` (default 1). The rules:

``linear`` (default)
    :math:`\beta = d` — the paper's 4-point linear tube-joint tangent; every slice scales with its
    own gap, so a bend comes out consistently round.
``exponential``
    :math:`\beta = \mu d + (1 - \mu) L (d / L)^{q}` with ``power`` :math:`q = 2`, ``mix``
    :math:`\mu = 0` and ``reference_length`` :math:`L = 3 \bar r` (three times the mean of the
    two radii) by default; with radius-10 tubes this is the reference code's :math:`d^2/30`.
    Outer slices of a bend get relatively longer tangents: a squarer elbow.
``catmull-rom``
    The paper's comparison case on the 4-point set :math:`p_0 = A - t_s\rho`, :math:`p_1 = A`,
    :math:`p_2 = B`, :math:`p_3 = B + t_e\rho`: :math:`m_0 = (p_2 - p_0)/2`,
    :math:`m_1 = (p_3 - p_1)/2`, with ``reach`` :math:`\rho = d` unless given. These tangents
    are not along the tube axes.
``constant``
    :math:`\beta = \ell` (``length``, required).
``arc``
    :math:`\beta = d \cdot 2\tan(\theta/4) / \sin(\theta/2)` with :math:`\theta = \angle(t_s,
    t_e)` (:math:`\beta = d` at :math:`\theta = 0`). Each slice is then the standard cubic
    approximation of a circular arc, so an equal-radius bend is a torus section.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..typed import FloatArray
from .hermite import biased_tangent, normalize
from .parameters import Parameter

TangentRule = Callable[
    [FloatArray, FloatArray, FloatArray, FloatArray, Mapping[str, Any]],
    tuple[FloatArray, FloatArray],
]


@dataclass(frozen=True)
class BiasRule:
    """A named rule: its parameters and the function giving both end tangents.

    Attributes
    ----------
    name, summary : str
    tangents : callable
        ``(A, B, t_s, t_e, params) → (m0, m1)``.
    parameters : mapping of str to Parameter
    derived : callable, optional
        ``mean_radius → {name: value}``: defaults that depend on the mean radius of the two
        rings, filled in where the spec leaves the parameter out.
    splits_past_quarter_turn : bool
        Whether a segment under this rule turning more than 90° is split into pieces of at most
        90° (:func:`tubejoin.mesh.chain.split_arcs`).
    circular : bool
        Whether the slices stand for circular arcs: where a slice's ends and tangents lie on
        one circle, the intended surface is that circle (:mod:`tubejoin.geometry.arcs`), the
        cubic its approximation, and a bend may be split into exact pieces for a tolerance.
    along_axes : bool
        Whether the end tangents point along the tubes' axes, as the method has them; a rule
        whose tangents lean off them (``catmull-rom``'s) would kink a run at its ports, so a run
        refuses it.
    """

    name: str
    summary: str
    tangents: TangentRule
    parameters: Mapping[str, Parameter] = field(default_factory=dict)
    derived: Callable[[float], Mapping[str, float]] | None = None
    splits_past_quarter_turn: bool = False
    circular: bool = False
    along_axes: bool = True

    def resolve(self, given: Mapping[str, float], *, mean_radius: float) -> ResolvedBias:
        """This rule with every parameter filled in: the given value, else the derived one
        (from ``mean_radius``), else the table's default."""
        derived = {} if self.derived is None else self.derived(mean_radius)
        values = []
        for name, parameter in self.parameters.items():
            value = given.get(name, parameter.default)
            if value is None:
                value = derived.get(name)
            values.append((name, value))
        return ResolvedBias(self.name, tuple(values))


@dataclass(frozen=True)
class ResolvedBias:
    """A bias rule with its parameters resolved: everything a slice needs to get its tangents.

    Frozen and hashable (the values are a tuple of ``(name, value)`` pairs in the rule's table
    order), so segments and frames that hold one compare and hash by content.

    Attributes
    ----------
    kind : str
        A key of :data:`RULES`.
    values : tuple of (str, float or None)
        Every parameter of the rule, defaults resolved (``None``: the rule derives it per slice,
        e.g. the ``catmull-rom`` reach).
    """

    kind: str
    values: tuple[tuple[str, float | None], ...]

    @property
    def rule(self) -> BiasRule:
        return RULES[self.kind]

    @property
    def params(self) -> dict[str, float | None]:
        """The parameters as a mapping, e.g. ``{"scale": 1.0}``."""
        return dict(self.values)

    @property
    def splits_past_quarter_turn(self) -> bool:
        """See :attr:`BiasRule.splits_past_quarter_turn`."""
        return self.rule.splits_past_quarter_turn

    @property
    def circular(self) -> bool:
        """See :attr:`BiasRule.circular`."""
        return self.rule.circular

    def tangents(
        self, start_points: ArrayLike, end_points: ArrayLike, t_s: ArrayLike, t_e: ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """End tangents of every slice (:func:`slice_tangents` under this rule).

        Parameters
        ----------
        start_points, end_points : (k, 3) float
        t_s, t_e : (3,) float

        Returns
        -------
        m0, m1 : (k, 3) float
        """
        return slice_tangents(self.kind, start_points, end_points, t_s, t_e, self.params)


def chord_lengths(start_points: ArrayLike, end_points: ArrayLike) -> FloatArray:
    r"""Slice lengths :math:`d_k = \lVert B_k - A_k \rVert`.

    Parameters
    ----------
    start_points, end_points : (k, 3) float

    Returns
    -------
    (k,) float
    """
    return np.linalg.norm(np.asarray(end_points) - np.asarray(start_points), axis=-1)


def tangent_angle(t_s: ArrayLike, t_e: ArrayLike) -> float:
    r""":math:`\theta = \arccos(t_s \cdot t_e)` in radians, computed stably with ``atan2``."""
    a, b = normalize(t_s), normalize(t_e)
    return float(np.arctan2(np.linalg.norm(np.cross(a, b)), np.dot(a, b)))


def linear_bias(chord: FloatArray) -> FloatArray:
    r""":math:`\beta = d`. ``chord``: (k,) float → (k,) float."""
    return np.asarray(chord, dtype=np.float64).copy()


def exponential_bias(
    chord: FloatArray, *, reference_length: float, power: float = 2.0, mix: float = 0.0
) -> FloatArray:
    r""":math:`\beta = \mu d + (1 - \mu) L (d / L)^{q}`. ``chord``: (k,) float → (k,) float."""
    chord = np.asarray(chord, dtype=np.float64)
    return mix * chord + (1.0 - mix) * reference_length * (chord / reference_length) ** power


def arc_bias(chord: FloatArray, theta: float) -> FloatArray:
    r""":math:`\beta = d \cdot 2\tan(\theta/4)/\sin(\theta/2)`, and :math:`\beta = d` as
    :math:`\theta \to 0`. ``chord``: (k,) float → (k,) float."""
    chord = np.asarray(chord, dtype=np.float64)
    if theta < 1e-8:
        return chord.copy()
    return chord * (2.0 * np.tan(theta / 4.0) / np.sin(theta / 2.0))


def _axial(bias_of: Callable[[FloatArray, float, Mapping[str, Any]], FloatArray]) -> TangentRule:
    """Make a tangent rule ``m0 = t_s·β·scale``, ``m1 = t_e·β·scale`` from a bias function."""

    def tangents(
        start_points: FloatArray,
        end_points: FloatArray,
        t_s: FloatArray,
        t_e: FloatArray,
        params: Mapping[str, Any],
    ) -> tuple[FloatArray, FloatArray]:
        chord = chord_lengths(start_points, end_points)
        bias = bias_of(chord, tangent_angle(t_s, t_e), params) * params.get("scale", 1.0)
        shape = np.shape(bias)
        return (
            biased_tangent(np.broadcast_to(t_s, (*shape, 3)), bias),
            biased_tangent(np.broadcast_to(t_e, (*shape, 3)), bias),
        )

    return tangents


def _catmull_rom(
    start_points: FloatArray,
    end_points: FloatArray,
    t_s: FloatArray,
    t_e: FloatArray,
    params: Mapping[str, Any],
) -> tuple[FloatArray, FloatArray]:
    start_points = np.asarray(start_points, dtype=np.float64)
    end_points = np.asarray(end_points, dtype=np.float64)
    reach = params.get("reach")
    if reach is None:
        reach = chord_lengths(start_points, end_points)
    reach = np.asarray(reach, dtype=np.float64)[..., None]
    before = start_points - np.asarray(t_s) * reach  # p0
    after = end_points + np.asarray(t_e) * reach  # p3
    scale = params.get("scale", 1.0)
    return (end_points - before) / 2.0 * scale, (after - start_points) / 2.0 * scale


_SCALE = Parameter("multiplies every tangent", default=1.0, exclusive_minimum=0.0)

RULES: dict[str, BiasRule] = {
    "linear": BiasRule(
        "linear",
        "β = d, the slice's own length (round elbows)",
        _axial(lambda d, theta, p: linear_bias(d)),
        {"scale": _SCALE},
    ),
    "exponential": BiasRule(
        "exponential",
        "β = mix·d + (1 − mix)·L·(d/L)^power (squarer elbows)",
        _axial(
            lambda d, theta, p: exponential_bias(
                d, reference_length=p["reference_length"], power=p["power"], mix=p["mix"]
            )
        ),
        {
            "scale": _SCALE,
            "power": Parameter("exponent q", default=2.0, exclusive_minimum=0.0),
            "mix": Parameter("share μ of the linear bias", default=0.0, minimum=0.0, maximum=1.0),
            "reference_length": Parameter(
                "L; default 3 × the mean of the two radii", exclusive_minimum=0.0
            ),
        },
        derived=lambda mean_radius: {"reference_length": 3.0 * mean_radius},
    ),
    "catmull-rom": BiasRule(
        "catmull-rom",
        "Catmull–Rom tangents on p0 = A − t_s·reach, A, B, p3 = B + t_e·reach",
        _catmull_rom,
        {
            "scale": _SCALE,
            "reach": Parameter("distance of the outer points; default d", exclusive_minimum=0.0),
        },
        along_axes=False,
    ),
    "constant": BiasRule(
        "constant",
        "β = length for every slice",
        _axial(lambda d, theta, p: np.full_like(d, p["length"])),
        {
            "scale": _SCALE,
            "length": Parameter("the tangent length", required=True, exclusive_minimum=0.0),
        },
    ),
    "arc": BiasRule(
        "arc",
        "β = d·2·tan(θ/4)/sin(θ/2): near-circular slices, constant bend radius",
        _axial(lambda d, theta, p: arc_bias(d, theta)),
        {"scale": _SCALE},
        splits_past_quarter_turn=True,
        circular=True,
    ),
}
"""The bias rules by name. Adding a rule touches only this table."""


def slice_tangents(
    kind: str,
    start_points: ArrayLike,
    end_points: ArrayLike,
    t_s: ArrayLike,
    t_e: ArrayLike,
    params: Mapping[str, Any],
) -> tuple[FloatArray, FloatArray]:
    """End tangents of every slice under bias rule ``kind``.

    Parameters
    ----------
    kind : str
        A key of :data:`RULES`.
    start_points, end_points : (k, 3) float
        :math:`A_k` and :math:`B_k` (a single ``(3,)`` pair is accepted too).
    t_s, t_e : (3,) float
        Unit travel directions at the start and the end.
    params : mapping
        The rule's parameters, defaults already resolved (see :func:`resolve_parameters`).

    Returns
    -------
    m0, m1 : (k, 3) float
    """
    rule = RULES[kind]
    return rule.tangents(
        np.asarray(start_points, dtype=np.float64),
        np.asarray(end_points, dtype=np.float64),
        np.asarray(t_s, dtype=np.float64),
        np.asarray(t_e, dtype=np.float64),
        params,
    )


def resolve_bias(kind: str, given: Mapping[str, float], *, mean_radius: float) -> ResolvedBias:
    """Rule ``kind`` with ``given`` parameters and every default resolved
    (:meth:`BiasRule.resolve`)."""
    return RULES[kind].resolve(given, mean_radius=mean_radius)


LINEAR = ResolvedBias("linear", (("scale", 1.0),))
"""The default rule with its default parameters."""
