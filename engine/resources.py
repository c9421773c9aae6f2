"""Where the data files that ship with dexgroup live, and the user's cache of what is made from them.

In a wheel, `grammar/`, `rules/` and `catalogs/` are installed inside the
`dexgroup` package; in a source checkout they sit at the top level beside
`engine/` (the package's code). `importlib.resources` finds both the same way
because the build maps each folder to a subpackage (see pyproject.toml).

Parsing the shipped rule tables with Lark, and validating the catalogs, cost most of a cold
`analyze`. What they give is kept as JSON data (never pickle) in the user's cache directory,
under a key that hashes everything it depends on (the caller says what); any change is a new
key, and a cache that cannot be read or written is simply not used.
"""

from __future__ import annotations

import hashlib
import json
import os
from importlib import resources
from pathlib import Path

CACHE_FORMAT = "dexgroup-rules-3"  # the format of a cache file (any data: rules, catalogs)


def data_dir(kind: str) -> Path:
    """The folder of `kind`: 'grammar', 'rules' or 'catalogs'."""
    return Path(str(resources.files(f"dexgroup.{kind}")))


def data_file(kind: str, name: str) -> Path:
    return data_dir(kind) / name


def cache_dir() -> Path | None:
    """The user's private cache directory for dexgroup (DEXGROUP_CACHE_DIR, or the XDG
    cache home), created if need be; None where there is none to use."""
    base = os.environ.get("DEXGROUP_CACHE_DIR")
    if base == "":
        return None  # an empty value turns the cache off
    path = Path(base) if base else Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "dexgroup"
    try:
        path.mkdir(parents=True, exist_ok=True, mode=0o700)
    except OSError:
        return None
    return path


def read_cache(kind: str, key: str):
    """The data cached under `key` (any text: it is hashed), or None: none yet, or unreadable."""
    where = cache_dir()
    if where is None:
        return None
    digest = hashlib.sha256(key.encode()).hexdigest()
    try:
        data = json.loads((where / f"{kind}-{digest[:32]}.json").read_text(encoding="utf-8"))
        if data.get("format") == CACHE_FORMAT and data.get("key") == digest:
            return data["data"]
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        pass
    return None


def write_cache(kind: str, key: str, data) -> None:
    """Keep `data` (JSON: data, never code) under `key`, atomically; silently nothing where the
    cache cannot be written."""
    where = cache_dir()
    if where is None:
        return
    digest = hashlib.sha256(key.encode()).hexdigest()
    file = where / f"{kind}-{digest[:32]}.json"
    try:
        tmp = file.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps({"format": CACHE_FORMAT, "key": digest, "data": data}, ensure_ascii=False),
                       encoding="utf-8")
        os.replace(tmp, file)  # atomic: a concurrent reader sees the old file or the new one
    except OSError:
        pass
