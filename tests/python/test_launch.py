"""scripts/launch: start, log, restart, stop, fail, and launch-file errors.

Every run happens in a private network namespace (netns.wrap), so the fake
processes' LCM traffic never leaves the machine and tests do not hear each other.
Durations are short (1-2 s) and grace periods small, to keep the file fast.
"""
import json
import os
import pathlib
import pty
import re
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from kfloc_py.launch import file as launch_file, netns

ROOT = pathlib.Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "tests" / "fixtures" / "launch"
FAKE = '["${python}", "${root}/tests/fixtures/launch/fake_process.py"'


@pytest.fixture(scope="module")
def env(build_dir):
    if not netns.available() or subprocess.run(netns.wrap(["true"]),
                                               capture_output=True).returncode != 0:
        pytest.skip("no private network namespace (unshare --net) on this machine")
    e = dict(os.environ)
    e.update(PYTHONPATH=f"{build_dir / 'lcmtypes'}:{ROOT / 'scripts'}",
             KFLOC_BUILD=str(build_dir), KFLOC_ROOT=str(ROOT))
    e.pop("LCM_DEFAULT_URL", None)
    return e


def launch_argv(*args):
    return netns.wrap([sys.executable, "-m", "kfloc_py.launch.launcher", *map(str, args)])


def run_launch(env, *args, timeout=30):
    result = subprocess.run(launch_argv(*args), env=env, capture_output=True, text=True,
                            timeout=timeout)
    return result


def write_launch(tmp_path, body):
    path = tmp_path / "config" / "launch" / "test.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(body))
    return path


def summary(out):
    data = json.loads((out / "launch.json").read_text())
    data["by_name"] = {p["name"]: p for p in data["processes"]}
    return data


def read_log(path):
    import lcm
    log = lcm.EventLog(str(path), "r")
    events = [(e.channel, e.data) for e in log]
    log.close()
    return events


def assert_all_gone(data):
    for p in data["processes"]:
        for pid in p["pids"]:
            with pytest.raises(ProcessLookupError):
                os.kill(pid, 0)


# --- a whole run ------------------------------------------------------------------------

