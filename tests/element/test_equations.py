"""The one definition of the equations of motion (conegen.element.equations) on every array type.

``fixed_frame`` and ``rotating_frame`` must give the same numbers on dense arrays, on
scipy.sparse matrices and (fixed frame) on 1-D data arrays of a common sparsity pattern,
the three forms the element and the rotor system layer call them with; and
``element_equations`` must be exactly them applied to the element's parts.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sps

from conegen import Cone, Material, element_equations, element_matrices
from conegen.element import fixed_frame, rotating_frame

SPIN = 314.0


def parts(seed: int = 4, n: int = 10, density: float = 0.3):
    """Random sparse M, K, G, D, eta KC (n x n) on one common pattern, as CSR with sorted indices."""
    rng = np.random.default_rng(seed)
    pattern = sps.random(n, n, density=density, random_state=rng, format="csr") + sps.eye(n, format="csr")
    pattern.sort_indices()
    out = []
    for _ in range(5):
        matrix = pattern.copy()
        matrix.data = rng.standard_normal(matrix.nnz)
        out.append(matrix)
    return out


def quarter_turn(n: int) -> np.ndarray:
    return np.kron(np.eye(n // 2), np.array([[0.0, -1.0], [1.0, 0.0]]))


def test_fixed_frame_is_the_same_on_dense_sparse_and_data_arrays():
    mass, stiffness, gyroscopic, damping, circulation = parts()
    dense = fixed_frame(*(m.toarray() for m in (mass, stiffness, gyroscopic, damping, circulation)), SPIN)
    sparse = fixed_frame(mass, stiffness, gyroscopic, damping, circulation, SPIN)
    data = fixed_frame(*(m.data for m in (mass, stiffness, gyroscopic, damping, circulation)), SPIN)
    for d, s, x in zip(dense, sparse, data):
        assert sps.issparse(s)
        np.testing.assert_array_equal(s.toarray(), d)
        rebuilt = sps.csr_matrix((x, mass.indices, mass.indptr), shape=mass.shape)
        np.testing.assert_array_equal(rebuilt.toarray(), d)
    M, C, K = dense
    np.testing.assert_array_equal(C, damping.toarray() - SPIN * gyroscopic.toarray())
    np.testing.assert_array_equal(K, stiffness.toarray() - SPIN * circulation.toarray())
    np.testing.assert_array_equal(M, mass.toarray())


def test_rotating_frame_is_the_same_on_dense_and_sparse_matrices():
    mass, stiffness, gyroscopic, damping, _ = parts()
    N = quarter_turn(mass.shape[0])
    dense = rotating_frame(mass.toarray(), stiffness.toarray(), gyroscopic.toarray(), damping.toarray(),
                           SPIN, N)
    sparse = rotating_frame(mass, stiffness, gyroscopic, damping, SPIN, sps.csr_matrix(N))
    for d, s in zip(dense, sparse):
        np.testing.assert_allclose(s.toarray(), d, rtol=1e-15, atol=1e-15 * np.abs(d).max())
    M, G = mass.toarray(), gyroscopic.toarray()
    _, C, K = dense
    np.testing.assert_allclose(C, 2 * SPIN * M @ N + damping.toarray() - SPIN * G, rtol=1e-15)
    np.testing.assert_allclose(K, stiffness.toarray() - SPIN**2 * (M + G @ N), rtol=1e-15)


@pytest.mark.parametrize("frame", ["fixed", "rotating"])
def test_element_equations_are_the_frame_functions_of_the_element_parts(frame):
    cones = Cone([0.01, 0.0], [0.03, 0.04], [0.012, 0.0], [0.02, 0.03], [0.1, 0.2])
    m = element_matrices(cones, Material(2.1e11, 8.1e10, 7850.0, 0.8), 1e3, (1e-4, 0.0, 0.0, 2e-4),
                         names=("MT", "MR", "G", "KB", "KS", "KA", "KC", "Qc", "Qs"))
    eta = 2e-4
    got = element_equations(m, SPIN, eta_v=eta, frame=frame)
    elastic = m["KB"] + m["KS"]
    common = (m["MT"] + m["MR"], elastic + m["KA"], m["G"], eta * elastic)
    if frame == "fixed":
        expected = fixed_frame(*common, eta * m["KC"], SPIN)
    else:
        expected = rotating_frame(*common, SPIN, quarter_turn(12))
    for name, array in zip("MCK", expected):
        np.testing.assert_array_equal(getattr(got, name), array, err_msg=name)
