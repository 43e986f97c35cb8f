"""The generated C and the backend that builds and loads it (conegen.element.c_backend).

Strict compilation and a sanitized, valgrind-checked driver; then the backend
under faults: a damaged or unusable cache, broken, hanging or lying compilers,
threads and processes racing on an empty cache, stale build folders, the
fallback warning. Every backend scenario runs in a subprocess with its own
CONEGEN_CACHE (a crash cannot take pytest down) and is judged by its exit code,
its stdout (one JSON outcome per line, see PRELUDE) and its stderr.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import random
import shlex
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
GENERATED = ROOT / "generated"
DRIVER = ROOT / "tests" / "c" / "driver.c"
STRICT = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic")


def compiler() -> str:
    cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
    if not cc or not shutil.which(cc):
        pytest.fail("no C compiler (set CC): the C backend cannot be checked")
    return cc


def run(command, **kwargs):
    result = subprocess.run(command, capture_output=True, text=True, timeout=240, **kwargs)
    return result


def build(tmp_path: Path, name: str, *flags: str) -> Path:
    target = tmp_path / name
    result = run([compiler(), *STRICT, *flags, f"-I{GENERATED}", str(DRIVER),
                  str(GENERATED / "kernels.c"), "-o", str(target), "-lm"])
    assert result.returncode == 0, result.stderr
    return target


def test_kernels_compile_strictly(tmp_path):
    for flags in ((), ("-O2",)):
        result = run([compiler(), *STRICT, *flags, "-c", str(GENERATED / "kernels.c"),
                      "-o", str(tmp_path / "kernels.o")])
        assert result.returncode == 0 and not result.stderr.strip(), result.stderr


def test_header_is_self_contained(tmp_path):
    source = tmp_path / "header.c"
    source.write_text('#include "kernels.h"\nint main(void) { return 0; }\n')
    result = run([compiler(), *STRICT, f"-I{GENERATED}", "-c", str(source), "-o",
                  str(tmp_path / "header.o")])
    assert result.returncode == 0, result.stderr


def test_driver_under_address_and_undefined_sanitizers(tmp_path):
    binary = build(tmp_path, "driver_asan", "-g", "-O1", "-fsanitize=address,undefined",
                   "-fno-omit-frame-pointer", "-fno-sanitize-recover=all")
    env = {**os.environ, "ASAN_OPTIONS": "detect_leaks=1:abort_on_error=0",
           "UBSAN_OPTIONS": "print_stacktrace=1:halt_on_error=1"}
    result = run([str(binary)], env=env)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "driver ok"
    assert "runtime error" not in result.stderr and "Sanitizer" not in result.stderr, result.stderr


def test_driver_under_valgrind(tmp_path):
    valgrind = shutil.which("valgrind")
    if valgrind is None:
        if os.environ.get("CI"):
            pytest.fail("valgrind is required on CI")
        pytest.skip("valgrind not installed")
    binary = build(tmp_path, "driver_plain", "-g", "-O0")
    result = run([valgrind, "--error-exitcode=1", "--leak-check=full", "--quiet", str(binary)])
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "driver ok"


# --------------------------------------------------------------------------- backend scenarios

#: Run first in every scenario: ``report(*backends)`` prints one JSON outcome per backend.
PRELUDE = '''
import json, sys, warnings
import numpy as np
import conegen
from conegen import Cone, Material, element_matrices
from conegen.element import c_backend

CONES = Cone([0.0, 0.01], [0.03, 0.03], [0.01, 0.0], [0.02, 0.0], [0.1, 0.2])
MATERIAL = Material(2.1e11, 8.1e10, 7850.0, 0.8)
ARGS = (CONES, MATERIAL, 1e3, (1e-4, 0.0, 0.0, 2e-4))
REFERENCE = element_matrices(*ARGS, backend="numpy")


def agree(result):
    assert set(result) == set(REFERENCE), sorted(result)
    for name, expected in REFERENCE.items():
        assert np.abs(result[name] - expected).max() <= 1e-12 * np.abs(expected).max(), name


def outcome(backend, calls=2):
    """["c", ""], ["numpy", the one warning] or ["unavailable", the error]; results checked."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            results = [element_matrices(*ARGS, backend=backend) for _ in range(calls)]
        except c_backend.BackendUnavailable as error:
            assert isinstance(error, RuntimeError) and not caught, [str(w.message) for w in caught]
            return ["unavailable", str(error)]
    assert len(caught) <= 1 and all(w.category is RuntimeWarning for w in caught), [
        str(w.message) for w in caught]
    for result in results:
        agree(result)
    return ["numpy", str(caught[0].message)] if caught else ["c", ""]


