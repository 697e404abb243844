"""A headless Chromium for the page tests, driven by Selenium and Debian's chromedriver.

:func:`chromium` starts it (or skips the test with the reason); :func:`visit` loads a page and
gives back what the browser saw: console messages, every URL asked for and the requests that
failed, from Chrome's DevTools log, not from the page's own code.
"""

from __future__ import annotations

import contextlib
import http.server
import io
import json
import os
import shutil
import threading
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pytest

BINARIES = ("/usr/lib/chromium/chromium", "chromium", "chromium-browser", "google-chrome")
"""Where Chromium is looked for (Debian's wrapper script, /usr/bin/chromium, wants a desktop)."""

FLAGS = (
    "--headless=new",
    "--no-sandbox",
    "--disable-dev-shm-usage",
    "--use-angle=swiftshader",  # WebGL in software: no GPU on CI
    "--enable-unsafe-swiftshader",
    "--window-size=1280,900",
    "--force-device-scale-factor=1",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-default-apps",
    "--disable-extensions",
    "--disable-sync",
)


def _binary() -> str | None:
    for name in (os.environ.get("TUBEJOIN_CHROMIUM"), *BINARIES):
        found = name and (name if os.path.isfile(name) else shutil.which(name))
        if found:
            return found
    return None


def chromium() -> Any:
    """A headless Chromium WebDriver, or skip with the reason."""
    webdriver = pytest.importorskip("selenium.webdriver", reason="selenium is not installed")
    from selenium.webdriver.chrome.service import Service

    binary, driver = _binary(), shutil.which("chromedriver")
    if binary is None or driver is None:
        why = "no Chromium or chromedriver: apt-get install chromium chromium-driver"
        if os.environ.get("TUBEJOIN_BROWSER_REQUIRED"):  # set by .ci/run, which installs them
            pytest.fail(why)
        pytest.skip(why)
    options = webdriver.ChromeOptions()
    options.binary_location = binary
    for flag in FLAGS:
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    return webdriver.Chrome(service=Service(driver), options=options)


@dataclass
class Visit:
    """What the browser logged since the last look."""

    console: list[dict[str, Any]] = field(default_factory=list)
    requests: list[str] = field(default_factory=list)
    failures: list[str] = field(default_factory=list)

    @property
    def errors(self) -> list[str]:
        return [entry["message"] for entry in self.console if entry["level"] == "SEVERE"]

    @property
    def remote(self) -> list[str]:
        """URLs that are neither ``file:``, ``data:``, ``blob:`` nor on this machine."""
        local = ("file:", "data:", "blob:", "http://127.0.0.1", "http://localhost")
        return [url for url in self.requests if not url.startswith(local)]


def logged(driver: Any) -> Visit:
    """The console messages and network events since the last call."""
    visit = Visit(console=list(driver.get_log("browser")))
    for entry in driver.get_log("performance"):
        message = json.loads(entry["message"])["message"]
        if message["method"] == "Network.requestWillBeSent":
            visit.requests.append(message["params"]["request"]["url"])
        elif message["method"] == "Network.loadingFailed":
            visit.failures.append(str(message["params"].get("errorText")))
    return visit


def visit(driver: Any, path: Path | str) -> Visit:
    """Load ``path`` as a ``file://`` URL, or a URL as it is (waits for the load event), and
    what it logged."""
    logged(driver)  # forget the last page's
    driver.get(path if isinstance(path, str) else path.resolve().as_uri())
    return logged(driver)


@contextlib.contextmanager
def served(folder: Path) -> Iterator[str]:
    """``folder`` on a static web server (Python's ``http.server``, in a thread) on
    127.0.0.1 at a free port: its base URL, ending in ``/``."""

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def __init__(self, *args: Any, **kwargs: Any) -> None:
            super().__init__(*args, directory=os.fspath(folder), **kwargs)

        def log_message(self, format: str, *args: Any) -> None:
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Quiet)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()
        thread.join()


def screenshot(element: Any) -> np.ndarray:
    """The element's pixels, ``(h, w, 3)`` float in ``[0, 1]``."""
    from matplotlib.image import imread

    return imread(io.BytesIO(element.screenshot_as_png), format="png")[..., :3]


def silhouette(pixels: np.ndarray, background: float = 240 / 255) -> np.ndarray:
    """Pixels that differ from the viewer's background, ``(h, w)`` bool."""
    return np.abs(pixels - background).max(axis=-1) > 0.03
