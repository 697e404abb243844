"""JSON Schema (draft 2020-12) of the joint spec, built from the same tables the loader uses.

Editors with YAML language servers use it for completion and checking:
``# yaml-language-server: $schema=tubejoin.schema.json`` at the top of a spec file.
"""

from __future__ import annotations

from typing import Any

from ..geometry.bias import RULES
from ..geometry.parameters import Parameter
from ..geometry.profiles import SHAPES
from . import DEFAULT_SAMPLES, DEFAULT_SEGMENTS, DEFAULT_VOLUME_BAND, NAME_PATTERN, UNITS
from .fit import fit_schema
from .model import PAIRINGS

__all__ = ["spec_schema"]

MIN_WALL = {
    "type": "number",
    "exclusiveMinimum": 0,
    "description": "Thinnest printable wall: a thinner one is a warning (an error with "
    "--strict); default 0.8 mm.",
}

_NUMBER = {"type": "number"}
_VECTOR = {"type": "array", "items": _NUMBER, "minItems": 3, "maxItems": 3}
_RADIUS = {"type": "number", "exclusiveMinimum": 0}
_DIAMETER = {**_RADIUS, "description": "Twice the radius, instead of it."}
_SAMPLES = {"type": "integer", "minimum": 2}


_TOLERANCE = {"type": "number", "exclusiveMinimum": 0}


def _section(*, profile: str | None) -> dict[str, Any]:
    """A ring's section: a circle of ``radius`` or ``diameter`` or, with ``profile`` (its
    description), a closed profile; exactly one."""
    alternatives = [{"required": ["radius"]}, {"required": ["diameter"]}]
    properties: dict[str, Any] = {"radius": _RADIUS, "diameter": _DIAMETER}
    if profile is not None:
        alternatives.append({"required": ["profile"]})
        properties["profile"] = {
            "description": profile,
            "anyOf": [_profile_variant(name) for name in SHAPES],
        }
    return {"oneOf": alternatives, "properties": properties}


def _parameter(parameter: Parameter) -> dict[str, Any]:
    """The schema of one parameter of a bias rule or a profile shape."""
    if parameter.kind == "points":
        point = {"type": "array", "items": _NUMBER, "minItems": 2, "maxItems": 2}
        return {
            "type": "array",
            "items": point,
            "minItems": 3,
            "description": parameter.description,
        }
    schema: dict[str, Any] = {
        "type": "integer" if parameter.kind == "integer" else "number",
        "description": parameter.description,
    }
    if parameter.default is not None:
        schema["default"] = parameter.default
    if parameter.minimum is not None:
        schema["minimum"] = parameter.minimum
    if parameter.exclusive_minimum is not None:
        schema["exclusiveMinimum"] = parameter.exclusive_minimum
    if parameter.maximum is not None:
        schema["maximum"] = parameter.maximum
    return schema


def _profile_variant(name: str) -> dict[str, Any]:
    shape = SHAPES[name]
    properties: dict[str, Any] = {"shape": {"const": name}}
    required: list[str] = ["shape"]
    alternatives = []
    for key, parameter in shape.parameters.items():
        properties[key] = _parameter(parameter)
        if parameter.diameter:
            properties[parameter.diameter] = {
                **_parameter(parameter),
                "description": f"twice the {key}, instead of it",
            }
            if parameter.required:
                alternatives.append(
                    {"oneOf": [{"required": [key]}, {"required": [parameter.diameter]}]}
                )
        elif parameter.required:
            required.append(key)
    return {
        "type": "object",
        "description": shape.summary,
        "additionalProperties": False,
        "required": required,
        "properties": properties,
        **({"allOf": alternatives} if alternatives else {}),
    }


def _tube_end(which: str) -> dict[str, Any]:
    section = _section(profile="A closed profile in the ring frame (u = seam, v = t × u).")
    section["oneOf"] = [*section["oneOf"], {"required": ["fit"]}]
    section["properties"]["fit"] = fit_schema()
    return {
        "type": "object",
        "description": f"The {which} tube's end: its ring and its section (a circle of radius "
        "or diameter, or a profile).",
        "additionalProperties": False,
        "required": ["center", "direction"],
        "oneOf": section["oneOf"],
        "properties": {
            "center": {**_VECTOR, "description": "Centre of the ring."},
            "direction": {
                **_VECTOR,
                "description": "Axis pointing out of this tube toward the joint (any length > 0).",
            },
            **section["properties"],
            "segments": {
                "type": "integer",
                "minimum": 3,
                "description": "Vertices around this end's ring; default: the top-level segments.",
            },
            "extend": {
                "type": "number",
                "minimum": 0,
                "default": 0,
                "description": "Length of a straight stub continuing the tube behind its ring.",
            },
            "wall": {
                "type": "number",
                "exclusiveMinimum": 0,
                "description": "This end's wall thickness; default: the top-level wall.",
            },
        },
    }


