"""Errors in rule files are for people: the label, the words, the line and the column.

Each case writes `«` where the error must point (support.marked removes the mark
before parsing); the rendered error must show that line of the file with its
caret under the mark.
"""

from __future__ import annotations

import pytest

from dexgroup.errors import DexgroupError
from dexgroup.rulebook.files import load_rules, parse_rules
from support import caret_columns, marked

CLAUSES = {
    "family": "family absorption",
    "match": "match  R(N, u) · S(N)",
    "gives": "gives  S(N)",
    "when": "",
    "cite": 'cite   "closure of S(N)"',
}


def rule(head: str = 'rule r1 "a rotation lies in S(N)" {', **changes: str) -> str:
    """A good rule with some clauses changed (`None` leaves one out, `extra` adds one)."""
    clauses = {**CLAUSES, **{k: v for k, v in changes.items() if k != "extra"}}
    lines = [v for v in clauses.values() if v] + ([changes["extra"]] if "extra" in changes else [])
    return "# a rule file\n" + head + "\n" + "".join(f"    {c}\n" for c in lines) + "}\n"


def test_a_good_rule_reads():
    [r] = parse_rules(rule(when="when   nonparallel(line(N, M), u), distinct(N, M)", match="match  R(N, u) · S(M)",
                           gives="gives  S(M)"), "x.rules")
    assert (r.id, r.name, r.family, r.relation, r.cite, r.line) == ("r1", "a rotation lies in S(N)", "absorption", "=",
                                                                    "closure of S(N)", 2)
    assert [str(c) for c in r.conditions] == ["nonparallel(line(M, N), u)", "distinct(N, M)"]  # line(…) in canonical order


def test_scope_citations_and_a_proof_read():
    [r] = parse_rules(rule(cite='cite   herve1978, rojas2016 "eq. (5)", "a remark"',
                           extra='scope  global\n    proof  "First paragraph,\n            two lines # not a comment.\n\n'
                                 '            A second one, with \\"quotes\\"."'), "x.rules")
    assert r.scope == "global"
    assert r.refs == (("herve1978", ""), ("rojas2016", "eq. (5)"), ("", "a remark"))
    assert r.cite == "Hervé (1978); Rojas & Dollar (2016), eq. (5); a remark"
    assert r.proof == 'First paragraph,\ntwo lines # not a comment.\n\nA second one, with "quotes".'
    assert r.statement == "{R(N, u)}·{S(N)} = {S(N)}"  # global: no "near the identity"
    [r] = parse_rules(rule(), "x.rules")
    assert (r.scope, r.proof) == ("local", "")  # the weaker claim, and checked numerically only
    assert r.statement == "{R(N, u)}·{S(N)} = {S(N)} (near the identity)"


def test_every_shipped_rule_states_its_scope_proof_and_cites_keys_of_the_bibliography():
    from dexgroup.rulebook.bibliography import entries, label

    shipped = load_rules()
    for r in shipped:
        clauses = dict(r.spans)
        assert "scope" in clauses, f"{r.id} does not state its scope"
        assert r.proof, f"{r.id} has no proof"
        assert r.refs and all(k in entries() for k, _ in r.refs), f"{r.id} cites free text or an unknown key"
    assert label("herve1978") == "Hervé (1978)" and label("bruyninckx1995") == "Bruyninckx et al. (1995)"
    assert label("rojas2016") == "Rojas & Dollar (2016)" and label("muller2018") == "Müller (2018)"
    assert {r.id for r in shipped if r.scope == "global"} >= {"gen-T3-3T", "int-GS-GS", "cf-H", "ins-R-S"}
    assert {"gen-G-3R", "int-TS-TS", "int-GR-GS", "gen-D-TSS"} <= {r.id for r in shipped if r.scope == "local"}


