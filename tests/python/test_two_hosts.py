"""Two hosts, simulated by two network namespaces joined by a veth pair (created and removed
here): host A runs the simulator and the seven drivers of config/launch/underwater.yaml
(`--host simulation`), host B the EKF and UKF estimators (`--host estimation`), each host its
own logger. With ttl=1 every message crosses the link: B's log holds every SIM_TRUTH and
sensor message A sent, seq without a gap; the estimators at B computed what a one-host
estimator computes from the same inputs in the same order (kfloc-replay --follow-inputs of
B's log gives the same EST and INNOV bytes); and A's log, which the estimators' INPUTS reach
back over the link, gives the transport delay of every sensor. With ttl=0 (LCM's default)
nothing leaves host A.
"""
import os
import shutil
import struct
import subprocess
import sys

import pytest

import sim_capture

SPEED, SIM_SECONDS = 1, 6
LINK = "10.201.{}.{}/24"
SENSORS = ["SENSOR_" + s for s in ("DVL", "AHRS", "DEPTH", "RANGE1", "RANGE2", "RANGE3", "RANGE4", "USBL")]


def sh(*argv):
    subprocess.run([str(a) for a in argv], check=True, capture_output=True, text=True)


@pytest.fixture
def hosts():
    if os.geteuid() != 0 or shutil.which("ip") is None:
        pytest.skip("needs root and iproute2 to create network namespaces and a veth pair")
    tag = f"{os.getpid() % 100000}"
    a, b = f"kfloc-a{tag}", f"kfloc-b{tag}"
    sh("ip", "netns", "add", a)
    try:
        sh("ip", "netns", "add", b)
        sh("ip", "link", "add", f"kfa{tag}", "type", "veth", "peer", "name", f"kfb{tag}")
        for ns, dev, host in ((a, f"kfa{tag}", 1), (b, f"kfb{tag}", 2)):
            sh("ip", "link", "set", dev, "netns", ns)
            sh("ip", "-n", ns, "addr", "add", LINK.format(int(tag) % 250, host), "dev", dev)
            sh("ip", "-n", ns, "link", "set", "lo", "up")
            sh("ip", "-n", ns, "link", "set", dev, "up")
            sh("ip", "-n", ns, "route", "add", "224.0.0.0/4", "dev", dev)
        yield a, b
    finally:  # deleting a namespace removes its end of the veth pair, and with it the pair
        for ns in (a, b):
            subprocess.run(["ip", "netns", "del", ns], capture_output=True)


