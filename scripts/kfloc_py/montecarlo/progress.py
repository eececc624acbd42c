"""The progress bar of a Monte Carlo over seeds (scripts/montecarlo,
scripts/indoor-experiments)."""
from __future__ import annotations

import sys
import time


class Progress:
    """A one-line progress bar on stderr (a line per 10 % when stderr is not a terminal)."""

    def __init__(self, total: int, out=sys.stderr):
        self.total, self.done, self.out = total, 0, out
        self.t0 = time.monotonic()
        self.tty = out.isatty()
        self.last_decile = -1

    def step(self, note: str = ""):
        self.done += 1
        el = time.monotonic() - self.t0
        eta = el / self.done * (self.total - self.done)
        filled = int(30 * self.done / self.total)
        line = (f"[{'#' * filled}{'.' * (30 - filled)}] {self.done}/{self.total} runs  "
                f"{el:5.0f} s elapsed, ETA {eta:4.0f} s  {note}")
        if self.tty:
            print("\r" + line.ljust(100), end="" if self.done < self.total else "\n", file=self.out, flush=True)
        elif self.done * 10 // self.total > self.last_decile:
            self.last_decile = self.done * 10 // self.total
            print(line, file=self.out, flush=True)
