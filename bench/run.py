"""conegen benchmarks, one process: ``python -m bench.run`` (or ``python bench/run.py``).

Per N (random tapered hollow geometries, seed 0) and per element, medians over
``--repeats`` (>= 5) timeit-style runs of the full set (every generated matrix
and vector, ``conegen.element.MATRIX_NAMES`` and ``VECTOR_NAMES``): conegen
NumPy, conegen C (and its raw ``call_batches``),
the vectorized Gauss-Legendre quadrature (bench/quadrature.py), per-element
sympy.lambdify of ``ElementMatrix.exact`` (N <= 1e3), ROSS ShaftElement
construction + M + K + G (N <= 100), and the memory-bandwidth bound (a copy of
the full set's N*(144 per matrix + 12 per vector) doubles into a fresh array).
Then the peak memory of the streaming assembly (bench/chain.py) of KB. Single-threaded NumPy code: the
OPENBLAS/OMP thread variables are irrelevant (no BLAS call is timed) and are
left as they are.
"""

from __future__ import annotations

import argparse
import gc
import os
import resource
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
for p in (str(ROOT), str(ROOT / "tests")):
    if p not in sys.path:
        sys.path.insert(0, p)

from conegen import Cone, Material, element_matrices  # noqa: E402
from conegen.element import VECTOR_NAMES, c_backend, load_tables  # noqa: E402

from bench.chain import assemble_chain  # noqa: E402
from bench.quadrature import NAMES, quadrature_matrices  # noqa: E402

E, G_SHEAR, RHO, KAPPA, LOAD = 2.11e11, 8.12e10, 7810.0, 0.85, -3.7e4
OUT_DOUBLES = sum(load_tables()[k].size for k in NAMES)  # per element, the full set
try:
    import ross  # noqa: F401
    HAVE_ROSS = True
except ImportError:  # reported in the output; `make bench` uses the venv, which has it
    HAVE_ROSS = False


def geometry(n, seed=0):
    rng = np.random.default_rng(seed)
    Ri = rng.uniform(0.01, 0.1, n)
    Rj = rng.uniform(0.01, 0.1, n)
    ri = rng.uniform(0.0, 0.9, n) * Ri
    rj = rng.uniform(0.0, 0.9, n) * Rj
    length = rng.uniform(0.02, 1.0, n)
    ecc = rng.uniform(-1e-4, 1e-4, (4, n))
    return ri, Ri, rj, Rj, length, ecc


def median_time(fn, repeats):
    times = []
    for _ in range(repeats):
        gc.collect()
        t = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t)
        del result
    return float(np.median(times))


# ---------------------------------------------------------------- methods
def make_methods(g, material):
    ri, Ri, rj, Rj, length, ecc = g
    cones = Cone(ri, Ri, rj, Rj, length)
    n = length.shape[0]
    methods = {
        "numpy": lambda: element_matrices(cones, material, LOAD, list(ecc), backend="numpy"),
        "c": lambda: element_matrices(cones, material, LOAD, list(ecc), backend="c"),
    }
    full = lambda v: np.full(n, v)  # noqa: E731
    values = {"ri": ri, "Ri": Ri, "rj": rj, "Rj": Rj, "length": length, "E": full(E),
              "G": full(G_SHEAR), "rho": full(RHO), "kappa": full(KAPPA), "P": full(LOAD),
              "e_i": ecc[0], "e_j": ecc[1], "f_i": ecc[2], "f_j": ecc[3]}
    values = {k: np.ascontiguousarray(v) for k, v in values.items()}

    def raw():
        return c_backend.call_batches(NAMES, values)

    methods["c_raw"] = raw
    methods["quadrature"] = lambda: quadrature_matrices(ri, Ri, rj, Rj, length, RHO, E, G_SHEAR,
                                                        KAPPA, LOAD, ecc)
    return methods


def bandwidth(n):
    total = n * OUT_DOUBLES
    src = np.ones(min(total, 100_000 * OUT_DOUBLES))  # source re-read in blocks (> cache)

    def copy():
        out = np.empty(total)
        for start in range(0, total, src.size):
            stop = min(start + src.size, total)
            np.copyto(out[start:stop], src[:stop - start])
        return out

    return copy