def report(*backends):
    for backend in backends:
        print(json.dumps(outcome(backend)))
'''


def scenario_command(cache: Path, code: str, env=None, prefix=()):
    environment = {**os.environ, "CONEGEN_CACHE": str(cache), **(env or {})}
    return [*prefix, sys.executable, "-c", PRELUDE + textwrap.dedent(code)], environment


def scenario(cache: Path, code: str, *, env=None, prefix=(), cwd=None):
    command, environment = scenario_command(cache, code, env, prefix)
    return run(command, env=environment, cwd=cwd)


def outcomes(result) -> list:
    """The JSON lines of a scenario that exited cleanly: exit 0 and nothing on stderr."""
    assert result.returncode == 0 and result.stderr == "", (result.returncode, result.stdout, result.stderr)
    return [json.loads(line) for line in result.stdout.splitlines()]


def script(path: Path, body: str) -> Path:
    """An executable shell script (a fake or wrapped compiler)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("#!/bin/sh\n" + textwrap.dedent(body))
    path.chmod(0o755)
    return path


def real_cc() -> str:
    return shlex.quote(compiler())


def lines(log: Path) -> int:
    return len(log.read_text().splitlines()) if log.exists() else 0


def published(cache: Path, others=()) -> Path:
    """The cache's one entry, consistent with its manifest; nothing else but ``others``."""
    items = sorted(p for p in cache.iterdir() if p.name not in others)
    assert len(items) == 1 and items[0].is_dir(), items
    entry = items[0]
    manifest = json.loads((entry / "manifest.json").read_text())
    data = (entry / manifest["library"]).read_bytes()
    assert manifest["key"] == entry.name
    assert len(data) == manifest["size"] and hashlib.sha256(data).hexdigest() == manifest["sha256"]
    return entry


def nothing_left(cache: Path) -> bool:
    return not cache.exists() or list(cache.iterdir()) == []


def unavailable_here(reason: str):
    """Skip visibly, but fail on CI (CI set): the mechanism must work on a fresh machine."""
    if os.environ.get("CI"):
        pytest.fail(f"{reason} (required when CI is set)")
    pytest.skip(reason)


def shared_library(tmp_path: Path, name: str, source: str) -> bytes:
    folder = tmp_path / name
    folder.mkdir()
    shutil.copy(GENERATED / "kernels.h", folder)
    (folder / "source.c").write_text(source)
    result = run([compiler(), "-std=c99", "-O2", "-fPIC", "-shared", "source.c", "-o", "lib.so"], cwd=folder)
    assert result.returncode == 0, result.stderr
    return (folder / "lib.so").read_bytes()


PI = "3.1415926535897932"
#: pi off by 7e-12 relative: the probe's 1e-12 must see it.
WRONG_PI = "3.1415926536"


def foreign_library(tmp_path: Path) -> bytes:
    """A valid shared object without the kernels."""
    return shared_library(tmp_path, "foreign", "int x;\n")


def wrong_library(tmp_path: Path) -> bytes:
    """The kernels with every number slightly wrong."""
    source = (GENERATED / "kernels.c").read_text()
    assert PI in source
    return shared_library(tmp_path, "wrong", source.replace(PI, WRONG_PI))


@pytest.fixture(scope="module")
def pristine(tmp_path_factory) -> Path:
    """A cache built once by the default compiler; tests copy it."""
    cache = tmp_path_factory.mktemp("pristine") / "cache"
    assert outcomes(scenario(cache, 'report("c")')) == [["c", ""]]
    published(cache)
    return cache


@pytest.fixture
def cache(tmp_path, pristine) -> Path:
    copy = tmp_path / "cache"
    shutil.copytree(pristine, copy)
    return copy


def damage(entry: Path, how: str, tmp_path: Path) -> None:
    manifest_path = entry / "manifest.json"
    manifest = json.loads(manifest_path.read_text())
    library = entry / manifest["library"]
    data = library.read_bytes()
    replacement = {
        "truncated": lambda: data[: len(data) // 2],
        "empty": lambda: b"",
        "random": lambda: random.Random(1).randbytes(len(data)),
        "foreign": lambda: foreign_library(tmp_path),
        "random_with_manifest": lambda: random.Random(2).randbytes(len(data)),
        "foreign_with_manifest": lambda: foreign_library(tmp_path),
        "wrong_numbers_with_manifest": lambda: wrong_library(tmp_path),
    }
    if how in replacement:
        new = replacement[how]()
        library.write_bytes(new)
        if how.endswith("_with_manifest"):  # a consistent entry whose library is still bad
            manifest.update(size=len(new), sha256=hashlib.sha256(new).hexdigest())
            manifest_path.write_text(json.dumps(manifest))
    elif how == "no_library":
        library.unlink()
    elif how == "no_manifest":
        manifest_path.unlink()
    elif how == "bad_manifest":
        manifest_path.write_text("{")
    elif how == "entry_is_a_file":
        shutil.rmtree(entry)
        entry.write_text("not a folder")
    else:
        raise AssertionError(how)


DAMAGES = ("truncated", "empty", "random", "foreign", "random_with_manifest", "foreign_with_manifest",
           "wrong_numbers_with_manifest", "no_library", "no_manifest", "bad_manifest", "entry_is_a_file")


@pytest.mark.parametrize("how, first", [(how, "auto") for how in DAMAGES]
                         + [(how, "c") for how in ("truncated", "foreign_with_manifest", "entry_is_a_file")])
def test_damaged_cache_entry_is_rebuilt(cache, tmp_path, how, first):
    """Damage is found before dlopen (manifest) or after it (symbols, probe) and repaired by one rebuild."""
    entry = published(cache)
    damage(entry, how, tmp_path)
    second = "c" if first == "auto" else "auto"
    assert outcomes(scenario(cache, f"report({first!r}, {second!r})")) == [["c", ""], ["c", ""]]
    assert published(cache).name == entry.name


def test_bad_entry_whose_rebuild_is_bad_too_is_unavailable(tmp_path):
    """One rebuild only; a bad rebuild is BackendUnavailable ("c"), NumPy with the warning ("auto"),
    and is not published."""
    cache, log, good = tmp_path / "cache", tmp_path / "compiles.log", tmp_path / "good"
    cc = script(tmp_path / "cc", f"""
        echo "$@" >> {log}
        if [ -e {good} ]; then exec {real_cc()} "$@"; fi
        for a; do if [ "$previous" = -o ]; then head -c 20000 /dev/urandom > "$a"; fi; previous=$a; done
    """)
    good.touch()
    assert outcomes(scenario(cache, 'report("c")', env={"CC": str(cc)})) == [["c", ""]]
    damage(published(cache), "truncated", tmp_path)
    good.unlink()
    log.unlink()
    c, auto = outcomes(scenario(cache, 'report("c", "auto")', env={"CC": str(cc)}))
    assert c[0] == "unavailable" and str(cc) in c[1] and "dlopen failed" in c[1], c
    assert auto[0] == "numpy" and c[1] in auto[1] and "NumPy" in auto[1], auto
    assert lines(log) == 1
    assert nothing_left(cache)


def test_missing_compiler_falls_back_to_numpy_with_one_warning(tmp_path):
    cache = tmp_path / "cache"
    cache.mkdir()
    code = textwrap.dedent("""
        import warnings
        import numpy as np
        from conegen import Cone, Material, element_matrices
        cones = Cone([0.0, 0.01], [0.03, 0.03], [0.01, 0.0], [0.02, 0.0], [0.1, 0.2])
        material = Material(2.1e11, 8.1e10, 7850.0, 0.8)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            first = element_matrices(cones, material, 1e3, (1e-4, 0, 0, 2e-4), backend="auto")
            second = element_matrices(cones, material, 1e3, (1e-4, 0, 0, 2e-4), backend="auto")
        reference = element_matrices(cones, material, 1e3, (1e-4, 0, 0, 2e-4), backend="numpy")
        runtime = [w for w in caught if issubclass(w.category, RuntimeWarning)]
        assert len(runtime) == 1, [str(w.message) for w in caught]
        assert "NumPy" in str(runtime[0].message), runtime[0].message
        for result in (first, second):
            assert set(result) == set(reference)
            for name in reference:
                np.testing.assert_array_equal(result[name], reference[name])
        print("ok")
    """)
    env = {**os.environ, "CC": "/nonexistent", "CONEGEN_CACHE": str(cache)}
    result = run([sys.executable, "-c", code], env=env)
    assert result.returncode == 0 and result.stdout.strip() == "ok", result.stderr
    assert list(cache.iterdir()) == []


def test_backend_c_raises_backend_unavailable_with_the_reason(tmp_path):
    """backend="c" is strict: no fallback, no warning, the same clear error on every call."""
    code = """
        errors = []
        for _ in range(2):
            try:
                element_matrices(*ARGS, backend="c")
            except c_backend.BackendUnavailable as error:
                errors.append([type(error).__name__, isinstance(error, RuntimeError), str(error)])
        print(json.dumps(errors))
    """
    [errors] = outcomes(scenario(tmp_path / "cache", code, env={"CC": "/nonexistent"}))
    assert len(errors) == 2 and errors[0] == errors[1], errors
    name, runtime_error, message = errors[0]
    assert name == "BackendUnavailable" and runtime_error
    assert "'/nonexistent'" in message and "not found" in message, message


BAD_COMPILERS = {
    # name: (CC, or a shell script body; a fragment of the error)
    "missing": ("/nonexistent/cc", "'/nonexistent/cc' (from CC) is not found"),
    "missing_with_flags": ("/nonexistent/cc -O2", "'/nonexistent/cc' (from CC) is not found"),
    "unparsable": ("cc '-O2", "cannot be parsed"),
    "not_executable": ("{tmp}/cc.txt", "is not found"),
    "failing": ("#echo 'kernels.c:1: broken' >&2; exit 3", "failed (exit 3): kernels.c:1: broken"),
    "writes_nothing": ("/bin/true", "exited 0 but produced no library"),
    "writes_junk": ('#for a; do if [ "$p" = -o ]; then echo junk > "$a"; fi; p=$a; done',
                    "dlopen failed"),
    "writes_a_foreign_library": (
        '#echo "int x;" > kernels.c; exec {cc} "$@"', "lacks a kernel"),
    "writes_wrong_numbers": (
        f'#sed -i "s/{PI}/{WRONG_PI}/g" kernels.c; exec {{cc}} "$@"', "disagrees with NumPy"),
}


@pytest.mark.parametrize("name", BAD_COMPILERS)
def test_bad_compiler_is_unavailable_and_publishes_nothing(tmp_path, name):
    cc, fragment = BAD_COMPILERS[name]
    (tmp_path / "cc.txt").write_text("not a program\n")
    if cc.startswith("#"):
        cc = str(script(tmp_path / "cc", cc[1:].replace("{cc}", real_cc()) + "\n"))
    cache = tmp_path / "cache"
    c, auto = outcomes(scenario(cache, 'report("c", "auto")', env={"CC": cc.replace("{tmp}", str(tmp_path))}))
    assert c[0] == "unavailable" and fragment in c[1], c
    assert auto[0] == "numpy" and c[1] in auto[1], auto
    assert nothing_left(cache)


def test_compiler_given_as_words_or_as_a_path_with_spaces(tmp_path):
    wrapper = script(tmp_path / "my tools" / "cc", f'exec {real_cc()} "$@"\n')
    for cc in (f"{real_cc()} -O1", str(wrapper)):
        cache = tmp_path / f"cache-{len(cc)}"
        assert outcomes(scenario(cache, 'report("c")', env={"CC": cc})) == [["c", ""]], cc
        published(cache)


def running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    stat = Path(f"/proc/{pid}/stat")
    return not (stat.exists() and stat.read_text().rsplit(")", 1)[1].split()[0] == "Z")


def test_hanging_compiler_times_out_and_is_killed_with_its_children(tmp_path):
    pidfile, cache = tmp_path / "sleep.pid", tmp_path / "cache"
    cc = script(tmp_path / "cc", f"sleep 60 &\necho $! > {pidfile}\nwait\n")
    code = """
        import time
        c_backend.COMPILE_TIMEOUT = 1.0
        start = time.monotonic()
        report("c")
        print(json.dumps(time.monotonic() - start))
    """
    try:
        (kind, message), elapsed = outcomes(scenario(cache, code, env={"CC": str(cc)}))
        assert kind == "unavailable" and "did not finish within 1 s" in message, message
        assert elapsed < 30
        deadline = time.monotonic() + 10
        while running(int(pidfile.read_text())) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not running(int(pidfile.read_text())), "the compiler's child survived"
        assert nothing_left(cache)
    finally:
        if pidfile.exists():
            with contextlib.suppress(ProcessLookupError):
                os.kill(int(pidfile.read_text()), signal.SIGKILL)


def test_failed_build_is_remembered_for_the_process(tmp_path):
    log = tmp_path / "compiles.log"
    cc = script(tmp_path / "cc", f"echo x >> {log}\nexit 1\n")
    code = """
        one = (CONES[0:1], MATERIAL)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            for _ in range(30):
                element_matrices(*one, backend="auto")
        for _ in range(30):
            try:
                element_matrices(*one, backend="c")
            except c_backend.BackendUnavailable:
                pass
        print(json.dumps(len(caught)))
    """
    assert outcomes(scenario(tmp_path / "cache", code, env={"CC": str(cc)})) == [1]
    assert lines(log) == 1


def test_successful_build_is_remembered_and_reused(tmp_path):
    log, cache = tmp_path / "compiles.log", tmp_path / "cache"
    cc = script(tmp_path / "cc", f'echo x >> {log}\nexec {real_cc()} "$@"\n')
    code = """
        for _ in range(20):
            agree(element_matrices(*ARGS, backend="c"))
        report("c", "auto")
    """
    assert outcomes(scenario(cache, code, env={"CC": str(cc)})) == [["c", ""], ["c", ""]]
    assert lines(log) == 1
    assert outcomes(scenario(cache, code, env={"CC": str(cc)})) == [["c", ""], ["c", ""]]
    assert lines(log) == 1  # the second process loads the cached library
    published(cache)


def test_relative_cache_folder(tmp_path):
    code = """
        import os
        report("c")
        os.chdir("/")
        report("c")
    """
    assert outcomes(scenario(Path("relative/cache"), code, cwd=tmp_path)) == [["c", ""], ["c", ""]]
    published(tmp_path / "relative" / "cache")


def test_four_threads_compile_once(tmp_path):
    log = tmp_path / "compiles.log"
    cc = script(tmp_path / "cc", f'echo x >> {log}\nexec {real_cc()} "$@"\n')
    code = """
        import threading
        barrier = threading.Barrier(4)
        errors = []

        def work():
            barrier.wait()
            try:
                agree(element_matrices(*ARGS, backend="c"))
            except BaseException as error:
                errors.append(repr(error))

        threads = [threading.Thread(target=work) for _ in range(4)]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
        print(json.dumps(errors))
    """
    assert outcomes(scenario(tmp_path / "cache", code, env={"CC": str(cc)})) == [[]]
    assert lines(log) == 1


def test_concurrent_processes_on_an_empty_cache(tmp_path):
    """All compile at once (the compiler waits for the others); one publishes, all agree with NumPy."""
    n, log, cache = 3, tmp_path / "compiles.log", tmp_path / "cache"
    cc = script(tmp_path / "cc", f"""
        echo x >> {log}
        i=0
        while [ "$(wc -l < {log})" -lt {n} ] && [ $i -lt 600 ]; do sleep 0.1; i=$((i + 1)); done
        exec {real_cc()} "$@"
    """)
    command, env = scenario_command(cache, 'report("c", "auto")', {"CC": str(cc)})
    processes = [subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                 for _ in range(n)]
    for process in processes:
        out, err = process.communicate(timeout=240)
        assert process.returncode == 0 and err == "", (process.returncode, out, err)
        assert [json.loads(line) for line in out.splitlines()] == [["c", ""], ["c", ""]]
    assert lines(log) == n
    published(cache)


def test_stale_temporary_folders_are_removed_at_the_next_build(tmp_path):
    cache, pidfile = tmp_path / "cache", tmp_path / "compiler.pid"
    hang = script(tmp_path / "hang", f"echo $$ > {pidfile}\nexec sleep 120\n")
    command, env = scenario_command(cache, 'report("c")', {"CC": str(hang)})
    killed = subprocess.Popen(command, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        while not pidfile.exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert pidfile.exists(), "the build never started"
    finally:
        killed.kill()
        killed.wait()
        if pidfile.exists():  # the compiler runs in its own session
            with contextlib.suppress(ProcessLookupError):
                os.kill(int(pidfile.read_text()), signal.SIGKILL)
    [leftover] = cache.iterdir()
    assert leftover.name.startswith(f"tmp-{killed.pid}-"), leftover
    old = cache / f"tmp-{os.getpid()}-old"  # a live process, but two days old
    (old / "sub").mkdir(parents=True)
    day_before_yesterday = time.time() - 2 * 86400
    os.utime(old, (day_before_yesterday, day_before_yesterday))
    fresh = cache / f"tmp-{os.getpid()}-fresh"  # a live process's build: kept
    fresh.mkdir()
    (cache / "notes").mkdir()  # not ours: kept
    assert outcomes(scenario(cache, 'report("c")')) == [["c", ""]]
    published(cache, others=(fresh.name, "notes"))
    assert not leftover.exists() and not old.exists()


# --------------------------------------------------------------------------- unusable caches

def read_only_prefix(folder: Path) -> list[str]:
    """A command prefix under which ``folder`` (mode 0555) is really read-only.

    Root ignores the mode through CAP_DAC_OVERRIDE: drop it (util-linux setpriv).
    """
    prefix = []
    if os.geteuid() == 0:
        setpriv = shutil.which("setpriv")
        if setpriv is None:
            unavailable_here("setpriv (util-linux) is needed to make a folder read-only for root")
        prefix = [setpriv, "--bounding-set=-dac_override,-dac_read_search", "--"]
    folder.chmod(0o555)
    probe = run([*prefix, sys.executable, "-c", f"open({str(folder / 'probe')!r}, 'w')"])
    if "PermissionError" not in probe.stderr:
        (folder / "probe").unlink(missing_ok=True)
        unavailable_here(f"cannot make {folder} read-only here: {probe.stderr.strip()[-300:]}")
    return prefix


@contextlib.contextmanager
def restricted(folder: Path, kind: str):
    """``folder`` read-only or immutable; yields the command prefix for scenarios and the reason."""
    if kind == "read_only":
        try:
            yield read_only_prefix(folder), "Permission denied"
        finally:
            folder.chmod(0o755)
        return
    chattr = shutil.which("chattr")
    if chattr is None:
        unavailable_here("chattr (e2fsprogs) is needed to make a folder immutable")
    result = run([chattr, "+i", str(folder)])
    if result.returncode != 0:
        unavailable_here(f"chattr +i fails here: {result.stderr.strip()}")
    try:
        yield [], "Operation not permitted"
    finally:
        run([chattr, "-i", str(folder)])


@contextlib.contextmanager
def unusable_cache(tmp_path: Path, kind: str):
    if kind in ("read_only", "immutable"):
        cache = tmp_path / "cache"
        cache.mkdir()
        with restricted(cache, kind) as (prefix, reason):
            yield cache, prefix, reason
        return
    (tmp_path / "file").write_text("a file\n")
    yield {"regular_file": (tmp_path / "file", [], "File exists"),
           "under_a_file": (tmp_path / "file" / "cache", [], "Not a directory"),
           "proc": (Path("/proc/conegen-cache"), [], "[Errno ")}[kind]


@pytest.mark.parametrize("kind", ["read_only", "immutable", "regular_file", "under_a_file", "proc"])
def test_unusable_cache_folder_is_unavailable(tmp_path, kind):
    with unusable_cache(tmp_path, kind) as (cache, prefix, reason):
        c, auto = outcomes(scenario(cache, 'report("c", "auto")', prefix=prefix))
    assert c[0] == "unavailable" and f"cache folder {cache} " in c[1] and reason in c[1], c
    assert auto[0] == "numpy" and c[1] in auto[1], auto


@pytest.mark.parametrize("kind", ["read_only", "immutable"])
def test_read_only_cache_with_a_good_entry_is_used(cache, kind):
    with restricted(cache, kind) as (prefix, _):
        assert outcomes(scenario(cache, 'report("c", "auto")', prefix=prefix)) == [["c", ""], ["c", ""]]


# --------------------------------------------------------------------------- the warning

CALLS = {
    "element_matrices": ["    conegen.element_matrices(*ARGS, backend='auto')  # CALL"],
    "iter_element_matrices": ["    for _ in conegen.iter_element_matrices(*ARGS, backend='auto', chunk=1):  # CALL",
                              "        pass"],
}


@pytest.mark.parametrize("call", CALLS)
def test_fallback_warning_points_at_the_caller(tmp_path, call):
    """The one RuntimeWarning names the caller's line, not conegen's internals."""
    caller = tmp_path / "caller.py"
    caller.write_text("\n".join([
        PRELUDE,
        "with warnings.catch_warnings(record=True) as caught:",
        '    warnings.simplefilter("always")',
        *CALLS[call],
        "print(json.dumps([[w.filename, w.lineno, str(w.message)] for w in caught]))\n"]))
    line = next(i for i, text in enumerate(caller.read_text().splitlines(), 1) if "# CALL" in text)
    env = {**os.environ, "CC": "/nonexistent", "CONEGEN_CACHE": str(tmp_path / "cache")}
    [[warning]] = outcomes(run([sys.executable, str(caller)], env=env))
    assert warning[:2] == [str(caller), line] and "NumPy" in warning[2], warning
