"""The README's and the docs pages' quoted sessions stay true: each fenced block marked
`<!-- readme-check -->` on the line before it is run, command by command, and its output
compared with the quote.

In a quote, a line that begins with `…` stands for any lines (none too), a `…` inside a line for
any text, and the numbers the witness decides are masked on both sides as the golden files'
comparison masks them (`test_derive.masked`). Commands are `dexgroup …` (run in-process) and
`cat FILE`, in a scratch folder; `catalogs/hands/`, `catalogs/families/` and `tests/models/` are the
catalog, the design families and the test models of the repository. Lines of the README's Python API block show what they return, in
the comment after them."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from dexgroup.cli import main
from support import HANDS_DIR
from test_derive import masked

REPO = Path(__file__).resolve().parent.parent
README = REPO / "README.md"
PAGES = sorted(p for p in (REPO / "docs").rglob("*.md"))  # the docs site's hand-written pages
MARK = "<!-- readme-check -->"
MODELS = REPO / "tests" / "models"  # test models, and the real hands' URDFs with their licences (real/MANIFEST.md)


def checked_blocks(text: str, name: str = "README.md") -> list[tuple[int, list[str]]]:
    """(line number of the fence, the block's lines) for every marked fenced block."""
    lines, blocks = text.split("\n"), []
    for i, line in enumerate(lines):
        if line.strip() == MARK:
            assert lines[i + 1].startswith("```"), f"{name}:{i + 1}: {MARK} must stand right before a fence"
            end = next(j for j in range(i + 2, len(lines)) if lines[j].startswith("```"))
            blocks.append((i + 2, lines[i + 2:end]))
    return blocks


def sessions(block: list[str]) -> list[tuple[str, list[str]]]:
    """The block's commands (`$ …`), each with the quoted lines of its output."""
    out = []
    for line in block:
        if line.startswith("$ "):
            out.append((line[2:], []))
        else:
            assert out, f"a checked block begins with its command, not {line!r}"
            out[-1][1].append(line)
    return out


def _pattern(line: str) -> re.Pattern:
    return re.compile(".*".join(re.escape(part) for part in masked(line).split("…")) + r"\Z")


def matches(quoted: list[str], actual: list[str]) -> bool:
    """Whether the quote is the output, with `…` lines standing for any lines."""
    from functools import cache

    @cache
    def at(q: int, a: int) -> bool:
        if q == len(quoted):
            return a == len(actual)
        if quoted[q].lstrip().startswith("…"):
            return any(at(q + 1, b) for b in range(a, len(actual) + 1))
        return a < len(actual) and _pattern(quoted[q]).match(masked(actual[a])) is not None and at(q + 1, a + 1)

    return at(0, 0)


def _arg(word: str) -> str:
    if word.startswith("catalogs/hands/"):
        return str(HANDS_DIR / word.removeprefix("catalogs/hands/"))
    if word.startswith("catalogs/families/"):
        return str(REPO / word)
    if word.startswith("tests/models/"):
        return str(MODELS / word.removeprefix("tests/models/"))
    return word


def run(command: str, capsys) -> list[str]:
    program, *args = [_arg(w) for w in shlex.split(command)]
    if program == "cat":
        return Path(args[0]).read_text(encoding="utf-8").rstrip("\n").split("\n")
    assert program == "dexgroup", f"the README's sessions run dexgroup or cat, not {program}"
    try:
        main(args)
    except SystemExit:  # a failed claim's exit code 1 is part of what the quote shows
        pass
    out = capsys.readouterr()
    return (out.out + out.err).rstrip("\n").split("\n")


def _name(path: Path) -> str:
    return path.relative_to(REPO).as_posix()


FILES = [README, *PAGES]
BLOCKS = {_name(p): checked_blocks(p.read_text(encoding="utf-8"), _name(p)) for p in FILES}
SLOW_FILES = {"README.md", "docs/tutorial.md", "docs/design.md"}  # their sessions take half a second or more


def test_the_readme_and_the_docs_have_checked_sessions():
    assert all(sessions(block) for blocks in BLOCKS.values() for _, block in blocks)
    assert len(BLOCKS["README.md"]) >= 3
    assert all(BLOCKS[f"docs/{page}.md"] for page in ("tutorial", "results", "schemes", "hand-language"))


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n in SLOW_FILES else n
                                  for n, blocks in BLOCKS.items() if blocks])
def test_a_quoted_session_is_what_the_commands_print(name, tmp_path, monkeypatch, capsys):
    """A file's blocks run in order in one scratch folder, as a reader would type them (the
    tutorial's later sessions read the file its first one writes)."""
    monkeypatch.chdir(tmp_path)
    for line, block in BLOCKS[name]:
        for command, quoted in sessions(block):
            actual = run(command, capsys)
            assert matches(quoted, actual), (f"{name}:{line}: `{command}` prints\n" + "\n".join(actual))


