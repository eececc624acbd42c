"""Crafted messages into a live estimator, end to end through the real processes.

Inside a private network namespace this file runs itself as the injector: it starts the
simulator (--speed 5), every underwater driver and one kfloc-estimator (EKF), listens to
EST_EKF and STATUS_EKF, and in the middle of the run sends what broke estimators before:
a range with utime now + 1e12 us, one with now + 20 s, six copies of a real range message,
a burst of 2,000 copies of another, an AHRS attitude of 1e9 rad and a negative range, one
every 2 wall seconds (10 simulated). It then stops the estimator with SIGINT. The test checks that the estimator kept publishing,
never published an estimate from the made-up future, counted each fault under its reason,
had its error back under 0.1 m within 2 simulated seconds of each injection, and exited 0
at once.
"""
import json
import pathlib
import signal
import subprocess
import sys
import time

import sim_capture

ROOT = pathlib.Path(__file__).resolve().parents[2]
SPEED, DURATION = 5.0, 100.0
GAP = 2.0  # wall s between injections: 10 simulated s
DRIVERS = ["dvl", "ahrs", "depth", "range1", "range2", "range3", "range4", "usbl"]
URL = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=16777216"


def listen(bin_dir, config):
    """Runs inside the namespace; prints JSON on stdout."""
    import lcm
    from kfloc import ahrs_t, estimate_t, estimator_status_t, range_t, truth_t

    lc = lcm.LCM(URL)
    heard = {"est": [], "status": [], "truth_utime": 0, "range3": None, "range4": None,
             "truth": []}

    def on_est(channel, data):
        e = estimate_t.decode(data)
        heard["est"].append([e.utime, time.monotonic(), list(e.position)])

    def on_status(channel, data):
        heard["status"].append([time.monotonic(), data])

    def on_truth(channel, data):
        t = truth_t.decode(data)
        heard["truth_utime"] = max(heard["truth_utime"], t.utime)
        heard["truth"].append((t.utime, list(t.position)))

    def on_range(channel, data):
        key = "range3" if channel == "SENSOR_RANGE3" else "range4"
        heard[key] = data

    lc.subscribe("EST_EKF", on_est)
    lc.subscribe("STATUS_EKF", on_status)
    lc.subscribe("SIM_TRUTH", on_truth)
    lc.subscribe("SENSOR_RANGE3", on_range)
    lc.subscribe("SENSOR_RANGE4", on_range)
    quiet = ["--log-level", "warn"]
    procs = [subprocess.Popen([f"{bin_dir}/kfloc-driver", "--sensor", s, "--config", config] + quiet)
             for s in DRIVERS]
    estimator = subprocess.Popen([f"{bin_dir}/kfloc-estimator", "--config", config, "--filter",
                                  "ekf", "--name", "ekf"] + quiet)
    time.sleep(0.5)
    sim = subprocess.Popen([f"{bin_dir}/kfloc-simulator", "--config", config, "--speed",
                            str(SPEED), "--duration", str(DURATION), "--start-delay", "0.2"] + quiet)

    def spin(seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            lc.handle_timeout(20)

    spin(3.0)  # the filter is tracking (15 simulated seconds)
    now = heard["truth_utime"]

    def send_range(beacon, utime, value, seq=10**9):
        r = range_t()
        r.utime, r.seq, r.beacon_id, r.range = utime, seq, beacon, value
        lc.publish(f"SENSOR_RANGE{beacon}", r.encode())

    # One fault at a time, GAP wall seconds apart (GAP * SPEED simulated), each at the newest
    # truth time heard when it was sent: the error is judged after each one.
    injections = []

    def inject(name, send):
        injections.append({"name": name, "utime": heard["truth_utime"]})
        send(heard["truth_utime"])
        spin(GAP)

    def copies(channel, data, n):
        for _ in range(n):
            lc.publish(channel, data)

    def bad_attitude(t):
        a = ahrs_t()
        a.utime, a.seq, a.attitude, a.angular_rate = t, 10**9, [1e9, 0.0, 0.0], [0.0, 0.0, 0.0]
        lc.publish("SENSOR_AHRS", a.encode())

    injected_at = time.monotonic()
    inject("range1 at now + 1e12 us", lambda t: send_range(1, t + 10**12, 50.0))
    inject("range2 at now + 20 s", lambda t: send_range(2, t + 20 * 10**6, 50.0))
    inject("6 copies of a range3", lambda t: copies("SENSOR_RANGE3", heard["range3"], 6))
    inject("2000 copies of a range4", lambda t: copies("SENSOR_RANGE4", heard["range4"], 2000))
    inject("attitude 1e9 rad", bad_attitude)
    inject("range1 of -5 m", lambda t: send_range(1, t, -5.0, seq=10**9 + 1))
    sigint_at = time.monotonic()
    estimator.send_signal(signal.SIGINT)
    try:
        code = estimator.wait(timeout=5)
    except subprocess.TimeoutExpired:
        estimator.kill()
        code = "hung"
    stop_s = time.monotonic() - sigint_at
    truth_end = heard["truth_utime"]
    for p in procs + [sim]:
        p.send_signal(signal.SIGTERM)
    for p in procs + [sim]:
        p.wait(timeout=5)

    last = estimator_status_t.decode(heard["status"][-1][1])
    counts = {a.sensor: {"future": a.rejected_future, "duplicate": a.rejected_duplicate,
                         "late": a.rejected_late, "out_of_range": a.rejected_out_of_range,
                         "invalid": a.rejected_invalid, "fused": a.fused_count}
              for a in last.sensors}
    after = [w for w, _ in heard["status"] if w > injected_at]
    errors = position_errors(heard["est"], heard["truth"])  # (utime, m)
    back = next((u for u, e in errors if u >= now and e < 0.1), None)
    for k, inj in enumerate(injections):  # the window up to the next one
        t0 = inj["utime"]
        t1 = injections[k + 1]["utime"] if k + 1 < len(injections) else t0 + int(GAP * SPEED * 1e6)
        ok = next((u for u, e in errors if u >= t0 and e < 0.1), None)
        inj["recovered_after_s"] = None if ok is None else (ok - t0) / 1e6
        inj["max_error_after_2s"] = max((e for u, e in errors if t0 + 2 * 10**6 <= u < t1),
                                        default=None)
    print(json.dumps({
        "code": code, "stop_s": stop_s, "counts": counts, "health": last.health,
        "max_est_utime": max(u for u, _, _ in heard["est"]), "truth_end": truth_end,
        "recovered_after_s": None if back is None else (back - now) / 1e6,
        "max_error_before": max(e for u, e in errors if u < now),
        "max_error_after_2s": max(e for u, e in errors if u >= now + 2 * 10**6),
        "injections": injections,
        "status_after": len(after),
        "max_status_gap": max((b - a) for a, b in zip(after, after[1:])) if len(after) > 1 else 99,
        "est_after": sum(1 for _, w, _ in heard["est"] if w > injected_at + 0.5),
    }))


def position_errors(est, truth):
    """(utime, position error) of every estimate inside the truth, truth interpolated."""
    import bisect
    tu = [u for u, _ in truth]
    out = []
    for utime, _, p in est:
        k = bisect.bisect_left(tu, utime)
        if k <= 0 or k >= len(tu):
            continue
        (u0, p0), (u1, p1) = truth[k - 1], truth[k]
        w = (utime - u0) / (u1 - u0) if u1 > u0 else 0.0
        out.append((utime, sum((a - (b + w * (c - b))) ** 2 for a, b, c in zip(p, p0, p1)) ** 0.5))
    return out


def test_crafted_messages_neither_hang_nor_poison_a_live_estimator(build_dir):
    config = str(ROOT / "config" / "underwater.yaml")
    data = sim_capture.run_in_netns(__file__, build_dir, config)
    assert data["code"] == 0 and data["stop_s"] < 2.0, data
    counts = data["counts"]
    assert counts["range1"]["future"] == 1
    assert counts["range2"]["future"] == 1
    # Copies of a message that was taken: duplicates while it is queued, late after.
    assert counts["range3"]["duplicate"] + counts["range3"]["late"] == 6
    assert counts["range3"]["duplicate"] >= 1
    # The burst overflows the socket buffer in part (what arrives is counted); it must not
    # multiply range4's information: fused no more often than the other beacons.
    burst = counts["range4"]["duplicate"] + counts["range4"]["late"]
    assert 20 <= burst <= 2000, counts["range4"]  # (how many arrive depends on the load)
    others = max(counts[f"range{k}"]["fused"] for k in (2, 3))
    assert counts["range4"]["fused"] <= others + 5, counts
    assert counts["ahrs"]["out_of_range"] == 1 and counts["range1"]["out_of_range"] == 1
    # No estimate from the made-up future: none later than the simulator got.
    assert data["max_est_utime"] <= data["truth_end"] + 500000
    # It kept working: status at its 2 Hz (2.5 wall s at --speed 5 -> about 25 messages)
    # and estimates after the injection, every fused-count healthy.
    assert data["status_after"] >= 10 and data["max_status_gap"] < 1.0, data
    assert data["est_after"] > 100
    # The error is back under 0.1 m within 2 simulated seconds of the injections (the
    # faults change nothing, so at once), and stays as it was before them.
    assert data["recovered_after_s"] is not None and data["recovered_after_s"] <= 2.0, data
    assert data["max_error_after_2s"] < max(0.2, 2 * data["max_error_before"]), data
    # And after each injection on its own: under 0.1 m within 2 simulated s, and in the rest
    # of its 10 s window no worse than before the faults.
    assert len(data["injections"]) == 6
    for inj in data["injections"]:
        assert inj["recovered_after_s"] is not None and inj["recovered_after_s"] <= 2.0, inj
        assert inj["max_error_after_2s"] is not None, inj
        assert inj["max_error_after_2s"] < max(0.2, 2 * data["max_error_before"]), inj
    assert data["health"] == 1  # HEALTH_OK


if __name__ == "__main__":
    listen(sys.argv[1], sys.argv[2])
