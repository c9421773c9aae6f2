"""Lark parsers for the grammars in `grammar/`, loaded from LALR tables made ahead of time.

Compiling a grammar into its tables takes Lark 20-30 ms: the two that `dexgroup check`
needs would add a quarter to its cold start. Lark's own cache would keep the tables as a
pickle in the shared temporary directory, where another user could plant one that runs code
when loaded. Here the tables are data instead: `grammar/NAME.lark.json`, Lark's own
serialisation (`Lark.memo_serialize`, as `lark.tools.serialize` writes it), made by
`python -m dexgroup.language.grammars` and shipped with the package. Each records the hash of
its grammar's text and options and the Lark version that made it; when either differs from
what is installed (a grammar edited, another Lark), the grammar is compiled from its text
instead, so stale tables cost time, never correctness.
`tests/test_grammars.py` checks that the shipped tables are fresh.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
from importlib import resources

import lark
from lark import Lark
from lark.grammar import Rule
from lark.lexer import TerminalDef
from lark.load_grammar import FromPackageLoader

# Each grammar's options that shape its tables (all LALR; options that only matter when
# parsing, such as a transformer, a postlexer or positions, are given by the caller).
GRAMMARS = {
    "hand": {"keep_all_tokens": True},  # the callbacks see every token, keywords too, for the spans
    "terms": {},
    "rules": {},
    "conditions": {},
}
_PACKAGE = "dexgroup.grammar"


def _key(name: str, text: str) -> dict:
    options = json.dumps(GRAMMARS[name], sort_keys=True)
    return {"grammar": hashlib.sha256(f"{options}\n{text}".encode()).hexdigest(), "lark": lark.__version__}


def _compile(name: str, text: str, **runtime) -> Lark:
    return Lark(text, parser="lalr", import_paths=[FromPackageLoader(_PACKAGE, ("",))],
                source_path=f"{name}.lark", **GRAMMARS[name], **runtime)


def parser(name: str, **runtime) -> Lark:
    """The Lark parser of `grammar/NAME.lark`, from its shipped tables when they are fresh."""
    folder = resources.files(_PACKAGE)
    text = folder.joinpath(f"{name}.lark").read_text(encoding="utf-8")
    try:
        stored = json.loads(folder.joinpath(f"{name}.lark.json").read_text(encoding="utf-8"), object_hook=_int_keys)
    except (OSError, ValueError):
        stored = None
    if stored is None or stored.get("key") != _key(name, text):
        return _compile(name, text, **runtime)
    return Lark._load_from_dict(stored["data"], stored["memo"], **runtime)


def tables(name: str) -> str:
    """The JSON text of the grammar's tables, as shipped."""
    text = resources.files(_PACKAGE).joinpath(f"{name}.lark").read_text(encoding="utf-8")
    data, memo = _compile(name, text).memo_serialize([TerminalDef, Rule])
    # Only the options that shape the tables; the others are the caller's when loading.
    data["options"] = {k: v for k, v in data["options"].items() if k not in lark.lark._LOAD_ALLOWED_OPTIONS
                       and k not in ("import_paths", "source_path")}
    stored = {"key": _key(name, text), "data": data, "memo": memo}
    return json.dumps(_json_keys(stored), indent=None, separators=(",", ":"), sort_keys=True) + "\n"


def _json_keys(x):
    """Lark's data with dicts of integer keys (states, the memo) as {"int-keys": [[k, v], …]}."""
    if isinstance(x, dict):
        if x and all(isinstance(k, int) for k in x):
            return {"int-keys": [[k, _json_keys(v)] for k, v in x.items()]}
        return {str(k): _json_keys(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_json_keys(v) for v in x]
    return x


def _int_keys(d: dict):
    return dict(d["int-keys"]) if d.keys() == {"int-keys"} else d


def write(folder: str | None = None) -> list[str]:
    """Write every grammar's tables into `folder` (default: the package's grammar folder).

    Lark numbers the LALR states in an order that can differ from run to run, so two runs
    may write different files for one grammar; both parse alike (tests/test_grammars.py)."""
    folder = folder or str(resources.files(_PACKAGE))
    written = []
    for name in GRAMMARS:
        path = os.path.join(folder, f"{name}.lark.json")
        with open(path, "w", encoding="utf-8") as f:
            f.write(tables(name))
        written.append(path)
    return written


if __name__ == "__main__":
    print("\n".join(write(*sys.argv[1:2])))
