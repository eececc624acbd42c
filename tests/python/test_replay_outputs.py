"""kfloc-replay's output options and its answer to a damaged input log, end to end on the
committed golden underwater log (6 s, both filters in one replay):

- --no-innovations leaves out INNOV_* and nothing else: every other channel's bytes equal a
  full run's (STATUS_* up to its wall-clock latency fields);
- --estimates-only leaves out the copied input events;
- a log cut inside an event, or with a corrupt header, is replayed up to the damage (the
  output equals a replay of the good events alone), reported with the byte offset, and the
  process exits 1; a file that is no lcm-log exits 2;
- an --out that is the input log (the same file, or a link to it) exits 2 before anything is
  written.
"""
import collections
import subprocess

from conftest import ROOT

GOLDEN_LOG = ROOT / "tests" / "data" / "golden" / "underwater-seed1-6s.lcmlog"
CONFIG = ROOT / "config" / "underwater.yaml"
HEADER = 28  # sync word, event number, timestamp, channel length, data length


def replay(build_dir, inp, out, *flags):
    return subprocess.run([str(build_dir / "bin" / "kfloc-replay"), "--config", str(CONFIG),
                           "--in", str(inp), "--out", str(out), "--filter", "ekf", "--filter",
                           "ukf", "--log-level", "warn", *flags],
                          capture_output=True, text=True, timeout=60)


def events_by_channel(path):
    """{channel: [payload bytes...]} in log order; STATUS_* with the latency fields zeroed."""
    import lcm
    from kfloc import estimator_status_t

    out = collections.defaultdict(list)
    for event in lcm.EventLog(str(path), "r"):
        data = event.data
        if event.channel.startswith("STATUS_"):
            s = estimator_status_t.decode(data)
            s.processing_latency_mean = s.processing_latency_max = 0.0
            data = s.encode()
        out[event.channel].append(data)
    return out


def event_offsets(path):
    """Byte offset of each event in an lcm-log (parsed here, independently of kfloc)."""
    data = path.read_bytes()
    offsets, at = [], 0
    while at < len(data):
        assert data[at:at + 4] == b"\xed\xa1\xda\x01"
        offsets.append(at)
        channel = int.from_bytes(data[at + 20:at + 24], "big")
        size = int.from_bytes(data[at + 24:at + 28], "big")
        at += HEADER + channel + size
    return offsets


def test_no_innovations_leaves_out_innov_and_keeps_every_other_byte(build_dir, tmp_path):
    full, lean = tmp_path / "full.lcmlog", tmp_path / "lean.lcmlog"
    assert replay(build_dir, GOLDEN_LOG, full).returncode == 0
    result = replay(build_dir, GOLDEN_LOG, lean, "--no-innovations")
    assert result.returncode == 0, result.stderr
    want, got = events_by_channel(full), events_by_channel(lean)
    assert {"INNOV_EKF", "INNOV_UKF", "EST_EKF", "EST_UKF", "SENSOR_AHRS"} <= set(want)
    assert len(want["INNOV_EKF"]) > 500
    assert not [c for c in got if c.startswith("INNOV_")]
    assert got == {c: v for c, v in want.items() if not c.startswith("INNOV_")}
    assert len(got["EST_EKF"]) > 500 and got["EST_EKF"] == want["EST_EKF"]
    assert lean.stat().st_size < full.stat().st_size


def test_estimates_only_leaves_out_the_inputs(build_dir, tmp_path):
    full, est = tmp_path / "full.lcmlog", tmp_path / "est.lcmlog"
    assert replay(build_dir, GOLDEN_LOG, full).returncode == 0
    assert replay(build_dir, GOLDEN_LOG, est, "--estimates-only").returncode == 0
    want, got = events_by_channel(full), events_by_channel(est)
    produced = ("EST_", "INNOV_", "STATUS_")
    assert set(got) == {c for c in want if c.startswith(produced)}
    assert got == {c: v for c, v in want.items() if c.startswith(produced)}


