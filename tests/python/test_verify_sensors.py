"""scripts/verify-sensors on synthetic logs written with known parameters: it passes
on a correct generator and fails (non-zero exit, naming the parameter) when the
scenario claims something the data does not have."""
import copy
import json
import os
import subprocess

import lcm
import pytest

from kfloc_py.logs import synthetic
from kfloc_py.sensors import verify

DURATION = 120.0  # ~1200 range samples, ~6000 depth samples: seconds to write and check


def _write(path, sensors=None, designed=None, seed=21):
    synthetic.write_sensor_log(path, duration=DURATION, seed=seed, sensors=sensors, designed=designed)
    return path


@pytest.fixture(scope="module")
def good_log(tmp_path_factory):
    return _write(tmp_path_factory.mktemp("vs") / "good.lcmlog")


def _failed(json_path):
    doc = json.loads(json_path.read_text())
    return doc, {(c["sensor"], c["parameter"]) for c in doc["checks"] if c["passed"] is False}


def test_correct_generator_passes(good_log, tmp_path):
    # Seeded; the family-wise false-failure probability is alpha = 0.01 (Bonferroni).
    assert verify.main([str(good_log), "--json", str(tmp_path / "v.json")]) == 0
    doc, failed = _failed(tmp_path / "v.json")
    assert doc["schema"] == "kfloc.verify-sensors/1" and doc["passed"] and not failed
    params = {(c["sensor"], c["parameter"]) for c in doc["checks"]}
    for p in [("range1", "period mean"), ("range1", "jitter sigma"), ("range1", "gaussian sigma range1"),
              ("range1", "outlier rate"), ("range1", "t_gap range1"), ("range1", "correlated sigma range1"),
              ("range1", "latency"), ("range1", "dropout rate"), ("dvl", "gaussian cov u,v"),
              ("joint", "eq22 cov range1,depth"), ("depth", "clean vs truth RMS")]:
        assert p in params, p
    jc = doc["joint_covariance"]
    assert jc["sensors"] == ["range1", "range2", "range3", "range4", "depth"]
    assert jc["designed_white"][4][4] == pytest.approx(0.04) and jc["pairs"] > 900
    assert doc["alpha_per_check"] == pytest.approx(0.01 / doc["n_statistical"])


def test_wrong_sigma_fails(tmp_path):
    real = synthetic.default_sensors()
    real["range2"]["noise"]["covariance"] = [[0.12 ** 2]]  # generator 20 % noisier than designed
    path = _write(tmp_path / "sigma.lcmlog", sensors=real, designed=synthetic.default_sensors())
    assert verify.main([str(path), "--json", str(tmp_path / "v.json")]) == 1
    doc, failed = _failed(tmp_path / "v.json")
    assert not doc["passed"]
    assert ("range2", "gaussian sigma range2") in failed
    assert ("joint", "eq22 cov range2,range2") in failed
    assert all(s in ("range2", "joint") for s, _ in failed), failed


def test_wrong_timing_outliers_and_t_gap_fail(tmp_path):
    real = synthetic.default_sensors()
    real["depth"]["jitter_sigma"] = 0.001        # twice the designed jitter
    real["range3"]["outliers"]["probability"] = 0.06
    real["range4"]["correlated"]["t_gap"] = 2.0
    real["dvl"]["period"] = 0.25
    path = _write(tmp_path / "timing.lcmlog", sensors=real, designed=synthetic.default_sensors())
    assert verify.main([str(path), "--json", str(tmp_path / "v.json")]) == 1
    _, failed = _failed(tmp_path / "v.json")
    for p in [("depth", "jitter sigma"), ("range3", "outlier rate"), ("range4", "t_gap range4"),
              ("dvl", "period mean")]:
        assert p in failed, (p, failed)


