"""The Lark grammars of dexgroup, shipped as package data."""
