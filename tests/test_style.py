"""Ruff (lint and format, configured in pyproject.toml) is clean over the whole tree."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]
RUFF = shutil.which("ruff") or str(Path(sys.executable).with_name("ruff"))


@pytest.mark.parametrize("args", [["check", "."], ["format", "--check", "."]])
def test_ruff(args):
    if not Path(RUFF).exists():
        pytest.fail("ruff is not installed: pip install -e '.[test]'")
    run = subprocess.run([RUFF, *args], cwd=ROOT, capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
