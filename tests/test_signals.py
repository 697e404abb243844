"""Stopping cleanly: SIGINT and SIGTERM to a running batch (a real process and ``os.kill``),
Ctrl-C in any command, and a reader that closes the pipe early."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tubejoin.batch import plan, run
from tubejoin.batch.stopping import StopRequest, stopping_on_signals
from tubejoin.cli import main
from tubejoin.errors import Interrupted
from tubejoin.exchange import partial_files

JOINTS = 24


def specs(folder: Path, count: int = JOINTS, resolution: str = "96x48") -> Path:
    """``count`` elbows, each a few tenths of a second to build and check."""
    segments, samples = resolution.split("x")
    folder.mkdir(parents=True, exist_ok=True)
    for index in range(count):
        (folder / f"j{index:02d}.yaml").write_text(
            textwrap.dedent(f"""\
            segments: {segments}
            samples: {samples}
            start: {{center: [0, 0, 0], direction: [0, 0, 1], radius: 10}}
            end: {{center: [{40 + index}, 0, 40], direction: [-1, 0, 0], radius: 10}}
            """)
        )
    return folder


def start_batch(
    tmp_path: Path, jobs: int, count: int = JOINTS, resolution: str = "96x48"
) -> tuple[subprocess.Popen, Path]:
    source = specs(tmp_path / "specs", count, resolution)
    out = tmp_path / "out"
    command = [sys.executable, "-m", "tubejoin", "batch", str(source), "-o", str(out)]
    command += ["-j", str(jobs), "--format", "stl,glb", "--report", str(out / "report.json")]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return process, out


def wait_for_first_output(out: Path, process: subprocess.Popen, timeout: float = 60) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if out.is_dir() and any(p.suffix == ".stl" for p in out.iterdir()):
            return
        assert process.poll() is None, process.communicate()
        time.sleep(0.02)
    raise AssertionError("the batch wrote nothing")


def assert_clean(out: Path, joints: int = JOINTS) -> dict[str, Any]:
    """No temporary file anywhere in OUTDIR, and a report whose listed outputs all exist and
    are whole; returns the report."""
    leftovers = [p.name for p in out.iterdir() if p.name.startswith(".")]
    assert leftovers == []
    report = json.loads((out / "report.json").read_text())
    summary = report["summary"]
    listed = [path for joint in report["joints"] for path in joint["outputs"]]
    assert all(Path(path).is_file() and Path(path).stat().st_size > 0 for path in listed)
    names = [joint["name"] for joint in report["joints"]]
    assert names == sorted(names)
    assert summary["joints"] == joints
    assert summary["ok"] + summary["not_run"] == joints
    return report


@pytest.mark.parametrize(
    ("signum", "jobs"),
    [(signal.SIGINT, 2), (signal.SIGTERM, 2), (signal.SIGINT, 1), (signal.SIGTERM, 1)],
    ids=["SIGINT-j2", "SIGTERM-j2", "SIGINT-j1", "SIGTERM-j1"],
)
def test_a_signal_to_the_main_process_stops_the_batch_cleanly(
    tmp_path: Path, signum: int, jobs: int
) -> None:
    process, out = start_batch(tmp_path, jobs)
    wait_for_first_output(out, process)
    sent = time.monotonic()
    os.kill(process.pid, signum)
    stdout, stderr = process.communicate(timeout=60)
    elapsed = time.monotonic() - sent

    assert process.returncode == 128 + signum, stderr
    assert elapsed < 15  # the grace period is 2 s; generous for a shared machine
    word = "interrupted" if signum == signal.SIGINT else "terminated"
    assert stderr.strip().splitlines()[-1] == f"tubejoin: {word}"
    assert "Traceback" not in stderr and "Aborted" not in stderr
    report = assert_clean(out)
    summary = report["summary"]
    assert summary["interrupted"] == signal.Signals(signum).name
    assert summary["passed"] is False
    assert summary["ok"] >= 1 and summary["not_run"] >= 1
    assert f"{summary['not_run']} not run, interrupted by" in stdout
    # the finished joints are kept: a rerun skips them and builds only the rest
    for joint in report["joints"]:
        assert joint["status"] == "ok"
        assert sorted(joint["outputs"]) == sorted(
            str(out / f"{joint['name']}.{fmt}") for fmt in ("stl", "glb")
        )


def test_a_second_signal_exits_at_once(tmp_path: Path) -> None:
    process, out = start_batch(tmp_path, 2)
    wait_for_first_output(out, process)
    os.kill(process.pid, signal.SIGINT)
    time.sleep(0.05)
    sent = time.monotonic()
    os.kill(process.pid, signal.SIGINT)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, stderr
    assert time.monotonic() - sent < 10
    assert_clean(out)


def test_signals_while_the_program_exits_leave_its_exit_status(tmp_path: Path) -> None:
    """A stop signal every few milliseconds from the first until the process is gone: those
    that arrive while the interpreter exits (its default handlers back in place) must not turn
    exit 130 into "killed by SIGINT"."""
    process, out = start_batch(tmp_path, 2)
    wait_for_first_output(out, process)
    sent = 0
    while process.poll() is None and sent < 5000:
        with contextlib.suppress(ProcessLookupError):
            os.kill(process.pid, signal.SIGINT)
        sent += 1
        time.sleep(0.002)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, stderr
    assert sent >= 2
    assert stderr.strip().splitlines()[-1] == "tubejoin: interrupted"
    assert_clean(out)


@settings(
    max_examples=3,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(
    delay=st.floats(0.0, 3.0),
    signum=st.sampled_from([signal.SIGINT, signal.SIGTERM]),
    second=st.none() | st.floats(0.0, 1.0),
)
def test_signals_at_random_moments_leave_nothing_half_done(
    tmp_path_factory: pytest.TempPathFactory, delay: float, signum: int, second: float | None
) -> None:
    tmp_path = tmp_path_factory.mktemp("random")
    process, out = start_batch(tmp_path, 2, count=12, resolution="64x32")
    time.sleep(delay)
    os.kill(process.pid, signum)
    if second is not None:
        time.sleep(second)
        if process.poll() is None:
            os.kill(process.pid, signum)
    _, stderr = process.communicate(timeout=60)
    # -signum is the signal's default action: before tubejoin installed its handlers (nothing
    # started yet), or in interpreter shutdown after the handlers were restored (everything
    # written by then); either way the folder must be as clean as after an orderly stop
    assert process.returncode in (0, 128 + signum, -signum), stderr
    if "Traceback" in stderr:
        # a Ctrl-C in the interpreter's own start-up (runpy finding the package), before any of
        # tubejoin's code runs: Python's own traceback, and nothing started
        assert signum == signal.SIGINT and process.returncode == -signum, stderr
        assert "/tubejoin/" not in stderr and stderr.rstrip().endswith("KeyboardInterrupt")
        assert not out.exists() or not any(out.iterdir())
    if out.is_dir():
        assert [p.name for p in out.iterdir() if p.name.startswith(".")] == []
        if (out / "report.json").exists():
            assert_clean(out, 12)


# --- the library: run(stop=...) and Interrupted ------------------------------------------------


def small_items(tmp_path: Path, count: int = 6) -> list[Any]:
    source = specs(tmp_path / "specs", count, "12x6")
    out = tmp_path / "out"
    out.mkdir()
    return plan([source], out, ("stl",))


def test_a_stop_requested_before_running_builds_nothing(tmp_path: Path) -> None:
    items = small_items(tmp_path)
    stop = StopRequest()
    stop.set()
    results, summary = run(items, jobs=1, stop=stop)
    assert results == [] and summary.not_run == 6
    assert summary.interrupted == "stop requested" and not summary.passed
    assert list((tmp_path / "out").iterdir()) == []


def test_a_stop_during_the_run_starts_no_more_chunks(tmp_path: Path) -> None:
    items = small_items(tmp_path, 16)  # in-process chunks of 16 // 8 = 2 joints
    stop = StopRequest()
    results, summary = run(items, jobs=1, stop=stop, on_result=lambda _: stop.set())
    assert [entry["name"] for entry in results] == ["j00", "j01"]
    assert summary.counts["ok"] == 2 and summary.not_run == 14
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["j00.stl", "j01.stl"]


def test_an_interrupt_keeps_what_finished_and_removes_partial_files(tmp_path: Path) -> None:
    items = small_items(tmp_path, 16)
    # what a write killed half-way leaves behind
    stray = tmp_path / "out" / ".j09.stl.abcd1234.part"
    stray.write_bytes(b"half")
    seen = []

    def interrupt_after_three(entry: dict[str, Any]) -> None:
        seen.append(entry)
        if len(seen) == 3:
            raise KeyboardInterrupt

    with pytest.raises(Interrupted) as caught:
        run(items, jobs=1, on_result=interrupt_after_three)
    results, summary = caught.value.partial
    assert caught.value.exit_code == 130
    # j03 shared j02's chunk: written, so reported, though the interrupt came before its entry
    assert [entry["name"] for entry in results] == ["j00", "j01", "j02", "j03"]
    assert summary.interrupted == "SIGINT" and summary.not_run == 12
    assert not stray.exists()
    assert partial_files(path for item in items for _, path in item.outputs) == []


def test_temporary_files_match_only_the_names_asked_for(tmp_path: Path) -> None:
    for name in (".a.stl.abcdefgh.part", ".a.stl.glb.abcdefgh.part", ".b.stl.abcdefgh.part"):
        (tmp_path / name).write_bytes(b"")
    (tmp_path / "a.stl").write_bytes(b"")
    found = partial_files([tmp_path / "a.stl", tmp_path / "c.stl"])
    assert found == [tmp_path / ".a.stl.abcdefgh.part"]


def test_the_first_signal_asks_the_second_raises() -> None:
    with stopping_on_signals(grace=30) as stop:
        signal.raise_signal(signal.SIGTERM)
        assert stop.is_set() and stop.reason == "SIGTERM"
        with pytest.raises(Interrupted) as caught:
            signal.raise_signal(signal.SIGINT)
    assert caught.value.signum == signal.SIGTERM and caught.value.exit_code == 143
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL  # restored


def test_the_grace_period_running_out_interrupts() -> None:
    with stopping_on_signals(grace=0.05) as stop, pytest.raises(Interrupted):
        signal.raise_signal(signal.SIGINT)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline:
            time.sleep(0.01)
    assert stop.reason == "SIGINT"


def test_an_ignored_signal_stays_ignored() -> None:
    previous = signal.signal(signal.SIGTERM, signal.SIG_IGN)
    try:
        with stopping_on_signals() as stop:
            signal.raise_signal(signal.SIGTERM)
            assert not stop.is_set()
    finally:
        signal.signal(signal.SIGTERM, previous)


# --- every command: Ctrl-C and a closed pipe ---------------------------------------------------


def test_ctrl_c_in_a_command_is_one_line_and_exit_130(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import tubejoin.mesh.build

    def interrupted(*args: Any, **kwargs: Any) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(tubejoin.mesh.build, "build", interrupted)
    spec = specs(tmp_path / "specs", 1, "12x6") / "j00.yaml"
    result = CliRunner().invoke(main, ["build", str(spec), "-o", str(tmp_path / "x.stl")])
    assert result.exit_code == 130
    assert result.output == "tubejoin: interrupted\n"
    assert not (tmp_path / "x.stl").exists()


@pytest.mark.parametrize(
    "arguments",
    [["schema"], ["batch", "{specs}", "-o", "{out}", "-j", "1", "--json"]],
    ids=["schema", "batch-json"],
)
def test_a_closed_pipe_ends_quietly(tmp_path: Path, arguments: list[str]) -> None:
    source = specs(tmp_path / "specs", 3, "12x6")
    command = [
        a.format(specs=source, out=tmp_path / "out") for a in [sys.executable, "-m", "tubejoin"]
    ]
    command += [a.format(specs=source, out=tmp_path / "out") for a in arguments]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    process.stdout.close()  # the reader is gone before anything is printed: `| head -0`
    _, stderr = process.communicate(timeout=60)
    assert stderr == b""
    assert process.returncode == 141
