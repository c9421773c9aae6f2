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
from functools import cache
from pathlib import Path
from typing import Any, ClassVar, Literal, TypeVar

from ..errors import DexgroupError, Span
from ..resources import data_file, read_cache, write_cache


@dataclass(frozen=True, kw_only=True)
class _Entry:
    """A catalog entry: its table's fields, checked against the annotations by pydantic."""

    __pydantic_config__: ClassVar[dict] = {"extra": "forbid"}  # a misspelt field is an error, not ignored


E = TypeVar("E", bound=_Entry)  # an entry type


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


CACHE_FORMAT = "catalog-1"


def _adapter(model: type[_Entry]):
    """pydantic's validator of an entry type (imported here: only a catalog not yet in the
    cache is validated, so the usual start-up never imports pydantic)."""
    from pydantic import TypeAdapter

    return TypeAdapter(model)


def _validate(model: type[E], text: str, data: dict, path: Path) -> dict[str, E]:
    """Every table of the file as an entry, checked by pydantic against the entry's annotations;
    the first refusal becomes a located error."""
    import json

    from pydantic import ValidationError

    adapter = _adapter(model)
    entries: dict[str, E] = {}
    loc: tuple
    for key, value in data.items():
        line = _table_line(text, key)
        span = Span(line=line, column=1, end_line=line, end_column=len(key) + 3)
        if isinstance(value, dict) and "name" in value:  # the table's key is its name
            loc, msg = ("name",), "Unexpected keyword argument (the table's key is its name)"
        else:
            try:
                # As JSON, in strict mode: a TOML array is a JSON array (a tuple field takes it),
                # and a number written as a string, or 3.0 for an integer, is refused.
                table = {"name": key, **value} if isinstance(value, dict) else {"name": key}
                entries[key] = adapter.validate_json(json.dumps(table, default=str), strict=True)
                continue
            except ValidationError as exc:
                first = exc.errors()[0]
                loc, msg = tuple(first["loc"]), first["msg"]
        where = ".".join(map(str, loc))
        if loc and line:
            span = _field_span(text, line, str(loc[0])) or span
        raise DexgroupError(
            f"entry '{key}': {where + ': ' if where else ''}{msg}",
            path=str(path),
            span=span,
            text=text,
            label="bad-catalog",
        )
    return entries


def _revive(model: type[E], data: dict) -> E:
    """An entry from its cached fields (validated when cached): lists back to tuples, tables
    back to entries."""
    hints = _hints(model)
    out = {}
    for name, value in data.items():
        args = typing.get_args(hints[name])
        if isinstance(value, list):
            inner: Any = args[0] if args else None
            value = tuple(_revive(inner, v) if isinstance(v, dict) else v for v in value)
        out[name] = value
    return model(**out)


_HINTS: dict[type, dict] = {}  # the entry classes' fields and types, as typing reads them


def _hints(cls: type) -> dict:
    hints = _HINTS.get(cls)
    if hints is None:
        hints = _HINTS[cls] = typing.get_type_hints(cls)
    return hints


def _load(path: Path, model: type[E]) -> dict[str, E]:
    try:
        text = path.read_text(encoding="utf-8")
    except (UnicodeDecodeError, OSError) as exc:
        raise DexgroupError(f"cannot read catalog {path}: {exc}", path=str(path), label="bad-catalog") from None
    key = "\0".join((CACHE_FORMAT, model.__name__, repr(sorted(_hints(model).items(), key=str)), text))
    cached = read_cache("catalog", key)
    if cached is not None:
        try:
            return {k: _revive(model, v) for k, v in cached.items()}
        except (TypeError, KeyError, IndexError, AttributeError):
            pass  # a cache that does not fit: validate again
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
    entries = _validate(model, text, data, path)
    write_cache("catalog", key, {k: dataclasses.asdict(e) for k, e in entries.items()})
    return entries


@cache
def joint_kinds() -> dict[str, JointKind]:
    return _load(data_file("catalogs", "joints.toml"), JointKind)


@cache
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
