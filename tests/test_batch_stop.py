"""What an interrupted batch reports: the signal that stopped it, and every joint it finished."""

from __future__ import annotations

import signal
from pathlib import Path
from typing import Any

import pytest
from test_signals import small_items

from tubejoin.batch import run
from tubejoin.errors import Interrupted


def test_an_interrupt_by_sigterm_records_sigterm(tmp_path: Path) -> None:
    """The grace period running out (or a second signal) after SIGTERM raises
    ``Interrupted(SIGTERM)`` in the loop; the summary names SIGTERM, not Ctrl-C's SIGINT."""
    items = small_items(tmp_path, 16)
    seen = []

    def terminate_after_two(entry: dict[str, Any]) -> None:
        seen.append(entry)
        if len(seen) == 2:
            raise Interrupted(signal.SIGTERM)

    with pytest.raises(Interrupted) as caught:
        run(items, jobs=1, on_result=terminate_after_two)
    results, summary = caught.value.partial
    assert caught.value.signum == signal.SIGTERM and caught.value.exit_code == 143
    assert summary.interrupted == "SIGTERM"
    assert [entry["name"] for entry in results] == ["j00", "j01"]
    assert summary.not_run == 14
