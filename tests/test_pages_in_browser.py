"""The catalogue and viewer pages in a real headless Chromium (issue 21): offline, clean
console, thumbnails that decode, the status filter, a 3-D view that draws and orbits, and a page
of 1,000 joints that loads within its budget.

Skipped with the reason when Chromium, chromedriver or selenium is missing; ``.ci/run``
installs them, so CI always runs these.
"""

from __future__ import annotations

import json
import textwrap
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from browser import chromium, logged, screenshot, served, silhouette, visit
from click.testing import CliRunner

from tubejoin.batch.catalogue import write_catalogue
from tubejoin.cli import main

pytest.importorskip("matplotlib")

LOAD_BUDGET_MS = 2000
"""Issue 21: a catalogue of 1,000 joints loads within 2 s."""

FITTINGS = textwrap.dedent("""\
    defaults:
      segments: 24
      samples: 12
      bias: {kind: arc}
      start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 8}
      end: {radius: 8}
    joints:
      - name: elbow-90
        end: {center: [30, 0, 30], direction: [-1, 0, 0]}
      - name: elbow-45
        end: {center: [8.787, 0, 21.213], direction: [-1, 0, -1]}
      - name: reducer
        end: {center: [0, 0, 30], direction: [0, 0, -1], radius: 5}
        bias: {kind: linear}
    """)
INVALID = "name: bad\nstart: {center: [0, 0, 0], direction: [0, 0, 1], radius: -1}\n"
INVALID += "end: {center: [0, 0, 20], direction: [0, 0, -1], radius: 4}\n"
INSIDE_OUT = textwrap.dedent("""\
    name: inside-out
    segments: 12
    samples: 6
    start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
    end: {center: [0, 0, -40], direction: [0, 0, -1], radius: 10}
    """)


@pytest.fixture(scope="module")
def driver() -> Iterator[Any]:
    browser = chromium()
    try:
        yield browser
    finally:
        browser.quit()


