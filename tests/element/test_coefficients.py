"""The generated kernel metadata (coefficients.json, "kernel") against the kernels it describes.

The runtime reads every matrix's kernel function, inputs and output shape from the
metadata (``conegen.element.coefficients``); these tests hold the metadata against
the generated NumPy functions and C declarations, so that a mismatch fails here
rather than inside an evaluation.
"""

from __future__ import annotations

import inspect
import re

import numpy as np
import pytest

from conegen.element import MATRIX_NAMES, VECTOR_NAMES, load_tables
from conegen.element.c_backend import PROBE
from conegen.element.coefficients import raw_tables
from conegen.element.magnitudes import _FACTORS
from conegen.generated import COEFFICIENTS, kernels

TABLES = load_tables()


def test_names_partition_the_tables_in_generated_order():
    assert MATRIX_NAMES + VECTOR_NAMES == tuple(raw_tables()["matrices"])
    assert all(not TABLES[n].is_vector for n in MATRIX_NAMES) and all(TABLES[n].is_vector for n in VECTOR_NAMES)
    assert {TABLES[n].shape for n in MATRIX_NAMES} == {(12, 12)} and {TABLES[n].shape for n in VECTOR_NAMES} == {(12,)}


@pytest.mark.parametrize("name", list(TABLES))
def test_numpy_kernel_has_the_declared_inputs_and_shape(name):
    table = TABLES[name]
    function = getattr(kernels, table.function)
    positional = [p.name for p in inspect.signature(function).parameters.values()
                  if p.kind is inspect.Parameter.POSITIONAL_OR_KEYWORD]
    assert tuple(positional) == table.inputs
    values = {k: np.array(v) for k, v in PROBE.items()}
    assert function(*[values[k] for k in table.inputs]).shape == (2, *table.shape)


@pytest.mark.parametrize("name", list(TABLES))
def test_c_declaration_has_the_declared_inputs(name):
    table = TABLES[name]
    cdef = COEFFICIENTS.with_name("kernels.cdef").read_text(encoding="utf-8")
    match = re.search(rf"int conegen_{table.function}\(([^)]*)\);", cdef)
    assert match, table.function
    parameters = [p.split()[-1] for p in match.group(1).split(",")]
    assert parameters == [*table.inputs, f"out[{table.size}]"]


@pytest.mark.parametrize("name", list(TABLES))
def test_magnitude_factors_are_known_to_the_range_check(name):
    factors = TABLES[name].magnitude_factors
    assert factors and set(factors) <= set(_FACTORS) - {"l", "radius2"}
