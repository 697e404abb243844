"""Mutation check (issue 25 §8): does some test fail for each of a dozen realistic one-line bugs?

    python benchmarks/mutations.py              # every mutation, its related test files
    python benchmarks/mutations.py --all        # every mutation against the whole suite
    python benchmarks/mutations.py pairing-ties batch-signal   # some of them

Each mutation is (file, exact old text, new text). The checkout (without ``.git``) is copied to a
temporary folder, the old text replaced there (once; it must occur exactly once, else the
mutation is reported "not applicable": the code moved), and pytest run in the copy with
``PYTHONPATH`` pointing at it, so the copy's ``tubejoin`` is the one imported, also by tests that
start ``python -m tubejoin``. Tests that already fail on the unmutated copy are deselected first
(one baseline run per set of test files), so a mutation is *killed* only by a test it makes fail.
The test files of a mutation are those listed with it plus every test file naming its module.
Prints a Markdown table: killed, SURVIVED, not applicable, or error (collection broke).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Mutation:
    name: str
    file: str
    old: str
    new: str
    tests: tuple[str, ...]
    what: str


MUTATIONS = (
    Mutation(
        "pairing-ties",
        "tubejoin/geometry/pairing.py",
        "np.less_equal(diagonal, total, out=from_diagonal)",
        "np.less(diagonal, total, out=from_diagonal)",
        ("test_pairing.py", "test_sections.py"),
        "the DP's ties go to the along-i step instead of the diagonal",
    ),
    Mutation(
        "tolerance-unmeasured",
        "tubejoin/mesh/resolution.py",
        "if measured.maximum <= tolerance or not any(free.values()):",
        "if True:",
        ("test_tolerance.py",),
        "tolerance counts from the a-priori bounds, never checked against the measured deviation",
    ),
    Mutation(
        "loop-seam-per-segment",
        "tubejoin/mesh/chain_layout.py",
        "along = np.concatenate([[0.0], np.cumsum(lengths)]) / lengths.sum()",
        "along = np.arange(len(lengths) + 1) / len(lengths)",
        ("test_runs.py",),
        "a closed loop's seam mismatch spread evenly per segment instead of by arc length",
    ),
    Mutation(
        "loop-symmetry-profile",
        "tubejoin/mesh/run.py",
        "symmetry = spec.segments if chain.outlines is None else 1",
        "symmetry = spec.segments",
        ("test_runs.py", "test_loops_and_parts.py"),
        "a closed loop of a non-circular profile takes the mismatch modulo 2π/N",
    ),
    Mutation(
        "fitting-genus-loops",
        "tubejoin/mesh/parts.py",
        "    if not any(spec.hollow for spec in specs):\n        return loops",
        "    if not any(spec.hollow for spec in specs):\n        return 0",
        ("test_runs.py",),
        "a solid fitting's expected genus ignores its closed-loop parts",
    ),
    Mutation(
        "fitting-volume-smallest",
        "tubejoin/mesh/parts.py",
        "low = 0.0 if hollow else max(part_volumes)",
        "low = 0.0 if hollow else min(part_volumes)",
        ("test_runs.py",),
        "the union's volume lower bound uses the smallest part instead of the largest",
    ),
    Mutation(
        "box-touching",
        "tubejoin/checks/intersect.py",
        "keep &= (low[a] <= high[b]) & (low[b] <= high[a])",
        "keep &= (low[a] < high[b]) & (low[b] < high[a])",
        ("test_intersect.py", "test_exact.py", "test_structured.py"),
        "box overlap <= → <: boxes that only touch are dropped before the exact test",
    ),
    Mutation(
        "box-touching-few",
        "tubejoin/checks/intersect.py",
        "keep = (p.min(axis=1) <= q.max(axis=1)).all(axis=1)",
        "keep = (p.min(axis=1) < q.max(axis=1)).all(axis=1)",
        ("test_intersect.py", "test_exact.py", "test_structured.py", "test_checks_filters.py"),
        "the same, on the path for a few pairs of a large mesh (one axis bound of two)",
    ),
    Mutation(
        "broad-box-nudge",
        "tubejoin/checks/broad.py",
        "low[down] = np.nextafter(low[down], np.float32(-np.inf))",
        "low[down] = np.nextafter(low[down], np.float32(np.inf))",
        ("test_intersect.py", "test_exact.py", "test_structured.py"),
        "a float32 box's lower corner nudged up: the box no longer holds the float64 triangle",
    ),
    Mutation(
        "3mf-transposed",
        "tubejoin/exchange/threemf.py",
        "pieces.append((vertices @ matrix[:3] + matrix[3], faces))",
        "pieces.append((vertices @ matrix[:3].T + matrix[3], faces))",
        ("test_threemf.py", "test_check_cli.py"),
        "the 3MF reader applies a build item's transform transposed",
    ),
    Mutation(
        "batch-signal",
        "tubejoin/batch/execute.py",
        'signum = getattr(error, "signum", signal.SIGINT)',
        "signum = signal.SIGINT",
        ("test_batch.py", "test_signals.py"),
        "an interrupted batch always records SIGINT, whatever signal stopped it",
    ),
    Mutation(
        "number-bool",
        "tubejoin/spec/fields.py",
        "    if isinstance(value, bool):\n        return False\n    if isinstance(value, int",
        "    if isinstance(value, int",
        ("test_spec.py", "test_bad_specs.py", "test_spec_numbers_refuse_booleans.py"),
        "numbers accept booleans (radius: true reads as 1)",
    ),
)


def test_files(mutation: Mutation, everything: bool) -> list[str]:
    """The listed test files plus every test file naming the mutated module (sorted)."""
    tests = ROOT / "tests"
    if everything:
        return ["tests"]
    module = mutation.file.removesuffix(".py").replace("/", ".")  # tubejoin.mesh.parts
    package, _, stem = module.rpartition(".")
    names = (module, f"from {package} import {stem}", f"{package.split('.')[-1]}.{stem}")
    chosen = {name for name in mutation.tests if (tests / name).exists()}
    for path in tests.glob("test_*.py"):
        text = path.read_text()
        if any(name in text for name in names):
            chosen.add(path.name)
    return [f"tests/{name}" for name in sorted(chosen)]


def copy_checkout(target: Path) -> None:
    ignore = shutil.ignore_patterns(".git", "__pycache__", "*.egg-info", ".ruff_cache", "fuzz-out")
    shutil.copytree(ROOT, target, ignore=ignore)


def pytest(copy: Path, files: list[str], extra: list[str], report: Path) -> int:
    environment = {**os.environ, "PYTHONPATH": str(copy), "PYTHONDONTWRITEBYTECODE": "1"}
    command = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *files, *extra]
    command += [f"--junitxml={report}"]
    done = subprocess.run(command, cwd=copy, env=environment, capture_output=True, text=True)
    return done.returncode


def failing(report: Path) -> list[str]:
    """Node ids of the tests that failed or errored, from a JUnit XML report."""
    ids = []
    for case in ElementTree.parse(report).iter("testcase"):
        if case.find("failure") is not None or case.find("error") is not None:
            path = case.get("classname", "").replace(".", "/") + ".py"
            ids.append(f"{path}::{case.get('name')}")
    return ids


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", help="mutations to run (default: all)")
    parser.add_argument("--all", action="store_true", help="run the whole suite for each")
    arguments = parser.parse_args()
    unknown = set(arguments.names) - {m.name for m in MUTATIONS}
    if unknown:
        parser.error(f"unknown mutations: {', '.join(sorted(unknown))}")
    chosen = [m for m in MUTATIONS if not arguments.names or m.name in arguments.names]
    rows = []
    with tempfile.TemporaryDirectory(prefix="tubejoin-mutations-") as folder:
        base = Path(folder) / "base"
        copy_checkout(base)
        check = subprocess.run(
            [sys.executable, "-c", "import tubejoin; print(tubejoin.__file__)"],
            env={**os.environ, "PYTHONPATH": str(base)},
            cwd=base,
            capture_output=True,
            text=True,
        )
        if not check.stdout.startswith(str(base)):
            sys.exit(
                f"the copy's tubejoin is not the one imported: {check.stdout or check.stderr}"
            )
        baselines: dict[tuple[str, ...], list[str]] = {}
        for mutation in chosen:
            files = test_files(mutation, arguments.all)
            source = (base / mutation.file).read_text()
            if source.count(mutation.old) != 1:
                rows.append((mutation, "not applicable", files, []))
                continue
            if tuple(files) not in baselines:
                pytest(base, files, [], Path(folder) / "baseline.xml")
                baselines[tuple(files)] = failing(Path(folder) / "baseline.xml")
            known = baselines[tuple(files)]
            copy = Path(folder) / mutation.name
            shutil.copytree(base, copy)
            (copy / mutation.file).write_text(source.replace(mutation.old, mutation.new))
            deselect = [f"--deselect={node}" for node in known]
            code = pytest(copy, files, ["-x", *deselect], Path(folder) / "run.xml")
            killers = failing(Path(folder) / "run.xml") if code == 1 else []
            outcome = {0: "SURVIVED", 1: "killed"}.get(code, f"error (pytest exit {code})")
            rows.append((mutation, outcome, files, killers))
            shutil.rmtree(copy)
    print("| mutation | file | outcome | killed by | tests run |")
    print("|---|---|---|---|---|")
    for mutation, outcome, files, killers in rows:
        tests = ", ".join(Path(f).name for f in files)
        print(
            f"| {mutation.name}: {mutation.what} | {mutation.file} | {outcome} | "
            f"{killers[0] if killers else ''} | {tests} |"
        )
    survivors = sum(outcome == "SURVIVED" for _, outcome, _, _ in rows)
    print(f"\n{survivors} of {len(rows)} mutations survived.")


if __name__ == "__main__":
    main()
