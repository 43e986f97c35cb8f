"""Definiteness of the static stiffness: the banded Cholesky test that proves a rotor cannot
diverge (no real positive root) and tells a buckled rotor from a free one for ``static``.

For a real root lambda > 0 with real vector x, x^T P(lambda) x = x^T Ks x + lambda x^T Cs x +
lambda^2 x^T M x = 0 (the skew parts, gyroscopic and circulatory, drop out of a real quadratic
form); with the symmetric parts Ks positive definite, Cs positive semi-definite and M positive
definite the left side is > 0, so no such root exists. Ks is tested by Cholesky (LAPACK's band
form when the DOF order is banded, ``scipy.linalg.cholesky_banded``), Cs by its least eigenvalue
where it is not evidently semi-definite (dense, small models) or taken as semi-definite when it is
a sum of bearing damping with cvv, cww >= 0 and internal damping (eta KE).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps


def positive_definite(matrix) -> bool:
    """True when the symmetric part of ``matrix`` (sparse or dense) is positive definite
    (Cholesky succeeds: banded when its half-bandwidth is at most a quarter of its size)."""
    a = sps.csr_matrix(matrix)
    symmetric = ((a + a.T) * 0.5).tocoo()
    n = symmetric.shape[0]
    if n == 0:
        return True
    upper = symmetric.col >= symmetric.row
    rows, cols, data = symmetric.row[upper], symmetric.col[upper], symmetric.data[upper]
    width = int(np.max(cols - rows, initial=0))
    try:
        if width <= n // 4:
            band = np.zeros((width + 1, n))
            band[width + rows - cols, cols] = data
            sla.cholesky_banded(band, lower=False, check_finite=False)
        else:
            sla.cholesky(symmetric.toarray(), check_finite=False)
    except (np.linalg.LinAlgError, ValueError):
        return False
    return True
