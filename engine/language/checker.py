"""The checker a `.hand` file's semantic checks report to: each check runs as a unit whose error
is kept while the others go on, and the errors come out together, up to ERROR_LIMIT."""

from __future__ import annotations

from ..errors import ERROR_LIMIT, DexgroupError, Note, Span


class Checker:
    def __init__(self, text: str, path: str):
        self.text, self.path = text, path
        self.errors: list[DexgroupError] = []
        self._unit = Unit(self)

    def fail(self, label: str, message: str, span: Span, notes=()) -> DexgroupError:
        return DexgroupError(message, path=self.path, span=span, text=self.text, label=label, notes=list(notes))

    def unit(self) -> Unit:
        """One independent check: the error that ends it is kept, and checking goes on."""
        return self._unit


    def once(self, seen: dict, key: str, item, label: str, message: str, span: Span, note: str, first_span) -> None:
        """Record `item` under `key`, or fail where `key` is taken already (a name given twice),
        with a note at the first one (`first_span` of the item kept)."""
        if key in seen:
            raise self.fail(label, message, span, [Note(note, first_span(seen[key]))])
        seen[key] = item

    def stop(self) -> None:
        """Raise the errors kept so far, as one."""
        if self.errors:
            raise DexgroupError.several(self.errors)


class Unit:
    """`with check.unit():` as a plain context manager (a long file runs tens of thousands of
    units; contextlib's generator-based ones cost more than the checks). Nesting is fine: it
    holds nothing but the checker."""

    __slots__ = ("check",)

    def __init__(self, check: Checker):
        self.check = check

    def __enter__(self) -> None:
        return None

    def __exit__(self, kind, err, traceback) -> bool:
        if not isinstance(err, DexgroupError):
            return False
        errors = self.check.errors
        errors.append(err)
        if len(errors) >= ERROR_LIMIT:
            raise DexgroupError.several(errors, stopped=True) from None
        return True
