"""One sweep per output directory: an exclusive lock held for the whole sweep.

The lock is ``flock(2)`` on ``DIR/.sweep.lock``, taken without waiting. The operating system
releases it when the process ends, however it ends (Ctrl-C, SIGTERM, SIGKILL, a crash), so a
killed sweep never leaves a stale lock behind; the file itself stays and only records who held
it last (pid, host, start time, command line, JSON). The worker processes do not inherit the
lock: the file is opened close-on-exec, and loky and dask start their workers with ``exec``.

A second sweep into a busy directory is refused at once (:class:`DirectoryBusyError`, naming the
holder), before it writes anything; ``shipstab boundary``, ``export``, ``plot`` and ``report``
ask :func:`running_sweep` first and refuse to read a directory whose sweep is still running.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import errno
import fcntl
import json
import os
import socket
import sys
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

__all__ = ["LOCK_NAME", "DirectoryBusyError", "Holder", "busy_message", "hold", "running_sweep"]

LOCK_NAME = ".sweep.lock"


@dataclass(frozen=True)
class Holder:
    """Who holds (or last held) a directory's lock."""

    pid: int | None
    host: str
    started: str
    command: str

    def describe(self) -> str:
        """``pid 1234 on host, started 2026-12-20 13:05:12 UTC``."""
        who = f"pid {self.pid}" if self.pid is not None else "another process"
        return f"{who} on {self.host or 'an unknown host'}, started {self.started or '?'}"


class DirectoryBusyError(Exception):
    """The output directory's lock is held by another sweep; ``holder`` says whose."""

    def __init__(self, directory: Path, holder: Holder):
        self.directory = directory
        self.holder = holder
        super().__init__(f"{directory}: a sweep is already running in this directory "
                         f"({holder.describe()}); wait for it to finish, or give another -o")


def _read_holder(fd: int) -> Holder:
    try:
        os.lseek(fd, 0, os.SEEK_SET)
        text = os.read(fd, 65536).decode("utf-8", errors="replace")
        data = json.loads(text) if text.strip() else {}
    except (OSError, ValueError):
        data = {}
    pid = data.get("pid")
    return Holder(pid if isinstance(pid, int) else None, str(data.get("host", "")),
                  str(data.get("started", "")), str(data.get("command", "")))


def _open(path: Path, create: bool) -> int:
    flags = os.O_RDWR | os.O_CLOEXEC | (os.O_CREAT if create else 0)
    return os.open(path, flags, 0o644)


@contextlib.contextmanager
def hold(directory: str | os.PathLike[str]) -> Iterator[Callable[[], Holder]]:
    """Hold ``directory``'s sweep lock for the ``with`` block.

    Yields ``claim()``: call it once the sweep has passed its checks, to record this process
    (pid, host, start time, command) in the lock file; a sweep refused for another reason
    thus leaves the file as it found it. The directory must exist. Raises
    :class:`DirectoryBusyError` at once if another process holds the lock, ``OSError`` if the
    lock file cannot be created.
    """
    path = Path(directory) / LOCK_NAME
    fd = _open(path, create=True)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                raise DirectoryBusyError(Path(directory), _read_holder(fd)) from None
            raise

        def claim() -> Holder:
            me = Holder(os.getpid(), socket.gethostname(),
                        _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M:%S UTC"),
                        " ".join(sys.argv))
            os.ftruncate(fd, 0)
            os.lseek(fd, 0, os.SEEK_SET)
            os.write(fd, (json.dumps({"pid": me.pid, "host": me.host, "started": me.started,
                                      "command": me.command}) + "\n").encode())
            return me

        yield claim
    finally:
        os.close(fd)  # releases the lock


def running_sweep(directory: str | os.PathLike[str]) -> Holder | None:
    """The holder of ``directory``'s lock if a sweep is running there now, else None (also
    when the directory or its lock file does not exist or cannot be read)."""
    path = Path(directory) / LOCK_NAME
    try:
        fd = os.open(path, os.O_RDONLY | os.O_CLOEXEC)
    except OSError:
        return None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except OSError as exc:
            if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                return _read_holder(fd)
            return None
        fcntl.flock(fd, fcntl.LOCK_UN)
        return None
    finally:
        os.close(fd)


def busy_message(directory: str | os.PathLike[str]) -> str | None:
    """The one-line refusal for a command that reads ``directory`` while its sweep is still
    running (None when it is not): the tables there are not final yet."""
    holder = running_sweep(directory)
    if holder is None:
        return None
    return (f"{directory}: its sweep is still running ({holder.describe()}); its tables are "
            "not final yet: wait for it to finish")
