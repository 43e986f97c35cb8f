"""Atomic file output: every file conegen writes (the CLI's outputs, plots, exported matrices,
the report and its cache) is written to a temporary file beside its target and renamed over
it, and a set of files (``conegen export``) to a temporary folder swapped in whole, so that an
interrupted or failed write leaves the previous file or set (or none), never a partial one.

Temporaries are hidden siblings named ``.<stem>.conegen-<pid>-<random>.tmp<suffix>``, created
exclusively (``O_EXCL``, ``O_NOFOLLOW``: a file or symlink planted at the name is never opened
or followed; another name is drawn). They are removed when the write fails, on SIGTERM (while
one is open, the main thread holds a handler that removes them and then dies of the signal as
before), and, after a SIGKILL or a crash, by the next write into the same folder: a temporary
of this pattern, owned by the user, whose process no longer exists (or is this one, without
having it open: a previous process of the same pid) is stale. A file rewritten keeps its mode
(a 0600 file stays 0600); a new file gets the usual permissions (the umask). Errors name the
user's path, never the temporary.
"""

from __future__ import annotations

import errno
import os
import re
import shutil
import signal
import stat
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

__all__ = ["atomic_folder", "atomic_path", "process_exists", "remove_stale_temporaries", "write_atomic"]

_TEMPORARY = re.compile(r"\..*\.conegen-(?P<pid>[0-9]+)-[0-9a-f]{16}\.tmp(\.[^.]*)?")
_CREATE = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0)
_ATTEMPTS = 100

#: The temporaries this process holds, by name (unique: pid and random part), as absolute paths
#: (removed by the SIGTERM handler).
_live: dict[str, Path] = {}
_handler_lock = threading.Lock()


def _temporary_name(path: Path) -> Path:
    return path.with_name(f".{path.stem}.conegen-{os.getpid()}-{os.urandom(8).hex()}.tmp{path.suffix}")


def _remove(path: Path) -> None:
    """Remove a temporary file or folder of this module (absent: nothing)."""
    try:
        info = os.lstat(path)
    except FileNotFoundError:
        return
    if stat.S_ISDIR(info.st_mode):
        shutil.rmtree(path, ignore_errors=True)
    else:
        path.unlink(missing_ok=True)


def _on_sigterm(signum, frame) -> None:
    """Remove the open temporaries, then die of the signal as without this handler."""
    for temporary in list(_live.values()):
        _remove(temporary)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    os.kill(os.getpid(), signal.SIGTERM)


def _hold(temporary: Path) -> None:
    """Register an open temporary; in the main thread, with SIGTERM at its default, install the handler."""
    _live[temporary.name] = temporary.absolute()
    if threading.current_thread() is threading.main_thread():
        with _handler_lock:
            if signal.getsignal(signal.SIGTERM) == signal.SIG_DFL:
                signal.signal(signal.SIGTERM, _on_sigterm)


def _release(temporary: Path) -> None:
    """Forget a temporary (renamed or removed); the last one in the main thread restores SIGTERM."""
    _live.pop(temporary.name, None)
    if not _live and threading.current_thread() is threading.main_thread():
        with _handler_lock:
            if signal.getsignal(signal.SIGTERM) is _on_sigterm:
                signal.signal(signal.SIGTERM, signal.SIG_DFL)


def process_exists(pid: int) -> bool:
    """Whether a process of id ``pid`` exists (another user's too)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    except (OverflowError, ValueError):  # not a pid at all
        return False
    return True


def remove_stale_temporaries(folder: str | Path) -> list[Path]:
    """Remove the stale temporaries of this module in ``folder`` (see the module docstring); those removed."""
    folder = Path(folder)
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return []
    removed = []
    for entry in entries:
        match = _TEMPORARY.fullmatch(entry.name)
        if match is None:
            continue
        path = folder / entry.name
        pid = int(match["pid"])
        if entry.name in _live or (pid != os.getpid() and process_exists(pid)):
            continue
        try:
            info = entry.stat(follow_symlinks=False)
        except OSError:
            continue
        if info.st_uid != os.getuid() or not (stat.S_ISREG(info.st_mode) or stat.S_ISDIR(info.st_mode)):
            continue
        _remove(path)
        removed.append(path)
    return removed


def _named(error: OSError, temporary: Path, path: Path) -> OSError:
    """``error`` naming the user's ``path`` instead of the temporary (an error about another file: itself)."""
    name = None if error.filename is None else os.fsdecode(error.filename)
    if name is not None and not name.startswith(str(temporary)):
        return error
    if error.errno is not None:  # a file inside a temporary folder: the same file in ``path``
        inside = (name or str(temporary))[len(str(temporary)):]
        return OSError(error.errno, error.strerror or str(error), str(path) + inside)
    text = str(error).replace(str(temporary), str(path))
    return OSError(text if str(path) in text else f"{path}: {text}")


def _reraise_named(error: OSError, temporary: Path, path: Path):
    renamed = _named(error, temporary, path)
    if renamed is error:
        raise error
    raise renamed from error


