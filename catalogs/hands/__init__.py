"""Example hands, including the paper's three."""
