"""Rule tables of dexgroup (data), shipped as package data."""
