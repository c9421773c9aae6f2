"""dexgroup: gross-motion analysis of fingertip manipulation (Rojas & Dollar, IEEE T-RO 2016)
over Hervé's Lie group of rigid-body displacements."""

from .api import Mobility, load, mobility, parse_text
from .errors import DexgroupError
from .model import Hand

__all__ = ["load", "parse_text", "mobility", "Mobility", "Hand", "DexgroupError"]