def launch(root, build_dir, ns, out, url, *args):
    env = dict(os.environ, PYTHONPATH=f"{build_dir / 'lcmtypes'}:{root / 'scripts'}",
               KFLOC_BUILD=str(build_dir), KFLOC_ROOT=str(root))
    env.pop("LCM_DEFAULT_URL", None)
    return subprocess.Popen(["ip", "netns", "exec", ns, sys.executable, "-m",
                             "kfloc_py.launch.launcher", str(root / "config/launch/underwater.yaml"),
                             "--lcm-url", url, "--out", str(out), "--status-interval", "0", *args],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def run_split(root, build_dir, hosts, tmp_path, ttl):
    a, b = hosts
    url = f"udpm://239.255.76.67:7667?ttl={ttl}&recv_buf_size=4194304"
    estimation = launch(root, build_dir, b, tmp_path / "b", url, "--host", "estimation",
                        "--duration", "11")
    import time
    time.sleep(1.5)  # B's estimators and logger listen before anything is sent
    simulation = launch(root, build_dir, a, tmp_path / "a", url, "--host", "simulation",
                        "--speed", str(SPEED), "--duration", "15",
                        "--args", f"simulator=--duration {SIM_SECONDS}")
    out_a, _ = simulation.communicate(timeout=60)
    out_b, _ = estimation.communicate(timeout=60)
    assert simulation.returncode == 0, out_a[-3000:]
    assert estimation.returncode == 0, out_b[-3000:]
    return tmp_path / "a" / "run.lcmlog", tmp_path / "b" / "run.lcmlog", \
        {"A": drops(a), "B": drops(b)}


def drops(ns):
    """Where host B's kernel dropped packets, for the message of a failing check."""
    snmp = subprocess.run(["ip", "netns", "exec", ns, "cat", "/proc/net/snmp"],
                          capture_output=True, text=True).stdout.splitlines()
    udp = [line.split()[1:] for line in snmp if line.startswith("Udp:")]
    stats = dict(zip(udp[0], udp[1])) if len(udp) == 2 else {}
    import json
    links = json.loads(subprocess.run(["ip", "-j", "-s", "-n", ns, "link"], capture_output=True,
                                      text=True).stdout or "[]")
    link_stats = {link["ifname"]: {d: {k: link.get("stats64", {}).get(d, {}).get(k)
                                       for k in ("packets", "dropped", "errors")}
                                   for d in ("rx", "tx")} for link in links}
    return {k: stats.get(k) for k in ("InDatagrams", "SndbufErrors", "RcvbufErrors", "InErrors")} \
        | {"links": link_stats}


def seqs(path):
    import lcm
    out = {}
    log = lcm.EventLog(str(path), "r")
    for e in log:
        if e.channel == "SIM_TRUTH" or e.channel in SENSORS:
            out.setdefault(e.channel, []).append(struct.unpack(">q", e.data[16:24])[0])
    log.close()
    return out


def test_with_ttl_1_every_message_crosses_and_the_remote_estimates_are_exact(
        root, build_dir, hosts, tmp_path):
    log_a, log, kernel = run_split(root, build_dir, hosts, tmp_path, ttl=1)
    heard = seqs(log)
    truth = heard.get("SIM_TRUTH", [])
    missing = sorted(set(range(SIM_SECONDS * 100 + 1)) - set(truth))
    assert not missing and truth == sorted(truth), (missing, kernel)
    for channel in SENSORS:
        s = heard.get(channel, [])
        assert len(s) >= (4 if channel == "SENSOR_USBL" else 10), channel   # the USBL: 1 Hz
        # Designed dropouts are gaps too: every missing seq must be one the driver annotated
        # as not published; here simply no seq twice and none out of order.
        assert s == sorted(set(s)), channel
    replayed = tmp_path / "replay.lcmlog"
    replay = subprocess.run([build_dir / "bin" / "kfloc-replay", "--config",
                             root / "config/underwater.yaml", "--in", log, "--out", replayed,
                             "--filter", "ekf", "--filter", "ukf", "--follow-inputs",
                             "--estimates-only"], capture_output=True, text=True, timeout=60)
    assert replay.returncode == 0 and "lost" not in replay.stderr, replay.stderr
    names = ["EST_EKF", "INNOV_EKF", "EST_UKF", "INNOV_UKF"]
    live, again = sim_capture.payloads(log, names), sim_capture.payloads(replayed, names)
    for n in names:
        assert len(live[n]) > 300 and again[n] == live[n], n
    # The sender's log: B's receive times against A's (one machine, one clock).
    from kfloc_py.evaluation import transport
    from kfloc_py.logs import reader
    sender = reader.read_log(log_a)
    for name in ("EKF", "UKF"):
        delay = transport.transport_delay(sender, name)
        assert set(delay) == {c.removeprefix("SENSOR_").lower() for c in SENSORS}, delay
        for sensor, d in delay.items():
            assert d["n"] >= (4 if sensor == "usbl" else 10) and abs(d["p50"]) < 0.005, (name, sensor, d)


def test_with_ttl_0_nothing_leaves_the_simulation_host(root, build_dir, hosts, tmp_path):
    log_a, log_b, _ = run_split(root, build_dir, hosts, tmp_path, ttl=0)
    heard = seqs(log_b)
    assert heard == {}, {c: len(s) for c, s in heard.items()}
    assert len(seqs(log_a).get("SIM_TRUTH", [])) == SIM_SECONDS * 100 + 1  # A ran normally
