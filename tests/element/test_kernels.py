"""The generated kernels (NumPy and C) against EXACT evaluation of the element.

Three evaluations of every generated array (``conegen.element.MATRIX_NAMES`` and
``VECTOR_NAMES``: MT, MR, G, MTC, KB, KS, KA, KCB, KCS, Qc, Qs) are held against each other, entry by entry, to 1e-13 relative to each
matrix's largest entry (per element):

* the NumPy and the C kernels, through ``element_matrices`` on one batch;
* the exact value of every entry from the integer coefficient tables
  (``conegen.load_tables``), in rational arithmetic (``fractions.Fraction``):
  every float input is converted exactly, the section moments
  A_m = A_i a_m and J_m = I_i d_m are expanded from pi (R^2 - r^2) and
  pi (R^4 - r^4) / 4 with R(xi) = Ri + (Rj - Ri) xi (no division by the end
  area, so closed ends work), and each entry is rounded to the nearest double
  only once, at the end;
* for a sample, SymPy's exact matrices ``ElementMatrix.exact`` of the
  derivation (``derive.representation.build_all``), at ``sympy.Rational``
  inputs, times their physical constant: independent of the tables.

About pi: every entry except those of KA is pi times a rational function of
the inputs. The kernels multiply by pi rounded to a double (``numpy.pi``; the
C source writes the same double). The exact side therefore uses
``PI = Fraction(math.pi)``, that very double as an exact rational: the exact
side then computes exactly what the kernels approximate, and the only
difference from the true pi is one common relative factor of about 4e-17
(far below the 1e-13 tested). Comparing entry / pi instead would need a
rounded float division on the kernel side, which is worse.

The geometries: >= 1000 seeded random ones (``numpy.random.default_rng``,
fixed seed) plus the classes that stress the arithmetic: solid (r = 0),
nearly cylindrical (taper ratio 1 +- 1e-9), strongly tapered (ratio 10 and
0.1), thin-walled (t / R = 1e-4) and closed ends (Rj = rj = 0; Ri = ri = 0);
and a Hypothesis-drawn property test (derandomized) over small batches. All
with nonzero axial load and eccentricities. The whole batch is evaluated by
the kernels once; the exact side runs per geometry.
"""

from __future__ import annotations

import math
import warnings
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import Phase, given, settings
from hypothesis import strategies as st

from conegen import Cone, Material, element_matrices, load_tables
from conegen.element import MATRIX_NAMES, VECTOR_NAMES, c_backend
from conegen.generated import kernels

pytestmark = pytest.mark.verification

NAMES = MATRIX_NAMES + VECTOR_NAMES
TOLERANCE = 1e-13
SEED = 19850601
PI = Fraction(math.pi)  # the double the kernels use, exactly; see the module docstring
#: Every kernel input (the union of the generated kernels' inputs).
INPUTS = tuple(dict.fromkeys(k for table in load_tables().values() for k in table.inputs))
#: physical constant of each table, as kernel input names (Qc, Qs per unit Omega^2)
CONSTANTS = {"mu*A_i": ("rho",), "mu*I_i": ("rho",), "E*I_i": ("E",),
             "k*G*A_i": ("kappa", "G"), "P": ("P",), "Omega^2*mu*A_i": ("rho",)}


# --------------------------------------------------------------------------- geometries

def _log_uniform(rng, low, high, n):
    return 10.0 ** rng.uniform(np.log10(low), np.log10(high), n)


def _hollow(rng, outer, n, solid_share=0.25):
    """Inner radii below ``outer``: a share of them solid (0), else up to 0.95 outer."""
    fraction = rng.uniform(0.0, 0.95, n)
    fraction[rng.random(n) < solid_share] = 0.0
    return outer * fraction


