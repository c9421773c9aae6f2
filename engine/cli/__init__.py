"""The command line, `dexgroup`: `main.py` is the group and its error handling, and each other
module one family of commands."""

from .main import cli, main

__all__ = ["cli", "main"]
