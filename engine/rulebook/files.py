"""Rule files (`rules/*.rules`, and a user's own): read into `Rule`s, each a located error where
it cannot be; the shipped tables are parsed once and kept in the user's cache as JSON.

Parsing the shipped tables with Lark costs most of a cold `analyze`. A file's parsed rules are
kept as JSON data (dexgroup.resources) under a key that hashes the file's path and text, the
grammars, and the condition registry; any change to one of them is a new key.
"""

from __future__ import annotations

import hashlib
import re
import textwrap
from functools import cache
from pathlib import Path

from lark import Lark, Token, Transformer, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken, VisitError

from ..algebra.terms import Cross, Dir, LineDir, Pitch, Pt, Term, Var
from ..errors import DexgroupError, Span, did_you_mean, source_lines
from ..language.expressions import parse_term
from ..language.grammars import parser
from ..language.parser import decode
from ..resources import data_dir, read_cache, write_cache
from .bibliography import BIB, cite_text, entries
from .conditions import CONDITIONS
from .ruleset import ARGS, FAMILIES, SCOPES, Condition, Rule, RuleSet, _arg_data, _term_data, _term_from, _variables


@cache
def _parser() -> Lark:
    return parser("rules", propagate_positions=True)


@cache
def _condition_parser() -> Lark:
    return parser("conditions", propagate_positions=True)


def _fail(message: str, path: str, text: str, line: int, column: int, width: int = 1, label: str = "bad-rule"):
    raise DexgroupError(
        message,
        path=path,
        span=Span(line=line, column=column, end_line=line, end_column=column + max(width, 1)),
        text=text,
        label=label,
    )


def _span(tok: Token) -> tuple:
    width = len(str(tok).rstrip())  # an expression token runs to the end of its line
    return (tok.line, tok.column, tok.line, tok.column + max(width, 1))


def _find_name(body: str, name: str, start: int = 0) -> int:
    """Where the variable `name` stands in `body` as a whole word (not inside `cross`,
    not a subgroup's name before its parenthesis); -1 if nowhere."""
    m = re.compile(rf"(?<![A-Za-z0-9_]){re.escape(name)}(?![A-Za-z0-9_]|\s*\()").search(body, start)
    return m.start() if m else -1