class Lambdified:
    """sympy.lambdify of every ElementMatrix.exact, once; then called per element."""

    def __init__(self):
        import sympy as sp

        from derive.kinematics import l
        from derive.representation import build_all

        self.items = []
        for m in build_all():
            fn = sp.lambdify((l, *m.parameters), m.exact, modules="numpy")
            self.items.append((m.name, fn, [str(p) for p in m.parameters]))

    def element(self, ri, Ri, rj, Rj, length, ecc):
        # section of eqs (3)-(4) from the radii (plain float arithmetic)
        dR, dr = Rj - Ri, rj - ri
        p = (Ri * Ri - ri * ri, 2 * (Ri * dR - ri * dr), dR * dR - dr * dr)
        q = (Ri * Ri + ri * ri, 2 * (Ri * dR + ri * dr), dR * dR + dr * dr)
        i4 = (p[0] * q[0], p[0] * q[1] + p[1] * q[0], p[0] * q[2] + p[1] * q[1] + p[2] * q[0],
              p[1] * q[2] + p[2] * q[1], p[2] * q[2])
        A_i, I_i = np.pi * p[0], np.pi * i4[0] / 4
        v = {"a1": p[1] / p[0], "a2": p[2] / p[0], **{f"d{k}": i4[k] / i4[0] for k in range(1, 5)},
             "e_i": ecc[0], "e_j": ecc[1], "f_i": ecc[2], "f_j": ecc[3]}
        const = {"MT": RHO * A_i, "MR": RHO * I_i, "G": RHO * I_i, "MTC": RHO * A_i, "KB": E * I_i,
                 "KS": KAPPA * G_SHEAR * A_i, "KA": LOAD, "KCB": E * I_i,
                 "KCS": KAPPA * G_SHEAR * A_i, "Qc": RHO * A_i, "Qs": RHO * A_i}
        return {name: const[name] * np.asarray(fn(length, *[v[p] for p in params]), dtype=float)
                for name, fn, params in self.items}

    def method(self, g):
        ri, Ri, rj, Rj, length, ecc = g
        rows = list(zip(ri.tolist(), Ri.tolist(), rj.tolist(), Rj.tolist(), length.tolist(),
                        ecc.T.tolist()))
        return lambda: [self.element(*row) for row in rows]


def ross_method(g):
    import ross

    ri, Ri, rj, Rj, length, _ = g
    mat = ross.Material(name="bench_steel", rho=RHO, E=E, G_s=G_SHEAR)
    rows = list(zip(ri.tolist(), Ri.tolist(), rj.tolist(), Rj.tolist(), length.tolist()))

    def run():
        out = []
        for a, b, c, d, L in rows:
            el = ross.ShaftElement(L=L, idl=2 * a, odl=2 * b, idr=2 * c, odr=2 * d, material=mat,
                                   shear_effects=True, rotary_inertia=True, gyroscopic=True)
            out.append((el.M(), el.K(), el.G()))
        return out

    return run


# ---------------------------------------------------------------- checks
def check_agreement(material, lam):
    """Max relative difference, per matrix, of each method vs the quadrature (100 elements)."""
    g = geometry(100, seed=7)
    ri, Ri, rj, Rj, length, ecc = g
    quad = quadrature_matrices(ri, Ri, rj, Rj, length, RHO, E, G_SHEAR, KAPPA, LOAD, ecc)
    cones = Cone(ri, Ri, rj, Rj, length)
    res = {}
    for label, arrays in (("numpy", element_matrices(cones, material, LOAD, list(ecc), backend="numpy")),
                          ("c", element_matrices(cones, material, LOAD, list(ecc), backend="c"))):
        res[label] = {k: _rel(arrays[k], quad[k]) for k in NAMES}
    lam_rows = [lam.element(ri[i], Ri[i], rj[i], Rj[i], length[i], ecc[:, i]) for i in range(10)]
    res["lambdify"] = {k: _rel(np.array([r[k].reshape(quad[k][0].shape) for r in lam_rows]),
                               quad[k][:10]) for k in NAMES}
    return res


def _rel(a, b):
    n = b.shape[0]
    scale = np.abs(b).reshape(n, -1).max(axis=1)
    return float((np.abs(a - b).reshape(n, -1).max(axis=1) / scale).max())


