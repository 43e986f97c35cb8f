"""Streaming assembly of a serial chain of conical elements into sparse matrices (bench only).

Used by the element benchmark (``bench/run.py``) and its test (``bench/test_chain.py``);
the rotor layer assembles its own systems on its DOF map.

``assemble_chain(cones, material, ...)`` assembles N elements, element k joining
node k and node k + 1 (nodes 0..N), into global CSR matrices without ever holding
more than one chunk of element matrices: memory is the output plus O(chunk).

DOF map
-------
Each node has 6 global DOFs, ordered ``[v, w, B, Gamma, beta, gamma]``
(translations, rotations, then the two shear coordinates of
Thomas, Wilson & Wilson 1973). The element's 12 DOFs in the paper's order

    [v_i, w_i, B_i, Gamma_i, v_j, w_j, B_j, Gamma_j, beta_i, gamma_i, beta_j, gamma_j]

map, for element k (node i = k, node j = k + 1), to the global DOFs

    v_i..Gamma_i -> 6k + [0, 1, 2, 3]          v_j..Gamma_j -> 6(k+1) + [0, 1, 2, 3]
    beta_i, gamma_i -> 6k + [4, 5]             beta_j, gamma_j -> 6(k+1) + [4, 5]

i.e. global = 6k + ``LOCAL_TO_GLOBAL_OFFSET`` = 6k + [0,1,2,3,6,7,8,9,4,5,10,11].
The global matrix is 6(N+1) square.

Method
------
Conceptually a COO assembly: every element contributes the triplets
(6k + off[r], 6k + off[c], X_k[r, c]) of its *nonzero pattern* entries (r, c)
only, and duplicates (the 6 x 6 block of a node shared by two elements) are
summed. A literal COO list of all triplets would itself be
N x |pattern| x 24 bytes (17 GB for KB at N = 1e7), so the triplets of each
chunk (``iter_element_matrices``) are summed straight into their slots of a
CSR structure laid out once in advance: the chain is periodic, so the column
set of every row (first node, interior nodes, last node) and hence ``indptr``,
``indices`` and the slot of every (element, pattern entry) are known in closed
form. Within one chunk the slots of the node-i entries are all distinct, and so
are those of the node-j entries, so two vectorized ``+=`` per chunk sum every
duplicate exactly (no ``np.add.at``).

The pattern of each matrix is the structural one: the nonzeros of a generic
probe element (hollow, tapered, unit axial load), checked against every chunk
(an entry outside it raises). Entries of the pattern that happen to vanish for
some geometry (or KA with zero load) are stored as explicit zeros.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.sparse as sps

from conegen.element import (DERIVED, MATRIX_NAMES, Cone, InvalidInputType, Material, chunk_size,
                             element_matrices, iter_element_matrices)

__all__ = ["assemble_chain", "LOCAL_TO_GLOBAL_OFFSET", "NODE_DOFS", "element_pattern"]

#: DOFs of one node, in global order.
NODE_DOFS = ("v", "w", "B", "Gamma", "beta", "gamma")
#: Element DOF (paper order) -> global DOF minus 6k, for element k.
LOCAL_TO_GLOBAL_OFFSET = np.array([0, 1, 2, 3, 6, 7, 8, 9, 4, 5, 10, 11], dtype=np.int64)
_ASSEMBLED = MATRIX_NAMES + tuple(DERIVED)


@lru_cache(maxsize=None)
def element_pattern(name: str) -> tuple[tuple[int, int], ...]:
    """Structural nonzero (row, col) positions of one element matrix, paper order."""
    if not isinstance(name, str) or name not in _ASSEMBLED:
        raise ValueError(f"names: {name!r} is not a matrix (expected one of {_ASSEMBLED})")
    probe = Cone([0.011, 0.004], [0.037, 0.052], [0.023, 0.0], [0.029, 0.041], [0.31, 0.17])
    material = Material(2.07e11, 7.9e10, 7.8e3, 0.83)
    m = element_matrices(probe, material, axial_load=[1.3e4, -2.1e3], backend="numpy",
                         names=DERIVED.get(name, (name,)))
    array = m[name]
    mask = np.any(array != 0.0, axis=0)
    return tuple((int(r), int(c)) for r, c in zip(*np.nonzero(mask)))


class _Layout:
    """CSR layout of one matrix name for a chain of n elements."""

    def __init__(self, name: str, n: int):
        pattern = element_pattern(name)
        self.n = n
        off = LOCAL_TO_GLOBAL_OFFSET
        rows = np.array([r for r, _ in pattern], dtype=np.intp)
        cols = np.array([c for _, c in pattern], dtype=np.intp)
        in_i = off[rows] < 6
        # entries landing in node i's rows / node j's rows (each its own list)
        self.rows_i, self.cols_i = rows[in_i], cols[in_i]
        self.rows_j, self.cols_j = rows[~in_i], cols[~in_i]
        # column offsets relative to 6m for node m's row type a (0..5)
        first = [sorted(int(off[c]) for r, c in pattern if off[r] == a) for a in range(6)]
        last = [sorted(int(off[c]) - 6 for r, c in pattern if off[r] == a + 6) for a in range(6)]
        interior = [sorted(set(f) | set(g)) for f, g in zip(first, last)]
        self.first, self.last, self.interior = first, last, interior
        self.n_first = sum(map(len, first))
        self.n_last = sum(map(len, last))
        self.width = sum(map(len, interior))  # nnz of one interior node's 6 rows
        self.nnz = self.n_first + max(n - 1, 0) * self.width + self.n_last
        self.ndof = 6 * (n + 1)

        def slots(kind, row_off, col_rel):
            table = {"first": first, "last": last, "interior": interior}[kind]
            out = []
            for a, cr in zip(row_off, col_rel):
                before = sum(len(table[b]) for b in range(a))
                out.append(before + table[a].index(int(cr)))
            return np.array(out, dtype=np.int64)

        ai, ci = off[self.rows_i], off[self.cols_i]
        aj, cj = off[self.rows_j] - 6, off[self.cols_j] - 6
        # slot of each entry within its node's block of the data array
        self.slot_i_first = slots("first", ai, ci)
        self.slot_i_interior = slots("interior", ai, ci)
        self.slot_j_interior = slots("interior", aj, cj)
        self.slot_j_last = slots("last", aj, cj)
        big = max(self.nnz, self.ndof) >= np.iinfo(np.int32).max
        self.index_dtype = np.int64 if big else np.int32

    def node_start(self, m: np.ndarray) -> np.ndarray:
        """Start of node m's block in data/indices (m >= 1 interior or last)."""
        return self.n_first + (m - 1) * self.width

    def indptr(self) -> np.ndarray:
        lengths = np.empty((self.n + 1, 6), dtype=self.index_dtype)
        lengths[:] = [len(x) for x in self.interior]
        lengths[0] = [len(x) for x in self.first]
        lengths[-1] = [len(x) for x in self.last]
        out = np.zeros(self.ndof + 1, dtype=self.index_dtype)
        np.cumsum(lengths.reshape(-1), out=out[1:])
        return out

    def fill_indices(self, indices: np.ndarray, nodes: slice) -> None:
        """Column indices of the rows of nodes[start:stop] (in place)."""
        flat = {kind: np.concatenate([np.asarray(x, dtype=np.int64) for x in table] or [[]])
                for kind, table in (("first", self.first), ("interior", self.interior),
                                    ("last", self.last))}
        start, stop = nodes.start, nodes.stop
        if start == 0:
            indices[:self.n_first] = flat["first"]
            start = 1
        inner_stop = min(stop, self.n)  # node n is the last node
        if inner_stop > start:
            m = np.arange(start, inner_stop, dtype=np.int64)
            block = (6 * m)[:, None] + flat["interior"][None, :]
            lo = self.node_start(start)
            indices[lo:lo + block.size] = block.reshape(-1)
        if stop > self.n:
            lo = self.node_start(self.n)
            indices[lo:lo + self.n_last] = 6 * self.n + flat["last"]

    def add_chunk(self, data: np.ndarray, block: np.ndarray, elements: slice) -> None:
        """Sum the pattern entries of elements[start:stop] into data (in place)."""
        k = np.arange(elements.start, elements.stop, dtype=np.int64)
        vi = block[:, self.rows_i, self.cols_i]
        vj = block[:, self.rows_j, self.cols_j]
        # node i = k: the first node for k = 0, else interior
        si = self.node_start(k)[:, None] + self.slot_i_interior[None, :]
        if k[0] == 0:
            si[0] = self.slot_i_first
        data[si] += vi
        # node j = k + 1: the last node for k = n - 1, else interior
        sj = self.node_start(k + 1)[:, None] + self.slot_j_interior[None, :]
        if k[-1] == self.n - 1:
            sj[-1] = self.node_start(self.n) + self.slot_j_last
        data[sj] += vj


