"""The C backend: generated/kernels.c compiled once, bound through cffi (ABI mode).

``library()`` builds the kernels with the system C compiler (``CC``, else
``cc``) on first use and loads them with ``cffi.FFI().dlopen``. Under a lock,
so threads build once; the outcome, library or failure, is kept for the process.

Cache: ``<cache>/<key>/`` (cache ``$CONEGEN_CACHE``, else
``$XDG_CACHE_HOME/conegen`` or ``~/.cache/conegen``, made absolute; key a hash
of the sources and the compiler command) holds the library and
``manifest.json`` (its sha256 and size). A build runs in a fresh
``tmp-<pid>-<random>`` folder published by one atomic rename, so no process
sees a half-written library; a process that loses the race uses the winner's.
Such folders of dead processes, or older than a day, go at the next build.

Checks, once per process: a cached library must match its manifest before
``dlopen``; a loaded one must reproduce the NumPy kernels on a probe batch. A
bad entry is replaced by one rebuild, itself checked before it is published.

Every failure (no or broken compiler, compile timeout, unusable cache folder,
bad library) is a ``BackendUnavailable`` saying why: ``backend="c"`` raises
it; ``backend="auto"`` uses NumPy and ``warn_fallback`` warns once, at the
caller's line.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import uuid
import warnings
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..files import process_exists
from ..generated import kernels as numpy_kernels
from .coefficients import load_tables

if TYPE_CHECKING:
    import cffi

CFLAGS = ("-std=c99", "-O2", "-fPIC", "-shared")
#: Seconds a build may take before the compiler (and its children) are killed.
COMPILE_TIMEOUT = 120.0
#: Temporary build (or discard) folders older than this are removed whoever made them.
STALE_AGE = 86400.0
MANIFEST = "manifest.json"
#: Relative tolerance of the probe against the NumPy kernels (they agree to ~1e-15).
PROBE_RTOL = 1e-12
#: Two probe elements (a hollow cone, a solid cylinder) exercising every input.
PROBE = {"ri": [0.011, 0.0], "Ri": [0.031, 0.04], "rj": [0.004, 0.0], "Rj": [0.022, 0.04],
         "length": [0.17, 0.3], "E": [2.1e11, 7.0e10], "G": [8.1e10, 2.6e10],
         "rho": [7850.0, 2700.0], "kappa": [0.8, 0.9], "P": [1.3e3, -4.0e2],
         "e_i": [1e-4, -3e-5], "e_j": [-2e-4, 5e-5], "f_i": [3e-5, 2e-4], "f_j": [1.5e-4, -1e-4]}

#: The conegen package folder: ``warn_fallback`` points at the first caller outside it.
_PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__))) + os.sep
_TMP_NAME = re.compile(r"tmp-(\d+)-")
_lock = threading.Lock()
_outcome: tuple[Any, Any] | BackendUnavailable | None = None
_warned = False


class BackendUnavailable(RuntimeError):
    """The C backend cannot be built or loaded here (the message says why)."""


class _BadLibrary(Exception):
    """A library (cached or just built) that must not be used."""


def library() -> tuple[cffi.FFI, Any]:
    """(ffi, lib) of the compiled, checked kernels; raises BackendUnavailable.

    The first call builds (or loads from the cache) and checks; later calls
    return the same pair or raise the same failure without retrying.
    """
    global _outcome
    outcome = _outcome
    if outcome is None:
        with _lock:
            if _outcome is None:
                try:
                    _outcome = _load()
                except BackendUnavailable as error:
                    _outcome = error
            outcome = _outcome
    if isinstance(outcome, BackendUnavailable):
        raise BackendUnavailable(str(outcome)) from outcome.__cause__
    return outcome


def available() -> bool:
    """True if the C backend works; otherwise ``warn_fallback`` and False."""
    try:
        library()
    except BackendUnavailable as error:
        warn_fallback(error)
        return False
    return True


def warn_fallback(error: BackendUnavailable) -> None:
    """Say once per process that NumPy replaces C, at the first caller outside conegen."""
    global _warned
    with _lock:
        if _warned:
            return
        _warned = True
    level, frame = 1, sys._getframe(0)
    while frame is not None and frame.f_code.co_filename.startswith(_PACKAGE):
        level, frame = level + 1, frame.f_back
    warnings.warn(f"conegen: C backend unavailable, using NumPy ({error})",
                  RuntimeWarning, stacklevel=level)


def call_batches(names: tuple[str, ...], values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Run conegen_<function>_batch for each named matrix over shared inputs.

    Function, inputs and output shape of each are the generated metadata
    (``load_tables()[name]``); ``values`` holds float64 inputs of one length n, by
    input name, converted to C pointers once. Returns (n, *shape) arrays. Raises
    FloatingPointError(message, k) for the first element k with a non-finite
    entry (as the NumPy kernels do).
    """
    ffi, lib = library()
    return _run_batches(ffi, lib, names, values)


