"""Atomic writing of generated/: the whole folder is replaced in one step, or not at all.

Every file is written into a staging folder beside the target, which is then
exchanged with the target in one ``renameat2(RENAME_EXCHANGE)`` call (Linux), or,
where that call is missing, renamed in two steps that ``recover`` undoes after an
interruption. An interrupted run leaves the previous folder intact.
``differences`` compares two folders (``python -m derive check``).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import errno
import filecmp
import os
import shutil
import tempfile
from pathlib import Path


def _exchange(a: Path, b: Path) -> bool:
    """Atomically swap two paths (Linux renameat2). False where unsupported."""
    libc_name = ctypes.util.find_library("c")
    if libc_name is None:
        return False
    libc = ctypes.CDLL(libc_name, use_errno=True)
    if not hasattr(libc, "renameat2"):
        return False
    at_fdcwd, rename_exchange = -100, 2
    result = libc.renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange)
    if result == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP):
        return False
    raise OSError(err, os.strerror(err), str(a))


def recover(target: Path) -> None:
    """Undo an interrupted two-step swap: restore the previous folder if target is gone."""
    previous = sorted(target.parent.glob(f"{target.name}.previous-*"))
    if not target.exists() and previous:
        previous[-1].rename(target)
    for leftover in [*target.parent.glob(f"{target.name}.staging-*"),
                     *target.parent.glob(f"{target.name}.previous-*")]:
        shutil.rmtree(leftover, ignore_errors=True)


def write_tree(files: dict[str, bytes], target: Path) -> None:
    """Replace the folder ``target`` by exactly ``files``, atomically."""
    target = target.resolve()
    recover(target)
    staging = Path(tempfile.mkdtemp(prefix=f"{target.name}.staging-", dir=target.parent))
    try:
        for name, data in sorted(files.items()):
            path = staging / name
            with open(path, "wb") as handle:
                handle.write(data)
                handle.flush()
                os.fsync(handle.fileno())
        if not target.exists():
            staging.rename(target)
            return
        if _exchange(staging, target):
            shutil.rmtree(staging)
            return
        previous = target.with_name(f"{target.name}.previous-{os.getpid()}")
        target.rename(previous)
        staging.rename(target)
        shutil.rmtree(previous)
    finally:
        if staging.exists():
            shutil.rmtree(staging, ignore_errors=True)


def differences(left: Path, right: Path) -> list[str]:
    """Names of files that differ, or exist in only one of two folders."""
    names = sorted({p.name for p in left.iterdir() if p.is_file()} |
                   {p.name for p in right.iterdir() if p.is_file()})
    return [n for n in names
            if not ((left / n).is_file() and (right / n).is_file()
                    and filecmp.cmp(left / n, right / n, shallow=False))]


__all__ = ["differences", "recover", "write_tree"]
