"""Where a hand comes from: a `.hand` file, a catalog hand by name, `.hand` text, or a URDF or MJCF
model. Below the rest of the API so that `dexgroup check` starts with the parser alone."""

from __future__ import annotations

from pathlib import Path

from .errors import DexgroupError, did_you_mean, unreadable
from .hand.model import Hand
from .language import parser
from .language.parser import parse_text
from .resources import data_dir

MODEL_SUFFIXES = (".urdf", ".xml", ".mjcf")


def catalog() -> dict[str, Path]:
    """The catalog's hands, by name (a file's name without `.hand`), in name order."""
    return {p.stem: p for p in sorted(data_dir("catalogs").joinpath("hands").glob("*.hand"))}


def load(source: str | Path, posture: str | None = None, options=None) -> Hand:
    """Read, parse and validate a `.hand` file, or a catalog hand by name (`"2F-2RR"`), or a URDF
    or MJCF model, imported as `dexgroup import` does (with `options`, an `importer.Options`) and
    with its own geometry at `posture` (`"reference"`, the default; `"random:1"`, `"keyframe:home"`,
    `"j1=0.3,j2=0.1"`), at which `analyze` evaluates the certificate too.

    A path that exists wins over a catalog name."""
    if str(source) == "":  # not Path(""), the current folder
        raise unreadable(source)
    path = Path(source)
    try:
        exists = path.exists()
    except OSError:  # e.g. a name too long: parser.load says why it cannot be read
        exists = True
    if exists and path.suffix.lower() in MODEL_SUFFIXES:
        from dataclasses import replace

        from .models.importer import Options, import_model  # numpy, and mujoco for MJCF

        opts = replace(options or Options(), **({"posture": posture} if posture is not None else {}))
        return import_model(str(path), opts).hand
    if posture is not None:
        raise DexgroupError(f"posture={posture!r} reads a URDF or MJCF model; {source} is not one", path="<posture>",
                            label="bad-posture")
    if not exists:
        hands = catalog()
        name = source.removesuffix(".hand") if isinstance(source, str) and path.name == source else None
        bare = name is not None  # a name, not a path with folders
        if name is not None and name in hands:
            return parser.load(hands[name])
        raise DexgroupError(f"no such file: {path}" + (f", and no catalog hand is called that{did_you_mean(name or '', hands)}"
                            " (`dexgroup catalog` lists them)" if bare else ""), path=str(path), label="no-file")
    return parser.load(path)


def loads(text: str, path: str = "<string>") -> Hand:
    """Parse and validate `.hand` text; `path` names it in error messages."""
    return parse_text(text, path)
