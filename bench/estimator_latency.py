#!/usr/bin/env python3
"""Latency of the real-time path, measured through LCM in a private network namespace.

A publisher process sends the sensor messages of a batch log at the thesis' rates (or N
times faster), paced by their log timestamps; kfloc-estimator fuses them; a subscriber
process records when each fused estimate arrives. Per fused measurement the latency is
  send of the SENSOR_* message -> arrival of the EST_* published for it
(the EST that comes just before the measurement's INNOV: the node publishes both from one
update, EST first). In the same run the publisher sends raw 200-byte pings on a channel
nobody else uses, interleaved with the sensor messages, so one raw LCM hop is measured under
the same load. Both processes stamp with CLOCK_MONOTONIC (time.monotonic_ns), one clock.

    bench/estimator_latency.py [--speed 1 --speed 10] [--filter ekf --filter ukf] [--duration S]
                               [--rt-priority N]

--rt-priority N runs the estimator (its own --rt-priority N --mlock), the publisher and the
subscriber under SCHED_FIFO priority N, as a vehicle computer would run the estimator; it
needs CAP_SYS_NICE (root) and fails otherwise.

Prints one table row per (filter, speed): p50 / p99 / max of both, and the p50 ratio.
"""
import argparse
import json
import multiprocessing as mp
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
# The generated message types and our package, for this process and its forked children.
sys.path[:0] = [str(ROOT / "build" / "lcmtypes"), str(ROOT / "scripts")]
URL = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
PING = "BENCH_RAW_PING"


def realtime(priority):
    """SCHED_FIFO for this process: the publisher's and subscriber's own scheduling jitter
    would otherwise dominate the p99 of a path the estimator runs at real-time priority."""
    if priority:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))


def publisher(events, speed, ping_every, out_path, ready, priority):
    realtime(priority)
    import lcm
    lc = lcm.LCM(URL)
    if not ready.wait(timeout=30):
        raise SystemExit("the subscriber did not start within 30 s")
    sent, pings = {}, []
    t0_log = events[0][0]
    t0 = time.monotonic_ns() + 200_000_000
    for k, (ts, channel, data, utime) in enumerate(events):
        due = t0 + int((ts - t0_log) * 1000 / speed)
        while True:
            now = time.monotonic_ns()
            if now >= due:
                break
            time.sleep(min((due - now) / 1e9, 0.002))
        sent[f"{channel}/{utime}"] = time.monotonic_ns()
        lc.publish(channel, data)
        if k % ping_every == 0:
            stamp = time.monotonic_ns()
            lc.publish(PING, stamp.to_bytes(8, "big") + bytes(192))
            pings.append(stamp)
    pathlib.Path(out_path).write_text(json.dumps({"sent": sent}))


def subscriber(name, out_path, ready, stop, priority):
    realtime(priority)
    import lcm
    from kfloc import estimate_t, innovation_t
    lc = lcm.LCM(URL)
    est, pairs, raw = [], [], []
    last_est = [None]

    def on_est(channel, data):
        last_est[0] = time.monotonic_ns()

    def on_innov(channel, data):
        m = innovation_t.decode(data)
        if last_est[0] is not None:
            pairs.append((f"SENSOR_{m.sensor.upper()}/{m.utime}", last_est[0]))
        last_est[0] = None

    def on_ping(channel, data):
        raw.append(time.monotonic_ns() - int.from_bytes(data[:8], "big"))

    lc.subscribe(f"EST_{name.upper()}", on_est)
    lc.subscribe(f"INNOV_{name.upper()}", on_innov)
    lc.subscribe(PING, on_ping)
    ready.set()
    while not stop.is_set():
        lc.handle_timeout(50)
    pathlib.Path(out_path).write_text(json.dumps({"pairs": pairs, "raw": raw}))


def percentiles(values_us):
    import numpy as np
    a = np.asarray(values_us, float)
    return np.percentile(a, 50), np.percentile(a, 99), a.max()


