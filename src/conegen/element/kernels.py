"""The one evaluation path of the element kernels: NumPy or C, range-checked.

``evaluate`` holds the inputs against the range of double precision
(``magnitudes``: element by element, unless the batch is known to be inside it),
runs the generated kernels (``generated/kernels.py`` in cache-sized blocks, or the
compiled C through ``c_backend``) and returns (n, 12, 12) matrices and (n, 12)
vectors by name. Each kernel's function name, inputs and output shape are the
generated metadata (``coefficients.load_tables()``).
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from ..generated import kernels
from . import c_backend
from .coefficients import load_tables
from .magnitudes import check_range

Backend = Literal["numpy", "c", "auto"]
#: Elements per NumPy pass: the kernels' temporaries stay in cache.
NUMPY_BLOCK = 2048


def resolve_backend(name: str) -> str:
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


def _numpy(values: dict[str, np.ndarray], names: tuple[str, ...]) -> dict[str, np.ndarray]:
    """The NumPy kernels in blocks; FloatingPointError(message, element) on a non-finite entry."""
    n = values["length"].shape[0]
    tables = {name: load_tables()[name] for name in names}
    out = {name: np.empty((n, table.size)) for name, table in tables.items()}
    with np.errstate(all="ignore"):  # the kernels check their values: one clean error, no warnings
        for start in range(0, n, NUMPY_BLOCK):
            block = slice(start, min(start + NUMPY_BLOCK, n))
            part = {k: v[block] for k, v in values.items()}
            moments = kernels.section_moments(part["ri"], part["Ri"], part["rj"], part["Rj"])
            for name, table in tables.items():
                function = getattr(kernels, table.function)
                args = [part[k] for k in table.inputs]
                extra = {"moments": moments} if "ri" in table.inputs else {}
                try:
                    function(*args, out=out[name][block], **extra)
                except FloatingPointError as error:
                    raise FloatingPointError(f"{name} not finite", start + error.args[1]) from None
    return {name: a.reshape((n, *tables[name].shape)) for name, a in out.items()}


def evaluate(values: dict[str, np.ndarray], names: tuple[str, ...], backend: str, *,
             offset: int = 0, in_range: bool = False) -> dict[str, np.ndarray]:
    """The generated matrices ``names`` of a batch, on contiguous float64 inputs of one length n.

    ``backend`` "numpy" or "c" (resolved, ``resolve_backend``); ``offset`` is the
    batch's first element in the caller's numbering (for the messages);
    ``in_range`` skips the element-by-element range check where the caller has
    bounded the whole batch (``magnitudes.within_range``). Raises ValueError naming
    the input and element that leave the range of double precision.
    """
    if not in_range:
        check_range(values, names, offset)
    try:
        if backend == "c":
            return c_backend.call_batches(names, values)
        return _numpy(values, names)
    except FloatingPointError as error:  # a guard: the range check keeps values finite
        what, element = error.args
        raise ValueError(f"element matrices: {what} for element {offset + element}: "
                         "inputs out of the range of double precision") from None
