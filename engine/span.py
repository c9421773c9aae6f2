"""Where a piece of the input stands in its source.

Its own module, below everything else: errors, the catalogs, terms and models all point
into source text, and none of them needs the others for that.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass


@dataclass(frozen=True)
class Frozen:
    """The base of the immutable models: frozen dataclasses, compared and hashed by value.

    Plain dataclasses rather than a validating library: every model is built by dexgroup's own
    parser and checks from text already checked, and building the classes of such a library
    cost a tenth of a second of every command's start-up. `model_dump` and `model_copy` are
    kept for callers of the Python API."""

    def model_dump(self) -> dict:
        """The fields as plain data, models as dicts (recursively), tuples kept."""
        return dataclasses.asdict(self)

    def model_copy(self, update: dict | None = None):
        """A copy with the fields of `update` replaced."""
        return dataclasses.replace(self, **(update or {}))


@dataclass(frozen=True, kw_only=True)
class Span(Frozen):
    """Where a piece of the model stands in its source: 1-based lines and columns."""

    line: int
    column: int
    end_line: int
    end_column: int


NOWHERE = Span(line=0, column=0, end_line=0, end_column=0)
