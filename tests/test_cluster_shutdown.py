"""``batch --scheduler local``: what the cluster logs while it closes is not shown."""

from __future__ import annotations

import logging
from pathlib import Path

import pytest

distributed = pytest.importorskip("distributed")

from distributed.comm.core import CommClosedError  # noqa: E402

from tubejoin.batch.cluster import dask_workers  # noqa: E402

LOGGERS = ("distributed", "tornado", "asyncio")
CLOSED = (
    "in <TCP (closed) ConnectionPool.heartbeat_worker local=tcp://127.0.0.1>: Stream is closed"
)


class LogsWhenClosed(distributed.WorkerPlugin):
    """A worker that logs, as it closes, what a heartbeat meeting the closed scheduler logs."""

    def teardown(self, worker) -> None:
        logging.getLogger("distributed.worker").error(
            "Failed to communicate with scheduler during heartbeat.",
            exc_info=CommClosedError(CLOSED),
        )


def test_a_closing_local_cluster_prints_nothing(
    tmp_path: Path, capfd, monkeypatch: pytest.MonkeyPatch
) -> None:
    closing = distributed.LocalCluster.close

    def close(self, *args, **kwargs):  # the scheduler's side, in this process
        logging.getLogger("distributed.core").error("closed", exc_info=CommClosedError(CLOSED))
        return closing(self, *args, **kwargs)

    monkeypatch.setattr(distributed.LocalCluster, "close", close)
    levels = [logging.getLogger(name).level for name in LOGGERS]
    with dask_workers("local", tmp_path, jobs=1):
        distributed.get_client().register_plugin(LogsWhenClosed())
    _, err = capfd.readouterr()
    assert "CommClosedError" not in err and "Stream is closed" not in err, err
    # this process logs as before once the cluster is gone
    assert [logging.getLogger(name).level for name in LOGGERS] == levels
