"""conegen.files: atomic output (real signals, modes, symlinks, stale temporaries, folders), and the
writers that use it (export, plots; the CLI and the report through write_atomic)."""

from __future__ import annotations

import errno
import os
import signal
import stat
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sps

from conegen import files
from conegen.rotor import export
from conegen.rotor.model_file import load_rotor
from conegen.plots import save_png
from conegen.rotor.system import assemble


def test_write_atomic_text_and_bytes(tmp_path):
    target = tmp_path / "a" / "b" / "out.json"
    assert files.write_atomic(target, "π\n") == target
    assert target.read_bytes() == "π\n".encode("utf-8")
    files.write_atomic(target, b"\x00\x01")
    assert target.read_bytes() == b"\x00\x01"
    plain = tmp_path / "plain"
    plain.write_bytes(b"")
    assert target.stat().st_mode == plain.stat().st_mode  # the usual permissions (umask), not 0600
    plain.unlink()
    assert sorted(p.name for p in target.parent.iterdir()) == ["out.json"]


def test_failed_write_keeps_the_previous_file_and_no_temporary(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("previous")
    with pytest.raises(RuntimeError, match="interrupted"):
        with files.atomic_path(target) as tmp:
            tmp.write_text("partial")
            raise RuntimeError("interrupted")
    assert target.read_text() == "previous"
    assert [p.name for p in tmp_path.iterdir()] == ["out.txt"]


def test_temporary_keeps_the_suffix(tmp_path):
    """save_npz appends .npz to a name without it: the temporary must end in .npz."""
    target = tmp_path / "M.npz"
    with files.atomic_path(target) as tmp:
        assert tmp.suffix == ".npz" and tmp.parent == tmp_path and tmp != target
        sps.save_npz(tmp, sps.eye(3, format="csr"))
    assert (sps.load_npz(target) != sps.eye(3)).nnz == 0
    assert [p.name for p in tmp_path.iterdir()] == ["M.npz"]


def test_export_interrupted_leaves_previous_files(tmp_path, monkeypatch):
    """A failing matrix writer (disk full, interrupt) leaves the previous export's file whole."""
    system = assemble(load_rotor(Path(__file__).resolve().parents[2] / "examples" / "pinned_shaft.toml"))
    export.export_matrices(system, tmp_path, format="npz")
    before = (tmp_path / "M.npz").read_bytes()

    def broken(path, matrix, compressed=True):
        Path(path).write_bytes(b"partial")
        raise OSError("no space left on device")

    monkeypatch.setattr(export.sps, "save_npz", broken)
    with pytest.raises(OSError, match="no space"):
        export.export_matrices(system, tmp_path, format="npz")
    assert (tmp_path / "M.npz").read_bytes() == before
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]
    np.testing.assert_array_equal(sps.load_npz(tmp_path / "M.npz").toarray(),
                                  export.system_matrices(system)["M"].toarray())


def test_save_png_interrupted_leaves_previous_file(tmp_path):
    class Interrupted:
        def savefig(self, path, format, dpi):
            Path(path).write_bytes(b"\x89PNG partial")
            raise KeyboardInterrupt

    class Whole:
        def savefig(self, path, format, dpi):
            assert format == "png" and Path(path).suffix == ".png"
            Path(path).write_bytes(b"\x89PNG whole")

    target = tmp_path / "campbell.png"
    assert save_png(Whole(), target) == target
    with pytest.raises(KeyboardInterrupt):
        save_png(Interrupted(), target)
    assert target.read_bytes() == b"\x89PNG whole"
    assert [p.name for p in tmp_path.iterdir()] == ["campbell.png"]


def test_concurrent_writers_of_one_target(tmp_path):
    """Threads writing the same file each use their own temporary: the result is one whole
    version, no temporaries left."""
    target = tmp_path / "shared.txt"
    versions = [f"version {i}\n" * 2000 for i in range(8)]
    with ThreadPoolExecutor(4) as pool:
        list(pool.map(lambda text: files.write_atomic(target, text), versions))
    assert target.read_text() in versions
    assert [p.name for p in tmp_path.iterdir()] == ["shared.txt"]


