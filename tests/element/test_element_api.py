"""The runtime element API: validation, shapes, condensation, chunking, frames, CLI."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from conegen import (CONDENSED_DOFS, DOF_NAMES, Cone, Material, element_equations,
                     element_matrices, iter_element_matrices)
from conegen.element import MATRIX_NAMES, VECTOR_NAMES

GOOD_CONE = dict(ri=0.01, Ri=0.03, rj=0.012, Rj=0.02, length=0.1)
GOOD_MATERIAL = dict(E=2.1e11, G=8.1e10, rho=7850.0, shear_factor=0.8)
ECC = (1e-4, -2e-4, 3e-5, 5e-5)


def batch_cones(n=7, seed=3):
    rng = np.random.default_rng(seed)
    Ri = rng.uniform(0.02, 0.05, n)
    Rj = Ri * rng.uniform(0.5, 2.0, n)
    return Cone(Ri * rng.uniform(0, 0.8, n), Ri, Rj * rng.uniform(0, 0.8, n), Rj,
                rng.uniform(0.05, 0.3, n))


def material(**changes):
    return Material(**{**GOOD_MATERIAL, **changes})


def matrices(cones=None, **options):
    cones = batch_cones() if cones is None else cones
    options.setdefault("axial_load", 1.5e4)
    options.setdefault("eccentricity", ECC)
    return element_matrices(cones, material(), **options)


# --------------------------------------------------------------------------- validation

BAD_CONES = [
    ({"ri": -0.001}, "Cone.ri"), ({"Ri": -0.03}, "Cone.r"), ({"rj": float("nan")}, "Cone.rj"),
    ({"Rj": float("inf")}, "Cone.Rj"), ({"ri": 0.03}, "Cone.ri"), ({"ri": 0.05}, "Cone.ri"),
    ({"rj": 0.02}, "Cone.rj"), ({"length": 0.0}, "Cone.length"),
    ({"length": -1.0}, "Cone.length"), ({"length": float("nan")}, "Cone.length"),
    ({"ri": 0.0, "Ri": 0.0, "rj": 0.0, "Rj": 0.0}, "Cone.Ri"), ({"Ri": "abc"}, "Cone.Ri"),
]


@pytest.mark.parametrize("change, field", BAD_CONES)
def test_bad_cone_names_the_field(change, field):
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        Cone(**{**GOOD_CONE, **change})


@pytest.mark.parametrize("field", ["E", "G", "rho", "shear_factor"])
@pytest.mark.parametrize("value", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_material_names_the_field(field, value):
    with pytest.raises(ValueError, match=rf"Material\.{field}"):
        material(**{field: value})


@pytest.mark.parametrize("field", ["ri", "Ri", "rj", "Rj", "length"])
def test_bad_value_in_a_batch_names_field_and_element(field):
    values = {k: np.full(5, v) for k, v in GOOD_CONE.items()}
    values[field][3] = -1.0
    with pytest.raises(ValueError, match=rf"Cone\.{field}.*element 3"):
        Cone(**values)


def test_bad_material_in_a_batch_names_the_element():
    with pytest.raises(ValueError, match=r"Material\.rho.*element 2"):
        material(rho=[1.0, 2.0, -3.0, 4.0])


def test_mismatched_lengths_raise():
    with pytest.raises(ValueError, match=r"Cone\.\w+: length"):
        Cone(ri=[0.0, 0.0], Ri=[1.0, 1.0, 1.0], rj=0.0, Rj=1.0, length=1.0)
    cones = batch_cones(4)
    with pytest.raises(ValueError, match=r"Material\.E"):
        element_matrices(cones, material(E=[1e11, 2e11]))
    with pytest.raises(ValueError, match="axial_load"):
        element_matrices(cones, material(), axial_load=[1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"eccentricity\.e_j"):
        element_matrices(cones, material(), eccentricity=(0.0, [1.0, 2.0], 0.0, 0.0))


@pytest.mark.parametrize("kwargs, field", [
    ({"axial_load": float("nan")}, "axial_load"),
    ({"eccentricity": (0.0, 0.0, float("inf"), 0.0)}, r"eccentricity\.f_i"),
    ({"eccentricity": (0.0, 0.0)}, "eccentricity"),
    ({"backend": "fortran"}, "backend"),
    ({"names": ("MT", "XX")}, "names"),
])
def test_bad_options_name_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        element_matrices(batch_cones(2), material(), **kwargs)


# --------------------------------------------------------------------------- shapes and values

def test_shapes_dofs_and_finiteness():
    n = 7
    m = matrices()
    assert m.dofs == DOF_NAMES and len(DOF_NAMES) == 12 and not m.condensed
    assert set(m) == set(MATRIX_NAMES + VECTOR_NAMES + ("KC",))
    for name in MATRIX_NAMES + ("KC",):
        assert m[name].shape == (n, 12, 12), name
    for name in VECTOR_NAMES:
        assert m[name].shape == (n, 12), name
    assert all(np.isfinite(a).all() for a in m.values())
    np.testing.assert_array_equal(m["KC"], m["KCB"] + m["KCS"])
    c = matrices(condense_shear=True)
    assert c.condensed and c.dofs == CONDENSED_DOFS == DOF_NAMES[:8]
    for name, array in c.items():
        assert array.shape == ((n, 8, 8) if name not in VECTOR_NAMES else (n, 8)), name
        assert np.isfinite(array).all()


def test_degenerate_geometries_are_finite():
    cones = Cone(ri=[0.0, 0.0, 0.01, 0.0299999], Ri=[0.03, 0.0, 0.03, 0.03],
                 rj=[0.0, 0.01, 0.0, 0.0199999], Rj=[0.0, 0.02, 0.0, 0.02], length=0.1)
    for condensed in (False, True):
        m = matrices(cones, condense_shear=condensed)
        assert all(np.isfinite(a).all() for a in m.values())


def test_condensation_equals_a_dense_solve():
    m = matrices()
    c = matrices(condense_shear=True)
    p, s = slice(0, 8), slice(8, 12)
    for e in range(m.n):
        K = m["KB"][e] + m["KS"][e] + m["KA"][e]
        # independent: partitioned inverse of the full stiffness, then X_c = T^T X T
        T = np.vstack([np.eye(8), -np.linalg.inv(K[s, s]) @ K[s, p]])
        for name in MATRIX_NAMES + ("KC",):
            expected = T.T @ m[name][e] @ T
            np.testing.assert_allclose(c[name][e], expected, rtol=1e-9,
                                       atol=1e-11 * np.abs(expected).max(), err_msg=name)
        for name in VECTOR_NAMES:
            np.testing.assert_allclose(c[name][e], T.T @ m[name][e], rtol=1e-9,
                                       atol=1e-11 * np.abs(m[name][e]).max(), err_msg=name)
        # the condensed stiffness is the Schur complement: the shear DOFs at rest
        schur = K[p, p] - K[p, s] @ np.linalg.solve(K[s, s], K[s, p])
        condensed_K = c["KB"][e] + c["KS"][e] + c["KA"][e]
        np.testing.assert_allclose(condensed_K, schur, rtol=1e-9, atol=1e-9 * np.abs(schur).max())


@pytest.mark.parametrize("chunk", [1, 3, 7, 100])
def test_iter_chunks_equal_one_shot(chunk):
    cones = batch_cones(7)
    loads = np.linspace(-1e4, 1e4, 7)
    ecc = (np.linspace(0, 1e-4, 7), 2e-4, np.linspace(-1e-4, 0, 7), 0.0)
    full = element_matrices(cones, material(rho=np.linspace(7000, 8000, 7)), loads, ecc)
    seen = 0
    for sl, part in iter_element_matrices(cones, material(rho=np.linspace(7000, 8000, 7)),
                                          loads, ecc, chunk=chunk):
        assert part.n == sl.stop - sl.start <= chunk and sl.start == seen
        seen = sl.stop
        for name in full:
            np.testing.assert_array_equal(part[name], full[name][sl], err_msg=name)
    assert seen == 7
    with pytest.raises(ValueError, match="chunk"):
        next(iter_element_matrices(cones, material(), chunk=0))


# --------------------------------------------------------------------------- frames

QUARTER = np.kron(np.eye(6), np.array([[0.0, -1.0], [1.0, 0.0]]))


def test_derived_identities_of_the_arrays():
    """Qs = N Qc, G = 2 MR N (gyroscopic from the polar inertia I_p = 2 I), KC = (KB + KS) N."""
    m = matrices()
    scale = lambda a: 1e-12 * np.abs(a).max()
    np.testing.assert_allclose(m["Qs"], m["Qc"] @ QUARTER.T, atol=scale(m["Qc"]))
    np.testing.assert_allclose(m["G"], 2 * m["MR"] @ QUARTER, atol=scale(m["MR"]))
    np.testing.assert_allclose(m["KC"], (m["KB"] + m["KS"]) @ QUARTER,
                               atol=scale(m["KB"] + m["KS"]))


def _rotation(angle):
    return np.cos(angle) * np.eye(12) + np.sin(angle) * QUARTER


def test_rotating_frame_is_the_fixed_frame_transformed():
    """For q = R(Omega t) p with any p(t), the fixed-frame residual equals R times the
    rotating-frame residual (no damping: eta = 0), at a random time."""
    m = matrices(batch_cones(1))
    spin, t = 313.0, 0.0123
    fixed_eq = element_equations(m, spin, frame="fixed")
    rot_eq = element_equations(m, spin, frame="rotating")
    assert fixed_eq.forcing_frequency == spin and rot_eq.forcing_frequency == 0.0
    fixed = {k: getattr(fixed_eq, k)[0] for k in ("M", "C", "K", "Fc", "Fs")}
    rot = {k: getattr(rot_eq, k)[0] for k in ("M", "C", "K", "Fc", "Fs")}
    assert not rot["Fs"].any()
    rng = np.random.default_rng(5)
    p, dp, ddp = rng.normal(size=(3, 12))
    R, N = _rotation(spin * t), QUARTER
    q = R @ p
    dq = R @ (dp + spin * N @ p)
    ddq = R @ (ddp + 2 * spin * N @ dp + spin**2 * N @ N @ p)
    residual_fixed = (fixed["M"] @ ddq + fixed["C"] @ dq + fixed["K"] @ q
                      - fixed["Fc"] * np.cos(spin * t) - fixed["Fs"] * np.sin(spin * t))
    residual_rot = rot["M"] @ ddp + rot["C"] @ dp + rot["K"] @ p - rot["Fc"]
    np.testing.assert_allclose(residual_fixed, R @ residual_rot,
                               atol=1e-9 * np.abs(residual_fixed).max())


def test_element_equations_fixed_frame():
    m = matrices(batch_cones(2))
    spin = 50.0
    eq = element_equations(m, spin, eta_v=1e-4)
    np.testing.assert_array_equal(eq.M, m["MT"] + m["MR"])
    np.testing.assert_allclose(eq.C, 1e-4 * (m["KB"] + m["KS"]) - spin * m["G"])
    np.testing.assert_allclose(eq.K, m["KB"] + m["KS"] + m["KA"] - 1e-4 * spin * m["KC"])
    np.testing.assert_allclose(eq.Fs, spin**2 * m["Qs"])
    with pytest.raises(ValueError, match="whirl"):
        element_equations(m, spin, eta_h=0.01)
    with pytest.raises(ValueError, match="frame"):
        element_equations(m, spin, frame="inertial")


# --------------------------------------------------------------------------- CLI

CLI_ARGS = ["--ri", "0.01", "--Ri", "0.03", "--rj", "0.012", "--Rj", "0.02", "--length", "0.1",
            "--E", "2.1e11", "--G", "8.1e10", "--rho", "7850", "--shear-factor", "0.8",
            "--axial-load", "1000", "--e-i", "1e-4", "--f-j", "2e-4"]


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "conegen", "element", *args],
                          capture_output=True, text=True, timeout=120)


def _max_rel(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300))


def test_cli_json_numpy_and_c_agree():
    outputs = {}
    for backend in ("numpy", "c"):
        result = run_cli(*CLI_ARGS, "--backend", backend, "--json")
        assert result.returncode == 0, result.stderr
        assert "unavailable" not in result.stderr  # really the C backend
        outputs[backend] = json.loads(result.stdout)
    numpy_out, c_out = outputs["numpy"], outputs["c"]
    assert set(numpy_out) == {"dofs", "matrices", "vectors"}
    assert numpy_out["dofs"] == list(DOF_NAMES)
    assert set(numpy_out["matrices"]) == set(MATRIX_NAMES + ("KC",))
    assert set(numpy_out["vectors"]) == set(VECTOR_NAMES)
    for group in ("matrices", "vectors"):
        for name, value in numpy_out[group].items():
            assert _max_rel(c_out[group][name], value) <= 1e-13, name
    reference = matrices(Cone(0.01, 0.03, 0.012, 0.02, 0.1), axial_load=1000.0,
                         eccentricity=(1e-4, 0.0, 0.0, 2e-4))
    np.testing.assert_array_equal(np.array(numpy_out["matrices"]["KB"]), reference["KB"][0])


@pytest.mark.parametrize("change, field", [
    (("--length", "-1"), "Cone.length"), (("--ri", "abc"), "--ri"),
    (("--ri", "0.05"), "Cone.ri"), (("--E", "0"), "Material.E"),
    (("--rho", "nan"), "Material.rho"),
])
def test_cli_bad_input_is_one_line_exit_2(change, field):
    args = list(CLI_ARGS)
    i = args.index(change[0])
    args[i + 1] = change[1]
    result = run_cli(*args, "--json")
    assert result.returncode == 2
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and field in lines[0] and "Traceback" not in result.stderr, result.stderr


def test_runtime_needs_neither_sympy_nor_jinja2():
    code = textwrap.dedent("""
        import sys
        sys.modules["sympy"] = None
        sys.modules["jinja2"] = None
        import numpy as np
        from conegen import Cone, Material, element_matrices
        m = element_matrices(Cone(0.0, 0.03, 0.01, 0.02, 0.1), Material(2e11, 8e10, 7800, 0.8),
                             1e3, (1e-4, 0, 0, 0), condense_shear=True)
        assert all(np.isfinite(a).all() for a in m.values())
        assert "sympy" not in {k for k, v in sys.modules.items() if v is not None}
        print("ok")
    """)
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0 and result.stdout.strip() == "ok", result.stderr


def test_cylinder_constructor_is_a_cone_with_equal_ends() -> None:
    from conegen import Cone

    c = Cone.cylinder([0.0, 0.01], 0.03, 0.2)
    assert c.n == 2
    assert np.array_equal(c.ri, c.rj) and np.array_equal(c.Ri, c.Rj)


def test_rotating_frame_damping_is_coriolis_plus_internal_damping() -> None:
    """2 Omega (MT + MR) N - Omega G = Omega MTC: rotatory Coriolis and gyroscopic cancel (I_p = 2 I)."""
    from conegen import Cone, Material, element_equations, element_matrices

    m = element_matrices(Cone(0.01, 0.04, 0.02, 0.03, 0.25), Material(2.1e11, 8.1e10, 7800.0, 0.85))
    spin, eta = 310.0, 2e-4
    rotating = element_equations(m, spin, eta_v=eta, frame="rotating")
    expected = spin * m["MTC"] + eta * (m["KB"] + m["KS"])
    scale = np.abs(expected).max()
    assert np.abs(rotating.C - expected).max() <= 1e-13 * scale
