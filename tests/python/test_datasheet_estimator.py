"""The datasheet preset's matched estimator, end to end on a seed that exposed a failure.

Seed 114 of the datasheet preset (config/underwater.yaml, `--set sensors.preset=datasheet`)
has an outlier as its first DVL sample (+0.47, +0.47 m/s, flagged in SIM_NOISE_DVL). The
filter once initialised from the ranges with no DVL in its window: the 0.5 m/s velocity prior
could not reject that sample, the 0.01 m/s DVL then pinned the wrong velocity, and the gate
refused every good sample after it (2.4 m of drift until 40 range refusals reset it). Two
rules now stand against it (docs/models.md, "Initialisation"): the start waits for two
agreeing DVL samples, which keeps the outlier out, and behind it the reset after five DVL
refusals in a row (`max_consecutive_dvl_rejections`), which brought this seed back within a
second before the start rule existed.
"""
import pathlib
import subprocess

import numpy as np
import pytest

from kfloc_py.evaluation import evaluate
from kfloc_py.montecarlo import overrides


def _run(root, build_dir, tmp: pathlib.Path, sets):
    tmp.mkdir()
    scenario = overrides.derived_scenario(root / "config" / "underwater.yaml",
                                          ["sensors.preset=datasheet"] + sets, tmp)
    raw, est = tmp / "raw.lcmlog", tmp / "est.lcmlog"
    subprocess.run([str(build_dir / "bin" / "kfloc-batch-generate"), "--config", str(scenario), "--seed",
                    "114", "--duration", "12", "--out", str(raw), "--log-level", "warn"], check=True, timeout=120)
    p = subprocess.run([str(build_dir / "bin" / "kfloc-replay"), "--config", str(scenario), "--in", str(raw),
                        "--out", str(est), "--filter", "ekf"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    doc, series, _ = evaluate.evaluate_log(str(est), evaluate.Options(crlb=False))
    s = series[0]
    t, err = s.est.t[s.idx], np.linalg.norm(s.err, axis=1)
    return p.stderr, doc, t, err


def test_the_preset_selects_its_estimator_and_an_initial_dvl_outlier_is_kept_out(root, build_dir, tmp_path):
    log, doc, t, err = _run(root, build_dir, tmp_path / "rule", [])
    assert "tuned for sensor preset" not in log          # the matched section ran: no warning
    est = next(iter(doc["estimators"].values()))
    assert est["n_evaluated"] > 500       # every fused measurement of 12 s
    assert err[t > 2.0].max() < 0.3, err[t > 2.0].max()

    # The start's two agreeing samples alone keep the outlier out: no drift without the
    # reset rule either.
    log, _, t, err = _run(root, build_dir, tmp_path / "no-rule",
                          ["estimator_datasheet.max_consecutive_dvl_rejections=1000000"])
    assert err[t > 2.0].max() < 0.3, err[t > 2.0].max()


def test_a_section_tuned_for_another_preset_is_warned_about(root, build_dir, tmp_path):
    # The seed-table estimator on datasheet sensors: it runs, and says so naming both presets.
    log, _, _, _ = _run(root, build_dir, tmp_path / "other",
                        ["estimator_datasheet.tuned_for=some-other-preset"])
    assert "estimator section 'estimator' is tuned for sensor preset 'seed-table-3.6', but the " \
           "sensors use preset 'datasheet'" in log, log
