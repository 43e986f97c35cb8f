"""Audit of the printed appendix against the derivation.

Every printed line of the seed's appendix is transcribed in ``data/printed_appendix.toml``
(``transcription``) and held against the generated coefficient tables in exact integer
arithmetic (``reading``: the grammar; ``layouts``: DOF layouts; ``checks``: by line kind;
``misprints``: sum-rule arguments), classified (``classify``: exact, ocr-corrected,
illegible, systematic, misprint, mismatch), counted by status and group, with the derived
entries no printed member shows (``coverage``) and the DOF layouts scored (``scoring``).
``run_audit()`` returns a typed ``AuditReport`` (``results``; ``to_dict()`` is audit.json);
``markdown`` writes it for people.
"""

from .results import AuditReport
from .run import run_audit
from .transcription import STATUSES

__all__ = ["STATUSES", "AuditReport", "run_audit"]
