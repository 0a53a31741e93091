"""Synthetic demonstrations written in the instruments' real file formats.

The papers' recordings are not public; these generators produce demonstrations
from explicit physical models (documented in each dataset card,
``datasets/<name>/README.md``) so that every study runs end to end. They are
deterministic for a seed and write the ground truth they used beside the files.
"""

from workbench.synth.generator import Generator
from workbench.synth.pipeline import generators, make_dataset, make_datasets

__all__ = ["Generator", "generators", "make_dataset", "make_datasets"]
