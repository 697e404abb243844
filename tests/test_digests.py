"""Behaviour does not change unless a commit says so: every sample and the 300+ generated specs
of ``tests/data/corpus.json`` build the STL and GLB bytes, and the check verdicts, recorded for
the installed manifold3d release (see ``tests/digest_corpus.py``, which records them)."""

from __future__ import annotations

import json

import pytest
from digest_corpus import cases, digests_file, outcome


def test_every_case_builds_what_was_recorded() -> None:
    path = digests_file()
    if not path.exists():
        pytest.skip(f"no digests recorded for this manifold3d release ({path.name})")
    recorded = json.loads(path.read_text())
    listed = cases()
    assert sorted(recorded) == sorted(listed), "run: python tests/digest_corpus.py record"
    assert len(listed) >= 320
    changed = [name for name, case in listed.items() if outcome(case) != recorded[name]]
    assert not changed, f"{len(changed)} cases changed: {', '.join(changed[:20])}"