# --------------------------------------------------------------------------- signals, stale temporaries

#: A writer in its own process: fills a temporary of TARGET (an argument), says "ready", then waits to be killed.
SLOW_WRITER = """
import sys, time
from conegen import files
with files.atomic_path(sys.argv[1]) as tmp:
    tmp.write_text("partial")
    print("ready", flush=True)
    time.sleep(60)
"""


def start_writer(script: str, *args: str) -> subprocess.Popen:
    """``script`` in a new Python process, returned once it prints "ready" (its temporary exists)."""
    process = subprocess.Popen([sys.executable, "-c", script, *args], stdout=subprocess.PIPE, text=True)
    assert process.stdout.readline() == "ready\n"
    return process


def hidden(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


def test_sigterm_removes_the_temporary_and_dies_of_the_signal(tmp_path):
    target = tmp_path / "out.json"
    target.write_text("previous")
    writer = start_writer(SLOW_WRITER, str(target))
    assert len(hidden(tmp_path)) == 1
    writer.send_signal(signal.SIGTERM)
    assert writer.wait(timeout=30) == -signal.SIGTERM
    assert [p.name for p in tmp_path.iterdir()] == ["out.json"] and target.read_text() == "previous"


def test_after_sigkill_the_next_write_removes_the_stale_temporary(tmp_path):
    """SIGKILL cannot be handled: the temporary stays; the next write into the folder, in another
    process, removes it (its process is gone), but neither the temporary of a live writer nor a
    hidden file that is not conegen's."""
    target = tmp_path / "out.json"
    killed = start_writer(SLOW_WRITER, str(target))
    killed.kill()
    assert killed.wait(timeout=30) == -signal.SIGKILL
    (stale,) = hidden(tmp_path)
    (tmp_path / ".notes.tmp").write_text("the user's")
    alive = start_writer(SLOW_WRITER, str(tmp_path / "other.json"))
    try:
        (live,) = set(hidden(tmp_path)) - {stale, ".notes.tmp"}
        second_run = "import sys; from conegen import files; files.write_atomic(sys.argv[1], 'x')"
        subprocess.run([sys.executable, "-c", second_run, str(target)], check=True)
        assert hidden(tmp_path) == sorted([live, ".notes.tmp"]) and target.read_text() == "x"
    finally:
        alive.kill()
        alive.wait(timeout=30)


def test_a_stale_temporary_of_this_pid_goes_an_open_one_stays(tmp_path, monkeypatch):
    """A temporary named with this process's pid that it does not hold is a previous process's (pids
    repeat, e.g. in containers): removed. One this process holds stays, however its path is spelled."""
    stale = tmp_path / f".old.conegen-{os.getpid()}-{'a' * 16}.tmp.json"
    stale.write_text("left by a killed process of the same pid")
    monkeypatch.chdir(tmp_path)
    with files.atomic_path("relative.json") as tmp:
        tmp.write_text("open")
        files.write_atomic(tmp_path / "absolute.json", "x")
        assert not stale.exists() and (tmp_path / tmp).read_text() == "open"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["absolute.json", "relative.json"]


def test_sigterm_handler_only_while_a_temporary_is_open(tmp_path):
    """The handler is installed for the write and the default restored after; a handler of the
    program's own is left alone (and a temporary then is removed by the exception it raises)."""
    assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL
    with files.atomic_path(tmp_path / "a.txt") as tmp:
        assert signal.getsignal(signal.SIGTERM) != signal.SIG_DFL
        tmp.write_text("a")
    assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL

    def own(signum, frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, own)
    try:
        with pytest.raises(KeyboardInterrupt), files.atomic_path(tmp_path / "b.txt") as tmp:
            assert signal.getsignal(signal.SIGTERM) is own
            tmp.write_text("b")
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(5)
        assert signal.getsignal(signal.SIGTERM) is own
    finally:
        signal.signal(signal.SIGTERM, previous)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]


# --------------------------------------------------------------------------- modes, symlinks, errors

