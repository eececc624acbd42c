"""The indoor simulation as separate processes, end to end: kfloc-simulator with
config/indoor.yaml and the two indoor drivers (odometry, lrf).

Inside a private network namespace (netns.wrap) this file runs itself as a listener: it
starts the simulator at --speed 20 for 40 simulated seconds (2 s of wall time) and the
two drivers, records their channels with the lcm Python module and prints what it heard
as JSON. The tests check the truth's vehicle, each channel's rate and jitter, that the
noise annotation pairs with every measurement, clean exits on SIGTERM, and that the live
values equal the batch generator's for the same seed. The last test runs
scripts/verify-sensors on a batch log of the whole scenario.
"""
import json
import subprocess
import sys
import pathlib

import numpy as np
import pytest

import sim_capture

ROOT = pathlib.Path(__file__).resolve().parents[2]
SPEED, DURATION = 20.0, 40.0
SENSORS = {"odometry": ("SENSOR_ODOMETRY", "SIM_NOISE_ODOMETRY"),
           "lrf": ("SENSOR_LRF", "SIM_NOISE_LRF")}


def listen(bin_dir, config):
    """Runs inside the namespace: processes + LCM listener; prints JSON on stdout."""
    from kfloc import lrf_scan_t, sensor_noise_t, truth_t, wheel_odometry_t

    raw, truth_count, first_truth, codes = sim_capture.capture(bin_dir, config, SENSORS, SPEED,
                                                               DURATION)
    truth = {"count": truth_count,
             "vehicle": truth_t.decode(first_truth).vehicle if first_truth else None}
    heard = {name: {"meas": [], "noise": []} for name in SENSORS}
    for channel, data, wall in raw:
        if channel == "SENSOR_ODOMETRY":
            m = wheel_odometry_t.decode(data)
            heard["odometry"]["meas"].append([m.utime, m.seq, wall, m.delta_left, m.delta_right, m.dt])
        elif channel == "SENSOR_LRF":
            m = lrf_scan_t.decode(data)
            heard["lrf"]["meas"].append([m.utime, m.seq, wall,
                                         [[o.landmark_id, o.range, o.bearing] for o in m.observations]])
        else:
            n = sensor_noise_t.decode(data)
            heard[n.sensor]["noise"].append([n.utime, n.seq, n.latency, n.n, n.status])
    print(json.dumps({"heard": heard, "truth": truth, "codes": codes}))


@pytest.fixture(scope="module")
def env(build_dir):
    return sim_capture.listener_env(build_dir)


@pytest.fixture(scope="module")
def run(build_dir, env, tmp_path_factory):
    config = str(ROOT / "config" / "indoor.yaml")
    data = sim_capture.run_in_netns(__file__, build_dir, config)
    log = tmp_path_factory.mktemp("batch") / "batch.lcmlog"
    subprocess.run([str(build_dir / "bin" / "kfloc-batch-generate"), "--config", config,
                    "--out", str(log), "--duration", str(DURATION)], check=True, env=env)
    return data, log


def test_processes_exit_cleanly_and_truth_is_the_indoor_robot(run):
    data, _ = run
    assert data["codes"] == {"simulator": 0, "odometry": 0, "lrf": 0}
    assert data["truth"]["vehicle"] == "indoor"
    assert data["truth"]["count"] >= 0.99 * (DURATION / 0.01)


@pytest.mark.parametrize("name,period,jitter", [("odometry", 0.02, 0.0005), ("lrf", 0.2, 0.002)])
def test_channel_rate_and_jitter(run, name, period, jitter):
    data, _ = run
    utime = np.array([m[0] for m in data["heard"][name]["meas"]]) * 1e-6
    seq = np.array([m[1] for m in data["heard"][name]["meas"]])
    wall = np.array([m[2] for m in data["heard"][name]["meas"]])
    n = len(utime)
    assert n >= 0.98 * DURATION / period
    # Tolerances: 5 standard errors (mean sigma/sqrt(n), sd sigma/sqrt(2n)); whole-us
    # utime adds 1/sqrt(6) us of rounding noise to each interval.
    dt = np.diff(utime)[np.diff(seq) == 1]
    sigma = np.sqrt(jitter ** 2 + (1e-6 / np.sqrt(6)) ** 2)
    assert abs(dt.mean() - period) < 5 * jitter / np.sqrt(len(dt)) + 1e-6
    assert abs(dt.std(ddof=1) - sigma) < 5 * sigma / np.sqrt(2 * len(dt))
    assert (n - 1) / (wall[-1] - wall[0]) == pytest.approx(SPEED / period, rel=0.1)


