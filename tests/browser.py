"""A real browser for the tests of the report page: headless Chromium (Debian's `chromium`)
driven by Playwright, with a fresh profile and nothing that reaches the network by itself.

`open_page(path)` loads a file and waits for the 3-D view to have drawn; it collects what the
page writes to the console, its uncaught errors and every request it makes. Where Playwright
or Chromium is missing, the tests that need them are skipped and say which is missing
(`.ci/run` installs both).
"""

from __future__ import annotations

import shutil
import tempfile
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import pytest

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]
VIEWPORT = {"width": 1300, "height": 1000}


def chromium_path() -> str | None:
    for candidate in ("/usr/bin/chromium", shutil.which("chromium"), shutil.which("chromium-browser")):
        if candidate and Path(candidate).exists():
            return candidate
    return None


def why_no_browser() -> str | None:
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "Playwright is not installed (pip install -e '.[test]'); the report page is not tested in a browser"
    if chromium_path() is None:
        return ("no Chromium found (Debian's `chromium`; .ci/run installs it); the report page is not tested in a"
                " browser")
    return None


@dataclass
class Loaded:
    page: object  # playwright's Page
    console: list = field(default_factory=list)  # (type, text)
    errors: list = field(default_factory=list)  # uncaught exceptions
    requests: list = field(default_factory=list)  # every URL asked for

    def problems(self) -> list:
        """Console errors and uncaught exceptions (Chromium's GL performance warnings are not errors)."""
        return [t for kind, t in self.console if kind == "error"] + self.errors


class Browser:
    def __init__(self, context):
        self.context = context

    def open(self, path: Path, wait_for_view: bool = True) -> Loaded:
        page = self.context.new_page()
        loaded = Loaded(page)
        page.on("console", lambda m: loaded.console.append((m.type, m.text)))
        page.on("pageerror", lambda e: loaded.errors.append(str(e)))
        page.on("request", lambda r: loaded.requests.append(r.url))
        page.goto(Path(path).resolve().as_uri())
        if wait_for_view:
            page.wait_for_function("window.dexgroupView && window.dexgroupView.frames() > 0", timeout=20000)
        return loaded


@contextmanager
def chromium():
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory(prefix="dexgroup-chromium-") as profile, sync_playwright() as p:
        context = p.chromium.launch_persistent_context(profile, executable_path=chromium_path(), headless=True,
                                                       args=FLAGS, viewport=VIEWPORT)
        try:
            yield Browser(context)
        finally:
            context.close()


def browser_or_skip():
    """For a fixture: the browser, or the test skipped, saying what is missing."""
    why = why_no_browser()
    if why:
        pytest.skip(why)
    with chromium() as b:
        yield b
