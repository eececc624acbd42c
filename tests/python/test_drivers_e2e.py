"""kfloc-simulator + kfloc-driver as separate processes, end to end.

Inside a private network namespace (netns.wrap) this file runs itself as a listener:
it starts the simulator at --speed 20 for 40 simulated seconds (2 s of wall time) and
two drivers (range1, ahrs), records their channels with the lcm Python module and
prints what it heard as JSON. The test then checks each channel's rate and jitter,
that the noise annotation pairs with every measurement, that both drivers exit 0 on
SIGTERM, and that the live values equal the batch generator's for the same seed.
"""
import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import sim_capture

ROOT = pathlib.Path(__file__).resolve().parents[2]
SPEED, DURATION = 20.0, 40.0
SENSORS = {"range1": ("SENSOR_RANGE1", "SIM_NOISE_RANGE1"),
           "ahrs": ("SENSOR_AHRS", "SIM_NOISE_AHRS")}


def listen(bin_dir, config):
    """Runs inside the namespace: processes + LCM listener; prints JSON on stdout."""
    from kfloc import ahrs_t, range_t, sensor_noise_t

    raw, truth_count, _, codes = sim_capture.capture(bin_dir, config, SENSORS, SPEED, DURATION)
    heard = {name: {"meas": [], "noise": []} for name in SENSORS}
    decoders = {"SENSOR_RANGE1": range_t, "SENSOR_AHRS": ahrs_t}
    for channel, data, wall in raw:
        for name, (meas, noise) in SENSORS.items():
            if channel == meas:
                m = decoders[channel].decode(data)
                value = [m.range] if channel == "SENSOR_RANGE1" else list(m.attitude)
                heard[name]["meas"].append([m.utime, m.seq, wall] + value)
            elif channel == noise:
                n = sensor_noise_t.decode(data)
                heard[name]["noise"].append([n.utime, n.seq, n.latency, n.status])
    print(json.dumps({"heard": heard, "truth": truth_count, "codes": codes}))


@pytest.fixture(scope="module")
def run(build_dir, tmp_path_factory):
    config = str(ROOT / "config" / "underwater.yaml")
    data = sim_capture.run_in_netns(__file__, build_dir, config)
    env = sim_capture.listener_env(build_dir)
    log = tmp_path_factory.mktemp("batch") / "batch.lcmlog"
    subprocess.run([str(build_dir / "bin" / "kfloc-batch-generate"), "--config", config,
                    "--out", str(log), "--duration", str(DURATION)], check=True, env=env)
    return data, log


def test_processes_exit_cleanly(run):
    data, _ = run
    assert data["codes"] == {"simulator": 0, "range1": 0, "ahrs": 0}
    assert data["truth"] >= 0.99 * (DURATION / 0.01)


@pytest.mark.parametrize("name,period,jitter", [("range1", 0.1, 0.002), ("ahrs", 0.01, 0.0002)])
def test_channel_rate_and_jitter(run, name, period, jitter):
    data, _ = run
    meas = np.array(data["heard"][name]["meas"])
    utime, seq, wall = meas[:, 0] * 1e-6, meas[:, 1], meas[:, 2]
    n = len(utime)
    assert n >= 0.98 * DURATION / period
    # Sample-time statistics from consecutive sequence numbers. Tolerances: 5 standard
    # errors (mean: sigma/sqrt(n); sigma: sigma/sqrt(2n)); utime is in whole us, which
    # adds 1/sqrt(6) us of rounding noise to each interval.
    step = np.diff(seq) == 1
    dt = np.diff(utime)[step]
    rounding = 1e-6 / np.sqrt(6)
    assert abs(dt.mean() - period) < 5 * jitter / np.sqrt(len(dt)) + 1e-6
    sigma = np.sqrt(jitter ** 2 + rounding ** 2)
    assert abs(dt.std(ddof=1) - sigma) < 5 * sigma / np.sqrt(2 * len(dt))
    # Paced by the simulator: SPEED times the sensor's rate in wall time.
    wall_rate = (n - 1) / (wall[-1] - wall[0])
    assert wall_rate == pytest.approx(SPEED / period, rel=0.1)


def test_noise_pairs_with_every_measurement(run):
    from kfloc import sensor_noise_t
    data, _ = run
    for name in SENSORS:
        meas = {(int(m[0]), int(m[1])) for m in data["heard"][name]["meas"]}
        noise = data["heard"][name]["noise"]
        measured = {(int(n[0]), int(n[1])) for n in noise if n[3] == sensor_noise_t.STATUS_MEASURED}
        assert meas == measured
        # The other instants: a driver that missed SIM_TRUTH around an instant annotates it
        # NO_TRUTH and publishes nothing (a loaded machine can delay the driver past the
        # truth buffer's gap). Rare: under 1 % of the instants.
        skipped = [n for n in noise if n[3] != sensor_noise_t.STATUS_MEASURED]
        assert all(n[3] == sensor_noise_t.STATUS_NO_TRUTH for n in skipped)
        assert len(skipped) <= 0.01 * len(noise)
    latency = np.array([n[2] for n in data["heard"]["range1"]["noise"]
                        if n[3] == sensor_noise_t.STATUS_MEASURED])
    assert 0.01 < latency.min() and latency.max() < 0.2  # time of flight, range / 1500 m/s


def test_live_values_equal_the_batch_generator(run):
    import lcm
    from kfloc import range_t
    data, log = run
    batch = {}
    for event in lcm.EventLog(str(log), "r"):
        if event.channel == "SENSOR_RANGE1":
            m = range_t.decode(event.data)
            batch[m.seq] = (m.utime, m.range)
    live = data["heard"]["range1"]["meas"]
    common = [m for m in live if int(m[1]) in batch]
    assert len(common) >= 0.98 * len(live)
    # Same instants and, where the driver heard every truth message, the same bytes. A
    # lost SIM_TRUTH packet (UDP) makes the driver propagate from the sample before, which
    # moves a range by micrometres: allowed, but rare.
    exact = 0
    for m in common:
        utime, value = batch[int(m[1])]
        assert utime == int(m[0])
        assert abs(value - m[3]) < 1e-4
        exact += value == m[3]
    assert exact >= 0.95 * len(common)


if __name__ == "__main__":
    listen(sys.argv[1], sys.argv[2])
