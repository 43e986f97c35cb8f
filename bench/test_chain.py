"""Streaming chain assembly (bench.chain) against a dense hand assembly."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sps

from bench.chain import LOCAL_TO_GLOBAL_OFFSET, assemble_chain, element_pattern
from conegen import Cone, Material, element_matrices
from conegen.element import DERIVED, MATRIX_NAMES, InvalidInputType

MATERIAL = Material(2.11e11, 8.12e10, 7810.0, 0.85)
NAMES = MATRIX_NAMES + tuple(DERIVED)
LOAD = -3.7e4


def _cones(n, seed=1):
    rng = np.random.default_rng(seed)
    Ri = rng.uniform(0.01, 0.1, n)
    Rj = rng.uniform(0.01, 0.1, n)
    return Cone(rng.uniform(0.0, 0.9, n) * Ri, Ri, rng.uniform(0.0, 0.9, n) * Rj, Rj,
                rng.uniform(0.02, 1.0, n))


def _dense_by_hand(cones, name):
    """Explicit loop: element k, local (r, c) -> global 6k + map, written out."""
    n = cones.n
    arrays = element_matrices(cones, MATERIAL, LOAD)
    out = np.zeros((6 * (n + 1), 6 * (n + 1)))
    local_to_node_dof = [(0, 0), (0, 1), (0, 2), (0, 3),   # v_i w_i B_i Gamma_i
                         (1, 0), (1, 1), (1, 2), (1, 3),   # v_j w_j B_j Gamma_j
                         (0, 4), (0, 5), (1, 4), (1, 5)]   # beta_i gamma_i beta_j gamma_j
    for k in range(n):
        for r, (nr, dr) in enumerate(local_to_node_dof):
            for c, (nc, dc) in enumerate(local_to_node_dof):
                out[6 * (k + nr) + dr, 6 * (k + nc) + dc] += arrays[name][k, r, c]
    return out


def test_offsets_match_the_written_map():
    expected = [0, 1, 2, 3, 6, 7, 8, 9, 4, 5, 10, 11]
    assert LOCAL_TO_GLOBAL_OFFSET.tolist() == expected


@pytest.mark.parametrize("n", [1, 2, 3])
@pytest.mark.parametrize("name", NAMES)
def test_equals_dense_hand_assembly(n, name):
    cones = _cones(n)
    got = assemble_chain(cones, MATERIAL, names=(name,), axial_load=LOAD)[name]
    assert isinstance(got, sps.csr_matrix)
    expected = _dense_by_hand(cones, name)
    assert got.shape == expected.shape == (6 * (n + 1),) * 2
    scale = np.abs(expected).max()
    assert np.abs(got.toarray() - expected).max() <= 1e-14 * scale
    got.check_format(full_check=True)


def test_equals_coo_sum_duplicates():
    """Independent route: all triplets in one COO, scipy sums the duplicates."""
    n = 37
    cones = _cones(n, seed=5)
    arrays = element_matrices(cones, MATERIAL, LOAD)
    k = np.arange(n)[:, None, None]
    rows = 6 * k + LOCAL_TO_GLOBAL_OFFSET[None, :, None] + 0 * LOCAL_TO_GLOBAL_OFFSET[None, None, :]
    cols = 6 * k + LOCAL_TO_GLOBAL_OFFSET[None, None, :] + 0 * LOCAL_TO_GLOBAL_OFFSET[None, :, None]
    got = assemble_chain(cones, MATERIAL, names=("MT", "KB", "G"), axial_load=LOAD, chunk=8)
    for name in ("MT", "KB", "G"):
        ref = sps.coo_matrix((arrays[name].ravel(), (rows.ravel(), cols.ravel())),
                             shape=(6 * (n + 1),) * 2).tocsr()
        assert abs(got[name] - ref).max() <= 1e-14 * abs(ref).max()


@pytest.mark.parametrize("chunk", [1, 2, 3, 7, 64, 1000])
def test_chunk_size_does_not_change_the_result(chunk):
    cones = _cones(50, seed=2)
    reference = assemble_chain(cones, MATERIAL, names=NAMES, axial_load=LOAD, chunk=65536)
    got = assemble_chain(cones, MATERIAL, names=NAMES, axial_load=LOAD, chunk=chunk)
    for name in NAMES:
        a, b = got[name], reference[name]
        assert np.array_equal(a.indptr, b.indptr) and np.array_equal(a.indices, b.indices)
        # identical slot order: the same sums in the same order, to the bit
        assert np.array_equal(a.data, b.data), name


def test_c_backend_gives_the_same_matrices():
    cones = _cones(20, seed=3)
    a = assemble_chain(cones, MATERIAL, names=("KB", "MR"), chunk=6, backend="numpy")
    b = assemble_chain(cones, MATERIAL, names=("KB", "MR"), chunk=6, backend="c")
    for name in ("KB", "MR"):
        assert abs(a[name] - b[name]).max() <= 1e-13 * abs(a[name]).max()


@pytest.mark.parametrize("name", ["MT", "MR", "KB", "KS", "KA"])
def test_symmetric(name):
    m = assemble_chain(_cones(40, seed=4), MATERIAL, names=(name,), axial_load=LOAD)[name]
    assert abs(m - m.T).max() <= 1e-14 * abs(m).max()


@pytest.mark.parametrize("name", ["G", "KCB", "KCS", "KC"])
def test_skew(name):
    m = assemble_chain(_cones(40, seed=4), MATERIAL, names=(name,))[name]
    assert abs(m + m.T).max() <= 1e-14 * abs(m).max()


def test_rigid_translation_in_the_null_space_of_KB_plus_KS():
    n = 30
    m = assemble_chain(_cones(n, seed=6), MATERIAL, names=("KB", "KS"))
    stiffness = m["KB"] + m["KS"]
    for dof in (0, 1):  # uniform v, or uniform w: no rotation, no shear
        q = np.zeros(6 * (n + 1))
        q[dof::6] = 1.0
        assert np.abs(stiffness @ q).max() <= 1e-12 * abs(stiffness).max()
    # and a nontrivial deformation is not in it
    q = np.zeros(6 * (n + 1))
    q[2::6] = 1.0
    assert np.abs(stiffness @ q).max() > 1e-3 * abs(stiffness).max()


def test_only_pattern_entries_are_stored():
    n = 10
    m = assemble_chain(_cones(n), MATERIAL, names=("KB", "KS", "MT"))
    for name, matrix in m.items():
        per_element = len(element_pattern(name))
        assert matrix.nnz <= n * per_element
        assert matrix.nnz < 0.5 * n * 144


def test_bad_input():
    with pytest.raises(ValueError, match="names"):
        assemble_chain(_cones(2), MATERIAL, names=("Qc",))
    with pytest.raises(ValueError, match="chunk"):
        assemble_chain(_cones(2), MATERIAL, chunk=0)


def test_bad_arguments_are_clean_errors():
    with pytest.raises(InvalidInputType, match="names: expected a tuple"):
        assemble_chain(_cones(2), MATERIAL, names="KB")
    with pytest.raises(InvalidInputType, match="names: expected matrix names"):
        assemble_chain(_cones(2), MATERIAL, names=(["KB"],))
    for chunk in ("10", None, 2.5):
        with pytest.raises(InvalidInputType, match="chunk"):
            assemble_chain(_cones(2), MATERIAL, chunk=chunk)
    with pytest.raises(ValueError, match="at least one element"):
        assemble_chain(_cones(2)[[]], MATERIAL)
    with pytest.raises(InvalidInputType, match="cones"):
        assemble_chain("cones", MATERIAL)
