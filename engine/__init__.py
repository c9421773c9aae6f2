"""dexgroup: gross-motion analysis of fingertip manipulation (Rojas & Dollar, IEEE T-RO 2016)
over Hervé's Lie group of rigid-body displacements."""

from .analysis import Analysis, analyze
from .api import Mobility, load, mobility, parse_text
from .errors import DexgroupError
from .model import Hand

__all__ = ["load", "parse_text", "analyze", "Analysis", "mobility", "Mobility", "Hand", "DexgroupError"]
