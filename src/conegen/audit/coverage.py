"""Which derived entries the printed text never shows, per matrix (and which only with a misprint)."""

from __future__ import annotations

from ..element.coefficients import load_tables
from .layouts import ADOPTED, N_DOF, derived_entry
from .reading import Member, ReadingError, parse_entry
from .results import Unprinted
from .transcription import apply_corrections


def _shown_members(line: dict) -> list[Member]:
    try:
        members, _ = parse_entry(apply_corrections(line["reading"], line.get("corrections", [])), line["matrix"])
    except ReadingError:
        return []
    return members


def _misprinted_members(line: dict) -> set[tuple[str, int, int]]:
    """Members a misprint line shows only with a misprinted value."""
    spec = line.get("misprint")
    if spec is None:
        return set()
    return {(m.matrix, m.row, m.col) for m in _shown_members(line)
            if spec.get("scope", "member") == "value" or m.text().lstrip("-") == spec["member"]}


def unprinted(lines: list[dict], transforms: dict[str, str]) -> list[Unprinted]:
    """Per matrix (in table order): the derived nonzero entries (stored triangle) no printed member
    shows, and those shown only with a misprinted value."""
    shown: set[tuple[str, int, int]] = set()
    misprinted: set[tuple[str, int, int]] = set()
    for line in lines:
        if line["kind"] != "entry":
            continue
        bad = _misprinted_members(line)
        misprinted |= bad
        shown |= {(m.matrix, m.row, m.col) for m in _shown_members(line)} - bad
    out = []
    for name, table in load_tables().items():
        transform = transforms.get(name)
        positions = ([(r, 1) for r in range(1, N_DOF + 1)] if table.is_vector else
                     [(r, c) for c in range(1, N_DOF + 1) for r in range(c, N_DOF + 1)])
        nonzero = [(r, c) for r, c in positions
                   if derived_entry(table, r, c, ADOPTED, transform) is not None]
        text = {(r, c): f"{{{name}{r}}}" if table.is_vector else f"({r},{c})" for r, c in nonzero}
        out.append(Unprinted(
            matrix=name, listing=f"2 [N][{name}]" if transform else name, nonzero=len(nonzero),
            not_shown=tuple(text[rc] for rc in nonzero if (name, *rc) not in shown | misprinted),
            misprinted=tuple(text[rc] for rc in nonzero if (name, *rc) in misprinted - shown)))
    return out