CASES = [
    # -- clauses -------------------------------------------------------------------------------
    pytest.param(rule(family="family «generaton"), "bad-rule",
                 ["unknown rule family 'generaton'", "did you mean 'generation'"], id="unknown-family"),
    pytest.param(rule(match=None, head='«rule r1 "no match" {'), "bad-rule", ["rule r1 has no `match` clause"],
                 id="missing-match"),
    pytest.param(rule(cite=None, head='«rule r1 "no cite" {'), "bad-rule", ["rule r1 has no `cite` clause"],
                 id="missing-cite"),
    pytest.param(rule(gives=None, head='«rule r1 "no result" {'), "bad-rule", ["neither `gives` nor `within`"],
                 id="missing-result"),
    pytest.param(rule(extra="within «S(N)"), "bad-rule", ["both `gives` and `within`"], id="gives-and-within"),
    pytest.param(rule(extra="gives  «S(N)"), "bad-rule", ["two `gives` clauses"], id="two-gives"),
    pytest.param(rule(cite="cite   herve1978, «herve1987"), "bad-rule",
                 ["unknown citation key 'herve1987'", "references.bib", "did you mean 'herve1978'"], id="unknown-key"),
    pytest.param(rule(extra="scope  «globally"), "bad-rule", ["unknown scope 'globally'", "did you mean 'global'"],
                 id="unknown-scope"),
    pytest.param(rule(extra='proof  «no quotes'), "bad-rule", ["unexpected 'no'"], id="unquoted-proof"),
    # -- variables ------------------------------------------------------------------------------
    pytest.param(rule(gives="gives  T(cross(u, «s))"), "bad-rule",
                 ["'s' appears in the result but not in `match`"], id="result-variable-unbound"),
    pytest.param(rule(gives="gives  C(N, u) · S(«C)"), "bad-rule",
                 ["'C' appears in the result but not in `match`"], id="result-point-named-like-a-subgroup"),
    pytest.param(rule(when="when   nonparallel(line(N, «e), u)"), "bad-rule",
                 ["condition names 'e', which `match` does not bind"], id="condition-variable-unbound"),
    # -- conditions -----------------------------------------------------------------------------
    pytest.param(rule(when="when   «nonparalel(u, v)"), "bad-rule",
                 ["unknown condition 'nonparalel'", "did you mean 'nonparallel'"], id="unknown-condition"),
    pytest.param(rule(when="when   distinct(N, N), «offaxis(N, N, u)"), "bad-rule",
                 ["unknown condition 'offaxis'", "did you mean 'off-axis'"], id="unknown-second-condition"),
    # Arguments are typed by the condition's registration (engine/conditions.py).
    pytest.param(rule(when="when   distinct(«u, N)"), "bad-rule",
                 ["argument 1 of distinct should be a point, not the direction 'u'"], id="condition-argument-kind"),
    pytest.param(rule(when="when   nonparallel(cross(u, «N), u)"), "bad-rule",
                 ["cross(…) takes two directions; 'N' is a point"], id="condition-cross-of-a-point"),
    pytest.param(rule(when="when   off-axis(N, N, «2)"), "bad-rule",
                 ["argument 3 of off-axis should be a direction, not the number 2"], id="condition-number"),
    pytest.param(rule(when="when   «nonparallel(u)"), "bad-rule", ["nonparallel takes 2 arguments, not 1"],
                 id="condition-arity"),
    pytest.param(rule(when="when   «distinct(N)"), "bad-rule", ["distinct takes two or more arguments, not 1"],
                 id="condition-arity-variadic"),
    # The caret stands where reading stops: an argument list must follow the name.
    pytest.param(rule(when="when   nonparallel «u, v"), "bad-rule", ["cannot read this condition"],
                 id="condition-unreadable"),
    # -- expressions ----------------------------------------------------------------------------
    pytest.param(rule(gives="gives  «Q(N)"), "bad-expression", ["unknown subgroup 'Q'"], id="unknown-subgroup"),
    pytest.param(rule(match="match  R(N, u) · «Sph(N)"), "bad-expression", ["unknown subgroup 'Sph'"],
                 id="unknown-subgroup-in-match"),
    pytest.param(rule(gives="gives  «S(N, u)"), "bad-expression", ["S takes 1 argument, not 2"],
                 id="subgroup-arity"),
    pytest.param(rule(gives="gives  S(N) ·«· S(N)"), "bad-expression", ["cannot read the expression here"],
                 id="expression-syntax"),
    # -- the file's syntax ----------------------------------------------------------------------
    pytest.param('rule r1 "no brace"\n    «family absorption\n}\n', "bad-rule", ["unexpected 'family'", "expected '{'"],
                 id="missing-opening-brace"),
    pytest.param(rule(family="«famly absorption"), "bad-rule", ["unexpected 'famly'", "did you mean 'family'"],
                 id="misspelled-clause"),
    pytest.param(rule().removesuffix("}\n") + "# the end«", "bad-rule", ["missing closing brace '}'"],
                 id="missing-closing-brace"),
    pytest.param(rule() + "«}\n", "bad-rule", ["unexpected '}'", "expected 'rule'"], id="stray-brace"),
    pytest.param("rule r1 «'single quotes' {\n}\n", "bad-rule", ["unexpected ''single'", "a quoted string"],
                 id="unquoted-name"),
]


def assert_points_at(err: DexgroupError, text: str, where: tuple[int, int], label: str, words: list[str]):
    assert err.label == label
    for w in words:
        assert w in err.message
    assert (err.span.line, err.span.column) == where, err.render()
    # The excerpt shows the file's own line, with the caret under the mark.
    assert caret_columns(err.render())[0] == (text.split("\n")[where[0] - 1], where[1]), err.render()


