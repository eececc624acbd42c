"""kfloc-logger live, in a private network namespace: a logger that stops for 0.3 s while
5,000 messages a second arrive (as a loaded machine stops it) still logs every one of them,
and with LCM's default queue of 30 messages (what lcm-logger runs with) whatever it loses
is said in its log, not lost silently (docs/launch.md, "Logging").
"""
import pathlib
import struct
import subprocess
import sys
import textwrap

import pytest

from kfloc_py.launch import netns

import sim_capture

ROOT = pathlib.Path(__file__).resolve().parents[2]
URL = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=16777216"
N = 6000

# In the namespace: the logger, then a publisher of N numbered messages at 5 kHz; 0.4 s in,
# the logger is stopped (SIGSTOP, every thread) for 0.3 s and continued.
SCRIPT = textwrap.dedent("""\
    set -e
    "$LOGGER" --lcm-url "$URL" $LOGGER_ARGS "$OUT/log.lcmlog" > "$OUT/logger.log" 2>&1 &
    logger=$!
    for i in $(seq 100); do [ -e "$OUT/log.lcmlog" ] && break; sleep 0.02; done
    sleep 0.2
    "$PYTHON" -c "$PUBLISHER" &
    publisher=$!
    sleep 0.4; kill -STOP $logger; sleep 0.3; kill -CONT $logger
    wait $publisher
    sleep 0.5
    kill -INT $logger; wait $logger
    """)
PUBLISHER = textwrap.dedent(f"""\
    import lcm, struct, time
    lc = lcm.LCM("{URL}")
    start = time.monotonic()
    for i in range({N}):
        while time.monotonic() < start + i / 5000.0:
            pass
        lc.publish("NUMBERED", struct.pack(">q", i) + bytes(92))
    """)


@pytest.fixture(scope="module")
def namespaces():
    sim_capture.require_netns()


def run_logger(build_dir, tmp_path, *args):
    import lcm
    env = {"LOGGER": str(build_dir / "bin" / "kfloc-logger"), "URL": URL, "OUT": str(tmp_path),
           "LOGGER_ARGS": " ".join(args), "PYTHON": sys.executable, "PUBLISHER": PUBLISHER,
           "PATH": "/usr/sbin:/usr/bin:/sbin:/bin"}
    result = subprocess.run(netns.wrap(["bash", "-c", SCRIPT]), env=env, capture_output=True,
                            text=True, timeout=60)
    assert result.returncode == 0, result.stdout + result.stderr
    log = lcm.EventLog(str(tmp_path / "log.lcmlog"), "r")
    seqs = [struct.unpack(">q", e.data[:8])[0] for e in log if e.channel == "NUMBERED"]
    log.close()
    return seqs, (tmp_path / "logger.log").read_text()


def test_a_stopped_logger_loses_nothing(namespaces, build_dir, tmp_path):
    seqs, text = run_logger(build_dir, tmp_path)
    assert seqs == list(range(N)), f"{N - len(seqs)} lost\n{text}"
    assert "stopped: 6000 events" in text
    assert "queue high-water" in text and "may have been dropped" not in text


def test_with_lcm_default_queue_a_loss_is_reported(namespaces, build_dir, tmp_path):
    seqs, text = run_logger(build_dir, tmp_path, "--queue-capacity", "30")
    assert seqs == sorted(set(seqs))  # what is logged is in order, once
    if len(seqs) < N:
        assert "receive queue reached its capacity (30 messages)" in text, text
        assert "the log may lack messages" in text
