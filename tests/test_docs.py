"""The docs site: the rules reference lists every shipped rule as dexgroup's parser reads it,
with its statement, conditions, citation and the proof its file's comments give; the whole site
builds with `mkdocs build --strict` and its pages list every rule and every command."""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest

from dexgroup.resources import data_dir
from dexgroup.rulebook.files import load_rules

REPO = Path(__file__).resolve().parent.parent


def _hook():
    spec = importlib.util.spec_from_file_location("docs_reference_hook", REPO / "docs" / "hooks" / "reference.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


hook = _hook()


def _entry(page: str, rule_id: str) -> str:
    start = page.index(f"### `{rule_id}` {{#{rule_id}}}")
    end = page.find("\n### ", start + 1)
    return page[start:end if end > 0 else len(page)]


def test_the_rules_page_has_every_shipped_rule_with_its_statement_and_citation():
    page = hook.rules_markdown()
    rules = load_rules()
    assert len(rules) > 20
    assert f"{len(rules)} rules in {len(list(data_dir('rules').glob('*.rules')))} files" in page
    for rule in rules:
        entry = _entry(page, rule.id)
        assert f"*{rule.name}*" in entry
        assert f"- **Citation:** {rule.cite}" in entry
        assert f"- **Family:** {rule.family}" in entry
        assert f"line {rule.line}" in entry
        for condition in rule.conditions:
            assert f"`{condition}`" in entry
        assert "- **Proof:**" in entry


def test_a_rule_s_statement_is_its_clauses_as_written():
    entry = _entry(hook.rules_markdown(), "cf-H")
    # As the file writes it, not in the canonical order the engine keeps (`_H·(_B ∩ _H·_A)`).
    assert "- **Statement:** `_H · _A ∩ _H · _B = _H · (_H · _A ∩ _B)`" in entry
    assert "`subgroup(_H)`" in entry


def test_the_proof_is_the_rule_s_own_and_a_note_stays_where_the_file_has_it():
    page = hook.rules_markdown()
    trs = _entry(page, "gen-GS-TRS")
    assert "> For `v ⊥ u`, `T(v)` and `R(A, u)` lie in `G(u)`" in trs
    assert "- **Scope:** local" in trs
    assert "- **Scope:** global" in _entry(page, "gen-T3-3T")
    assert "> Found by the identification search on a random hand" in _entry(page, "gen-D-CRS")  # the note before


def test_a_new_rule_file_is_listed_with_its_comments(tmp_path):
    f = tmp_path / "mine.rules"
    f.write_text('# My rules: an opening note.\n\n'
                 'rule my-T "a translation lies in T3" {\n    family absorption\n    match  T3 · T(u)\n'
                 '    gives  T3\n    cite   "closure of T3"\n}\n'
                 '# A note between the rules.\n'
                 'rule my-T2 "T3 is closed" {\n    family absorption\n    match  T3 · T3\n    gives  T3\n'
                 '    scope  global\n    cite   herve1978\n    proof  "T3 is a group."\n}\n', encoding="utf-8")
    page = hook.rules_markdown([f])
    assert "2 rules in 1 files" in page and "> My rules: an opening note." in page
    assert "- **Statement:** `T3 · T(u) = T3`" in _entry(page, "my-T")
    assert "none written: checked numerically only" in _entry(page, "my-T")
    assert "- **Scope:** local" in _entry(page, "my-T")  # the default
    assert "> T3 is a group." in _entry(page, "my-T2") and "Hervé (1978)" in _entry(page, "my-T2")
    assert page.index("> A note between the rules.") < page.index("### `my-T2`")


def test_the_conditions_table_lists_the_registry():
    from dexgroup.rulebook.conditions import CONDITIONS

    page = hook.rules_markdown()
    for name in CONDITIONS:
        assert f"| `{name}` |" in page


@pytest.mark.slow
def test_the_site_builds_strictly_and_lists_every_rule_and_command(tmp_path):
    pytest.importorskip("mkdocs", reason="the docs extra: pip install '.[docs]'")
    from dexgroup.cli import cli

    site = tmp_path / "site"
    done = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-q", "-d", str(site)],
                          cwd=REPO, capture_output=True, text=True, env={"NO_MKDOCS_2_WARNING": "1", "PATH": ""})
    assert done.returncode == 0, done.stdout + done.stderr
    rules_html = (site / "reference" / "rules" / "index.html").read_text(encoding="utf-8")
    ids = set(re.findall(r'<h3 id="([^"]+)">', rules_html))
    assert {r.id for r in load_rules()} <= ids
    cli_html = (site / "reference" / "cli" / "index.html").read_text(encoding="utf-8")
    for name in cli.list_commands(None):
        assert f'id="dexgroup-{name}"' in cli_html
    api_html = (site / "reference" / "api" / "index.html").read_text(encoding="utf-8")
    assert "dexgroup.api.load" in api_html
    for page in ("tutorial", "mathematics", "paper", "architecture", "performance"):
        assert (site / page / "index.html").exists()