# ---------------------------------------------------------------- memory
def _reset_peak_rss():
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
        return True
    except OSError:
        return False


def _rss_kb(field):
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith(field):
                    return int(line.split()[1])
    except OSError:
        pass
    return None


def assembly_memory(n, chunk, material, backend):
    g = geometry(n, seed=3)
    cones = Cone(*g[:5])
    del g
    gc.collect()
    reset = _reset_peak_rss()
    rss0 = _rss_kb("VmRSS:")
    maxrss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    tracemalloc.start()
    t = time.perf_counter()
    K = assemble_chain(cones, material, names=("KB",), chunk=chunk, backend=backend)["KB"]
    elapsed = time.perf_counter() - t
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    hwm = _rss_kb("VmHWM:")
    maxrss1 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    out_bytes = K.data.nbytes + K.indices.nbytes + K.indptr.nbytes
    return {"n": n, "chunk": chunk, "backend": backend, "seconds": elapsed, "nnz": K.nnz,
            "output_bytes": out_bytes, "tracemalloc_peak": peak,
            "rss_peak_delta": (hwm - rss0) * 1024 if (reset and hwm and rss0) else None,
            "maxrss_delta": (maxrss1 - maxrss0) * 1024}


# ---------------------------------------------------------------- main
def fmt_t(seconds):
    if seconds is None:
        return "—"
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds / 1e-9:.3g} ns"