def _radii(rng, kind, n):
    """(ri, Ri, rj, Rj) of one geometry class."""
    Ri = _log_uniform(rng, 1e-3, 1.0, n)
    if kind == "random":
        Rj = Ri * _log_uniform(rng, 0.2, 5.0, n)
        return _hollow(rng, Ri, n), Ri, _hollow(rng, Rj, n), Rj
    if kind == "solid":
        return np.zeros(n), Ri, np.zeros(n), Ri * _log_uniform(rng, 0.2, 5.0, n)
    if kind == "near_cylinder":
        ratio = 1.0 + rng.choice([-1e-9, 1e-9], n)
        ri = _hollow(rng, Ri, n)
        return ri, Ri, ri * ratio, Ri * ratio
    if kind in ("taper_10", "taper_0.1"):
        ratio = 10.0 if kind == "taper_10" else 0.1
        ri = _hollow(rng, Ri, n)
        return ri, Ri, ri * ratio, Ri * ratio
    if kind == "thin_wall":
        Rj = Ri * _log_uniform(rng, 0.5, 2.0, n)
        return Ri * (1 - 1e-4), Ri, Rj * (1 - 1e-4), Rj
    if kind == "closed_j":
        return _hollow(rng, Ri, n), Ri, np.zeros(n), np.zeros(n)
    if kind == "closed_i":
        return np.zeros(n), np.zeros(n), _hollow(rng, Ri, n), Ri
    raise AssertionError(kind)


def _loads(rng, n, scale):
    """Material, nonzero axial load (either sign) and nonzero eccentricities."""
    E = _log_uniform(rng, 1e9, 4e11, n)
    return {
        "length": _log_uniform(rng, 1e-2, 10.0, n),
        "E": E, "G": E / (2 * (1 + rng.uniform(0.2, 0.45, n))),
        "rho": _log_uniform(rng, 1e3, 2e4, n), "kappa": rng.uniform(0.5, 0.95, n),
        "P": rng.choice([-1.0, 1.0], n) * _log_uniform(rng, 1e1, 1e7, n),
        **{k: rng.choice([-1.0, 1.0], n) * scale * rng.uniform(0.01, 0.1, n)
           for k in ("e_i", "e_j", "f_i", "f_j")},
    }


CLASSES = {"random": 1000, "solid": 40, "near_cylinder": 60, "taper_10": 40, "taper_0.1": 40,
           "thin_wall": 40, "closed_j": 30, "closed_i": 30}


def make_batch(seed=SEED, classes=CLASSES):
    """Seeded geometries of every class as arrays, and the class of each element."""
    rng = np.random.default_rng(seed)
    parts, labels = [], []
    for kind, n in classes.items():
        ri, Ri, rj, Rj = _radii(rng, kind, n)
        parts.append({"ri": ri, "Ri": Ri, "rj": rj, "Rj": Rj,
                      **_loads(rng, n, np.maximum(Ri, Rj))})
        labels += [kind] * n
    batch = {k: np.concatenate([p[k] for p in parts]) for k in INPUTS}
    return batch, np.array(labels)


# --------------------------------------------------------------------------- kernels

