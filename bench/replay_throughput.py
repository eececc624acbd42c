#!/usr/bin/env python3
"""Replay throughput: measurements per CPU second of kfloc-replay, EKF and UKF, on a batch log
of the deployed underwater scenario, for one or more builds in one run (e.g. the tree before
and after a change: the same log, the repetitions of the builds interleaved so that a change
of the machine's load falls on all of them alike).

    bench/replay_throughput.py [--build DIR --label NAME ...] [--duration 600] [--repeat 5]
                               [--output full --output no-innovations ...] [--profile]

A measurement is one SENSOR_* event of the input log (what the estimator decodes and fuses
or rejects); the CPU time is the replay process' user + system time (os.wait4), so other
processes on a shared machine inflate it far less than the wall time. Prints the machine, the
load average before and after, and one table row per (build, filter, output): median CPU
seconds and measurements per CPU second, and the first build's CPU time over this one's
("-" where the first build lacks that output option).

--profile records the last build's replays with perf (when installed) and splits their CPU
samples into the filter core (kfloc::filter, kfloc::models, Eigen, libm: the predict and
update steps) and the rest (decode, engine, messages, log I/O, kernel).
"""
import argparse
import os
import pathlib
import platform
import re
import shutil
import statistics
import struct
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
OUTPUTS = {  # name: kfloc-replay flags
    "full": [],
    "no-innovations": ["--no-innovations"],
    "estimates-only": ["--estimates-only"],
    "estimates-only+no-innovations": ["--estimates-only", "--no-innovations"],
    # For sweeps: inputs in measurement order, no rewinds (docs/engine.md); other estimates.
    "measurement-order": ["--measurement-order"],
    "measurement-order+estimates-only+no-innovations": ["--measurement-order", "--estimates-only",
                                                        "--no-innovations"],
}
SYNC = b"\xed\xa1\xda\x01"


def count_measurements(path):
    """SENSOR_* events of an lcm-log, read from the event headers."""
    data = path.read_bytes()
    at, n = 0, 0
    while at < len(data):
        if data[at:at + 4] != SYNC:
            sys.exit(f"{path}: not an lcm-log (no sync word at byte {at})")
        channel_len, data_len = struct.unpack_from(">ii", data, at + 20)
        n += data[at + 28:at + 28 + channel_len].startswith(b"SENSOR_")
        at += 28 + channel_len + data_len
    return n


def cpu_seconds(argv, out):
    """Runs argv; returns (user + system CPU seconds, wall seconds) of that process. The
    previous run's output `out` is removed first: truncating it would charge the replay for
    freeing its pages (and ext4 then flushes the rewritten file on close)."""
    out.unlink(missing_ok=True)
    start = time.monotonic()
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.monotonic() - start
    proc.returncode = os.waitstatus_to_exitcode(status)
    err = proc.stderr.read().decode(errors="replace")
    proc.stderr.close()
    if proc.returncode != 0:
        sys.exit(f"{' '.join(map(str, argv))} failed ({proc.returncode}):\n{err}")
    return usage.ru_utime + usage.ru_stime, wall


def replay_argv(build, config, log, out, algorithm, output):
    return [str(build / "bin" / "kfloc-replay"), "--config", str(config), "--in", str(log),
            "--out", str(out), "--filter", algorithm, "--log-level", "warn", *OUTPUTS[output]]


def supports(build, output):
    if not OUTPUTS[output]:
        return True
    help_text = subprocess.run([str(build / "bin" / "kfloc-replay"), "--help"],
                               capture_output=True, text=True).stdout
    return all(flag in help_text for flag in OUTPUTS[output])


def machine():
    model = "unknown CPU"
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{platform.node()}: {os.cpu_count()} CPUs, {model}, {platform.system()} {platform.release()}"


# perf self-time symbols of the filter core (the predict and update steps), judged by the
# function's own scope with template arguments removed: FusionEngine<UnderwaterFuser<Ekf<..>>>
# is the engine, not the filter.
FILTER_CORE = re.compile(r"^(kfloc::filter::|kfloc::models::|Eigen::)")
FILTER_DSO = re.compile(r"^libm[.-]")
FILTER_PLT = re.compile(r"^(exp|log|sin|cos|sincos|tan|atan2?|sqrt|pow|hypot)f?@plt$")


def without_templates(symbol):
    out, depth = [], 0
    for ch in symbol:
        if ch == "<":
            depth += 1
        elif ch == ">" and depth > 0:
            depth -= 1
        elif depth == 0:
            out.append(ch)
    return "".join(out)


def category(dso, kind, symbol):
    name = without_templates(symbol)
    if FILTER_CORE.match(name) or FILTER_DSO.match(dso) or FILTER_PLT.match(name):
        return "filter core"
    if kind == "k":
        return "kernel (file I/O)"
    if name.startswith(("kfloc::LogReader", "kfloc::LogWriter")):
        return "log I/O"
    if re.search(r"_t::_?_?(encode|decode)|OutputPublisher", name):
        return "message encode/decode"
    if name.startswith("kfloc::estimator::"):
        return "engine, fusers, node"
    if dso.startswith("libc"):
        return "libc (memcpy, ...)"
    return "other"


