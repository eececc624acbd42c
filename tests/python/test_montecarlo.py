"""scripts/montecarlo: interval arithmetic on numbers with known answers, scenario
overrides, and a short seeded run of the real pipeline (generate, replay, evaluate)."""
import json
import os
import subprocess

import numpy as np
import pytest
import yaml
from scipy import stats as sps

from kfloc_py.montecarlo import overrides, run_statistics as mcs
from kfloc_py.montecarlo import runner as mc


# --- interval arithmetic -----------------------------------------------------------

def test_t_interval_of_known_numbers():
    # 1..5: mean 3, sd sqrt(2.5); t(0.975, 4) = 2.7764451052 (tables)
    s = mcs.t_interval([1, 2, 3, 4, 5])
    half = 2.7764451052 * np.sqrt(2.5) / np.sqrt(5)
    assert s["n"] == 5 and s["mean"] == pytest.approx(3.0)
    assert s["sd"] == pytest.approx(np.sqrt(2.5))
    assert s["ci"] == pytest.approx([3 - half, 3 + half], abs=1e-9)
    # None / NaN are runs without the value; one value has no interval
    assert mcs.t_interval([2.0, None, float("nan")]) == {"n": 1, "mean": 2.0, "sd": None, "ci": [None, None]}
    assert mcs.t_interval([])["mean"] is None


def test_t_interval_covers_the_mean_95_percent_of_the_time():
    # 1500 experiments of 5 normal samples: coverage 0.95, binomial sd 0.0056, +-4 sd
    rng = np.random.default_rng(7)
    x = rng.normal(10.0, 2.0, size=(1500, 5))
    cover = np.mean([lo <= 10.0 <= hi for lo, hi in (mcs.t_interval(r)["ci"] for r in x)])
    assert abs(cover - 0.95) < 4 * np.sqrt(0.95 * 0.05 / 1500)


def test_paired_difference_removes_the_common_part():
    rng = np.random.default_rng(3)
    common = rng.normal(0.0, 1.0, 20)          # seed-to-seed variation shared by both
    a = [{"rmse": c + 0.1} for c in common]
    b = [{"rmse": c} for c in common]
    d = mcs.paired(a, b)["rmse"]
    assert d["mean"] == pytest.approx(0.1) and d["sd"] == pytest.approx(0.0, abs=1e-12)
    assert d["ci"] == pytest.approx([0.1, 0.1])
    # the separate intervals are wide, the paired one is not
    assert np.diff(mcs.t_interval([x["rmse"] for x in a])["ci"])[0] > 0.5


def test_pooled_chi2_average_uses_the_effective_epochs():
    runs = [{"n": 100, "average": 2.0, "n_eff": 10, "dof": 3},
            {"n": 300, "average": 4.0, "n_eff": 10, "dof": 3}]
    p = mcs.pooled_chi2_average(runs)
    assert p["average"] == pytest.approx((100 * 2 + 300 * 4) / 400)   # epoch-weighted
    assert p["run_mean"] == pytest.approx(3.0)                          # run-weighted
    # N_eff = 20: chi2(60) quantiles 40.4817, 83.2977 (tables) / 20
    assert p["interval_n_eff"] == pytest.approx([40.4817 / 20, 83.2977 / 20], abs=1e-4)
    # nominal: N = 400 epochs, chi2(1200)/400
    assert p["interval_nominal"] == pytest.approx(
        [sps.chi2.ppf(0.025, 1200) / 400, sps.chi2.ppf(0.975, 1200) / 400])
    assert p["inside_n_eff"] is True and p["epochs"] == 400


