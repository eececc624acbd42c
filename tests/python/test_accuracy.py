"""Seeded end-to-end accuracy: four underwater runs of 120 s through kfloc-batch-generate and
kfloc-replay (EKF and UKF), evaluated like scripts/evaluate. Their mean RMSE and mean
position ANEES must lie where a correct pipeline puts them, and the gates must reject good
data at their designed rate, no more and no less.

The bands come from the spread over 30 other seeds (201..230), measured with
    scripts/montecarlo config/underwater.yaml --runs 30 --duration 120 --seed0 201 --no-crlb
(main at the commit that added this test): per run, RMSE 0.0437 m (sd 0.0037) and position
ANEES 2.78 (sd 0.29), the same for both filters. Re-measured with the same command when the
estimator's process noise became the turn term (2026-12-15): RMSE 0.0341 m (sd 0.0041),
ANEES 3.07 (sd 0.43), both filters. The mean of K = 4 independent runs has sd
sd / sqrt(K); the band is 4 of those either side, so a correct pipeline lands outside it with
probability about 6e-5 (normal approximation). A bug of the size of a DVL that measures world
velocity (RMSE +30 %, NEES x1.7 in the issue's Monte Carlo) lands far outside.
"""
import json
import math
import os
import subprocess

import pytest

from kfloc_py.common import stats

RUNS = 4
REFERENCE = {"rmse": (0.0341, 0.0041), "anees": (3.07, 0.43)}
SIGMAS = 4.0


@pytest.fixture(scope="module")
def montecarlo(root, build_dir, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("accuracy")
    out = tmp / "mc.json"
    env = dict(os.environ, KFLOC_BUILD=str(build_dir), TMPDIR=str(tmp))
    p = subprocess.run([str(root / "scripts" / "montecarlo"), "config/underwater.yaml",
                        "--runs", str(RUNS), "--duration", "120", "--seed0", "1", "--jobs", "2",
                        "--no-crlb", "--no-progress", "--json", str(out)],
                       env=env, cwd=root, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-3000:]
    doc = json.loads(out.read_text())
    assert doc["runs_ok"] == RUNS and doc["failed"] == []
    return doc


@pytest.mark.parametrize("estimator", ["EKF", "UKF"])
@pytest.mark.parametrize("statistic", ["rmse", "anees"])
def test_mean_over_seeds_lies_in_the_monte_carlo_band(montecarlo, estimator, statistic):
    values = [run["estimators"][estimator][statistic] for run in montecarlo["per_run"]]
    mean = sum(values) / len(values)
    centre, sd = REFERENCE[statistic]
    half = SIGMAS * sd / math.sqrt(RUNS)
    assert centre - half <= mean <= centre + half, (statistic, values)


@pytest.mark.parametrize("estimator", ["EKF", "UKF"])
def test_gates_reject_good_data_at_the_designed_rate(montecarlo, estimator):
    # Pooled over the six sensors (every gate has the same probability): a two-sided exact
    # binomial acceptance region at alpha = 1e-4 around the designed rate. A gate that is too
    # loose rejects almost nothing, one too tight several times the rate; both fail.
    gating = montecarlo["estimators"][estimator]["gating"]
    seen = sum(g["good_seen"] for g in gating.values())
    rejected = sum(g["good_rejected"] for g in gating.values())
    rates = {round(g["good_rejected_expected_rate"], 12) for g in gating.values()}
    assert len(rates) == 1 and seen > 20000, gating
    lo, hi = stats.rate_acceptance(rates.pop(), seen, 1e-4)
    assert lo > 0.0 and lo <= rejected / seen <= hi, (rejected, seen, lo, hi)


@pytest.mark.parametrize("estimator", ["EKF", "UKF"])
def test_the_gates_reject_most_injected_range_outliers(montecarlo, estimator):
    # Range outliers are multipath, 0.5 m plus an exponential of mean 2 m, under a 0.1 m sigma: 0.999 of them fail the gate over the
    # 30 reference seeds (2922 of 2926). With a few hundred here, at least 97 % must.
    gating = montecarlo["estimators"][estimator]["gating"]
    seen = sum(gating[f"range{i}"]["outliers_seen"] for i in range(1, 5))
    rejected = sum(gating[f"range{i}"]["outliers_rejected"] for i in range(1, 5))
    assert seen > 100 and rejected >= 0.97 * seen, (rejected, seen)
