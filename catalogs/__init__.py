"""Catalogs: joint kinds, contact types and example hands (data)."""
