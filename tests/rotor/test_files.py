"""conegen.files: atomic output, and the writers that use it (export, plots; the CLI and the report through write_atomic)."""

from __future__ import annotations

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
