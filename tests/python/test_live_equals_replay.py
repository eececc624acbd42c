"""The shipped underwater launch, live through the real processes, then kfloc-replay of its
log: where the logger lost no packet, the replayed estimates, innovations and estimate
streams are byte-identical to what the live estimators published. That is what makes a
logged run reproducible offline (docs/engine.md)."""
import os
import subprocess
import sys

import pytest

from conftest import ROOT
from kfloc_py import netns


def read(path, prefixes):
    import lcm
    out = {}
    for e in lcm.EventLog(str(path), "r"):
        if e.channel.startswith(prefixes):
            out.setdefault(e.channel, []).append(bytes(e.data))
    return out


def test_a_live_run_and_its_replay_publish_the_same_bytes(build_dir, tmp_path):
    if not netns.available() or subprocess.run(netns.wrap(["true"]),
                                               capture_output=True).returncode != 0:
        pytest.skip("no private network namespace (unshare --net) on this machine")
    env = dict(os.environ, PYTHONPATH=f"{build_dir / 'lcmtypes'}:{ROOT / 'scripts'}",
               KFLOC_BUILD=str(build_dir), KFLOC_ROOT=str(ROOT))
    env.pop("LCM_DEFAULT_URL", None)
    out = tmp_path / "run"
    launch = subprocess.run(netns.wrap([sys.executable, "-m", "kfloc_py.launch",
                                        str(ROOT / "config" / "launch" / "underwater.yaml"),
                                        "--speed", "2", "--duration", "7", "--out", str(out)]),
                            env=env, capture_output=True, text=True, timeout=60)
    assert launch.returncode == 0, launch.stdout + launch.stderr
    log = out / "run.lcmlog"
    sensors = read(log, ("SENSOR_",))
    assert sum(len(v) for v in sensors.values()) > 2000
    # The comparison needs the log to hold what the estimators heard: every sample instant
    # in it, published or annotated by its driver (a loaded machine can make the logger
    # miss packets; then this says so instead of reporting a difference).
    noise = read(log, ("SIM_NOISE_",))
    for channel, messages in sensors.items():
        seqs = {int.from_bytes(m[16:24], "big", signed=True) for m in messages}
        seqs |= {int.from_bytes(m[16:24], "big", signed=True)
                 for m in noise.get("SIM_NOISE_" + channel[len("SENSOR_"):], [])}
        assert len(seqs) == max(seqs) - min(seqs) + 1, f"the logger lost {channel} packets"
    replayed = tmp_path / "replay.lcmlog"
    subprocess.run([str(build_dir / "bin" / "kfloc-replay"), "--config",
                    str(ROOT / "config" / "underwater.yaml"), "--in", str(log), "--out",
                    str(replayed), "--filter", "ekf", "--filter", "ukf", "--estimates-only",
                    "--log-level", "warn"], check=True, env=env)
    live, again = read(log, ("EST_", "INNOV_")), read(replayed, ("EST_", "INNOV_"))
    for channel in ("EST_EKF", "EST_UKF", "INNOV_EKF", "INNOV_UKF"):
        a, b = live.get(channel, []), again.get(channel, [])
        assert len(a) > 500, channel
        # The live estimator stops on SIGINT a moment after the logger's last event, and
        # the log may start after its first messages: compare the common stretch.
        start = next((i for i, m in enumerate(b) if m == a[0]), None)
        assert start is not None and start < 50, f"{channel}: the live stream's first message is not replayed"
        n = min(len(a), len(b) - start)
        assert n > 0.95 * len(a), (channel, n, len(a))
        first_diff = next((i for i in range(n) if a[i] != b[start + i]), None)
        assert first_diff is None, (f"{channel}: message {first_diff} of {n} differs "
                                    f"(live {len(a)}, replayed {len(b)}, offset {start})")
