"""Atomic file output: every file conegen writes (the CLI's outputs, plots, exported matrices,
the report and its cache) is written to a temporary file beside its target and renamed over
it, so that an interrupted or failed write leaves the previous file (or none), never a
partial one."""

from __future__ import annotations

import os
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

__all__ = ["atomic_path", "write_atomic"]


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path beside ``path`` (folders made) for a writer to fill; renamed over
    ``path`` when the block ends normally, removed when it raises. The temporary name is the
    process's and the thread's own and keeps the suffix (writers such as
    ``scipy.sparse.save_npz`` append theirs otherwise); the file gets the usual permissions."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}-{threading.get_ident()}.tmp{path.suffix}")
    try:
        yield tmp
        tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)


def write_atomic(path: str | Path, data: bytes | str) -> Path:
    """Write ``data`` (text as UTF-8) to ``path`` atomically (``atomic_path``)."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data.encode("utf-8") if isinstance(data, str) else data)
    return Path(path)