def fmt_x(x):
    return "—" if x is None else f"{x:.3g}×"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1,10,100,1e3,1e4,1e5,1e6")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--quadrature-max", type=float, default=1e5)
    ap.add_argument("--raw-max", type=float, default=1e5)
    ap.add_argument("--lambdify-max", type=float, default=1e3)
    ap.add_argument("--ross-max", type=float, default=100)
    ap.add_argument("--assembly-n", type=float, default=1e7)
    ap.add_argument("--assembly-budget", type=float, default=90.0,
                    help="seconds; above it (predicted from 1e6) measure 1e6 and extrapolate")
    ap.add_argument("--assembly-backend", default="numpy")
    args = ap.parse_args(argv)
    if args.repeats < 5:
        ap.error("--repeats must be >= 5")
    start = time.perf_counter()
    material = Material(E, G_SHEAR, RHO, KAPPA)
    print(f"# conegen benchmark  (python {sys.version.split()[0]}, numpy {np.__version__}, "
          f"{os.cpu_count()} cpus, C backend: {c_backend.available()}, ROSS: {HAVE_ROSS})\n")

    # 1. memory first, so that the RSS peaks are not those of the big runs below
    probe = assembly_memory(int(1e6), 65536, material, args.assembly_backend)
    target = int(args.assembly_n)
    predicted = probe["seconds"] * target / probe["n"]
    if target > probe["n"] and predicted <= args.assembly_budget:
        mem = assembly_memory(target, 65536, material, args.assembly_backend)
        extrapolated = False
    else:
        mem, extrapolated = probe, target > probe["n"]
    naive = target * 9 * 144 * 8

    lam = Lambdified()
    agreement = check_agreement(material, lam)

    sizes = [int(float(s)) for s in args.sizes.split(",")]
    rows = []
    for n in sizes:
        g = geometry(n)
        methods = make_methods(g, material)
        per = {}
        for name in ("numpy", "c", "c_raw", "quadrature"):
            if name == "quadrature" and n > args.quadrature_max:
                continue
            if name == "c_raw" and n > args.raw_max:
                continue
            methods[name]()  # warm-up (C library build, lambdify caches)
            per[name] = median_time(methods[name], args.repeats) / n
        per["bandwidth"] = median_time(bandwidth(n), args.repeats) / n
        if n <= args.lambdify_max:
            fn = lam.method(g)
            fn()
            per["lambdify"] = median_time(fn, args.repeats) / n
        if n <= args.ross_max and HAVE_ROSS:
            fn = ross_method(g)
            fn()
            per["ross"] = median_time(fn, args.repeats) / n
        rows.append((n, per))
        del methods, g
        gc.collect()
        print(f"  measured N = {n:.0e} ({time.perf_counter() - start:.0f} s so far)", file=sys.stderr)

    # ---- report
    print(f"## Time per element (full set: {len(NAMES) - len(VECTOR_NAMES)} matrices + {len(VECTOR_NAMES)} vectors), median of "
          f"{args.repeats}\n")
    print("| N | NumPy | C | C raw call_batches | quadrature | lambdify | ROSS (M,K,G) | bandwidth bound "
          "| NumPy vs quad | NumPy vs ROSS | C / bound |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    met = {"quad": [], "ross": [], "bw": []}
    for n, per in rows:
        sq = per["quadrature"] / per["numpy"] if "quadrature" in per else None
        sr = per["ross"] / per["numpy"] if "ross" in per else None
        cb = per["c"] / per["bandwidth"]
        if sq is not None:
            met["quad"].append((n, sq >= 5))
        if sr is not None:
            met["ross"].append((n, sr >= 300))
        met["bw"].append((n, cb <= 3))
        print(f"| {n:.0e} | {fmt_t(per['numpy'])} | {fmt_t(per['c'])} | {fmt_t(per.get('c_raw'))} "
              f"| {fmt_t(per.get('quadrature'))} | {fmt_t(per.get('lambdify'))} | "
              f"{fmt_t(per.get('ross'))} | {fmt_t(per['bandwidth'])} | {fmt_x(sq)} | {fmt_x(sr)} | "
              f"{fmt_x(cb)} |")

    def verdict(key, label):
        ok = [n for n, v in met[key] if v]
        bad = [n for n, v in met[key] if not v]
        if not ok and not bad:
            print(f"- {label}: not measured")
            return
        state = "MET" if not bad else ("NOT MET" if not ok else "PARTLY MET")
        print(f"- {label}: **{state}** (met at N = {', '.join(f'{n:.0e}' for n in ok) or '—'}"
              f"; not at {', '.join(f'{n:.0e}' for n in bad) or '—'})")

    print("\n## Targets\n")
    verdict("quad", "NumPy kernel >= 5x the vectorized quadrature")
    verdict("ross", "NumPy kernel >= 300x ROSS per element")
    verdict("bw", "C batch within 3x of the bandwidth bound")

    print("\n## Agreement with the quadrature (max relative difference, 100 elements)\n")
    print("| method | " + " | ".join(NAMES) + " |")
    print("|---|" + "---:|" * len(NAMES))
    for label, errs in agreement.items():
        print(f"| {label} | " + " | ".join(f"{errs[k]:.1e}" for k in NAMES) + " |")
    bad = sorted({k for errs in agreement.values() for k, e in errs.items() if e > 1e-10})
    if bad:
        print(f"\n**Disagreement > 1e-10 in {', '.join(bad)}** (a kernel bug, see bench/README.md);"
              " the timings are unaffected (same operation count).")

    gb = 1e9
    print(f"\n## Streaming assembly of KB (chunk = {mem['chunk']}, backend {mem['backend']})\n")
    print(f"- measured N = {mem['n']:.0e}: {mem['seconds']:.1f} s, nnz = {mem['nnz']}, CSR output "
          f"{mem['output_bytes'] / gb:.3f} GB, tracemalloc peak {mem['tracemalloc_peak'] / gb:.3f} GB, "
          f"peak-RSS delta {mem['rss_peak_delta'] / gb if mem['rss_peak_delta'] else float('nan'):.3f} GB, "
          f"ru_maxrss delta {mem['maxrss_delta'] / gb:.3f} GB")
    if extrapolated:
        f = target / mem["n"]
        work = mem["tracemalloc_peak"] - mem["output_bytes"]
        print(f"- N = {target:.0e} predicted {predicted:.0f} s > {args.assembly_budget:.0f} s budget: "
              f"extrapolated peak = {f:.0f} x output + chunk workspace = "
              f"{(f * mem['output_bytes'] + work) / gb:.2f} GB")
    print(f"- naive path for N = {target:.0e} (all 9 x 144 doubles per element at once): "
          f"{naive / gb:.1f} GB")
    print(f"\n(total bench time {time.perf_counter() - start:.0f} s)")


if __name__ == "__main__":
    main()
