"""dexgroup: gross-motion analysis of fingertip manipulation (Rojas & Dollar, IEEE T-RO 2016)
over Hervé's Lie group of rigid-body displacements.

The public API: `load(path or catalog name) -> Hand`, `loads(text) -> Hand`,
`analyze(hand, actuate=None) -> Analysis`, `mobility(hand)`, `verify(hand, claim)`,
`simplify(expression, given=()) -> Simplification`,
`catalog()`. Names are imported on first use, so that the command line
starts fast and pays for numpy only when it computes. No module at the package's top is called
`catalog` or `mobility` (they are `hand.catalog` and `hand.mobility`), so that
`dexgroup.catalog` and `dexgroup.mobility` are the functions however the package is imported.
"""

from importlib import import_module


def catalog():
    """The catalog's hands, by name (a file's name without `.hand`), in name order."""
    from .api import catalog as hands

    return hands()


_EXPORTS = {
    "load": "api",
    "loads": "api",
    "parse_text": "api",
    "verify": "api",
    "simplify": "api",
    "Simplification": "api",
    "mobility": "hand.mobility",
    "Mobility": "hand.mobility",
    "analyze": "api",
    "Analysis": "api",
    "Hand": "hand.model",
    "DexgroupError": "errors",
}

__all__ = [*_EXPORTS, "catalog", "__version__"]


def __getattr__(name):
    if name == "__version__":  # from the installed package's metadata, read on first use
        from importlib.metadata import version

        return version("dexgroup")
    if name in _EXPORTS:
        return getattr(import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module 'dexgroup' has no attribute {name!r}")
