"""dexgroup: gross-motion analysis of fingertip manipulation (Rojas & Dollar, IEEE T-RO 2016)
over Hervé's Lie group of rigid-body displacements.

The public API: `load(path or catalog name) -> Hand`, `loads(text) -> Hand`,
`analyze(hand, actuate=None) -> Analysis`, `mobility(hand)`, `verify(hand, claim)`,
`catalog()`. Names are imported on first use, so that the command line
starts fast and pays for numpy only when it computes.
"""

from importlib import import_module

# `mobility` is both a function and its module's name: bind the function eagerly,
# so that importing the module later does not shadow it.
from .mobility import Mobility, mobility

# `catalog` likewise: the function, not the module of contact and joint tables (imported here once,
# so that no later import rebinds the name to it).
from . import catalog as _catalog_tables  # noqa: F401


def catalog():
    """The catalog's hands, by name (a file's name without `.hand`), in name order."""
    from .api import catalog as hands

    return hands()


_EXPORTS = {
    "load": "api",
    "loads": "api",
    "parse_text": "api",
    "verify": "api",
    "analyze": "analysis",
    "Analysis": "analysis",
    "Hand": "model",
    "DexgroupError": "errors",
}

__all__ = [*_EXPORTS, "mobility", "Mobility", "__version__"]


def __getattr__(name):
    if name == "__version__":  # from the installed package's metadata, read on first use
        from importlib.metadata import version

        return version("dexgroup")
    if name in _EXPORTS:
        return getattr(import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module 'dexgroup' has no attribute {name!r}")
