"""Many joints at once: plan a batch from spec files, then build it across processes.

Planning (:func:`plan`) runs in the calling process before any work: it expands the inputs into a
deterministic list of :class:`BatchItem`, validates every spec, rejects duplicate names and
decides each joint's output paths. Running (:func:`run`) builds, checks and writes the joints that
need it, in chunks on an executor (in-process or a pool of worker processes), and returns one
small result per joint.

``plan`` (inputs → :class:`BatchItem`), ``task`` (one joint: build, check, encode, write),
``execute`` (:func:`run`: chunks through one loop), ``executors`` (:class:`Workers`: where the
chunks run), ``report`` (entries and the JSON report).
"""

from ..results import PROBLEMS, STATUSES
from .execute import build_chunk, chunks, default_jobs, execute, run
from .executors import (
    CHUNK_TASKS,
    InProcessExecutor,
    Workers,
    in_process,
    local_workers,
    process_pool,
)
from .items import BatchItem, BuildOptions, Summary, Task
from .plan import (
    SPEC_SUFFIXES,
    deep_merge,
    duplicate_names,
    file_items,
    is_fittings,
    output_paths,
    parse_shard,
    plan,
    shard_of,
    spec_files,
)
from .report import report, result
from .task import PREVIEW_FORMAT, build_task, encode_output, prepare_task, triage, write_prepared

__all__ = [
    "CHUNK_TASKS",
    "PREVIEW_FORMAT",
    "PROBLEMS",
    "SPEC_SUFFIXES",
    "STATUSES",
    "BatchItem",
    "BuildOptions",
    "InProcessExecutor",
    "Summary",
    "Task",
    "Workers",
    "build_chunk",
    "build_task",
    "chunks",
    "deep_merge",
    "default_jobs",
    "duplicate_names",
    "encode_output",
    "execute",
    "file_items",
    "in_process",
    "is_fittings",
    "local_workers",
    "output_paths",
    "parse_shard",
    "plan",
    "prepare_task",
    "process_pool",
    "report",
    "result",
    "run",
    "shard_of",
    "spec_files",
    "triage",
    "write_prepared",
]
