"""JSON Schema (draft 2020-12) of the joint spec, built from the same tables the loader uses.

Editors with YAML language servers use it for completion and checking:
``# yaml-language-server: $schema=tubejoin.schema.json`` at the top of a spec file.
"""

from __future__ import annotations

from typing import Any

from ..geometry.bias import RULES, Parameter
from ..geometry.profiles import SHAPES, ShapeParameter
from . import DEFAULT_SAMPLES, DEFAULT_SEGMENTS, NAME_PATTERN, UNITS
from .model import PAIRINGS

_NUMBER = {"type": "number"}
_VECTOR = {"type": "array", "items": _NUMBER, "minItems": 3, "maxItems": 3}


def _parameter(parameter: Parameter) -> dict[str, Any]:
    schema: dict[str, Any] = {"type": "number", "description": parameter.description}
    if parameter.default is not None:
        schema["default"] = parameter.default
    if parameter.minimum is not None:
        schema["minimum"] = parameter.minimum
    if parameter.exclusive_minimum is not None:
        schema["exclusiveMinimum"] = parameter.exclusive_minimum
    if parameter.maximum is not None:
        schema["maximum"] = parameter.maximum
    return schema


def _shape_parameter(parameter: ShapeParameter) -> dict[str, Any]:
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
    return schema


def _profile_variant(name: str) -> dict[str, Any]:
    shape = SHAPES[name]
    properties: dict[str, Any] = {"shape": {"const": name}}
    required: list[str] = ["shape"]
    alternatives = []
    for key, parameter in shape.parameters.items():
        properties[key] = _shape_parameter(parameter)
        if parameter.diameter:
            properties[parameter.diameter] = {
                **_shape_parameter(parameter),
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
    return {
        "type": "object",
        "description": f"The {which} tube's end: its ring and its section (a circle of radius "
        "or diameter, or a profile).",
        "additionalProperties": False,
        "required": ["center", "direction"],
        "oneOf": [{"required": ["radius"]}, {"required": ["diameter"]}, {"required": ["profile"]}],
        "properties": {
            "center": {**_VECTOR, "description": "Centre of the ring."},
            "direction": {
                **_VECTOR,
                "description": "Axis pointing out of this tube toward the joint (any length > 0).",
            },
            "radius": {"type": "number", "exclusiveMinimum": 0},
            "diameter": {
                "type": "number",
                "exclusiveMinimum": 0,
                "description": "Twice the radius, instead of it.",
            },
            "profile": {
                "description": "A closed profile in the ring frame (u = seam, v = t × u).",
                "anyOf": [_profile_variant(name) for name in SHAPES],
            },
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


def spec_schema() -> dict[str, Any]:
    """The JSON Schema of a single joint spec."""
    bias_without_kind = {
        "type": "object",
        "additionalProperties": False,
        "not": {"required": ["kind"]},
        "properties": {"scale": _parameter(RULES["linear"].parameters["scale"])},
    }
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "tubejoin joint spec",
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
            "samples": {"type": "integer", "minimum": 2, "default": DEFAULT_SAMPLES},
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
                "type": "number",
                "exclusiveMinimum": 0,
                "description": "Largest distance of the mesh from the smooth surface; chooses "
                "the counts not given.",
            },
        },
    }
