"""scripts/units: systemd units from a launch file, against an installed kfloc; every unit
passes `systemd-analyze verify`, and the launch file's restart policy and an estimator's
real-time options come out as the matching systemd settings."""
import shutil
import subprocess

import pytest

from kfloc_py.launch import units


@pytest.fixture(scope="module")
def prefix(installed_prefix):
    return installed_prefix


def verify(paths):
    if shutil.which("systemd-analyze") is None:
        pytest.skip("systemd-analyze missing (Debian package systemd; scripts/setup installs it)")
    return subprocess.run(["systemd-analyze", "verify", "--man=no", *map(str, paths)],
                          capture_output=True, text=True)


def test_the_shipped_launch_file_for_one_host(root, prefix, tmp_path):
    names = units.generate(root / "config/launch/underwater.yaml", tmp_path, host="estimation",
                           prefix=prefix)
    assert names == ["kfloc-ekf.service", "kfloc-ukf.service", "kfloc-lcm-logger.service",
                     "kfloc.target"]
    result = verify(tmp_path / n for n in names)
    assert result.returncode == 0, result.stderr
    ekf = (tmp_path / "kfloc-ekf.service").read_text()
    assert f"ExecStart={prefix}/bin/kfloc-estimator --config {prefix}/share/kfloc/config/underwater.yaml" in ekf
    assert "Restart=on-failure" in ekf and "RestartPreventExitStatus=2" in ekf
    assert "kfloc-ekf.service" in (tmp_path / "kfloc.target").read_text()
    # The installed lcm-logger, not the build machine's Python environment.
    assert f"ExecStart={prefix}/bin/lcm-logger " in (tmp_path / "kfloc-lcm-logger.service").read_text()


def test_option_forms_and_literal_dollars():
    assert units.realtime_options(["x", "--rt-priority=30", "--cpu", "2", "--cpu=3"]) == [
        "CPUSchedulingPolicy=fifo", "CPUSchedulingPriority=30", "LimitRTPRIO=99",
        "CPUAffinity=2 3", "AmbientCapabilities=CAP_SYS_NICE"]
    assert units.realtime_options(["x", "--rt-priority"]) == []  # a dangling flag: nothing
    text = units.service("d", ["/bin/echo", "$HOME", "50%"], None, {})
    assert "ExecStart=/bin/echo '$$HOME' 50%%" in text


def test_restart_policy_and_realtime_options(prefix, tmp_path):
    launch = tmp_path / "config" / "launch" / "rt.yaml"
    launch.parent.mkdir(parents=True)
    launch.write_text("""\
processes:
  - name: ekf
    command: [kfloc-estimator, --config, "${config_dir}/underwater.yaml", --rt-priority, "40",
              --cpu, "1", --mlock]
    restart: always
    max_restarts: 3
    restart_delay: 0.5
  - name: dvl
    command: [kfloc-bridge, --protocol, pd6, --device, /dev/ttyUSB0]
    restart: never
""")
    out = tmp_path / "units"
    names = units.generate(launch, out, prefix=prefix, user="kfloc")
    ekf = (out / "kfloc-ekf.service").read_text()
    for line in ("Restart=always", "RestartSec=0.5", "StartLimitBurst=4", "User=kfloc",
                 "CPUSchedulingPolicy=fifo", "CPUSchedulingPriority=40", "CPUAffinity=1",
                 "LimitMEMLOCK=infinity", "AmbientCapabilities=CAP_SYS_NICE CAP_IPC_LOCK"):
        assert line in ekf.splitlines(), line
    assert "Restart=no" in (out / "kfloc-dvl.service").read_text()
    # systemd-analyze checks that the user exists: verify the units without User=.
    plain = tmp_path / "plain"
    units.generate(launch, plain, prefix=prefix)
    result = verify(plain / n for n in names)
    assert result.returncode == 0, result.stderr
