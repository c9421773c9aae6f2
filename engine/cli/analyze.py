"""`analyze`: steps 1 to 4 of FILE, with the certificate, in every format; and `check-rules`."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import click

from .. import api
from ..certificate.verdicts import Verdict
from ..derivation.steps import Status
from ..errors import DexgroupError, Note, unreadable
from ..rulebook.files import load_rules, rule_set
from .common import DISAGREES, FORMATS, Choice, _axes, _output_target, _stages
from .models import load_file, model_options

RULES = click.option("--rules", "rule_files", multiple=True, type=click.Path(),
                     help="A rule file to use besides the shipped tables (repeatable); its rules are checked first.")


@click.command()
@click.argument("file", type=click.Path())
@click.option("--format", "fmt", type=Choice(["text", "markdown", "json", "latex"]), default="text", show_default=True)
@click.option("--ascii", is_flag=True, help="Plain ASCII notation (* for ·, & for ∩) for terminals without Unicode.")
@click.option("--actuate", help="Comma-separated axes to lock, e.g. A1,B1,A2:z; prints what escapes them.")
@click.option("--certify-steps", is_flag=True, help="Check every step numerically at the witness (slower).")
@click.option("--no-certificate", is_flag=True, help="Skip the numeric certificate of the result.")
@RULES
@click.option("--figures", is_flag=True, help="With --format latex: the staged graphs of kinematic constraints as TikZ.")
@click.option("--explain-rules", is_flag=True,
              help="After the derivation, how often each rule was tried, matched and failed a condition.")
@click.option("--suggest-rules", "suggest_file", type=click.Path(),
              help="Append the rules proposed for identified sets that pass the property check to this file "
                   "(never overwrites; a rule already there is not written again).")
@model_options
def analyze(file: str, fmt: str, ascii: bool, actuate: str | None, certify_steps: bool, no_certificate: bool,
            rule_files: tuple[str, ...], figures: bool, explain_rules: bool, suggest_file: str | None,
            **model) -> None:
    """Steps 1–4 of the analysis of FILE: the derivation of the object's displacement set.

    FILE is a .hand file, a catalog hand, or a URDF or MJCF model, read as `import` reads it: the
    derivation is its architecture's, and the certificate is evaluated at the model's own geometry
    in its posture too."""
    if figures and fmt != "latex":
        raise click.BadParameter("the figures are TikZ pictures in the LaTeX output: add --format latex",
                                 param_hint="--figures")
    hand = load_file(file, **model)
    if suggest_file:
        _rule_file_to_append(suggest_file)  # before the analysis, which may take a while
    rules = user_rules(rule_files)
    axes = _axes(actuate)
    with _stages("analyze") as progress:
        a = api.analyze(hand, actuate=axes, certificate=not no_certificate, certify_steps=certify_steps, rules=rules,
                progress=progress)
    explained = None
    if explain_rules:
        table = rule_set(rules)
        mine = {r.id for r in table if rule_files and r.path in {str(f) for f in rule_files}}
        explained = a.derivation.explain_rules(table, always=mine)
    if fmt == "json":
        data = a.to_json(ascii)
        if explained is not None:
            data["explain_rules"] = explained
        click.echo(json.dumps(data, indent=2, ensure_ascii=ascii))
    elif fmt == "markdown":
        click.echo(a.markdown(), nl=False)
    elif fmt == "latex":
        click.echo(a.latex(figures=figures), nl=False)
    else:
        click.echo(a.text(ascii))
    if explained is not None and fmt != "json":
        click.echo(_explain_text(explained, len(rule_set(rules))), err=fmt != "text")
    if suggest_file:
        from ..naming.learn import write_suggestions  # numpy

        found = [s for s in [a.identification.suggestion if a.identification is not None else None,
                             *(x.suggestion() for x in a.actuation)] if s is not None]
        written = write_suggestions(suggest_file, found)
        click.echo(f"{suggest_file}: " + (f"appended {', '.join(written)} (checked, not proved)" if written else
                                          "no new rule that holds to append"), err=True)
    if a.step_certificates and any(v != Verdict.HOLDS for v in a.step_certificates.values()):
        bad = [str(n) for n, v in a.step_certificates.items() if v != Verdict.HOLDS]
        click.echo(f"warning: steps {', '.join(bad)} are NOT certified by the numeric certificate", err=True)
    if not a.ok:
        for why in _contradictions(a):
            click.echo(f"error: the analysis is contradicted: {why}", err=True)
        sys.exit(DISAGREES)


def _contradictions(a) -> list[str]:
    """Why `a` is not ok: the derivation, then each `actuate` line that its certificate refutes."""
    out = []
    if a.status == Status.CONTRADICTED or a.agrees is False:
        out.append(f"step ({a.contradicted_at}) fails its own certificate" if a.contradicted_at is not None else
                   f"the derived set fails the two-way membership check ({a.membership[1]})" if a.agrees else
                   f"the certificate finds dimension {a.certificate.finite_dim} near the grasp, the derivation {a.dim}")
    for x in a.actuation:
        if not x.ok:
            line = f"actuate {x.name + ': ' if x.name else ''}{' '.join(x.actuated)}"
            out.append(f"{line}: step ({x.contradicted_at}) of `analyze --actuate {','.join(x.actuated)}` fails its"
                       " own certificate" if x.contradicted_at is not None else
                       f"{line}: the certificate disagrees with the derived dimension {x.dim}")
    return out


def _explain_text(rows: list[dict], total: int) -> str:
    """`analyze --explain-rules`: one line per rule the derivation tried (and per user rule)."""
    out = ["", "rules tried (tried / matched / failed a condition), in table order:"]
    width = max((len(r["id"]) for r in rows), default=0)
    for r in rows:
        line = f"  {r['id']:<{width}}  {r['tried']:>5} / {r['matched']:>4} / {r['failed_condition']:>4}"
        line += "  used" if r["used"] else ""
        if r["failed_on"]:
            line += "  failed: " + ", ".join(f"{c} ×{n}" for c, n in r["failed_on"].items())
        if not r["tried"]:
            line += "  never tried: no word had a factor its pattern starts with"
        out.append(line + f"  ({r['file']}:{r['line']})")
    out.append(f"{total - sum(1 for r in rows if r['tried'])} other rules were never tried")
    return "\n".join(out)


def _rule_file_to_append(path: str) -> None:
    """`--suggest-rules FILE` appends to a rule file: refuse a folder that does not exist, and a file
    that does not read as rules (a .hand file given by mistake), before anything is written."""
    target = _output_target(path, "a rule file to append to")
    if target.exists():
        try:
            load_rules([target])
        except DexgroupError as err:
            err.notes.append(Note(f"--suggest-rules appends only to a rule file; nothing was written to {path}"))
            raise


def user_rules(rule_files: tuple[str, ...]):
    """The shipped tables and the user's rule files (`--rules`), each of whose rules is
    property-checked before it is used; None where the user gave none."""
    if not rule_files:
        return None
    from ..certificate.rulecheck import trusted_rules  # numpy: not for `check`

    _rule_files_exist(rule_files)
    return trusted_rules(rule_files)


def _rule_files_exist(files) -> None:
    for f in files:
        if not Path(f).is_file():
            err = unreadable(f)
            if err.label == "no-file" and f:
                err.message = f"no such rule file: {f}"
            raise err


@click.command("check-rules")
@click.argument("files", nargs=-1, required=True, type=click.Path())
@click.option("--format", "fmt", type=FORMATS, default="text", show_default=True)
@click.option("--overlaps", is_flag=True,
              help="Also the critical pairs: words that a rule of FILES and another rule (of FILES or the shipped "
                   "tables) both rewrite, the table's results of the two rewrites compared, numerically where they differ.")
def check_rules(files: tuple[str, ...], fmt: str, overlaps: bool) -> None:
    """Check every rule of FILES numerically: holds, fails, or cannot be checked.

    Exit code 0 when every rule holds (and, with --overlaps, no two overlapping rules disagree),
    1 otherwise, with a located message for each rule that does not (2 when a file cannot be
    read or parsed)."""
    from ..certificate.rulecheck import check_rule, refusal  # numpy

    _rule_files_exist(files)
    rules = load_rules([Path(f) for f in files])
    checks = [check_rule(r) for r in rules]
    bad = [c for c in checks if not c.holds]
    pairs = _overlaps(rules) if overlaps else []
    disagree = [o for o in pairs if o.verdict == Verdict.FAILS]
    if fmt == "json":
        data = {"rules": [c.to_json() for c in checks], "errors": [refusal(c).to_json() for c in bad]}
        if overlaps:
            data["overlaps"] = [o.to_json() for o in pairs]
        click.echo(json.dumps(data, indent=2, ensure_ascii=False))
    else:
        width = max((len(r.id) for r in rules), default=0)
        for c in checks:
            verdict = {"holds": "holds", "fails": "FAILS", "cannot-check": "CANNOT CHECK"}[c.verdict]
            click.echo(f"{c.rule.path}:{c.rule.line}: {c.rule.id:<{width}}  {verdict}: {c.evidence}"
                       f"  ({c.seconds:.2f} s)")
        counts = {v: sum(c.verdict == v for c in checks) for v in ("holds", "fails", "cannot-check")}
        click.echo(f"{len(checks)} rule{'s' if len(checks) != 1 else ''}: {counts['holds']} hold"
                   f"{'s' if counts['holds'] == 1 else ''}, {counts['fails']} fail{'s' if counts['fails'] == 1 else ''}, "
                   f"{counts['cannot-check']} cannot be checked")
        for c in bad:
            click.echo(refusal(c).render(), err=True)
        if overlaps:
            click.echo(_overlaps_text(pairs))
    if bad or disagree:
        sys.exit(DISAGREES)


def _overlaps(rules) -> list:
    """The critical pairs of the rules read with the shipped tables and each other."""
    from ..certificate.overlaps import table_overlaps  # numpy

    shipped = [r for r in rule_set(None) if r.id not in {x.id for x in rules}]
    return table_overlaps(rules, rule_set((*rules, *shipped)))


def _overlaps_text(pairs) -> str:
    """`check-rules --overlaps`: each pair that does not rejoin, then the counts."""
    out = [f"overlap: {o}" for o in pairs if not o.rejoins]
    n = {v: sum(o.verdict == v for o in pairs) for v in ("joins", "holds", "fails")}
    out.append(f"{len(pairs)} overlap{'s' if len(pairs) != 1 else ''}: {n['joins']} rejoin by the rules, "
               f"{n['holds']} equal at random geometry only (the table lacks a rule), {n['fails']} disagree"
               + (f", {len(pairs) - sum(n.values())} undecided" if len(pairs) > sum(n.values()) else ""))
    return "\n".join(out)
