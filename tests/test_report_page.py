"""The report page as a file: self-contained (no source to fetch, the vendored three.js pinned
with its licence), its policy naming exactly its own scripts, under 8 MB, names escaped; and
the sliders' paths: finite motions of the closed chain, or first order only."""

from __future__ import annotations

import base64
import hashlib
import re
from html.parser import HTMLParser
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

import dexgroup
import dexgroup.api as api
from dexgroup.certificate import lie
from dexgroup.render.drawing import drawing
from dexgroup.render import motion, page as pg
from dexgroup.render.scene import _follower, scene

MODELS = Path(__file__).parent / "models"
THREE_SHA256 = "f208fdce4df08232c0ee7c2340f48de07e30bb328761832ecb11abe9f9df880c"


def test_three_js_is_the_pinned_build_with_its_licence():
    assets = resources.files("dexgroup.render").joinpath("assets")
    code = assets.joinpath("three.min.js").read_bytes()
    assert hashlib.sha256(code).hexdigest() == THREE_SHA256  # a changed build is a deliberate update (assets/README.md)
    head = code[:1500].decode()
    assert head.startswith("/*! three.js r187 (npm three@0.187.0)")
    licence = assets.joinpath("three.LICENSE").read_text()
    assert "The MIT License" in licence
    assert all(line.strip() in head for line in licence.splitlines() if line.strip())  # the whole notice, in the script


class _Page(HTMLParser):
    """What a page would fetch (src, href, … and CSS url()), its inline scripts and styles, and its policy."""

    def __init__(self, text: str):
        super().__init__(convert_charrefs=True)
        self.sources, self.scripts, self.styles, self.policy = [], [], [], None
        self._in = None
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        fetched = ("src", "href", "action", "srcset", "poster", "data", "xlink:href")
        self.sources += [v for k, v in attrs if k in fetched]
        if tag == "meta" and a.get("http-equiv", "").lower() == "content-security-policy":
            self.policy = a["content"]
        self._in = (tag, a.get("type"))
        if tag in ("script", "style"):
            (self.scripts if tag == "script" else self.styles).append([a.get("type"), ""])

    def handle_endtag(self, tag):
        self._in = None

    def handle_data(self, data):
        if self._in and self._in[0] in ("script", "style"):
            (self.scripts if self._in[0] == "script" else self.styles)[-1][1] += data


def _hash(text: str) -> str:
    return "'sha256-" + base64.b64encode(hashlib.sha256(text.encode()).digest()).decode() + "'"


@pytest.fixture(scope="module")
def two_finger() -> str:
    return api.report("2F-2RR", actuate=["A1", "B1"]).html


def test_the_page_fetches_nothing_and_its_policy_allows_its_own_scripts_only(two_finger):
    p = _Page(two_finger)
    assert p.sources == []  # no src, no href: everything is inlined
    assert not re.search(r"url\(\s*['\"]?(https?:)?//", two_finger)
    # the only http:// text: XML namespaces (SVG's, XHTML's inside three.js), which name, not fetch
    assert set(re.findall(r"https?://[^\s\"'<>)]*", two_finger)) <= {"http://www.w3.org/2000/svg", "http://www.w3.org/1999/xhtml"}
    policy = dict(part.strip().split(" ", 1) for part in p.policy.split(";"))
    assert policy["default-src"] == "'none'"
    code = [text for kind, text in p.scripts if kind is None]
    assert len(code) == 2 and [kind for kind, _ in p.scripts] == ["application/json", None, None]
    assert policy["script-src"].split() == [_hash(t) for t in code]
    assert policy["style-src"].split() == [_hash(t) for _, t in p.styles]
    assert "unsafe" not in p.policy
    assert len(two_finger.encode()) < 8 * 2**20


def test_a_name_that_ends_the_data_block_is_escaped():
    hostile = "</script><script>alert(1)</script><!-- & \u2028"
    block = pg.data_block({"hand": hostile})
    assert "<" not in block and ">" not in block and "&" not in block and "\u2028" not in block
    import json

    assert json.loads(block)["hand"] == hostile


