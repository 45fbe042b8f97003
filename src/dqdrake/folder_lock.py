"""A folder written by one command at a time: an advisory lock on a file beside it.

``FolderLock(path)`` takes an exclusive ``flock`` on ``.<name>.lock`` in the folder's parent
and writes the holder's pid into it; a second command on the same folder is refused at once,
naming that pid. The lock is released (and its file removed) by :meth:`release`, and by the
operating system if the holder dies.
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path

from dqdrake.config import ConfigError


class FolderLock:
    """Hold ``path`` (a folder, existing or not) for this process; ``where`` names it in
    errors (e.g. ``--out results/x``). Usable as a context manager."""

    def __init__(self, path: Path, where: str | None = None) -> None:
        self.path = Path(os.path.abspath(path))
        self.where = where or str(path)
        self.lock_path = self.path.parent / f".{self.path.name}.lock"
        self._fd: int | None = None

    def __enter__(self) -> FolderLock:
        self.acquire()
        return self

    def __exit__(self, *exc) -> None:
        self.release()

    def acquire(self) -> None:
        """Take the lock, or raise ConfigError naming the pid of the process that holds it."""
        try:
            self.lock_path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise ConfigError(
                f"{self.where}: cannot create {self.lock_path.parent}: {error.strerror}"
            ) from None
        while True:
            try:
                fd = os.open(self.lock_path, os.O_RDWR | os.O_CREAT, 0o644)
            except OSError as error:
                raise ConfigError(
                    f"{self.where}: cannot lock {self.lock_path}: {error.strerror}"
                ) from None
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
                os.close(fd)
                raise ConfigError(
                    f"{self.where} is being written by another command (pid {holder}); "
                    "wait for it or choose another --out"
                ) from None
            # The lock file may have been removed by its last holder after we opened it.
            try:
                if os.stat(self.lock_path).st_ino == os.fstat(fd).st_ino:
                    break
            except FileNotFoundError:
                pass
            os.close(fd)
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        self._fd = fd

    def release(self) -> None:
        if self._fd is not None:
            self.lock_path.unlink(missing_ok=True)
            os.close(self._fd)
            self._fd = None
