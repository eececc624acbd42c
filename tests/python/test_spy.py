"""scripts/spy: lcm-spy with the kfloc types jar.

The jar check is instant. The lcm-spy check runs a small launch file in a private
network namespace: Xvfb, scripts/spy and a truth_t publisher; lcm-spy reports how many
LCM types it found on its class path ("Found N LCM types"; 0 without our jar).
"""
import json
import os
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import time

import pytest

from kfloc_py.launch import netns, spy

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def jar(build_dir):
    path = spy.types_jar(build_dir)
    if not path.is_file():
        pytest.skip(f"{path} not built (no Java compiler when the build was configured)")
    return path


def test_jar_holds_every_message_type(jar):
    defined = spy.message_types(ROOT)
    assert len(defined) >= 10 and "truth_t" in defined and "dvl_t" in defined
    assert spy.missing_types(jar, ROOT) == []
    assert set(defined) <= set(spy.jar_types(jar))


def test_classpath_keeps_the_users_entries(jar):
    env = spy.spy_environment(jar, {"CLASSPATH": "/opt/other.jar"})
    assert env["CLASSPATH"] == f"{jar}:/opt/other.jar"
    assert spy.spy_environment(jar, {})["CLASSPATH"] == str(jar)


def _read(path):
    try:
        return path.read_text()
    except OSError:
        return ""


def free_display():
    for n in range(91, 200):
        if not os.path.exists(f"/tmp/.X{n}-lock") and not os.path.exists(f"/tmp/.X11-unix/X{n}"):
            return f":{n}"
    pytest.skip("no free X display number")


def test_lcm_spy_under_xvfb_finds_every_kfloc_type(jar, build_dir, tmp_path):
    if not shutil.which("Xvfb"):
        pytest.skip("Xvfb not installed (apt-get install xvfb)")
    if not shutil.which("java"):
        pytest.skip("java not installed")
    if not netns.available() or subprocess.run(netns.wrap(["true"]),
                                               capture_output=True).returncode != 0:
        pytest.skip("no private network namespace (unshare --net) on this machine")
    display = free_display()
    launch = tmp_path / "config" / "launch" / "spy.yaml"
    launch.parent.mkdir(parents=True)
    launch.write_text(f"""\
processes:
  - name: xvfb
    command: [Xvfb, "{display}", -screen, "0", 800x400x24, -nolisten, tcp]
  - name: spy
    command: ["${{root}}/scripts/spy"]
    environment: {{DISPLAY: "{display}"}}
    restart: on-failure     # if it came up before the X server
    restart_delay: 0.3
  - name: truth
    command: ["${{python}}", "${{root}}/tests/fixtures/launch/fake_process.py",
              --channel, SIM_TRUTH, --type, truth]
""")
    env = dict(os.environ, KFLOC_BUILD=str(build_dir), KFLOC_ROOT=str(ROOT),
               PYTHONPATH=f"{build_dir / 'lcmtypes'}:{ROOT / 'scripts'}")
    out = tmp_path / "run"
    # Runs until lcm-spy has scanned its class path (a few seconds for the JVM, more on
    # a loaded machine), then is stopped like a user would, with SIGINT.
    proc = subprocess.Popen(netns.wrap([sys.executable, "-m", "kfloc_py.launch.launcher", str(launch),
                                        "--out", str(out), "--duration", "60", "--grace-period", "2"]),
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    try:
        deadline = time.monotonic() + 45
        while time.monotonic() < deadline and proc.poll() is None:
            if "LCM types" in _read(out / "spy.log"):
                break
            time.sleep(0.2)
        time.sleep(1.0)  # with messages arriving
        proc.send_signal(signal.SIGINT)
        output, _ = proc.communicate(timeout=20)
    finally:
        proc.kill()
    assert proc.returncode == 0, output
    log = (out / "spy.log").read_text()
    found = re.search(r"Found (\d+) LCM types", log)
    assert found, log
    assert int(found.group(1)) == len(spy.message_types(ROOT))
    # It stayed up while messages arrived and stopped with 0 on the launcher's SIGINT.
    processes = {p["name"]: p for p in json.loads((out / "launch.json").read_text())["processes"]}
    assert processes["spy"]["exit_codes"][-1] == 0
    assert processes["spy"]["stopped_by_launcher"]
    assert "Exception" not in log