def _unit_design():
    """The DVL designed as a fleet (bias.constant_sigma, scale_factor_sigma): each run's unit
    is one draw, which the verifier tests against the designed distribution."""
    designed = synthetic.default_sensors()
    designed["dvl"]["bias"] = {"constant": [0.0, 0.0, 0.0], "constant_sigma": [0.002, 0.002, 0.002]}
    designed["dvl"]["scale_factor"] = 0.0
    designed["dvl"]["scale_factor_sigma"] = 0.003
    return designed


def test_a_drawn_unit_is_checked_against_its_distribution(tmp_path):
    # This run's unit: 0.9, -1.6 and 0.3 sigma from the designed mean, scale 1.5 sigma.
    real = synthetic.default_sensors()
    real["dvl"]["bias"] = {"constant": [0.0018, -0.0032, 0.0006]}
    real["dvl"]["scale_factor"] = 0.0045
    path = _write(tmp_path / "unit.lcmlog", sensors=real, designed=_unit_design())
    assert verify.main([str(path), "--json", str(tmp_path / "v.json")]) == 0
    doc, failed = _failed(tmp_path / "v.json")
    assert doc["passed"] and not failed
    checks = {(c["sensor"], c["parameter"]): c for c in doc["checks"]}
    assert checks[("dvl", "bias v draw")]["measured"] == pytest.approx(-0.0032)
    assert checks[("dvl", "bias u constant over the run")]["passed"] is True
    assert checks[("dvl", "scale factor draw")]["measured"] == pytest.approx(0.0045, abs=3e-4)


def test_a_unit_outside_its_distribution_fails(tmp_path):
    # 10 sigma out on v and on the scale factor: not a unit of this fleet.
    real = synthetic.default_sensors()
    real["dvl"]["bias"] = {"constant": [0.0, 0.02, 0.0]}
    real["dvl"]["scale_factor"] = 0.03
    path = _write(tmp_path / "far.lcmlog", sensors=real, designed=_unit_design())
    assert verify.main([str(path), "--json", str(tmp_path / "v.json")]) == 1
    _, failed = _failed(tmp_path / "v.json")
    assert failed == {("dvl", "bias v draw"), ("dvl", "scale factor draw")}, failed


def test_log_without_scenario_is_an_input_error(tmp_path):
    log = lcm.EventLog(str(tmp_path / "bare.lcmlog"), "w", overwrite=True)
    log.close()
    assert verify.main([str(tmp_path / "bare.lcmlog")]) == 2
    assert verify.main([str(tmp_path / "missing.lcmlog")]) == 2


def test_designed_sensor_missing_from_the_log_fails(tmp_path):
    sensors = synthetic.default_sensors()
    designed = copy.deepcopy(sensors)
    del sensors["range4"]
    path = _write(tmp_path / "missing.lcmlog", sensors=sensors, designed=designed)
    assert verify.main([str(path), "--json", str(tmp_path / "v.json")]) == 1
    assert json.loads((tmp_path / "v.json").read_text())["designed_but_absent"] == ["range4"]


