"""The package's namespaces export what they mean to, and nothing private of other projects is imported."""

from __future__ import annotations

import ast
import importlib
import pkgutil
import types
from pathlib import Path

import pytest

import workbench

PACKAGES = sorted(
    m.name for m in pkgutil.walk_packages(workbench.__path__, "workbench.") if m.ispkg
)
SOURCES = sorted(Path(workbench.__file__).parent.rglob("*.py"))


def test_top_level_namespace_is_the_version_and_the_subpackages():
    public = {
        name
        for name, value in vars(workbench).items()
        if not name.startswith("_") and not isinstance(value, types.ModuleType)
    }
    assert public == set() and workbench.__all__ == ["__version__"]


@pytest.mark.parametrize("name", PACKAGES)
def test_a_package_exports_its_all_and_its_modules_only(name):
    package = importlib.import_module(name)
    exported = set(getattr(package, "__all__", ()))
    assert all(hasattr(package, item) for item in exported)
    stray = {
        item
        for item, value in vars(package).items()
        if not item.startswith("_")
        and item != "annotations"  # from __future__
        and item not in exported
        and not (isinstance(value, types.ModuleType) and value.__name__.startswith(f"{name}."))
    }
    assert not stray, f"{name} exposes {sorted(stray)} without listing them in __all__"


def _private_imports(path: Path) -> list[str]:
    """Imports of another project's private module or name (``sklearn.utils._x``, ``from x import _y``)."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            modules, names = [node.module], [alias.name for alias in node.names]
        elif isinstance(node, ast.Import):
            modules, names = [alias.name for alias in node.names], []
        else:
            continue
        for module in modules:
            if module.split(".")[0] == "workbench":
                continue
            parts = module.split(".")[1:] + names
            found += [f"{module}: {part}" for part in parts if part.startswith("_")]
    return found


def test_no_private_names_of_other_projects_are_imported():
    found = {
        str(p.relative_to(Path(workbench.__file__).parent)): _private_imports(p) for p in SOURCES
    }
    assert {path: names for path, names in found.items() if names} == {}


def test_the_private_import_check_finds_one(tmp_path):
    source = tmp_path / "m.py"
    source.write_text(
        "from sklearn.base import _fit_context\nimport sklearn.utils._param_validation\n"
    )
    assert len(_private_imports(source)) == 2
