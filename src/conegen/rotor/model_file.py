"""Rotor model files: a ``Rotor`` (``conegen.model``) from TOML. This docstring is the schema.

SI units throughout (m, kg, N, Pa, s), except the two human-facing quantities: phases
are in degrees and tabulated bearing speeds in rev/min (``speed_rpm``). Every key not
listed here is an error, as is a missing required key or a value of the wrong type.
Numbers may be written as TOML integers or floats; integers (``node``, ``elements``,
``shaft``) must be TOML integers. Nodes are numbered 0..N from the left end of the
shaft; tables of an array (``[[shaft]]``, ``[[bearing]]``, ...) are counted from 0 in
error messages, the same count as ``shaft = i`` of ``[[distributed_unbalance]]``.

``[model]`` (optional)
    ``shear``    "nodal" (default: the shear coordinates kept as DOFs) or "condensed"
                 (Nelson's 8-DOF elements, statically condensed; as ROSS)
    ``name``     a string (default: the file's stem)

``[materials.NAME]`` (one table per material, NAME is what ``[[shaft]]`` refers to)
    ``E``        elastic modulus, Pa (> 0), required
    ``G``        shear modulus, Pa (> 0)           | exactly one of G, nu
    ``nu``       Poisson's ratio, in (-1, 0.5)     | (G = E / (2 (1 + nu)))
    ``rho``      density, kg/m^3 (> 0), required
    ``eta_v``    viscous internal damping coefficient, s (>= 0, default 0)
    ``eta_h``    hysteretic loss factor (>= 0, default 0)

``[[shaft]]`` (at least one; segments in order from the left end, node 0)
    ``length``          m (> 0), required
    ``outer_diameter``  m: a number, or [left, right] for a conical segment; required
    ``inner_diameter``  m: likewise (default 0: solid); below ``outer_diameter`` at both ends
    ``material``        a NAME of ``[materials]``, required
    ``elements``        number of equal elements (integer >= 1), required
    ``shear_factor``    Timoshenko shear factor (> 0; default: Cowper's hollow-circle
                        formula at each element's mid-length, ``model.hollow_circle_shear_factor``)
    ``axial_load``      constant axial force, N (> 0 in tension; default 0)

``[[disk]]``  rigid disk
    ``node``, ``mass`` (kg), ``polar_inertia`` and ``diametral_inertia`` (kg m^2); all required

``[[point_mass]]``  translational mass
    ``node``, ``mass`` (kg); both required

``[[bearing]]`` and ``[[seal]]``  linear force coefficients in the lateral directions v, w
    ``node``                          required
    ``kvv``, ``kvw``, ``kwv``, ``kww``  stiffness, N/m     | or ``k``: isotropic (kvv = kww = k,
    ``cvv``, ``cvw``, ``cwv``, ``cww``  damping, N s/m     | or ``c``:  no cross terms)
    Stiffness is required: ``k``, or ``kvv`` and ``kww`` (``kvw``, ``kwv`` default 0). Damping
    is optional (every term defaults to 0). ``k`` excludes the four stiffness terms, ``c``
    the four damping terms.
    ``speed_rpm``  optional: a list of strictly increasing speeds (rev/min); each coefficient
                   is then a list of the same length (or a number: constant), interpolated
                   linearly in speed and held constant outside the table.

``[[support]]``  rigid constraint of a node
    ``node``, ``fixed``: a list of the DOFs held, some of "v", "w" (pinned: ["v", "w"]),
    "B", "Gamma" (the rotations; clamped: ["v", "w", "B", "Gamma"])

``[[unbalance]]``  nodal unbalance
    ``node``, ``magnitude`` (m e, kg m; >= 0), required; ``phase`` (deg from v, default 0)

``[[distributed_unbalance]]``  mass-centre eccentricity linear along a shaft segment
    ``shaft``         index of the ``[[shaft]]`` table (from 0), required
    ``eccentricity``  m: a number or [left, right], required
    ``phase``         deg: a number or [left, right] (default 0)

Errors are one ``ValueError`` naming the file, the table and the key, e.g.
``rotor.toml: [[bearing]] 1: kvv must be a number, got str 'stiff'``.

``load_rotor(path)`` reads a file, ``rotor_from_dict(data, source)`` a parsed mapping.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

from .model import (
    NODE_DOFS,
    Bearing,
    DistributedUnbalance,
    Disk,
    PointMass,
    Rotor,
    Segment,
    ShaftMaterial,
    Support,
    Unbalance,
)

__all__ = ["load_rotor", "rotor_from_dict", "TOP_LEVEL_KEYS", "RPM"]

#: rad/s per rev/min.
from ..units import RPM
#: The tables a model file may hold.
TOP_LEVEL_KEYS = ("model", "materials", "shaft", "disk", "point_mass", "bearing", "seal", "support",
                  "unbalance", "distributed_unbalance")
_STIFFNESS = ("kvv", "kvw", "kwv", "kww")
_DAMPING = ("cvv", "cvw", "cwv", "cww")


def _kind(value: Any) -> str:
    names = {bool: "boolean", int: "integer", float: "float", str: "string", list: "array", dict: "table"}
    return names.get(type(value), type(value).__name__)


def _show(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


class _Table:
    """One TOML table being read: checks keys and types, and names itself in every error."""

    def __init__(self, where: str, data: Any, allowed: tuple[str, ...]) -> None:
        self.where = where
        if not isinstance(data, dict):
            raise ValueError(f"{where}: must be a table, got {_kind(data)} {_show(data)}")
        unknown = [key for key in data if key not in allowed]
        if unknown:
            raise ValueError(f"{where}: unknown key {unknown[0]!r} (allowed: {', '.join(allowed)})")
        self.data = data

    def error(self, key: str, message: str) -> ValueError:
        return ValueError(f"{self.where}: {key} {message}")

    def has(self, key: str) -> bool:
        return key in self.data

    def _get(self, key: str, default: Any, required: bool) -> Any:
        if key not in self.data:
            if required:
                raise ValueError(f"{self.where}: missing key {key!r}")
            return default
        return self.data[key]

    def number(self, key: str, default: Any = None, *, required: bool = False, value: Any = None,
               positive: bool = False, nonnegative: bool = False) -> float | None:
        value = self._get(key, default, required) if value is None else value
        if value is None:
            return None
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(key, f"must be a number, got {_kind(value)} {_show(value)}")
        number = float(value)
        if not math.isfinite(number):
            raise self.error(key, f"must be finite, got {number!r}")
        if positive and number <= 0:
            raise self.error(key, f"must be > 0, got {number!r}")
        if nonnegative and number < 0:
            raise self.error(key, f"must be >= 0, got {number!r}")
        return number

    def integer(self, key: str, *, required: bool = True, minimum: int | None = None) -> int:
        value = self._get(key, None, required)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(key, f"must be an integer, got {_kind(value)} {_show(value)}")
        if minimum is not None and value < minimum:
            raise self.error(key, f"must be >= {minimum}, got {value!r}")
        return value

    def string(self, key: str, default: str | None = None, *, required: bool = False,
               choices: tuple[str, ...] | None = None) -> str | None:
        value = self._get(key, default, required)
        if value is None:
            return None
        if not isinstance(value, str):
            raise self.error(key, f"must be a string, got {_kind(value)} {_show(value)}")
        if choices is not None and value not in choices:
            raise self.error(key, f"must be one of {', '.join(map(repr, choices))}, got {value!r}")
        return value

    def pair(self, key: str, default: Any = None, *, required: bool = False, nonnegative: bool = False
             ) -> tuple[float, float] | None:
        """A number or [left, right]."""
        value = self._get(key, default, required)
        if value is None:
            return None
        if isinstance(value, list):
            if len(value) != 2:
                raise self.error(key, f"must be a number or [left, right], got an array of {len(value)} values")
            return tuple(self.number(key, value=v, nonnegative=nonnegative) for v in value)
        number = self.number(key, value=value, nonnegative=nonnegative)
        return number, number

    def numbers(self, key: str, *, required: bool = True) -> list[float]:
        """A non-empty array of numbers."""
        value = self._get(key, None, required)
        if not isinstance(value, list) or not value:
            raise self.error(key, f"must be a non-empty array of numbers, got {_kind(value)} {_show(value)}")
        return [self.number(key, value=v) for v in value]


def _array_of_tables(source: str, data: dict, key: str) -> list:
    value = data.get(key, [])
    if not isinstance(value, list) or not all(isinstance(item, dict) for item in value):
        raise ValueError(f"{source}: {key} must be an array of tables ([[{key}]]), got {_kind(value)}")
    return value


def _build(where: str, factory, *args, **kwargs):
    """Construct a model item; its own checks (model.py) name the item by its label, or are prefixed here."""
    try:
        return factory(*args, **kwargs)
    except ValueError as error:  # InvalidInputType is a ValueError too
        message = str(error)
        if message.startswith(where):
            raise ValueError(message) from None
        raise ValueError(f"{where}: {message}") from None


def _materials(source: str, data: Any) -> dict[str, ShaftMaterial]:
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ValueError(f"{source}: materials must be a table ([materials.NAME]), got {_kind(data)}")
    materials = {}
    for name, entry in data.items():
        table = _Table(f"{source}: [materials.{name}]", entry, ("E", "G", "nu", "rho", "eta_v", "eta_h"))
        E = table.number("E", required=True, positive=True)
        rho = table.number("rho", required=True, positive=True)
        damping = {key: table.number(key, 0.0, nonnegative=True) for key in ("eta_v", "eta_h")}
        if table.has("G") == table.has("nu"):
            which = "both" if table.has("G") else "neither"
            raise ValueError(f"{table.where}: G, nu: exactly one of G and nu is needed, got {which}")
        if table.has("G"):
            material = _build(table.where, ShaftMaterial, name, E, table.number("G", positive=True), rho, **damping)
        else:
            nu = table.number("nu")
            if not -1.0 < nu < 0.5:
                raise table.error("nu", f"must lie in (-1, 0.5), got {nu!r}")
            material = _build(table.where, ShaftMaterial.from_nu, name, E, nu, rho, **damping)
        materials[name] = material
    return materials


def _segments(source: str, data: dict, materials: dict[str, ShaftMaterial]) -> list[Segment]:
    entries = _array_of_tables(source, data, "shaft")
    if not entries:
        raise ValueError(f"{source}: missing [[shaft]]: a model needs at least one shaft segment")
    segments = []
    for i, entry in enumerate(entries):
        where = f"{source}: [[shaft]] {i}"
        table = _Table(where, entry, ("length", "outer_diameter", "inner_diameter", "material", "elements",
                                      "shear_factor", "axial_load"))
        length = table.number("length", required=True, positive=True)
        outer = table.pair("outer_diameter", required=True, nonnegative=True)
        inner = table.pair("inner_diameter", 0.0, nonnegative=True)
        name = table.string("material", required=True)
        if name not in materials:
            defined = ", ".join(map(repr, materials)) or "none"
            raise table.error("material", f"{name!r} is not defined in [materials] (defined: {defined})")
        elements = table.integer("elements", minimum=1)
        shear_factor = table.number("shear_factor", positive=True)
        axial_load = table.number("axial_load", 0.0)
        segments.append(_build(where, Segment, length, outer, inner, materials[name], elements,
                               shear_factor, axial_load, label=where))
    return segments


def _coefficients(table: _Table, keys: tuple[str, ...], isotropic: str, count: int | None,
                  required: bool) -> np.ndarray:
    """The 2x2 coefficient matrix (or (count, 2, 2) against speed) of the keys (vv, vw, wv, ww)."""
    shape = (2, 2) if count is None else (count, 2, 2)

    def value(key: str) -> np.ndarray:
        raw = table.data[key]
        if isinstance(raw, list):
            if count is None:
                raise table.error(key, "is an array: tabulated coefficients need speed_rpm")
            if len(raw) != count:
                raise table.error(key, f"must have one value per speed_rpm ({count}), got {len(raw)}")
            return np.array([table.number(key, value=v) for v in raw])
        return np.full(count or 1, table.number(key))

    out = np.zeros(shape)
    flat = out.reshape(-1, 4)
    given = [key for key in keys if table.has(key)]
    if table.has(isotropic):
        if given:
            raise table.error(isotropic, f"excludes {given[0]} (give {isotropic}, or the four terms)")
        iso = value(isotropic)
        flat[:, 0] = flat[:, 3] = iso
        return out
    if required:
        for key in (keys[0], keys[3]):
            if not table.has(key):
                raise ValueError(f"{table.where}: missing key {key!r} (or {isotropic!r}: isotropic)")
    for column, key in enumerate(keys):
        if table.has(key):
            flat[:, column] = value(key)
    return out


def _bearings(source: str, data: dict) -> list[Bearing]:
    bearings = []
    for kind in ("bearing", "seal"):
        for i, entry in enumerate(_array_of_tables(source, data, kind)):
            where = f"{source}: [[{kind}]] {i}"
            table = _Table(where, entry, ("node", "k", *_STIFFNESS, "c", *_DAMPING, "speed_rpm"))
            node = table.integer("node")
            speeds = None
            if table.has("speed_rpm"):
                rpm = table.numbers("speed_rpm")
                if any(b <= a for a, b in zip(rpm, rpm[1:])):
                    raise table.error("speed_rpm", f"must be strictly increasing, got {_show(rpm)}")
                speeds = np.array(rpm) * RPM
            count = None if speeds is None else len(speeds)
            stiffness = _coefficients(table, _STIFFNESS, "k", count, required=True)
            damping = _coefficients(table, _DAMPING, "c", count, required=False)
            bearings.append(_build(where, Bearing, node, stiffness, damping, speeds, kind=kind, label=where))
    return bearings


def _items(source: str, data: dict, n_segments: int) -> dict[str, list]:
    out: dict[str, list] = {"disks": [], "point_masses": [], "supports": [], "unbalances": [],
                            "distributed_unbalances": []}
    for i, entry in enumerate(_array_of_tables(source, data, "disk")):
        where = f"{source}: [[disk]] {i}"
        table = _Table(where, entry, ("node", "mass", "polar_inertia", "diametral_inertia"))
        node = table.integer("node")
        values = [table.number(key, required=True, nonnegative=True)
                  for key in ("mass", "polar_inertia", "diametral_inertia")]
        out["disks"].append(_build(where, Disk, node, *values, label=where))
    for i, entry in enumerate(_array_of_tables(source, data, "point_mass")):
        where = f"{source}: [[point_mass]] {i}"
        table = _Table(where, entry, ("node", "mass"))
        node = table.integer("node")
        out["point_masses"].append(_build(where, PointMass, node, table.number("mass", required=True,
                                                                                  nonnegative=True), label=where))
    for i, entry in enumerate(_array_of_tables(source, data, "support")):
        where = f"{source}: [[support]] {i}"
        table = _Table(where, entry, ("node", "fixed"))
        node = table.integer("node")
        fixed = table._get("fixed", None, True)
        if (not isinstance(fixed, list) or not fixed or not all(isinstance(d, str) for d in fixed)):
            raise table.error("fixed", f"must be a non-empty array of strings (some of {', '.join(NODE_DOFS)}), "
                                       f"got {_kind(fixed)} {_show(fixed)}")
        unknown = [d for d in fixed if d not in NODE_DOFS]
        if unknown:
            raise table.error("fixed", f"names an unknown DOF {unknown[0]!r} (allowed: {', '.join(NODE_DOFS)})")
        if len(set(fixed)) != len(fixed):
            raise table.error("fixed", f"names a DOF twice: {_show(fixed)}")
        out["supports"].append(_build(where, Support, node, tuple(fixed), label=where))
    for i, entry in enumerate(_array_of_tables(source, data, "unbalance")):
        where = f"{source}: [[unbalance]] {i}"
        table = _Table(where, entry, ("node", "magnitude", "phase"))
        node = table.integer("node")
        magnitude = table.number("magnitude", required=True, nonnegative=True)
        phase = math.radians(table.number("phase", 0.0))
        out["unbalances"].append(_build(where, Unbalance, node, magnitude, phase, label=where))
    for i, entry in enumerate(_array_of_tables(source, data, "distributed_unbalance")):
        where = f"{source}: [[distributed_unbalance]] {i}"
        table = _Table(where, entry, ("shaft", "eccentricity", "phase"))
        segment = table.integer("shaft", minimum=0)
        if segment >= n_segments:
            raise table.error("shaft", f"{segment} is out of range: there are {n_segments} [[shaft]] tables "
                                       f"(0..{n_segments - 1})")
        eccentricity = table.pair("eccentricity", required=True, nonnegative=True)
        phase = tuple(math.radians(p) for p in table.pair("phase", 0.0))
        out["distributed_unbalances"].append(_build(where, DistributedUnbalance, segment, eccentricity, phase,
                                                    label=where))
    return out


def rotor_from_dict(data: dict, source: str = "<dict>") -> Rotor:
    """A ``Rotor`` from a parsed model file (the schema of the module docstring); errors
    are one ``ValueError`` naming ``source``, the table and the key."""
    if not isinstance(data, dict):
        raise ValueError(f"{source}: a model must be a table, got {_kind(data)}")
    unknown = [key for key in data if key not in TOP_LEVEL_KEYS]
    if unknown:
        raise ValueError(f"{source}: unknown table {unknown[0]!r} (allowed: {', '.join(TOP_LEVEL_KEYS)})")
    model = _Table(f"{source}: [model]", data.get("model", {}), ("shear", "name"))
    shear = model.string("shear", "nodal", choices=("nodal", "condensed"))
    default_name = Path(source).stem if not source.startswith("<") else "rotor"
    name = model.string("name", default_name)
    materials = _materials(source, data.get("materials"))
    segments = _segments(source, data, materials)
    bearings = _bearings(source, data)
    items = _items(source, data, len(segments))
    try:
        return Rotor(segments, bearings=bearings, shear=shear, name=name, **items)
    except ValueError as error:
        message = str(error)
        raise ValueError(message if message.startswith(source) else f"{source}: {message}") from None


def load_rotor(path: str | Path) -> Rotor:
    """A ``Rotor`` from a TOML model file (the schema of the module docstring)."""
    path = Path(path)
    try:
        text = path.read_bytes()
    except OSError as error:
        raise ValueError(f"{path}: cannot read the model file ({error.strerror or error})") from None
    try:
        data = tomllib.loads(text.decode("utf-8"))
    except UnicodeDecodeError as error:
        raise ValueError(f"{path}: not UTF-8 text ({error.reason} at byte {error.start})") from None
    except tomllib.TOMLDecodeError as error:
        raise ValueError(f"{path}: invalid TOML: {error}") from None
    return rotor_from_dict(data, source=str(path))
