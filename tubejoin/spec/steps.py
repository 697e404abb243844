"""The turtle steps of a ``start`` + ``steps`` run: :class:`Straight`, :class:`Bend` and
:class:`Reduce`, each validated on construction and walked by
:func:`~tubejoin.geometry.turtle.walk` as its :meth:`turtle_step`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..errors import SpecError
from . import fields
from .model import TubeEnd
from .section import Profile, section_profile

if TYPE_CHECKING:
    from ..geometry.turtle import TurtleStep

__all__ = ["STEP_KINDS", "Bend", "Reduce", "Step", "Straight"]

Vector = tuple[float, float, float]


@dataclass(frozen=True)
class Straight:
    """A straight sleeve of ``length`` along the travel direction; ``samples`` rings along it
    and its ``tolerance`` (``None``: the run's)."""

    length: float
    samples: int | None = None
    tolerance: float | None = None

    def __post_init__(self) -> None:
        fields.store(
            self,
            length=fields.number(self.length, "", exclusive_minimum=0.0),
            samples=fields.optional_integer(self.samples, "samples", minimum=2),
            tolerance=fields.optional_number(self.tolerance, "tolerance", exclusive_minimum=0.0),
        )

    def turtle_step(self) -> TurtleStep:
        """The step as the turtle walks it (:func:`~tubejoin.geometry.turtle.walk`)."""
        from ..geometry.turtle import TurtleStep

        return TurtleStep("straight", length=self.length)


@dataclass(frozen=True)
class Bend:
    """A circular bend of the centre line.

    Attributes
    ----------
    angle : float
        Degrees turned, ``0 < angle < 360``.
    radius : float
        Bend radius of the centre line, larger than the tube radius.
    toward : (3,) float or None
        Direction from the current centre toward the bend's centre of curvature (projected
        perpendicular to the travel direction).
    roll : float or None
        Instead of ``toward``: degrees the previous bend's plane is turned counter-clockwise about
        the travel direction (0 when neither is given: the previous plane).
    samples : int or None
        Rings along each piece of the bend (one piece per 90° or less); ``None``: the run's.
    tolerance : float or None
        The bend's own tolerance (its samples and exact pieces); ``None``: the run's.
    """

    angle: float
    radius: float
    toward: Vector | None = None
    roll: float | None = None
    samples: int | None = None
    tolerance: float | None = None

    def __post_init__(self) -> None:
        angle = fields.number(self.angle, "angle", exclusive_minimum=0.0)
        if angle >= 360.0:
            raise SpecError("angle", f"must be < 360 degrees, got {fields.fmt(angle)}")
        toward = fields.optional_vector(self.toward, "toward", unit=True)
        roll = fields.optional_number(self.roll, "roll")
        if toward is not None and roll is not None:
            raise SpecError("roll", "give toward or roll, not both")
        fields.store(
            self,
            angle=angle,
            radius=fields.number(self.radius, "radius", exclusive_minimum=0.0),
            toward=toward,
            roll=roll,
            samples=fields.optional_integer(self.samples, "samples", minimum=2),
            tolerance=fields.optional_number(self.tolerance, "tolerance", exclusive_minimum=0.0),
        )

    def turtle_step(self) -> TurtleStep:
        """The step as the turtle walks it (:func:`~tubejoin.geometry.turtle.walk`)."""
        from ..geometry.turtle import TurtleStep

        return TurtleStep(
            "bend",
            angle=self.angle,
            bend_radius=self.radius,
            toward=self.toward,
            roll=self.roll,
        )


@dataclass(frozen=True)
class Reduce:
    """A straight joint of ``length`` to a new section: a circle of ``radius`` or a ``profile``
    (the run's bias rule), with ``samples`` rings along it and its ``tolerance`` (``None``: the
    run's)."""

    length: float
    radius: float | None = None
    profile: Profile | None = None
    samples: int | None = None
    tolerance: float | None = None

    def __post_init__(self) -> None:
        profile = section_profile(self.radius, self.profile)
        fields.store(
            self,
            length=fields.number(self.length, "length", exclusive_minimum=0.0),
            radius=fields.optional_number(self.radius, "radius", exclusive_minimum=0.0),
            profile=profile,
            samples=fields.optional_integer(self.samples, "samples", minimum=2),
            tolerance=fields.optional_number(self.tolerance, "tolerance", exclusive_minimum=0.0),
        )

    def turtle_step(self) -> TurtleStep:
        """The step as the turtle walks it (:func:`~tubejoin.geometry.turtle.walk`)."""
        from ..geometry.turtle import TurtleStep

        return TurtleStep(
            "reduce",
            length=self.length,
            size=self.size,
            outline=None if self.circle else self.outline,
        )

    circle = TubeEnd.circle
    outline = TubeEnd.outline
    size = TubeEnd.size


Step = Straight | Bend | Reduce
STEP_KINDS = {"straight": Straight, "bend": Bend, "reduce": Reduce}
