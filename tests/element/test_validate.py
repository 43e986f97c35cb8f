"""Hardened inputs of the element API: types, copies, range of double precision, indexing,
names, immutable results, and the seams the rotor layer uses (one validation path,
element_equations). Each test reproduces a reported fault (issue 6) and its siblings."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from conegen import (Cone, Material, element_equations, element_matrices,
                     iter_element_matrices)
from conegen.element import ALL_NAMES, MATRIX_NAMES, VECTOR_NAMES, ElementEquations, InvalidInputType
from conegen.element.validate import InvalidValue
from conegen.element.kernels import evaluate
from conegen.element.matrices import _prepare

GOOD_CONE = dict(ri=0.01, Ri=0.03, rj=0.012, Rj=0.02, length=0.1)
STEEL = dict(E=2.1e11, G=8.1e10, rho=7850.0, shear_factor=0.8)
ECC = (1e-4, -2e-4, 3e-5, 5e-5)
BACKENDS = ("numpy", "c")


def steel(**changes) -> Material:
    return Material(**{**STEEL, **changes})


def batch(n: int, **scaled) -> Cone:
    """n copies of GOOD_CONE, with element k of some fields multiplied: scaled={field: (k, factor)}."""
    fields = {k: np.full(n, v) for k, v in GOOD_CONE.items()}
    for key, (k, factor) in scaled.items():
        fields[key][k] *= factor
    return Cone(**fields)


def no_warnings(function):
    """Call function with every warning an error: the result, or the exception it raised."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return function()


# --------------------------------------------------------------------------- copies

def test_material_copies_its_inputs_and_never_freezes_the_callers():
    E = np.full(3, 2e11)
    material = Material(E, 8e10, 7800.0, 0.8)
    assert E.flags.writeable and material.E is not E
    E[0] = -1.0  # the caller's array changes: the material does not
    assert material.E[0] == 2e11
    base = np.full(3, 2e11)
    view = Material(base[:], 8e10, 7800.0, 0.8)
    base[1] = -5.0  # a view of a mutable base, changed after validation
    assert (view.E > 0).all()
    with pytest.raises(ValueError):
        material.E[0] = 1.0  # read-only
    with pytest.raises(ValueError, match="read-only"):
        view.rho[0] = 1.0


def test_cone_copies_its_inputs():
    length = np.full(2, 0.1)
    cones = Cone(0.0, 0.03, 0.0, 0.02, length)
    length[0] = -1.0
    assert cones.length[0] == 0.1 and length.flags.writeable


def test_material_fields_of_different_lengths_raise():
    with pytest.raises(ValueError, match=r"Material\.rho: length 2 does not match the 3 elements"):
        Material([1e11, 2e11, 3e11], 8e10, [7800.0, 7900.0], 0.8)


# --------------------------------------------------------------------------- accepted types

BAD_TYPES = [
    ("0.01", "string"), (b"0.01", "bytes"), (True, "bool"), (np.bool_(False), "NumPy bool"),
    (None, "None"), (1 + 0j, "complex"), (np.array([0.01 + 0j]), "complex array"),
    (np.array(["0.01"]), "string array"), (np.array([True]), "bool array"),
    ([0.01, "0.02"], "mixed list"), ([0.01, None], "list with None"), ({0.01}, "set"),
    ((x for x in [0.01]), "generator"), (object(), "object"),
]


@pytest.mark.parametrize("value, what", BAD_TYPES, ids=[w for _, w in BAD_TYPES])
@pytest.mark.parametrize("field", ["ri", "length"])
def test_a_value_that_is_not_a_real_number_is_a_type_error_naming_the_field(field, value, what):
    with pytest.raises(TypeError, match=rf"Cone\.{field}"):
        Cone(**{**GOOD_CONE, field: value})
    with pytest.raises(ValueError, match=rf"Cone\.{field}"):  # InvalidInputType is a ValueError too
        Cone(**{**GOOD_CONE, field: value})