@pytest.mark.parametrize("source, label, words", CASES)
def test_rule_file_error(source, label, words):
    text, where, _ = marked(source)
    with pytest.raises(DexgroupError) as info:
        parse_rules(text, "broken.rules")
    assert info.value.path == "broken.rules"
    assert_points_at(info.value, text, where, label, words)


def test_duplicate_rule_id_across_files(tmp_path):
    first, second = tmp_path / "a.rules", tmp_path / "b.rules"
    first.write_text(rule(head='rule ru "an id inside the keyword" {'), encoding="utf-8")
    source = rule() + "\n" + rule(head='rule «ru "the same id again" {')
    text, where, _ = marked(source)
    second.write_text(text, encoding="utf-8")
    with pytest.raises(DexgroupError) as info:
        load_rules([first, second])
    err = info.value
    assert err.path == str(second)
    assert f"rule id 'ru' is used twice (first in {first}:2)" in err.message
    assert_points_at(err, text, where, "bad-rule", ["ru"])
    assert len(load_rules([first])) == 1  # each file alone is fine


def test_duplicate_rule_id_in_one_file(tmp_path):
    path = tmp_path / "a.rules"
    text, where, _ = marked(rule() + rule(head='rule «r1 "again" {'))
    path.write_text(text, encoding="utf-8")
    with pytest.raises(DexgroupError) as info:
        load_rules([path])
    assert_points_at(info.value, text, where, "bad-rule", ["rule id 'r1' is used twice"])


