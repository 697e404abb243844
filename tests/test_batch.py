"""Batch generation: planning, statuses, resume, determinism, shards and the ``batch`` command."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner, Result
from numpy.polynomial import Polynomial

from tubejoin.batch import (
    deep_merge,
    output_paths,
    parse_shard,
    plan,
    run,
    shard_of,
)
from tubejoin.cli import main
from tubejoin.errors import SpecError

SAMPLES = Path(__file__).resolve().parent.parent / "samples"

SMALL = "segments: 12\nsamples: 6\n"
"""Resolution for test joints: 12 segments × 6 samples keeps every build a few milliseconds."""


def straight(name: str | None = None, *, length: float = 20, radius: float = 5) -> str:
    """A straight tube spec (optionally named), as YAML."""
    head = f"name: {name}\n" if name else ""
    return (
        head
        + SMALL
        + textwrap.dedent(f"""\
        start: {{center: [0, 0, 0], direction: [0, 0, 1], radius: {radius}}}
        end: {{center: [0, 0, {length}], direction: [0, 0, -1], radius: {radius}}}
        """)
    )


INSIDE_OUT = SMALL + textwrap.dedent("""\
    name: inside-out
    start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
    end: {center: [0, 0, -40], direction: [0, 0, -1], radius: 10}
    """)
"""A valid spec whose mesh genuinely fails its check: the end ring lies behind the start ring
and faces away from it, so the loft folds back through itself and comes out inside out (negative
volume)."""

FITTINGS = textwrap.dedent("""\
    defaults:
      segments: 12
      samples: 6
      start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 4}
      end: {radius: 4}
    joints:
      - name: fit-straight
        end: {center: [0, 0, 25], direction: [0, 0, -1]}
      - name: fit-reducer
        end: {center: [0, 0, 25], direction: [0, 0, -1], radius: 2}
    """)


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


@pytest.fixture
def mixed(tmp_path: Path) -> Path:
    """A folder of every kind of input: a fittings file, a multi-document file, a nested
    unnamed spec, an invalid spec, a spec that fails its check, and files to be ignored."""
    specs = tmp_path / "specs"
    write(specs / "fittings.yaml", FITTINGS)
    write(specs / "multi.yml", straight("multi-a") + "---\n" + straight("multi-b", length=30))
    write(specs / "nested" / "deeper" / "single.yaml", straight())
    write(specs / "bad.yaml", straight("bad", radius=-1))
    write(specs / "inside-out.yaml", INSIDE_OUT)
    write(specs / "nested" / "notes.txt", "not a spec")
    write(specs / ".hidden" / "ignored.yaml", "{{ not yaml")
    return specs


def invoke(*args: Any) -> Result:
    return CliRunner().invoke(main, ["batch", *map(str, args)])


def statuses(report: dict[str, Any]) -> dict[str, str]:
    return {joint["name"]: joint["status"] for joint in report["joints"]}


def outputs(folder: Path) -> set[str]:
    return {path.name for path in folder.iterdir()}


def test_mixed_batch(mixed: Path, tmp_path: Path) -> None:
    out, report_path = tmp_path / "out", tmp_path / "report.json"
    result = invoke(mixed, "-o", out, "-j", 2, "--report", report_path)

    assert result.exit_code == 1
    report = json.loads(report_path.read_text())
    assert statuses(report) == {
        "bad": "invalid",
        "fit-reducer": "ok",
        "fit-straight": "ok",
        "inside-out": "failed",
        "multi-a": "ok",
        "multi-b": "ok",
        "single": "ok",
    }
    good = {"fit-reducer", "fit-straight", "multi-a", "multi-b", "single"}
    assert outputs(out) == {f"{name}.stl" for name in good}
    summary = report["summary"]
    counts = [summary[key] for key in ("joints", "ok", "skipped", "invalid", "failed", "error")]
    assert counts == [7, 5, 0, 1, 1, 0]
    assert summary["triangles"] == 5 * 144  # walls 2 × 12 × (6 − 1), caps 2 × 12, each
    assert summary["passed"] is False

    joints = {joint["name"]: joint for joint in report["joints"]}
    assert joints["multi-b"]["source"] == f"{mixed / 'multi.yml'}#2"
    assert joints["single"]["source"] == str(mixed / "nested" / "deeper" / "single.yaml")
    assert joints["single"]["outputs"] == [str(out / "single.stl")]
    assert joints["single"]["genus"] == 0
    assert joints["bad"]["message"] == "start.radius: must be > 0, got -1"
    assert joints["bad"]["outputs"] == []
    assert "volume" in joints["inside-out"]["message"]
    assert joints["inside-out"]["volume"] < 0
    assert joints["inside-out"]["outputs"] == []
    # The defaults' radius 4 reached the fittings' joints; the reducer replaced the end's.
    ratio = joints["fit-reducer"]["volume"] / joints["fit-straight"]["volume"]
    assert ratio == pytest.approx((16 + 8 + 4) / (3 * 16), rel=0.05)  # a cone frustum's ratio

    assert f"bad ({mixed / 'bad.yaml'}): invalid: start.radius" in result.stderr
    assert "inside-out" in result.stderr and ": failed: " in result.stderr
    assert result.stdout.startswith("batch: 7 joints: 5 built, 0 skipped, 1 invalid, 1 failed;")


def test_all_good_exits_zero_and_json(tmp_path: Path) -> None:
    write(tmp_path / "a.yaml", straight("a"))
    out = tmp_path / "out"  # created by the command, also when the report goes into it
    args = ["-o", out, "--json", "--format", "stl,glb", "--report", out / "report.json"]
    result = invoke(tmp_path / "a.yaml", *args)
    assert result.exit_code == 0, result.output
    assert json.loads((out / "report.json").read_text()) == json.loads(result.stdout)
    report = json.loads(result.stdout)
    assert report["joints"][0]["outputs"] == [
        str(tmp_path / "out" / "a.stl"),
        str(tmp_path / "out" / "a.glb"),
    ]
    assert report["summary"]["passed"] is True


def test_resume(mixed: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    first = invoke(mixed, "-o", out, "-j", 1)
    assert first.exit_code == 1
    kept = (out / "multi-a.stl").stat().st_mtime_ns
    (out / "single.stl").unlink()  # as if the batch had been interrupted before it
    (out / ".single.stl.x.part").write_bytes(b"half")  # what an interrupted write leaves

    second = invoke(mixed, "-o", out, "-j", 1, "--report", tmp_path / "r.json")
    report = json.loads((tmp_path / "r.json").read_text())
    assert statuses(report)["single"] == "ok"
    assert {n for n, s in statuses(report).items() if s == "skipped"} == {
        "fit-reducer",
        "fit-straight",
        "multi-a",
        "multi-b",
    }
    assert (out / "multi-a.stl").stat().st_mtime_ns == kept
    assert (out / "single.stl").exists()
    assert second.stdout.startswith("batch: 7 joints: 1 built, 4 skipped, 1 invalid, 1 failed;")

    third = invoke(mixed, "-o", out, "--overwrite", "--report", tmp_path / "r.json")
    assert third.exit_code == 1
    report = json.loads((tmp_path / "r.json").read_text())
    assert report["summary"]["ok"] == 5 and report["summary"]["skipped"] == 0


def test_resume_builds_only_missing_formats(tmp_path: Path) -> None:
    spec, out = write(tmp_path / "a.yaml", straight("a")), tmp_path / "out"
    assert invoke(spec, "-o", out).exit_code == 0
    stl = (out / "a.stl").stat().st_mtime_ns
    result = invoke(spec, "-o", out, "--format", "stl,glb", "--json")
    joint = json.loads(result.stdout)["joints"][0]
    assert (joint["status"], joint["message"]) == ("ok", "wrote a.glb; kept existing a.stl")
    assert (out / "a.stl").stat().st_mtime_ns == stl
    assert outputs(out) == {"a.stl", "a.glb"}


def test_bytes_identical_across_jobs_and_runs(mixed: Path, tmp_path: Path) -> None:
    runs = {}
    for label, jobs in (("one", 1), ("two", 2), ("again", 2)):
        out = tmp_path / label
        invoke(mixed, "-o", out, "-j", jobs, "--format", "stl,glb,obj")
        runs[label] = {path.name: path.read_bytes() for path in out.iterdir()}
    assert len(runs["one"]) == 15
    assert runs["one"] == runs["two"] == runs["again"]


def many(folder: Path, count: int) -> Path:
    """A fittings file of ``count`` straight joints of different lengths."""
    lines = ["defaults:", "  " + SMALL.replace("\n", "\n  ").rstrip()]
    lines += ["  start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 3}", "joints:"]
    for k in range(count):
        end = f"{{center: [0, 0, {10 + k}], direction: [0, 0, -1], radius: 3}}"
        lines += [f"  - name: tube-{k:03d}", f"    end: {end}"]
    return write(folder / "many.yaml", "\n".join(lines) + "\n")


def test_shards_are_disjoint_and_complete(tmp_path: Path) -> None:
    spec = many(tmp_path, 40)
    everything = {item.name for item in plan([spec], tmp_path / "out")}
    assert len(everything) == 40
    shards = [
        {item.name for item in plan([spec], tmp_path / "out", shard=(i, 3))} for i in (1, 2, 3)
    ]
    assert sum(map(len, shards)) == 40
    assert set().union(*shards) == everything
    assert all(shards)  # 40 names over 3 shards: none is empty for this set

    out = tmp_path / "out"
    for i in (1, 2, 3):
        assert invoke(spec, "-o", out, "--shard", f"{i}/3").exit_code == 0
    assert outputs(out) == {f"{name}.stl" for name in everything}


def test_shard_does_not_move_when_joints_are_added(tmp_path: Path) -> None:
    def shards(count: int) -> dict[str, int]:
        spec = many(tmp_path / str(count), count)
        planned = {i: plan([spec], tmp_path, shard=(i, 4)) for i in (1, 2, 3, 4)}
        return {item.name: i for i, items in planned.items() for item in items}

    before, after = shards(30), shards(33)
    assert {name: after[name] for name in before} == before
    assert set(before.values()) == {1, 2, 3, 4}
    assert shard_of("tube-000", 1) == 1


@pytest.mark.parametrize("text", ["0/3", "4/3", "3", "a/b", "1/0", "-1/2", ""])
def test_bad_shard_is_a_usage_error(text: str, tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=r"must be I/N with 1 <= I <= N"):
        parse_shard(text)
    write(tmp_path / "a.yaml", straight("a"))
    result = invoke(tmp_path / "a.yaml", "-o", tmp_path / "out", "--shard", text)
    assert result.exit_code == 2
    assert not (tmp_path / "out").exists()


def test_parse_shard() -> None:
    assert parse_shard("3/8") == (3, 8)
    assert parse_shard(" 1/1 ") == (1, 1)


def test_names_that_escape_are_rejected(tmp_path: Path) -> None:
    spec = write(
        tmp_path / "specs" / "escape.yaml",
        "---\n".join(straight(name) for name in ("'../x'", "a/b", "/abs", "fine")),
    )
    out = tmp_path / "specs" / "out"
    result = invoke(spec, "-o", out, "--report", tmp_path / "r.json")
    assert result.exit_code == 1
    report = json.loads((tmp_path / "r.json").read_text())
    assert statuses(report) == {
        f"{spec}#1": "invalid",
        f"{spec}#2": "invalid",
        f"{spec}#3": "invalid",
        "fine": "ok",
    }
    assert all("name: must match" in j["message"] for j in report["joints"][:3])
    assert outputs(out) == {"fine.stl"}
    assert sorted(p.name for p in tmp_path.rglob("*.stl")) == ["fine.stl"]


@pytest.mark.parametrize("name", ["../x", "a/b", "/x", "sub/../../x"])
def test_output_paths_stay_in_outdir(name: str, tmp_path: Path) -> None:
    with pytest.raises(SpecError, match="would write outside the output folder"):
        output_paths(tmp_path, name, ("stl",))
    assert output_paths(tmp_path, "a.b", ("stl", "glb")) == (
        ("stl", str(tmp_path / "a.b.stl")),
        ("glb", str(tmp_path / "a.b.glb")),
    )


def test_duplicate_names_rejected_before_any_output(tmp_path: Path) -> None:
    one = write(tmp_path / "one.yaml", straight("dup"))
    two = write(tmp_path / "two.yaml", straight("a") + "---\n" + straight("dup"))
    write(tmp_path / "dup.yaml", straight())  # named "dup" by its file stem
    out = tmp_path / "out"
    result = invoke(tmp_path, "-o", out, "--report", tmp_path / "r.json")
    assert result.exit_code == 2
    assert f"dup ({tmp_path / 'dup.yaml'}, {one}, {two}#2)" in result.stderr
    assert not out.exists() and not (tmp_path / "r.json").exists()


def test_joints_of_a_multi_joint_file_need_names(tmp_path: Path) -> None:
    spec = write(tmp_path / "multi.yaml", straight("a") + "---\n" + straight())
    items = plan([spec], tmp_path / "out")
    assert sorted((item.name, item.error) for item in items) == [
        (f"{spec}#2", "name: is required for each joint of a file holding several"),
        ("a", None),
    ]


@pytest.mark.parametrize(
    ("text", "error"),
    [
        ("{{ not yaml", "line 1"),
        ("", "holds no YAML documents"),
        ("joints: []\n", "joints: must be a non-empty list of joint specs"),
        ("joints: [{}]\ndefaults: 3\n", "defaults: must be a mapping of spec fields"),
    ],
)
def test_unreadable_file_is_one_invalid_joint(text: str, error: str, tmp_path: Path) -> None:
    spec = write(tmp_path / "broken.yaml", text)
    [item] = plan([spec], tmp_path / "out")
    assert (item.name, item.spec) == (f"{spec}#1", None)
    assert error in (item.error or "")


def test_a_mapping_with_other_keys_is_a_spec_not_fittings(tmp_path: Path) -> None:
    spec = write(tmp_path / "odd.yaml", "joints: []\nname: odd\n")
    [item] = plan([spec], tmp_path / "out")
    assert item.name == "odd"
    assert item.error is not None and item.error.startswith("joints: unknown key")


def test_fail_fast(tmp_path: Path) -> None:
    write(tmp_path / "inside-out.yaml", INSIDE_OUT)
    for name in ("z1", "z2", "z3"):
        write(tmp_path / f"{name}.yaml", straight(name))
    out = tmp_path / "out"
    result = invoke(tmp_path, "-o", out, "-j", 1, "--fail-fast", "--json")
    assert result.exit_code == 1
    report = json.loads(result.stdout)
    assert statuses(report) == {"inside-out": "failed"}
    assert report["summary"]["not_run"] == 3
    assert outputs(out) == set()

    write(tmp_path / "a-bad.yaml", straight("a-bad", radius=0))  # invalid, found while planning
    items = plan([tmp_path], out)
    results, summary = run(items, jobs=2, fail_fast=True)
    assert [entry["status"] for entry in results] == ["invalid"]
    assert (summary.not_run, summary.passed) == (4, False)


def test_fail_fast_in_a_pool_stops_submitting(tmp_path: Path) -> None:
    write(tmp_path / "a.yaml", INSIDE_OUT.replace("name: inside-out", "name: a"))
    spec = many(tmp_path, 30)
    (tmp_path / "out").mkdir()
    results, summary = run(plan([tmp_path], tmp_path / "out"), jobs=2, fail_fast=True)
    assert results[0]["status"] == "failed"
    assert {entry["status"] for entry in results[1:]} == {"ok"}
    assert summary.not_run > 0
    assert summary.not_run + len(results) == 31 == summary.joints
    assert spec.exists()


def test_usage_errors(tmp_path: Path) -> None:
    spec = write(tmp_path / "a.yaml", straight("a"))
    assert invoke(spec, "-o", tmp_path / "o", "--format", "stl,xyz").exit_code == 2
    assert "unknown format 'xyz'" in invoke(spec, "-o", tmp_path / "o", "--format", "xyz").stderr
    result = invoke(spec, "-o", tmp_path / "o", "--format", "png")  # docs/catalogue.md says so
    assert result.exit_code == 2
    assert "unknown format 'png' (pictures come from --preview)" in result.stderr
    assert invoke(spec, "-o", spec).exit_code == 2  # OUTDIR is a file
    assert invoke(tmp_path / "missing.yaml", "-o", tmp_path / "o").exit_code == 2
    (tmp_path / "empty").mkdir()
    result = invoke(tmp_path / "empty", "-o", tmp_path / "o")
    assert (result.exit_code, "found no *.yaml" in result.stderr) == (2, True)
    result = invoke(spec, "-o", tmp_path / "o", "--report", tmp_path / "nowhere" / "r.json")
    assert result.exit_code == 2
    assert not (tmp_path / "o").exists()


def test_deep_merge_leaves_inputs_alone() -> None:
    base = {"start": {"radius": 4, "center": [0, 0, 0]}, "segments": 12}
    over = {"start": {"radius": 2}, "segments": 24, "wall": 1}
    merged = deep_merge(base, over)
    assert merged == {"start": {"radius": 2, "center": [0, 0, 0]}, "segments": 24, "wall": 1}
    assert base == {"start": {"radius": 4, "center": [0, 0, 0]}, "segments": 12}
    assert over == {"start": {"radius": 2}, "segments": 24, "wall": 1}
    assert deep_merge({"bias": {"kind": "arc"}}, {"bias": "linear"}) == {"bias": "linear"}


def _polygon_area(radius: float, segments: int) -> float:
    return 0.5 * segments * radius**2 * math.sin(2 * math.pi / segments)


def test_sample_fittings_file(tmp_path: Path) -> None:
    """samples/batch.yaml builds: every elbow a torus section of bend radius 30 (volume
    ``A · 30 θ`` for a ring of area ``A``), the hollow one an annulus along the same arc plus its
    two 5-long sleeves, the reducer the solid of revolution of its hermite profile."""
    (tmp_path / "out").mkdir()
    items = plan([SAMPLES / "batch.yaml"], tmp_path / "out")
    results, summary = run(items, jobs=1)
    assert summary.passed and summary.counts["ok"] == 6
    joints = {entry["name"]: entry for entry in results}
    ring = _polygon_area(8, 48)
    for degrees in (30, 45, 60, 90):
        elbow = joints[f"elbow-{degrees}"]
        assert elbow["genus"] == 0
        assert elbow["volume"] == pytest.approx(ring * 30 * math.radians(degrees), rel=2e-3)
    annulus = ring - _polygon_area(6.5, 48)
    hollow = joints["hollow-elbow-90"]
    assert hollow["genus"] == 1
    assert hollow["volume"] == pytest.approx(annulus * (30 * math.pi / 2 + 10), rel=2e-3)
    # The reducer's slices are linear-bias hermites from radius 8 at z = 0 to radius 5 at z = 30
    # with axial tangents of length d = |(3, 30)|: r(t) = 8 − 3 h₀₁(t), z(t) = 30 h₀₁ + d (h₁₀ +
    # h₁₁), and the volume is ∫ A(r(t)) z′(t) dt.
    t = Polynomial([0, 1])
    h01 = 3 * t**2 - 2 * t**3
    radius, height = 8 - 3 * h01, 30 * h01 + math.hypot(3, 30) * (2 * t**3 - 3 * t**2 + t)
    volume = (_polygon_area(1, 48) * radius**2 * height.deriv()).integ()
    assert joints["reducer-8-5"]["volume"] == pytest.approx(volume(1) - volume(0), rel=1e-3)


def test_every_sample_builds_in_one_batch(tmp_path: Path) -> None:
    result = invoke(SAMPLES, "-o", tmp_path / "out", "--json")
    assert result.exit_code == 0, result.output
    report = json.loads(result.stdout)
    assert set(statuses(report).values()) == {"ok"}
    assert len(report["joints"]) == len(list(SAMPLES.glob("*.yaml"))) - 1 + 6


def test_help_does_not_import_numpy() -> None:
    code = (
        "import sys; from click.testing import CliRunner; from tubejoin.cli import main; "
        "r = CliRunner().invoke(main, ['batch', '--help']); assert r.exit_code == 0; "
        "assert '--shard' in r.output; assert 'numpy' not in sys.modules, 'numpy imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_too_many_vertices_is_invalid_and_not_built(tmp_path: Path) -> None:
    spec = write(tmp_path / "a.yaml", straight("a"))  # 12 × 6 + 2 = 74 vertices
    result = invoke(spec, "-o", tmp_path / "out", "--max-vertices", 50, "--json")
    assert result.exit_code == 1
    [joint] = json.loads(result.stdout)["joints"]
    assert (joint["status"], joint["triangles"]) == ("invalid", None)
    assert "74 vertices, more than the cap of 50" in joint["message"]


def test_self_intersecting_joint_fails_unless_the_self_check_is_skipped(tmp_path: Path) -> None:
    loop = write(
        tmp_path / "loop.yaml",
        "segments: 24\nsamples: 16\nbias: {kind: constant, length: 400}\n"
        "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}\n"
        "end: {center: [40, 0, 40], direction: [-1, 0, 0], radius: 10}\n",
    )
    out = tmp_path / "out"
    result = invoke(loop, "-o", out, "-j", "1", "--json")
    assert result.exit_code == 1
    joint = json.loads(result.stdout)["joints"][0]
    assert joint["status"] == "failed" and "self-intersection" in joint["message"]
    assert not (out / "loop.stl").exists()
    result = invoke(loop, "-o", out, "-j", "1", "--no-self-check")
    assert result.exit_code == 0 and (out / "loop.stl").exists()


def test_names_differing_only_in_case_are_duplicates(tmp_path: Path) -> None:
    write(tmp_path / "a.yaml", straight("Elbow"))
    write(tmp_path / "b.yaml", straight("elbow"))
    result = invoke(tmp_path, "-o", tmp_path / "out")
    assert result.exit_code == 2 and "Elbow" in result.stderr
    assert not (tmp_path / "out").exists()


def test_crowded_self_intersecting_hollow_joint_is_failed_not_an_error(tmp_path: Path) -> None:
    # 3,072 triangles, the tubes overlapping: once refused by a budget as `error`
    crowded = write(
        tmp_path / "crowded.yaml",
        "segments: 32\nsamples: 24\nwall: 2\n"
        "start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}\n"
        "end: {center: [5, 0, 5], direction: [-1, 0, 0], radius: 10}\n",
    )
    result = invoke(crowded, "-o", tmp_path / "out", "-j", "1", "--json")
    assert result.exit_code == 1
    joint = json.loads(result.stdout)["joints"][0]
    assert joint["triangles"] == 3072
    assert joint["status"] == "failed"
    assert "self-intersection" in joint["message"] and "triangle pairs" in joint["message"]
