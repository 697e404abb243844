"""The catalogue and viewer pages without a browser (issue 21): the vendored three.js and its
licence, pages that name no URL, the commands' outputs and their refusals.

tests/test_pages_in_browser.py opens the same pages in Chromium.
"""

from __future__ import annotations

import base64
import fnmatch
import json
import re
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from tubejoin.cli import main
from tubejoin.preview.page import THREE_ASSETS, asset_text, three_version

ROOT = Path(__file__).resolve().parent.parent
ASSETS = ROOT / "tubejoin" / "preview" / "assets"
SAMPLES = ROOT / "samples"
SMALL = "segments: 12\nsamples: 6\n"


def straight(name: str, length: float = 20) -> str:
    return (
        f"name: {name}\n{SMALL}start: {{center: [0, 0, 0], direction: [0, 0, 1], radius: 4}}\n"
        f"end: {{center: [0, 0, {length}], direction: [0, 0, -1], radius: 4}}\n"
    )


NO_ICON = '<link rel="icon" href="data:,">'
"""The empty inline icon each page has, so that a web server is not asked for /favicon.ico."""


def urls(page: str) -> list[str]:
    """Every ``src``/``href`` attribute and CSS ``url()`` of a page's markup (the inline
    scripts' text aside), but for the empty icon :data:`NO_ICON`, which asks for nothing."""
    from lxml import html

    tree = html.fromstring(page)
    found = [
        value
        for element in tree.iter()
        for key, value in element.items()
        if key in ("src", "href") and not (element.tag == "link" and value == "data:,")
    ]
    for style in tree.iter("style"):
        found += re.findall(r"url\(([^)]*)\)", style.text or "")
    return found


def test_three_js_is_vendored_with_its_licence_and_version() -> None:
    sizes = {name: (ASSETS / name).stat().st_size for name in THREE_ASSETS}
    assert sum(sizes.values()) < 1_500_000
    licence = asset_text("LICENSE-three.txt")
    assert licence.startswith("The MIT License") and "three.js authors" in licence
    version = three_version()
    assert re.fullmatch(r"0\.\d+\.\d+", version)
    assert f"three.js {version} " in asset_text("three.min.js")[:200]
    assert f"THREE={version}\n" in (ROOT / ".ci" / "vendor-three.sh").read_text()
    assert json.loads(asset_text("three.json"))["license"] == "MIT"


def test_the_assets_are_package_data() -> None:
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text())
    patterns = pyproject["tool"]["setuptools"]["package-data"]["tubejoin"]
    for path in ASSETS.iterdir():
        relative = path.relative_to(ROOT / "tubejoin").as_posix()
        assert any(fnmatch.fnmatch(relative, pattern) for pattern in patterns), relative


def test_view_writes_one_page_that_names_no_url(tmp_path: Path, monkeypatch) -> None:
    import webbrowser

    opened: list[str] = []
    monkeypatch.setattr(webbrowser, "open", opened.append)
    page = tmp_path / "elbow.html"
    result = CliRunner().invoke(main, ["view", str(SAMPLES / "elbow.yaml"), "-o", str(page)])
    assert result.exit_code == 0, result.output
    assert re.fullmatch(
        rf"{re.escape(str(page))}: 3-D view of 4,096 triangles, .* s\n", result.output
    )
    assert opened == []  # -o: written, not opened
    text = page.read_text()
    assert urls(text) == []
    assert NO_ICON in text.split("</head>")[0]
    assert "fetch(" not in text and "import(" not in text
    data = json.loads(re.search(r'id="mesh">(.*?)</script>', text, re.S).group(1))
    positions = np.frombuffer(base64.b64decode(data["positions"]), "<f4").reshape(-1, 3)
    assert data["index_bytes"] == 2
    indices = np.frombuffer(base64.b64decode(data["indices"]), "<u2").reshape(-1, 3)
    assert len(indices) == 4096 and indices.max() == len(positions) - 1
    assert data["loops"] and data["lines"]  # the end rings and the centre curve
    assert "elbow" in data["spec"]


def test_view_opens_a_temporary_page_unless_told_not_to(tmp_path: Path, monkeypatch) -> None:
    import webbrowser

    opened: list[str] = []
    monkeypatch.setattr(webbrowser, "open", opened.append)
    mesh = tmp_path / "straight.stl"
    spec = tmp_path / "straight.yaml"
    spec.write_text(straight("straight"))
    assert CliRunner().invoke(main, ["build", str(spec), "-o", str(mesh)]).exit_code == 0
    result = CliRunner().invoke(main, ["view", str(mesh)])
    assert result.exit_code == 0, result.output
    written = Path(result.output.split(":")[0])
    assert written.name == "straight.html" and written.is_file()
    assert opened == [written.resolve().as_uri()]
    assert CliRunner().invoke(main, ["view", str(mesh), "--no-open"]).exit_code == 0
    assert len(opened) == 1


