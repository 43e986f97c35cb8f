"""The content-keyed cache of one cone's solves: a JSON file per sha256 of every input of the computation."""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict
from pathlib import Path

import skfem

from ...files import write_atomic
from .convergence import solve_cone
from .solid import (AXIAL_GRADING, HARMONIC_MESH, NU, QUADRATURE, RADIAL_GRADING, E, ConeGeometry, LevelResult,
                    MeshSpec)

#: Bump when a change alters the computed numbers (it invalidates the cache).
SOLVER_VERSION = 1
DEFAULT_CACHE = Path("build/cache/elasticity")


def _inputs(geometry: ConeGeometry, young: float, nu: float, mesh: MeshSpec, harmonic: tuple[int, int] | None) -> dict:
    return {"solver_version": SOLVER_VERSION, "scikit_fem": skfem.__version__, "element": "ElementHex2",
            "quadrature": QUADRATURE, "grading": {"axial": list(AXIAL_GRADING), "radial": RADIAL_GRADING},
            "geometry": asdict(geometry), "material": {"E": float(young), "nu": float(nu)}, "mesh": asdict(mesh),
            "harmonic": None if harmonic is None else list(harmonic)}


def cache_key(geometry: ConeGeometry, young: float = E, nu: float = NU, mesh: MeshSpec = MeshSpec(),
              harmonic: tuple[int, int] | None = HARMONIC_MESH) -> str:
    """sha256 of every input of one cone's computation (geometry, material, meshes, solver, scikit-fem)."""
    text = json.dumps(_inputs(geometry, young, nu, mesh, harmonic), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _level_from_json(data: dict) -> LevelResult:
    return LevelResult(tuple(data["counts"]), int(data["dofs"]),
                       tuple(tuple(row) for row in data["flexibility"]), float(data["seconds"]))



def cached_cone(geometry: ConeGeometry, young: float, nu: float, mesh: MeshSpec, harmonic: tuple[int, int] | None,
          cache: Path | None, recompute: bool) -> tuple[list[LevelResult], list[LevelResult], bool]:
    """The levels and harmonic references of one cone, and whether they came from the cache."""
    key = cache_key(geometry, young, nu, mesh, harmonic)
    path = None if cache is None else Path(cache) / f"{key}.json"
    if path is not None and not recompute and path.exists():
        try:  # a damaged or foreign entry is a miss: solved again and overwritten
            data = json.loads(path.read_text(encoding="utf-8"))
            if data["key"] == key:
                return ([_level_from_json(d) for d in data["levels"]],
                        [_level_from_json(d) for d in data["harmonic"]], True)
        except (ValueError, KeyError, TypeError):
            pass
    levels, references = solve_cone(geometry, young, nu, mesh, harmonic)
    if path is not None:
        write_atomic(path, json.dumps({"key": key, "inputs": _inputs(geometry, young, nu, mesh, harmonic),
                                        "levels": [asdict(v) for v in levels],
                                        "harmonic": [asdict(v) for v in references]}, indent=1).encode("utf-8"))
    return levels, references, False

