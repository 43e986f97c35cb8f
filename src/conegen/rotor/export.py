"""Export of the assembled matrices of a rotor (``conegen.rotor.system.RotorSystem``).

Full DOF set (supports not removed; ``free.csv`` lists the free DOFs), sparse:

    M   mass (shaft, disks, point masses)
    C   damping at speed 0: bearings and seals Cb(0) + viscous internal damping Dv
    K   stiffness at speed 0: elastic KE (bending + shear) + bearings and seals Kb(0)
    G   gyroscopic (enters the damping as -Omega G)
    KC  circulatory matrix of viscous internal damping (enters the stiffness as -Omega KC)
    KA  axial-load (geometric) stiffness, not included in K
    CH, KCH  only for hysteretic internal damping (eta_h > 0): Dh and KCh, divided by the
             relative whirl speed |omega - Omega|

so that, with bearings independent of speed,

    M q'' + (C - Omega G) q' + (K + KA - Omega KC) q = f.

Formats: ``npz`` (one ``scipy.sparse.save_npz`` file per matrix, ``M.npz``, ...,
read with ``scipy.sparse.load_npz``) or ``mtx`` (MatrixMarket, ``scipy.io.mmwrite``,
``M.mtx``, ...). Always written: ``dofs.csv`` (``index,node,dof,side``: the DOF table,
``side`` is left/right/both for the shear coordinates of ``"nodal"`` shear, empty
otherwise) and ``free.csv`` (``index``: the DOFs not held by a support). Each file is
written atomically (``conegen.files``).
"""

from __future__ import annotations

import csv
from pathlib import Path

import scipy.io
import scipy.sparse as sps

from ..files import atomic_path
from .system import RotorSystem

__all__ = ["FORMATS", "export_matrices", "system_matrices"]

FORMATS = ("npz", "mtx")


def system_matrices(system: RotorSystem) -> dict[str, sps.csr_matrix]:
    """The exported matrices by name (see the module docstring)."""
    Kb, Cb = system.bearing_matrices(0.0)
    matrices = {"M": system.M, "C": Cb + system.Dv, "K": system.KE + Kb, "G": system.G,
                "KC": system.KCv, "KA": system.KA}
    if system.hysteretic:
        matrices.update(CH=system.Dh, KCH=system.KCh)
    return {name: sps.csr_matrix(matrix) for name, matrix in matrices.items()}


def export_matrices(system: RotorSystem, path: str | Path, format: str = "npz") -> list[Path]:
    """Write the matrices, ``dofs.csv`` and ``free.csv`` into the directory ``path``
    (created if needed); returns the files written."""
    if format not in FORMATS:
        raise ValueError(f"format must be one of {', '.join(FORMATS)} ({format!r})")
    directory = Path(path)
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for name, matrix in system_matrices(system).items():
        target = directory / f"{name}.{format}"
        with atomic_path(target) as tmp:
            if format == "npz":
                sps.save_npz(tmp, matrix, compressed=True)
            else:
                scipy.io.mmwrite(tmp, matrix, comment=f"conegen {name} of {system.rotor.name}", field="real")
        written.append(target)
    dofs, free = directory / "dofs.csv", directory / "free.csv"
    _write_csv(dofs, ["index", "node", "dof", "side"],
               ([row["index"], row["node"], row["dof"], row["side"]] for row in system.dofs.rows()))
    _write_csv(free, ["index"], ([int(i)] for i in system.free))
    return [*written, dofs, free]


def _write_csv(path: Path, header: list[str], rows) -> None:
    with atomic_path(path) as tmp, tmp.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows(rows)