def _bias_variant(name: str) -> dict[str, Any]:
    rule = RULES[name]
    return {
        "type": "object",
        "description": rule.summary,
        "additionalProperties": False,
        "required": ["kind", *(p for p, spec in rule.parameters.items() if spec.required)],
        "properties": {
            "kind": {"const": name},
            **{p: _parameter(spec) for p, spec in rule.parameters.items()},
        },
    }


def _joint_form() -> dict[str, Any]:
    """The schema of a single joint (``start``/``end``)."""
    bias_without_kind = {
        "type": "object",
        "additionalProperties": False,
        "not": {"required": ["kind"]},
        "properties": {"scale": _parameter(RULES["linear"].parameters["scale"])},
    }
    return {
        "type": "object",
        "additionalProperties": False,
        "required": ["start", "end"],
        "properties": {
            "name": {
                "type": "string",
                "pattern": NAME_PATTERN.pattern,
                "description": "Output name; default: the file's stem.",
            },
            "units": {"enum": list(UNITS), "default": "mm"},
            "start": _tube_end("start"),
            "end": _tube_end("end"),
            "segments": {"type": "integer", "minimum": 3, "default": DEFAULT_SEGMENTS},
            "samples": {**_SAMPLES, "default": DEFAULT_SAMPLES},
            "seam": {
                **_VECTOR,
                "description": "Direction of ring vertex 0, projected into the start plane.",
            },
            "twist": {"type": "number", "default": 0, "description": "Degrees about t_e."},
            "bias": {
                "description": "Tangent length rule; a rule name or a mapping.",
                "default": {"kind": "linear"},
                "anyOf": [
                    {"enum": list(RULES)},
                    bias_without_kind,
                    *(_bias_variant(name) for name in RULES),
                ],
            },
            "wall": {
                "type": "number",
                "exclusiveMinimum": 0,
                "description": "Wall thickness of a hollow joint at both ends (each end may "
                "give its own).",
            },
            "pairing": {
                "enum": list(PAIRINGS),
                "default": PAIRINGS[0],
                "description": "Which start vertex each slice joins to which end vertex.",
            },
            "keys": {
                "type": "array",
                "items": {
                    "type": "array",
                    "items": {"type": "integer", "minimum": 0},
                    "minItems": 2,
                    "maxItems": 2,
                },
                "description": "Pairs [i, j] the staircase must pass through (monotone).",
            },
            "tolerance": {
                **_TOLERANCE,
                "description": "Largest distance of the mesh from the smooth surface; chooses "
                "the counts not given.",
            },
            "volume_band": {
                "description": "Accepted volume over its centreline estimate: [low, high], or "
                "off to skip that check.",
                "default": list(DEFAULT_VOLUME_BAND),
                "anyOf": [
                    {"const": "off"},
                    {
                        "type": "array",
                        "prefixItems": [{"type": "number", "minimum": 0}, {"type": "number"}],
                        "minItems": 2,
                        "maxItems": 2,
                    },
                ],
            },
            "min_wall": MIN_WALL,
        },
    }


def _shared_properties() -> dict[str, Any]:
    """Fields a run takes as a joint does: name, units, resolution, seam, bias, tolerance,
    wall."""
    joint = _joint_form()["properties"]
    keys = ("name", "units", "segments", "samples", "seam", "bias", "tolerance")
    shared = {key: joint[key] for key in keys}
    wall = {**joint["wall"], "description": "Wall thickness; smaller than every radius."}
    return {**shared, "wall": wall}


def _form(required: list[str], **properties: Any) -> dict[str, Any]:
    return {
        "type": "object",
        "additionalProperties": False,
        "required": required,
        "properties": {**_shared_properties(), **properties},
    }


def _bias_schema(description: str) -> dict[str, Any]:
    return {**_joint_form()["properties"]["bias"], "description": description}