class _ToRules(Transformer):
    def __init__(self, path: str, text: str):
        super().__init__()
        self.path, self.text = path, text

    def start(self, c):
        return c

    def _expr(self, tok: Token) -> tuple[Term, Token]:
        body = str(tok).rstrip()
        try:
            return parse_term(body, path=self.path, line=tok.line, column=tok.column), tok
        except DexgroupError as exc:
            exc.text = self.text  # show the rule file's own line under the error
            raise

    def family(self, c):
        return ("family", c[0])

    def match(self, c):
        return ("match", c[0])

    def gives(self, c):
        return ("gives", c[0])

    def within(self, c):
        return ("within", c[0])

    def when(self, c):
        return ("when", c[0])

    def citation(self, c):
        """(key, locator) of one citation; ("", text) for a quoted string alone (free text)."""
        if c[0].type == "STRING":
            return ("", _unquote(c[0]), c[0])
        return (str(c[0]), _unquote(c[1]) if len(c) > 1 else "", c[0])

    def cite(self, c):
        return ("cite", _Clause(c[0][2], tuple(c)))

    def scope(self, c):
        return ("scope", c[0])

    def proof(self, c):
        return ("proof", c[0])

    def _conditions(self, rid, tok: Token, known: dict[str, str]) -> tuple[Condition, ...]:
        """The `when` clause, parsed into typed conditions, each checked against its
        registration: a known name, the right number of arguments, each of its kind."""
        body = str(tok).rstrip()

        def fail(message, col, width=1):  # col: 1-based, in body
            _fail(message, self.path, self.text, tok.line, tok.column + col - 1, width)

        try:
            tree = _condition_parser().parse(body)
        except UnexpectedInput as exc:
            fail("cannot read this condition; write name(arg, …), separated by commas", getattr(exc, "column", 1))
        out = []
        for node in tree.children:
            name, *args = node.children
            args = [a for a in args if a is not None]
            spec = CONDITIONS.get(str(name))
            if spec is None:
                fail(f"unknown condition '{name}'{did_you_mean(str(name), CONDITIONS)} "
                     f"(known: {', '.join(CONDITIONS)})", name.column, len(name))
            if not spec.accepts(len(args)):
                fail(f"condition {name} takes {spec.arity()} argument{'s' if spec.arity() != '1' else ''}, "
                     f"not {len(args)}", name.column, len(name))
            typed = tuple(self._argument(rid, spec, i, a, known, fail) for i, a in enumerate(args))
            at = (tok.line, tok.column + name.column - 1, tok.line, tok.column + node.meta.end_column - 1)
            out.append(Condition(str(name), typed, at))
        return tuple(out)

    @staticmethod
    def _argument(rid, spec, i: int, a, known: dict[str, str], fail):
        """One argument of a condition, typed by the registration and the variables of `match`."""
        want = spec.kind_of(i)
        names = [t for t in a.children if isinstance(t, Token)]
        for t in names:
            if a.data != "number_arg" and str(t) not in known:
                fail(f"rule {rid}: condition names '{t}', which `match` does not bind", t.column, len(t))
        what = {"point": "a point", "direction": "a direction", "pitch": "a pitch", "term": "a term variable",
                "name": "a point or direction variable"}
        first = names[0]

        def wrong(got: str):
            fail(f"argument {i + 1} of {spec.name} should be {what[want]}, not {got}", first.column,
                 a.meta.end_column - first.column if a.data != "name_arg" else len(first))

        if a.data == "name_arg":
            kind = known[str(first)]
            if kind != want and not (want == "name" and kind in ("point", "direction")):
                wrong(f"the {kind} '{first}'" if kind != "term" else f"the term variable '{first}'")
            return {"point": Pt, "direction": Dir, "pitch": Pitch, "term": Var}[kind](str(first))
        if a.data == "number_arg":
            if want != "pitch":
                wrong(f"the number {first}")
            return Pitch(float(first))
        need = "point" if a.data == "line_arg" else "direction"
        if want != "direction":
            wrong(f"{'line' if need == 'point' else 'cross'}(…), a direction")
        for t in names:
            if known[str(t)] != need:
                fail(f"{'line' if need == 'point' else 'cross'}(…) takes two {need}s; '{t}' is a {known[str(t)]}",
                     t.column, len(t))
        return LineDir(str(names[0]), str(names[1])) if need == "point" else Cross(str(names[0]), str(names[1]))

    @v_args(meta=True)
    def rule(self, meta, c):
        rid, title, *clauses = c
        got: dict[str, Token] = {}
        for key, tok in clauses:
            if key in got:
                _fail(f"rule {rid} has two `{key}` clauses", self.path, self.text, tok.line, tok.column)
            if key in ("gives", "within") and {"gives", "within"} & set(got):
                _fail(f"rule {rid} has both `gives` and `within`; a rule states `=` or `⊆`, not both",
                      self.path, self.text, tok.line, tok.column)
            got[key] = tok
        where = (self.path, self.text, meta.line, meta.column, len(str(rid)) + 5)
        for need in ("family", "match", "cite"):
            if need not in got:
                _fail(f"rule {rid} has no `{need}` clause", *where)
        if "gives" not in got and "within" not in got:
            _fail(f"rule {rid} has neither `gives` nor `within`", *where)
        fam = got["family"]
        if str(fam) not in FAMILIES:
            _fail(f"unknown rule family '{fam}'{did_you_mean(str(fam), FAMILIES)} (known: {', '.join(FAMILIES)})",
                  self.path, self.text, fam.line, fam.column, len(fam))
        lhs, _ = self._expr(got["match"])
        rtok = got.get("gives") or got["within"]
        rhs, _ = self._expr(rtok)
        known = _variables(lhs, {})
        for name in _variables(rhs, {}):
            if name not in known:
                col = rtok.column + _find_name(str(rtok), name)
                _fail(f"rule {rid}: '{name}' appears in the result but not in `match`", self.path, self.text,
                      rtok.line, col, len(name))
        conditions = self._conditions(rid, got["when"], known) if "when" in got else ()
        scope = str(got.get("scope", "local"))
        if scope not in SCOPES:
            tok = got["scope"]
            _fail(f"unknown scope '{scope}': a rule is `global` (an identity of sets) or `local` (equal near the "
                  f"identity){did_you_mean(scope, SCOPES)}", self.path, self.text, tok.line, tok.column, len(scope))
        refs = self._refs(got["cite"].items)
        return Rule(
            id=str(rid),
            name=str(title)[1:-1],
            family=str(fam),
            lhs=lhs,
            rhs=rhs,
            relation="=" if "gives" in got else "⊆",
            conditions=conditions,
            cite=cite_text(refs),
            refs=refs,
            scope=scope,
            proof=_proof_text(got["proof"]) if "proof" in got else "",
            path=self.path,
            line=meta.line,
            spans=(("rule", _span(rid)), *((k, _span(t.token if isinstance(t, _Clause) else t))
                                            for k, t in got.items() if k != "proof")),
        )

    def _refs(self, items) -> tuple:
        """The citations, each key one of the shipped bibliography's (an error at the key if not)."""
        known = entries()
        for key, _, tok in items:
            if key and key not in known:
                _fail(f"unknown citation key '{key}': a rule cites keys of the shipped bibliography ({BIB}), or free "
                      f"text in quotes{did_you_mean(key, known)}", self.path, self.text, tok.line, tok.column,
                      len(key), label="bad-rule")
        return tuple((key, note) for key, note, _ in items)