@pytest.mark.parametrize("value, what", BAD_TYPES, ids=[w for _, w in BAD_TYPES])
def test_bad_types_elsewhere_name_the_field(value, what):
    with pytest.raises(InvalidInputType, match=r"Material\.E"):
        steel(E=value)
    cones = batch(2)
    with pytest.raises(InvalidInputType, match="axial_load"):
        element_matrices(cones, steel(), axial_load=value)
    with pytest.raises(InvalidInputType, match=r"eccentricity\.f_i"):
        element_matrices(cones, steel(), eccentricity=(0.0, 0.0, value, 0.0))


@pytest.mark.parametrize("value", [0.01, 1, np.float32(0.01), np.int64(1), np.float64(0.01),
                                   np.array(0.01), [0.01], (0.01,), np.array([0.01]),
                                   np.array([1], dtype=np.uint8)])
def test_real_numbers_of_every_kind_are_accepted(value):
    cones = Cone(**{**GOOD_CONE, "length": value})
    assert cones.length.dtype == np.float64 and cones.length[0] == float(np.asarray(value).ravel()[0])


def test_python_integers_beyond_double_precision_are_a_range_error():
    for value in (10**400, [1, 10**400]):
        with pytest.raises(ValueError, match=r"Cone\.length: out of range: too large"):
            Cone(**{**GOOD_CONE, "length": value})


def test_two_dimensional_values_are_rejected():
    with pytest.raises(ValueError, match=r"Cone\.Ri: must be a scalar or a 1-D array, got shape \(2, 1\)"):
        Cone(**{**GOOD_CONE, "Ri": [[0.03], [0.04]]})


@pytest.mark.parametrize("eccentricity, error, pattern", [
    (0.0, InvalidInputType, "eccentricity: expected a tuple"),
    (None, InvalidInputType, "eccentricity: expected a tuple"),
    ((x for x in range(4)), InvalidInputType, "eccentricity: expected a tuple"),
    ("1234", InvalidInputType, "eccentricity: expected a tuple"),
    ((0.0, 0.0, 0.0), ValueError, r"eccentricity: expected \(e_i, e_j, f_i, f_j\), got 3"),
    ((0.0,) * 5, ValueError, r"eccentricity: expected \(e_i, e_j, f_i, f_j\), got 5"),
    (np.zeros((4, 4)), InvalidInputType, r"ambiguous"),
    (np.zeros((4, 3)), InvalidInputType, r"ambiguous"),
    ((0.0, "1e-4", 0.0, 0.0), InvalidInputType, r"eccentricity\.e_j"),
])
def test_bad_eccentricity(eccentricity, error, pattern):
    with pytest.raises(error, match=pattern):
        element_matrices(batch(4), steel(), eccentricity=eccentricity)


def test_eccentricity_as_a_tuple_of_arrays_or_a_1d_array():
    cones = batch(3)
    e_i = np.array([1e-4, 2e-4, 3e-4])
    as_tuple = element_matrices(cones, steel(), eccentricity=(e_i, 0.0, 0.0, 1e-5))
    for k in range(3):
        single = element_matrices(cones[k], steel(), eccentricity=np.array([e_i[k], 0.0, 0.0, 1e-5]))
        np.testing.assert_array_equal(as_tuple["Qc"][k], single["Qc"][0])


# --------------------------------------------------------------------------- range of double precision

@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("n, k", [(6, 4), (5000, 3000), (5000, 4999)])
def test_overflow_names_the_right_element_with_one_clean_error(backend, n, k):
    cones = batch(n, ri=(k, 1e80), Ri=(k, 1e80), rj=(k, 1e80), Rj=(k, 1e80))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with pytest.raises(ValueError, match=rf"Cone\.R[ij]: out of range \(element {k}: .*overflow"):
            element_matrices(cones, steel(), backend=backend)
    assert not caught, [str(w.message) for w in caught]
    # and under warnings-as-errors it is still the ValueError, not a RuntimeWarning
    with pytest.raises(ValueError, match=rf"element {k}"):
        no_warnings(lambda: element_matrices(cones, steel(), backend=backend))


