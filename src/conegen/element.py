"""The runtime element API: geometry, material, and every element matrix.

``element_matrices(cones, material, ...)`` evaluates the generated kernels
(NumPy, or C through cffi) for a batch of N elements and returns the matrices
in the paper's 12-DOF order, or statically condensed to Nelson's 8 DOFs.

Equations of motion of one element (fixed frame), see ``derive/energy.py``:

    (MT + MR) q'' + (eta KE - Omega G) q' + (KE + KA - eta Omega KC) q = Omega^2 (Qc cos + Qs sin)

with KE = KB + KS (the elastic part internal damping acts on), KC = KCB + KCS,
and eta = eta_v (viscous) or eta_h / |omega - Omega| (hysteretic, at whirl speed
omega; Zorzi & Nelson 1977). ``element_equations`` builds them, in the fixed or
the rotating frame.

Inputs are validated and copied first (``conegen.inputs``: what is accepted, and
the errors naming the field and element), then held against the range of double
precision (``conegen.magnitudes``): no kernel ever sees NaN, and no result holds
NaN, inf or a silently flushed entry.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import numpy as np

from . import backend as c_backend
from .coefficients import DOF_NAMES
from .generated import kernels
from .inputs import (InvalidInputType, batch_length, describe, frozen, real_array, real_scalar, require,
                     require_finite, wrong_type)
from .magnitudes import check_range, extremes, geometry_extremes, within_range

Backend = Literal["numpy", "c", "auto"]
Frame = Literal["fixed", "rotating"]
MATRIX_NAMES = ("MT", "MR", "G", "MTC", "KB", "KS", "KA", "KCB", "KCS")
VECTOR_NAMES = ("Qc", "Qs")
#: KC = KCB + KCS: derived from the two circulation parts.
DERIVED_NAMES = ("KC",)
ALL_NAMES = MATRIX_NAMES + VECTOR_NAMES + DERIVED_NAMES
#: Nelson's (1980) 8 DOFs: the first 8 of the paper's order, same signs.
CONDENSED_DOFS = DOF_NAMES[:8]
SHEAR = slice(8, 12)
PRIMARY = slice(0, 8)


# --------------------------------------------------------------------------- geometry, material

@dataclass(frozen=True, init=False, eq=False)
class Cone:
    """Linearly tapered hollow circular elements: radii at s = 0 (ri, Ri) and s = l (rj, Rj).

    Scalars or 1-D arrays (broadcast to one length N; N = 0 is an empty batch).
    An end may close to a point (r = R = 0); otherwise the inner radius is below
    the outer one. Indexing (``cones[k]``, slices, integer arrays, boolean masks)
    follows NumPy and returns a Cone.
    """

    ri: np.ndarray
    Ri: np.ndarray
    rj: np.ndarray
    Rj: np.ndarray
    length: np.ndarray

    def __init__(self, ri, Ri, rj, Rj, length):
        fields = {"ri": ri, "Ri": Ri, "rj": rj, "Rj": Rj, "length": length}
        arrays = {k: real_array(f"Cone.{k}", v) for k, v in fields.items()}
        n = batch_length("Cone.", arrays)
        for k, a in arrays.items():
            a = frozen(np.broadcast_to(a, (n,)))
            require_finite(f"Cone.{k}", a)
            object.__setattr__(self, k, a)
        for inner, outer in (("ri", "Ri"), ("rj", "Rj")):
            r, R = getattr(self, inner), getattr(self, outer)
            require(f"Cone.{inner}", r, r >= 0, "must be >= 0")
            closed = (R == 0) & (r == 0)
            require(f"Cone.{inner}", r, (r < R) | closed,
                     f"the inner radius must be below Cone.{outer} (or both 0 at a closed end)")
        both_closed = (self.Ri == 0) & (self.Rj == 0)
        require("Cone.Ri", self.Ri, ~both_closed, "both ends have zero area")
        require("Cone.length", self.length, self.length > 0, "must be > 0")

    @property
    def n(self) -> int:
        return self.length.shape[0]

    @cached_property
    def magnitudes(self) -> np.ndarray:
        """Extremes of the batch's length, area and radius (``conegen.magnitudes``)."""
        return geometry_extremes(self.ri, self.Ri, self.rj, self.Rj, self.length)

    def __len__(self) -> int:
        return self.n

    @classmethod
    def cylinder(cls, r, R, length) -> Cone:
        return cls(r, R, r, R, length)

    def __getitem__(self, index) -> Cone:
        if isinstance(index, (bool, np.bool_)):
            raise IndexError("Cone index: a single boolean is not an element index (use a mask array)")
        if not isinstance(index, slice):
            selection = np.arange(self.n)[index]  # NumPy's rules and IndexError messages
            if selection.ndim > 1:
                raise IndexError(f"Cone index: selects a {selection.ndim}-D set of elements")
            index = np.atleast_1d(selection)
        part = object.__new__(Cone)
        for k in ("ri", "Ri", "rj", "Rj", "length"):
            object.__setattr__(part, k, frozen(getattr(self, k)[index]))
        return part

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Cone):
            return NotImplemented
        return all(np.array_equal(getattr(self, k), getattr(other, k))
                   for k in ("ri", "Ri", "rj", "Rj", "length"))


