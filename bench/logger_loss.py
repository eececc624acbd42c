#!/usr/bin/env python3
"""Where does the log lose messages? Several recorders on the same packets, and the kernel's count.

Runs config/launch/underwater.yaml under scripts/launch in a private network namespace for
--seconds wall seconds at --speed, with, beside the launcher's own logger (run.lcmlog,
--logger), extra recorders of the same traffic as processes of the run:

  lcm-logger      the lcm wheel's lcm-logger (what the launcher used before kfloc-logger)
  kfloc-logger-30 kfloc-logger with LCM's default queue of 30 messages (--queue-capacity 30)
  kfloc-logger    kfloc-logger as the launcher runs it (queue of 100,000)

Every log is counted as bench/soak.py counts (seq gaps on SIM_TRUTH, SIM_NOISE_*, EST_*,
STATUS_*). Inside the namespace the kernel's UDP counters (/proc/net/snmp: InDatagrams,
RcvbufErrors, SndbufErrors, InErrors) are read before and after the run, and each socket's
drop counter (/proc/net/udp) shortly before its end (which process owns a socket cannot be
read here: /proc/<pid>/fd of other processes is closed in this sandbox; a logger whose log
has no gap lost nothing on its socket either). --busy N runs N busy loops (outside the
namespace) during the run.

    bench/logger_loss.py [--seconds 60] [--speed 10] [--busy 0] [--json F]
"""
import argparse
import json
import os
import pathlib
import shlex
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))
import soak  # noqa: E402  (the loss count)

RECORDERS = {  # name -> extra arguments of kfloc-logger, or None for lcm-logger
    "lcm-logger": None,
    "kfloc-logger-30": ["--queue-capacity", "30"],
    "kfloc-logger": [],
}


def launch_file(tmp, seconds):
    """underwater.yaml with the extra recorders and a socket snapshot near the end."""
    import lcm
    text = (ROOT / "config/launch/underwater.yaml").read_text().replace(
        "${config_dir}", str(ROOT / "config"))
    lcm_logger = str((pathlib.Path(lcm.LCM_BIN_DIR) / "lcm-logger").resolve())
    extra = []
    for name, args in RECORDERS.items():
        if args is None:
            cmd = [lcm_logger, "--flush-interval=100", "--invert-channels",
                   "--channel=LCM_SELF_TEST", "-f", f"${{out}}/{name}.lcmlog"]
        else:
            cmd = ["kfloc-logger", "--skip", "LCM_SELF_TEST", *args, f"${{out}}/{name}.lcmlog"]
        extra.append(f"  - name: rec-{name}\n    required: false\n    command: {json.dumps(cmd)}\n")
    snap = f"sleep {max(1.0, seconds - 3)}; cat /proc/net/udp > ${{out}}/proc-net-udp.txt; sleep 3600"
    extra.append(f"  - name: sockets\n    required: false\n    command: [bash, -c, {json.dumps(snap)}]\n")
    path = tmp / "launch" / "loss.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text + "".join(extra))
    return path


def udp_counters(text):
    lines = [line.split() for line in text.splitlines() if line.startswith("Udp:")]
    return dict(zip(lines[0][1:], map(int, lines[1][1:]))) if len(lines) >= 2 else {}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--seconds", type=float, default=60.0, help="wall seconds (default 60)")
    p.add_argument("--speed", type=float, default=10.0)
    p.add_argument("--logger", choices=("kfloc", "lcm"), default="kfloc")
    p.add_argument("--busy", type=int, default=0, help="busy loops during the run")
    p.add_argument("--keep", help="keep the run folder here")
    p.add_argument("--json", help="write the results as JSON")
    args = p.parse_args()
    with tempfile.TemporaryDirectory(prefix="kfloc-loss-") as tmp_name:
        tmp = pathlib.Path(args.keep or tmp_name)
        tmp.mkdir(parents=True, exist_ok=True)
        out = tmp / "run"
        launch = [str(ROOT / "scripts/launch"), str(launch_file(tmp, args.seconds)),
                  "--speed", str(args.speed), "--duration", str(args.seconds), "--out", str(out),
                  "--status-interval", "0", "--logger", args.logger]
        inner = (soak.NETNS_SETUP + f" && cat /proc/net/snmp > {tmp}/snmp-before.txt && "
                 + " ".join(map(shlex.quote, launch))
                 + f"; rc=$?; cat /proc/net/snmp > {tmp}/snmp-after.txt; exit $rc")
        env = dict(os.environ)
        env.pop("LCM_DEFAULT_URL", None)
        busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"])
                for _ in range(args.busy)]
        try:
            with open(tmp / "launcher.out", "w") as log:
                code = subprocess.call(["unshare", "--net", "bash", "-c", inner], env=env,
                                       stdout=log, stderr=subprocess.STDOUT)
        finally:
            for b in busy:
                b.kill()
                b.wait()
        load = os.getloadavg()
        before = udp_counters((tmp / "snmp-before.txt").read_text())
        after = udp_counters((tmp / "snmp-after.txt").read_text())
        kernel = {k: after.get(k, 0) - before.get(k, 0) for k in after}
        sockets = []
        udp = out / "proc-net-udp.txt"
        if udp.exists():
            for line in udp.read_text().splitlines()[1:]:
                f = line.split()
                sockets.append({"local": f[1], "rx_queue": int(f[4].split(":")[1], 16),
                                "drops": int(f[-1]), "inode": f[9]})
        logs = {"run.lcmlog (" + args.logger + ")": out / "run.lcmlog"}
        logs.update({name: out / f"{name}.lcmlog" for name in RECORDERS})
        results = {}
        for name, path in logs.items():
            count, lost, *_ = soak.read_log(path, [])
            results[name] = {"messages": sum(count.values()), "lost": sum(lost.values()),
                             "lost_by_channel": dict(lost)}
        warnings = [line.strip() for line in (out / "rec-kfloc-logger-30.log").read_text().splitlines()
                    if "queue" in line and "warn" in line]
    print(f"launcher exit {code}; {args.seconds:.0f} s at --speed {args.speed}, {args.busy} busy "
          f"loops; load average after: {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    print("\n| log | messages with a seq | lost | lost % |")
    print("|---|---|---|---|")
    for name, r in results.items():
        pct = 100.0 * r["lost"] / max(1, r["messages"] + r["lost"])
        print(f"| {name} | {r['messages']} | {r['lost']} | {pct:.4f} |")
    print("\nkernel UDP counters in the namespace over the run: "
          + ", ".join(f"{k} {kernel.get(k, 0)}" for k in
                      ("InDatagrams", "RcvbufErrors", "SndbufErrors", "InErrors", "NoPorts")))
    print("sockets with drops (/proc/net/udp, 3 s before the end): "
          + (", ".join(str(s["drops"]) for s in sockets if s["drops"]) or "none")
          + f" of {len(sockets)} sockets")
    if warnings:
        print("kfloc-logger-30 said: " + warnings[0])
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(
            {"launcher_exit": code, "seconds": args.seconds, "speed": args.speed,
             "busy": args.busy, "load_after": load, "logs": results, "kernel": kernel,
             "sockets": sockets, "warnings": warnings}, indent=1))
    return 0 if code == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