@pytest.mark.parametrize("backend", BACKENDS)
def test_underflow_is_an_error_like_overflow(backend):
    tiny = {key: (2, 1e-80) for key in ("ri", "Ri", "rj", "Rj", "length")}
    with pytest.raises(ValueError, match=r"out of range \(element 2: .*underflow"):
        no_warnings(lambda: element_matrices(batch(6, **tiny), steel(), backend=backend))


@pytest.mark.parametrize("change, field, direction", [
    ({"length": 1e-300}, r"Cone\.length", "overflow"), ({"length": 1e200}, r"Cone\.length", "(overflow|underflow)"),
    ({"Ri": 1e-160, "ri": 0.0, "Rj": 1e-160, "rj": 0.0}, r"Cone\.R[ij]", "underflow"),
])
def test_the_message_says_which_input_is_out_of_range(change, field, direction):
    with pytest.raises(ValueError, match=rf"{field}: out of range .* would {direction}") as info:
        element_matrices(Cone(**{**GOOD_CONE, **change}), steel())
    assert "too large" not in str(info.value)


@pytest.mark.parametrize("kwargs, field", [
    ({"axial_load": 1e300}, "axial_load"), ({"eccentricity": (0.0, 0.0, 0.0, 1e305)}, r"eccentricity\.f_j"),
    ({"material": {"E": 1e306}}, r"Material\.E"), ({"material": {"rho": 1e-300}}, r"Material\.rho"),
    ({"material": {"G": 1e306}}, r"Material\.G"),
])
def test_material_load_and_eccentricity_out_of_range(kwargs, field):
    material = steel(**kwargs.pop("material", {}))
    with pytest.raises(ValueError, match=rf"{field}: out of range"):
        no_warnings(lambda: element_matrices(Cone(**GOOD_CONE), material, **kwargs))


@pytest.mark.parametrize("shear_factor, G, direction", [(1e300, 8.1e10, "overflow"), (1e-300, 1e-20, "underflow")])
def test_a_shear_stiffness_beyond_double_precision_is_an_error_without_warnings(shear_factor, G, direction):
    """G k out of double precision (G and k each inside it): the range check names the shear factor,
    and no RuntimeWarning (overflow in multiply) leaks on the way."""
    material = steel(shear_factor=shear_factor, G=G)
    with pytest.raises(ValueError, match=rf"Material\.shear_factor: out of range .* would {direction}"):
        no_warnings(lambda: element_matrices(Cone(**GOOD_CONE), material))


@pytest.mark.parametrize("make, field, element, reason", [
    (lambda: element_matrices(batch(5, Ri=(3, 1e120), Rj=(3, 1e120)), steel()), "Cone.Ri", 3, "would overflow"),
    (lambda: element_matrices(Cone(**GOOD_CONE), steel(E=1e306)), "Material.E", 0, "would overflow"),
    (lambda: Cone(**{**GOOD_CONE, "length": [0.1, -0.1]}), "Cone.length", 1, "must be > 0"),
])
def test_a_rejected_value_names_its_field_and_element_as_attributes(make, field, element, reason):
    """InvalidValue (a ValueError) holds the field, the element and the reason: the rotor layer
    names them as a model file does (the table and the key)."""
    with pytest.raises(InvalidValue) as caught:
        make()
    assert (caught.value.field, caught.value.element) == (field, element) and reason in caught.value.reason
    assert str(caught.value).startswith(f"{field}: ")


def test_zero_load_and_eccentricity_are_exact_not_underflow():
    m = no_warnings(lambda: element_matrices(Cone(**GOOD_CONE), steel(), 0.0, (0.0, 0.0, 0.0, 0.0)))
    assert not m["KA"].any() and not m["Qc"].any()