@dataclass(frozen=True, init=False, eq=False)
class Material:
    """Elastic modulus E, shear modulus G, density rho and Timoshenko shear factor k.

    Scalars or 1-D arrays of one length (per element), copied and validated.
    """

    E: np.ndarray
    G: np.ndarray
    rho: np.ndarray
    shear_factor: np.ndarray

    def __init__(self, E, G, rho, shear_factor):
        fields = {"E": E, "G": G, "rho": rho, "shear_factor": shear_factor}
        arrays = {k: real_array(f"Material.{k}", v) for k, v in fields.items()}
        batch_length("Material.", arrays)  # one length (or 1) for all fields
        for k, a in arrays.items():
            require_finite(f"Material.{k}", a)
            require(f"Material.{k}", a, a > 0, "must be > 0")
            object.__setattr__(self, k, frozen(a))

    @cached_property
    def magnitudes(self) -> np.ndarray:
        """Extremes of rho, E and G k (``conegen.magnitudes``)."""
        return extremes(self.rho, self.E, self.G * self.shear_factor)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Material):
            return NotImplemented
        return all(np.array_equal(getattr(self, k), getattr(other, k))
                   for k in ("E", "G", "rho", "shear_factor"))


# --------------------------------------------------------------------------- results

class ElementMatrices(Mapping):
    """Matrices (N, d, d) and vectors (N, d) by name, read-only; ``dofs`` names the d DOFs.

    Names: MT, MR, G, MTC, KB, KS, KA, KCB, KCS, Qc, Qs (per unit Omega^2), and
    KC = KCB + KCS (stored when requested by name, else formed on each access from
    the two parts). ``condensed`` is True for Nelson's 8-DOF form. A name that was
    not computed raises KeyError saying how to request it.
    """

    __slots__ = ("_arrays", "_dofs", "_condensed", "_n")

    def __init__(self, arrays: dict[str, np.ndarray], dofs: tuple[str, ...], condensed: bool, n: int):
        for array in arrays.values():
            array.setflags(write=False)
        self._arrays = dict(arrays)
        self._dofs = tuple(dofs)
        self._condensed = bool(condensed)
        self._n = int(n)

    @property
    def dofs(self) -> tuple[str, ...]:
        return self._dofs

    @property
    def condensed(self) -> bool:
        return self._condensed

    @property
    def n(self) -> int:
        return self._n

    def _derivable_kc(self) -> bool:
        return "KC" not in self._arrays and "KCB" in self._arrays and "KCS" in self._arrays

    def __getitem__(self, name: str) -> np.ndarray:
        if name in self._arrays:
            return self._arrays[name]
        if name == "KC" and self._derivable_kc():
            kc = self._arrays["KCB"] + self._arrays["KCS"]
            kc.setflags(write=False)
            return kc
        if name in ALL_NAMES:
            raise KeyError(f"{name} was not computed: request it with element_matrices(..., names=(..., {name!r}))")
        raise KeyError(f"unknown matrix {name!r}: expected one of {', '.join(ALL_NAMES)}")

    def _names(self) -> list[str]:
        return list(self._arrays) + (["KC"] if self._derivable_kc() else [])

    def __contains__(self, name: object) -> bool:
        return name in self._names()

    def __iter__(self) -> Iterator[str]:
        return iter(self._names())

    def __len__(self) -> int:
        return len(self._names())

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ElementMatrices):
            return NotImplemented
        return (self._dofs == other._dofs and self._names() == other._names()
                and all(np.array_equal(self[k], other[k]) for k in self._names()))

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"ElementMatrices(n={self._n}, dofs={len(self._dofs)}, names={self._names()})"