def test_wrapper_script_exit_codes(good_log, root, tmp_path):
    env = dict(os.environ, KFLOC_BUILD=os.environ.get("KFLOC_BUILD", str(root / "build")))
    p = subprocess.run([str(root / "scripts" / "verify-sensors"), str(good_log)],
                       capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "PASS" in p.stdout.splitlines()[-1]


def test_transport_loss_is_told_apart_from_designed_dropouts(good_log, tmp_path):
    """Packets the logger missed (SENSOR_* and SIM_NOISE_* both absent) fail a transport
    loss check of their own; the designed dropouts (annotated) still pass."""
    lossy = tmp_path / "lossy.lcmlog"
    src, dst = lcm.EventLog(str(good_log), "r"), lcm.EventLog(str(lossy), "w", overwrite=True)
    dropped = 0
    for e in src:
        if e.channel in ("SENSOR_RANGE3", "SIM_NOISE_RANGE3") and e.data:
            seq = int.from_bytes(e.data[16:24], "big", signed=True)
            if seq % 50 == 7:  # 2 % of range3, each message pair lost in transport
                dropped += e.channel == "SENSOR_RANGE3"
                continue
        dst.write_event(e.timestamp, e.channel, e.data)
    dst.close()
    assert dropped > 15
    assert verify.main([str(lossy), "--json", str(tmp_path / "v.json")]) == 1
    doc, failed = _failed(tmp_path / "v.json")
    assert failed == {("range3", "transport loss")}, failed
    check = next(c for c in doc["checks"] if (c["sensor"], c["parameter"]) == ("range3", "transport loss"))
    assert check["measured"] * check["n"] == pytest.approx(dropped)


@pytest.mark.parametrize("preset", ["seed-table-3.6", "datasheet"])
def test_every_underwater_driver_passes_on_real_generator_output(build_dir, root, tmp_path, preset):
    # The checks above test the verifier; this one tests the generator: a kfloc-batch-generate
    # log of the shipped scenario (the drivers' own code, seeded) passes every statistical
    # check, and every designed sensor is in it with its noise, timing and outlier checks.
    scenario = tmp_path / "underwater.yaml"
    text = (root / "config" / "underwater.yaml").read_text()
    assert "  preset: seed-table-3.6" in text
    scenario.write_text(text.replace("  preset: seed-table-3.6", f"  preset: {preset}", 1))
    os.symlink(root / "config" / "presets", tmp_path / "presets")
    log = tmp_path / "batch.lcmlog"
    subprocess.run([str(build_dir / "bin" / "kfloc-batch-generate"), "--config", str(scenario),
                    "--duration", str(DURATION), "--seed", "3", "--out", str(log)],
                   check=True, capture_output=True)
    assert verify.main([str(log), "--json", str(tmp_path / "v.json")]) == 0
    doc, failed = _failed(tmp_path / "v.json")
    assert doc["passed"] and not failed and not doc["designed_but_absent"]
    checked = {c["sensor"] for c in doc["checks"] if c["passed"] is True}
    assert {"dvl", "ahrs", "depth", "range1", "range2", "range3", "range4", "usbl"} <= checked, checked


def test_the_drawn_dvl_unit_is_logged_and_is_what_sim_noise_carries(build_dir, root, tmp_path):
    # The datasheet DVL draws its unit per run: the generator says which at start (info), the
    # same seed draws the same unit, another seed another, and SIM_NOISE_DVL's bias is it.
    import re
    import numpy as np
    from kfloc_py.logs import reader
    scenario = tmp_path / "underwater.yaml"
    scenario.write_text((root / "config" / "underwater.yaml").read_text()
                        .replace("  preset: seed-table-3.6", "  preset: datasheet", 1))
    os.symlink(root / "config" / "presets", tmp_path / "presets")

    def draw(seed, name):
        log = tmp_path / name
        p = subprocess.run([str(build_dir / "bin" / "kfloc-batch-generate"), "--config", str(scenario),
                            "--duration", "3", "--seed", str(seed), "--out", str(log)],
                           check=True, capture_output=True, text=True)
        m = re.search(r"dvl: seed (\d+) drew its unit: constant bias \[([^\]]*)\].*scale factor (\S+)",
                      p.stdout + p.stderr)
        assert m and int(m.group(1)) == seed, p.stdout + p.stderr
        bias = np.array([float(x) for x in m.group(2).split(",")])
        noise = [n for n in reader.read_log(str(log)).channel("SIM_NOISE_DVL").messages if n.status == 0]
        assert noise and all(np.allclose(n.bias, bias, rtol=1e-5, atol=0) for n in noise)
        return bias, float(m.group(3))

    a, b, c = draw(3, "a.lcm"), draw(3, "b.lcm"), draw(4, "c.lcm")
    assert np.array_equal(a[0], b[0]) and a[1] == b[1]
    assert not np.allclose(a[0], c[0]) and a[1] != c[1]
    assert np.all(np.abs(a[0]) < 5 * 0.002) and abs(a[1]) < 5 * 0.003   # N(0, 0.002^2), N(0, 0.003^2)
