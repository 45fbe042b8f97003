"""The output folder of a run: checked before the run, written whole, replaced atomically.

A run writes into a staging folder beside ``--out`` and, when it is complete, swaps it with
``--out`` in one ``renameat2(RENAME_EXCHANGE)`` call: a crash at any instant leaves either the
earlier run or the new one in ``--out``, never a mix. ``--out`` must be new, empty, or hold an
earlier run of the same scenario (another scenario's run is replaced only with ``force``);
a lock file beside it (:class:`~dqdrake.folder_lock.FolderLock`) refuses a second run on the
same folder while the first is writing.
"""

from __future__ import annotations

import ctypes
import errno
import json
import os
import shutil
from pathlib import Path

from dqdrake.config import ConfigError
from dqdrake.folder_lock import FolderLock

_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _exchange(a: Path, b: Path) -> bool:
    """Atomically swap two existing paths (Linux renameat2); False where unsupported."""
    try:
        renameat2 = ctypes.CDLL(None, use_errno=True).renameat2
    except AttributeError:
        return False
    result = renameat2(
        _AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), ctypes.c_uint(_RENAME_EXCHANGE)
    )
    if result == 0:
        return True
    if ctypes.get_errno() in (errno.ENOSYS, errno.EINVAL):
        return False
    raise OSError(ctypes.get_errno(), os.strerror(ctypes.get_errno()), str(b))


def scenario_of_run(folder: Path) -> str | None:
    """The scenario whose run ``folder`` holds (its summary.json), or None."""
    try:
        return json.loads((folder / "summary.json").read_text())["scenario"]
    except (OSError, ValueError, KeyError, TypeError):
        return None


class OutputFolder:
    """``--out`` of a run of ``scenario``: :meth:`open` checks and locks it before the run,
    the outputs go to :attr:`staging`, :meth:`commit` puts them in place, :meth:`close`
    releases the lock (and drops an uncommitted staging folder).

    Usable as a context manager around the run and the writing of its outputs.
    """

    def __init__(self, path: Path, scenario: str, force: bool = False) -> None:
        self.given = Path(path)
        self.path = Path(os.path.abspath(path))
        self.scenario = scenario
        self.force = force
        self.staging = self.path.parent / f".{self.path.name}.staging-{os.getpid()}"
        self._lock = FolderLock(self.path, self._where_of(path))

    @staticmethod
    def _where_of(path) -> str:
        return f"--out {path}"

    @property
    def _where(self) -> str:
        return self._where_of(self.given)

    def __enter__(self) -> OutputFolder:
        self.open()
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def open(self) -> None:
        """Check ``--out`` (a folder, or nothing yet, whose parent can be written), lock it,
        refuse a folder of another kind, and create the staging folder."""
        where = self._where
        if self.path == self.path.parent:
            raise ConfigError(f"{where} is the root of the file system; choose a folder in it")
        cwd = Path.cwd()
        if self.path == cwd or self.path in cwd.parents:
            raise ConfigError(
                f"{where} is the current folder or holds it, and a run replaces its folder "
                "whole; choose a folder beside or below it"
            )
        if self.path.exists() and not self.path.is_dir():
            raise ConfigError(f"{where} is a file, not a folder")
        for parent in self.path.parents:
            if parent.exists():
                if not parent.is_dir():
                    raise ConfigError(f"{where} lies under {parent}, which is a file")
                break
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise ConfigError(
                f"{where}: cannot create {self.path.parent}: {error.strerror}"
            ) from None
        if not os.access(self.path.parent, os.W_OK | os.X_OK):
            raise ConfigError(f"{where}: {self.path.parent} is not writable")
        self._lock.acquire()
        try:
            self._check_contents()
            self._remove_stale_staging()
            try:
                self.staging.mkdir()
            except OSError as error:
                raise ConfigError(
                    f"{where}: cannot create {self.staging}: {error.strerror}"
                ) from None
        except BaseException:
            self.close()
            raise

    def _check_contents(self) -> None:
        if not self.path.is_dir() or not any(self.path.iterdir()):
            return
        held = scenario_of_run(self.path)
        if held is None:
            raise ConfigError(
                f"{self._where} holds files that are not a dqdrake run (no summary.json); "
                "choose a new or empty folder"
            )
        if held != self.scenario and not self.force:
            raise ConfigError(
                f"{self._where} holds a run of another scenario ({held}); "
                "choose another --out, or give --force to replace it"
            )

    def _remove_stale_staging(self) -> None:
        """Staging and old-run folders of runs that died (we hold the lock, so none is in
        use)."""
        for pattern in ("staging", "old"):
            for stale in self.path.parent.glob(f".{self.path.name}.{pattern}-*"):
                shutil.rmtree(stale, ignore_errors=True)

    def commit(self) -> None:
        """Put the staging folder in place of ``--out`` (atomically) and drop the old run."""
        if not self.path.is_dir():
            self.staging.rename(self.path)
        elif _exchange(self.staging, self.path):
            shutil.rmtree(self.staging)  # now the earlier run
        else:
            old = self.path.parent / f".{self.path.name}.old-{os.getpid()}"
            self.path.rename(old)
            self.staging.rename(self.path)
            shutil.rmtree(old)

    def close(self) -> None:
        """Release the lock; remove what is left of the staging folder."""
        if self.staging.exists():
            shutil.rmtree(self.staging, ignore_errors=True)
        self._lock.release()