def test_view_no_open_says_where_it_wrote_the_temporary_page(tmp_path: Path, monkeypatch) -> None:
    import tempfile
    import webbrowser

    monkeypatch.setattr(webbrowser, "open", lambda url: pytest.fail(f"opened {url}"))
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))  # docs/catalogue.md: $TMPDIR
    spec = tmp_path / "straight.yaml"
    spec.write_text(straight("straight"))
    result = CliRunner().invoke(main, ["view", str(spec), "--no-open"])
    assert result.exit_code == 0, result.output
    written = Path(result.output.split(": 3-D view of ")[0])
    assert written.parent.parent == tmp_path and written.parent.name.startswith("tubejoin-view-")
    assert written.name == "straight.html" and written.is_file()


def test_view_refuses_bad_input(tmp_path: Path) -> None:
    page = tmp_path / "page.html"
    page.write_text("mine")
    runner = CliRunner()
    cases = [
        (["view", str(SAMPLES / "elbow.yaml"), "-o", str(tmp_path / "x.png")], "as .html"),
        (["view", str(SAMPLES / "elbow.yaml"), "-o", str(page)], "exists"),
        (["view", str(tmp_path / "none.stl"), "--no-open"], "none.stl: no such file"),
    ]
    for args, message in cases:
        result = runner.invoke(main, args)
        assert result.exit_code == 2 and message in result.output, result.output
        assert "Traceback" not in result.output
    assert page.read_text() == "mine"


@pytest.fixture
def built(tmp_path: Path, monkeypatch) -> Path:
    """A batch of two joints and an invalid one, with its report (relative paths), without
    pictures: its output folder."""
    monkeypatch.chdir(tmp_path)
    specs = tmp_path / "specs"
    specs.mkdir()
    (specs / "two.yaml").write_text(straight("short") + "---\n" + straight("long", 40))
    (specs / "bad.yaml").write_text(straight("bad").replace("radius: 4}\nend", "radius: -4}\nend"))
    args = ["batch", "specs", "-o", "out", "--format", "stl,glb", "--catalogue"]
    result = CliRunner().invoke(main, [*args, "--report", "out/report.json"])
    assert result.exit_code == 1, result.output
    out = tmp_path / "out"
    assert "catalogue: out/index.html\n" in result.output
    return out


def test_batch_catalogue_links_every_written_file(built: Path) -> None:
    page = (built / "index.html").read_text()
    assert NO_ICON in page.split("</head>")[0]
    links = urls(page)
    assert sorted(links) == sorted(
        [f"{name}.{fmt}" for name in ("short", "long") for fmt in ("stl", "glb")]
        + ["../specs/two.yaml", "../specs/two.yaml", "../specs/bad.yaml"]
    )
    assert all((built / link).is_file() for link in links)
    meshes = sorted(p.name for p in (built / "catalogue").iterdir())
    assert meshes == ["mesh-0.js", "mesh-1.js"]
    assert "start.radius: must be &gt; 0, got -4" in page
    assert 'data-status="invalid"' in page and page.count("<tr data-name=") == 3


def test_the_source_column_links_the_spec_file_where_it_is_found(built: Path) -> None:
    from lxml import html

    page = html.fromstring((built / "index.html").read_text())
    column = [th.text for th in page.iter("th")].index("Source")
    cells = {row.get("data-name"): row.findall("td")[column] for row in page.find(".//tbody")}
    (link,) = cells["long"].findall("a")
    assert (link.get("href"), link.text) == ("../specs/two.yaml", "specs/two.yaml#2")
    assert (built / link.get("href")).resolve() == (built.parent / "specs" / "two.yaml")
    assert cells["bad"].find("a").get("href") == "../specs/bad.yaml"

    (built.parent / "specs" / "two.yaml").unlink()  # gone: its source is plain text again
    result = CliRunner().invoke(main, ["catalogue", "out/report.json", "-o", "out", "--overwrite"])
    assert result.exit_code == 0, result.output
    page = html.fromstring((built / "index.html").read_text())
    cells = {row.get("data-name"): row.findall("td")[column] for row in page.find(".//tbody")}
    assert cells["long"].findall("a") == [] and cells["long"].text == "specs/two.yaml#2"


