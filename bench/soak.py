#!/usr/bin/env python3
"""Soak: the underwater launch file for a long simulated time with random kill -9.

Runs config/launch/underwater.yaml (simulator, seven drivers, EKF and UKF estimators,
kfloc-logger) under scripts/launch in a private network namespace, for --sim-seconds of
simulated time at --speed. Every U(--kill-every) wall seconds one driver or estimator of the
run, drawn at random (--seed), gets SIGKILL; the launcher restarts it. Every 2 s the resident
memory of each estimator process is sampled from /proc. After the run the log is read back:

  loss       per channel whose seq counts every message (SIM_TRUTH, SIM_NOISE_*, EST_*,
             STATUS_*), messages missing inside one sender's run (a restarted
             sender counts from 0 again: that starts a new run, it is not loss)
  recovery   per kill, the simulated seconds until every estimator's position error (against
             SIM_TRUTH, interpolated) is back under --recovered m; for a killed estimator from
             the kill until its own estimates are
  RSS        per estimator process that lived longer than --rss-warmup s: the spread of its
             resident memory after the warm-up

    bench/soak.py [--sim-seconds 3600] [--speed 10] [--kill-every 30 90] [--seed 1]
                  [--logger kfloc|lcm] [--json F]

Needs `unshare --net` (root or user namespaces) and a built tree (scripts/test builds it).
"""
import argparse
import bisect
import collections
import json
import os
import pathlib
import random
import shlex
import signal
import struct
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
NETNS_SETUP = ("ip link set lo up && ip link set lo multicast on && "
               "ip route add 224.0.0.0/4 dev lo")
# Channels whose seq counts every message of its sender (as scripts/launch counts loss):
# SENSOR_* numbers sample instants, where designed dropouts leave gaps.
CONTIGUOUS = ("SIM_TRUTH", "SIM_NOISE_", "EST_", "STATUS_")