# --------------------------------------------------------------------------- evaluation

@dataclass(frozen=True)
class _Request:
    """Validated inputs (broadcast to n) and what to compute: one path for every entry point."""

    values: dict[str, np.ndarray]  # contiguous float64, of length 1 or n
    names: tuple[str, ...]  # what the result holds
    kernels: tuple[str, ...]  # what the kernels evaluate
    condense: bool
    backend: str  # "numpy" or "c", resolved
    n: int
    in_range: bool  # every magnitude of the batch safely inside double precision (else: per element)


def _names(names) -> tuple[str, ...]:
    if isinstance(names, str) or not isinstance(names, (tuple, list)):
        raise InvalidInputType(f"names: expected a tuple of matrix names such as ('KB', 'KS'), "
                               f"got {describe(names)}")
    for name in names:
        if not isinstance(name, str):
            raise InvalidInputType(f"names: expected matrix names (strings), got {describe(name)}")
    unknown = sorted(set(names) - set(ALL_NAMES))
    if unknown:
        raise ValueError(f"names: unknown {unknown}; expected some of {', '.join(ALL_NAMES)}")
    if not names:
        raise ValueError(f"names: expected at least one of {', '.join(ALL_NAMES)}")
    return tuple(dict.fromkeys(names))


def _eccentricity(eccentricity) -> list:
    if isinstance(eccentricity, np.ndarray) and eccentricity.ndim == 1:
        items = list(eccentricity)
    elif isinstance(eccentricity, (tuple, list)):
        items = list(eccentricity)
    elif isinstance(eccentricity, np.ndarray):
        raise InvalidInputType(
            f"eccentricity: a {eccentricity.ndim}-D array of shape {eccentricity.shape} is ambiguous; "
            "pass a tuple (e_i, e_j, f_i, f_j) of scalars or length-N arrays")
    else:
        raise wrong_type("eccentricity", eccentricity,
                          "a tuple (e_i, e_j, f_i, f_j) of real numbers or 1-D arrays")
    if len(items) != 4:
        raise ValueError(f"eccentricity: expected (e_i, e_j, f_i, f_j), got {len(items)} values")
    return items


def _prepare(cones: Cone, material: Material, axial_load, eccentricity, backend, condense_shear,
             names) -> _Request:
    if not isinstance(cones, Cone):
        raise InvalidInputType(f"cones: expected a conegen.Cone, got {describe(cones)}")
    if not isinstance(material, Material):
        raise InvalidInputType(f"material: expected a conegen.Material, got {describe(material)}")
    if not isinstance(condense_shear, (bool, np.bool_)):
        raise InvalidInputType(f"condense_shear: expected True or False, got {describe(condense_shear)}")
    names = _names(names)
    n = cones.n
    values = {"ri": cones.ri, "Ri": cones.Ri, "rj": cones.rj, "Rj": cones.Rj, "length": cones.length}
    fields = {"E": material.E, "G": material.G, "rho": material.rho, "shear_factor": material.shear_factor}
    batch_length("Material.", fields, n)
    values.update(fields)
    values["kappa"] = values.pop("shear_factor")
    extra = {"axial_load": real_array("axial_load", axial_load)}
    extra.update({f"eccentricity.{k}": real_array(f"eccentricity.{k}", value)
                  for k, value in zip(("e_i", "e_j", "f_i", "f_j"), _eccentricity(eccentricity))})
    batch_length("", extra, n)
    for key, array in extra.items():
        require_finite(key, array)
        values["P" if key == "axial_load" else key.split(".")[1]] = array
    kernels_needed = [x for name in names for x in (("KCB", "KCS") if name == "KC" else (name,))]
    if condense_shear:
        kernels_needed += ["KB", "KS", "KA"]
    kernels_needed = tuple(dict.fromkeys(kernels_needed))
    e_i, e_j, f_i, f_j = (np.abs(extra[f"eccentricity.{k}"]) for k in ("e_i", "e_j", "f_i", "f_j"))
    loads = extremes(extra["axial_load"], np.maximum(np.maximum(e_i, e_j), np.maximum(f_i, f_j)),
                     zero_is_neutral=True)
    in_range = n == 0 or within_range(kernels_needed, cones.magnitudes, material.magnitudes, loads)
    return _Request(values, names, kernels_needed, bool(condense_shear), _resolve_backend(backend), n, in_range)