def mesh_scripts(folder: Path) -> dict[str, dict]:
    """The payload of each mesh script of a catalogue, by the mesh's name."""
    payloads = {}
    for path in sorted((folder / "catalogue").glob("mesh-*.js")):
        text = path.read_text()
        payload = json.loads(text[text.index(",") + 1 : text.rindex(")")])
        payloads[payload["name"]] = payload
    return payloads


def test_the_3d_view_of_a_joint_from_a_spec_carries_its_ports_and_centre_curve(
    built: Path,
) -> None:
    """As ``tubejoin view`` draws them: both end rings (radius 4 about z, at z = 0 and at the
    joint's length) and the centre curve between them, for each joint of a multi-document file
    (``file#index``)."""
    payloads = mesh_scripts(built)
    for name, length in (("short", 20), ("long", 40)):
        loops = [np.reshape(loop, (-1, 3)) for loop in payloads[name]["loops"]]
        (line,) = (np.reshape(line, (-1, 3)) for line in payloads[name]["lines"])
        assert [float(loop[:, 2].mean()) for loop in loops] == pytest.approx([0, length])
        for loop in loops:
            np.testing.assert_allclose(np.hypot(loop[:, 0], loop[:, 1]), 4.0, rtol=1e-6)
        np.testing.assert_allclose(line[[0, -1], 2], [0, length], atol=1e-9)