def _path_form() -> dict[str, Any]:
    section = _section(profile="A closed profile instead of a circle (as for start/end).")
    port = {
        "type": "object",
        "description": "One ring of the path.",
        "additionalProperties": False,
        "required": ["center"],
        "oneOf": section["oneOf"],
        "properties": {
            "center": {**_VECTOR, "description": "Centre of the ring."},
            **section["properties"],
            "tangent": {
                **_VECTOR,
                "description": "Direction of travel along the path; default: centripetal "
                "Catmull-Rom (interior ports) or the chord to the neighbour (end ports).",
            },
            "bias": _bias_schema("Bias of the segment leaving this port."),
            "samples": {**_SAMPLES, "description": "Rings along the segment leaving this port."},
            "tolerance": {
                **_TOLERANCE,
                "description": "Tolerance of the segment leaving this port (its samples).",
            },
        },
    }
    return _form(
        ["path"],
        path={"type": "array", "minItems": 2, "items": port},
        closed={
            "type": "boolean",
            "default": False,
            "description": "Join the last port back to the first.",
        },
    )


def _steps_form() -> dict[str, Any]:
    bend = {
        "type": "object",
        "additionalProperties": False,
        "required": ["angle", "radius"],
        "properties": {
            "angle": {
                "type": "number",
                "exclusiveMinimum": 0,
                "exclusiveMaximum": 360,
                "description": "Degrees turned.",
            },
            "radius": {
                "type": "number",
                "exclusiveMinimum": 0,
                "description": "Bend radius of the centre line (> the tube radius).",
            },
            "toward": {**_VECTOR, "description": "Direction toward the centre of curvature."},
            "roll": {
                "type": "number",
                "description": "Degrees the previous bend's plane turns about the travel "
                "direction (instead of toward).",
            },
        },
    }
    section = _section(profile="A closed profile to reduce to instead of a circle.")
    reduce = {
        "type": "object",
        "additionalProperties": False,
        "required": ["length"],
        "oneOf": section["oneOf"],
        "properties": {
            "length": {"type": "number", "exclusiveMinimum": 0},
            **section["properties"],
        },
    }
    samples = {**_SAMPLES, "description": "Rings along this step (each piece of a bend)."}
    tolerance = {**_TOLERANCE, "description": "Tolerance of this step (its samples, its pieces)."}
    kinds = {"straight": {"type": "number", "exclusiveMinimum": 0}, "bend": bend, "reduce": reduce}
    step = {
        "oneOf": [
            {
                "type": "object",
                "additionalProperties": False,
                "required": [kind],
                "properties": {kind: body, "samples": samples, "tolerance": tolerance},
            }
            for kind, body in kinds.items()
        ]
    }
    circle = _section(profile=None)
    start = {
        "type": "object",
        "description": "The run's first ring, a circle.",
        "additionalProperties": False,
        "required": ["center", "direction"],
        "oneOf": circle["oneOf"],
        "properties": {
            "center": {**_VECTOR, "description": "Centre of the ring."},
            "direction": {**_VECTOR, "description": "Direction of travel."},
            **circle["properties"],
        },
    }
    form = _form(
        ["start"],
        start=start,
        steps={"type": "array", "minItems": 1, "items": step},
        bend={**bend, "description": "Short form of steps: [{bend: ...}]."},
    )
    form["oneOf"] = [{"required": ["steps"]}, {"required": ["bend"]}]
    return form


def _parts_form() -> dict[str, Any]:
    blend = {
        "type": "number",
        "minimum": 0,
        "description": "Rolling-ball fillet radius where parts meet (0: a sharp union).",
    }

    def part(form: dict[str, Any]) -> dict[str, Any]:
        properties = {k: v for k, v in form["properties"].items() if k != "units"}
        return {**form, "properties": {**properties, "blend": blend}}

    properties = {k: v for k, v in _shared_properties().items() if k != "seam"}
    properties["blend"] = blend
    return {
        "type": "object",
        "additionalProperties": False,
        "required": ["parts"],
        "properties": {
            **properties,
            "min_wall": MIN_WALL,
            "parts": {
                "type": "array",
                "minItems": 1,
                "description": "Runs and joints whose union is the fitting.",
                "items": {"oneOf": [part(f()) for f in (_joint_form, _path_form, _steps_form)]},
            },
        },
    }


def spec_schema() -> dict[str, Any]:
    """The JSON Schema of a spec: a joint, a ``path`` run, a ``steps`` run or ``parts``."""
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "tubejoin spec",
        "oneOf": [_joint_form(), _path_form(), _steps_form(), _parts_form()],
    }
