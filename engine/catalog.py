"""The catalogs of joint kinds and contact types (`catalogs/*.toml`).

Researchers add a contact type by adding a table to `catalogs/contacts.toml`
(or a file of their own passed to `load_contacts`); a bad entry is reported
with its file and line like any other input error.
"""

from __future__ import annotations

import dataclasses
import tomllib
import typing
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Literal

from .errors import DexgroupError
from .span import Span
from .resources import data_file


@dataclass(frozen=True, kw_only=True)
class _Entry:
    """A catalog entry: its table's fields, checked against the annotations by `_build`."""


@dataclass(frozen=True, kw_only=True)
class AxisSpec(_Entry):
    """An actuable axis of a joint kind: its name over u and v, its motion, its direction."""

    name: str
    motion: Literal["R", "T", "H"]
    direction: Literal["u", "v"]


@dataclass(frozen=True, kw_only=True)
class JointKind(_Entry):
    """A joint kind of `catalogs/joints.toml`: freedoms, subgroup over P, u (v), and axes."""

    name: str
    dof: int
    subgroup: str
    axes: tuple[AxisSpec, ...]


Shape = Literal["point", "edge", "sphere", "cylinder", "plane", "any"]


@dataclass(frozen=True, kw_only=True)
class ContactType(_Entry):
    """A contact type of `catalogs/contacts.toml`: its shapes, friction and equivalent subgroup."""

    name: str
    aliases: tuple[str, ...] = ()
    fingertip: Shape
    object: Shape
    friction: Literal["none", "sliding", "sliding+torsion"]
    equivalent: str
    # "exact": the equivalent is the chain's set; "first-order": only its tangent
    # space at the identity is the chain's (engine/contacts.py checks which).
    equality: Literal["exact", "first-order"] = "exact"
    dof: int
    needs: tuple[Literal["normal", "along"], ...] = ()
    source: str


def _table_line(text: str, key: str) -> int:
    for number, line in enumerate(text.splitlines(), 1):
        if line.strip().strip('"') in (f"[{key}]", f'["{key}"]'):
            return number
    return 0


def _field_span(text: str, table_line: int, field: str) -> Span | None:
    """Where `field = …` stands in the table that starts at `table_line`."""
    lines = text.splitlines()
    for number in range(table_line + 1, len(lines) + 1):
        line = lines[number - 1].strip()
        if line.startswith("["):
            break
        if line.split("=")[0].strip() == field:
            column = lines[number - 1].index(field) + 1
            return Span(line=number, column=column, end_line=number, end_column=column + len(field))
    return None


class _Invalid(Exception):
    """A value of an entry that its annotation refuses: where (the keys and indices) and why."""

    def __init__(self, loc: tuple, msg: str):
        super().__init__(msg)
        self.loc, self.msg = loc, msg


@lru_cache(maxsize=None)
def _hints(cls: type) -> dict:
    return typing.get_type_hints(cls)


def _value(tp, value, loc: tuple):
    """`value` as the annotation `tp` wants it (a list read from TOML becomes a tuple), or _Invalid.
    The annotations used are str, int, Literal[...], tuple[X, ...] and entries."""
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin is Literal:
        if value not in args:
            *most, last = map(repr, args)
            raise _Invalid(loc, f"Input should be {' or '.join(filter(None, [', '.join(most), last]))}")
        return value
    if origin is tuple:
        if not isinstance(value, (list, tuple)):
            raise _Invalid(loc, "Input should be a valid tuple")
        return tuple(_value(args[0], v, loc + (i,)) for i, v in enumerate(value))
    if isinstance(tp, type) and issubclass(tp, _Entry):
        if not isinstance(value, dict):
            raise _Invalid(loc, "Input should be a table")
        return _build(tp, value, loc)
    if tp is int and (isinstance(value, bool) or not isinstance(value, int)):
        raise _Invalid(loc, "Input should be a valid integer")
    if tp is str and not isinstance(value, str):
        raise _Invalid(loc, "Input should be a valid string")
    return value


def _build(cls: type[_Entry], data: dict, loc: tuple = ()) -> _Entry:
    hints = _hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    for key in data:
        if key not in fields:
            raise _Invalid(loc + (key,), "Extra inputs are not permitted")
    for name, f in fields.items():
        if name not in data and f.default is dataclasses.MISSING:
            raise _Invalid(loc + (name,), "Field required")
    return cls(**{name: _value(hints[name], value, loc + (name,)) for name, value in data.items()})


def _load(path: Path, model: type[_Entry]) -> dict[str, _Entry]:
    try:
        text = path.read_text(encoding="utf-8")
    except (UnicodeDecodeError, OSError) as exc:
        raise DexgroupError(f"cannot read catalog {path}: {exc}", path=str(path), label="bad-catalog") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        # tomllib says "… (at line L, column C)"; keep its words, point at the place.
        import re

        m = re.search(r"at line (\d+), column (\d+)", str(exc))
        line, col = (int(m[1]), int(m[2])) if m else (0, 0)
        raise DexgroupError(
            str(exc).split(" (at line")[0],
            path=str(path),
            span=Span(line=line, column=col, end_line=line, end_column=col + 1),
            text=text,
            label="bad-catalog",
        ) from None
    entries = {}
    for key, value in data.items():
        line = _table_line(text, key)
        span = Span(line=line, column=1, end_line=line, end_column=len(key) + 3)
        try:
            if isinstance(value, dict) and "name" in value:  # the table's key is its name
                raise _Invalid(("name",), "Extra inputs are not permitted")
            entries[key] = _build(model, {"name": key, **value} if isinstance(value, dict) else {"name": key})
        except _Invalid as exc:
            where = ".".join(map(str, exc.loc))
            if exc.loc and line:
                span = _field_span(text, line, str(exc.loc[0])) or span
            raise DexgroupError(
                f"entry '{key}': {where + ': ' if where else ''}{exc.msg}",
                path=str(path),
                span=span,
                text=text,
                label="bad-catalog",
            ) from None
    return entries


@lru_cache(maxsize=None)
def joint_kinds() -> dict[str, JointKind]:
    return _load(data_file("catalogs", "joints.toml"), JointKind)


@lru_cache(maxsize=None)
def load_contacts(path: Path | None = None) -> dict[str, ContactType]:
    return _load(path or data_file("catalogs", "contacts.toml"), ContactType)


_NAMES: dict[int, tuple] = {}  # id of a catalog -> (the catalog, its names): load_contacts returns one dict per file


def contact_names(catalog: dict[str, ContactType]) -> dict[str, ContactType]:
    """Every name a contact type answers to, its aliases included (built once per catalog, and
    shared: read it, do not change it; a long file asks for it once per finger)."""
    known = _NAMES.get(id(catalog))
    if known is not None and known[0] is catalog:
        return known[1]
    names = {}
    for entry in catalog.values():
        names[entry.name] = entry
        for alias in entry.aliases:
            names[alias] = entry
    _NAMES[id(catalog)] = (catalog, names)  # the catalog kept alive, so that its id stays its own
    return names