def test_the_overlay_of_a_gltf_mesh_is_in_its_metres(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    Path("one.yaml").write_text(straight("one"))
    args = ["batch", "one.yaml", "-o", "out", "--format", "glb", "--catalogue"]
    assert CliRunner().invoke(main, args).exit_code == 0
    payload = mesh_scripts(tmp_path / "out")["one"]
    assert payload["units"] == "m"
    loop = np.reshape(payload["loops"][0], (-1, 3))
    # 4 mm, to the payload's five decimals
    np.testing.assert_allclose(np.hypot(loop[:, 0], loop[:, 1]), 0.004, atol=1e-5)
    assert np.abs(loop[:, 2]).max() < 1e-5


def test_no_overlay_where_the_spec_changed_since_the_batch(built: Path, tmp_path: Path) -> None:
    from tubejoin.batch.catalogue import write_catalogue

    report = json.loads((built / "report.json").read_text())
    spec = built.parent / "specs" / "two.yaml"
    spec.write_text(spec.read_text().replace("segments: 12", "segments: 16"))
    write_catalogue(report, tmp_path / "page", report_folder=built)
    payloads = mesh_scripts(tmp_path / "page")
    assert payloads["short"]["loops"] == payloads["long"]["loops"] == []


def test_catalogue_rebuilds_the_page_from_the_report_elsewhere(
    built: Path, tmp_path: Path, monkeypatch
) -> None:
    (built / "index.html").unlink()
    report = json.loads((built / "report.json").read_text())
    monkeypatch.chdir(built)  # the report's relative paths are not found from here...
    assert not Path(report["joints"][1]["outputs"][0]).exists()
    page = tmp_path / "site"
    result = CliRunner().invoke(main, ["catalogue", "report.json", "-o", str(page)])
    assert result.exit_code == 0, result.output
    assert re.fullmatch(
        r".*site/index\.html: 3 joints, 2 meshes to view in 3-D, [\d.]+ s\n", result.output
    )
    links = urls((page / "index.html").read_text())  # ...but beside the report
    assert len(links) == 4 and all((page / link).resolve().is_file() for link in links)


def test_catalogue_keeps_an_existing_page_unless_overwrite(built: Path) -> None:
    index = built / "index.html"
    index.write_text("mine")
    args = ["catalogue", str(built / "report.json"), "-o", str(built)]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 2
    assert result.output == f"tubejoin: error: {index}: exists (use --overwrite to replace it)\n"
    assert index.read_text() == "mine"
    result = CliRunner().invoke(main, [*args, "--overwrite"])
    assert result.exit_code == 0, result.output
    assert index.read_text().startswith("<!DOCTYPE html>")


def test_the_summary_of_one_joint_is_singular() -> None:
    from tubejoin.batch.catalogue import _summary_line

    assert _summary_line({"joints": 1, "ok": 1, "triangles": 1, "seconds": 0.1}) == (
        "1 joint: 1 ok; 1 triangle; 0.1 s"
    )


def test_catalogue_refuses_what_is_not_a_report(tmp_path: Path) -> None:
    cases = {
        "missing.json": (None, "missing.json: no such file"),
        "text.json": ("not json", "text.json: not a JSON report"),
        "list.json": (
            "[1, 2]",
            "list.json: not a batch report (tubejoin batch --report): a JSON list",
        ),
        "jointless.json": ("{}", "jointless.json: joints: missing: not a batch report"),
        "joints.json": (
            '{"joints": 5}',
            "joints.json: joints: must be a list of joint entries, got int",
        ),
        "entry.json": ('{"joints": [5]}', "entry.json: joints[0]: must be a joint entry"),
        "nameless.json": ('{"joints": [{}]}', "nameless.json: joints[0].name: missing"),
        "number-name.json": (
            '{"joints": [{"name": 5}]}',
            "number-name.json: joints[0].name: must be a string, got int",
        ),
        "text-count.json": (
            '{"joints": [{"name": "a", "triangles": "many"}]}',
            "text-count.json: joints[0].triangles: must be a number, got str",
        ),
        "outputs.json": (
            '{"joints": [{"name": "a", "outputs": "a.stl"}]}',
            "outputs.json: joints[0].outputs: must be a list of paths",
        ),
        "summary.json": (
            '{"joints": [], "summary": {"seconds": [1]}}',
            "summary.json: summary.seconds: must be a number, got list",
        ),
    }
    for name, (text, message) in cases.items():
        path = tmp_path / name
        if text is not None:
            path.write_text(text)
        result = CliRunner().invoke(main, ["catalogue", str(path), "-o", str(tmp_path / "o")])
        assert result.exit_code == 2 and message in result.output, result.output
        assert len(result.output.splitlines()) == 1
    assert not (tmp_path / "o").exists()


def test_catalogue_says_a_folder_is_not_the_report(tmp_path: Path) -> None:
    (tmp_path / "out").mkdir()
    result = CliRunner().invoke(
        main, ["catalogue", str(tmp_path / "out"), "-o", str(tmp_path / "o")]
    )
    assert result.exit_code == 2
    assert result.output == (
        f"tubejoin: error: {tmp_path / 'out'}: is a folder, not a JSON report "
        "(give the file batch --report wrote)\n"
    )
    assert not (tmp_path / "o").exists()


def test_large_meshes_take_four_byte_indices() -> None:
    from tubejoin.preview.page import mesh_payload

    for count, width, dtype in ((1 << 16, 2, "<u2"), ((1 << 16) + 1, 4, "<u4")):
        faces = np.array([[0, 1, count - 1]])
        payload = mesh_payload(np.zeros((count, 3)), faces, name="n")
        assert payload["index_bytes"] == width
        decoded = np.frombuffer(base64.b64decode(payload["indices"]), dtype)
        np.testing.assert_array_equal(decoded, faces.ravel())


def test_a_mesh_over_the_limit_is_shown_by_its_picture_only(built: Path, tmp_path: Path) -> None:
    from tubejoin.batch.catalogue import write_catalogue

    report = json.loads((built / "report.json").read_text())
    sizes = sorted(p.stat().st_size for p in (built / "catalogue").iterdir())
    write_catalogue(report, tmp_path / "small", max_mesh_bytes=sizes[0], links=False)
    page = (tmp_path / "small" / "index.html").read_text()
    assert page.count("data-mesh=") == 1 and urls(page) == []
    assert len(list((tmp_path / "small" / "catalogue").iterdir())) == 1


def test_a_smaller_catalogue_leaves_no_stale_mesh_scripts(built: Path, tmp_path: Path) -> None:
    """A page rebuilt into the same folder from a report of fewer joints removes the mesh
    scripts the old page had and the new one does not use."""
    from tubejoin.batch.catalogue import write_catalogue

    report = json.loads((built / "report.json").read_text())
    folder = tmp_path / "page"
    write_catalogue(report, folder, report_folder=built)
    before = sorted(p.name for p in (folder / "catalogue").glob("mesh-*.js"))
    assert len(before) > 1
    write_catalogue({**report, "joints": report["joints"][:1]}, folder, report_folder=built)
    after = sorted(p.name for p in (folder / "catalogue").glob("mesh-*.js"))
    assert len(after) <= 1 and set(after) <= set(before)


def test_a_spec_cannot_end_or_change_the_pages_script() -> None:
    from tubejoin.preview.page import inline_json

    text = inline_json({"spec": "# <!-- <script> </script> -->"})
    assert "<" not in text
    assert json.loads(text) == {"spec": "# <!-- <script> </script> -->"}
