"""grasp-workbench: experiments on human grasping and what they teach robot hands.

The library is organised by what it computes (see the README's layout):
``workbench.data`` (recordings and datasets), ``workbench.io`` (one reader per
file format), ``workbench.geometry``, ``workbench.grasp``, ``workbench.recognition``,
``workbench.tactile``, ``workbench.sim``, ``workbench.synth``, ``workbench.viz`` and
``workbench.report``.
"""

import importlib.metadata as _metadata

try:
    __version__ = _metadata.version("grasp-workbench")
except _metadata.PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0"

del _metadata

__all__ = ["__version__"]
