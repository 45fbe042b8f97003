"""The package's floor plan: every package says in a docstring what it holds, no module imports
another's private names, no two modules of a package are named a letter apart, and no package
gathers parts of several testbeds (each testbed's modules live under its own package)."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1] / "src" / "dqdrake"
MODULES = sorted(ROOT.rglob("*.py"))
TESTBEDS = ("platform", "orbit", "quadrotor", "filter_bench")


@pytest.mark.parametrize("init", sorted(ROOT.rglob("__init__.py")), ids=lambda p: str(p.parent))
def test_every_package_says_what_it_holds(init):
    doc = ast.get_docstring(ast.parse(init.read_text()))
    assert doc and len(doc.split()) >= 5, f"{init}: no docstring saying what the package holds"


def test_no_private_name_is_imported_across_modules():
    found = []
    for path in MODULES:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("dqdrake"):
                found += [f"{path}: {a.name} from {node.module}" for a in node.names
                          if a.name.startswith("_")]  # fmt: skip
            if isinstance(node, ast.ImportFrom | ast.Import):
                names = [node.module or ""] if isinstance(node, ast.ImportFrom) else [
                    a.name for a in node.names]  # fmt: skip
                found += [f"{path}: module {n}" for n in names if n.startswith("dqdrake")
                          and any(part.startswith("_") for part in n.split("."))]  # fmt: skip
    assert not found, "\n".join(found)


def _a_letter_apart(a: str, b: str) -> bool:
    """Names one ending away (simulate / simulation, control / controller). Names that differ
    at the start (dq_mekf / q_mekf, the seed's filters) or by a whole word (dq_mekf /
    dq_mekf_imu) are different names."""
    a, b = sorted((a, b), key=len)
    if b.startswith(a + "_"):
        return False
    common = next((i for i, (x, y) in enumerate(zip(a, b, strict=False)) if x != y), len(a))
    return len(a) >= 4 and common >= len(a) - 2


def test_no_two_modules_of_a_package_are_a_letter_apart():
    close = []
    for package in {p.parent for p in MODULES}:
        names = sorted(p.stem for p in package.glob("*.py") if p.stem != "__init__")
        names += sorted(p.name for p in package.iterdir() if (p / "__init__.py").is_file())
        for i, a in enumerate(names):
            close += [(package.name, a, b) for b in names[i + 1 :] if _a_letter_apart(a, b)]
    assert not close, close


def test_each_testbed_imports_no_other_testbed():
    crossings = []
    for bed in TESTBEDS:
        for path in (ROOT / bed).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text())):
                if isinstance(node, ast.ImportFrom) and node.module:
                    modules = [node.module]
                elif isinstance(node, ast.Import):
                    modules = [a.name for a in node.names]
                else:
                    continue
                crossings += [f"{path}: {m}" for m in modules for other in TESTBEDS
                              if other != bed and m.startswith(f"dqdrake.{other}")]  # fmt: skip
    assert not crossings, "\n".join(crossings)
