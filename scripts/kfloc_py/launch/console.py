"""The launcher's terminal: process lines with a "[name]" prefix and the status line.

On a terminal the status is one line at the bottom that is redrawn in place, and
process lines are printed above it; elsewhere (a pipe, a CI log) the status is
printed as an ordinary line every few seconds.
"""
import os
import sys

# Distinct, readable on dark and light backgrounds; the launcher's own lines are bold.
PALETTE = ("36", "33", "32", "35", "34", "91", "96", "93", "92", "95", "94")
CLEAR_LINE = "\r\033[K"


class Console:
    def __init__(self, stream=None, colour=None):
        self.stream = stream or sys.stdout
        self.tty = self.stream.isatty()
        if colour is None:
            colour = self.tty and "NO_COLOR" not in os.environ
        self.colour = colour
        self.colours = {}
        self.width = max(self.prefix_width(["launch"]), 0)
        self._status = ""

    def register(self, names):
        for index, name in enumerate(names):
            self.colours[name] = PALETTE[index % len(PALETTE)]
        self.width = self.prefix_width(list(names) + ["launch"])

    @staticmethod
    def prefix_width(names):
        return max(len(n) for n in names) + 2

    def line(self, name, text):
        prefix = f"[{name}]".ljust(self.width)
        if self.colour:
            code = "1" if name == "launch" else self.colours.get(name, "0")
            prefix = f"\033[{code}m{prefix}\033[0m"
        self._write(f"{prefix} {text}\n")

    def status(self, text):
        """Shows the status: redrawn in place on a terminal, a plain line otherwise."""
        if self.tty:
            self._status = text
            self._write("")
        else:
            self.line("launch", text)

    def clear_status(self):
        if self.tty and self._status:
            self.stream.write(CLEAR_LINE)
            self.stream.flush()
        self._status = ""

    def _write(self, text):
        if self.tty and self._status:
            text = CLEAR_LINE + text + self._fit(self._status)
        self.stream.write(text)
        self.stream.flush()

    def _fit(self, text):
        # A status wider than the terminal would wrap and could no longer be redrawn.
        try:
            columns = os.get_terminal_size(self.stream.fileno()).columns
        except (OSError, ValueError):
            columns = 0
        columns = columns or 120  # a pseudo-terminal without a size says 0
        return text if len(text) < columns else text[:max(columns - 2, 0)] + "…"