def profile(build, config, log, out, algorithm, output):
    """{category: percent of the replay's CPU samples}."""
    data = out.with_suffix(".perf")
    out.unlink(missing_ok=True)
    subprocess.run(["perf", "record", "-q", "-o", str(data), "--",
                    *replay_argv(build, config, log, out, algorithm, output)],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    report = subprocess.run(["perf", "report", "-i", str(data), "--no-children", "--stdio",
                             "--sort", "dso,symbol", "-g", "none", "--percent-limit", "0"],
                            capture_output=True, text=True, check=True).stdout
    shares = {}
    for line in report.splitlines():
        m = re.match(r"\s*([\d.]+)%\s+(\S+)\s+\[(.)\]\s+(.*)$", line)
        if m:
            c = category(m[2], m[3], m[4].strip())
            shares[c] = shares.get(c, 0.0) + float(m[1])
    return shares


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", action="append", type=pathlib.Path,
                    help="build tree with bin/kfloc-replay (repeatable; default: build/)")
    ap.add_argument("--label", action="append", help="a name per --build for the table")
    ap.add_argument("--config", type=pathlib.Path, default=ROOT / "config" / "underwater.yaml",
                    help="scenario (default: the deployed config/underwater.yaml)")
    ap.add_argument("--duration", type=float, default=600.0, help="simulated seconds of the log")
    ap.add_argument("--seed", type=int, default=1, help="seed of the batch log")
    ap.add_argument("--repeat", type=int, default=5, help="runs per cell (median)")
    ap.add_argument("--filter", action="append", choices=["ekf", "ukf"],
                    help="repeatable; default: both")
    ap.add_argument("--output", action="append", choices=list(OUTPUTS),
                    help="what the replay writes (repeatable; default: full)")
    ap.add_argument("--profile", action="store_true",
                    help="split the last build's CPU time into filter core and rest (perf)")
    args = ap.parse_args()
    builds = [b.resolve() for b in (args.build or [ROOT / "build"])]
    labels = args.label or [str(b) for b in builds]
    if len(labels) != len(builds):
        ap.error("--label must be given once per --build")
    for b in builds:
        if not (b / "bin" / "kfloc-replay").is_file():
            ap.error(f"{b}: no bin/kfloc-replay (build it first)")
    filters = args.filter or ["ekf", "ukf"]
    outputs = args.output or ["full"]
    if args.profile and shutil.which("perf") is None:
        ap.error("--profile needs perf (Debian: linux-perf)")

    with tempfile.TemporaryDirectory(prefix="kfloc-replay-bench-") as tmp:
        tmp = pathlib.Path(tmp)
        log = tmp / "in.lcmlog"
        subprocess.run([str(builds[-1] / "bin" / "kfloc-batch-generate"), "--config",
                        str(args.config), "--seed", str(args.seed), "--duration",
                        str(args.duration), "--out", str(log), "--log-level", "warn"], check=True)
        measurements = count_measurements(log)
        print(f"machine: {machine()}")
        print(f"log: {args.config.name}, seed {args.seed}, {args.duration:g} s, "
              f"{log.stat().st_size / 1e6:.1f} MB, {measurements} measurements (SENSOR_*)")
        print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
        cells = [(b, f, o) for f in filters for o in outputs for b in range(len(builds))
                 if supports(builds[b], o)]
        times = {c: [] for c in cells}
        for _ in range(args.repeat):
            for c in cells:
                b, f, o = c
                out = tmp / "out.lcmlog"
                times[c].append(cpu_seconds(replay_argv(builds[b], args.config, log, out, f, o),
                                            out))
        print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
        print(f"\nmedian of {args.repeat} runs each (CPU = user + system of kfloc-replay)\n")
        print("| build | filter | output | CPU s | wall s | measurements / CPU s | vs first build |")
        print("|---|---|---|---|---|---|---|")
        for c in cells:
            b, f, o = c
            cpu = statistics.median(t[0] for t in times[c])
            wall = statistics.median(t[1] for t in times[c])
            first = times.get((0, f, o))
            ratio = f"{statistics.median(t[0] for t in first) / cpu:.2f}x" if first else "-"
            print(f"| {labels[b]} | {f.upper()} | {o} | {cpu:.3f} | {wall:.3f} | "
                  f"{measurements / cpu / 1e3:.0f}k | {ratio} |")
        if args.profile:
            print(f"\nwhere {labels[-1]}'s CPU time goes (perf, self time per function)\n")
            print("| filter | output | filter core % | rest % | the rest, largest first |")
            print("|---|---|---|---|---|")
            for f in filters:
                for o in outputs:
                    shares = profile(builds[-1], args.config, log, tmp / "out.lcmlog", f, o)
                    core = shares.pop("filter core", 0.0)
                    rest = ", ".join(f"{c} {p:.1f}" for c, p in
                                     sorted(shares.items(), key=lambda x: -x[1]))
                    print(f"| {f.upper()} | {o} | {core:.1f} | {100 - core:.1f} | {rest} |")


if __name__ == "__main__":
    main()
