"""Every third-party module the package imports is a declared dependency in pyproject.toml."""

import ast
import importlib.metadata
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]


def _imported_top_level_modules() -> set[str]:
    names = set()
    for path in (ROOT / "src" / "dqdrake").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names |= {alias.name.split(".")[0] for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names.add(node.module.split(".")[0])
    return names - set(sys.stdlib_module_names) - {"dqdrake"}


def _declared_distributions() -> set[str]:
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    requirements = list(project["dependencies"])
    requirements += project["optional-dependencies"].get("cluster", [])
    names = set()
    for requirement in requirements:
        match = re.match(r"([A-Za-z0-9_.-]+)(?:\[([^\]]*)\])?", requirement)
        names.add(match[1].lower())
        # dask[distributed] brings the distributed package.
        names |= {extra.strip().lower() for extra in (match[2] or "").split(",") if extra}
    return names


def test_every_imported_module_is_declared():
    distributions = importlib.metadata.packages_distributions()
    declared = _declared_distributions()
    undeclared = {
        module: distributions.get(module, [module])
        for module in _imported_top_level_modules()
        if not {d.lower() for d in distributions.get(module, [module])} & declared
    }
    assert not undeclared, f"imported but not declared in pyproject.toml: {undeclared}"
