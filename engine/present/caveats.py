"""What a hand's own file says is wrong with it (a contact on an axis of its finger, as import
writes a model without fingertip geometry), repeated by every command's output: a text line
`warning: …` after it, and JSON `warnings`."""

from __future__ import annotations

from functools import wraps

from ..language.degenerate import degenerate_contacts


def warned_text(printer):
    """A text printer `printer(hand, …)` whose output ends with the hand's warnings."""

    @wraps(printer)
    def out(hand, *args, **kw):
        return printer(hand, *args, **kw) + "".join(f"\nwarning: {w}" for w in degenerate_contacts(hand))

    return out


def warned_json(printer):
    """A JSON printer `printer(hand, …)` whose dict carries the hand's `warnings`."""

    @wraps(printer)
    def out(hand, *args, **kw):
        return {**printer(hand, *args, **kw), "warnings": degenerate_contacts(hand)}

    return out


def warned_dot(hand, dot: str) -> str:
    """A DOT graph of the hand with its warnings as comments after its first line."""
    first, _, rest = dot.partition("\n")
    return "".join([first, "\n", *(f"// warning: {w}\n" for w in degenerate_contacts(hand)), rest])