@pytest.fixture(scope="module")
def batch(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A built batch with pictures, two problems and its catalogue: the output folder."""
    root = tmp_path_factory.mktemp("catalogue")
    specs = root / "specs"
    specs.mkdir()
    (specs / "fittings.yaml").write_text(FITTINGS)
    (specs / "bad.yaml").write_text(INVALID)
    (specs / "inside-out.yaml").write_text(INSIDE_OUT)
    out = root / "out"
    args = ["batch", str(specs), "-o", str(out), "--format", "stl,glb", "--preview"]
    args += ["--catalogue", "--report", str(out / "report.json"), "-j", "1"]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 1, result.output  # two joints are problems
    return out


def report(folder: Path) -> dict[str, Any]:
    return json.loads((folder / "report.json").read_text())


def visible_names(driver: Any) -> list[str]:
    return driver.execute_script(
        "return [...document.querySelectorAll('#joints tbody tr')]"
        ".filter(r => !r.hidden).map(r => r.dataset.name)"
    )


def test_the_catalogue_loads_offline_and_cleanly(driver: Any, batch: Path) -> None:
    seen = visit(driver, batch / "index.html")
    assert seen.errors == [] and seen.failures == []
    assert seen.remote == []
    assert seen.requests[0].endswith("/index.html")
    assert visible_names(driver) == [joint["name"] for joint in report(batch)["joints"]]


def test_the_pages_load_cleanly_from_a_web_server(
    driver: Any, batch: Path, tmp_path: Path
) -> None:
    """As from ``file://``: no console error (a page without an icon logs the server's 404 for
    /favicon.ico), no failed request, nothing but this server asked for."""
    from selenium.webdriver.common.by import By

    spec = Path(__file__).resolve().parent.parent / "samples" / "elbow.yaml"
    result = CliRunner().invoke(main, ["view", str(spec), "-o", str(batch / "elbow.html")])
    assert result.exit_code == 0, result.output
    with served(batch) as base:
        for page in ("index.html", "elbow.html"):
            seen = visit(driver, base + page)
            assert seen.errors == [] and seen.failures == [], page
            assert seen.remote == [] and all(url.startswith(base) for url in seen.requests)
        driver.get(base + "index.html")
        open_view(driver, "elbow-90")
        seen = logged(driver)
        assert seen.errors == [] and seen.failures == [] and seen.remote == []
        assert any(url.startswith(base + "catalogue/mesh-") for url in seen.requests)
        assert driver.find_element(By.CSS_SELECTOR, "#joint-view canvas")


def test_every_thumbnail_decodes(driver: Any, batch: Path) -> None:
    first = visit(driver, batch / "index.html")
    sizes = driver.execute_async_script(
        """const done = arguments[arguments.length - 1];
        const images = [...document.querySelectorAll('#joints img')];
        images.forEach(img => { img.loading = 'eager'; });
        Promise.all(images.map(img => img.decode().then(
            () => [img.naturalWidth, img.naturalHeight], () => [0, 0]))).then(done);"""
    )
    built = [joint for joint in report(batch)["joints"] if joint["status"] == "ok"]
    assert len(sizes) == len(built) == 3
    assert sizes == [[1024, 768]] * 3
    seen = logged(driver)
    assert seen.errors == [] and seen.failures == [] and seen.remote == []
    assert sum(url.endswith(".png") for url in first.requests + seen.requests) == 3


def test_the_status_filter_shows_exactly_the_failed_joints(driver: Any, batch: Path) -> None:
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import Select

    visit(driver, batch / "index.html")
    status = Select(driver.find_element(By.ID, "status"))
    for value in ("failed", "invalid", "ok"):
        status.select_by_value(value)
        expected = [j["name"] for j in report(batch)["joints"] if j["status"] == value]
        assert sorted(visible_names(driver)) == sorted(expected)
        assert expected
    status.select_by_value("")
    search = driver.find_element(By.ID, "search")
    search.send_keys("elbow")
    assert sorted(visible_names(driver)) == ["elbow-45", "elbow-90"]
    failed = driver.find_element(By.CSS_SELECTOR, 'tr[data-name="inside-out"] td.message')
    text = failed.get_attribute("textContent")  # the row is hidden by the search
    assert "volume" in text and "inside out" in text


def test_sorting_by_triangles_orders_the_rows(driver: Any, batch: Path) -> None:
    from selenium.webdriver.common.by import By

    visit(driver, batch / "index.html")
    header = driver.find_element(By.XPATH, "//th[text()='Triangles']")
    header.click()
    order = visible_names(driver)
    counts = {j["name"]: j["triangles"] for j in report(batch)["joints"]}
    numbers = [counts[name] for name in order if counts[name] is not None]
    assert numbers == sorted(numbers)
    header.click()
    assert [counts[n] for n in visible_names(driver) if counts[n] is not None] == numbers[::-1]


def open_view(driver: Any, name: str) -> Any:
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait

    driver.find_element(By.CSS_SELECTOR, f'tr[data-name="{name}"] button.open').click()
    WebDriverWait(driver, 20).until(
        lambda d: d.execute_script("return document.getElementById('joint').dataset.ready") == name
    )
    return driver.find_element(By.CSS_SELECTOR, "#joint-view canvas")


def drag(driver: Any, canvas: Any, dx: int, dy: int) -> None:
    from selenium.webdriver.common.action_chains import ActionChains

    ActionChains(driver).move_to_element(canvas).click_and_hold().move_by_offset(
        dx // 2, dy // 2
    ).move_by_offset(dx - dx // 2, dy - dy // 2).release().perform()


def test_opening_a_joint_draws_it_and_dragging_orbits_it(driver: Any, batch: Path) -> None:
    visit(driver, batch / "index.html")
    canvas = open_view(driver, "elbow-90")
    before = screenshot(canvas)
    assert before.shape[0] > 200 and before.shape[1] > 300
    assert before.std() > 0.05  # not blank
    shape = silhouette(before)
    assert 0.03 < shape.mean() < 0.8
    drag(driver, canvas, 160, 40)
    after = screenshot(canvas)
    turned = silhouette(after)
    assert (shape != turned).mean() > 0.02  # the outline moved: it orbits
    seen = logged(driver)
    assert seen.errors == [] and seen.failures == [] and seen.remote == []
    assert any("/catalogue/mesh-" in url for url in seen.requests)
    driver.execute_script("window.tubejoinView.reset()")
    np.testing.assert_array_equal(silhouette(screenshot(canvas)), shape)


def test_an_opened_joint_toggles_its_ports_and_centre_curve(driver: Any, batch: Path) -> None:
    from selenium.webdriver.common.by import By

    visit(driver, batch / "index.html")
    canvas = open_view(driver, "elbow-90")
    labels = [b.text for b in driver.find_elements(By.CSS_SELECTOR, "#joint-view .toolbar button")]
    assert "Ports and centre curve" in labels
    toggle = driver.find_element(By.XPATH, "//button[text()='Ports and centre curve']")
    shown = screenshot(canvas)
    toggle.click()
    assert toggle.get_attribute("aria-pressed") == "false"
    assert np.abs(screenshot(canvas) - shown).max() > 0.2  # the red construction went away


def test_a_failed_joint_shows_its_message_and_location(driver: Any, batch: Path) -> None:
    entries = {j["name"]: j for j in report(batch)["joints"]}
    visit(driver, batch / "index.html")
    row = driver.find_element("css selector", 'tr[data-name="bad"]')
    assert "start.radius" in row.text and entries["bad"]["source"] in row.text


def test_the_view_page_is_one_file_that_draws(driver: Any, tmp_path: Path) -> None:
    from selenium.webdriver.common.by import By

    spec = Path(__file__).resolve().parent.parent / "samples" / "tee.yaml"
    page = tmp_path / "tee.html"
    result = CliRunner().invoke(main, ["view", str(spec), "-o", str(page)])
    assert result.exit_code == 0, result.output
    seen = visit(driver, page)
    assert seen.requests == [page.resolve().as_uri()]
    assert seen.errors == [] and seen.failures == []
    canvas = driver.find_element(By.CSS_SELECTOR, "#view canvas")
    pixels = screenshot(canvas)
    assert pixels.std() > 0.05 and 0.03 < silhouette(pixels).mean() < 0.8
    assert "tee" in driver.find_element(By.ID, "spec").text


def bounding_sphere_in_view(driver: Any) -> float:
    """How much of the view's narrower field of view the mesh's bounding sphere fills: the
    sine of its angular radius seen from the camera over that of half the field,
    :math:`(r / d) / \\sin(\\min(\\varphi_v, \\varphi_h) / 2)`, with
    :math:`\\tan(\\varphi_h / 2) = a \\tan(\\varphi_v / 2)` for the aspect ratio :math:`a`;
    at most 1 where all of it is in view."""
    return driver.execute_script(
        """const view = window.tubejoinView, camera = view.camera, sphere = view.sphere;
        const v = camera.fov * Math.PI / 180;
        const h = 2 * Math.atan(Math.tan(v / 2) * camera.aspect);
        const canvas = view.canvas;
        if (Math.abs(camera.aspect - canvas.width / canvas.height) > 1e-6) return NaN;
        const d = camera.position.distanceTo(sphere.center);
        return (sphere.radius / d) / Math.sin(Math.min(v, h) / 2);"""
    )


def framed(pixels: np.ndarray) -> bool:
    """The silhouette keeps off every edge of the picture."""
    shape = silhouette(pixels)
    return shape.any() and not (
        shape[0].any() or shape[-1].any() or shape[:, 0].any() or shape[:, -1].any()
    )


def test_the_first_view_fits_a_tall_part_and_so_do_reset_and_resize(
    driver: Any, tmp_path: Path
) -> None:
    """The camera stands back far enough for the bounding sphere to fit in the vertical and
    the horizontal field of view, on opening, after a resize to a narrow window and on
    reset (the hose adapter is 3.4 times as tall as it is wide)."""
    from selenium.webdriver.common.by import By

    spec = Path(__file__).resolve().parent.parent / "samples" / "hose-barb-19.yaml"
    page = tmp_path / "hose.html"
    result = CliRunner().invoke(main, ["view", str(spec), "-o", str(page)])
    assert result.exit_code == 0, result.output
    size = driver.get_window_size()
    try:
        visit(driver, page)
        canvas = driver.find_element(By.CSS_SELECTOR, "#view canvas")
        assert 0.85 < bounding_sphere_in_view(driver) <= 1.0
        assert framed(screenshot(canvas))
        driver.set_window_size(500, 900)  # narrower than tall: the horizontal field binds
        driver.execute_script("window.dispatchEvent(new Event('resize'))")
        assert 0.85 < bounding_sphere_in_view(driver) <= 1.0
        assert framed(screenshot(canvas))
        drag(driver, canvas, 120, 60)
        driver.execute_script("window.tubejoinView.reset()")
        assert 0.85 < bounding_sphere_in_view(driver) <= 1.0
        assert framed(screenshot(canvas))
    finally:
        driver.set_window_size(size["width"], size["height"])


def test_a_thousand_joints_load_within_the_budget(
    driver: Any, batch: Path, tmp_path: Path
) -> None:
    real = [dict(joint) for joint in report(batch)["joints"]]
    joints = []
    for index in range(1000):
        entry = dict(real[index % len(real)])
        entry["name"] = f"{entry['name']}-{index:04d}"
        joints.append(entry)
    summary = {"joints": 1000, "ok": sum(j["status"] == "ok" for j in joints)}
    write_catalogue({"joints": joints, "summary": summary}, tmp_path / "big")
    timings = []
    for _ in range(2):  # the better of a first load and a reload: the machine is shared
        seen = visit(driver, tmp_path / "big" / "index.html")
        assert seen.errors == [] and seen.failures == [] and seen.remote == []
        timings.append(
            driver.execute_script(
                "return performance.getEntriesByType('navigation')[0].loadEventEnd"
            )
        )
    assert 0 < min(timings) < LOAD_BUDGET_MS, timings
    assert len(visible_names(driver)) == 1000
    pictures = sum(url.endswith(".png") for url in seen.requests)
    assert pictures < 100  # lazy: only the rows near the window
    assert not any("/catalogue/mesh-" in url for url in seen.requests)
    assert len(list((tmp_path / "big" / "catalogue").iterdir())) == 3  # one per mesh file


def test_the_published_example_catalogue_loads_cleanly(driver: Any) -> None:
    page = Path(__file__).resolve().parent.parent / "docs" / "catalogue" / "index.html"
    seen = visit(driver, page)
    assert seen.errors == [] and seen.failures == [] and seen.remote == []
    broken = driver.execute_async_script(
        """const done = arguments[arguments.length - 1];
        const images = [...document.querySelectorAll('#joints img')];
        images.forEach(img => { img.loading = 'eager'; });
        Promise.all(images.map(img => img.decode().then(() => null, () => img.src)))
            .then(found => done(found.filter(Boolean)));"""
    )
    assert broken == []
    canvas = open_view(driver, "tee")
    assert screenshot(canvas).std() > 0.05
