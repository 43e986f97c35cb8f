"""The progress display of a long command on stderr (the sweeps of campbell, unbalance, stability; audit)."""

from __future__ import annotations

import sys
import time
from collections.abc import Callable

#: Least time (s) between two redraws of the display (the last step is always drawn).
REDRAW_INTERVAL = 0.1


class Progress:
    """A progress display on stderr while a command works, only when stderr is a terminal:
    tqdm if installed, else a plain counter ending in a carriage return. ``total`` None: not
    known yet (the work's first ``progress(i, total)`` gives it)."""

    def __init__(self, label: str, total: int | None, unit: str = "speed") -> None:
        self.label, self.total, self.drawn = label, total, -float("inf")
        self.active = sys.stderr.isatty() and (total is None or total > 1)
        self.bar = None
        if self.active:
            try:
                from tqdm import tqdm
            except ImportError:
                sys.stderr.write(f"\r{label}: ...")
                sys.stderr.flush()
            else:
                self.bar = tqdm(total=total, desc=label, unit=unit, file=sys.stderr, leave=False)

    def __call__(self, i: int, total: int | None = None) -> None:
        """``i`` of ``total`` units done (the ``progress(i, total)`` of ``analysis`` and ``audit``)."""
        if not self.active:
            return
        total = total or self.total or max(int(i), 1)
        done = max(0, min(int(i), total))
        now = time.monotonic()
        if done < total and now - self.drawn < REDRAW_INTERVAL:
            return  # thousands of small steps (the audit's layouts): a redraw at most every REDRAW_INTERVAL
        self.drawn = now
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