def test_epochwise_average_of_a_consistent_and_an_overconfident_filter():
    # 30 runs x 400 epochs of chi2(3): each epoch's run average is chi2(90)/30, inside
    # its 95 % interval with probability 0.95 (binomial sd over 400 epochs 0.011, +-4 sd)
    rng = np.random.default_rng(11)
    good = list(rng.chisquare(3, size=(30, 400)))
    e = mcs.epochwise_average(good, 3)
    assert e["runs_per_epoch"] == 30
    assert e["interval"] == pytest.approx([sps.chi2.ppf(0.025, 90) / 30, sps.chi2.ppf(0.975, 90) / 30])
    assert abs(e["fraction_inside"] - 0.95) < 4 * np.sqrt(0.95 * 0.05 / 400)
    assert e["time_average"] == pytest.approx(3.0, abs=4 * np.sqrt(6 / 12000))
    # covariance too small by 2: NEES x 2 (run average about 6 +- 0.9), nearly every epoch above
    bad = [2.0 * g for g in good]
    assert mcs.epochwise_average(bad, 3)["fraction_above"] > 0.9
    # runs missing epochs: the average is over the runs that have them
    holes = [g.copy() for g in good]
    holes[0][:10] = np.nan
    assert mcs.epochwise_average(holes, 3)["average"][0] == pytest.approx(np.mean([g[0] for g in good[1:]]))


def test_sample_on_grid_takes_the_latest_value_not_too_old():
    t = np.array([0.0, 0.4, 1.0, 3.5])
    v = np.array([1.0, 2.0, 3.0, 4.0])
    out = mcs.sample_on_grid(t, v, np.array([-0.1, 0.5, 1.0, 2.5, 3.6]), max_age=1.0)
    assert np.isnan(out[0]) and out[1] == 2.0 and out[2] == 3.0 and np.isnan(out[3]) and out[4] == 4.0


def test_flatten_keeps_statistics_and_leaves_out_intervals_and_metadata():
    f = mcs.flatten({"rmse": 0.1, "rmse_axis": [1, 2, 3], "anees_interval": [2.9, 3.1], "skip_s": 0.0,
                     "nis": {"depth": {"average": 1.0, "dof": 1, "fused": 7}}, "filter": "ekf",
                     "ok": True, "thesis": {"rmse": 0.18}, "good_rejected_rate_ci": [0, 1]})
    assert f == {"rmse": 0.1, "rmse_axis[0]": 1.0, "rmse_axis[1]": 2.0, "rmse_axis[2]": 3.0,
                 "nis.depth.average": 1.0, "nis.depth.fused": 7.0}


# --- scenario overrides ------------------------------------------------------------

def test_set_parses_yaml_values_and_creates_missing_mappings(tmp_path, root):
    assert overrides.parse_set("sensors.outliers=false") == (["sensors", "outliers"], False)
    assert overrides.parse_set("estimator.process.acceleration_noise=[0.1, 0.1, 0.1]")[1] == [0.1, 0.1, 0.1]
    for bad in ("sensors.outliers", "=1", "a..b=1"):
        with pytest.raises(ValueError, match="KEY=VALUE"):
            overrides.parse_set(bad)
    out = overrides.derived_scenario(root / "config" / "underwater.yaml",
                                     ["sensors.outliers=false", "sensors.range3.dropout_probability=0.1",
                                      "estimator.process.acceleration_noise=[0.05, 0.05, 0.05]"], tmp_path)
    doc = yaml.safe_load(out.read_text())
    assert doc["sensors"]["outliers"] is False and doc["sensors"]["correlated"] is True
    assert doc["sensors"]["range3"] == {"dropout_probability": 0.1}
    assert doc["estimator"]["process"]["acceleration_noise"] == [0.05, 0.05, 0.05]
    assert (tmp_path / "presets" / "seed-table-3.6.yaml").is_file()   # found as the drivers look
    with pytest.raises(ValueError, match="sensors.outliers is not a mapping"):
        overrides.derived_scenario(root / "config" / "underwater.yaml", ["sensors.outliers.x=1"], tmp_path / "x")


def test_unset_removes_a_key_and_a_missing_key_is_an_error(tmp_path, root):
    assert overrides.unset("estimator.sensors.usbl") == "-estimator.sensors.usbl"
    assert overrides.as_arguments(["a.b=1", "-c.d"]) == "--set a.b=1 --unset c.d"
    for bad in ("", "a..b", "a=1"):
        with pytest.raises(ValueError, match="dotted KEY"):
            overrides.unset(bad)
    out = overrides.derived_scenario(root / "config" / "underwater.yaml",
                                     ["-estimator.sensors.usbl", "-estimator.sensors.range2"], tmp_path)
    sensors = yaml.safe_load(out.read_text())["estimator"]["sensors"]
    assert "usbl" not in sensors and "range2" not in sensors and "range1" in sensors
    with pytest.raises(ValueError, match="estimator.sensors.sonar: the scenario has no such key"):
        overrides.derived_scenario(root / "config" / "underwater.yaml", ["-estimator.sensors.sonar"],
                                   tmp_path / "x")


