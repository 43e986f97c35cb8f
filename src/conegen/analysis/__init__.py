"""Rotordynamic analyses of an assembled rotor: complex modes, Campbell diagrams with critical
speeds, unbalance response, stability, static deflection (see ``conegen.analysis.core``)."""

from .core import (ARPACK_TOL, DENSE_LIMIT, MAX_DAMPING_RATIO, campbell, mac, modes, stability,
                   static_deflection, unbalance_response)
from .results import Campbell, CriticalSpeed, ModalResult, Mode, Response, Stability, Static

__all__ = ["ARPACK_TOL", "DENSE_LIMIT", "MAX_DAMPING_RATIO", "Campbell", "CriticalSpeed", "ModalResult",
           "Mode", "Response", "Stability", "Static", "campbell", "mac", "modes", "stability",
           "static_deflection", "unbalance_response"]
