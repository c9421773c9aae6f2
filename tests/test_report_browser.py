"""The report page in a real browser (headless Chromium, tests/browser.py): it loads with no
script error and fetches nothing, its 3-D view is drawn, hovering an axis shows its name, a
toggle hides what it names, a slider moves the hand, and names that are markup stay text."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest

import dexgroup.api as api
from browser import browser_or_skip

MODELS = Path(__file__).parent / "models"
# Seconds a page, to make and to load, mostly in Chromium, whose CPU the slow-mark report of
# conftest.py does not see (a child process still running): slow, whatever that report says.
pytestmark = pytest.mark.slow

BLUE, RED = (0x1F, 0x77, 0xB4), (0xD6, 0x27, 0x28)


@pytest.fixture(scope="module")
def browser():
    yield from browser_or_skip()


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    """The pages of the acceptance, made by the command line: `dexgroup report 2F-2RR -o …`
    (with A1, B1 actuated: free and uncontrolled screws) and the same for an Allegro-like MJCF
    model, each made once."""
    from dexgroup.cli import main

    out = tmp_path_factory.mktemp("report")
    made = {}
    for key, args in (("2f", ["2F-2RR", "--actuate", "A1,B1"]), ("allegro", [str(MODELS / "allegro_like.xml")])):
        path = out / f"{key}.html"
        main(["report", *args, "-o", str(path)])
        made[key] = path
    return made


def canvas(loaded) -> np.ndarray:
    from PIL import Image

    png = loaded.page.locator("#view3d canvas").screenshot()
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)


def near(img: np.ndarray, rgb, tol: int = 40) -> int:
    """Pixels within `tol` of a colour (shading makes the screws' pixels vary about theirs)."""
    return int((np.abs(img - np.array(rgb)).max(axis=2) < tol).sum())


def scene(loaded) -> dict:
    return loaded.page.evaluate("JSON.parse(document.getElementById('dexgroup-scene').textContent)")


@pytest.mark.parametrize("key", ["2f", "allegro"])
def test_the_page_loads_with_no_error_fetches_nothing_and_draws(browser, pages, key):
    loaded = browser.open(pages[key])
    assert loaded.problems() == []
    assert loaded.requests == [pages[key].resolve().as_uri()]  # the page itself, and nothing else
    img = canvas(loaded)
    drawn = (np.abs(img - 255).max(axis=2) > 30).mean()  # not the white background
    assert 0.005 < drawn < 0.6
    assert near(img, BLUE) > 50  # the free screws are there, in their colour
    if key == "2f":
        assert near(img, RED) > 50  # and the uncontrolled ones in theirs


def _hover(loaded, element: int, fractions=(0.9, 0.1, 0.75, 0.25)) -> str | None:
    """Move the mouse over points of an element; the title its label shows, at the first it shows one."""
    page = loaded.page
    for t in fractions:
        at = page.evaluate(f"window.dexgroupView.point({element}, {t})")
        page.mouse.move(at["x"], at["y"])
        tip = page.locator("#tip")
        if tip.is_visible():
            return tip.locator("strong").text_content()
    return None


def test_hovering_a_joint_axis_shows_its_name(browser, pages):
    loaded = browser.open(pages["2f"])
    data = scene(loaded)
    joints = [e for e in data["elements"] if e["kind"] == "joint"]
    assert [e["hover"][0] for e in joints] == ["A1", "B1", "A2", "B2"]  # single-axis joints: the joint's name
    assert _hover(loaded, joints[0]["id"]) == "A1"
    loaded.page.mouse.move(2, 2)  # off the canvas: the label goes
    assert not loaded.page.locator("#tip").is_visible()


def test_a_screw_toggle_hides_its_screw(browser, pages):
    loaded = browser.open(pages["2f"])
    page = loaded.page
    data = scene(loaded)
    red = [s["id"] for s in data["screws"] if s["role"] == "uncontrolled"]
    before = near(canvas(loaded), RED)
    for i in red:
        page.locator(f'input[type=checkbox][data-screw="{i}"]').uncheck()
    page.wait_for_timeout(200)
    assert all(not page.evaluate(f"window.dexgroupView.visible({i})") for i in red)
    after = near(canvas(loaded), RED)
    assert before > 50 and after < 0.05 * before  # the red is gone with them
    page.locator(f'input[type=checkbox][data-screw="{red[0]}"]').check()
    page.wait_for_timeout(200)
    assert near(canvas(loaded), RED) > 0.2 * before


def test_a_finger_toggle_hides_that_finger(browser, pages):
    loaded = browser.open(pages["2f"])
    page = loaded.page
    data = scene(loaded)
    first = data["fingers"][0]
    page.locator('input[type=checkbox][data-finger="finger 1"]').uncheck()
    page.wait_for_timeout(100)
    assert first["elements"] and all(not page.evaluate(f"window.dexgroupView.visible({i})") for i in first["elements"])
    others = data["fingers"][1]["elements"]
    assert all(page.evaluate(f"window.dexgroupView.visible({i})") for i in others)


def _slide(page, screw: int, index: int) -> None:
    page.evaluate(f"""(() => {{ const s = document.querySelector('input[type=range][data-screw="{screw}"]');
        s.value = "{index}"; s.dispatchEvent(new Event('input')); }})()""")
    page.wait_for_timeout(100)


def test_a_slider_moves_the_object_and_the_fingers_follow(browser, pages):
    loaded = browser.open(pages["2f"])
    page = loaded.page
    data = scene(loaded)
    screw = next(s for s in data["screws"]
                 if s["mode"] == "finite" and "rotation about any parallel to y" in s["title"])
    contact = next(e["id"] for e in data["elements"] if e["kind"] == "contact" and e["name"] == "C2")
    link = next(e["id"] for e in data["elements"] if e["kind"] == "link" and e["name"] == "finger 2")
    at_grasp = np.array(page.evaluate(f"window.dexgroupView.position({contact})"))
    before = canvas(loaded)
    _slide(page, screw["id"], len(screw["values"]) - 1)
    moved = np.array(page.evaluate(f"window.dexgroupView.position({contact})"))
    tip = np.array(page.evaluate(f"window.dexgroupView.position({link})"))[-1]
    assert np.linalg.norm(moved - at_grasp) > 0.05 * data["scale"]  # C2 turns with the object, about a line along y
    assert np.allclose(tip, moved[0], atol=1e-6)  # the finger's last link ends at its contact
    assert (np.abs(canvas(loaded) - before).max(axis=2) > 30).sum() > 100  # and the picture changes
    assert "finite branch" in page.locator(f'input[data-screw="{screw["id"]}"] ~ .mode').text_content()
    assert loaded.problems() == []


def test_where_no_finite_branch_is_known_the_slider_says_first_order_only(browser, tmp_path):
    path = tmp_path / "level.html"
    api.report("4F-4RRR-level").save(path)
    loaded = browser.open(path)
    page = loaded.page
    data = scene(loaded)
    assert data["screws"] and all(s["mode"] == "first-order" for s in data["screws"])
    notes = page.locator(".mode").all_text_contents()
    assert notes and all(n.startswith("first order only") for n in notes)
    obj = next(e["id"] for e in data["elements"] if e["kind"] == "object")
    contact = next(e["id"] for e in data["elements"] if e["kind"] == "contact")
    o0, c0 = (np.array(page.evaluate(f"window.dexgroupView.position({i})")) for i in (obj, contact))
    _slide(page, data["screws"][0]["id"], 0)
    o1, c1 = (np.array(page.evaluate(f"window.dexgroupView.position({i})")) for i in (obj, contact))
    assert np.linalg.norm(o1 - o0) > 1e-3 and np.allclose(c1, c0)  # the object moves, the fingers stay
    assert loaded.problems() == []


HOSTILE = "<img src=x onerror='window.__pwned=1'></script><script>window.__pwned=2</script><!--&amp;"


def test_names_that_are_markup_are_shown_as_text_and_run_nothing(browser, tmp_path):
    """A hand named with HTML and script, in a file whose name is markup too: the page shows
    those characters and runs none of it (the DOM has no element the names would make)."""
    folder = tmp_path / '<img src=y onerror="window.__pwned=3">'
    folder.mkdir()
    text = (MODELS.parent.parent / "catalogs" / "hands" / "2F-2RR.hand").read_text()
    text = text.replace('hand "2F-2RR"', f'hand "{HOSTILE}"')
    source = folder / "hand.hand"
    source.write_text(text)
    page_file = tmp_path / "hostile.html"
    report = api.report(str(source), actuate=["A1"])
    report.save(page_file)
    loaded = browser.open(page_file)
    page = loaded.page
    assert loaded.problems() == []  # nothing ran, so nothing was blocked either
    assert page.evaluate("window.__pwned") is None
    assert page.locator("h1").text_content() == f"Hand “{HOSTILE}”"
    assert page.title() == f"dexgroup report: {HOSTILE}"
    assert page.locator("img").count() == 0
    assert page.locator("script").count() == 3  # the scene's data block, three.js, the page's own
    assert str(folder) in page.locator("header code").text_content()
    assert scene(loaded)["hand"] == HOSTILE


def test_the_policy_blocks_any_other_script(browser, pages, tmp_path):
    """The Content-Security-Policy allows the page's own two scripts only: a script or an event
    handler put into the page some other way does not run (and the browser says it blocked it)."""
    text = pages["2f"].read_text(encoding="utf-8")
    injected = text.replace("<header>", '<header><script>window.__ran = 1</script>'
                                        '<img src="data:," onerror="window.__ran = 2">')
    path = tmp_path / "injected.html"
    path.write_text(injected, encoding="utf-8")
    loaded = browser.open(path)
    assert loaded.page.evaluate("window.__ran") is None
    blocked = [t for t in loaded.problems() if "Content Security Policy" in t]
    assert len(blocked) == 2 and len(loaded.problems()) == 2
    assert loaded.page.evaluate("window.dexgroupView.frames()") > 0  # the page's own scripts still run


def test_jupyter_shows_the_page_inline_in_a_sandboxed_frame(browser, pages, tmp_path):
    """`a.report()` in a notebook: its HTML is a frame whose scripts run apart from the notebook's
    page, under the report's own policy; Chromium draws it there."""
    import dexgroup

    a = dexgroup.analyze(dexgroup.load("2F-2RR"), actuate=["A1", "B1"])
    report = a.report()
    assert report.analysis is not a and report.analysis.hand is a.hand  # the free motions' analysis
    assert {s["role"] for s in report.scene["screws"]} == {"free", "uncontrolled"}
    snippet = report._repr_html_()
    assert snippet.startswith("<iframe") and 'sandbox="allow-scripts"' in snippet
    notebook = tmp_path / "notebook.html"
    notebook.write_text(f"<!DOCTYPE html><html><body><p>a notebook cell</p>{snippet}</body></html>", encoding="utf-8")
    loaded = browser.open(notebook, wait_for_view=False)
    frame = loaded.page.frames[1]
    frame.wait_for_function("window.dexgroupView && window.dexgroupView.frames() > 0", timeout=20000)
    assert frame.locator("h1").text_content() == "Hand “2F-2RR”"
    assert loaded.problems() == []
