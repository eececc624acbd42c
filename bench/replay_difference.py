#!/usr/bin/env python3
"""How far apart are two replays of the same log? For a change of the filter core: the
outputs of kfloc-replay before and after it, on the same input log and config.

    bench/replay_difference.py BEFORE.lcmlog AFTER.lcmlog

Per EST_* channel: the message count, whether every time field is equal, the largest
absolute difference of the position (m), of any state and of any covariance entry, and
whether the state and covariance are equal bit for bit. Per INNOV_* channel: the count and
whether every gate decision (`fused`) is the same. STATUS_* is not compared (it carries
wall-clock latencies). Exit status 0 when every channel has the same count, times and gate
decisions, 1 otherwise (the numbers say how far the estimates moved).

Run with the generated types and scripts/ on the path:
    PYTHONPATH=build/lcmtypes:scripts .venv/bin/python bench/replay_difference.py A B
"""
import argparse
import sys

import numpy as np

from kfloc_py.logs.reader import read_log


def compare_estimates(a, b):
    sa = np.array([m.state for m in a])
    sb = np.array([m.state for m in b])
    pa = np.array([m.covariance for m in a])
    pb = np.array([m.covariance for m in b])
    return (f"max |d position| {np.abs(sa[:, :3] - sb[:, :3]).max():.3g} m, "
            f"max |d state| {np.abs(sa - sb).max():.3g}, "
            f"max |d P| {np.abs(pa - pb).max():.3g} (largest |P| {np.abs(pb).max():.3g}), "
            f"bit for bit {bool((sa == sb).all() and (pa == pb).all())}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("before")
    ap.add_argument("after")
    args = ap.parse_args()
    before, after = read_log(args.before), read_log(args.after)
    names = sorted(n for n in set(before.channels) | set(after.channels)
                   if n.startswith(("EST_", "INNOV_")))
    same = True
    for name in names:
        if name not in before.channels or name not in after.channels:
            print(f"{name}: only in {'after' if name in after.channels else 'before'}")
            same = False
            continue
        a, b = before.channels[name].messages, after.channels[name].messages
        if len(a) != len(b):
            print(f"{name}: {len(a)} messages before, {len(b)} after")
            same = False
            continue
        times = all(x.utime == y.utime for x, y in zip(a, b))
        line = f"{name}: {len(a)} messages, times equal {times}"
        if name.startswith("EST_"):
            line += ", " + compare_estimates(a, b)
        else:
            decisions = all(x.fused == y.fused for x, y in zip(a, b))
            line += f", gate decisions equal {decisions}"
            same &= decisions
        same &= times
        print(line)
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
