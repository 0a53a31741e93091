"""The table of synthetic-dataset generators, by name, in the order ``workbench datasets make`` runs them.

Each generator module defines its :class:`~workbench.synth.generator.Generator`
as ``GENERATOR``; a new generator is added to this table, nothing registers
itself when imported.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Final

from workbench.synth import glove_default, haptic_default, iobject_default, mocap_default
from workbench.synth.generator import Generator

__all__ = ["GENERATORS"]

GENERATORS: Final[Mapping[str, Generator]] = MappingProxyType(
    {
        module.GENERATOR.name: module.GENERATOR
        for module in (glove_default, haptic_default, iobject_default, mocap_default)
    }
)