def _scaling_exponents(name: str) -> np.ndarray:
    """Entry-wise power of 2 by which ``name`` scales when every length doubles, from s = 1, 2."""
    one = element_matrices(Cone(**GOOD_CONE), steel(), 1e3, ECC)[name][0]
    two = element_matrices(Cone(**{k: 2 * v for k, v in GOOD_CONE.items()}), steel(), 1e3,
                           tuple(2 * e for e in ECC))[name][0]
    with np.errstate(divide="ignore", invalid="ignore"):
        exponents = np.log2(np.abs(two / one))
    nonzero = one != 0
    assert np.allclose(exponents[nonzero], np.round(exponents[nonzero]), atol=1e-9)
    return np.where(nonzero, np.round(exponents), 0.0)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("power", [-60, -30, 30, 60])
def test_accepted_extremes_keep_every_entry(backend, power):
    """Lengths scaled by 2^power (exact in binary): each entry scales exactly by its
    dimensional power of 2 -- nothing flushed to zero, nothing lost to subnormals."""
    scale = 2.0**power
    m = no_warnings(lambda: element_matrices(Cone(**{k: scale * v for k, v in GOOD_CONE.items()}),
                                             steel(), 1e3, tuple(scale * e for e in ECC), backend=backend))
    reference = element_matrices(Cone(**GOOD_CONE), steel(), 1e3, ECC, backend=backend)
    for name in MATRIX_NAMES + VECTOR_NAMES:
        expected = reference[name][0] * 2.0 ** (power * _scaling_exponents(name))
        np.testing.assert_allclose(m[name][0], expected, rtol=1e-14, atol=0, err_msg=name)
        assert np.count_nonzero(m[name]) == np.count_nonzero(reference[name]), name


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_kernels_guard_names_the_first_non_finite_element(backend):
    """Below the range check (skipped: ``in_range``): the kernels themselves report the first
    bad element (NumPy searches its computed values, C returns the index)."""
    cones = batch(5000)
    request = _prepare(cones, steel(), 0.0, (0.0,) * 4, backend, False, ("KB",))
    values = {k: np.broadcast_to(v, (5000,)).copy() for k, v in request.values.items()}
    values["E"][[3001, 4000]] = np.inf  # what the range check keeps away from the kernels
    with np.errstate(all="ignore"), pytest.raises(ValueError) as info:
        evaluate(values, ("KB",), request.backend, offset=0, in_range=True)
    assert str(info.value).startswith("element matrices: KB not finite for element 3001:")


# --------------------------------------------------------------------------- indexing

def five() -> Cone:
    return Cone(np.linspace(0.0, 0.004, 5), np.linspace(0.03, 0.04, 5), 0.01, 0.02,
                np.linspace(0.1, 0.5, 5))


@pytest.mark.parametrize("index", [0, 4, -1, -5, np.int64(2), slice(1, 3), slice(None, None, -2),
                                   slice(7, 9), [0, 2], [-1, 0, 0], np.array([3, 1]),
                                   np.array([True, False, True, False, True]), [], np.zeros(5, bool)])
def test_cone_indexing_follows_numpy(index):
    cones = five()
    part = cones[index]
    positions = np.atleast_1d(np.arange(5)[index])
    assert isinstance(part, Cone) and part.n == positions.size == len(part)
    for key in ("ri", "Ri", "rj", "Rj", "length"):
        np.testing.assert_array_equal(getattr(part, key), getattr(cones, key)[positions])
        assert not getattr(part, key).flags.writeable


@pytest.mark.parametrize("index, error", [(5, IndexError), (-6, IndexError), ([0, 5], IndexError),
                                          (np.array([True, False]), IndexError), (True, IndexError),
                                          (1.0, IndexError), ("0", IndexError)])
def test_cone_bad_indices_raise(index, error):
    with pytest.raises(error):
        five()[index]


