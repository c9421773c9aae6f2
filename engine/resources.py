"""Where the data files that ship with dexgroup live.

In a wheel, `grammar/`, `rules/` and `catalogs/` are installed inside the
`dexgroup` package; in a source checkout they sit at the top level beside
`engine/` (the package's code). `importlib.resources` finds both the same way
because the build maps each folder to a subpackage (see pyproject.toml).
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def data_dir(kind: str) -> Path:
    """The folder of `kind`: 'grammar', 'rules' or 'catalogs'."""
    return Path(str(resources.files(f"dexgroup.{kind}")))


def data_file(kind: str, name: str) -> Path:
    return data_dir(kind) / name