def test_a_truncated_log_is_replayed_up_to_the_cut_reported_and_exits_1(build_dir, tmp_path):
    offsets = event_offsets(GOLDEN_LOG)
    good = len(offsets) * 2 // 3
    data = GOLDEN_LOG.read_bytes()
    head = tmp_path / "head.lcmlog"  # the good events alone: a log that ends cleanly there
    head.write_bytes(data[:offsets[good]])
    want_out = tmp_path / "want.lcmlog"
    assert replay(build_dir, head, want_out).returncode == 0
    for cut in (offsets[good] + 3, offsets[good] + HEADER + 2, offsets[good + 1] - 1):
        cut_log, out = tmp_path / "cut.lcmlog", tmp_path / "out.lcmlog"
        cut_log.write_bytes(data[:cut])
        result = replay(build_dir, cut_log, out)
        assert result.returncode == 1, result.stderr
        assert f"ends inside" in result.stderr and f"at byte {offsets[good]}" in result.stderr
        assert f"the {good} events before it are complete" in result.stderr, result.stderr
        assert events_by_channel(out) == events_by_channel(want_out)


def test_a_corrupt_header_is_reported_not_skipped(build_dir, tmp_path):
    offsets = event_offsets(GOLDEN_LOG)
    at = offsets[len(offsets) // 2]
    data = bytearray(GOLDEN_LOG.read_bytes())
    data[at + 20:at + 24] = (5000).to_bytes(4, "big")  # a channel name of 5000 bytes
    bad, out = tmp_path / "bad.lcmlog", tmp_path / "out.lcmlog"
    bad.write_bytes(bytes(data))
    result = replay(build_dir, bad, out)
    assert result.returncode == 1
    assert f"invalid event header at byte {at}" in result.stderr, result.stderr
    assert "channel length 5000" in result.stderr


def test_a_file_that_is_not_a_log_exits_2_and_an_empty_one_too(build_dir, tmp_path):
    empty = tmp_path / "empty.lcmlog"
    empty.write_bytes(b"")
    for inp in (CONFIG, empty):
        result = replay(build_dir, inp, tmp_path / "out.lcmlog")
        assert result.returncode == 2, result.stderr
        assert "not an lcm-log file" in result.stderr, result.stderr


def test_an_output_over_the_input_log_exits_2_and_keeps_the_input(build_dir, tmp_path):
    log = tmp_path / "in.lcmlog"
    log.write_bytes(GOLDEN_LOG.read_bytes())
    link = tmp_path / "same.lcmlog"
    link.symlink_to(log)
    for out in (log, link):
        r = replay(build_dir, log, out)
        assert r.returncode == 2, r.stderr
        assert "is the input log" in r.stderr
        assert log.read_bytes() == GOLDEN_LOG.read_bytes()


def test_measurement_order_never_rewinds_and_ends_in_the_log_orders_final_belief(build_dir, tmp_path):
    """--measurement-order (for sweeps): every input on time, so no rewind; its estimates are
    in time order and, once the last late range is fused, the belief equals the log-order
    replay's (the engine's rewinds re-fuse in measurement order too)."""
    import numpy as np
    from kfloc import estimate_t

    logged, ordered = tmp_path / "logged.lcmlog", tmp_path / "ordered.lcmlog"
    args = [str(build_dir / "bin" / "kfloc-replay"), "--config", str(CONFIG), "--in", str(GOLDEN_LOG),
            "--filter", "ekf", "--estimates-only", "--no-innovations", "--log-level", "info"]
    a = subprocess.run(args + ["--out", str(logged)], capture_output=True, text=True, timeout=60)
    b = subprocess.run(args + ["--out", str(ordered), "--measurement-order"], capture_output=True,
                       text=True, timeout=60)
    assert a.returncode == 0 and b.returncode == 0, (a.stderr, b.stderr)
    assert " 0 rewinds for late measurements, 0 measurements fused again" in b.stderr, b.stderr
    assert " 0 rewinds" not in a.stderr, a.stderr   # the log has late ranges
    est = {name: [estimate_t.decode(d) for d in events_by_channel(path)["EST_EKF"]]
           for name, path in (("logged", logged), ("ordered", ordered))}
    times = [e.utime for e in est["ordered"]]
    assert times == sorted(times) and len(times) > 50
    last_logged, last_ordered = est["logged"][-1], est["ordered"][-1]
    assert last_logged.utime == last_ordered.utime
    np.testing.assert_allclose(last_ordered.state, last_logged.state, rtol=0, atol=1e-9)
    assert subprocess.run(args + ["--out", str(tmp_path / "x.lcmlog"), "--measurement-order",
                                  "--follow-inputs"], capture_output=True, timeout=60).returncode == 2
