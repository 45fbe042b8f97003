"""The kernel cache: a new process loads a kernel's machine code from disk, and compiles it again
when a helper it inlines from another module of its package changed (numba's own stamp is the
kernel's file alone)."""

import os
import subprocess
import sys
import textwrap
from pathlib import Path

from dqdrake.compiled import package_digest

KERNEL = """
    from dqdrake.compiled import kernel
    from pkg.helper import scale


    @kernel
    def scaled(x):
        return scale(x)
"""

HELPER = """
    from dqdrake.compiled import inlinable


    @inlinable
    def scale(x):
        return {factor} * x
"""

RUN = "from pkg.kern import scaled; print(scaled(2.0), sum(scaled.stats.cache_hits.values()))"


def _write(path, text):
    path.write_text(textwrap.dedent(text))


def _run(tmp_path):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), *sys.path]))
    env.pop("NUMBA_CACHE_DIR", None)
    command = [sys.executable, "-c", RUN]
    out = subprocess.run(command, env=env, cwd=tmp_path, capture_output=True, text=True, check=True)
    value, hits = out.stdout.split()
    return float(value), int(hits)


def test_a_changed_helper_in_another_module_recompiles_the_kernel(tmp_path):
    package = tmp_path / "pkg"
    package.mkdir()
    (package / "__init__.py").write_text("")
    _write(package / "kern.py", KERNEL)
    _write(package / "helper.py", HELPER.format(factor=3.0))

    assert _run(tmp_path) == (6.0, 0)
    assert _run(tmp_path) == (6.0, 1)

    _write(package / "helper.py", HELPER.format(factor=5.0))
    assert _run(tmp_path) == (10.0, 0)
    assert _run(tmp_path) == (10.0, 1)


def test_the_package_digest_covers_every_source_and_its_path(tmp_path):
    (tmp_path / "a.py").write_text("x = 1\n")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "b.py").write_text("y = 2\n")
    before = package_digest.__wrapped__(tmp_path)

    (tmp_path / "sub" / "b.py").write_text("y = 3\n")
    edited = package_digest.__wrapped__(tmp_path)
    (tmp_path / "sub" / "b.py").rename(tmp_path / "b.py")
    moved = package_digest.__wrapped__(tmp_path)
    (tmp_path / "notes.txt").write_text("not a source")

    assert len({before, edited, moved}) == 3
    assert package_digest.__wrapped__(tmp_path) == moved
    assert package_digest(Path(tmp_path)) == moved