def test_cone_iterates_compares_and_empty_batches_work():
    cones = five()
    assert [c.n for c in cones] == [1] * 5
    assert cones[1:3] == Cone(cones.ri[1:3], cones.Ri[1:3], cones.rj[1:3], cones.Rj[1:3], cones.length[1:3])
    assert cones != cones[::-1] and cones[::-1][::-1] == cones
    empty = cones[[]]
    m = element_matrices(empty, steel())
    assert m.n == 0 and m["KB"].shape == (0, 12, 12) and m["Qc"].shape == (0, 12)
    assert list(iter_element_matrices(empty, steel())) == []


# --------------------------------------------------------------------------- names and results

def test_names_must_be_a_nonempty_tuple_of_known_names():
    cones = batch(2)
    with pytest.raises(ValueError, match="names: expected at least one"):
        element_matrices(cones, steel(), names=())
    with pytest.raises(InvalidInputType, match=r"names: expected a tuple .* got str 'KB'"):
        element_matrices(cones, steel(), names="KB")
    with pytest.raises(ValueError, match=r"names: unknown \['XX'\]"):
        element_matrices(cones, steel(), names=("KB", "XX"))
    with pytest.raises(InvalidInputType, match="names"):
        element_matrices(cones, steel(), names=("KB", 3))


def test_kc_by_name_and_duplicates():
    cones = batch(3)
    full = element_matrices(cones, steel())
    only = element_matrices(cones, steel(), names=("KC", "KB", "KB"))
    assert list(only) == ["KC", "KB"] and only.n == 3
    np.testing.assert_array_equal(only["KC"], full["KCB"] + full["KCS"])
    condensed = element_matrices(cones, steel(), names=("KC",), condense_shear=True)
    reference = element_matrices(cones, steel(), condense_shear=True)
    np.testing.assert_allclose(condensed["KC"], reference["KC"], rtol=1e-14,
                               atol=1e-14 * np.abs(reference["KC"]).max())


def test_results_are_immutable_and_say_what_was_not_computed():
    m = element_matrices(batch(2), steel())
    before = (repr(m), list(m), len(m))
    kc = m["KC"]
    assert (repr(m), list(m), len(m)) == before  # reading KC changes nothing
    for name in m:
        with pytest.raises(ValueError, match="read-only"):
            m[name][0, 0] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        kc[0, 0, 0] = 1.0
    with pytest.raises(AttributeError):
        m.dofs = ()
    partial = element_matrices(batch(2), steel(), names=("KB",))
    with pytest.raises(KeyError, match=r"MT was not computed: request it with .*names="):
        partial["MT"]
    with pytest.raises(KeyError, match="unknown matrix 'XX'"):
        m["XX"]
    assert "MT" not in partial and partial.get("MT") is None and "KB" in partial
    assert m == element_matrices(batch(2), steel()) and m != partial
    assert set(m) == set(ALL_NAMES)


def test_one_validation_path_for_element_and_iter():
    """Every bad input gives the same error through element_matrices and iter_element_matrices,
    at the call (not at the first chunk)."""
    cases = [
        dict(eccentricity=(0.0,) * 5), dict(eccentricity=None), dict(axial_load=[1.0, 2.0]),
        dict(material=Material([1e11, 2e11, 3e11], 8e10, 7800.0, 0.8)), dict(names=()),
        dict(backend="fortran"), dict(condense_shear="yes"), dict(axial_load="1"),
    ]
    cones = batch(4)
    for case in cases:
        case = dict(case)
        material = case.pop("material", steel())
        errors = []
        for function in (element_matrices, iter_element_matrices):
            with pytest.raises((TypeError, ValueError)) as info:
                function(cones, material, **case)
            errors.append((type(info.value), str(info.value)))
        assert errors[0] == errors[1], case


@pytest.mark.parametrize("chunk, error", [("10", InvalidInputType), (None, InvalidInputType),
                                          (2.5, InvalidInputType), (True, InvalidInputType),
                                          (0, ValueError), (-3, ValueError)])
def test_bad_chunk(chunk, error):
    with pytest.raises(error, match="chunk"):
        iter_element_matrices(batch(4), steel(), chunk=chunk)