class _Clause:
    """A clause of several tokens (`cite`): where its first stands, and what it holds."""

    def __init__(self, token: Token, items: tuple):
        self.token, self.items = token, items
        self.line, self.column = token.line, token.column


def _unquote(tok) -> str:
    """A quoted string's text: the quotes removed, \\" and \\\\ read."""
    return re.sub(r"\\(.)", r"\1", str(tok)[1:-1])


def _proof_text(tok) -> str:
    """A proof as written, its continuation lines' common indentation removed; paragraphs are
    separated by blank lines."""
    first, _, rest = _unquote(tok).partition("\n")
    return (first.strip() + ("\n" + textwrap.dedent(rest) if rest else "")).strip()


_TERMINALS = {"RULE": "'rule'", "LBRACE": "'{'", "RBRACE": "'}'", "STRING": "a quoted string",
              "RULE_ID": "a rule id", "EXPR": "an expression", "NAME": "a name"}


_CLAUSES = ("family", "match", "gives", "within", "when", "scope", "cite", "proof")


def _syntax_error(exc: UnexpectedInput, path: str, text: str):
    expected = sorted(_TERMINALS.get(t, f"'{t.lower()}'") for t in getattr(exc, "expected", None) or ())
    wanted = f"; expected {', '.join(expected[:-1])} or {expected[-1]}" if len(expected) > 1 else \
        f"; expected {expected[0]}" if expected else ""
    token = getattr(exc, "token", None)
    if isinstance(exc, UnexpectedEOF) or (isinstance(exc, UnexpectedToken) and token.type == "$END"):
        lines = source_lines(text)  # point just past the last real character: something is missing there
        line = len(lines)
        while line > 1 and not lines[line - 1].strip():
            line -= 1
        what = "missing closing brace '}' at the end of the file" if "RBRACE" in (exc.expected or ()) else \
            "unexpected end of the rule file" + wanted
        _fail(what, path, text, line, len(lines[line - 1]) + 1)
    if isinstance(exc, UnexpectedToken):
        found = (str(token).split() or [""])[0]  # the catch-all EXPR token runs to the end of the line
        hint = did_you_mean(found, _CLAUSES) if token.type == "RULE_ID" else ""
        _fail(f"cannot read the rule file here: unexpected '{found}'{wanted}{hint}", path, text, exc.line, exc.column,
              len(found))
    char = text[exc.pos_in_stream] if isinstance(exc, UnexpectedCharacters) and exc.pos_in_stream < len(text) else ""
    _fail(f"cannot read the rule file here: unexpected character {char!r}{wanted}" if char else
          "cannot read the rule file here", path, text, exc.line, exc.column)


