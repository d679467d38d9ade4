"""Atomic writes: a temp file in the same folder, then ``os.replace``.

A crash never leaves half a file where the user expects a whole one.

The file gets the permissions an ordinary ``open(path, "w")`` would give it: those of the file
it replaces, else ``0o666`` less the process's umask (``0o644`` under the usual ``022``). The temp
file is made with ``os.open(..., 0o666)`` so that the system applies the umask itself (no reading
of it: ``os.umask`` can only be read by setting it, which would race with other threads); a
``tempfile.mkstemp`` file is always ``0o600``, and so was every file comcore wrote until this was
noticed — solutions, missions, figures and campaign results others on the machine could not read.

A place that cannot be written (a folder that cannot be made, no permission, a full disk) is an
:class:`~comcore.errors.OutputError` naming it, which the command line reports in one line.
"""

from __future__ import annotations

import os
import secrets
import stat
from pathlib import Path

from comcore.errors import OutputError

__all__ = ["write_text_atomic", "write_bytes_atomic", "make_folder"]

_TRIES = 100  # temp names tried before giving up (each a fresh random one: a clash is ~2**-32)


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` so that readers see the old file or the new one, never a part."""
    target = Path(path)
    make_folder(target.parent)
    try:
        fd, tmp = _temp_beside(target)
    except OSError as exc:
        raise _unwritable(target, exc) from exc
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException as exc:
        tmp.unlink(missing_ok=True)
        if isinstance(exc, OSError):
            raise _unwritable(target, exc) from exc
        raise


def write_text_atomic(path: str | os.PathLike[str], text: str) -> None:
    """:func:`write_bytes_atomic` for UTF-8 text."""
    write_bytes_atomic(path, text.encode("utf-8"))


def make_folder(folder: str | os.PathLike[str]) -> None:
    """Make ``folder`` and its parents if they are not there (an :class:`OutputError` if it cannot be)."""
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError) as exc:
        blocker = next((p for p in (folder, *folder.parents) if p.exists() and not p.is_dir()), folder)
        raise OutputError(str(blocker), None, "is a file where a folder is needed") from exc
    except OSError as exc:
        raise _unwritable(folder, exc) from exc


def _unwritable(place: Path, exc: OSError) -> OutputError:
    return OutputError(str(place), None, f"cannot be written: {exc.strerror or exc}")


def _temp_beside(target: Path) -> tuple[int, Path]:
    """A new file next to ``target``, open for writing, with the permissions ``target`` will keep."""
    try:
        kept = stat.S_IMODE(os.stat(target).st_mode)
    except FileNotFoundError:
        kept = None
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    for _ in range(_TRIES):
        tmp = target.parent / f".{target.name}.{secrets.token_hex(4)}.tmp"
        try:
            fd = os.open(tmp, flags, 0o666)  # (less the umask: the system applies it)
        except FileExistsError:
            continue
        if kept is not None:
            try:
                os.chmod(tmp, kept)
            except BaseException:
                os.close(fd)
                tmp.unlink(missing_ok=True)
                raise
        return fd, tmp
    raise FileExistsError(f"{target.parent}: no free temporary name for {target.name} in {_TRIES} tries")