def test_iter_chunks_accept_numpy_integers_and_range_errors_name_the_global_element():
    cones = batch(10, length=(7, 1e-300))
    chunks = iter_element_matrices(cones, steel(), chunk=np.int64(3))
    next(chunks), next(chunks)
    with pytest.raises(ValueError, match=r"Cone\.length: out of range \(element 7"):
        next(chunks)


# --------------------------------------------------------------------------- element_equations

def test_equations_compute_what_they_need_or_raise():
    cones = batch(2)
    without_kc = element_matrices(cones, steel(), names=("MT", "MR", "G", "KB", "KS", "KA", "Qc", "Qs"))
    with pytest.raises(ValueError, match=r"KC not computed"):
        element_equations(without_kc, 300.0, eta_v=1e-3)
    # no internal damping: KC is not needed, and the result equals the full one
    full = element_matrices(cones, steel())
    np.testing.assert_array_equal(element_equations(without_kc, 300.0).K, element_equations(full, 300.0).K)
    # the rotating frame needs no KC: internal damping is plain damping there
    element_equations(without_kc, 300.0, eta_v=1e-3, frame="rotating")
    with pytest.raises(ValueError, match=r"MR, G .*not computed"):
        element_equations(element_matrices(cones, steel(), names=("MT", "KB", "KS", "KA", "Qc", "Qs")), 1.0)


def test_equations_have_the_same_fields_in_both_frames():
    m = element_matrices(batch(2), steel(), 1e3, ECC)
    fixed = element_equations(m, 200.0, eta_v=1e-4)
    rotating = element_equations(m, 200.0, eta_v=1e-4, frame="rotating")
    assert type(fixed) is type(rotating) is ElementEquations
    for name in ("M", "C", "K", "Fc", "Fs"):
        assert getattr(fixed, name).shape == getattr(rotating, name).shape
        with pytest.raises(ValueError, match="read-only"):
            getattr(fixed, name)[0, 0] = 1.0
    assert (fixed.frame, rotating.frame) == ("fixed", "rotating")
    assert fixed.forcing_frequency == 200.0 and rotating.forcing_frequency == 0.0


@pytest.mark.parametrize("kwargs, error, field", [
    ({"spin": [1, 2]}, InvalidInputType, "spin"), ({"spin": np.array([1.0, 2.0])}, InvalidInputType, "spin"),
    ({"spin": "100"}, InvalidInputType, "spin"), ({"spin": None}, InvalidInputType, "spin"),
    ({"spin": True}, InvalidInputType, "spin"), ({"spin": float("nan")}, ValueError, "spin"),
    ({"spin": 1e200}, ValueError, "spin: out of range"), ({"spin": 10**400}, ValueError, "spin: out of range"),
    ({"spin": 1.0, "eta_v": "0.1"}, InvalidInputType, "eta_v"), ({"spin": 1.0, "eta_v": -1.0}, ValueError, "eta_v"),
    ({"spin": 1.0, "eta_v": 1e300}, ValueError, "eta_v: out of range"),
    ({"spin": 1.0, "eta_h": 0.1}, ValueError, "whirl"),
    ({"spin": 1.0, "eta_h": 0.1, "whirl": "2"}, InvalidInputType, "whirl"),
    ({"spin": 1.0, "eta_h": 0.1, "whirl": 1.0 + 1e-320}, ValueError, "whirl"),
    ({"spin": 1.0, "frame": "inertial"}, ValueError, "frame"),
])
def test_equation_inputs(kwargs, error, field):
    m = element_matrices(batch(2), steel())
    with pytest.raises(error, match=field):
        no_warnings(lambda: element_equations(m, **kwargs))


def test_equations_accept_a_zero_d_array_spin_and_reject_other_objects():
    m = element_matrices(batch(1), steel())
    np.testing.assert_array_equal(element_equations(m, np.array(50.0)).C, element_equations(m, 50.0).C)
    with pytest.raises(InvalidInputType, match="m: expected conegen.ElementMatrices"):
        element_equations({"MT": m["MT"]}, 1.0)