def require_c_backend():
    """The C backend must really run here: a silent NumPy fallback would compare NumPy with itself."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            ok = c_backend.available()
        except RuntimeWarning as warning:
            pytest.fail(f"C backend unavailable: {warning}")
    assert ok


def evaluate(batch, backend):
    """Every generated array of the batch, flattened to (N, 144) / (N, 12)."""
    if backend == "c":
        require_c_backend()
    cones = Cone(batch["ri"], batch["Ri"], batch["rj"], batch["Rj"], batch["length"])
    material = Material(E=batch["E"], G=batch["G"], rho=batch["rho"],
                        shear_factor=batch["kappa"])
    m = element_matrices(cones, material, batch["P"],
                         (batch["e_i"], batch["e_j"], batch["f_i"], batch["f_j"]),
                         backend=backend)
    return {name: m[name].reshape(m.n, -1) for name in NAMES}


# --------------------------------------------------------------------------- exact side

def poly_mul(a, b):
    out = [Fraction(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += x * y
    return out


def exact_moments(ri, Ri, rj, Rj):
    """Coefficients of A(xi)/pi and I(xi)/pi, by expanding R^2 - r^2 and (R^4 - r^4)/4."""
    R2, r2 = poly_mul([Ri, Rj - Ri], [Ri, Rj - Ri]), poly_mul([ri, rj - ri], [ri, rj - ri])
    R4, r4 = poly_mul(R2, R2), poly_mul(r2, r2)
    return {"A": [x - y for x, y in zip(R2, r2)],
            "J": [(x - y) / 4 for x, y in zip(R4, r4)]}


def _monomial(text):
    """'a2*e_j' -> (2, 'e_j'); '1' -> (0, None): the section moment index and eccentricity."""
    index, eccentricity = 0, None
    for factor in text.split("*"):
        if factor[0] in "ad":
            index = int(factor[1:])
        elif factor != "1":
            eccentricity = factor
    return index, eccentricity


class ExactTable:
    """One coefficient table, evaluated exactly: constant l^(p+k) / D sum_m c_m S_m.

    The basis values S_m (section moments, times an eccentricity for Qc, Qs) are
    brought to one common denominator so that each entry is an integer dot
    product; the final int / int true division rounds correctly to a double.
    """

    def __init__(self, table):
        self.name = table.name
        self.family = "A" if "A_i" in table.constant else "J" if "I_i" in table.constant else None
        self.constant = CONSTANTS[table.constant]
        self.monomials = [_monomial(m) for m in table.monomials]
        self.size = 12 if table.is_vector else 144
        width = 1 if table.is_vector else 12
        self.entries = [((r - 1) * width + (c - 1), table.l_power + p, coefficients,
                         table.denominator)
                        for (r, c), (p, coefficients) in table.entries.items()]

    def evaluate(self, x, moments):
        if self.family is None:
            basis = [Fraction(1)] * len(self.monomials)
        else:
            basis = [moments[self.family][k] * (x[e] if e else 1) for k, e in self.monomials]
        common = math.lcm(*(b.denominator for b in basis))
        integers = [b.numerator * (common // b.denominator) for b in basis]
        scale = Fraction(1, common) * (PI if self.family else 1)
        for name in self.constant:
            scale *= x[name]
        factors, out = {}, np.zeros(self.size)
        for position, power, coefficients, denominator in self.entries:
            if power not in factors:
                q = scale * x["length"] ** power / denominator
                factors[power] = (q.numerator, q.denominator)
            numerator, divisor = factors[power]
            out[position] = numerator * sum(c * b for c, b in zip(coefficients, integers)) / divisor
        return out


EXACT_TABLES = {name: ExactTable(table) for name, table in load_tables().items()}


def exact_inputs(batch, index):
    return {k: Fraction(float(batch[k][index])) for k in INPUTS}


def exact_arrays(batch, indices=None):
    """Every array of every element (or of ``indices``) from the tables, exactly rounded."""
    indices = range(batch["length"].shape[0]) if indices is None else indices
    out = {name: [] for name in NAMES}
    for i in indices:
        x = exact_inputs(batch, i)
        moments = exact_moments(x["ri"], x["Ri"], x["rj"], x["Rj"])
        for name in NAMES:
            out[name].append(EXACT_TABLES[name].evaluate(x, moments))
    return {name: np.array(v) for name, v in out.items()}


# --------------------------------------------------------------------------- comparison

def relative_errors(actual, exact):
    """Per element: max |actual - exact| / max |exact| (absolute where exact is all zero)."""
    scale = np.abs(exact).max(axis=1)
    error = np.abs(actual - exact).max(axis=1)
    return np.where(scale > 0, error / np.where(scale > 0, scale, 1.0), error)


def error_summary(errors, labels):
    return {kind: float(errors[labels == kind].max()) for kind in dict.fromkeys(labels)}


def assert_agree(actual, exact, labels, what):
    errors = relative_errors(actual, exact)
    assert np.isfinite(actual).all(), f"{what}: non-finite output"
    worst = int(np.argmax(errors))
    assert errors[worst] <= TOLERANCE, (
        f"{what}: relative error {errors[worst]:.3e} at element {worst} ({labels[worst]}); "
        f"per class {error_summary(errors, labels)}")
    return errors


@pytest.fixture(scope="module")
def batch():
    return make_batch()


@pytest.fixture(scope="module")
def computed(batch):
    values, labels = batch
    return {"numpy": evaluate(values, "numpy"), "c": evaluate(values, "c"),
            "exact": exact_arrays(values)}


def test_batch_covers_the_classes(batch):
    values, labels = batch
    assert labels.shape[0] >= 1000 + 7 * 30
    assert set(labels) == set(CLASSES)
    assert np.all(values["P"] != 0) and all(np.all(values[k] != 0) for k in ("e_i", "e_j", "f_i", "f_j"))
    assert np.all(values["ri"][labels == "solid"] == 0)
    closed_i = labels == "closed_i"
    assert np.all(values["Ri"][closed_i] == 0) and np.all(values["ri"][closed_i] == 0)


@pytest.mark.parametrize("backend", ["numpy", "c"])
@pytest.mark.parametrize("name", NAMES)
def test_kernels_equal_exact_tables(computed, batch, name, backend):
    assert_agree(computed[backend][name], computed["exact"][name], batch[1], f"{backend} {name}")


@pytest.mark.parametrize("name", NAMES)
def test_c_equals_numpy(computed, batch, name):
    assert_agree(computed["c"][name], computed["numpy"][name], batch[1], f"C vs NumPy {name}")


def test_exact_side_is_not_trivial(computed, batch):
    """Guard the guard: the exact tables are nonzero where expected and see the eccentricity."""
    exact = computed["exact"]
    for name in NAMES:
        assert np.all(np.abs(exact[name]).max(axis=1) > 0), name
    assert np.count_nonzero(exact["KS"][0]) == 8 and np.count_nonzero(exact["MT"][0]) == 72


# --------------------------------------------------------------------------- section moments

def _c_section_moments(values):
    require_c_backend()
    ffi, lib = c_backend.library()
    a, j = ffi.new("double[3]"), ffi.new("double[5]")
    out = []
    for ri, Ri, rj, Rj in zip(values["ri"], values["Ri"], values["rj"], values["Rj"]):
        lib.conegen_section_moments(ri, Ri, rj, Rj, a, j)
        out.append(list(a) + list(j))
    return np.array(out)


#: classes whose inner and outer radii taper alike, so no moment is a near-cancellation
UNIFORM_TAPER = ("solid", "near_cylinder", "taper_10", "taper_0.1", "closed_j", "closed_i")


def test_section_moments_have_full_relative_accuracy(batch):
    """Each A_m, J_m to ~1e-14 of ITSELF: dR, dr ~ 1e-9 R (near-cylindrical) or
    t ~ 1e-4 R (thin wall) must not cancel; a naive expansion of R^2 - r^2 would
    lose 9 digits in A_1, A_2 of a near-cylinder."""
    values, labels = batch
    keep = np.isin(labels, UNIFORM_TAPER + ("thin_wall",))
    sub = {k: v[keep] for k, v in values.items()}
    exact = []
    for i in range(int(keep.sum())):
        x = exact_inputs(sub, i)
        m = exact_moments(x["ri"], x["Ri"], x["rj"], x["Rj"])
        exact.append([float(PI * v) for v in m["A"] + m["J"]])
    exact = np.array(exact)
    A, J = kernels.section_moments(sub["ri"], sub["Ri"], sub["rj"], sub["Rj"])
    for what, actual in (("numpy", np.column_stack(A + J)), ("c", _c_section_moments(sub))):
        error = np.abs(actual - exact) / np.where(exact != 0, np.abs(exact), 1.0)
        # the thin wall's higher moments are sums of unlike-signed parts: scale by J_0
        thin = labels[keep] == "thin_wall"
        error[thin, 3:] = np.abs(actual - exact)[thin, 3:] / np.abs(exact[thin, 3:4])
        assert error.max() <= 1e-14 * 8, (what, float(error.max()), labels[keep][error.max(axis=1).argmax()])


# --------------------------------------------------------------------------- hypothesis

def _geometry():
    radius = st.floats(1e-3, 1.0)
    inner = st.one_of(st.just(0.0), st.floats(0.0, 0.99), st.just(1 - 1e-4))
    ratio = st.one_of(st.floats(0.1, 10.0), st.sampled_from([1.0, 1 + 1e-9, 1 - 1e-9, 10.0, 0.1]))
    closed = st.sampled_from([None, None, None, "i", "j"])
    signed = lambda lo, hi: st.tuples(st.sampled_from([-1.0, 1.0]), st.floats(lo, hi)).map(
        lambda t: t[0] * t[1])
    return st.fixed_dictionaries({
        "R": radius, "inner_i": inner, "inner_j": inner, "ratio": ratio, "closed": closed,
        "length": st.floats(1e-2, 10.0), "E": st.floats(1e9, 4e11), "nu": st.floats(0.2, 0.45),
        "rho": st.floats(1e3, 2e4), "kappa": st.floats(0.5, 0.95), "P": signed(1.0, 1e7),
        **{k: signed(1e-6, 1e-1) for k in ("e_i", "e_j", "f_i", "f_j")},
    })


def _to_batch(drawn):
    rows = []
    for g in drawn:
        Ri, Rj = g["R"], g["R"] * g["ratio"]
        ri, rj = Ri * g["inner_i"], Rj * g["inner_j"]
        if g["closed"] == "i":
            ri = Ri = 0.0
        elif g["closed"] == "j":
            rj = Rj = 0.0
        rows.append({"ri": ri, "Ri": Ri, "rj": rj, "Rj": Rj, "G": g["E"] / (2 * (1 + g["nu"])),
                     **{k: g[k] for k in ("length", "E", "rho", "kappa", "P",
                                          "e_i", "e_j", "f_i", "f_j")}})
    return {k: np.array([r[k] for r in rows]) for k in INPUTS}


# No shrinking: a failing batch reports its worst element. 90 batches of 8..16
# geometries: about 1100 hypothesis geometries on top of the seeded batch.
@settings(derandomize=True, max_examples=90, deadline=None, database=None,
          phases=(Phase.explicit, Phase.reuse, Phase.generate))
@given(st.lists(_geometry(), min_size=8, max_size=16))
def test_kernels_equal_exact_tables_hypothesis(drawn):
    values = _to_batch(drawn)
    labels = np.array(["hypothesis"] * len(drawn))
    exact = exact_arrays(values)
    numeric = {"numpy": evaluate(values, "numpy"), "c": evaluate(values, "c")}
    for backend, arrays in numeric.items():
        for name in NAMES:
            assert_agree(arrays[name], exact[name], labels, f"{backend} {name}")


# --------------------------------------------------------------------------- SymPy, independent of the tables

def _sympy_sample(values, labels, per_class=2):
    """Indices: a few of every class with a nonzero left-end area (A_i, I_i divide there)."""
    picks = []
    for kind in dict.fromkeys(labels):
        if kind != "closed_i":
            picks += list(np.flatnonzero(labels == kind)[:per_class + (6 if kind == "random" else 0)])
    return picks


def sympy_section(ri, Ri, rj, Rj):
    """A_i, I_i (with pi = PI) and a1, a2, d1..d4 of eqs (3)-(4), by SymPy polynomial expansion.

    (Not ``conftest.section_from_radii``: its ``sp.nsimplify`` turns some
    Rationals with large denominators into surds.)"""
    import sympy as sp

    xi = sp.Symbol("xi")
    R, r = Ri + (Rj - Ri) * xi, ri + (rj - ri) * xi
    area = sp.Poly(sp.expand(R**2 - r**2), xi).all_coeffs()[::-1]
    inertia = sp.Poly(sp.expand(R**4 - r**4), xi).all_coeffs()[::-1]
    area += [sp.Integer(0)] * (3 - len(area))
    inertia += [sp.Integer(0)] * (5 - len(inertia))
    pi = sp.Rational(PI)
    a = {f"a{k}": area[k] / area[0] for k in (1, 2)}
    d = {f"d{k}": inertia[k] / inertia[0] for k in (1, 2, 3, 4)}
    return pi * area[0], pi * inertia[0] / 4, a, d


def sympy_arrays(values, index, matrices):
    """Every generated array of one element from ElementMatrix.exact at Rational inputs."""
    import sympy as sp

    from derive.energy import ECCENTRICITY
    from derive.kinematics import l
    from derive.section import AREA_COEFFICIENTS, INERTIA_COEFFICIENTS

    x = {k: sp.Rational(Fraction(float(values[k][index]))) for k in INPUTS}
    A_i, I_i, a, d = sympy_section(x["ri"], x["Ri"], x["rj"], x["Rj"])
    subs = {l: x["length"], **{s: a[str(s)] for s in AREA_COEFFICIENTS},
            **{s: d[str(s)] for s in INERTIA_COEFFICIENTS},
            **{s: x[str(s)] for s in ECCENTRICITY}}
    constants = {"mu*A_i": x["rho"] * A_i, "mu*I_i": x["rho"] * I_i, "E*I_i": x["E"] * I_i,
                 "k*G*A_i": x["kappa"] * x["G"] * A_i, "P": x["P"],
                 "Omega^2*mu*A_i": x["rho"] * A_i}
    out = {}
    for name in NAMES:
        matrix = matrices[name].exact.xreplace(subs) * constants[matrices[name].term.constant]
        assert all(v.is_Rational for v in matrix), name
        out[name] = np.array([float(v) for v in matrix])
    return out


def test_kernels_equal_sympy_exact_matrices(computed, batch, elements):
    values, labels = batch
    picks = _sympy_sample(values, labels)
    assert len(picks) >= 20
    reference = [sympy_arrays(values, i, elements) for i in picks]
    for name in NAMES:
        expected = np.array([r[name] for r in reference])
        for source in ("exact", "numpy", "c"):
            assert_agree(computed[source][name][picks], expected, labels[picks],
                         f"{source} vs SymPy {name}")