def parse_rules(text: str, path: str = "<rules>") -> list[Rule]:
    try:
        tree = _parser().parse(text)
    except UnexpectedInput as exc:
        _syntax_error(exc, path, text)
    try:
        return _ToRules(path, text).transform(tree)
    except VisitError as exc:
        raise exc.orig_exc from None


# -- the parsed tables, kept as JSON ------------------------------------------------------

RULES_FORMAT = "dexgroup-rules-4"  # a change of how rules are kept is a new key


def _rule_data(r: Rule) -> dict:
    return {"id": r.id, "name": r.name, "family": r.family, "lhs": _term_data(r.lhs), "rhs": _term_data(r.rhs),
            "relation": r.relation, "cite": r.cite, "refs": [list(x) for x in r.refs], "scope": r.scope,
            "proof": r.proof, "path": r.path, "line": r.line,
            "conditions": [[c.name, [_arg_data(a) for a in c.args], list(c.at)] for c in r.conditions],
            "spans": [[k, list(s)] for k, s in r.spans]}


def _rule_from(x: dict) -> Rule:
    return Rule(id=x["id"], name=x["name"], family=x["family"], lhs=_term_from(x["lhs"]), rhs=_term_from(x["rhs"]),
                relation=x["relation"], cite=x["cite"], refs=tuple(tuple(r) for r in x["refs"]), scope=x["scope"],
                proof=x["proof"], path=x["path"], line=x["line"],
                conditions=tuple(Condition(n, tuple(ARGS[a[0]](*a[1:]) for a in args), tuple(s))
                                 for n, args, s in x["conditions"]),
                spans=tuple((k, tuple(s)) for k, s in x["spans"]))


@cache
def _sources_key() -> str:
    """What a parse depends on besides the file: the grammars and the condition registry."""
    h = hashlib.sha256(RULES_FORMAT.encode())
    for g in ("rules.lark", "terms.lark", "conditions.lark"):
        h.update((data_dir("grammar") / g).read_bytes())
    h.update((data_dir("rules") / BIB).read_bytes())  # the citations' text
    h.update(repr(sorted((n, c.kinds, c.repeat) for n, c in CONDITIONS.items())).encode())
    return h.hexdigest()


def _cached_parse(text: str, path: str) -> list[Rule]:
    """parse_rules, through the JSON cache."""
    key = "\0".join((_sources_key(), path, text))
    cached = read_cache("rules", key)
    if cached is not None:
        try:
            return [_rule_from(x) for x in cached]
        except (KeyError, TypeError, IndexError, ValueError):
            pass  # a cache that does not fit: parse
    rules = parse_rules(text, path)
    write_cache("rules", key, [_rule_data(r) for r in rules])
    return rules


def load_rules(paths: list[Path] | None = None) -> RuleSet:
    """Every rule of the shipped tables, or of the given files; ids are unique."""
    files = paths if paths is not None else sorted(data_dir("rules").glob("*.rules"))
    rules: list[Rule] = []
    seen: dict[str, str] = {}
    for f in files:
        text = decode(Path(f).read_bytes(), str(f))  # not UTF-8: an error at the byte, as for a .hand file
        for r in _cached_parse(text, str(f)):
            if r.id in seen:
                line = source_lines(text)[r.line - 1]
                at = re.compile(rf"rule\s+({re.escape(r.id)})").search(line)
                _fail(f"rule id '{r.id}' is used twice (first in {seen[r.id]})", str(f), text, r.line,
                      (at.start(1) if at else 0) + 1, len(r.id))
            seen[r.id] = f"{f}:{r.line}"
            rules.append(r)
    return RuleSet(rules)


@cache
def default_rules() -> RuleSet:
    return load_rules()


def rule_set(rules=None) -> RuleSet:
    """`rules` as a RuleSet; None is the shipped tables."""
    return default_rules() if rules is None else RuleSet.of(rules)
