"""One result type for ``build --json``, ``bridge --json`` and a batch report's joints."""

from __future__ import annotations

import dataclasses
import json
import pickle
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner
from conftest import SAMPLES
from test_batch import INSIDE_OUT, straight, write

from tubejoin.batch import PROBLEMS, STATUSES, Summary, plan, run
from tubejoin.cli import bridge as bridge_cli
from tubejoin.cli import build as build_cli
from tubejoin.cli import main
from tubejoin.results import BuildResult, Resolution, Status


def captured(monkeypatch: pytest.MonkeyPatch, module: Any) -> list[BuildResult]:
    """The results the command in ``module`` hands to ``finish_build``."""
    results: list[BuildResult] = []
    finish = module.finish_build

    def capture(result: BuildResult, *args: Any, **kwargs: Any) -> None:
        results.append(result)
        finish(result, *args, **kwargs)

    monkeypatch.setattr(module, "finish_build", capture)
    return results


def test_build_bridge_and_batch_give_the_same_type(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    built = captured(monkeypatch, build_cli)
    bridged = captured(monkeypatch, bridge_cli)
    runner = CliRunner()
    elbow = SAMPLES / "elbow.yaml"
    out = runner.invoke(main, ["build", str(elbow), "-o", f"{tmp_path}/", "--json"])
    assert out.exit_code == 0, out.output
    assert json.loads(out.stdout) == built[0].to_dict()
    stubs = SAMPLES / "stubs.ply"
    out = runner.invoke(main, ["bridge", str(stubs), "-o", str(tmp_path / "b.ply"), "--json"])
    assert out.exit_code == 0, out.output
    assert json.loads(out.stdout) == bridged[0].to_dict()
    specs = tmp_path / "specs"
    write(specs / "good.yaml", straight("good"))
    write(specs / "bad.yaml", straight("bad", radius=-1))
    write(specs / "inside-out.yaml", INSIDE_OUT)
    (tmp_path / "out").mkdir()
    entries, summary = run(plan([specs], tmp_path / "out", ("stl",)), jobs=1)
    results = [*built, *bridged, *entries]
    assert all(type(result) is BuildResult for result in results)
    assert [result.status for result in results] == [
        Status.OK,
        Status.OK,
        Status.INVALID,
        Status.OK,
        Status.FAILED,
    ]
    assert summary.counts == {"ok": 1, "skipped": 0, "invalid": 1, "failed": 1, "error": 0}


def every_field() -> BuildResult:
    from tubejoin.checks import CheckReport

    fields = {field.name for field in dataclasses.fields(CheckReport)}
    report = CheckReport(**{name: None for name in fields})
    return BuildResult(
        name="elbow",
        source="elbow.yaml",
        status=Status.FAILED,
        output="elbow.stl",
        format="stl",
        encoding={"precision": "float32", "units": "mm"},
        message="mesh check failed",
        outputs=["out/elbow.stl"],
        counts={"triangles": 12, "volume": 1.5, "genus": 0},
        report=report,
        resolution=Resolution(12, 16, 8, 0.25),
        seconds=0.5,
    )


def test_to_dict_carries_every_field() -> None:
    result = every_field()
    data = result.to_dict()
    assert list(data) == [
        *("name", "source", "output", "format", "precision", "units", "status", "message"),
        *("outputs", "triangles", "volume", "genus", "check", "start_segments", "end_segments"),
        *("samples", "deviation", "seconds"),
    ]
    assert type(data["status"]) is str
    back = BuildResult(
        name=data["name"],
        source=data["source"],
        status=Status(data["status"]),
        output=data["output"],
        format=data["format"],
        encoding={key: data[key] for key in result.encoding},
        message=data["message"],
        outputs=data["outputs"],
        counts={key: data[key] for key in result.counts},
        report=result.report,
        resolution=Resolution(
            *(data[key] for key in ("start_segments", "end_segments", "samples", "deviation"))
        ),
        seconds=data["seconds"],
    )
    assert back == result
    assert data["check"] == result.report.to_dict()
    assert json.loads(json.dumps(data)) == data
    assert dict(result) == data and result["status"] == "failed" and "outputs" in result
    assert pickle.loads(pickle.dumps(result)) == result  # batch workers send results back


def test_fields_that_do_not_apply_stay_out_of_the_json() -> None:
    batch_entry = BuildResult("a", "a.yaml", Status.SKIPPED, outputs=[], counts={"genus": None})
    assert list(batch_entry.to_dict()) == [
        *("name", "source", "status", "message", "outputs", "genus", "seconds"),
    ]
    failed_build = BuildResult("a", "a.yaml", Status.FAILED, output=None, format="stl")
    assert failed_build.to_dict()["output"] is None


def test_status_is_its_string() -> None:
    assert tuple(Status) == STATUSES
    assert [str(status) for status in Status] == ["ok", "skipped", "invalid", "failed", "error"]
    assert Status.OK == "ok" and f"{Status.FAILED}: x" == "failed: x"
    assert json.dumps({Status.ERROR: Status.ERROR}) == '{"error": "error"}'
    assert [status for status in Status if status.is_problem] == list(PROBLEMS)
    summary = Summary(joints=2)
    summary.counts[Status.OK] += 1
    summary.counts[Status.FAILED] += 1
    assert summary.to_dict()["ok"] == 1 and not summary.passed
    assert summary.line().startswith("batch: 2 joints: 1 built, 0 skipped, 1 failed;")
    one = Summary(joints=1, triangles=1)
    one.counts[Status.OK] = 1
    assert one.line() == "batch: 1 joint: 1 built, 0 skipped; 1 triangle; 0.0 s"