def test_noise_pairs_with_every_measurement(run):
    from kfloc import sensor_noise_t
    data, _ = run
    for name in SENSORS:
        meas = {(int(m[0]), int(m[1])) for m in data["heard"][name]["meas"]}
        noise = data["heard"][name]["noise"]
        measured = {(int(n[0]), int(n[1])) for n in noise if n[4] == sensor_noise_t.STATUS_MEASURED}
        assert meas == measured
        # Instants without a measurement are designed dropouts or NO_TRUTH (the driver
        # missed SIM_TRUTH around the instant, e.g. delayed on a loaded machine): rare.
        no_truth = [n for n in noise if n[4] == sensor_noise_t.STATUS_NO_TRUTH]
        assert len(no_truth) <= 0.01 * len(noise)
    # One (range, bearing) pair per observation in the LRF annotation.
    pairs = {int(n[1]): int(n[3]) for n in data["heard"]["lrf"]["noise"]}
    for m in data["heard"]["lrf"]["meas"]:
        assert pairs[int(m[1])] == 2 * len(m[3])
    latency = np.array([n[2] for n in data["heard"]["lrf"]["noise"]])
    assert np.allclose(latency, 0.02)


def test_live_values_equal_the_batch_generator(run):
    import lcm
    from kfloc import lrf_scan_t, wheel_odometry_t
    data, log = run
    scans, odo = {}, {}
    for event in lcm.EventLog(str(log), "r"):
        if event.channel == "SENSOR_LRF":
            m = lrf_scan_t.decode(event.data)
            scans[m.seq] = (m.utime, [[o.landmark_id, o.range, o.bearing] for o in m.observations])
        elif event.channel == "SENSOR_ODOMETRY":
            m = wheel_odometry_t.decode(event.data)
            odo[m.seq] = (m.utime, m.delta_left, m.delta_right)
    live = data["heard"]["lrf"]["meas"]
    common = [m for m in live if int(m[1]) in scans]
    assert len(common) >= 0.98 * len(live)
    # A lost SIM_TRUTH packet (UDP) makes a driver propagate from the sample before: the
    # values move by micrometres, so most but not necessarily all scans are identical.
    exact = sum(scans[int(m[1])] == (int(m[0]), m[3]) for m in common)
    assert exact >= 0.95 * len(common)
    live_odo = data["heard"]["odometry"]["meas"]
    exact = sum(odo.get(int(m[1])) == (int(m[0]), m[3], m[4]) for m in live_odo)
    assert exact >= 0.95 * len(live_odo)


def test_verify_sensors_passes_on_an_indoor_batch_log(build_dir, env, tmp_path):
    log = tmp_path / "indoor.lcmlog"
    subprocess.run([str(build_dir / "bin" / "kfloc-batch-generate"), "--config",
                    str(ROOT / "config" / "indoor.yaml"), "--out", str(log), "--seed", "5"],
                   check=True, env=env)
    out = tmp_path / "verify.json"
    result = subprocess.run([sys.executable, "-m", "kfloc_py.sensors.verify", str(log), "--json", str(out)],
                            env=env, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    checks = {(c["sensor"], c["parameter"]) for c in json.loads(out.read_text())["checks"]}
    for p in [("odometry", "wheel noise correlation"), ("odometry", "slip rate"),
              ("odometry", "wheel scale left"), ("lrf", "miss rate"), ("lrf", "false detections per scan"),
              ("lrf", "range-bearing correlation"), ("lrf", "jitter sigma"), ("odometry", "jitter sigma")]:
        assert p in checks


if __name__ == "__main__":
    listen(sys.argv[1], sys.argv[2])
