"""The grammars' LALR tables ship as data (grammar/NAME.lark.json), fresh, and are what the parsers use."""

from __future__ import annotations

import json
import tempfile
from importlib import resources
from pathlib import Path

import lark
import pytest

from dexgroup import api
from dexgroup.language import grammars
from dexgroup.language.parser import _ToModel, _WholeWords

FOLDER = resources.files("dexgroup.grammar")
# Every form of the .hand language that the catalog hands leave out.
EVERY_FORM = """hand "every form" {  # a comment
    finger 1 { helical A along u pitch 0.5  prismatic along x  universal B along v, w  cylindrical C along y
               spherical S  helical H along h pitch p  contact C1 line-contact along u normal z }
    finger f2 { revolute D along d  contact C2 soft-finger normal n }
    parallel u line(A, B) v
    perpendicular x y
    actuate m: A B:v
    actuate C:y
    couple B:w = 0.5 * A - 0.2 * C:y + 1 * D
}
"""


def _stored(name: str) -> dict:
    return json.loads(FOLDER.joinpath(f"{name}.lark.json").read_text(encoding="utf-8"))


@pytest.mark.parametrize("name", sorted(grammars.GRAMMARS))
def test_shipped_tables_are_fresh(name):
    """Made from the grammar's present text and options: after editing a grammar, run
    `python -m dexgroup.language.grammars` (stale tables would be compiled again at every start)."""
    text = FOLDER.joinpath(f"{name}.lark").read_text(encoding="utf-8")
    assert _stored(name)["key"]["grammar"] == grammars._key(name, text)["grammar"], "run python -m dexgroup.language.grammars"


def test_parsers_load_the_tables_without_compiling_or_a_cache(monkeypatch):
    def no_compiling(*args, **kwargs):
        raise AssertionError("compiled a grammar")

    monkeypatch.setattr(grammars, "_compile", no_compiling)
    before = set(Path(tempfile.gettempdir()).glob(".lark_*"))
    for name in grammars.GRAMMARS:
        assert isinstance(grammars.parser(name), lark.Lark)
    assert set(Path(tempfile.gettempdir()).glob(".lark_*")) == before  # no pickle left in the temp dir


def _samples() -> dict[str, list[str]]:
    """Texts for each grammar: the catalog hands, the rule files, their expressions and conditions."""
    rule_files = [p.read_text(encoding="utf-8") for p in sorted(Path(str(resources.files("dexgroup.rules"))).glob("*.rules"))]
    clauses = [(c.data, str(c.children[0]).strip()) for text in rule_files
               for c in grammars.parser("rules").parse(text).iter_subtrees()]
    return {
        "hand": [p.read_text(encoding="utf-8") for p in api.catalog().values()] + [EVERY_FORM],
        "rules": rule_files,
        "terms": [e for kind, e in clauses if kind in ("match", "gives", "within")],
        "conditions": [e for kind, e in clauses if kind == "when"],
    }


@pytest.mark.parametrize("name", sorted(grammars.GRAMMARS))
def test_stale_tables_are_compiled_from_the_grammar_and_parse_the_same(name, monkeypatch):
    """A grammar whose tables do not match is compiled from its text; both read the same texts alike."""
    options = {"postlex": _WholeWords(), "transformer": _ToModel()} if name == "hand" else {"propagate_positions": True}
    samples = _samples()[name]
    fresh = grammars.parser(name, **options)
    monkeypatch.setattr(grammars, "_key", lambda name, text: {"grammar": "edited", "lark": lark.__version__})
    compiled = grammars.parser(name, **options)
    assert compiled.source_path == f"{name}.lark" and fresh.source_path == "<deserialized>"
    assert samples
    for text in samples:
        assert compiled.parse(text) == fresh.parse(text)
