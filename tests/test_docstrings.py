"""Shared docstring entries: every placeholder filled, the filled Parameters sections well formed."""

from __future__ import annotations

import importlib
import inspect
import re
from pathlib import Path

import pytest

import workbench
from workbench.docstrings import docdict, fill_doc


def _documented_objects():
    """Every function and class of the workbench modules whose source uses placeholders or fill_doc.

    Modules are picked by their text, not by importing all of them (importing
    a module can change its package's namespace for the tests that follow).
    """
    root = Path(workbench.__file__).parent
    for file in sorted(root.rglob("*.py")):
        text = file.read_text(encoding="utf-8")
        if "%(" not in text and "fill_doc" not in text:
            continue
        parts = file.relative_to(root.parent).with_suffix("").parts
        module = importlib.import_module(".".join(parts[:-1] if parts[-1] == "__init__" else parts))
        for name, value in vars(module).items():
            if (inspect.isfunction(value) or inspect.isclass(value)) and (
                value.__module__ == module.__name__
            ):
                yield f"{module.__name__}.{name}", value, text


OBJECTS = list(_documented_objects())
FILLED = [
    (name, value)
    for name, value, source in OBJECTS
    if re.search(rf"@fill_doc\s*\n(?:@.*\n)*\s*(?:def|class) {name.rsplit('.', 1)[1]}\b", source)
]


def _parameter_names(doc: str) -> list[str]:
    """The names the numpydoc Parameters section documents (``a, b`` lines give both)."""
    lines = inspect.cleandoc(doc).splitlines()
    start = lines.index("Parameters") + 2
    names = []
    for k in range(start, len(lines)):
        if k + 1 < len(lines) and lines[k + 1].startswith("---"):
            break  # the next section
        if lines[k] and not lines[k][0].isspace():
            names += [n.strip().lstrip("*") for n in lines[k].split(":")[0].split(",")]
    return names


def test_no_docstring_keeps_a_placeholder():
    left = [
        name
        for name, value, _ in OBJECTS
        if value.__doc__ and "%(" in value.__doc__ and value.__module__ != "workbench.docstrings"
    ]
    assert not left, left


def test_the_shared_entries_are_used():
    assert FILLED
    text = "".join(inspect.getsource(value) for _, value in FILLED)
    unused = [key for key in docdict if f"%({key})s" not in text]
    assert not unused, unused


@pytest.mark.parametrize("name, value", FILLED, ids=[name for name, _ in FILLED])
def test_filled_parameters_match_the_signature(name, value):
    documented = _parameter_names(value.__doc__)
    signature = list(inspect.signature(value).parameters)
    assert documented, name
    assert set(documented) <= set(signature), (name, set(documented) - set(signature))
    assert len(documented) == len(set(documented)), name


def test_fill_doc_indents_entries_as_the_placeholder():
    def reader(path, *, meta=None):
        """Read.

        Parameters
        ----------
        path
            The file.
        %(meta)s
        """

    fill_doc(reader)
    lines = reader.__doc__.splitlines()
    at = lines.index("        meta")
    assert lines[at + 1] == "            " + docdict["meta"].splitlines()[1].strip()


def test_fill_doc_refuses_an_unknown_name():
    def reader():
        """Read.

        Parameters
        ----------
        %(no_such_entry)s
        """

    with pytest.raises(KeyError, match="no_such_entry"):
        fill_doc(reader)
