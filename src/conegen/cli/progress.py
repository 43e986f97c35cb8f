"""The progress display of a sweep on stderr (campbell, unbalance, stability)."""

from __future__ import annotations

import sys
from collections.abc import Callable


class Progress:
    """A progress display on stderr while a sweep runs, only when stderr is a terminal:
    tqdm if installed, else a plain counter ending in a carriage return."""

    def __init__(self, label: str, total: int) -> None:
        self.label, self.total = label, total
        self.active = sys.stderr.isatty() and total > 1
        self.bar = None
        if self.active:
            try:
                from tqdm import tqdm
            except ImportError:
                pass
            else:
                self.bar = tqdm(total=total, desc=label, unit="speed", file=sys.stderr, leave=False)

    def __call__(self, i: int, total: int | None = None) -> None:
        """``i`` of ``total`` speeds done (the ``progress(i, total)`` of ``analysis``)."""
        if not self.active:
            return
        total = total or self.total
        done = max(0, min(int(i), total))
        if self.bar is not None:
            self.bar.total = total
            self.bar.n = done
            self.bar.refresh()
        else:
            sys.stderr.write(f"\r{self.label}: {done}/{total}")
            sys.stderr.flush()

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc) -> None:
        if not self.active:
            return
        if self.bar is not None:
            self.bar.close()
        else:
            sys.stderr.write("\r" + " " * (len(self.label) + 24) + "\r")
            sys.stderr.flush()

    @property
    def callback(self) -> Callable[[int, int], None] | None:
        """What the analysis is given: this display, or None when nothing is shown."""
        return self if self.active else None
