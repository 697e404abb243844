"""JSON Schema (draft 2020-12) of the joint spec, built from the same tables the loader uses.

Editors with YAML language servers use it for completion and checking:
``# yaml-language-server: $schema=tubejoin.schema.json`` at the top of a spec file.
"""

from __future__ import annotations

from typing import Any

from ..geometry.bias import RULES, Parameter
from . import DEFAULT_SAMPLES, DEFAULT_SEGMENTS, NAME_PATTERN, UNITS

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


def _tube_end(which: str) -> dict[str, Any]:
    return {
        "type": "object",
        "description": f"The {which} tube's end ring.",
        "additionalProperties": False,
        "required": ["center", "direction", "radius"],
        "properties": {
            "center": {**_VECTOR, "description": "Centre of the ring."},
            "direction": {
                **_VECTOR,
                "description": "Axis pointing out of this tube toward the joint (any length > 0).",
            },
            "radius": {"type": "number", "exclusiveMinimum": 0},
            "extend": {
                "type": "number",
                "minimum": 0,
                "default": 0,
                "description": "Length of a straight stub continuing the tube behind its ring.",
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
                "description": "Wall thickness of a hollow joint; smaller than both radii.",
            },
        },
    }
