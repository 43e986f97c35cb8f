"""``conegen export`` (conegen.rotor.export and the CLI's command): the folder is one whole set,
whatever interrupts or races the export; the speed of the bearings; every file documented."""

from __future__ import annotations

import csv
import re
import signal
import subprocess
import sys
import threading
from pathlib import Path

import pytest
import scipy.sparse as sps

from conegen.cli import main
from conegen.rotor import export
from conegen.rotor.model_file import load_rotor
from conegen.rotor.system import assemble
from conegen.units import RPM

ROOT = Path(__file__).resolve().parents[2]
PINNED = ROOT / "examples" / "pinned_shaft.toml"
OVERHUNG = ROOT / "examples" / "overhung_tapered.toml"


@pytest.fixture(scope="module")
def systems():
    return {"pinned": assemble(load_rotor(PINNED)), "overhung": assemble(load_rotor(OVERHUNG))}


def contents(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def model_of(folder: Path, systems) -> str:
    """The model whose every matrix the folder holds (fails on a mixed set)."""
    with (folder / "dofs.csv").open(newline="") as handle:
        n = len(list(csv.DictReader(handle)))
    (name,) = [key for key, system in systems.items() if system.n_dofs == n]
    for matrix, expected in export.system_matrices(systems[name]).items():
        read = sps.load_npz(folder / f"{matrix}.npz")
        assert read.shape == expected.shape and (read != expected).nnz == 0, (name, matrix)
    return name


def test_export_at_a_speed(tmp_path, systems, capsys):
    """--speed evaluates the tabulated bearing (overhung_tapered's left one) at that speed in C and K."""
    system = systems["overhung"]
    assert main(["export", str(OVERHUNG), "--out", str(tmp_path / "fast"), "--speed", "6000"]) == 0
    assert "at 6000 rev/min" in capsys.readouterr().out
    Kb, Cb = system.bearing_matrices(6000 * RPM)
    at_rest = export.system_matrices(system)
    for name, expected in (("K", system.KE + Kb), ("C", Cb + system.Dv)):
        read = sps.load_npz(tmp_path / "fast" / f"{name}.npz")
        assert abs(read - expected).max() == 0 and abs(read - at_rest[name]).max() > 0, name


def test_an_interrupted_export_leaves_the_previous_set_whole(tmp_path, systems, monkeypatch):
    out = tmp_path / "out"
    export.export_matrices(systems["pinned"], out)
    before = contents(out)
    written = []

    def failing_third(path, matrix, compressed=True):
        if len(written) == 2:
            raise OSError(28, "No space left on device", str(path))
        written.append(path)
        save(path, matrix, compressed=compressed)

    save = sps.save_npz
    monkeypatch.setattr(export.sps, "save_npz", failing_third)
    with pytest.raises(OSError, match="No space left") as error:
        export.export_matrices(systems["overhung"], out)
    assert ".tmp" not in str(error.value) and str(out) in str(error.value)
    assert contents(out) == before
    assert [p.name for p in tmp_path.iterdir()] == ["out"]


#: An export of overhung_tapered into ARGV[1] in its own process that stops after two matrices,
#: says "ready" and waits to be killed.
STALLED_EXPORT = f"""
import sys, time
import scipy.sparse as sps
from conegen.rotor import export
from conegen.rotor.model_file import load_rotor
from conegen.rotor.system import assemble
save, count = sps.save_npz, []
def stalling(path, matrix, compressed=True):
    save(path, matrix, compressed=compressed)
    count.append(path)
    if len(count) == 2:
        print("ready", flush=True)
        time.sleep(60)
export.sps.save_npz = stalling
export.export_matrices(assemble(load_rotor({str(OVERHUNG)!r})), sys.argv[1])
"""


def stalled_export(out: Path) -> subprocess.Popen:
    process = subprocess.Popen([sys.executable, "-c", STALLED_EXPORT, str(out)], stdout=subprocess.PIPE, text=True)
    assert process.stdout.readline() == "ready\n"
    return process


def test_sigterm_during_an_export(tmp_path, systems):
    out = tmp_path / "out"
    export.export_matrices(systems["pinned"], out)
    before = contents(out)
    process = stalled_export(out)
    assert len([p for p in tmp_path.iterdir() if p.name.startswith(".")]) == 1  # the set being written
    process.send_signal(signal.SIGTERM)
    assert process.wait(timeout=60) == -signal.SIGTERM
    assert contents(out) == before and [p.name for p in tmp_path.iterdir()] == ["out"]


def test_after_sigkill_during_an_export_the_next_one_cleans_up(tmp_path, systems):
    out = tmp_path / "out"
    export.export_matrices(systems["pinned"], out)
    before = contents(out)
    process = stalled_export(out)
    process.kill()
    assert process.wait(timeout=60) == -signal.SIGKILL
    assert contents(out) == before and len(list(tmp_path.iterdir())) == 2  # the set and the killed one's folder
    export.export_matrices(systems["overhung"], out)
    assert [p.name for p in tmp_path.iterdir()] == ["out"] and model_of(out, systems) == "overhung"


def test_concurrent_exports_leave_one_whole_set(tmp_path, systems, monkeypatch):
    """Two exports into one folder, interleaved: the first pauses after its first matrix (M) while the
    second runs whole, then finishes. The folder holds one model's whole set (the last to finish)."""
    out, save = tmp_path / "out", sps.save_npz
    first_paused, second_done, first_saves = threading.Event(), threading.Event(), []

    def interleaved(path, matrix, compressed=True):
        if threading.current_thread().name == "first" and first_saves:  # M written, before C
            first_paused.set()
            assert second_done.wait(timeout=60)
        save(path, matrix, compressed=compressed)
        if threading.current_thread().name == "first":
            first_saves.append(path)

    monkeypatch.setattr(export.sps, "save_npz", interleaved)
    first = threading.Thread(target=export.export_matrices, args=(systems["pinned"], out), name="first")
    first.start()
    assert first_paused.wait(timeout=60)
    export.export_matrices(systems["overhung"], out)
    second_done.set()
    first.join(timeout=60)
    assert model_of(out, systems) == "pinned"
    assert [p.name for p in tmp_path.iterdir()] == ["out"]
    assert sorted(p.name for p in out.iterdir()) == sorted(
        [f"{name}.npz" for name in ("M", "C", "K", "G", "KC", "KA")] + ["dofs.csv", "free.csv"])


def test_a_new_format_replaces_the_whole_set(tmp_path, systems):
    """An npz export replaced by an mtx one: only the mtx set remains (with a hidden temporary of the
    former per-file writer, which is an export's own and goes with the set)."""
    out = tmp_path / "out"
    export.export_matrices(systems["pinned"], out)
    (out / ".M.4242-1234.tmp.npz").write_bytes(b"partial")
    export.export_matrices(systems["pinned"], out, format="mtx")
    assert {p.suffix for p in out.iterdir()} == {".mtx", ".csv"}


def test_empty_out_is_an_error(tmp_path, monkeypatch, capsys, systems):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exit_:
        main(["export", str(PINNED), "--out", ""])
    assert exit_.value.code == 2
    assert capsys.readouterr().err == "conegen export: argument --out: an empty folder name\n"
    with pytest.raises(ValueError, match="empty name"):
        export.export_matrices(systems["pinned"], "")
    assert not list(tmp_path.iterdir())


def test_a_folder_that_is_not_an_export_is_refused(tmp_path, monkeypatch, systems):
    """export replaces its folder whole: never one with other files, nor the current folder."""
    (tmp_path / "notes.txt").write_text("the user's")
    with pytest.raises(ValueError, match=r"holds files that are not an export's \(notes.txt\)"):
        export.export_matrices(systems["pinned"], tmp_path)
    assert [p.name for p in tmp_path.iterdir()] == ["notes.txt"]
    out = tmp_path / "out"
    export.export_matrices(systems["pinned"], out)
    monkeypatch.chdir(out)
    with pytest.raises(ValueError, match="the current folder"):
        export.export_matrices(systems["pinned"], ".")
    (tmp_path / "file").write_text("")
    with pytest.raises(ValueError, match="not a folder"):
        export.export_matrices(systems["pinned"], tmp_path / "file")


def test_the_help_and_the_readme_name_every_file_written(tmp_path, capsys):
    """Every file an export can write (a hysteretic model's too, both formats) is in
    ``conegen export --help`` and on the README's export line; --speed's help says what it sets."""
    hysteretic = tmp_path / "hysteretic.toml"
    hysteretic.write_text(OVERHUNG.read_text().replace("eta_h = 0.0", "eta_h = 0.002"))
    written = set()
    for fmt in export.FORMATS:
        paths = export.export_matrices(assemble(load_rotor(hysteretic)), tmp_path / fmt, format=fmt)
        assert sorted(p.name for p in paths) == sorted(p.name for p in (tmp_path / fmt).iterdir())
        written |= {p.name.replace(f".{fmt}", ".<format>") for p in paths}
    assert {"CH.<format>", "KCH.<format>"} < written
    with pytest.raises(SystemExit):
        main(["export", "--help"])
    listed = re.findall(r"^  (\S+\.(?:<format>|csv)) ", capsys.readouterr().out, flags=re.MULTILINE)
    assert sorted(listed) == sorted(written)
    with pytest.raises(SystemExit):
        main(["export", "--help"])
    speed_help = " ".join(capsys.readouterr().out.split("--speed RPM", 2)[2].split())
    assert "damping and stiffness" in speed_help and "(default 0)" in speed_help
    (line,) = [text for text in (ROOT / "README.md").read_text().split("\n\n") if "`export` writes" in text]
    for name in written:
        assert name.split(".")[0] in re.findall(r"\w+", line), name
    assert "--speed" in line and "free.csv" in line
    assert len(written) == 10
