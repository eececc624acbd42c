"""The kfloc programs a Monte Carlo run calls (kfloc-batch-generate, kfloc-replay): found
in $KFLOC_BUILD/bin first, then on PATH, and run with their output kept for the error."""
from __future__ import annotations

import os
import pathlib
import shutil
import subprocess


def kfloc_binary(name: str) -> str:
    """Path of program `name`; FileNotFoundError when it is neither built nor on PATH."""
    build = os.environ.get("KFLOC_BUILD")
    if build and (pathlib.Path(build) / "bin" / name).is_file():
        return str(pathlib.Path(build) / "bin" / name)
    found = shutil.which(name)
    if not found:
        raise FileNotFoundError(f"{name} not found (build first; scripts/montecarlo does)")
    return found


def run_checked(cmd: list, what: str):
    """Runs `cmd`; RuntimeError naming `what`, the command and its last lines on failure."""
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        tail = "\n".join(p.stdout.strip().splitlines()[-5:])
        raise RuntimeError(f"{what} failed (exit {p.returncode}): {' '.join(cmd)}\n{tail}")