def _resolve_backend(name: str) -> str:
    """"numpy"; "c" (the C kernels or ``BackendUnavailable``); "auto" (C, else NumPy with one warning)."""
    if not isinstance(name, str) or name not in ("numpy", "c", "auto"):
        raise ValueError(f"backend: expected 'numpy', 'c' or 'auto', got {name!r}")
    if name == "numpy":
        return "numpy"
    try:
        c_backend.library()
    except c_backend.BackendUnavailable as error:
        if name == "c":
            raise
        c_backend.warn_fallback(error)
        return "numpy"
    return "c"


#: Elements per NumPy pass: the kernels' temporaries stay in cache.
NUMPY_BLOCK = 2048


def _evaluate(values: dict[str, np.ndarray], backend: str, names: tuple[str, ...]) -> dict[str, np.ndarray]:
    """The kernels on contiguous inputs of one length n; FloatingPointError(message, element) on overflow."""
    n = values["length"].shape[0]
    sizes = {name: 12 if name in VECTOR_NAMES else 144 for name in names}
    if backend == "c":
        return c_backend.call_batches(
            {name: (kernels.KERNELS[name], kernels.INPUTS[name], sizes[name]) for name in names}, values)
    out = {name: np.empty((n, sizes[name])) for name in names}
    with np.errstate(all="ignore"):  # the kernels check their values: one clean error, no warnings
        for start in range(0, n, NUMPY_BLOCK):
            block = slice(start, min(start + NUMPY_BLOCK, n))
            part = {k: v[block] for k, v in values.items()}
            moments = kernels.section_moments(part["ri"], part["Ri"], part["rj"], part["Rj"])
            for name in names:
                function = getattr(kernels, kernels.KERNELS[name])
                args = [part[k] for k in kernels.INPUTS[name]]
                extra = {"moments": moments} if "ri" in kernels.INPUTS[name] else {}
                try:
                    function(*args, out=out[name][block], **extra)
                except FloatingPointError as error:
                    raise FloatingPointError(f"{name} not finite", start + error.args[1]) from None
    return {name: a.reshape((n, 12) if sizes[name] == 12 else (n, 12, 12)) for name, a in out.items()}


