"""Every kfloc binary given a bad configuration exits 2 (the configuration-error code the
launcher does not restart) and names the file, the line and the key."""
import os
import re
import subprocess

import pytest

from conftest import ROOT


def broken_config(tmp_path, old, new):
    text = (ROOT / "config" / "underwater.yaml").read_text()
    assert old in text
    path = tmp_path / "underwater.yaml"
    path.write_text(text.replace(old, new, 1))
    os.symlink(ROOT / "config" / "presets", tmp_path / "presets")
    return path


CASES = [
    # (binary and arguments, what to break, how, the key the error must name)
    (["kfloc-simulator", "--duration", "1"], "  outliers: true ", "  outlierz: true ",
     "sensors.outlierz"),
    (["kfloc-driver", "--sensor", "dvl"], "  outliers: true ", "  outlierz: true ",
     "sensors.outlierz"),
    (["kfloc-batch-generate", "--duration", "1", "--out", "{tmp}/x.lcmlog"],
     "  outliers: true ", "  outlierz: true ", "sensors.outlierz"),
    (["kfloc-estimator"], "  lag: 0.5", "  lagg: 0.5", "estimator.lagg"),
    (["kfloc-replay", "--in", "{tmp}/underwater.yaml", "--out", "{tmp}/y.lcmlog"],
     "  lag: 0.5", "  lag: 0.5\n  lag: 0.2", "estimator.lag"),
    (["kfloc-estimator"], "output: {publish_rate: 10.0,", "output: {publish_rate: 1e9,",
     "estimator.output.publish_rate"),
]


@pytest.mark.parametrize("argv,old,new,key", CASES, ids=[f"{c[0][0]}-{c[3]}" for c in CASES])
def test_a_bad_config_exits_2_naming_file_line_and_key(build_dir, tmp_path, argv, old, new, key):
    config = broken_config(tmp_path, old, new)
    args = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    result = subprocess.run([str(build_dir / "bin" / args[0]), "--config", str(config), *args[1:]],
                            capture_output=True, text=True, timeout=20)
    output = result.stdout + result.stderr
    assert result.returncode == 2, output
    assert re.search(re.escape(str(config)) + r":\d+: .*'" + re.escape(key) + "'", output), output


def test_bad_arguments_exit_2_help_and_version_exit_0(build_dir):
    for binary in ("kfloc-simulator", "kfloc-driver", "kfloc-estimator", "kfloc-replay",
                   "kfloc-batch-generate", "kfloc-bridge"):
        path = str(build_dir / "bin" / binary)
        assert subprocess.run([path, "--no-such-option"], capture_output=True).returncode == 2
        assert subprocess.run([path, "--help"], capture_output=True).returncode == 0
        version = subprocess.run([path, "--version"], capture_output=True, text=True)
        assert version.returncode == 0 and version.stdout.startswith("kfloc "), version


def test_replay_refuses_an_input_that_is_not_an_lcm_log(build_dir, tmp_path):
    result = subprocess.run([str(build_dir / "bin" / "kfloc-replay"), "--config",
                             str(ROOT / "config" / "underwater.yaml"), "--in",
                             str(ROOT / "config" / "underwater.yaml"), "--out",
                             str(tmp_path / "out.lcmlog")], capture_output=True, text=True)
    assert result.returncode == 2
    assert "not an lcm-log file" in result.stdout + result.stderr


def test_every_script_answers_help_without_running(root):
    """--help prints the usage and exits 0 without set-up, build or a run (each would take
    minutes: a run that slipped through would time out here)."""
    for script in ("setup", "test", "demo", "spy", "launch", "evaluate", "verify-sensors",
                   "montecarlo", "indoor-experiments", "golden-update", "fuzz", "cross-build"):
        result = subprocess.run([str(root / "scripts" / script), "--help"], capture_output=True,
                                text=True, timeout=20)
        assert result.returncode == 0, (script, result.stderr)
        assert result.stdout.strip(), script
