"""Every launch file that ships in config/launch starts, runs and stops cleanly, as a user
runs it: the launcher in a private network namespace for a few seconds at --speed 4, then
SIGINT to everything at the end of the duration. Every process must run to the end without a
restart, every sensor must be heard in the run's log, and every estimator must publish its
estimates. (test_live_replay.py checks what the underwater estimators compute.)"""
import json

import pytest
import yaml

import sim_capture

LAUNCH_FILES = ["underwater.yaml", "underwater-sensors.yaml", "indoor.yaml",
                "indoor-sensors.yaml"]


def test_the_list_is_every_shipped_file(root):
    assert sorted(LAUNCH_FILES) == sorted(p.name for p in (root / "config/launch").glob("*.yaml"))


@pytest.mark.parametrize("name", LAUNCH_FILES)
def test_a_shipped_launch_file_runs_and_stops_cleanly(root, build_dir, tmp_path, name):
    path = root / "config/launch" / name
    run = tmp_path / "run"
    launch = sim_capture.launch_in_netns(build_dir, path, run, "--duration", "6", "--speed", "4")
    assert launch.returncode == 0, launch.stdout[-2000:] + launch.stderr[-2000:]
    summary = json.loads((run / "launch.json").read_text())
    assert summary["failed"] == [], summary["failed"]
    for p in summary["processes"]:
        assert p["restarts"] == 0 and p["stopped_by_launcher"] and p["exit_code"] == 0, p
    commands = [" ".join(map(str, p["command"])) for p in yaml.safe_load(path.read_text())["processes"]]
    sensors = [c.split("--sensor ")[1].split()[0] for c in commands if "--sensor " in c]
    estimators = [c.split("--name ")[1].split()[0] for c in commands if "kfloc-estimator" in c]
    expected = [f"SENSOR_{s.upper()}" for s in sensors] + [f"EST_{e.upper()}" for e in estimators]
    assert expected, "the launch file starts no driver and no estimator"
    heard = sim_capture.payloads(run / "run.lcmlog", expected)
    for channel in expected:
        assert len(heard[channel]) > 0, (channel, {c: len(v) for c, v in heard.items()})
