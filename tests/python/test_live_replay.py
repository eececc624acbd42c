"""Live vs replay, end to end: the shipped underwater launch file runs for a few seconds in a
private network namespace (simulator, seven drivers, an EKF and a UKF estimator, lcm-logger),
then kfloc-replay --follow-inputs runs the same estimators over the run's log. Each live
estimator recorded the order it received its inputs in (INPUTS_<NAME>); followed, the replay
publishes the same EST_<NAME> and INNOV_<NAME> bytes as the live run, message for message.
(In the logger's order it need not: two receivers of multicast traffic from several senders
can hear them interleaved differently, docs/engine.md.)
"""
import subprocess

import sim_capture

CHANNELS = ["EST_EKF", "INNOV_EKF", "EST_UKF", "INNOV_UKF"]


def test_replay_following_the_recorded_inputs_equals_the_live_run(root, build_dir, tmp_path):
    # The property holds for a complete log. The logger is one more multicast receiver and
    # can lose a message under load (UDP; the replay then reports the inputs it could not
    # find as lost, and cannot reproduce what followed): such a run does not test the
    # property, so up to three runs are made and the first complete one is compared.
    for attempt in range(3):
        run = tmp_path / f"run{attempt}"
        launch = sim_capture.launch_in_netns(build_dir, root / "config/launch/underwater.yaml",
                                             run, "--duration", "8", "--speed", "1", timeout=60)
        assert launch.returncode == 0, launch.stdout[-2000:] + launch.stderr[-2000:]
        replayed = tmp_path / f"replay{attempt}.lcmlog"
        replay = subprocess.run([build_dir / "bin" / "kfloc-replay", "--config",
                                 root / "config/underwater.yaml", "--in", run / "run.lcmlog",
                                 "--out", replayed, "--filter", "ekf", "--filter", "ukf",
                                 "--follow-inputs", "--estimates-only"],
                                capture_output=True, text=True, timeout=60)
        assert replay.returncode == 0, replay.stderr
        assert "not in the log" in replay.stderr, replay.stderr
        if "lost" not in replay.stderr:
            break
    assert "lost" not in replay.stderr, "the logger lost inputs in 3 runs: " + replay.stderr
    live = sim_capture.payloads(run / "run.lcmlog", CHANNELS)
    again = sim_capture.payloads(replayed, CHANNELS)
    for c in CHANNELS:
        assert len(live[c]) > 300, (c, len(live[c]))
        assert again[c] == live[c], c