def assemble_chain(cones: Cone, material: Material,
                   names: tuple[str, ...] = ("MT", "MR", "G", "KB", "KS", "KA"),
                   axial_load=0.0, chunk: int = 65536, backend: str = "numpy",
                   eccentricity=(0.0, 0.0, 0.0, 0.0)) -> dict[str, sps.csr_matrix]:
    """Assemble a serial chain of ``cones.n`` elements into 6(N+1)-square CSR matrices.

    Element k joins node k and node k + 1; node DOFs ``[v, w, B, Gamma, beta, gamma]``;
    element DOF (paper order) r goes to global ``6k + LOCAL_TO_GLOBAL_OFFSET[r]``
    (= 6k + [0,1,2,3] for v_i..Gamma_i, 6(k+1) + [0,1,2,3] for v_j..Gamma_j,
    6k + [4,5] for beta_i, gamma_i, 6(k+1) + [4,5] for beta_j, gamma_j).

    ``names`` any of the generated matrices (``conegen.element.MATRIX_NAMES``) and KC. Element matrices are
    evaluated ``chunk`` elements at a time (``iter_element_matrices`` with
    ``backend``); only each matrix's nonzero-pattern entries are kept and the
    contributions of shared nodes are summed. Memory: the CSR output plus
    O(chunk x 144) doubles, never N x 144.
    """
    if not isinstance(cones, Cone):
        raise InvalidInputType(f"cones: expected a conegen.Cone, got {type(cones).__name__}")
    if isinstance(names, str) or not isinstance(names, (tuple, list)):
        raise InvalidInputType(f"names: expected a tuple of matrix names such as ('KB',), got {names!r}")
    if not all(isinstance(name, str) for name in names):
        raise InvalidInputType(f"names: expected matrix names (strings), got {names!r}")
    names = tuple(dict.fromkeys(names))
    if not names:
        raise ValueError("names: expected at least one matrix name")
    if cones.n == 0:
        raise ValueError("cones: a chain needs at least one element")
    for name in names:
        element_pattern(name)  # validates the name
    chunk = chunk_size(chunk)
    n = cones.n
    layouts = {name: _Layout(name, n) for name in names}
    data = {name: np.zeros(lay.nnz) for name, lay in layouts.items()}
    indices = {name: np.empty(lay.nnz, dtype=lay.index_dtype) for name, lay in layouts.items()}
    wanted = tuple(dict.fromkeys(x for name in names for x in DERIVED.get(name, (name,))))
    masks = {}
    for name in names:
        mask = np.zeros((12, 12), dtype=bool)
        for r, c in element_pattern(name):
            mask[r, c] = True
        masks[name] = ~mask
    for sl, m in iter_element_matrices(cones, material, axial_load, eccentricity,
                                       chunk=chunk, backend=backend, names=wanted):
        for name, lay in layouts.items():
            block = m[name]
            outside = block[:, masks[name]]
            if outside.size and np.any(outside != 0.0):
                raise RuntimeError(f"{name}: nonzero entry outside the structural pattern "
                                   f"in elements {sl.start}..{sl.stop - 1}")
            lay.add_chunk(data[name], block, sl)
            # the rows of nodes sl.start .. sl.stop (the last node only at the end)
            lay.fill_indices(indices[name], slice(sl.start, sl.stop + (sl.stop == n)))
    out = {}
    for name, lay in layouts.items():
        matrix = sps.csr_matrix((data[name], indices[name], lay.indptr()),
                                shape=(lay.ndof, lay.ndof), copy=False)
        matrix.has_sorted_indices = True
        matrix.has_canonical_format = True
        out[name] = matrix
    return out