@pytest.mark.slow
def test_analyze_with_a_bad_rule_file_is_an_error_for_people(tmp_path):
    import subprocess
    import sys

    from support import HANDS_DIR

    bad = tmp_path / "mine.rules"
    bad.write_text('rule my-rule "typo" {\n    family generaton\n    match R(A, u)\n    gives R(A, u)\n    cite "x"\n}\n')
    r = subprocess.run([sys.executable, "-m", "dexgroup.cli", "analyze", str(HANDS_DIR / "2F-2RR.hand"),
                        "--rules", str(bad), "--no-certificate"], capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert f"{bad}:2:12: error[bad-rule]" in r.stderr and "did you mean 'generation'" in r.stderr
    good = tmp_path / "ok.rules"
    good.write_text('rule my-abs "S(N) is closed" {\n    family absorption\n    match S(N) · S(N)\n'
                    '    gives S(N)\n    cite "closure"\n}\n')
    r = subprocess.run([sys.executable, "-m", "dexgroup.cli", "analyze", str(HANDS_DIR / "2F-2RR.hand"),
                        "--rules", str(good), "--no-certificate"], capture_output=True, text=True)
    assert r.returncode == 0 and "{G(y)}·{R(C1, line(C1,C2))}" in r.stdout


CROSS_RULE = """rule aaa-P-TT "two translations generate the planar translations normal to both" {
    family generation
    match  T(u) · T(v)
    gives  P(cross(u, v))
    when   nonparallel(u, v), nonparallel(cross(u, v), u)
    cite   "Hervé (1978)"
}
"""


def test_a_condition_on_cross_u_v_is_decided(tmp_path):
    """`when nonparallel(cross(u, v), u)` once loaded and then crashed the engine (a KeyError
    on the text 'cross(u, v)'). The condition is typed now: cross(u, v) ⊥ u is known, so it
    holds without an assumption, and the rule is taken."""
    import dexgroup
    from dexgroup.derivation.engine import derive
    from dexgroup.rulebook.files import default_rules
    from dexgroup.algebra.terms import Cross, Dir

    path = tmp_path / "cross.rules"
    path.write_text(CROSS_RULE, encoding="utf-8")
    [r] = load_rules([path])
    assert r.conditions[1].args == (Cross("u", "v"), Dir("u"))
    hand = tmp_path / "slide.hand"
    hand.write_text('hand "slide" {\n  finger 1 {\n    prismatic along x\n    prismatic along y\n'
                    '    contact C1 point-with-friction\n  }\n}\n', encoding="utf-8")
    d = derive(dexgroup.load(hand), default_rules() + (r,))
    [step] = [s for s in d.steps if s.rule == "aaa-P-TT"]
    assert "{P(z)}" in str(step.rhs) and step.assumptions == ()  # x ⊥ y: both conditions are known
    assert d.rule_counts["aaa-P-TT"].matched >= 1


@pytest.mark.slow
def test_an_unknown_condition_in_a_users_rule_file_is_located(tmp_path):
    import subprocess
    import sys

    from support import HANDS_DIR

    text, where, _ = marked(CROSS_RULE.replace("nonparallel(cross", "«nonparalell(cross"))
    path = tmp_path / "mine.rules"
    path.write_text(text, encoding="utf-8")
    for command in (["check-rules", str(path)],
                    ["analyze", str(HANDS_DIR / "2F-2RR.hand"), "--rules", str(path), "--no-certificate"]):
        r = subprocess.run([sys.executable, "-m", "dexgroup.cli", *command], capture_output=True, text=True)
        assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
        assert f"{path}:{where[0]}:{where[1]}: error[bad-rule]: unknown condition 'nonparalell'" in r.stderr
        assert "did you mean 'nonparallel'" in r.stderr
        assert caret_columns(r.stderr)[0] == (text.split("\n")[where[0] - 1], where[1])


@pytest.mark.slow
def test_explain_rules_says_why_a_rule_did_not_fire(tmp_path):
    """analyze --explain-rules: per rule, tried / matched / failed a condition, and a user's
    rule that never fired is listed with the reason."""
    import json
    import subprocess
    import sys

    from support import HANDS_DIR

    path = tmp_path / "mine.rules"
    path.write_text('rule my-YY "never tried" {\n    family absorption\n    match Y(u, p) · Y(u, p)\n'
                    '    gives Y(u, p)\n    cite "closure"\n}\n', encoding="utf-8")
    base = [sys.executable, "-m", "dexgroup.cli", "analyze", str(HANDS_DIR / "2F-2RR.hand"), "--no-certificate",
            "--explain-rules", "--rules", str(path)]
    r = subprocess.run(base + ["--format", "json"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    rows = {x["id"]: x for x in json.loads(r.stdout)["explain_rules"]}
    assert rows["my-YY"]["tried"] == 0 and not rows["my-YY"]["used"]
    g = rows["gen-G-3R"]
    assert g["used"] and g["tried"] >= g["matched"] >= 2  # once per finger at least
    assert all(x["tried"] >= x["matched"] >= x["failed_condition"] for x in rows.values())
    text = subprocess.run(base, capture_output=True, text=True).stdout
    assert "rules tried (tried / matched / failed a condition)" in text
    assert any(line.strip().startswith("my-YY") and "never tried" in line for line in text.splitlines())


def test_parsed_tables_are_kept_as_json_and_read_back_the_same(tmp_path, monkeypatch):
    """The rule cache is data (JSON), keyed by the file's path and text, the grammars and the
    condition registry: read back, it gives the same rules with the same places; a changed
    file is parsed again; a damaged cache file is ignored, not trusted."""
    import json

    from dexgroup import resources
    from dexgroup.rulebook import ruleset

    monkeypatch.setenv("DEXGROUP_CACHE_DIR", str(tmp_path / "cache"))
    path = tmp_path / "cross.rules"
    path.write_text(CROSS_RULE, encoding="utf-8")
    first = load_rules([path])
    [cached] = list((tmp_path / "cache").glob("rules-*.json"))
    assert json.loads(cached.read_text(encoding="utf-8"))["format"] == resources.CACHE_FORMAT
    again = load_rules([path])
    assert again == first and again.rules == first.rules
    assert [r.span("when") for r in again] == [r.span("when") for r in first]
    assert [c.span for c in again[0].conditions] == [c.span for c in first[0].conditions]
    assert again == ruleset.RuleSet(parse_rules(CROSS_RULE, str(path)))
    path.write_text(CROSS_RULE.replace("aaa-P-TT", "bbb-P-TT"), encoding="utf-8")
    assert [r.id for r in load_rules([path])] == ["bbb-P-TT"]
    for f in (tmp_path / "cache").glob("rules-*.json"):
        f.write_text("{\"format\": \"" + resources.CACHE_FORMAT + "\", \"rules\": [", encoding="utf-8")
    assert [r.id for r in load_rules([path])] == ["bbb-P-TT"]
    monkeypatch.setenv("DEXGROUP_CACHE_DIR", "")  # off
    assert load_rules([path]) == ruleset.RuleSet(parse_rules(path.read_text(encoding="utf-8"), str(path)))


def test_the_shipped_tables_read_from_the_cache_equal_a_fresh_parse(tmp_path, monkeypatch):
    from dexgroup.rulebook import ruleset
    from dexgroup.resources import data_dir

    monkeypatch.setenv("DEXGROUP_CACHE_DIR", str(tmp_path))
    files = sorted(data_dir("rules").glob("*.rules"))
    load_rules(files)
    cached = load_rules(files)
    fresh = ruleset.RuleSet([r for f in files for r in parse_rules(f.read_text(encoding="utf-8"), str(f))])
    assert cached == fresh and [r.spans for r in cached] == [r.spans for r in fresh]
    assert cached.digest == fresh.digest
