"""The grammars' LALR tables ship as data (grammar/NAME.lark.json), fresh, and are what the parsers use."""

from __future__ import annotations

import json
import tempfile
from importlib import resources
from pathlib import Path

import lark
import pytest

from dexgroup import api, grammars
from dexgroup.parser import _ToModel, _WholeWords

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
    `python -m dexgroup.grammars` (stale tables would be compiled again at every start)."""
    text = FOLDER.joinpath(f"{name}.lark").read_text(encoding="utf-8")
    assert _stored(name)["key"]["grammar"] == grammars._key(name, text)["grammar"], "run python -m dexgroup.grammars"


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


def _outcome(p, text):
    """What a parser makes of text: its result, or its error with everything a message uses."""
    try:
        result = p.parse(text)
    except lark.exceptions.UnexpectedInput as e:
        expected = getattr(e, "expected", None) or getattr(e, "allowed", None)
        token = getattr(e, "token", None)
        return type(e).__name__, e.line, e.column, getattr(e, "pos_in_stream", None), sorted(expected or ()), \
            (token, getattr(token, "type", None))
    if isinstance(result, lark.Tree):  # every token, with every one of its fields
        return "parsed", result, [tuple(getattr(t, f) for f in lark.Token.__slots__) for t in result.scan_values(lambda v: True)]
    return "parsed", result


@pytest.mark.parametrize("callbacks", [False, True])
def test_quick_lexer_and_loop_read_every_text_as_lark_s_own(callbacks):
    """The `.hand` parser's QuickLexer and QuickParser: the same tokens, tree, models, end and
    errors as Lark's contextual lexer and LALR loop, on the catalog hands and on texts broken in
    every way a mutation can."""
    import random

    from dexgroup.lark_loops import TESTED_LARK

    if not lark.__version__.startswith(TESTED_LARK):
        pytest.skip(f"Lark {lark.__version__}: the parser uses Lark's own loops (the quick ones are for {TESTED_LARK})")

    from dexgroup.lark_loops import QuickLexer, QuickParser, _QuickLoop

    # Without the callbacks, the parse tree holds every token (the grammar keeps them all);
    # with them, the models.
    options = {"postlex": _WholeWords(), **({"transformer": _ToModel()} if callbacks else {})}
    quick = grammars.parser("hand", **options, _plugins={"ContextualLexer": QuickLexer, "LALR_Parser": QuickParser})
    plain = grammars.parser("hand", **options)
    assert type(quick.parser.lexer.lexer) is QuickLexer and type(quick.parser.parser.parser) is _QuickLoop
    assert type(plain.parser.lexer.lexer) is not QuickLexer and type(plain.parser.parser.parser) is not _QuickLoop
    rng = random.Random(12)
    pieces = ["revolute", "along", "alongu1", "{", "}", "(", ",", ":", "1", "-0.5", '"', "@", "# c\n", "\n\n", "é1", "A1:u"]
    for text in _samples()["hand"]:
        texts = [text, text + "\n  # trailing\n   ", text.rstrip("}\n ")]
        for _ in range(30):
            i = rng.randrange(len(text))
            texts += [text[:i], text[:i] + rng.choice(pieces) + text[i:], text[:i] + text[i + rng.randrange(1, 8):]]
        for t in texts:
            assert _outcome(quick, t) == _outcome(plain, t), t


def test_the_hand_parser_runs_the_quick_loops():
    """Not Lark's own loops, which the parser falls back to under a Lark series the quick loops
    were not compared with."""
    import lark

    from dexgroup.lark_loops import TESTED_LARK, QuickLexer, _QuickLoop
    from dexgroup.parser import hand_parser

    if not lark.__version__.startswith(TESTED_LARK):
        assert type(hand_parser().parser.lexer.lexer) is not QuickLexer
        pytest.skip(f"Lark {lark.__version__}: its own loops (the quick ones are tested with {TESTED_LARK})")

    assert type(hand_parser().parser.lexer.lexer) is QuickLexer
    assert type(hand_parser().parser.parser.parser) is _QuickLoop
