"""The verdict on one transcribed line, with its reasons.

``exact``          the reading (the OCR text with glyph readings only) matches;
``ocr-corrected``  it matches once its named corrections are applied, and each
                   correction is necessary (leaving any one out fails); a letter
                   read as an index digit is such a correction ("index glyph");
``illegible``      part of the line's value is lost or illegible and the reading
                   takes it from the derivation (the line's ``illegible`` reason
                   says what and where from): the legible rest matches, the
                   filled-in part is not evidence;
``systematic``     it matches only through the listing's documented transformation
                   (the translational-mass listing is 2 [N][MT]);
``misprint``       no reading matches, and an independent sum rule holds for the
                   derived value and fails for the printed one;
``mismatch``       anything else.
"""

from __future__ import annotations

from collections.abc import Sequence

from .checks import check_entry, check_line
from .layouts import ADOPTED
from .misprints import misprint_holds
from .results import AuditedLine, Correction, SystematicCorrection, TextualCorrection
from .transcription import GROUPS, apply_corrections

_SYSTEMATIC_NOTE = "the listing is 2 [N][MT]: see the listing note"
_UNNECESSARY = "a listed correction is not necessary"


def _textual(corrections: list[dict], necessary: list[bool]) -> list[TextualCorrection]:
    return [TextualCorrection(c["kind"], c["from"], c["to"], c["note"], n) for c, n in zip(corrections, necessary)]


def audit_line(line: dict, transforms: dict[str, str]) -> AuditedLine:
    """Classify one transcribed line (see the module docstring) with its reasons."""
    transform = transforms.get(line["matrix"]) if line["kind"] == "entry" else None
    reading = line["reading"]
    corrections = line.get("corrections", [])
    illegible = "illegible" in line
    corrected = apply_corrections(reading, corrections)

    def verdict(status: str, found: Sequence[Correction] = (), problem: str | None = None) -> AuditedLine:
        return AuditedLine(id=line["id"], printed=line["printed"], matrix=line.get("matrix", line["kind"]),
                           kind=line["kind"], group=GROUPS[line["kind"]], reading=reading,
                           corrected_reading=corrected, status=status, corrections=tuple(found),
                           note=line.get("note"), illegible=line.get("illegible"), problem=problem)

    def ok(text: str, with_transform: bool = transform is not None) -> bool:
        return check_line(line, text, ADOPTED, transform if with_transform else None)

    def without(i: int) -> str:
        return apply_corrections(reading, corrections[:i] + corrections[i + 1:])

    systematic = [] if transform is None else [SystematicCorrection(transform, _SYSTEMATIC_NOTE)]
    if not illegible and ok(reading, False):
        return verdict("exact")
    if not illegible and transform is not None and ok(reading, True):
        return verdict("systematic", systematic)
    if (corrections or illegible) and ok(corrected):
        necessary = [not ok(without(i)) for i in range(len(corrections))]
        found = systematic + _textual(corrections, necessary)
        if all(necessary):
            return verdict("illegible" if illegible else "ocr-corrected", found)
        return verdict("mismatch", found, _UNNECESSARY)
    if "misprint" in line:
        argument, holds = misprint_holds(line, corrected, transform)
        necessary = [not misprint_holds(line, without(i), transform)[1] for i in range(len(corrections))]
        found = systematic + _textual(corrections, necessary) + ([argument] if argument else [])
        if holds and all(necessary):
            return verdict("misprint", found)
        return verdict("mismatch", found, _UNNECESSARY if holds else "the misprint argument does not hold")
    check = check_entry(corrected, line["matrix"], ADOPTED, transform) if line["kind"] == "entry" else None
    return verdict("mismatch", (), f"members not matching: {', '.join(check.failed)}" if check
                   else "the reading does not match the derivation")
