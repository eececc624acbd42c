"""scripts/montecarlo compare: the paired difference of two Monte Carlo files by seed."""
import json
import subprocess

import pytest
from scipy import stats as sps

from kfloc_py.montecarlo import compare


def _doc(rmse_by_seed):
    return {"per_run": [{"seed": s, "estimators": {"EKF": {"rmse": r, "mean": r * 0.9, "max": 3 * r,
                                                           "anees": 3.0}}}
                        for s, r in rmse_by_seed.items()]}


def test_differences_are_paired_by_seed_and_their_interval_is_students():
    base = _doc({1: 0.030, 2: 0.040, 3: 0.050, 4: 0.036})
    # The candidate is 0.002 better on every seed but one, listed in another order, and has a
    # seed the baseline lacks: only the four common seeds pair, seed by seed.
    cand = _doc({4: 0.034, 3: 0.048, 2: 0.038, 1: 0.029, 9: 0.001})
    r = compare.paired_by_seed(base, cand, "EKF")
    assert r["seeds"] == [1, 2, 3, 4]
    d = r["statistics"]["rmse"]
    diffs = [0.001, 0.002, 0.002, 0.002]
    mean = sum(diffs) / 4
    sd = (sum((x - mean) ** 2 for x in diffs) / 3) ** 0.5
    half = sps.t.ppf(0.975, 3) * sd / 2
    assert d["difference"]["mean"] == pytest.approx(mean)
    assert d["difference"]["ci"] == pytest.approx([mean - half, mean + half])
    assert d["relative"] == pytest.approx(mean / 0.039)
    assert r["statistics"]["anees"]["difference"]["mean"] == pytest.approx(0.0)


def test_the_command_prints_the_table_and_fails_without_common_seeds(tmp_path, root):
    a, b, c = tmp_path / "a.json", tmp_path / "b.json", tmp_path / "c.json"
    a.write_text(json.dumps(_doc({1: 0.03, 2: 0.04})))
    b.write_text(json.dumps(_doc({1: 0.02, 2: 0.03})))
    c.write_text(json.dumps(_doc({7: 0.02})))
    tool = str(root / "scripts" / "montecarlo")
    out = subprocess.run([tool, "compare", str(a), str(b), "--json", str(tmp_path / "r.json")],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "| rmse | 0.0350 | 0.0250 | +0.0100" in out.stdout
    assert json.loads((tmp_path / "r.json").read_text())["seeds"] == [1, 2]
    bad = subprocess.run([tool, "compare", str(a), str(c)], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 1 and "no seed" in bad.stderr
