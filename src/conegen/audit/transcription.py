"""The transcription of the printed appendix (``data/printed_appendix.toml``) and its corrections.

Every printed line of the seed's appendix is transcribed there: the verbatim OCR
(``printed``), a reading with glyph readings only (``reading``) and named
corrections (``corrections``: from, to, kind, note). This module loads it and
applies a line's corrections to its reading.
"""

from __future__ import annotations

import tomllib
from importlib import resources

#: The verdicts of the audit, in the order the summaries count them (see ``classify``).
STATUSES = ("exact", "ocr-corrected", "illegible", "systematic", "misprint", "mismatch")
#: Group of each line kind, in the order the summary counts them.
GROUPS = {"entry": "entries", "prefactor": "prefactors", "shape-function": "shape functions",
          "shape-row": "shape functions", "section": "definitions", "quarter-turn": "definitions",
          "statement": "definitions"}


def load_transcription() -> dict:
    """The transcription of the printed appendix (data/printed_appendix.toml)."""
    data = resources.files("conegen").joinpath("data/printed_appendix.toml").read_bytes()
    return tomllib.loads(data.decode("utf-8"))


def listing_transforms(transcription: dict) -> dict[str, str]:
    """The documented transformation of each listing that has one (matrix name -> transform)."""
    return {listing["matrix"]: listing["transform"] for listing in transcription.get("listing", [])}


def apply_corrections(reading: str, corrections: list[dict]) -> str:
    """The reading with each correction's ``from`` replaced by its ``to`` (first occurrence)."""
    for correction in corrections:
        if correction["from"] not in reading:
            raise ValueError(f"correction {correction['from']!r} not found in {reading!r}")
        reading = reading.replace(correction["from"], correction["to"], 1)
    return reading


def layout_reading(line: dict) -> str:
    """The reading with its index glyphs read as digits and no other correction."""
    return apply_corrections(line["reading"],
                             [c for c in line.get("corrections", []) if c["kind"] == "index glyph"])
