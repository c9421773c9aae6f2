"""MkDocs hook: the reference page of every shipped rule, made from `rules/*.rules` at build time.

The rules are read by dexgroup's own rule-file parser (`parse_rules`), so the page shows what
the engine loads: each rule's id, title, family, statement (its `match` and `gives` or `within`
clauses as written, found by the positions the parser records), side conditions, scope,
citations and its proof (the rule's `proof` clause). The grammar skips comments, so the notes
between rules are read from the text; the page keeps them where the file has them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

PAGE = "reference/rules.md"


@dataclass
class Note:
    """A comment block of a rule file: its first line and its text, `#` marks removed."""

    line: int
    text: str


@dataclass
class Section:
    """One rule file: its header comment, then its notes and rules in file order."""

    path: Path
    intro: str
    items: list = field(default_factory=list)  # Note | Rule, in file order


def _comment_blocks(text: str) -> list[Note]:
    """Runs of lines that are comments only (`#` first, after indentation)."""
    blocks, current, start = [], [], 0
    for n, line in enumerate(text.split("\n"), 1):
        stripped = line.strip()
        if stripped.startswith("#"):
            if not current:
                start = n
            current.append(stripped[1:].removeprefix(" "))
        elif current:
            blocks.append(Note(start, "\n".join(current).strip()))
            current = []
    if current:
        blocks.append(Note(start, "\n".join(current).strip()))
    return blocks


def read_section(path: Path) -> Section:
    """A rule file as the page shows it; the rules come from dexgroup's parser."""
    from dexgroup.rulebook.files import parse_rules

    text = path.read_text(encoding="utf-8")
    rules = parse_rules(text, str(path))
    notes = _comment_blocks(text)
    first = rules[0].line if rules else len(text.split("\n")) + 1
    header = [b for b in notes if b.line < first]
    intro = header[0].text if header else ""
    items = [*header[1:], *[b for b in notes if b.line > first], *rules]
    items.sort(key=lambda x: x.line)
    return Section(path, intro, items)


def _clause(rule, text_lines: list[str], what: str) -> str:
    """A clause's expression as the file writes it (the parser records where it stands)."""
    line, column, end_line, end_column = dict(rule.spans)[what]
    assert line == end_line, f"{rule.id}: a {what} clause on one line"
    return text_lines[line - 1][column - 1:end_column - 1].strip()


def _code(s: str) -> str:
    return f"`{s}`"


def _quote(text: str) -> str:
    return "\n".join(f"> {line}" if line else ">" for line in text.split("\n"))


def rule_entry(rule, text_lines: list[str]) -> str:
    """The Markdown of one rule."""
    clauses = dict(rule.spans)
    rhs_key = "gives" if "gives" in clauses else "within"
    statement = f"{_clause(rule, text_lines, 'match')} {rule.relation} {_clause(rule, text_lines, rhs_key)}"
    conditions = ", ".join(_code(str(c)) for c in rule.conditions) or "none"
    return "\n".join([
        f"### `{rule.id}` {{#{rule.id}}}", "", f"*{rule.name}*", "",
        f"- **Statement:** {_code(statement)}",
        f"- **Conditions:** {conditions}",
        f"- **Family:** {rule.family}",
        f"- **Scope:** {SCOPE[rule.scope]}",
        f"- **Citation:** {rule.cite}",
        f"- **Source:** `rules/{Path(rule.path).name}`, line {rule.line}",
        f"- **Proof:** " + ("\n\n" + _indent(_quote(rule.proof)) if rule.proof else
                             "none written: checked numerically only (`dexgroup check-rules`)")])


SCOPE = {"global": "global (an identity of sets)", "local": "local (equal near the identity, the grasp)"}


def section_markdown(section: Section) -> str:
    """A file's rules, with the notes between them where the file has them."""
    from dexgroup.rulebook.ruleset import Rule

    lines = section.path.read_text(encoding="utf-8").split("\n")
    count = sum(isinstance(i, Rule) for i in section.items)
    out = [f"## `{section.path.name}` {{#{section.path.stem}}}", "",
           f"{count} rule{'s' if count != 1 else ''}.", ""]
    if section.intro:
        out += [_quote(section.intro), ""]
    for item in section.items:
        out += [_quote(item.text) if isinstance(item, Note) else rule_entry(item, lines), ""]
    return "\n".join(out)


def _indent(text: str) -> str:
    return "\n".join(f"    {line}" for line in text.split("\n"))


def condition_table() -> str:
    from dexgroup.rulebook.conditions import CONDITIONS

    rows = ["| condition | arguments | what it asks |", "|---|---|---|"]
    for name in sorted(CONDITIONS):
        spec = CONDITIONS[name]
        what = spec.help.replace("|", "\\|")
        rows.append(f"| `{name}` | {', '.join(spec.kinds)} | {what} |")
    return "\n".join(rows)


def rules_markdown(files: list[Path] | None = None) -> str:
    """The whole reference page: a summary table, the conditions, then every file's rules."""
    from dexgroup.resources import data_dir
    from dexgroup.rulebook.ruleset import Rule

    files = files if files is not None else sorted(data_dir("rules").glob("*.rules"))
    sections = [read_section(f) for f in files]
    total = sum(isinstance(i, Rule) for s in sections for i in s.items)
    out = ["# Shipped rules", "",
           f"Every rule that dexgroup loads by default: {total} rules in {len(sections)} files, read from "
           "`rules/*.rules` by dexgroup's own rule parser when these pages are built. Each rule is a "
           "theorem with side conditions, a scope and its proof, and the test suite "
           "runs the numeric property check (`dexgroup check-rules`) on every one of them. How to read and "
           "write rules: [The rule language](../rules.md).", "",
           "| file | rules |", "|---|---|"]
    for s in sections:
        out.append(f"| [`{s.path.name}`](#{s.path.stem}) | {sum(isinstance(i, Rule) for i in s.items)} |")
    out += ["", "## Side conditions", "",
            "The conditions a `when` clause may name (the registry of the rule parser):", "",
            condition_table(), ""]
    for s in sections:
        out += [section_markdown(s), ""]
    return "\n".join(out)


def on_files(files, config):
    """Add the generated page to the site (MkDocs calls this with the collected pages)."""
    from mkdocs.structure.files import File

    files.append(File.generated(config, PAGE, content=rules_markdown()))
    return files
