"""kfloc-bridge end to end through a pty, in a private network namespace: recorded lines of
a Teledyne RDI DVL (PD6) and of an NMEA attitude source, with garbage, a bad checksum and a
line split across writes, arrive as SENSOR_DVL / SENSOR_AHRS with the right values; the
bridge counts every line and stops cleanly on SIGINT."""
import json
import os
import pathlib
import signal
import subprocess
import sys
import time

import sim_capture

ROOT = pathlib.Path(__file__).resolve().parents[2]
URL = "udpm://239.255.76.67:7667?ttl=0"


def nmea(body):
    sum_ = 0
    for c in body:
        sum_ ^= ord(c)
    return f"${body}*{sum_:02X}"


def bridge_through_pty(bin_dir, protocol, channel, chunks):
    """Runs inside the namespace: writes `chunks` into a pty the bridge reads, returns the
    decoded messages heard on `channel` and the bridge's output."""
    import lcm
    import kfloc
    master, slave = os.openpty()
    lc = lcm.LCM(URL)
    heard = []
    lc.subscribe(channel, lambda ch, data: heard.append(data))
    bridge = subprocess.Popen([f"{bin_dir}/kfloc-bridge", "--protocol", protocol, "--device",
                               os.ttyname(slave), "--latency", "0.05", "--lcm-url", URL],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    time.sleep(0.5)
    written_at = []
    for chunk in chunks:
        written_at.append(int(time.time() * 1e6))
        os.write(master, chunk.encode())
        time.sleep(0.05)
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        lc.handle_timeout(50)
    bridge.send_signal(signal.SIGINT)
    out, _ = bridge.communicate(timeout=5)
    os.close(master)
    os.close(slave)
    kind = {"SENSOR_DVL": kfloc.dvl_t, "SENSOR_AHRS": kfloc.ahrs_t}[channel]
    msgs = [kind.decode(d) for d in heard]
    return {"code": bridge.returncode, "out": out, "written_at_us": written_at,
            "messages": [{"utime": m.utime, "seq": m.seq,
                          **({"velocity": list(m.velocity), "lock": m.bottom_lock}
                             if channel == "SENSOR_DVL" else {"attitude": list(m.attitude)})}
                         for m in msgs]}


def unplugged(bin_dir):
    """The pty's other side closes under a running bridge, as an unplugged USB serial adapter:
    the bridge must fail (exit 1) so that its supervisor restarts it."""
    master, slave = os.openpty()
    bridge = subprocess.Popen([f"{bin_dir}/kfloc-bridge", "--protocol", "pd6", "--device",
                               os.ttyname(slave), "--lcm-url", URL],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    time.sleep(0.5)
    os.close(slave)
    os.close(master)
    try:
        out, _ = bridge.communicate(timeout=5)
    except subprocess.TimeoutExpired:
        bridge.kill()
        out, _ = bridge.communicate()
        return {"code": "hung", "out": out}
    return {"code": bridge.returncode, "out": out}


def listen(bin_dir, _config):
    pd6 = bridge_through_pty(bin_dir, "pd6", "SENSOR_DVL", [
        "\x00\x17 line noise\r\n",
        ":BS,+00120,+01",            # one sentence in two writes
        "000,-00050,A\r\n",
        ":SA,+00.50,-01.20,045.00\r\n",
        ":BS,+00120,+01000,-00050\r\n",  # a field short
        ":BS,-00300,+00400,+00000,V\r\n"])
    pashr = nmea("PASHR,120000.000,010.00,T,1.00,-2.00,0.10,0.01,0.01,0.02,1")
    attitude = bridge_through_pty(bin_dir, "nmea-attitude", "SENSOR_AHRS", [
        pashr[:-1] + ("0" if pashr[-1] != "0" else "1") + "\r\n",  # bad checksum
        nmea("GPGGA,1,2,3") + "\r\n",
        pashr + "\r\n"])
    print(json.dumps({"pd6": pd6, "nmea": attitude, "unplugged": unplugged(bin_dir)}))


def test_pd6_and_nmea_lines_through_a_pty(build_dir):
    data = sim_capture.run_in_netns(__file__, build_dir, str(ROOT / "config" / "underwater.yaml"))
    pd6 = data["pd6"]
    assert pd6["code"] == 0, pd6["out"]
    first, second = pd6["messages"]
    assert first["velocity"] == [1.0, 0.12, 0.05] and first["lock"] is True
    assert second["lock"] is False and second["seq"] == first["seq"] + 1
    # utime = receive time - 0.05 s, on the wall clock: the sentence was complete when its
    # second half was written (chunk 2).
    assert abs(first["utime"] - (pd6["written_at_us"][2] - 50_000)) < 20_000
    assert "lines 5: published 2, ignored 1, malformed 2, bad checksum 0" in pd6["out"]
    att = data["nmea"]
    assert att["code"] == 0, att["out"]
    (m,) = att["messages"]
    deg = 3.141592653589793 / 180
    assert [round(a / deg, 9) for a in m["attitude"]] == [1.0, -2.0, 10.0]
    assert "lines 3: published 1, ignored 1, malformed 0, bad checksum 1" in att["out"]
    gone = data["unplugged"]
    assert gone["code"] == 1 and "went away" in gone["out"], gone


if __name__ == "__main__":
    listen(sys.argv[1], sys.argv[2])