def test_a_page_over_the_limit_is_refused(monkeypatch):
    monkeypatch.setattr(pg, "LIMIT", 1000)
    with pytest.raises(dexgroup.DexgroupError, match="over the"):
        pg.page("t", "", [], {"elements": [], "fingers": [], "screws": [], "analyses": [], "scale": 1})


@pytest.mark.slow
def test_the_allegro_mjcf_page_is_under_the_limit():
    text = api.report(str(MODELS / "allegro_like.xml")).html
    assert 0.5 * 2**20 < len(text.encode()) < 8 * 2**20
    assert _Page(text).sources == []
    assert "C_thumb_tip" in text  # the imported fingers are there


def _chart(follower, Theta):
    return follower.T.T @ lie.log(follower.cc.displacement(Theta))


def test_the_sliders_follow_finite_motions_of_the_closed_chain():
    """Every frame of a finite path closes the chain (and keeps the locked axes still), and puts
    the object where the chart says; along a factor of the proved product, the object's
    displacement is exp(s ξ) itself."""
    hand = dexgroup.load("2F-2RR")
    d = drawing(hand, actuate=["A1", "B1"])
    for role, locked in (("free", frozenset()), ("uncontrolled", d.locked)):
        follower, local = _follower(d, locked)
        assert motion.finite_branch(local, follower.T.shape[1])
        for e in d.find("motion", role=role):
            xi = motion.twist(e.motion, e.points[0], e.direction, e.pitch)
            values, thetas = motion.follow(follower, xi, 0.3)
            assert len(values) >= 11 and 0.0 in values
            for s, Theta in zip(values, thetas):
                assert np.linalg.norm(follower.cc.residual(Theta)) < 1e-9
                assert np.linalg.norm(follower.locked @ Theta) < 1e-9
                assert np.allclose(_chart(follower, Theta), s * follower.T.T @ xi, atol=1e-9)
            if e.term == "{R(C1, line(C1,C2))}":  # a factor: its one-parameter subgroup lies in the set
                g = follower.cc.displacement(thetas[-1])
                assert np.allclose(g, lie.exp(xi, values[-1]), atol=1e-8)


def test_a_branch_point_gives_first_order_only():
    d = drawing(dexgroup.load("4F-4RRR-level"))
    data = scene(d)
    follower, local = _follower(d, frozenset())
    assert local.verdict == "branch-point" and not motion.finite_branch(local, follower.T.shape[1])
    assert data["screws"] and {s["mode"] for s in data["screws"]} == {"first-order"}
    assert all(s["note"].startswith("first order only") and s["moving"] == [s["moving"][0]] for s in data["screws"])
    assert "branch point" in data["analyses"][0]


@pytest.mark.slow
def test_report_cli(capsys, tmp_path):
    from dexgroup.cli import main

    out = tmp_path / "r.html"
    main(["report", "2F-2RR", "-o", str(out), "--format", "json"])
    data = __import__("json").loads(capsys.readouterr().out)
    assert data["written"] == str(out) and data["bytes"] == len(out.read_bytes()) < 8 * 2**20
    assert (data["hand"], data["status"]) == ("2F-2RR", "proved")
    assert [s["mode"] for s in data["screws"]] == ["finite"] * 4
    main(["report", "2F-2RR", "-o", str(out)])  # the same page again: left as it is
    assert capsys.readouterr().out.startswith(f"wrote {out} (0.")


@pytest.mark.parametrize("args, label", [
    (["-o", "r.pdf"], "bad-output"),
    (["-o", "r.html", "--actuate", "Q7"], "unknown-axis"),
])
def test_report_cli_errors(capsys, tmp_path, args, label):
    from dexgroup.cli import main

    args = [str(tmp_path / a) if a.startswith("r.") else a for a in args]
    with pytest.raises(SystemExit) as e:
        main(["report", "2F-2RR", *args, "--format", "json"])
    assert e.value.code == 2
    assert __import__("json").loads(capsys.readouterr().out)["error"] == label
    assert not any(tmp_path.iterdir())


def test_model_options_are_for_models(capsys, tmp_path):
    from dexgroup.cli import main

    with pytest.raises(SystemExit) as e:
        main(["report", "2F-2RR", "-o", str(tmp_path / "r.html"), "--palm", "base"])
    assert e.value.code == 2 and "--palm reads a URDF or MJCF model" in capsys.readouterr().err
