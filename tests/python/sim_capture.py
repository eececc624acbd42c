"""Shared harness of the simulator + driver end-to-end tests.

`capture()` runs inside a private network namespace: it starts the named drivers and the
simulator as separate processes, records the drivers' measurement and noise channels as
raw bytes with their wall arrival time (decoding thousands of messages per wall second
in Python while listening would overflow the socket buffer), and stops the drivers with
SIGTERM. `run_in_netns()` is the test side: it runs a test file as that listener in a
fresh namespace and returns the JSON it printed.
"""
import json
import os
import pathlib
import signal
import subprocess
import sys
import time

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def capture(bin_dir, config, sensors, speed, duration):
    """sensors: {driver name: (measurement channel, noise channel)}.
    Returns raw [(channel, bytes, wall)], the SIM_TRUTH count, the first SIM_TRUTH bytes
    and the exit codes {"simulator": .., <driver>: ..}."""
    import lcm

    raw = []
    truth = {"count": 0, "first": None}

    def on_message(channel, data):
        raw.append((channel, data, time.monotonic()))

    def on_truth(channel, data):
        truth["count"] += 1
        if truth["first"] is None:
            truth["first"] = data

    lc = lcm.LCM("udpm://239.255.76.67:7667?ttl=0&recv_buf_size=16777216")
    for meas, noise in sensors.values():
        lc.subscribe(meas, on_message)
        lc.subscribe(noise, on_message)
    lc.subscribe("SIM_TRUTH", on_truth)
    drivers = [subprocess.Popen([f"{bin_dir}/kfloc-driver", "--sensor", name, "--config",
                                 config, "--log-level", "warn"]) for name in sensors]
    time.sleep(0.3)  # drivers subscribed before t = 0
    sim = subprocess.Popen([f"{bin_dir}/kfloc-simulator", "--config", config, "--speed",
                            str(speed), "--duration", str(duration), "--start-delay", "0.2",
                            "--log-level", "warn"])
    deadline = time.monotonic() + 30
    while sim.poll() is None and time.monotonic() < deadline:
        lc.handle_timeout(50)
    end = time.monotonic() + 0.5
    while time.monotonic() < end:
        lc.handle_timeout(50)
    codes = {"simulator": sim.wait(timeout=5)}
    for name, d in zip(sensors, drivers):
        d.send_signal(signal.SIGTERM)
        codes[name] = d.wait(timeout=5)
    return raw, truth["count"], truth["first"], codes


def payloads(path, channels):
    """{channel: [message bytes in log order]} of the given channels of an lcm-log."""
    import lcm
    out = {c: [] for c in channels}
    log = lcm.EventLog(str(path), "r")
    for e in log:
        if e.channel in out:
            out[e.channel].append(e.data)
    log.close()
    return out


def listener_env(build_dir):
    """Environment of the listener: generated types, our scripts and this folder."""
    env = dict(os.environ, PYTHONPATH=f"{build_dir / 'lcmtypes'}:{ROOT / 'scripts'}:"
                                      f"{pathlib.Path(__file__).parent}")
    env.pop("LCM_DEFAULT_URL", None)
    return env


def require_netns():
    """Skips the test (a failure on CI, conftest.py) without a private network namespace."""
    from kfloc_py.launch import netns
    if not netns.available() or subprocess.run(netns.wrap(["true"]),
                                               capture_output=True).returncode != 0:
        pytest.skip("no private network namespace (unshare --net) on this machine")


def launch_in_netns(build_dir, launch_file, out, *args, timeout=90):
    """scripts/launch of `launch_file` in a private network namespace, its run folder `out`."""
    from kfloc_py.launch import netns
    require_netns()
    env = dict(listener_env(build_dir), KFLOC_BUILD=str(build_dir), KFLOC_ROOT=str(ROOT))
    return subprocess.run(netns.wrap([sys.executable, "-m", "kfloc_py.launch.launcher",
                                      launch_file, "--out", out, *args]),
                          env=env, capture_output=True, text=True, timeout=timeout)


def run_in_netns(test_file, build_dir, config):
    """Runs `test_file` as the listener (its __main__) in a private network namespace."""
    from kfloc_py.launch import netns
    require_netns()
    result = subprocess.run(netns.wrap([sys.executable, test_file, str(build_dir / "bin"), config]),
                            env=listener_env(build_dir), capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout.strip().splitlines()[-1])
