"""``batch --scheduler``: the same batch on a real Dask cluster of two worker processes."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from test_batch import INSIDE_OUT, SMALL, invoke, many, straight, write

from tubejoin.batch import InProcessExecutor, Workers, execute, plan, run, triage

distributed = pytest.importorskip("distributed")

from tubejoin.batch.cluster import ClusterError, _check_workers, dask_workers, probe_folder  # noqa: E402

GOOD, INVALID, FAILING = 190, 5, 5


@pytest.fixture(scope="module")
def cluster() -> Iterator[Any]:
    """A scheduler and two single-threaded worker processes (with nannies) on 127.0.0.1."""
    import logging

    with (
        distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=":0",  # any free port: 8787 may be taken
            silence_logs=logging.CRITICAL,
        ) as local,
        distributed.Client(local) as client,
    ):
        yield client


@pytest.fixture(scope="module")
def specs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """200 joints: 190 good, 5 invalid (negative radius), 5 that fail their check."""
    folder = tmp_path_factory.mktemp("specs")
    lines = ["defaults:", "  " + SMALL.replace("\n", "\n  ").rstrip(), "joints:"]
    start = "{center: [0, 0, 0], direction: [0, 0, 1], radius: 3}"
    for k in range(GOOD):
        end = f"{{center: [0, 0, {10 + k}], direction: [0, 0, -1], radius: 3}}"
        lines += [f"  - name: good-{k:03d}", f"    start: {start}", f"    end: {end}"]
    for k in range(INVALID):
        end = "{center: [0, 0, 10], direction: [0, 0, -1], radius: -1}"
        lines += [f"  - name: invalid-{k}", f"    start: {start}", f"    end: {end}"]
    write(folder / "many.yaml", "\n".join(lines) + "\n")
    for k in range(FAILING):  # inside out: the end ring behind the start ring, facing away
        write(folder / f"failing-{k}.yaml", INSIDE_OUT.replace("inside-out", f"failing-{k}"))
    return folder


def expected_statuses() -> dict[str, str]:
    return {
        **{f"good-{k:03d}": "ok" for k in range(GOOD)},
        **{f"invalid-{k}": "invalid" for k in range(INVALID)},
        **{f"failing-{k}": "failed" for k in range(FAILING)},
    }


def address(client: Any) -> str:
    return client.scheduler.address


def files(folder: Path) -> dict[str, bytes]:
    return {path.name: path.read_bytes() for path in sorted(folder.iterdir())}


def rows(report: dict[str, Any], outdir: Path) -> list[dict[str, Any]]:
    """The report's joints without their timings, with paths relative to ``outdir``."""
    return [
        {
            **{key: value for key, value in joint.items() if key != "seconds"},
            "outputs": [os.path.relpath(path, outdir) for path in joint["outputs"]],
        }
        for joint in report["joints"]
    ]


def test_cluster_batch_matches_a_local_one(cluster: Any, specs: Path, tmp_path: Path) -> None:
    local, remote = tmp_path / "local", tmp_path / "remote"
    invoke(specs, "-o", local, "-j", 2, "--report", tmp_path / "local.json")
    result = invoke(
        specs, "-o", remote, "--scheduler", address(cluster), "--report", tmp_path / "r.json"
    )

    assert result.exit_code == 1  # invalid and failing joints
    expected, report = (
        json.loads((tmp_path / "local.json").read_text()),
        json.loads((tmp_path / "r.json").read_text()),
    )
    assert {joint["name"]: joint["status"] for joint in report["joints"]} == expected_statuses()
    assert rows(report, remote) == rows(expected, local)
    counts = ("joints", "ok", "skipped", "invalid", "failed", "error", "not_run", "triangles")
    assert [report["summary"][key] for key in counts] == [200, 190, 0, 5, 5, 0, 0, 190 * 144]
    assert [expected["summary"][key] for key in counts] == [200, 190, 0, 5, 5, 0, 0, 190 * 144]
    assert (report["summary"]["scheduler"], report["summary"]["jobs"]) == (address(cluster), 2)
    assert len(files(remote)) == GOOD
    assert files(remote) == files(local)
    assert result.stdout.startswith("batch: 200 joints: 190 built, 0 skipped, 5 invalid, 5 failed")
    assert result.stderr.count(": failed: ") == FAILING

    again = invoke(specs, "-o", remote, "--scheduler", address(cluster), "--json")
    summary = json.loads(again.stdout)["summary"]
    assert [summary[key] for key in counts] == [200, 0, 190, 5, 5, 0, 0, 0]
    assert files(remote) == files(local)


def test_fail_fast_stops_submitting(cluster: Any, tmp_path: Path) -> None:
    write(tmp_path / "specs" / "a.yaml", INSIDE_OUT.replace("name: inside-out", "name: a"))
    many(tmp_path / "specs", 200)
    out = tmp_path / "out"
    args = ("-o", out, "--scheduler", address(cluster), "--fail-fast", "--json")
    result = invoke(tmp_path / "specs", *args)

    assert result.exit_code == 1
    assert result.stderr.startswith("a (") and ": failed: " in result.stderr
    report = json.loads(result.stdout)
    built = {joint["name"] for joint in report["joints"] if joint["status"] == "ok"}
    assert {path.stem for path in out.iterdir()} == built
    assert 0 < report["summary"]["not_run"] < 200  # the chunks in flight were finished
    assert report["summary"]["not_run"] + len(report["joints"]) == 201


