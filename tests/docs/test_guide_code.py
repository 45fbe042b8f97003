"""Every Python block of the documentation runs: the ``.. code-block:: python`` blocks of each
page under docs/ (the user guide and the results), and the README's ```` ```python ````
blocks, in order, in one namespace per page, in a temporary working folder that sees the
repository's ``scenarios/`` and ``campaigns/`` (the blocks name them as a user at the
repository's root would). A block that must not run is marked ``:class: no-run``; there should
be few, and NO_RUN lists how many each page has, so that a new one is a deliberate change."""

from __future__ import annotations

import dataclasses as dc
import re
import sys
import textwrap
import types
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[2]
DOCS = ROOT / "docs"
SKIPPED_FOLDERS = ("_build", "_templates", "_ext", "_static", "api/generated")

# Blocks marked ``:class: no-run``, per page (relative to the repository's root).
NO_RUN: dict[str, int] = {}

DIRECTIVE = re.compile(r"^(?P<indent>\s*)\.\. (?:code-block|code|sourcecode)::\s*(?P<lang>\S*)\s*$")
OPTION = re.compile(r"^\s*:(?P<name>[\w-]+):\s*(?P<value>.*)$")
FENCE = re.compile(r"^```(?P<lang>\w*)\s*$")


@dc.dataclass(frozen=True)
class Block:
    page: str
    line: int  # of the directive or fence, 1-based
    source: str
    run: bool


def rst_blocks(path: Path) -> list[Block]:
    """The Python code blocks of a reST page."""
    lines = path.read_text().splitlines()
    page = path.relative_to(ROOT).as_posix()
    blocks, i = [], 0
    while i < len(lines):
        match = DIRECTIVE.match(lines[i])
        if not match or match["lang"] not in ("python", "python3", "py"):
            i += 1
            continue
        start, indent = i + 1, len(match["indent"])
        i += 1
        classes = []
        while i < len(lines) and OPTION.match(lines[i]):
            option = OPTION.match(lines[i])
            if option["name"] == "class":
                classes += option["value"].split()
            i += 1
        body = []
        while i < len(lines):
            line = lines[i]
            if line.strip() and len(line) - len(line.lstrip()) <= indent:
                break
            body.append(line)
            i += 1
        source = textwrap.dedent("\n".join(body)).strip("\n")
        blocks.append(Block(page, start, source, run="no-run" not in classes))
    return blocks


def markdown_blocks(path: Path) -> list[Block]:
    """The ```python blocks of a Markdown page."""
    lines = path.read_text().splitlines()
    page = path.relative_to(ROOT).as_posix()
    blocks, i = [], 0
    while i < len(lines):
        match = FENCE.match(lines[i])
        if not match:
            i += 1
            continue
        start, lang = i + 1, match["lang"]
        i += 1
        body = []
        while i < len(lines) and not lines[i].startswith("```"):
            body.append(lines[i])
            i += 1
        i += 1
        if lang in ("python", "py"):
            blocks.append(Block(page, start, "\n".join(body), run=True))
    return blocks


def pages() -> list[Path]:
    found = [ROOT / "README.md"]
    for path in sorted(DOCS.rglob("*.rst")):
        relative = path.relative_to(DOCS).as_posix()
        if not any(relative.startswith(folder + "/") for folder in SKIPPED_FOLDERS):
            found.append(path)
    return found


def blocks_of(path: Path) -> list[Block]:
    return markdown_blocks(path) if path.suffix == ".md" else rst_blocks(path)


PAGES_WITH_CODE = [p for p in pages() if blocks_of(p)]


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    """A fresh folder holding links to the repository's scenarios and campaigns; the scenario
    kinds a page registers are forgotten after it."""
    from dqdrake.scenario import registry

    registry.registered_kinds()  # the entry points' kinds, found before the copy
    monkeypatch.setattr(registry, "_KINDS", dict(registry._KINDS))
    for name in ("scenarios", "campaigns"):
        (tmp_path / name).symlink_to(ROOT / name, target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    return tmp_path


@pytest.mark.parametrize("path", PAGES_WITH_CODE, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_page_code_runs(path, workdir, monkeypatch):
    # The page's namespace is a module, so that what it defines (dataclasses, systems) has a
    # module to belong to.
    module = types.ModuleType("dqdrake_docs_page")
    monkeypatch.setitem(sys.modules, module.__name__, module)
    ran = 0
    for block in blocks_of(path):
        if not block.run:
            continue
        # dont_inherit: not this file's `from __future__ import annotations` (a schema loaded
        # with yaml_load_typed needs its real annotations)
        code = compile(block.source, f"{block.page}:{block.line}", "exec", dont_inherit=True)
        try:
            exec(code, module.__dict__)
        except Exception as error:
            raise AssertionError(
                f"the block at {block.page}:{block.line} failed: {type(error).__name__}: {error}"
            ) from error
        ran += 1
    assert ran > 0 or NO_RUN.get(path.relative_to(ROOT).as_posix())


def test_no_run_blocks_are_few_and_counted():
    """Each page's ``:class: no-run`` blocks are exactly those NO_RUN lists."""
    skipped = {}
    for path in pages():
        n = sum(not b.run for b in blocks_of(path))
        if n:
            skipped[path.relative_to(ROOT).as_posix()] = n
    assert skipped == NO_RUN, f"blocks marked no-run: {skipped}; NO_RUN says {NO_RUN}"


def test_every_python_block_is_found():
    """No Python block hides from the runner: a page that shows ``.. code-block:: python`` (or
    ``.. code:: python``) has as many blocks found as it has such directives."""
    for path in pages():
        if path.suffix != ".rst":
            continue
        text = path.read_text()
        directives = len(re.findall(r"^\s*\.\. (?:code-block|code|sourcecode):: +py", text, re.M))
        assert directives == len(rst_blocks(path)), path
    assert sum(len(blocks_of(p)) for p in pages()) >= 10
