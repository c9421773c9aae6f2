"""Whatever text it is given, the parser returns a Hand or raises DexgroupError.

Two sources of input: random text over an alphabet that favours the
language's own characters, and random mutations of the catalog hands (the
inputs most likely to get deep into the parser and the validator).
"""

from __future__ import annotations

import os
import re
import unicodedata

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import dexgroup
from dexgroup.errors import EXCERPT_WIDTH
from support import CATALOG, HANDS_DIR

HANDS = [(name, (HANDS_DIR / name).read_text(encoding="utf-8")) for name in CATALOG]

VOCABULARY = [
    "hand", "finger", "revolute", "prismatic", "helical", "cylindrical", "universal",
    "spherical", "along", "pitch", "contact", "normal", "parallel", "perpendicular",
    "line", "actuate", "{", "}", "(", ")", ",", ":", "#", '"', '"h"', "\n", " ", "\t",
    "x", "y", "z", "u1", "A1", "C1", "C2", "1", "thumb", "0.5", "-2", "A1:u1", "A1:z:slide",
    "point-with-friction", "soft-finger", "pc", "line-with-friction", "pwf",
    "line(C1, C2)", "\r", "\f", "é", "∥",
]

# Tokens as the mutations see them: words (with `-`, `:`, `.`), and single other characters.
TOKEN = re.compile(r"[A-Za-z0-9_.:-]+|\s+|.", re.S)

# DEXGROUP_FUZZ_EXAMPLES=5000 for a longer hunt than CI's.
SETTINGS = settings(
    max_examples=int(os.environ.get("DEXGROUP_FUZZ_EXAMPLES", 300)),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)


def parses_or_reports(text: str) -> None:
    try:
        hand = dexgroup.parse_text(text, "fuzz.hand")
    except dexgroup.DexgroupError as err:
        # The error must also render (the CLI prints it) and serialise.
        rendered = err.render()
        assert rendered.startswith("fuzz.hand")
        if err.span.line >= 1:
            # The excerpt shows the line the error is on, counted as the parser counts
            # lines (at "\n" only: "\r" and "\f" are whitespace inside a line), as the
            # parser reads it (without a byte-order mark, composed), or a window of it.
            lines = unicodedata.normalize("NFC", text.removeprefix("\ufeff")).split("\n")
            assert err.span.line <= len(lines)
            line = lines[err.span.line - 1].removesuffix(chr(13))
            if len(line) <= EXCERPT_WIDTH:
                assert f" {err.span.line} | {line}" in rendered
            else:
                shown = rendered.split(f" {err.span.line} | ", 1)[1].split("\n", 1)[0]
                assert shown.strip("…") in line and len(shown) <= EXCERPT_WIDTH + 2
        assert err.to_json()["error"] == err.label
    else:
        assert isinstance(hand, dexgroup.Hand)


@SETTINGS
# Found by these tests (fixed): an empty file showed no excerpt line; "\r" and "\f"
# shifted the line shown under an error; a keyword ran into the next word.
@example("")
@example('hand "h" {\r finger 1 {\f revolute A1 along u1 }\n}')
@example('hand "h" { finger 1 { revolute A1 alongu1 contact C1 pcwf } }')
@given(st.text(alphabet=st.sampled_from(sorted(set("".join(VOCABULARY)))) | st.characters(), max_size=200))
def test_random_text(text):
    parses_or_reports(text)


@SETTINGS
@given(st.lists(st.sampled_from(VOCABULARY), max_size=60).map(" ".join))
def test_random_token_soup(text):
    parses_or_reports(text)


def _mutate(tokens: list[str], data) -> list[str]:
    for _ in range(data.draw(st.integers(1, 4), label="mutations")):
        if not tokens:
            tokens = [""]
        i = data.draw(st.integers(0, len(tokens) - 1), label="at")
        op = data.draw(st.sampled_from(["delete", "duplicate", "swap", "insert", "char"]), label="op")
        if op == "delete":
            del tokens[i]
        elif op == "duplicate":
            tokens.insert(i, tokens[i])
        elif op == "swap":
            j = data.draw(st.integers(0, len(tokens) - 1), label="with")
            tokens[i], tokens[j] = tokens[j], tokens[i]
        elif op == "insert":
            tokens.insert(i, data.draw(st.sampled_from(VOCABULARY), label="token"))
        else:  # delete, duplicate or replace one character of a token
            t = tokens[i]
            k = data.draw(st.integers(0, max(len(t) - 1, 0)), label="char")
            c = data.draw(st.sampled_from(["", t[k : k + 1] * 2, "-", ":", "#", "{", "}", "1"]), label="by")
            tokens[i] = t[:k] + c + t[k + 1 :]
    return tokens


@pytest.mark.slow
@SETTINGS
@given(st.sampled_from(HANDS), st.data())
def test_mutated_catalog_hands(named, data):
    _, text = named
    parses_or_reports("".join(_mutate(TOKEN.findall(text), data)))
