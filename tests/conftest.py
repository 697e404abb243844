"""Shared fixtures: the bundled samples and small builders."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import pytest
import yaml

import tubejoin
from tubejoin.spec import parse_spec

ROOT = Path(__file__).resolve().parent.parent
SAMPLES = ROOT / "samples"
SPEC_SAMPLES = sorted(
    p for p in SAMPLES.glob("*.yaml") if "joints" not in yaml.safe_load(p.read_text())
)


def sample_data(name: str) -> dict[str, Any]:
    """A sample spec as plain data (parsed independently of tubejoin's loader)."""
    return yaml.safe_load((SAMPLES / f"{name}.yaml").read_text())


def with_changes(data: dict[str, Any], **changes: Any) -> dict[str, Any]:
    """A deep copy of ``data`` with top-level keys replaced (``None`` removes a key)."""
    result = copy.deepcopy(data)
    for key, value in changes.items():
        if value is None:
            result.pop(key, None)
        else:
            result[key] = value
    return result


def build_data(data: dict[str, Any], **changes: Any) -> tubejoin.Joint:
    """Build a joint from plain spec data."""
    return tubejoin.build(parse_spec(with_changes(data, **changes), default_name="test"))


@pytest.fixture
def elbow_data() -> dict[str, Any]:
    return sample_data("elbow")
