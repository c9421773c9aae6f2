"""Errors for people: one message, the file, the line and column, the line itself and a caret.

Here too, below everything else, is `Span`: where a piece of the input stands in its source.
Errors, the catalogs, terms and models all point into source text, and none of them needs the
others for that.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True, kw_only=True)
class Span:
    """Where a piece of the model stands in its source: 1-based lines and columns."""

    line: int
    column: int
    end_line: int
    end_column: int


NOWHERE = Span(line=0, column=0, end_line=0, end_column=0)


def source_lines(text: str) -> list[str]:
    """The lines of `text` as the parser numbers them: split at "\n" only.

    `str.splitlines` also splits at "\r", "\f", "\v" and Unicode separators,
    which the grammar treats as whitespace inside a line, and would show the
    wrong line under an error.
    """
    return [line.removesuffix("\r") for line in text.split("\n")]


@dataclass(frozen=True)
class Note:
    """A further place that explains an error, e.g. an earlier relation it depends on."""

    message: str
    span: Span = NOWHERE


EXCERPT_WIDTH = 100  # a longer source line is shown as a window of this many characters around the caret
ERROR_LIMIT = 20  # independent errors reported from one input, as compilers stop after so many


@dataclass
class DexgroupError(Exception):
    """The one base of every error dexgroup reports to a user (exit code 2).

    `label` is a short stable name for the error's class (`unknown-contact`,
    `contradiction` …), used by tests and by `--format json`. Where one input holds
    several independent errors, this is the first in the text and `also` holds the others
    in order (`stopped`: the checks stopped at ERROR_LIMIT errors).
    """

    message: str
    path: str = "<string>"
    span: Span = NOWHERE
    text: str | None = None
    label: str = "error"
    notes: list[Note] = field(default_factory=list)
    also: list[DexgroupError] = field(default_factory=list)
    stopped: bool = False

    def __str__(self) -> str:
        return self.render()

    @classmethod
    def several(cls, errors: list[DexgroupError], stopped: bool = False) -> DexgroupError:
        """One error that carries them all, the first in the text first."""
        first, *rest = sorted(errors, key=lambda e: (e.span.line < 1, e.span.line, e.span.column))
        first.also, first.stopped = rest, stopped
        return first

    def line_text(self, line: int) -> str | None:
        if self.text is None or line < 1:
            return None
        lines = source_lines(self.text)
        return lines[line - 1] if line <= len(lines) else None

    def _excerpt(self, span: Span) -> list[str]:
        source = self.line_text(span.line)
        if source is None:
            return []
        width = len(str(span.line))
        start = max(span.column, 1)
        end = span.end_column if span.end_line == span.line and span.end_column > start else start + 1
        if len(source) > EXCERPT_WIDTH:  # a window around the caret, its cuts marked with …
            left = max(0, min(start - 1 - EXCERPT_WIDTH // 3, len(source) - EXCERPT_WIDTH))
            right = left + EXCERPT_WIDTH
            source = ("…" if left else "") + source[left:right] + ("…" if right < len(source) else "")
            shift = left - (1 if left else 0)
            start, end = start - shift, min(end, right + 1) - shift
        # Keep the source's tabs in the indent so that the caret lines up under them.
        indent = "".join(ch if ch == "\t" else " " for ch in source[: start - 1])
        caret = indent + " " * (start - 1 - len(indent)) + "^" * max(end - start, 1)
        return [f" {span.line:>{width}} | {source}", f" {'':>{width}} | {caret}"]

    def _render_one(self) -> list[str]:
        where = self.path if self.span.line < 1 else f"{self.path}:{self.span.line}:{self.span.column}"
        out = [f"{where}: error[{self.label}]: {self.message}", *self._excerpt(self.span)]
        for note in self.notes:
            at = f"{self.path}:{note.span.line}:{note.span.column}: " if note.span.line >= 1 else ""
            out.append(f"{at}note: {note.message}")
            out.extend(self._excerpt(note.span))
        return out

    def render(self) -> str:
        out = self._render_one()
        for err in self.also:
            out += err._render_one()
        if self.also:
            out.append(f"{1 + len(self.also)} errors in {self.path}"
                       + (f"; the checks stopped after {ERROR_LIMIT}, so there may be more" if self.stopped else ""))
        return "\n".join(out)

    def to_json(self) -> dict:
        return {
            "error": self.label,
            "message": self.message,
            "file": self.path,
            "line": self.span.line,
            "column": self.span.column,
            "notes": [
                {"message": n.message, "line": n.span.line, "column": n.span.column} for n in self.notes
            ],
            **({"also": [e.to_json() for e in self.also], "stopped": self.stopped} if self.also else {}),
        }


def did_you_mean(word: str, options) -> str:
    """A suggestion for a misspelt `word`: the options it begins, if a few (`soft` for `soft-finger`,
    `planar` for both planar contacts), else the closest by difflib, where a short name one
    character off counts (`B3` for `B2`)."""
    import difflib

    options = list(options)
    begun = [o for o in options if len(word) >= 2 and o.startswith(word) and o != word]
    close = begun if 1 <= len(begun) <= 3 else difflib.get_close_matches(word, options, n=1,
                                                                          cutoff=0.5 if len(word) <= 3 else 0.6)
    return "; did you mean " + " or ".join(f"'{c}'" for c in close) + "?" if close else ""


def unreadable(path, exc: OSError | None = None) -> DexgroupError:
    """Why the input file `path` cannot be read, in one message: no such file (an empty name too,
    which `Path` would read as the current folder), a directory, or the system's reason (no
    permission, a name too long ...)."""
    import os

    if str(path) == "":
        return DexgroupError("no such file: the file's name is empty", path="''", label="no-file")
    if isinstance(exc, FileNotFoundError) or (exc is None and not os.path.exists(path)):
        return DexgroupError(f"no such file: {path}", path=str(path), label="no-file")
    if os.path.isdir(path):  # checked, not inferred from the error: Windows says "permission denied"
        return DexgroupError(f"{path} is a directory, not a file", path=str(path), label="unreadable")
    return DexgroupError(f"cannot read {path}: {exc}", path=str(path), label="unreadable")


# The optional libraries, each with the extra that installs it (pyproject.toml).
EXTRAS = {"mujoco": "mjcf", "matplotlib": "draw"}


def require(library: str, needed_for: str, path: str = "<command line>") -> None:
    """Import an optional library where it is needed, or fail for people: which extra installs it
    (exit code 2 from the command line). A library that is there but broken keeps its own error."""
    from importlib import import_module

    try:
        import_module(library)
    except ModuleNotFoundError as exc:
        if (exc.name or "").partition(".")[0] != library:
            raise
        extra = EXTRAS[library]
        raise DexgroupError(f"{needed_for} needs {library}, which is not installed: pip install 'dexgroup[{extra}]'",
                            path=str(path), label="missing-extra") from None