# --- the real pipeline -------------------------------------------------------------

def _montecarlo(root, build_dir, tmp_path, *args):
    env = dict(os.environ, KFLOC_BUILD=str(build_dir), TMPDIR=str(tmp_path))
    return subprocess.run([str(root / "scripts" / "montecarlo"), *args], env=env, cwd=root,
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=300)


def test_short_seeded_run_writes_every_number(root, build_dir, tmp_path):
    out = tmp_path / "mc.json"
    p = _montecarlo(root, build_dir, tmp_path, "config/underwater.yaml", "--runs", "3", "--duration", "30",
                    "--seed0", "5", "--jobs", "2", "--json", str(out))
    assert p.returncode == 0, p.stderr
    assert "RMSE" in p.stdout and "NEES pos" in p.stdout
    doc = json.loads(out.read_text())
    assert doc["schema"] == "kfloc.montecarlo/1" and doc["runs_ok"] == 3 and doc["seeds"] == [5, 6, 7]
    assert doc["failed"] == [] and not list(tmp_path.glob("kfloc-montecarlo-*"))   # temp logs deleted
    assert len(doc["estimators"]) == 2 and len(doc["paired"]) == 1
    for name, e in doc["estimators"].items():
        st = e["statistics"]
        for key in ("rmse", "mean", "std", "max", "median", "min", "rmse_axis[2]", "anees", "crlb.ratio"):
            assert st[key]["n"] == 3 and st[key]["ci"][0] <= st[key]["mean"] <= st[key]["ci"][1], key
        # the summary is the t-interval of the per-run values it lists
        per_run = [r["estimators"][name]["rmse"] for r in doc["per_run"]]
        ref = mcs.t_interval(per_run)
        assert st["rmse"]["mean"] == pytest.approx(ref["mean"]) and st["rmse"]["ci"] == pytest.approx(ref["ci"])
        assert st["rmse"]["mean"] < 0.5                                   # no divergence
        for key in ("average", "interval_n_eff", "interval_nominal", "run_ci", "n_eff"):
            assert e["nees"][key] is not None, key
        assert e["nees_epochwise"]["runs_per_epoch"] == 3
        assert {"depth", "dvl", "range1", "range2", "range3", "range4"} <= set(e["nis"])
        assert e["gating"]["range1"]["good_seen"] > 0
        assert e["crlb"]["ratio"]["mean"] > 0.5                           # RMSE above the bound (noise)
    pair = next(iter(doc["paired"].values()))
    assert {"rmse", "anees", "max"} <= set(pair)


def test_set_switches_the_outliers_off(root, build_dir, tmp_path):
    out = tmp_path / "clean.json"
    p = _montecarlo(root, build_dir, tmp_path, "config/underwater.yaml", "--runs", "2", "--duration", "10",
                    "--set", "sensors.outliers=false", "--json", str(out), "--no-progress")
    assert p.returncode == 0, p.stderr
    doc = json.loads(out.read_text())
    assert doc["overrides"] == ["sensors.outliers=false"]
    for e in doc["estimators"].values():
        assert all(g["outliers_injected"] == 0 for g in e["gating"].values())


def test_bad_input_is_a_clear_error(root, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(root)
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    assert mc.main(["no/such.yaml", "--runs", "1"]) == 2
    assert "no such file" in capsys.readouterr().err
    assert mc.main(["config/underwater.yaml", "--runs", "1", "--set", "oops"]) == 2
    assert "KEY=VALUE" in capsys.readouterr().err
    assert not list(tmp_path.glob("kfloc-montecarlo-*"))
    with pytest.raises(SystemExit):
        mc.main(["config/underwater.yaml", "--runs", "0"])