def test_the_matcher_skips_only_where_the_quote_says_so():
    actual = ["hand x", "  (1) a", "  (2) b", "result 0.123 at the witness", "done"]
    assert matches(["hand x", "  …", "result 9.999 at the witness", "done"], actual)  # masked numbers
    assert matches(["hand …", "…", "done"], actual)
    assert not matches(["hand x", "result 0.123 at the witness", "done"], actual)  # a gap needs its …
    assert not matches(["hand x", "…", "result 0.123 at the witness"], actual)  # so does the end
    assert not matches(["hand x", "…", "result 0.123 at the witness", "done", "more"], actual)
    assert not matches(["hand y", "…"], actual)
    assert not matches(["hand x", "…", "result 0.123 at the witness (dim 2)", "done"], actual)


# The README's Python API block: `expression  # what it shows` for these lines (a `…` in the
# comment stands for any text; prose may follow the value after ': ' or ', ').
API_LINES = ["hand", "a", "a.result, a.dim, a.status", "a.agrees, a.ok", "dexgroup.__version__",
             'dexgroup.analyze(hand, actuate=["A1", "B1", "A2", "B2"]).result', "dexgroup.mobility(hand)",
             "s.result, s.status, s.dim"]


def _api_comments() -> dict[str, str]:
    text = README.read_text(encoding="utf-8")
    block = text[text.index("## Python API"):]
    block = block[block.index("```python\n") + 10:]
    block = block[:block.index("\n```")]
    out = {}
    for line in block.split("\n"):
        code, _, comment = line.partition("  # ")
        out[code.strip()] = comment.strip()
    return out


def _shows(comment: str, value: str) -> bool:
    """Whether the comment (or its part before prose that follows ': ' or ', ') is the value."""
    cuts = [len(comment)] + [m.start() for m in re.finditer(r"[:,] ", comment)]
    return any(_pattern(comment[:n]).match(value) for n in cuts)


def test_the_readme_python_api_lines_show_what_they_return():
    import dexgroup

    comments = _api_comments()
    hand = dexgroup.load("2F-2RR")
    a = dexgroup.analyze(hand)
    scope = {"dexgroup": dexgroup, "hand": hand, "a": a, "s": dexgroup.simplify("G(u) ∩ G(v)")}
    for code in API_LINES:
        assert code in comments, f"the README's API block no longer has `{code}`"
        value = eval(code, scope)  # noqa: S307 (the README's own example lines)
        shown = ", ".join(map(repr, value)) if isinstance(value, tuple) else repr(value)
        assert _shows(comments[code], shown), f"README: `{code}  # {comments[code]}`, but it is {shown}"


def _first_block(page: str) -> str:
    text = (REPO / "docs" / page).read_text(encoding="utf-8")
    block = text[text.index("```\n") + 4:]
    return block[:block.index("```")]


def test_the_docs_hand_and_rule_examples_are_the_shipped_ones():
    from dexgroup.resources import data_dir

    assert _first_block("hand-language.md") == (HANDS_DIR / "2F-2RR.hand").read_text(encoding="utf-8")
    rule = _first_block("rules.md")
    assert rule.startswith("rule gen-G-3R ")
    assert rule in data_dir("rules").joinpath("generation.rules").read_text(encoding="utf-8")


def test_the_readme_is_short_and_its_links_lead_somewhere():
    text = README.read_text(encoding="utf-8")
    assert len(text.split("\n")) <= 400
    links = re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", text)
    assert any(link.startswith("docs/") for link in links)
    # A page the docs' build generates is in the site's navigation, not in docs/.
    site_pages = {f"docs/{page}" for page in re.findall(r":\s*(\S+\.md)\s*$", (REPO / "mkdocs.yml").read_text(
        encoding="utf-8"), re.MULTILINE)}
    for link in links:
        if "://" in link:
            continue
        assert (REPO / link).exists() or link in site_pages, f"README links to {link}, which is not in the repository"


def test_the_command_table_names_every_option_and_no_other():
    """Each command's row of the README's table names its options (all but `--format`, which
    every command takes, and `--help`), and no option the command does not have."""
    from dexgroup.cli import cli

    rows = {}
    for line in README.read_text(encoding="utf-8").split("\n"):
        m = re.match(r"\| `dexgroup ([a-z-]+)( [^`]*)?` \|", line)
        if m:
            rows[m[1]] = set(re.findall(r"(?<![\w-])(--?[a-z][a-z-]*)", m[2] or ""))
    commands = {name: cli.get_command(None, name) for name in cli.list_commands(None)}
    assert set(rows) == set(commands)
    for name, command in commands.items():
        options = {o for p in command.params for o in p.opts if o.startswith("-")}
        named = rows[name]
        assert named <= options, f"README names {sorted(named - options)} for `dexgroup {name}`, which has no such option"
        missing = {o for p in command.params if p.opts[0].startswith("-")
                   for o in [p.opts[0]] if not set(p.opts) & named} - {"--format", "--help", "-h"}
        assert not missing, f"README's row of `dexgroup {name}` leaves out {sorted(missing)}"