def run_one(algorithm, speed, events, tmp, priority):
    ready, stop = mp.Event(), mp.Event()
    name = f"bench{algorithm}"
    estimator = subprocess.Popen([str(ROOT / "build" / "bin" / "kfloc-estimator"), "--config",
                                  str(ROOT / "config" / "underwater.yaml"), "--filter", algorithm,
                                  "--name", name, "--log-level", "warn", "--lcm-url", URL] +
                                 (["--rt-priority", str(priority), "--mlock"] if priority else []))
    time.sleep(0.5)
    sub_out, pub_out = tmp / f"sub-{name}-{speed}.json", tmp / f"pub-{name}-{speed}.json"
    sub = mp.Process(target=subscriber, args=(name, sub_out, ready, stop, priority))
    sub.start()
    pub = mp.Process(target=publisher, args=(events, speed, 10, pub_out, ready, priority))
    pub.start()
    pub.join()
    time.sleep(0.5)
    stop.set()
    sub.join()
    estimator.send_signal(signal.SIGINT)
    estimator.wait(timeout=10)
    if pub.exitcode or sub.exitcode:
        raise RuntimeError(f"publisher exit {pub.exitcode}, subscriber exit {sub.exitcode}")
    sent = json.loads(pub_out.read_text())["sent"]
    got = json.loads(sub_out.read_text())
    lat = [(t - sent[key]) / 1000 for key, t in got["pairs"] if key in sent]
    raw = [r / 1000 for r in got["raw"]]
    return lat, raw


def load_events(duration):
    """SENSOR_* events of a batch log (seed 1): (timestamp us, channel, bytes, utime)."""
    import lcm
    log = pathlib.Path(tempfile.mkdtemp()) / "bench.lcmlog"
    subprocess.run([str(ROOT / "build" / "bin" / "kfloc-batch-generate"), "--config",
                    str(ROOT / "config" / "underwater.yaml"), "--seed", "1", "--duration",
                    str(duration), "--out", str(log), "--log-level", "warn"], check=True)
    events = []
    for e in lcm.EventLog(str(log), "r"):
        if e.channel.startswith("SENSOR_"):
            events.append((e.timestamp, e.channel, bytes(e.data),
                           int.from_bytes(e.data[8:16], "big", signed=True)))
    return events


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speed", type=float, action="append", help="1: the thesis' rates")
    parser.add_argument("--filter", action="append", choices=["ekf", "ukf"])
    parser.add_argument("--duration", type=float, default=30.0,
                        help="simulated seconds of sensor data per run (default 30)")
    parser.add_argument("--rt-priority", type=int, default=0, metavar="N",
                        help="SCHED_FIFO priority 1..99 for the estimator, publisher and "
                             "subscriber (default 0: normal scheduling)")
    parser.add_argument("--inside", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if not args.inside:  # run again inside a private network namespace
        from kfloc_py.launch import netns
        return subprocess.call(netns.wrap([sys.executable, __file__, "--inside"] +
                                          (argv if argv is not None else sys.argv[1:])))
    speeds, filters = args.speed or [1.0, 10.0], args.filter or ["ekf", "ukf"]
    events = load_events(args.duration)
    tmp = pathlib.Path(tempfile.mkdtemp())
    print(f"{len(events)} sensor messages ({args.duration:g} simulated s) per run; "
          f"machine: {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}; "
          f"scheduling: {f'SCHED_FIFO {args.rt_priority}' if args.rt_priority else 'normal'}")
    print("| filter | speed | fused | sensor sent -> fused EST received p50 / p99 / max (us) "
          "| raw LCM hop p50 / p99 / max (us) | p50 ratio |")
    print("|---|---|---|---|---|---|")
    for algorithm in filters:
        for speed in speeds:
            lat, raw = run_one(algorithm, speed, events, tmp, args.rt_priority)
            a, b = percentiles(lat), percentiles(raw)
            print(f"| {algorithm} | {speed:g}x | {len(lat)} | {a[0]:.0f} / {a[1]:.0f} / {a[2]:.0f} "
                  f"| {b[0]:.0f} / {b[1]:.0f} / {b[2]:.0f} | {a[0] / b[0]:.2f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
