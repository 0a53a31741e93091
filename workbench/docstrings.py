"""Parameter descriptions that several docstrings share, written once.

A docstring names a shared entry as ``%(name)s`` on a line of its own, where
the numpydoc entry belongs; :func:`fill_doc` replaces it with the text of
:data:`docdict` indented as the placeholder is. An entry holds the parameter
line and its description::

    @fill_doc
    def read_something(path, *, meta=None):
        '''Read something.

        Parameters
        ----------
        path
            The file.
        %(meta)s
        '''
"""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import Final, TypeVar

__all__ = ["docdict", "fill_doc"]

_T = TypeVar("_T", bound=Callable)

#: Shared numpydoc parameter entries by name: the parameter line, then its indented description.
docdict: Final[dict[str, str]] = {}

# --- readers ---------------------------------------------------------------------------------------

docdict["meta"] = """meta
    The caller's labels (subject, object, grasp_type, trial, task, device)."""

docdict["destination"] = """path
    The file to write; overwritten."""

docdict["tactile_calibration"] = """calibration
    Calibration file or object (default
    :data:`~workbench.io.tactile.calibration.DEFAULT_CALIBRATION`)."""

docdict["max_bytes"] = """max_bytes
    Most bytes the file's arrays may take as float64 (default
    :data:`~workbench.io.tactile.frames.MAX_RECORDING_BYTES`), checked from their
    headers before anything is read or decompressed."""

docdict["wrench_frame_options"] = """wrench_frame, wrench_point_m
    Where the log's wrench is expressed: in the ``"world"`` or the ``"tool"``
    axes, with torques about this point of the tool, in tool coordinates (m)."""

docdict["tool_options"] = """tool_name, tool_mass_kg, tool_com_m
    The tool the wrench acts on: its geometry name, mass (kg) and centre of
    mass in tool coordinates (m); ``None`` where unknown."""

# --- synthetic dataset generators ------------------------------------------------------------------

docdict["raw_dir"] = """raw_dir
    Existing folder for the files."""

docdict["seed"] = """seed
    Root seed of every random choice; each file's generator derives from it
    and what the file records (module docstring), so a file's bytes depend
    neither on ``n_jobs`` nor on which other files are made."""

docdict["n_jobs_scheduler"] = """n_jobs, scheduler
    Passed to :func:`workbench.parallel.parallel_map`."""

_PLACEHOLDER = re.compile(r"^(?P<indent>[ ]*)%\((?P<name>\w+)\)s[ ]*$", re.MULTILINE)


def fill_doc(function: _T) -> _T:
    """Replace the ``%(name)s`` lines of a docstring with the entries of :data:`docdict`.

    Parameters
    ----------
    function
        A function or class whose docstring holds placeholders, each alone on
        its line.

    Returns
    -------
    callable
        The same object, its ``__doc__`` filled in.

    Raises
    ------
    KeyError
        If a placeholder names no entry of :data:`docdict`.
    """
    doc = function.__doc__
    if doc:
        function.__doc__ = _PLACEHOLDER.sub(_entry, doc)
    return function


def _entry(match: re.Match[str]) -> str:
    name = match.group("name")
    if name not in docdict:
        raise KeyError(
            f"docstring placeholder %({name})s has no entry in workbench.docstrings.docdict"
        )
    indent = match.group("indent")
    return "\n".join(indent + line if line else line for line in docdict[name].splitlines())