def _create(path: Path, make) -> tuple[Path, int | None]:
    """A new temporary beside ``path``, made by ``make(temporary)`` (which must fail on an existing
    name, a symlink included: another name is drawn), and what ``make`` returned."""
    for _ in range(_ATTEMPTS):
        temporary = _temporary_name(path)
        _hold(temporary)
        try:
            return temporary, make(temporary)
        except FileExistsError:
            _release(temporary)
        except OSError as error:
            _release(temporary)
            _reraise_named(error, temporary, path)
    raise FileExistsError(errno.EEXIST, f"no free temporary name after {_ATTEMPTS} attempts", str(path))


def _existing_mode(path: Path) -> int | None:
    try:
        info = os.stat(path)
    except OSError:
        return None
    return stat.S_IMODE(info.st_mode) if stat.S_ISREG(info.st_mode) else None


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A new temporary file beside ``path`` (folders made) for a writer to fill by name; renamed
    over ``path`` when the block ends normally, removed when it raises. It keeps the suffix
    (writers such as ``scipy.sparse.save_npz`` append theirs otherwise) and gets the mode of the
    file it replaces (the usual permissions for a new one); an ``OSError`` names ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_temporaries(path.parent)
    temporary, descriptor = _create(path, lambda name: os.open(name, _CREATE, 0o666))
    try:
        mode = _existing_mode(path)
        if mode is not None:  # private from the start if the target is; writable by its owner while filled
            os.fchmod(descriptor, mode | stat.S_IWUSR)
        yield temporary
        if mode is not None:
            os.fchmod(descriptor, mode)
        os.replace(temporary, path)
    except OSError as error:
        _reraise_named(error, temporary, path)
    finally:
        os.close(descriptor)
        _remove(temporary)
        _release(temporary)


def write_atomic(path: str | Path, data: bytes | str) -> Path:
    """Write ``data`` (text as UTF-8) to ``path`` atomically (``atomic_path``), never through a symlink."""
    payload = data.encode("utf-8") if isinstance(data, str) else data
    with atomic_path(path) as temporary, open(temporary, "r+b", opener=_no_follow) as handle:
        handle.write(payload)
    return Path(path)


def _no_follow(name: str, flags: int) -> int:
    return os.open(name, flags | getattr(os, "O_NOFOLLOW", 0))


# --------------------------------------------------------------------------- folders


def _exchange(first: Path, second: Path) -> bool:
    """Swap two paths in one step (Linux ``renameat2(RENAME_EXCHANGE)``); False where unsupported."""
    import ctypes

    try:
        renameat2 = ctypes.CDLL(None, use_errno=True).renameat2
    except (AttributeError, OSError):
        return False
    renameat2.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    at_cwd, rename_exchange = -100, 2
    if renameat2(at_cwd, os.fsencode(first), at_cwd, os.fsencode(second), rename_exchange) == 0:
        return True
    code = ctypes.get_errno()
    if code in (errno.EINVAL, errno.ENOSYS, errno.EOPNOTSUPP):
        return False
    raise OSError(code, os.strerror(code), str(second))


def _swap_in(temporary: Path, path: Path, held: list[Path]) -> None:
    """Put the folder ``temporary`` at ``path`` in one rename; the folders then holding the previous
    set (``temporary`` itself after an exchange) are in ``held``, for the caller to remove."""
    aside = None
    try:
        for _ in range(_ATTEMPTS):
            try:
                os.rename(temporary, path)  # path absent, or an empty folder
                return
            except OSError as error:
                if error.errno not in (errno.ENOTEMPTY, errno.EEXIST):
                    raise
            try:
                if _exchange(temporary, path):
                    return
            except FileNotFoundError:  # a concurrent writer moved it: try again
                continue
            aside = _temporary_name(path)  # no exchange on this system: the previous set aside, then the rename
            _hold(aside)
            held.append(aside)
            try:
                os.rename(path, aside)
            except FileNotFoundError:
                aside = None
        raise OSError(errno.EBUSY, "the folder kept changing (concurrent writers)", str(path))
    except BaseException:
        if aside is not None and not path.exists():  # the previous set back in place
            os.rename(aside, path)
        raise


@contextmanager
def atomic_folder(path: str | Path) -> Iterator[Path]:
    """A new, empty temporary folder beside ``path`` for a set of files; when the block ends
    normally it replaces ``path`` (absent, or a folder, whose previous content is removed) in one
    rename, so that a reader sees the previous set or the new one, never a mix; removed when the
    block raises. The folder gets the mode of the folder it replaces; an ``OSError`` names ``path``."""
    path = Path(path).absolute()
    if path.is_symlink():
        path = path.resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_temporaries(path.parent)
    temporary, _ = _create(path, lambda name: os.mkdir(name, 0o777))
    held = [temporary]
    try:
        yield temporary
        if path.is_dir():
            os.chmod(temporary, stat.S_IMODE(path.stat().st_mode))
        _swap_in(temporary, path, held)
    except OSError as error:
        _reraise_named(error, temporary, path)
    finally:
        for folder in held:  # the new set if it failed, the previous one if it replaced it; renamed: nothing
            _remove(folder)
            _release(folder)
