"""pip install . into a fresh virtual environment: the message types and the tools are
importable from anywhere, the console scripts work outside the source tree, and
kfloc-evaluate prints and writes what scripts/evaluate does. The fresh environment takes
its third-party packages (numpy, scipy, matplotlib, lcm, pandas, wheel) from the project's
.venv through a .pth file, so the test needs no network; kfloc itself is installed into it
with pip, and nothing of the source tree is on its path."""
import json
import math
import os
import pathlib
import subprocess
import sys
import sysconfig

import pytest


@pytest.fixture(scope="module")
def fresh(root, tmp_path_factory):
    env_dir = tmp_path_factory.mktemp("fresh") / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(env_dir)], check=True)
    python = env_dir / "bin" / "python"
    site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          capture_output=True, text=True, check=True).stdout.strip()
    deps = sysconfig.get_paths()["purelib"]  # the project's .venv: running this test
    pathlib.Path(site, "project_venv_deps.pth").write_text(deps + "\n")
    install = subprocess.run([str(python), "-m", "pip", "install", "--no-deps",
                              "--no-build-isolation", "--no-input", "-q", str(root)],
                             capture_output=True, text=True, cwd=root)
    assert install.returncode == 0, install.stdout[-3000:] + install.stderr[-3000:]
    return env_dir


def clean_env():
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "KFLOC_ROOT", "KFLOC_BUILD")}
    return env


def numbers_equal(a, b, tol=1e-12):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(numbers_equal(a[k], b[k], tol) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(numbers_equal(x, y, tol) for x, y in zip(a, b))
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (math.isnan(a) and math.isnan(b)) or abs(a - b) <= tol * max(1.0, abs(a))
    return a == b


def test_console_script_evaluates_like_the_source_tree(fresh, root, build_dir, tmp_path):
    log = tmp_path / "est.lcmlog"
    subprocess.run([str(build_dir / "bin" / "kfloc-replay"), "--config", str(root / "config/underwater.yaml"),
                    "--in", str(root / "tests/data/golden/underwater-seed1-6s.lcmlog"), "--out", str(log),
                    "--filter", "ekf", "--filter", "ukf", "--log-level", "warn"], check=True)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    installed = subprocess.run([str(fresh / "bin" / "kfloc-evaluate"), str(log), "--json", "a.json"],
                               cwd=elsewhere, env=clean_env(), capture_output=True, text=True)
    assert installed.returncode == 0, installed.stderr
    source = subprocess.run([str(root / "scripts" / "evaluate"), str(log), "--json", str(tmp_path / "b.json")],
                            capture_output=True, text=True)
    assert source.returncode == 0, source.stderr
    assert installed.stdout == source.stdout
    a = json.loads((elsewhere / "a.json").read_text())
    b = json.loads((tmp_path / "b.json").read_text())
    assert numbers_equal(a, b)
    for script in ("kfloc-verify-sensors", "kfloc-montecarlo"):
        run = subprocess.run([str(fresh / "bin" / script), "--help"], cwd=elsewhere, env=clean_env(),
                             capture_output=True, text=True)
        assert run.returncode == 0 and "usage" in run.stdout.lower(), (script, run.stderr)


def test_types_and_a_channel_as_arrays_and_a_dataframe(fresh, root, tmp_path):
    code = f"""
import kfloc, kfloc_py, numpy as np
from kfloc import estimate_t, truth_t
from kfloc_py.logs import reader
assert 'site-packages' in kfloc.__file__ and 'site-packages' in kfloc_py.__file__
log = reader.read_log({str(root / "tests/data/golden/underwater-seed1-6s.lcmlog")!r})
truth = log.channel("SIM_TRUTH")
a = truth.arrays()
assert a["position"].shape == (len(truth.messages), 3) and a["utime"].dtype.kind == "i"
assert (np.diff(a["utime"]) > 0).all() and (np.diff(a["receive_us"]) >= 0).all()
rng = log.channel("SENSOR_RANGE1").arrays(order="utime")
assert (np.diff(rng["utime"]) >= 0).all()
df = truth.dataframe(order="utime")
assert list(df.columns[:4]) == ["receive_us", "utime", "seq", "vehicle"] and "position_2" in df.columns
assert len(df) == len(truth.messages) and df["position_2"].iloc[-1] == a["position"][-1, 2]
print("ok", len(df))
"""
    run = subprocess.run([str(fresh / "bin" / "python"), "-c", code], cwd=tmp_path, env=clean_env(),
                         capture_output=True, text=True)
    assert run.returncode == 0 and run.stdout.startswith("ok"), run.stderr