def _run_batches(ffi, lib, names: tuple[str, ...], values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    n = next(iter(values.values())).shape[0]
    arrays = {k: np.ascontiguousarray(v, dtype=np.float64) for k, v in values.items()}
    pointers = {k: ffi.cast("const double *", ffi.from_buffer(a)) for k, a in arrays.items()}
    tables = load_tables()
    out = {}
    for name in names:
        table = tables[name]
        result = np.empty((n, *table.shape))
        first_bad = getattr(lib, f"conegen_{table.function}_batch")(
            n, *[pointers[k] for k in table.inputs], ffi.cast("double *", ffi.from_buffer(result)))
        if first_bad != n:
            raise FloatingPointError(f"{name} not finite", int(first_bad))
        out[name] = result
    return out


# --------------------------------------------------------------------------- build and load

def _source(name: str) -> str:
    return resources.files("conegen.generated").joinpath(name).read_text(encoding="utf-8")


def _compiler() -> list[str]:
    """The compiler command: CC (one program, possibly with spaces in its path, or words), else cc."""
    cc = os.environ.get("CC", "").strip()
    if not cc:
        found = shutil.which("cc") or shutil.which("gcc")
        if found is None:
            raise BackendUnavailable("no C compiler found (install cc or set CC)")
        return [found]
    if shutil.which(cc):
        return [cc]
    try:
        words = shlex.split(cc)
    except ValueError as error:
        raise BackendUnavailable(f"CC={cc!r} cannot be parsed: {error}") from None
    if shutil.which(words[0]) is None:
        raise BackendUnavailable(f"the C compiler {words[0]!r} (from CC) is not found")
    return words


def _cache_dir() -> Path:
    base = os.environ.get("CONEGEN_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "conegen")
    return Path(os.path.abspath(os.path.expanduser(base)))


def _load() -> tuple[Any, Any]:
    try:
        import cffi
    except ImportError as error:  # pragma: no cover - cffi is a dependency
        raise BackendUnavailable("cffi is not installed") from error
    compiler = _compiler()
    sources = {name: _source(name) for name in ("kernels.c", "kernels.h")}
    key = hashlib.sha256("\0".join((*sources.values(), *compiler, *CFLAGS)).encode()).hexdigest()[:16]
    cache = _cache_dir()
    entry = cache / key
    ffi = cffi.FFI()
    ffi.cdef(_source("kernels.cdef"))
    try:
        if os.path.lexists(entry):
            try:
                return ffi, _open(ffi, entry, key)
            except _BadLibrary:
                _discard(cache, entry)
        return ffi, _build(ffi, cache, entry, key, compiler, sources)
    except OSError as error:
        raise BackendUnavailable(f"the cache folder {cache} is unusable (set CONEGEN_CACHE): "
                                 f"{error}") from error


def _open(ffi, entry: Path, key: str):
    """dlopen the library of a cache entry (or build folder) after checking it; raises _BadLibrary."""
    try:
        manifest = json.loads((entry / MANIFEST).read_text(encoding="utf-8"))
        name, size, digest = manifest["library"], manifest["size"], manifest["sha256"]
        if manifest["key"] != key or os.path.basename(name) != name:
            raise ValueError(f"not an entry of key {key}")
    except (OSError, ValueError, TypeError, KeyError) as error:
        raise _BadLibrary(f"no valid {MANIFEST} in {entry}: {error!r}") from error
    path = entry / name
    try:
        data = path.read_bytes()
    except OSError as error:
        raise _BadLibrary(f"the library cannot be read: {error}") from error
    if len(data) != size or hashlib.sha256(data).hexdigest() != digest:
        raise _BadLibrary(f"{path} ({len(data)} bytes) does not match its manifest ({size} bytes)")
    try:
        lib = ffi.dlopen(str(path))
    except OSError as error:
        raise _BadLibrary(f"dlopen failed: {error}") from error
    try:
        _probe(ffi, lib)
    except _BadLibrary:
        ffi.dlclose(lib)
        raise
    return lib


def _probe(ffi, lib) -> None:
    """Every batch kernel on the probe elements against the NumPy kernels; raises _BadLibrary."""
    values = {k: np.array(v) for k, v in PROBE.items()}
    moments = numpy_kernels.section_moments(values["ri"], values["Ri"], values["rj"], values["Rj"])
    for name, table in load_tables().items():
        extra = {"moments": moments} if "ri" in table.inputs else {}
        expected = getattr(numpy_kernels, table.function)(*[values[k] for k in table.inputs], **extra)
        try:
            got = _run_batches(ffi, lib, (name,), values)[name]
        except AttributeError as error:
            raise _BadLibrary(f"the library lacks a kernel: {error}") from error
        except FloatingPointError as error:
            raise _BadLibrary(f"the probe failed: {error}") from error
        scale = np.abs(expected).max()
        if not np.abs(got - expected).max() <= PROBE_RTOL * scale:
            raise _BadLibrary(f"the kernel conegen_{table.function}_batch disagrees with NumPy "
                              f"(max difference {np.abs(got - expected).max():.3g} of {scale:.3g})")


def _build(ffi, cache: Path, entry: Path, key: str, compiler: list[str], sources: dict[str, str]):
    """Compile in a temporary folder, check, publish as ``entry``; return the loaded library."""
    cache.mkdir(parents=True, exist_ok=True)
    _remove_stale(cache)
    folder = Path(tempfile.mkdtemp(prefix=f"tmp-{os.getpid()}-", dir=cache))
    try:
        for source, text in sources.items():
            (folder / source).write_text(text, encoding="utf-8")
        name = f"libconegen-{key}-{uuid.uuid4().hex[:8]}.so"
        _compile([*compiler, *CFLAGS, "kernels.c", "-o", str(folder / name)], folder)
        if not (folder / name).is_file():
            raise BackendUnavailable(f"the C compiler {compiler[0]!r} exited 0 but produced no library")
        data = (folder / name).read_bytes()
        manifest = {"key": key, "library": name, "size": len(data),
                    "sha256": hashlib.sha256(data).hexdigest()}
        (folder / MANIFEST).write_text(json.dumps(manifest), encoding="utf-8")
        try:
            lib = _open(ffi, folder, key)
        except _BadLibrary as error:
            raise BackendUnavailable(f"the C library built by {compiler[0]!r} is unusable: {error}") from error
        try:
            os.rename(folder, entry)
        except OSError:
            if not os.path.isdir(entry):
                raise
            # Lost a race: a concurrent process published the same key first; use its entry.
            ffi.dlclose(lib)
            try:
                lib = _open(ffi, entry, key)
            except _BadLibrary as error:
                raise BackendUnavailable(f"the concurrently published {entry} is unusable: {error}") from error
        return lib
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def _compile(command: list[str], folder: Path) -> None:
    """Run the compiler in its own process group, killed with its children after COMPILE_TIMEOUT."""
    try:
        process = subprocess.Popen(command, cwd=folder, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                   stderr=subprocess.STDOUT, text=True, errors="replace",
                                   start_new_session=True)
    except OSError as error:
        raise BackendUnavailable(f"the C compiler {command[0]!r} cannot run: {error}") from error
    with process:
        try:
            output = process.communicate(timeout=COMPILE_TIMEOUT)[0]
        except BaseException as error:  # timed out or interrupted: stop the compiler and its children
            with contextlib.suppress(ProcessLookupError):
                os.killpg(process.pid, signal.SIGKILL)
            process.wait()
            if not isinstance(error, subprocess.TimeoutExpired):
                raise
            raise BackendUnavailable(f"the C compiler {command[0]!r} did not finish within "
                                     f"{COMPILE_TIMEOUT:g} s") from None
    if process.returncode != 0:
        raise BackendUnavailable(f"compiling the C kernels with {command[0]!r} failed "
                                 f"(exit {process.returncode}): {output.strip()[:500]}")


def _discard(cache: Path, entry: Path) -> None:
    """Rename a bad entry aside (atomically, as a temporary folder) and delete it."""
    aside = cache / f"tmp-{os.getpid()}-{uuid.uuid4().hex[:8]}"
    try:
        os.rename(entry, aside)
    except FileNotFoundError:  # a concurrent process discarded it first
        return
    if aside.is_dir() and not aside.is_symlink():
        shutil.rmtree(aside, ignore_errors=True)
    else:
        aside.unlink()


def _remove_stale(cache: Path) -> None:
    """Remove tmp-<pid>-* folders whose process is gone or that are older than STALE_AGE."""
    now = time.time()
    with os.scandir(cache) as items:
        for item in items:
            match = _TMP_NAME.match(item.name)
            if match is None:
                continue
            try:
                old = now - item.stat(follow_symlinks=False).st_mtime > STALE_AGE
            except FileNotFoundError:
                continue
            if old or not process_exists(int(match.group(1))):
                shutil.rmtree(item.path, ignore_errors=True)