def processes_in(netns_inode):
    """{pid: name} of the run's drivers and estimators (same network namespace)."""
    out = {}
    for entry in pathlib.Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            if os.stat(entry / "ns" / "net").st_ino != netns_inode:
                continue
            argv = (entry / "cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        args = [a.decode() for a in argv if a]
        if not args:
            continue
        exe = pathlib.Path(args[0]).name
        if exe == "kfloc-driver" and "--sensor" in args:
            out[int(entry.name)] = args[args.index("--sensor") + 1]
        elif exe == "kfloc-estimator" and "--name" in args:
            out[int(entry.name)] = args[args.index("--name") + 1]
    return out


def rss_kb(pid):
    try:
        for line in pathlib.Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    except OSError:
        pass
    return None


def run(args, out_dir):
    launch = [str(ROOT / "scripts" / "launch"), str(ROOT / "config/launch/underwater.yaml"),
              "--speed", str(args.speed), "--out", str(out_dir), "--status-interval", "30",
              "--args", f"simulator=--duration {args.sim_seconds}", "--logger", args.logger]
    inner = NETNS_SETUP + " && exec " + " ".join(shlex.quote(a) for a in launch)
    env = dict(os.environ)
    env.pop("LCM_DEFAULT_URL", None)
    launcher = subprocess.Popen(["unshare", "--net", "bash", "-c", inner], env=env,
                                stdout=open(out_dir.parent / "launcher.out", "w"),
                                stderr=subprocess.STDOUT)
    time.sleep(1.0)
    netns = os.stat(f"/proc/{launcher.pid}/ns/net").st_ino
    rng = random.Random(args.seed)
    started = time.monotonic()
    next_kill = started + rng.uniform(*args.kill_every)
    kills, rss = [], collections.defaultdict(list)  # pid -> [(wall s, kB)]
    names = {}
    while launcher.poll() is None:
        time.sleep(2.0)
        now = time.monotonic()
        procs = processes_in(netns)
        names.update(procs)
        for pid, name in procs.items():
            if name in ("ekf", "ukf"):
                kb = rss_kb(pid)
                if kb is not None:
                    rss[pid].append((now - started, kb))
        if now >= next_kill and procs:
            pid = rng.choice(sorted(procs))
            try:
                os.kill(pid, signal.SIGKILL)
                kills.append({"wall": now - started, "wall_epoch_us": int(time.time() * 1e6),
                              "name": procs[pid], "pid": pid})
                print(f"{now - started:7.1f} s  kill -9 {procs[pid]} (pid {pid})", flush=True)
            except ProcessLookupError:
                pass
            next_kill = now + rng.uniform(*args.kill_every)
    return launcher.returncode, kills, rss, names


def channels_of(name):
    """The channels with a contiguous seq that the process `name` publishes."""
    if name in ("ekf", "ukf"):
        return ["EST_" + name.upper(), "STATUS_" + name.upper()]
    return ["SIM_NOISE_" + name.upper()]


def read_log(path, kills):
    """Loss by seq, the point where each killed process was back, the filters' periodic
    estimates and the truth. A gap in a channel's seq is loss unless a kill of its sender lies
    inside it: then it is the outage (a restarted driver goes on with the seq of its sample
    instants, a restarted estimator starts again at 0)."""
    import lcm
    sys.path.insert(0, str(ROOT / "build" / "lcmtypes"))
    from kfloc import estimate_t, truth_t
    kills_on = collections.defaultdict(list)  # channel -> [kill]
    for k in kills:
        for c in channels_of(k["name"]):
            kills_on[c].append(k)
    last = {}  # channel -> (seq, logger timestamp)
    lost, count = collections.Counter(), collections.Counter()
    truth_t_us, truth_pos, est = [], [], collections.defaultdict(list)
    wall_to_sim = []  # (logger timestamp us, truth utime us)
    log = lcm.EventLog(str(path), "r")
    for e in log:
        c = e.channel
        if c == "SIM_TRUTH":
            t = truth_t.decode(e.data)
            truth_t_us.append(t.utime)
            truth_pos.append(tuple(t.position))
            wall_to_sim.append((e.timestamp, t.utime))
        elif c.startswith("EST_"):
            m = estimate_t.decode(e.data)
            if not m.after_update:  # the 10 Hz periodic estimates are enough to judge
                est[c[4:].lower()].append((m.utime, tuple(m.position)))
        if not c.startswith(CONTIGUOUS) or len(e.data) < 24:
            continue
        seq = struct.unpack(">q", e.data[16:24])[0]
        count[c] += 1
        if c in last and seq != last[c][0] + 1:
            prev_seq, prev_ts = last[c]
            outage = [k for k in kills_on[c] if prev_ts <= k["wall_epoch_us"] <= e.timestamp]
            for k in outage:
                k.setdefault("back_epoch_us", e.timestamp)
            if not outage and seq > prev_seq + 1:
                lost[c] += seq - prev_seq - 1
        last[c] = (seq, e.timestamp)
    log.close()
    return count, lost, truth_t_us, truth_pos, est, wall_to_sim


def error_at(truth_t_us, truth_pos, utime, position):
    k = bisect.bisect_left(truth_t_us, utime)
    if k <= 0 or k >= len(truth_t_us):
        return None
    t0, t1 = truth_t_us[k - 1], truth_t_us[k]
    w = (utime - t0) / (t1 - t0) if t1 > t0 else 0.0
    p = [a + w * (b - a) for a, b in zip(truth_pos[k - 1], truth_pos[k])]
    return sum((x - y) ** 2 for x, y in zip(position, p)) ** 0.5


def first_good_after(stream, start_us, truth_t_us, truth_pos, limit):
    """Utime of the first estimate at or after start_us with an error under limit."""
    k = bisect.bisect_left([u for u, _ in stream], start_us)
    for utime, position in stream[k:]:
        err = error_at(truth_t_us, truth_pos, utime, position)
        if err is not None and err < limit:
            return utime
    return None


def max_error(stream, start_us, end_us, truth_t_us, truth_pos):
    k = bisect.bisect_left([u for u, _ in stream], start_us)
    errs = [error_at(truth_t_us, truth_pos, u, p) for u, p in stream[k:] if u <= end_us]
    return max((e for e in errs if e is not None), default=0.0)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--sim-seconds", type=float, default=3600.0)
    p.add_argument("--speed", type=float, default=10.0)
    p.add_argument("--kill-every", type=float, nargs=2, default=[30.0, 90.0], metavar=("MIN", "MAX"),
                   help="wall seconds between kills, drawn uniformly (default 30 90)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--recovered", type=float, default=0.1, help="error bound, m (default 0.1)")
    p.add_argument("--rss-warmup", type=float, default=20.0, help="wall s before RSS counts")
    p.add_argument("--logger", choices=("kfloc", "lcm"), default="kfloc",
                   help="the launcher's logger: kfloc-logger (default) or lcm-logger")
    p.add_argument("--keep", help="keep the run folder here")
    p.add_argument("--json", help="write the results as JSON")
    args = p.parse_args()

    with tempfile.TemporaryDirectory(prefix="kfloc-soak-") as tmp:
        out_dir = pathlib.Path(args.keep or tmp) / "run"
        out_dir.parent.mkdir(parents=True, exist_ok=True)
        code, kills, rss, names = run(args, out_dir)
        count, lost, truth_t_us, truth_pos, est, wall_to_sim = read_log(
            out_dir / "run.lcmlog", kills)

    walls = [w for w, _ in wall_to_sim]

    def sim_at(wall_epoch_us):
        return wall_to_sim[min(bisect.bisect_left(walls, wall_epoch_us), len(walls) - 1)][1]

    rows = []
    for k in kills:
        kill_sim = sim_at(k["wall_epoch_us"])
        back_wall = k.get("back_epoch_us")  # its first message after the outage
        row = {**k, "sim_s": kill_sim / 1e6, "restarted_after_s": None, "recovered_after_s": None}
        if back_wall is not None:
            back_sim = sim_at(back_wall)
            row["restarted_after_s"] = (back_sim - kill_sim) / 1e6
            good = [first_good_after(est[f], back_sim, truth_t_us, truth_pos, args.recovered)
                    for f in ("ekf", "ukf")]
            if all(g is not None for g in good):
                row["recovered_after_s"] = (max(good) - kill_sim) / 1e6
        row["max_error_other_m"] = max(
            max_error(est[f], kill_sim, kill_sim + 30e6, truth_t_us, truth_pos)
            for f in ("ekf", "ukf") if f != k["name"])
        rows.append(row)
    rss_rows = []
    for pid, samples in rss.items():
        after = [kb for t, kb in samples if t - samples[0][0] >= args.rss_warmup]
        if len(after) >= 2:
            rss_rows.append({"name": names.get(pid), "pid": pid, "samples": len(after),
                             "first_kb": after[0], "last_kb": after[-1],
                             "spread_kb": max(after) - min(after)})
    total, total_lost = sum(count.values()), sum(lost.values())
    result = {"launcher_exit": code, "logger": args.logger, "sim_seconds": args.sim_seconds, "speed": args.speed,
              "kills": rows, "rss": rss_rows, "messages": total, "lost": total_lost,
              "lost_by_channel": dict(lost),
              "truth_end_s": truth_t_us[-1] / 1e6 if truth_t_us else 0.0}
    print(f"\nlauncher exit {code}; simulated {result['truth_end_s']:.0f} s at --speed {args.speed}")
    print(f"log: {total} messages with a seq, {total_lost} lost"
          + (f" ({', '.join(f'{c} {n}' for c, n in sorted(lost.items()))})" if lost else ""))
    print("\n| wall s | killed | at sim s | back after (sim s) | both filters < %.2f m after (sim s) "
          "| max error of the other filter(s) in 30 s (m) |" % args.recovered)
    print("|---|---|---|---|---|---|")
    for r in rows:
        fmt = lambda v: "never" if v is None else f"{v:.2f}"  # noqa: E731
        print(f"| {r['wall']:.0f} | {r['name']} | {r['sim_s']:.1f} | {fmt(r['restarted_after_s'])} "
              f"| {fmt(r['recovered_after_s'])} | {r['max_error_other_m']:.3f} |")
    print("\n| estimator process | samples | RSS first kB | RSS last kB | spread kB |")
    print("|---|---|---|---|---|")
    for r in sorted(rss_rows, key=lambda r: (r["name"] or "", r["pid"])):
        print(f"| {r['name']} (pid {r['pid']}) | {r['samples']} | {r['first_kb']} | "
              f"{r['last_kb']} | {r['spread_kb']} |")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(result, indent=1))
    ok = (code == 0 and total_lost == 0 and all(r["recovered_after_s"] is not None for r in rows)
          and all(r["spread_kb"] <= 1024 for r in rss_rows))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