def condense(arrays: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Static (Guyan) condensation of the four shear coordinates, batched.

    q = T q8 with T = [I; -Kss^-1 Ksp] from the stiffness KE = KB + KS + KA;
    every matrix becomes T^T X T and every vector T^T Q (Nelson's 8 DOFs).
    """
    stiffness = arrays["KB"] + arrays["KS"] + arrays["KA"]
    kss = stiffness[:, SHEAR, SHEAR]
    ksp = stiffness[:, SHEAR, PRIMARY]
    n = stiffness.shape[0]
    transform = np.empty((n, 12, 8))
    transform[:, PRIMARY, :] = np.eye(8)
    transform[:, SHEAR, :] = -np.linalg.solve(kss, ksp)
    transposed = transform.transpose(0, 2, 1)
    return {name: (transposed @ a @ transform if a.ndim == 3 else np.einsum("nji,nj->ni", transform, a))
            for name, a in arrays.items()}


def _part(values: np.ndarray, part: slice, n: int) -> np.ndarray:
    """The n values of elements ``part`` from an input of length 1 (one for all) or of the batch."""
    if values.shape[0] == 1:
        return values if n == 1 else np.full(n, values[0])
    return values[part]


def _compute(request: _Request, part: slice) -> ElementMatrices:
    """The requested matrices of elements ``part`` (a contiguous slice of the request)."""
    n = len(range(request.n)[part])
    values = {k: _part(v, part, n) for k, v in request.values.items()}
    if not request.in_range:
        check_range(values, request.kernels, part.start)
    try:
        arrays = _evaluate(values, request.backend, request.kernels)
    except FloatingPointError as error:  # a guard: the range check keeps values finite
        what, element = error.args
        raise ValueError(f"element matrices: {what} for element {part.start + element}: "
                         "inputs out of the range of double precision") from None
    if request.condense:
        with np.errstate(all="ignore"):
            arrays = condense(arrays)
        bad = [k for k, a in arrays.items() if not np.isfinite(a).all()]
        if bad:
            element = int(np.flatnonzero(~np.isfinite(arrays[bad[0]].reshape(n, -1)).all(axis=1))[0])
            raise ValueError(f"condense_shear: the shear block is singular for element {part.start + element}")
    if "KC" in request.names:
        arrays["KC"] = arrays["KCB"] + arrays["KCS"]
    dofs = CONDENSED_DOFS if request.condense else DOF_NAMES
    return ElementMatrices({k: arrays[k] for k in request.names}, dofs, request.condense, n)


def element_matrices(cones: Cone, material: Material, axial_load=0.0,
                     eccentricity=(0.0, 0.0, 0.0, 0.0), *, backend: Backend = "numpy",
                     condense_shear: bool = False,
                     names: tuple[str, ...] = MATRIX_NAMES + VECTOR_NAMES) -> ElementMatrices:
    """Every element matrix and vector for a batch of cones (eqs of the paper's appendix).

    ``axial_load`` P (> 0 in tension), ``eccentricity`` (e_i, e_j, f_i, f_j) of the
    mass centre along the rotating (y, z) axes at the two ends: a tuple of four
    scalars or length-N arrays. ``backend``: "numpy"; "c" (the C kernels, or
    ``conegen.backend.BackendUnavailable`` saying why not); "auto" (C where it
    works, else NumPy with one RuntimeWarning per process). ``condense_shear``
    returns Nelson's 8 DOFs. ``names``: a tuple of MT, MR, G, MTC, KB, KS, KA,
    KCB, KCS, KC, Qc, Qs.
    """
    request = _prepare(cones, material, axial_load, eccentricity, backend, condense_shear, names)
    return _compute(request, slice(0, request.n))


def chunk_size(chunk) -> int:
    """A validated chunk size: a positive integer (InvalidInputType or ValueError naming ``chunk``)."""
    if isinstance(chunk, (bool, np.bool_)) or not isinstance(chunk, (int, np.integer)):
        raise InvalidInputType(f"chunk: expected a positive integer, got {describe(chunk)}")
    if chunk < 1:
        raise ValueError(f"chunk: must be >= 1 ({chunk})")
    return int(chunk)


def iter_element_matrices(cones: Cone, material: Material, axial_load=0.0,
                          eccentricity=(0.0, 0.0, 0.0, 0.0), *, chunk: int = 65536,
                          backend: Backend = "numpy", condense_shear: bool = False,
                          names: tuple[str, ...] = MATRIX_NAMES + VECTOR_NAMES,
                          ) -> Iterator[tuple[slice, ElementMatrices]]:
    """``element_matrices`` in chunks of at most ``chunk`` elements (bounded memory).

    Validates everything at the call (the same checks as ``element_matrices``),
    then yields (slice of the batch, ElementMatrices of that slice).
    """
    chunk = chunk_size(chunk)
    request = _prepare(cones, material, axial_load, eccentricity, backend, condense_shear, names)

    def chunks() -> Iterator[tuple[slice, ElementMatrices]]:
        for start in range(0, request.n, chunk):
            part = slice(start, min(start + chunk, request.n))
            yield part, _compute(request, part)

    return chunks()


# --------------------------------------------------------------------------- equations of motion

@dataclass(frozen=True)
class ElementEquations:
    """M q'' + C q' + K q = Fc cos(w t) + Fs sin(w t), w = ``forcing_frequency``; arrays read-only.

    Fixed frame: w = Omega, Fc = Omega^2 Qc, Fs = Omega^2 Qs. Rotating frame: the
    unbalance is stationary, w = 0, Fc = Omega^2 Qc, Fs = 0.
    """

    frame: str
    spin: float
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    Fc: np.ndarray
    Fs: np.ndarray
    forcing_frequency: float


_EQUATION_NAMES = ("MT", "MR", "G", "KB", "KS", "KA", "Qc", "Qs")


def element_equations(m: ElementMatrices, spin: float, *, eta_v: float = 0.0,
                      eta_h: float = 0.0, whirl: float | None = None,
                      frame: Frame = "fixed") -> ElementEquations:
    """Mass, damping and stiffness of the element equations, and the unbalance force.

    Fixed frame (q):  M q'' + (eta KE - Omega G) q' + (KE + KA - eta Omega KC) q
                      = Omega^2 (Qc cos(Omega t) + Qs sin(Omega t)).
    Rotating frame (p, q = R p with [R] = cos I + sin N):
        M p'' + (2 Omega M N + eta KE - Omega G) p' + (KE + KA - Omega^2 M - Omega^2 G N) p
        = Omega^2 Qc.
    Here KE = KB + KS, M = MT + MR; eta = eta_v + eta_h / |omega - Omega|
    (hysteretic needs ``whirl`` omega). ``spin`` Omega in rad/s, one number.
    Needs MT, MR, G, KB, KS, KA, Qc, Qs, and KC (or KCB, KCS) for internal
    damping in the fixed frame; raises ValueError naming what is missing.
    """
    if not isinstance(m, ElementMatrices):
        raise InvalidInputType(f"m: expected conegen.ElementMatrices, got {describe(m)}")
    if frame not in ("fixed", "rotating"):
        raise ValueError(f"frame: expected 'fixed' or 'rotating', got {frame!r}")
    spin = real_scalar("spin", spin)
    eta_v, eta_h = real_scalar("eta_v", eta_v), real_scalar("eta_h", eta_h)
    if eta_v < 0 or eta_h < 0:
        raise ValueError(f"eta_v, eta_h: must be >= 0 ({eta_v!r}, {eta_h!r})")
    eta = eta_v
    if eta_h:
        whirl = None if whirl is None else real_scalar("whirl", whirl)
        if whirl is None or whirl == spin:
            raise ValueError("whirl: hysteretic damping needs a whirl speed different from the spin")
        eta += eta_h / abs(whirl - spin)
    if m.condensed and eta:
        raise ValueError("internal damping needs the 12-DOF matrices (condense_shear=False)")
    needed = _EQUATION_NAMES + (("KC",) if eta and frame == "fixed" else ())
    missing = [name for name in needed if name not in m]
    if missing:
        raise ValueError(f"element_equations: {', '.join(missing)} not computed; request them with "
                         f"element_matrices(..., names={needed!r})")
    with np.errstate(all="ignore"):
        mass = m["MT"] + m["MR"]
        elastic = m["KB"] + m["KS"]
        if frame == "fixed":
            damping = eta * elastic - spin * m["G"]
            stiffness = elastic + m["KA"] - eta * spin * m["KC"] if eta else elastic + m["KA"]
            forces = spin * spin * m["Qc"], spin * spin * m["Qs"]
            frequency = spin
        else:
            quarter = np.kron(np.eye(len(m.dofs) // 2), np.array([[0.0, -1.0], [1.0, 0.0]]))
            damping = 2 * spin * mass @ quarter + eta * elastic - spin * m["G"]
            stiffness = elastic + m["KA"] - spin * spin * (mass + m["G"] @ quarter)
            forces = spin * spin * m["Qc"], np.zeros_like(m["Qs"])
            frequency = 0.0
    arrays = (mass, damping, stiffness, *forces)
    if not all(np.isfinite(a).all() for a in arrays):
        with np.errstate(all="ignore"):
            damping_overflows = not np.isfinite(eta * np.abs(elastic).max(initial=0.0))
        culprit = ("spin" if not damping_overflows else "eta_v" if eta_v >= eta - eta_v
                   else "eta_h" if np.isfinite(eta) else "whirl")
        raise ValueError(f"{culprit}: out of range: the element equations overflow double precision "
                         f"(spin {spin!r}, eta {eta!r})")
    for array in arrays:
        array.setflags(write=False)
    return ElementEquations(frame, spin, mass, damping, stiffness, *forces, frequency)