def test_a_worker_killed_mid_run(cluster: Any, specs: Path, tmp_path: Path) -> None:
    """SIGKILL one worker process while it builds a chunk: Dask runs the chunk again, every
    joint is reported once with its status, and no temporary file is left."""
    out = tmp_path / "out"
    out.mkdir()
    items = plan([specs], out)
    killed: list[str] = []

    def kill_a_busy_worker(entry: dict[str, Any]) -> None:
        if killed:
            return
        busy = [worker for worker, keys in cluster.processing().items() if keys]
        if busy:
            pid = cluster.run(os.getpid, workers=[busy[0]])[busy[0]]
            os.kill(pid, signal.SIGKILL)
            killed.append(busy[0])

    with dask_workers(address(cluster), out) as workers:
        results, summary = run(items, workers=workers, on_result=kill_a_busy_worker)

    assert killed
    names = [entry["name"] for entry in results]
    assert sorted(names) == sorted(expected_statuses()) and len(names) == 200
    assert {entry["name"]: entry["status"] for entry in results} == expected_statuses()
    assert {path.name for path in out.iterdir()} == {f"good-{k:03d}.stl" for k in range(GOOD)}
    assert summary.counts["ok"] == GOOD and summary.not_run == 0
    cluster.wait_for_workers(2, timeout=30)  # the nanny restarted it, for the tests after


def test_temporary_files_of_dead_workers_are_removed(tmp_path: Path) -> None:
    """When a worker died (``died()``), the partial files beside the batch's outputs go; other
    files stay."""
    many(tmp_path / "specs", 3)
    out = tmp_path / "out"
    out.mkdir()
    left = out / ".tube-001.stl.a1b2c3d4.part"
    others = [".other.stl.a1b2c3d4.part", ".tube-001.stl.stl.a1b2c3d4.part", "notes.part"]
    for name in [left.name, *others]:
        (out / name).write_bytes(b"partial")
    tasks = [triage(item) for item in plan([tmp_path / "specs"], out)]
    entries = list(execute(tasks, Workers(InProcessExecutor(), died=lambda: True)))
    assert [entry["status"] for entry in entries] == ["ok"] * 3
    built = {f"tube-00{k}.stl" for k in range(3)}
    assert {path.name for path in out.iterdir()} == built | set(others)


def test_probe_names_what_a_worker_cannot_see(tmp_path: Path) -> None:
    assert probe_folder(str(tmp_path / "missing"), "m")["problem"] == "does not exist"
    assert probe_folder(str(tmp_path), "m")["problem"].startswith("is another folder")
    (tmp_path / "m").touch()
    reply = probe_folder(str(tmp_path), "m")
    assert (reply["problem"], reply["pid"]) == ("", os.getpid())

    class Elsewhere:
        """A client whose one worker has a folder of the same name that is not this one."""

        def run(self, function: Any, outdir: str, marker: str, **_: Any) -> dict[str, Any]:
            return {"tcp://127.0.0.1:40000": function(str(tmp_path / "other"), marker)}

    (tmp_path / "other").mkdir()
    with pytest.raises(ClusterError) as raised:
        _check_workers(Elsewhere(), tmp_path)
    message = str(raised.value)
    assert message.startswith(f"output folder {tmp_path} is another folder")
    assert "worker tcp://127.0.0.1:40000 (host " in message
    assert "every worker sees at the same path" in message
    assert not any(path.name.startswith(".tubejoin-probe") for path in tmp_path.iterdir())


def test_scheduler_local(tmp_path: Path) -> None:
    many(tmp_path / "specs", 12)
    result = invoke(tmp_path / "specs", "-o", tmp_path / "out", "--scheduler", "local", "-j", 1)
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith("batch: 12 joints: 12 built, 0 skipped;")
    assert len(list((tmp_path / "out").iterdir())) == 12


def test_scheduler_usage_errors(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import dask

    write(tmp_path / "a.yaml", straight("a"))
    args = (tmp_path / "a.yaml", "-o", tmp_path / "out")
    jobs = invoke(*args, "--scheduler", "tcp://127.0.0.1:9", "-j", 2)
    assert jobs.exit_code == 2 and "-j" in jobs.output and "--scheduler local only" in jobs.output

    with dask.config.set({"distributed.comm.timeouts.connect": "0.5s"}):
        nobody = invoke(*args, "--scheduler", "tcp://127.0.0.1:9")
    assert nobody.exit_code == 2
    assert nobody.stderr.startswith(
        "tubejoin: error: cannot reach the Dask scheduler at tcp://127.0.0.1:9"
    )
    assert len(nobody.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "out" / "a.stl").exists()

    monkeypatch.setitem(sys.modules, "distributed", None)  # as if not installed
    missing = invoke(*args, "--scheduler", "local")
    assert missing.exit_code == 2
    assert (
        missing.stderr == "tubejoin: error: --scheduler needs Dask: pip install 'tubejoin[dask]'\n"
    )


def test_a_scheduler_without_workers(tmp_path: Path) -> None:
    empty = distributed.LocalCluster(
        n_workers=0, processes=False, protocol="tcp", host="127.0.0.1", dashboard_address=":0"
    )
    expected = r"^no Dask worker connected to tcp://127\.0\.0\.1:\d+ within 0\.2 s$"
    with empty, pytest.raises(ClusterError, match=expected):
        dask_workers(empty.scheduler_address, tmp_path, wait=0.2).__enter__()


def test_the_local_path_never_imports_dask(tmp_path: Path) -> None:
    many(tmp_path, 20)
    code = textwrap.dedent(f"""\
        import sys
        from tubejoin.cli import main
        for jobs in ("1", "2"):
            try:
                main(["batch", {str(tmp_path)!r}, "-o", {str(tmp_path / "out")!r} + jobs,
                      "-j", jobs])
            except SystemExit as exit:
                assert exit.code == 0, exit.code
        loaded = [m for m in sys.modules if m.split(".")[0] in ("dask", "distributed")]
        assert not loaded, loaded
        """)
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)
    assert len(list((tmp_path / "out2").iterdir())) == 20
