"""The table of formats is complete on ``import workbench.io`` alone, and io's imports form no cycle."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import grimp
import pytest

from workbench.io import FORMATS, formats
from workbench.io.format_table import _TABLE, Format

FORMATS_MD = Path(__file__).resolve().parents[1] / "datasets" / "FORMATS.md"

_PROBE = """
import json, pkgutil, importlib, sys
import workbench.io as io
first = [list(io.FORMATS), [f.id for f in io.formats()]]
loaded = sorted(m for m in sys.modules if m.startswith("workbench.io."))
for module in pkgutil.walk_packages(io.__path__, "workbench.io."):
    importlib.import_module(module.name)
after = [list(io.FORMATS), [f.id for f in io.formats()]]
print(json.dumps({"first": first, "after": after, "loaded": loaded}))
"""


@pytest.fixture(scope="module")
def fresh_import() -> dict:
    """What a new interpreter sees after ``import workbench.io``, and after importing every io module."""
    run = subprocess.run([sys.executable, "-c", _PROBE], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)


def test_importing_workbench_io_alone_gives_the_whole_table(fresh_import):
    documented = re.findall(r"^\| `([a-z0-9-]+)` \|", FORMATS_MD.read_text(), flags=re.MULTILINE)
    ids, listed = fresh_import["first"]
    assert ids == listed == list(FORMATS)
    assert sorted(ids) == sorted(documented)


def test_importing_reader_modules_changes_nothing(fresh_import):
    assert fresh_import["after"] == fresh_import["first"]


def test_format_ids_are_unique_and_the_table_read_only():
    assert len(_TABLE) == len(FORMATS)
    assert all(FORMATS[fmt.id] is fmt for fmt in _TABLE)
    with pytest.raises(TypeError):
        FORMATS["new"] = _TABLE[0]  # type: ignore[index]
    assert formats("mocap") == [f for f in _TABLE if f.modality == "mocap"]


def test_a_format_of_an_unknown_modality_is_refused():
    with pytest.raises(ValueError, match="unknown modality"):
        Format(id="x", modality="smell", read=len, sniff=lambda head, path: True, description="")


@pytest.fixture(scope="module")
def graph() -> grimp.ImportGraph:
    return grimp.build_graph("workbench", cache_dir=None)


def _cycle(graph: grimp.ImportGraph, package: str) -> list[str] | None:
    """One import cycle among the modules of ``package``, or None."""
    modules = {m for m in graph.modules if m == package or m.startswith(package + ".")}
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(module: str) -> list[str] | None:
        state[module] = 1
        path.append(module)
        for imported in sorted(graph.find_modules_directly_imported_by(module) & modules):
            if state.get(imported) == 1:
                return path[path.index(imported) :] + [imported]
            if imported not in state:
                found = visit(imported)
                if found:
                    return found
        state[module] = 2
        path.pop()
        return None

    for module in sorted(modules):
        if module not in state:
            found = visit(module)
            if found:
                return found
    return None


def test_io_imports_form_no_cycle(graph):
    assert _cycle(graph, "workbench.io") is None


def test_the_cycle_finder_finds_a_cycle():
    graph = grimp.ImportGraph()
    for module in ("p", "p.a", "p.b", "p.c"):
        graph.add_module(module)
    graph.add_import(importer="p.a", imported="p.b")
    graph.add_import(importer="p.b", imported="p.c")
    graph.add_import(importer="p.c", imported="p.a")
    assert _cycle(graph, "p") == ["p.a", "p.b", "p.c", "p.a"]


def test_io_uses_only_the_layers_below_it(graph):
    below = ("workbench.data", "workbench.geometry", "workbench.errors", "workbench.parallel")
    below += ("workbench.docstrings",)
    for module in (m for m in graph.modules if m.startswith("workbench.io")):
        for imported in graph.find_modules_directly_imported_by(module):
            if imported.startswith("workbench.") and not imported.startswith("workbench.io"):
                assert imported.startswith(below), (module, imported)


def test_sim_does_not_import_io(graph):
    assert not graph.chain_exists("workbench.sim", "workbench.io", as_packages=True)