@pytest.mark.parametrize("mode", [0o600, 0o640, 0o444])
def test_a_rewritten_file_keeps_its_mode(tmp_path, mode):
    target = tmp_path / "secret.json"
    target.write_text("previous")
    target.chmod(mode)
    files.write_atomic(target, "new")
    assert stat.S_IMODE(target.stat().st_mode) == mode and target.read_text() == "new"
    with files.atomic_path(target) as tmp:  # a writer opening the temporary by name
        tmp.write_bytes(b"again")
    assert stat.S_IMODE(target.stat().st_mode) == mode and target.read_bytes() == b"again"


def test_a_symlink_planted_at_the_temporary_name_is_not_followed(tmp_path, monkeypatch):
    """A symlink where the temporary would go (the former fixed name, and the first name drawn)
    is never opened: the write goes to a new name, the symlink's target is untouched."""
    victim = tmp_path / "victim"
    victim.write_text("untouched")
    folder = tmp_path / "out"
    folder.mkdir()
    target = folder / "out.json"
    former = folder / f".out.{os.getpid()}-{threading.get_ident()}.tmp.json"
    planted = folder / f".out.conegen-{os.getpid()}-{'0' * 16}.tmp.json"
    for link in (former, planted):
        link.symlink_to(victim)
    names = iter([planted, folder / f".out.conegen-{os.getpid()}-{'1' * 16}.tmp.json"])
    monkeypatch.setattr(files, "_temporary_name", lambda path: next(names), raising=False)
    files.write_atomic(target, "written")
    assert target.read_text() == "written" and not target.is_symlink()
    assert victim.read_text() == "untouched"
    assert sorted(p.name for p in folder.iterdir()) == sorted(["out.json", former.name, planted.name])


def test_write_errors_name_the_users_path(tmp_path):
    target = tmp_path / "out.json"
    target.mkdir()  # a folder where the file goes: the rename fails
    (target / "inside").write_text("")
    with pytest.raises(OSError) as error:
        files.write_atomic(target, "x")
    assert str(target) in str(error.value) and ".tmp" not in str(error.value)
    full = tmp_path / "full.bin"
    with pytest.raises(OSError) as error:
        with files.atomic_path(full) as tmp:
            raise OSError(errno.ENOSPC, "No space left on device", str(tmp))
    assert error.value.errno == errno.ENOSPC and error.value.filename == str(full)
    assert ".tmp" not in str(error.value)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]


# --------------------------------------------------------------------------- folders

def test_atomic_folder_replaces_a_set_whole(tmp_path):
    out = tmp_path / "set"
    for version in ("first", "second"):
        with files.atomic_folder(out) as folder:
            assert folder.parent == tmp_path and not list(folder.iterdir())
            (folder / "a").write_text(version)
            (folder / version).write_text("")
        assert sorted(p.name for p in out.iterdir()) == sorted(["a", version]) and (out / "a").read_text() == version
    assert [p.name for p in tmp_path.iterdir()] == ["set"]


def test_atomic_folder_without_an_exchange_rename(tmp_path, monkeypatch):
    """Where the system cannot swap two folders in one step, the previous set is moved aside, the
    new one renamed in, the previous removed; a failing rename puts the previous set back."""
    monkeypatch.setattr(files, "_exchange", lambda first, second: False)
    out = tmp_path / "set"
    for version in ("first", "second"):
        with files.atomic_folder(out) as folder:
            (folder / "a").write_text(version)
    assert (out / "a").read_text() == "second" and [p.name for p in tmp_path.iterdir()] == ["set"]
    rename, failed = os.rename, []

    def failing_rename_in(source, target):  # the new set's rename, once the previous one is aside
        if Path(target) == out and not out.exists() and not failed:
            failed.append(source)
            raise OSError(errno.EIO, "Input/output error", str(source))
        rename(source, target)

    monkeypatch.setattr(os, "rename", failing_rename_in)
    with pytest.raises(OSError, match="Input/output error") as error:
        with files.atomic_folder(out) as folder:
            (folder / "a").write_text("third")
    assert Path(failed[0]).name.startswith(".set.conegen-") and ".tmp" not in str(error.value)
    assert (out / "a").read_text() == "second" and [p.name for p in tmp_path.iterdir()] == ["set"]
