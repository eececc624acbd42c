"""scripts/evaluate on synthetic logs whose estimates have a known error model."""
import json
import os
import subprocess

import numpy as np
import pytest
from scipy import stats as sps

from kfloc_py.evaluation import evaluate, tum
from kfloc_py.logs import synthetic

SIGMA = (0.1, 0.2, 0.3)
OFFSET = (0.5, 0.0, 0.0)


@pytest.fixture(scope="module")
def log_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("eval") / "synthetic.lcmlog"
    extra = synthetic.combine_extras(
        # Two states without a truth (as the underwater sensor errors): left out of the full
        # NEES, which then uses the marginal covariance of the six vehicle states.
        synthetic.estimator_channels("ekf", "ekf", sigma=SIGMA, seed=11,
                                     extra_states=("dvl_error_u", "range_error")),
        synthetic.estimator_channels("biased", "ukf", sigma=(0.01, 0.01, 0.01), offset=OFFSET,
                                     cov_scale=1.0, seed=12, innovations_of=()))
    synthetic.write_sensor_log(path, duration=60.0, seed=5, extra=extra)
    return path


@pytest.fixture(scope="module")
def result(log_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("out")
    rc = evaluate.main([str(log_path), "--json", str(out / "e.json"), "--tum", str(out / "tum"),
                        "--report", str(out / "report")])
    assert rc == 0
    return json.loads((out / "e.json").read_text()), out


def test_json_schema_keys(result):
    doc, _ = result
    assert doc["schema"] == "kfloc.evaluation/1"
    log = doc["logs"][0]
    assert log["clock"] == "batch" and log["scenario"]["seed"] == 5
    for name in ("ekf", "biased"):
        r = log["estimators"][name]
        for key in ("rmse", "mean", "std", "max", "median", "min", "rmse_axis", "n", "anees", "anees_interval",
                    "anees_n_eff", "anees_interval_n_eff", "anees_full", "nis", "gating", "latency", "crlb",
                    "channel", "algorithm", "skip_s"):
            assert key in r, key
        assert r["rmse"] ** 2 == pytest.approx(r["mean"] ** 2 + r["std"] ** 2)
    assert log["crlb"]["rmse"] > 0


def test_statistics_recover_the_known_error_model(result):
    r = result[0]["logs"][0]["estimators"]["ekf"]
    n = r["n"]
    # Per-axis RMSE of N(0, sigma^2) errors: chi2(n) interval at 99.9% (seeded).
    for got, sig in zip(r["rmse_axis"], SIGMA):
        lo, hi = np.sqrt(sps.chi2.ppf([0.0005, 0.9995], n) / n) * sig
        assert lo <= got <= hi
    # Consistent covariance: ANEES in its 95% interval (independent epochs here).
    assert r["anees_interval"][0] <= r["anees"] <= r["anees_interval"][1]
    full = r["anees_full"]
    assert full["state_names"] == ["n", "e", "d", "u", "v", "w"] and full["dof"] == 6
    assert full["interval"][0] <= full["average"] <= full["interval"][1]
    # The offset estimator: error ~ 0.5 m north, so the norm statistics are that.
    b = result[0]["logs"][0]["estimators"]["biased"]
    assert b["mean"] == pytest.approx(0.5, abs=0.01)
    assert b["rmse_axis"][0] == pytest.approx(0.5, abs=0.01)
    assert b["anees"] > 100  # a 0.5 m bias under a 1 cm sigma is wildly inconsistent


def test_nis_and_gating_against_injected_outliers(result):
    r = result[0]["logs"][0]["estimators"]["ekf"]
    nis, g = r["nis"]["range1"], r["gating"]["range1"]
    assert nis["dof"] == 1
    assert nis["interval"][0] - 0.05 <= nis["average"] <= nis["interval"][1] + 0.05
    # The synthetic filter rejects every injected outlier (NIS 400 > gate 9) and the
    # good samples whose chi2(1) NIS exceeded 9 (expected rate 0.27%).
    assert g["outliers_seen"] > 0 and g["outliers_rejected"] == g["outliers_seen"] and g["outliers_fused"] == 0
    assert g["good_rejected_expected_rate"] == pytest.approx(sps.chi2.sf(9.0, 1))
    assert g["good_rejected"] <= 10
    assert g["unmatched_updates"] == 0


def test_latency_of_a_batch_log(result):
    e = result[0]["logs"][0]["estimators"]["ekf"]["latency"]["end_to_end"]
    assert e["p50"] == pytest.approx(0.002) and e["max"] == pytest.approx(0.002)  # published 2 ms late


def test_tum_export_reproduces_the_rmse(result):
    doc, out = result
    for name, r in doc["logs"][0]["estimators"].items():
        files = doc["logs"][0]["tum"][name]
        assert tum.ape_translation_rmse(files["truth"], files["estimate"]) == pytest.approx(r["rmse"], abs=1e-8)
        t1, _, _ = tum.read(files["truth"])
        t2, _, _ = tum.read(files["estimate"])
        assert np.array_equal(t1, t2)  # truth written at the estimate's own timestamps


def test_report_files(result):
    _, out = result
    md = (out / "report" / "report.md").read_text()
    for png in ("trajectory.png", "error_ekf.png", "nees_ekf.png", "nis_ekf.png", "innovations_ekf.png"):
        assert png in md
        assert (out / "report" / png).stat().st_size > 10000
    assert "thesis EKF" in md


def test_skip_leaves_out_the_first_seconds(log_path, tmp_path):
    assert evaluate.main([str(log_path), "--skip", "30", "--no-crlb", "--json", str(tmp_path / "s.json")]) == 0
    r = json.loads((tmp_path / "s.json").read_text())["logs"][0]["estimators"]["ekf"]
    assert r["t_start"] >= 30.0 and r["skip_s"] == 30.0
    assert r["n"] == pytest.approx(r["n_estimates"] / 2, abs=2)


def test_two_logs_are_combined(log_path, tmp_path):
    assert evaluate.main([str(log_path), str(log_path), "--no-crlb", "--json", str(tmp_path / "c.json")]) == 0
    doc = json.loads((tmp_path / "c.json").read_text())
    c = doc["combined"]["ekf"]
    assert c["runs"] == 2 and c["rmse_pooled"] == pytest.approx(doc["logs"][0]["estimators"]["ekf"]["rmse"])


def test_missing_log_and_log_without_truth(tmp_path):
    assert evaluate.main([str(tmp_path / "nope.lcmlog")]) == 2
    import lcm
    log = lcm.EventLog(str(tmp_path / "empty.lcmlog"), "w", overwrite=True)
    log.write_event(0, "GARBAGE", b"\x00" * 16)  # unknown type: counted, not fatal
    log.close()
    assert evaluate.main([str(tmp_path / "empty.lcmlog")]) == 2


def test_wrapper_script(log_path, root, tmp_path):
    env = dict(os.environ, KFLOC_BUILD=os.environ.get("KFLOC_BUILD", str(root / "build")))
    p = subprocess.run([str(root / "scripts" / "evaluate"), str(log_path), "--no-crlb"],
                       capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 0, p.stderr
    assert "E(error)" in p.stdout and "RMSE" in p.stdout