def test_duration_run_restarts_the_crash_and_logs_both_channels(env, tmp_path):
    out = tmp_path / "run"
    start = time.monotonic()
    result = run_launch(env, FIXTURES / "two-publishers.yaml", "--duration", 2,
                        "--out", out, "--status-interval", 0.5)
    wall = time.monotonic() - start
    assert result.returncode == 0, result.stdout + result.stderr
    # 2 s of run plus start-up and a clean stop; far less than the 2 s grace period.
    assert 2.0 <= wall < 6.0

    data = summary(out)
    assert data["stop_reason"] == "duration of 2 s over"
    assert data["exit_code"] == 0 and data["failed"] == []
    assert set(data["by_name"]) == {"truth", "dvl", "logger"}
    dvl = data["by_name"]["dvl"]
    assert dvl["exit_codes"] == [1, 0] and dvl["restarts"] == 1 and not dvl["failed"]
    assert all(p["stopped_by_launcher"] for p in data["processes"])
    assert_all_gone(data)

    # The log: both channels, kfloc types that decode, as many as the launcher counted
    # give or take the messages in flight at the logger's start and stop.
    import kfloc
    events = read_log(out / "run.lcmlog")
    channels = {ch for ch, _ in events}
    assert channels == {"SIM_TRUTH", "SENSOR_DVL"}
    truths = [kfloc.truth_t.decode(d) for ch, d in events if ch == "SIM_TRUTH"]
    assert [t.seq for t in truths] == list(range(len(truths)))  # none lost on loopback
    assert truths[0].vehicle == "underwater"
    assert 60 < len(truths) <= 110  # 50 Hz for about 2 s
    kfloc.dvl_t.decode(next(d for ch, d in events if ch == "SENSOR_DVL"))

    # Output: prefixed live, kept per process; ${speed} reached the environment.
    assert "[truth]" in result.stdout and "[dvl]" in result.stdout
    assert "crashing on purpose" in (out / "dvl.log").read_text()
    assert "speed 2" in (out / "truth.log").read_text()
    # Status lines (not a terminal: plain lines) with processes up and the rates.
    status = [line for line in result.stdout.splitlines() if "up 3/3" in line]
    assert status and "SIM_TRUTH" in result.stdout and "msg/s" in status[-1]


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_signal_stops_everything(env, tmp_path, sig):
    out = tmp_path / "run"
    proc = subprocess.Popen(launch_argv(FIXTURES / "two-publishers.yaml", "--out", out),
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    try:
        lines = []
        # Wait for the restarted dvl to publish: everything is up then.
        for line in proc.stdout:
            lines.append(line)
            if "publishing dvl" in line:
                break
        time.sleep(0.3)
        proc.send_signal(sig)
        rest, _ = proc.communicate(timeout=10)
    finally:
        proc.kill()
    assert proc.returncode == 0, "".join(lines) + rest
    data = summary(out)
    assert data["stop_reason"] == f"{sig.name} received"
    assert {p["name"]: p["exit_codes"][-1] for p in data["processes"]} == \
        {"truth": 0, "dvl": 0, "logger": 0}
    assert not any(p["killed"] for p in data["processes"])
    assert_all_gone(data)
    assert {ch for ch, _ in read_log(out / "run.lcmlog")} == {"SIM_TRUTH", "SENSOR_DVL"}


def test_no_process_outlives_a_killed_launcher(env, tmp_path):
    # SIGKILL cannot be handled: the children's parent-death signal must stop them.
    proc = subprocess.Popen(launch_argv(FIXTURES / "two-publishers.yaml", "--out",
                                        tmp_path / "run"),
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    pids = []
    try:
        for line in proc.stdout:
            pids += [int(p) for p in re.findall(r"started \(pid (\d+)\)", line)]
            if "publishing dvl" in line:
                break
    finally:
        proc.kill()
        proc.wait()
    assert len(pids) == 4  # logger, truth, dvl twice
    deadline = time.monotonic() + 3
    alive = pids
    while alive and time.monotonic() < deadline:
        time.sleep(0.05)
        alive = [p for p in pids if _alive(p)]
    assert alive == []


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # A zombie is gone for our purpose; /proc tells.
    try:
        return pathlib.Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except OSError:
        return False


def test_required_failure_ends_the_run_non_zero(env, tmp_path):
    path = write_launch(tmp_path, f"""\
        defaults: {{grace_period: 1}}
        processes:
          - name: steady
            command: {FAKE}, --channel, A]
          - name: broken
            command: {FAKE}, --channel, B, --exit-after, 0.3, --exit-code, 3]
        """)
    out = tmp_path / "run"
    result = run_launch(env, path, "--out", out, "--duration", 10)
    assert result.returncode == 1, result.stdout
    data = summary(out)
    assert data["stop_reason"] == "required process broken failed"
    assert data["failed"] == ["broken"]
    assert data["by_name"]["broken"]["exit_codes"] == [3]
    assert data["by_name"]["steady"]["exit_codes"] == [0]  # stopped cleanly
    assert data["duration_s"] < 5  # ended by the failure, not by --duration
    assert "FAILED: broken" in result.stdout


def test_a_configuration_error_at_start_up_stops_the_run_without_restarts(env, tmp_path):
    path = write_launch(tmp_path, f"""\
        defaults: {{grace_period: 1}}
        processes:
          - name: steady
            command: {FAKE}, --channel, A]
          - name: misconfigured
            command: {FAKE}, --exit-after, 0.1, --exit-code, 2]
            restart: on-failure
            required: false
        """)
    out = tmp_path / "run"
    started = time.monotonic()
    result = run_launch(env, path, "--out", out, "--duration", 20)
    assert time.monotonic() - started < 5, result.stdout
    assert result.returncode == 1, result.stdout
    data = summary(out)
    bad = data["by_name"]["misconfigured"]
    assert bad["exit_codes"] == [2] and bad["restarts"] == 0 and bad["config_error"]
    assert data["stop_reason"] == "misconfigured: configuration error"
    assert data["failed"] == ["misconfigured"]
    assert "not restarted" in result.stdout


# The real estimator with a typo in its section: it exits 2 naming file, line and key, and
# the launch ends at once instead of restarting it for half a minute.
def test_an_estimator_with_a_config_error_fails_the_launch_in_two_seconds(env, tmp_path):
    scenario = (ROOT / "config" / "underwater.yaml").read_text()
    broken = tmp_path / "broken.yaml"
    broken.write_text(scenario.replace("  lag: 0.5", "  lagg: 0.5", 1))
    path = write_launch(tmp_path, f"""\
        processes:
          - name: ekf
            command: [kfloc-estimator, --config, "{broken}", --filter, ekf]
            restart: on-failure
          - name: steady
            command: {FAKE}, --channel, A]
        """)
    out = tmp_path / "run"
    started = time.monotonic()
    result = run_launch(env, path, "--out", out, "--duration", 30)
    elapsed = time.monotonic() - started
    assert result.returncode == 1, result.stdout
    data = summary(out)
    assert data["by_name"]["ekf"]["exit_codes"] == [2]
    assert data["stop_reason"] == "ekf: configuration error"
    assert f"{broken}:" in result.stdout and "estimator.lagg" in result.stdout, result.stdout
    assert elapsed < 4.0, elapsed  # the launcher's own start and stop included
    assert data["duration_s"] < 2.0, data["duration_s"]


def test_a_process_silent_on_its_heartbeat_channel_is_killed_and_restarted(env, tmp_path):
    state = tmp_path / "hung-once"
    path = write_launch(tmp_path, f"""\
        defaults: {{grace_period: 1}}
        processes:
          - name: steady
            command: {FAKE}, --channel, A]
          - name: stuck
            command: ["${{python}}", "-c", "import pathlib, subprocess, sys; s = pathlib.Path('{state}'); first = not s.exists(); s.write_text('x'); sys.exit(subprocess.call([sys.executable, '${{root}}/tests/fixtures/launch/fake_process.py', '--channel', 'HB'] + (['--hang-after', '0.5'] if first else [])))"]
            restart: on-failure
            restart_delay: 0.1
            heartbeat: {{channel: HB, timeout: 0.6}}
        """)
    out = tmp_path / "run"
    result = run_launch(env, path, "--out", out, "--duration", 4)
    assert result.returncode == 0, result.stdout
    stuck = summary(out)["by_name"]["stuck"]
    # Hung once (alive but silent): killed after the timeout, restarted, then healthy.
    assert stuck["hangs"] == 1 and stuck["restarts"] == 1, stuck
    assert stuck["exit_codes"][0] == -9, stuck
    assert "no HB for more than 0.6 s: hung, killed" in result.stdout
    messages = summary(out)["messages"]
    assert messages.get("HB", 0) > 20


def test_optional_failure_does_not_fail_the_run(env, tmp_path):
    path = write_launch(tmp_path, f"""\
        processes:
          - name: steady
            command: {FAKE}, --channel, A]
          - name: flaky
            command: {FAKE}, --channel, B, --exit-after, 0.2, --exit-code, 3]
            required: false
        """)
    out = tmp_path / "run"
    result = run_launch(env, path, "--out", out, "--duration", 1.5)
    assert result.returncode == 0, result.stdout
    data = summary(out)
    assert data["stop_reason"] == "duration of 1.5 s over"
    assert data["by_name"]["flaky"]["failed"] and data["failed"] == []


def test_gives_up_after_max_restarts_with_growing_back_off(env, tmp_path):
    path = write_launch(tmp_path, f"""\
        processes:
          - name: steady
            command: {FAKE}, --channel, A]
          - name: crasher
            command: {FAKE}, --exit-after, 0.01, --exit-code, 1]
            restart: on-failure
            max_restarts: 3
            restart_delay: 0.1
        """)
    out = tmp_path / "run"
    result = run_launch(env, path, "--out", out, "--duration", 10, "--grace-period", 1)
    assert result.returncode == 1, result.stdout
    data = summary(out)
    crasher = data["by_name"]["crasher"]
    assert crasher["exit_codes"] == [1, 1, 1, 1] and crasher["restarts"] == 3
    assert crasher["gave_up"] and data["failed"] == ["crasher"]
    log = (out / "launch.log").read_text()
    # Exponential back-off: 0.1, 0.2, 0.4 s, announced and kept: each restart starts no
    # sooner than its delay after the exit (and not much later: the loop polls often).
    for n, delay in ((1, "0.1"), (2, "0.2"), (3, "0.4")):
        assert f"restart {n}/3 in {delay} s" in log
    waited = [start - exit for exit, start in zip(crasher["exit_s"], crasher["start_s"][1:])]
    assert len(waited) == 3, crasher
    for w, delay in zip(waited, (0.1, 0.2, 0.4)):
        assert delay <= w < delay + 1.0, waited
    assert "gave up after 3 restarts" in log


def test_restart_always_reruns_a_clean_exit(env, tmp_path):
    path = write_launch(tmp_path, f"""\
        processes:
          - name: oneshot
            command: {FAKE}, --exit-after, 0.01]
            restart: always
            max_restarts: 2
            restart_delay: 0.05
        """)
    out = tmp_path / "run"
    result = run_launch(env, path, "--out", out, "--duration", 20)
    assert result.returncode == 0, result.stdout
    data = summary(out)
    assert data["by_name"]["oneshot"]["exit_codes"] == [0, 0, 0]
    assert not data["by_name"]["oneshot"]["gave_up"]
    assert data["stop_reason"] == "every process has exited"


def test_ends_run_process_finishing_ends_the_run(env, tmp_path):
    path = write_launch(tmp_path, f"""\
        processes:
          - name: simulator
            command: {FAKE}, --channel, SIM_TRUTH, --type, truth, --exit-after, 0.5]
            ends_run: true
          - name: driver
            command: {FAKE}, --channel, SENSOR_DVL, --type, dvl]
        """)
    out = tmp_path / "run"
    result = run_launch(env, path, "--out", out, "--duration", 10)
    assert result.returncode == 0, result.stdout
    data = summary(out)
    assert data["stop_reason"] == "simulator finished (ends_run)"
    assert data["duration_s"] < 4


def test_sigkill_after_grace_period(env, tmp_path):
    path = write_launch(tmp_path, f"""\
        defaults: {{grace_period: 0.5}}
        processes:
          - name: stubborn
            command: {FAKE}, --ignore-sigint]
        """)
    out = tmp_path / "run"
    start = time.monotonic()
    result = run_launch(env, path, "--out", out, "--duration", 0.8)
    assert time.monotonic() - start < 5
    # Needing SIGKILL is a failure of a required process: it should stop on SIGINT.
    assert result.returncode == 1, result.stdout
    stubborn = summary(out)["by_name"]["stubborn"]
    assert stubborn["killed"] and stubborn["exit_codes"] == [-signal.SIGKILL]
    assert "ignoring SIGINT" in (out / "stubborn.log").read_text()
    assert_all_gone(summary(out))


def test_second_sigint_kills_without_waiting_for_the_grace_period(env, tmp_path):
    path = write_launch(tmp_path, f"""\
        defaults: {{grace_period: 30}}
        processes:
          - name: stubborn
            command: {FAKE}, --ignore-sigint]
        """)
    out = tmp_path / "run"
    proc = subprocess.Popen(launch_argv(path, "--out", out), env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    try:
        for line in proc.stdout:
            if "publishing" in line:
                break
        proc.send_signal(signal.SIGINT)
        for line in proc.stdout:
            if "ignoring SIGINT" in line:
                break
        start = time.monotonic()
        proc.send_signal(signal.SIGINT)
        proc.communicate(timeout=10)
        assert time.monotonic() - start < 3  # not the 30 s grace period
    finally:
        proc.kill()
    stubborn = summary(out)["by_name"]["stubborn"]
    assert stubborn["killed"] and stubborn["exit_codes"] == [-signal.SIGKILL]


def test_logger_choice_kfloc_by_default_lcm_logger_on_request(env, tmp_path):
    for choice, exe in (("kfloc", "kfloc-logger"), ("lcm", "lcm-logger")):
        out = tmp_path / choice
        args = ["--duration", 1.2, "--out", out] + (["--logger", "lcm"] if choice == "lcm" else [])
        result = run_launch(env, FIXTURES / "two-publishers.yaml", *args)
        assert result.returncode == 0, result.stdout
        logger = summary(out)["by_name"]["logger"]
        assert pathlib.Path(logger["command"][0]).name == exe, logger
        import kfloc
        truths = [kfloc.truth_t.decode(d) for ch, d in read_log(out / "run.lcmlog")
                  if ch == "SIM_TRUTH"]
        assert len(truths) > 20 and [t.seq for t in truths] == list(range(len(truths)))
    assert "queue high-water" in (tmp_path / "kfloc" / "logger.log").read_text()


def test_launch_file_lcm_url_is_used_by_logger_and_rates(env, tmp_path):
    path = write_launch(tmp_path, f"""\
        environment:
          LCM_DEFAULT_URL: "udpm://239.255.76.99:7699?ttl=0"
        processes:
          - name: pub
            command: {FAKE}, --channel, ON_OTHER_PORT, --rate, 50]
        """)
    out = tmp_path / "run"
    result = run_launch(env, path, "--out", out, "--duration", 1.2)
    assert result.returncode == 0, result.stdout
    data = summary(out)
    assert data["lcm_url"] == "udpm://239.255.76.99:7699?ttl=0"
    assert data["messages"].get("ON_OTHER_PORT", 0) > 20  # the launcher heard them
    assert {ch for ch, _ in read_log(out / "run.lcmlog")} == {"ON_OTHER_PORT"}


def test_status_line_redraws_in_place_on_a_terminal(env, tmp_path):
    master, slave = pty.openpty()
    out = tmp_path / "run"
    proc = subprocess.Popen(launch_argv(FIXTURES / "two-publishers.yaml", "--out", out,
                                        "--duration", 1.5),
                            env=env, stdin=subprocess.DEVNULL, stdout=slave, stderr=slave)
    os.close(slave)
    chunks = []
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:  # EIO: the other side is closed
            break
        if not chunk:
            break
        chunks.append(chunk)
    os.close(master)
    assert proc.wait(timeout=10) == 0
    text = b"".join(chunks).decode(errors="replace")
    assert "\r\033[K" in text and "up 3/3" in text
    assert "\033[36m[logger]" in text  # coloured prefixes on a terminal


# --- launch-file validation -------------------------------------------------------------

VARIABLES = {"speed": "1", "duration": "0", "out": "/tmp/out", "config_dir": "/c",
             "root": "/r", "python": "/usr/bin/python3"}


def load_text(tmp_path, body):
    return launch_file.load(write_launch(tmp_path, body), VARIABLES)


def test_substitutions_and_defaults(tmp_path):
    spec = load_text(tmp_path, """\
        defaults: {speed: 4, grace_period: 1.5}
        environment: {OUT: "${out}/x", PRICE: "$$5"}
        processes:
          - name: sim
            command: [kfloc-simulator, --config, "${config_dir}/u.yaml", --speed, "${speed}"]
            args_extra: [--root, "${root}"]
            restart: always
          - name: off
            command: [x]
            enabled: false
        """)
    assert spec.defaults.speed == 4 and spec.defaults.grace_period == 1.5
    assert spec.environment == {"OUT": "/tmp/out/x", "PRICE": "$5"}
    (sim,) = spec.processes
    assert sim.command == ["kfloc-simulator", "--config", "/c/u.yaml", "--speed", "1",
                           "--root", "/r"]
    assert sim.required and sim.restart == "always" and sim.max_restarts == 5
    assert launch_file.config_dir_of(tmp_path / "config" / "launch" / "a.yaml") == \
        (tmp_path / "config").resolve()


def test_defaults_of_a_minimal_file_and_values_at_their_bounds(tmp_path):
    spec = launch_file.load(write_launch(tmp_path, "processes:\n  - {name: a, command: [x]}\n"),
                            VARIABLES)
    assert (spec.defaults.speed, spec.defaults.duration, spec.defaults.grace_period) == (1.0, 0.0, 5.0)
    (a,) = spec.processes
    assert a.required and a.restart == "never" and a.max_restarts == 5 and a.restart_delay == 1.0
    assert not a.ends_run and a.heartbeat_channel is None and a.heartbeat_timeout == 0.0
    assert a.line == 2
    at_bounds = launch_file.load(write_launch(tmp_path, """\
        defaults: {duration: 0, grace_period: 0}
        processes:
          - {name: a, command: [x], max_restarts: 0, restart_delay: 0.001}
        """), VARIABLES)
    assert at_bounds.defaults.duration == 0.0 and at_bounds.defaults.grace_period == 0.0
    assert at_bounds.processes[0].max_restarts == 0


@pytest.mark.parametrize("body, expected", [
    ("processes:\n  - name: a\n    command: [x]\n    restrat: always\n",
     ":4: processes[0] (a).restrat: unknown key"),
    ("processes:\n  - name: a\n", ":2: processes[0] (a): missing key 'command'"),
    ("processes:\n  - name: a\n    command: [x]\n    restart: sometimes\n",
     ":4: processes[0] (a).restart: must be one of never, on-failure, always, got 'sometimes'"),
    ("processes:\n  - name: a\n    command: [x]\n    max_restarts: many\n",
     ":4: processes[0] (a).max_restarts: must be an integer, got str 'many'"),
    ("processes:\n  - name: a\n    command: [x]\n    required: 1\n",
     ":4: processes[0] (a).required: must be true or false"),
    ("processes:\n  - name: a\n    command: x y\n",
     ":3: processes[0] (a).command: must be a list"),
    ("processes:\n  - name: a\n    command: [x, '${sped}']\n",
     ":3: processes[0] (a).command[1]: unknown substitution ${sped}"),
    ("processes:\n  - {name: a, command: [x]}\n  - {name: a, command: [y]}\n",
     ":3: processes[1] (a).name: duplicate process name (first on line 2)"),
    ("defaults: {speed: -1}\nprocesses: []\n", ":1: defaults.speed: must be a finite number > 0"),
    ("defaults: {sped: 1}\nprocesses: []\n", ":1: defaults.sped: unknown key"),
    ("processes: []\n", ":1: processes: lists no process"),
    ("process:\n  - {name: a}\n", ":1: process: unknown key"),
    ("processes:\n  - {name: lcm-logger, command: [x]}\n", "is used by the launcher itself"),
    ("processes:\n  - {name: logger, command: [x]}\n", "is used by the launcher itself"),
    ("processes:\n  - name: a\n    command: [x\n", "not valid YAML"),
    ("processes:\n  - name: a\n    command: [x\n", "test.yaml:4: not valid YAML"),
    ("processes:\n  - name: a\n    command: [x]\n    max_restarts: -1\n",
     ":4: processes[0] (a).max_restarts: must be >= 0"),
    ("processes:\n  - name: a\n    command: [x]\n    restart_delay: 0\n",
     ":4: processes[0] (a).restart_delay: must be a finite number > 0, got 0"),
    ("processes:\n  - name: a\n    command: [x]\n    heartbeat: {channel: S, timeout: 0}\n",
     ":4: processes[0] (a).heartbeat.timeout: must be a finite number > 0, got 0"),
    ("defaults: {duration: -0.5}\nprocesses: []\n",
     ":1: defaults.duration: must be a finite number >= 0, got -0.5"),
    ("defaults: {grace_period: -1}\nprocesses: []\n",
     ":1: defaults.grace_period: must be a finite number >= 0, got -1"),
    ("defaults: {duration: .inf}\nprocesses: []\n",
     ":1: defaults.duration: must be a finite number >= 0, got inf"),
    ("defaults: {speed: .nan}\nprocesses: []\n", ":1: defaults.speed: must be a finite number > 0"),
    ("processes:\n  - {name: a, command: [x], host: ''}\n", "processes[0] (a).host"),
    ("environment: {A: 1, A: 2}\nprocesses: []\n", ":1: environment.A: duplicate key"),
])
def test_launch_file_errors_name_file_line_and_key(tmp_path, body, expected):
    path = write_launch(tmp_path, body)
    with pytest.raises(launch_file.LaunchFileError) as error:
        launch_file.load(path, VARIABLES)
    assert str(error.value).startswith(str(path))
    assert expected in str(error.value)


def test_cli_reports_errors_before_starting_anything(env, tmp_path):
    path = write_launch(tmp_path, """\
        processes:
          - name: ghost
            command: [no-such-kfloc-program, --x]
        """)
    out = tmp_path / "run"
    result = subprocess.run([sys.executable, "-m", "kfloc_py.launch.launcher", str(path), "--out",
                             str(out)], env=env, capture_output=True, text=True, timeout=10)
    assert result.returncode == 2
    assert f"{path}:2: processes (ghost).command[0]: 'no-such-kfloc-program' not found" \
        in result.stderr
    assert not out.exists()


def test_cli_args_override_appends_to_one_process(tmp_path):
    path = write_launch(tmp_path, "processes:\n  - {name: a, command: [x, y]}\n")
    spec = launch_file.load(path, VARIABLES, {"a": ["--seed", "3"]})
    assert spec.processes[0].command == ["x", "y", "--seed", "3"]
    with pytest.raises(launch_file.LaunchFileError, match="--args names no process"):
        launch_file.load(path, VARIABLES, {"b": ["--seed"]})


def test_wrapper_script_shows_help(env):
    result = subprocess.run([str(ROOT / "scripts" / "launch"), "--help"], env=env,
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0 and "--duration" in result.stdout


def test_bad_lcm_url_is_an_error_before_any_process_starts(env, tmp_path):
    out = tmp_path / "run"
    result = subprocess.run([sys.executable, "-m", "kfloc_py.launch.launcher",
                             str(FIXTURES / "two-publishers.yaml"), "--out", str(out),
                             "--lcm-url", "bogus://nowhere"],
                            env=env, capture_output=True, text=True, timeout=10)
    assert result.returncode == 2
    assert "cannot open LCM URL bogus://nowhere" in result.stderr
    assert "started" not in result.stdout


# --- multi-host: which processes a launcher starts ------------------------------------

HOSTS = """\
    processes:
      - name: simulator
        command: [x]
        host: sim
      - name: dvl
        command: [x]
        host: sim
      - name: ekf
        command: [x]
        host: vehicle
      - name: monitor
        command: [x]
    """


def test_select_by_host_only_and_skip(tmp_path):
    spec = load_text(tmp_path, HOSTS)
    names = lambda procs: [p.name for p in procs]  # noqa: E731
    assert names(launch_file.select(spec)) == ["simulator", "dvl", "ekf", "monitor"]
    # A process without host: runs on every host.
    assert names(launch_file.select(spec, host="sim")) == ["simulator", "dvl", "monitor"]
    assert names(launch_file.select(spec, host="vehicle")) == ["ekf", "monitor"]
    assert names(launch_file.select(spec, only=["dvl", "ekf"])) == ["dvl", "ekf"]
    assert names(launch_file.select(spec, host="sim", skip=["monitor"])) == ["simulator", "dvl"]
    with pytest.raises(launch_file.LaunchFileError, match="--host ship: no process has host: ship"):
        launch_file.select(spec, host="ship")
    with pytest.raises(launch_file.LaunchFileError, match="--only names no .* process of this file: ukf"):
        launch_file.select(spec, only=["ukf"])
    with pytest.raises(launch_file.LaunchFileError, match="leaves no process"):
        launch_file.select(spec, host="vehicle", skip=["ekf", "monitor"])


def test_a_launcher_without_logger_runs_its_selection_only(env, tmp_path):
    path = write_launch(tmp_path, f"""\
        processes:
          - name: simulator
            command: {FAKE}, --channel, SIM_TRUTH, --type, truth, --exit-after, 1.0]
            ends_run: true
            host: sim
          - name: driver
            command: {FAKE}, --channel, SENSOR_DVL, --type, dvl]
            host: vehicle
        """)
    out = tmp_path / "run"
    result = run_launch(env, path, "--out", out, "--duration", 10, "--host", "sim",
                        "--no-logger")
    assert result.returncode == 0, result.stdout + result.stderr
    data = summary(out)
    assert [p["name"] for p in data["processes"]] == ["simulator"]
    assert data["host"] == "sim" and data["log"] is None
    assert not (out / "run.lcmlog").exists()
    assert "host sim: starting simulator (no logger here)" in (out / "launch.log").read_text()
    bad = run_launch(env, path, "--out", tmp_path / "bad", "--skip", "nobody")
    assert bad.returncode == 2 and "--skip names no" in bad.stderr


def test_loss_is_counted_by_seq_on_the_channels_that_number_every_message():
    import kfloc
    from kfloc_py.launch.rates import RateCounter

    def truth(seq):
        m = kfloc.truth_t()
        m.utime, m.seq, m.vehicle = seq * 10000, seq, "underwater"
        return m.encode()

    def dvl(seq):
        m = kfloc.dvl_t()
        m.utime, m.seq = seq * 200000, seq
        return m.encode()

    counter = RateCounter()
    for seq in (0, 1, 2, 5, 6, 4, 0, 1, 3):  # 3 lost, 4 late; a restart from 0; 2 lost
        counter.count("SIM_TRUTH", 0, truth(seq))
    for seq in (0, 1, 4):  # sample instants: a gap is a designed dropout, not loss
        counter.count("SENSOR_DVL", 0, dvl(seq))
    counter.count("OTHER", 0, b"not an lcm message at all")
    assert counter.gaps.lost == {"SIM_TRUTH": 2}
    counter.count("SIM_TRUTH", 0, truth(10_000))
    counter.count("SIM_TRUTH", 0, truth(0))  # far behind: a restart, not a late message
    counter.count("SIM_TRUTH", 0, truth(1))
    assert counter.gaps.lost == {"SIM_TRUTH": 2 + 10_000 - 3 - 1}
    assert counter.counts["SIM_TRUTH"] == 12


def test_executables_resolve_from_build_bin_first_and_only_when_runnable(tmp_path):
    bin_dir, other = tmp_path / "bin", tmp_path / "path"
    bin_dir.mkdir()
    other.mkdir()
    for d in (bin_dir, other):
        (d / "tool").write_text("#!/bin/sh\n")
        (d / "tool").chmod(0o755)
    (bin_dir / "plain").write_text("not executable")
    (bin_dir / "folder").mkdir()
    (bin_dir / "folder").chmod(0o755)
    resolve = launch_file.resolve_executable
    assert resolve("tool", str(bin_dir), str(other)) == str(bin_dir / "tool")
    assert resolve("plain", str(bin_dir), str(other)) is None       # not executable, not on PATH
    assert resolve("folder", str(bin_dir), str(other)) is None      # a directory
    assert resolve(str(other / "tool"), str(bin_dir), "") == str(other / "tool")
    assert resolve(str(bin_dir / "plain"), str(bin_dir), "") is None
    assert resolve(str(bin_dir / "folder"), str(bin_dir), "") is None
