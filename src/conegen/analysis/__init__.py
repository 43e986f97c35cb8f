"""Rotordynamic analyses of an assembled rotor (``conegen.rotor.system.RotorSystem``): complex
modes, Campbell diagrams with critical speeds, unbalance response, stability, static deflection.

Modules, each one job: ``results`` (typed results), ``tolerances``, ``roots`` (MAC, assignment,
root finding), ``shapes`` (whirl, normalisation, ``Mode`` records), ``eigen`` (eigensolvers),
``modal`` (``modes``), ``rigid`` (rigid-body motions), ``certify`` (completeness of a partial
eigensolution), ``definite`` (definiteness of the stiffness), ``sweep`` (continuation over speed),
``campbell``, ``forced`` (unbalance response, static deflection), ``stability``.
"""

from .campbell import campbell
from .forced import static_deflection, unbalance_response
from .modal import modes
from .results import (
           Campbell,
           CriticalSpeed,
           ModalResult,
           Mode,
           Response,
           Stability,
           Static,
           UnresolvedCrossing,
)
from .roots import mac
from .stability import stability
from .tolerances import ARPACK_TOL, DENSE_LIMIT, OVERDAMPED_RATIO

__all__ = ["ARPACK_TOL", "DENSE_LIMIT", "OVERDAMPED_RATIO", "Campbell", "CriticalSpeed", "ModalResult",
           "Mode", "Response", "Stability", "Static", "UnresolvedCrossing", "campbell", "mac", "modes", "stability",
           "static_deflection", "unbalance_response"]
