"""Statistics over Monte Carlo runs (scripts/montecarlo; docs/results.md says how to read them).

Every run m = 1..M is one independent seed, so any per-run statistic x_m (RMSE, mean,
max, ANEES, ...) is one independent sample of its distribution over seeds:

- mean over runs, sample sd (ddof 1), and the 95 % Student-t interval of the mean,
  x_bar +- t(0.975, M-1) s / sqrt(M);
- paired difference of two estimators on the same seeds, d_m = a_m - b_m, with the same
  t-interval (the seed-to-seed variation of the scenario cancels, so it is much tighter
  than the two separate intervals).

NEES / NIS over runs (Bar-Shalom, Li, Kirubarajan 2001, 5.4.2). Under consistency
NEES_{m,k} ~ chi2(n) at every epoch k of every run m:

- per epoch, the average over the M runs is chi2(M n)/M - independent runs, so this
  is exact; the fraction of epochs whose run average lies in its 95 % interval is the
  classical Monte Carlo test (it should be about 0.95);
- the time-and-run average (all epochs of all runs pooled) would be chi2(n N)/N with
  N = sum_m N_m only if every epoch were independent. Epochs of one run are strongly
  autocorrelated, so the acceptance interval used is chi2(n N_eff)/N_eff with
  N_eff = sum_m N_eff,m (each run's effective sample size; runs add because they are
  independent). The nominal chi2(n N)/N interval is reported too, marked as such.
- independently of any chi-square assumption, the per-run ANEES values are M
  independent samples: their t-interval is a confidence interval of the filter's
  expected ANEES, to be compared with n.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import stats as sps

from ..common import stats

# Leaves of an evaluation result that are not statistics of the run (metadata,
# per-run intervals, the thesis' constants): not aggregated.
_SKIP_KEYS = {"t_start", "t_end", "skip_s", "anees_dof", "thesis", "dof", "gate", "state_names",
              "accel_psd", "p0_position", "p0_velocity"}


def t_interval(x, level: float = 0.95) -> dict:
    """Mean, sample sd and Student-t confidence interval of the mean of independent x."""
    x = np.asarray([v for v in x if v is not None and np.isfinite(v)], dtype=float)
    n = len(x)
    if n == 0:
        return {"n": 0, "mean": None, "sd": None, "ci": [None, None]}
    mean = float(np.mean(x))
    if n == 1:
        return {"n": 1, "mean": mean, "sd": None, "ci": [None, None]}
    sd = float(np.std(x, ddof=1))
    half = float(sps.t.ppf(0.5 + level / 2, n - 1) * sd / math.sqrt(n))
    return {"n": n, "mean": mean, "sd": sd, "ci": [mean - half, mean + half]}


def flatten(d: dict, prefix: str = "") -> dict:
    """Numeric leaves of a nested evaluation result as {"a.b": x, "rmse_axis[0]": x}."""
    out = {}
    for k, v in d.items():
        if k in _SKIP_KEYS or "interval" in k or k.endswith("_ci"):
            continue
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flatten(v, key + "."))
        elif isinstance(v, (list, tuple)):
            if all(_is_number(e) for e in v):
                for i, e in enumerate(v):
                    out[f"{key}[{i}]"] = float(e)
        elif _is_number(v):
            out[key] = float(v)
    return out


def _is_number(v) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))


def aggregate(per_run: list, level: float = 0.95) -> dict:
    """key -> t_interval over the runs that have the key (per_run: list of flat dicts)."""
    keys = sorted({k for r in per_run for k in r})
    return {k: t_interval([r.get(k) for r in per_run], level) for k in keys}


def paired(per_run_a: list, per_run_b: list, level: float = 0.95) -> dict:
    """key -> t_interval of a - b over the runs where both have the key (same seeds, in order)."""
    keys = sorted(set().union(*per_run_a) & set().union(*per_run_b)) if per_run_a and per_run_b else []
    out = {}
    for k in keys:
        d = [a[k] - b[k] for a, b in zip(per_run_a, per_run_b)
             if a.get(k) is not None and b.get(k) is not None]
        out[k] = t_interval(d, level)
    return out


def pooled_chi2_average(runs: list, alpha: float = 0.05) -> dict:
    """Time-and-run average of chi-square values over independent runs.

    runs: per run {"n": epochs, "average": time average, "n_eff": effective epochs,
    "dof": degrees of freedom}. Returns the pooled average sum(n a)/sum(n), its nominal
    chi2(dof N)/N interval (all epochs independent: too narrow), the chi2(dof N_eff)/N_eff
    acceptance interval (runs independent, autocorrelation within a run) and the
    t-interval of the per-run averages."""
    rs = [r for r in runs if r and r.get("n") and r.get("average") is not None]
    if not rs:
        return {"runs": 0, "average": None}
    n = np.array([r["n"] for r in rs], dtype=float)
    a = np.array([r["average"] for r in rs], dtype=float)
    n_eff = np.array([r.get("n_eff") or r["n"] for r in rs], dtype=float)
    dof = float(np.average([r["dof"] for r in rs], weights=n))
    N, N_eff = float(n.sum()), float(n_eff.sum())
    avg = float(np.sum(n * a) / N)
    per_run = t_interval(a, 1 - alpha)
    return {"runs": len(rs), "dof": dof, "epochs": int(N), "n_eff": N_eff,
            "average": avg, "normalized": avg / dof,
            "interval_n_eff": chi2_interval_real(N_eff, dof, alpha),
            "interval_nominal": stats.chi2_average_interval(int(N), dof, alpha),
            "inside_n_eff": bool(_inside(avg, chi2_interval_real(N_eff, dof, alpha))),
            "run_mean": per_run["mean"], "run_sd": per_run["sd"], "run_ci": per_run["ci"],
            "run_min": float(a.min()), "run_max": float(a.max())}


def chi2_interval_real(n: float, dof: float, alpha: float = 0.05):
    """chi2(dof n)/n's interval for a real-valued (effective) n."""
    if n <= 0:
        return [None, None]
    return [float(sps.chi2.ppf(alpha / 2, dof * n) / n), float(sps.chi2.ppf(1 - alpha / 2, dof * n) / n)]


def _inside(x, iv) -> bool:
    return iv[0] is not None and iv[0] <= x <= iv[1]


def epochwise_average(grid_values: list, dof: int, alpha: float = 0.05) -> dict:
    """Per-epoch average over runs of values sampled on a common time grid.

    grid_values: per run an array (same length, NaN where a run has no value). At epoch j
    with M_j runs the average is chi2(M_j dof)/M_j under consistency; returned: the
    per-epoch averages (for plots), M_j, the interval for the most common M and the
    fraction of epochs inside their own interval."""
    if not grid_values:
        return {"epochs": 0}
    L = min(len(g) for g in grid_values)
    V = np.vstack([np.asarray(g[:L], dtype=float) for g in grid_values])
    M = np.sum(np.isfinite(V), axis=0)
    ok = M > 0
    avg = np.full(L, np.nan)
    avg[ok] = np.nansum(V[:, ok], axis=0) / M[ok]
    lo = np.full(L, np.nan)
    hi = np.full(L, np.nan)
    lo[ok] = sps.chi2.ppf(alpha / 2, M[ok] * dof) / M[ok]
    hi[ok] = sps.chi2.ppf(1 - alpha / 2, M[ok] * dof) / M[ok]
    inside = (avg >= lo) & (avg <= hi)
    m_typ = int(np.bincount(M[ok]).argmax()) if ok.any() else 0
    return {"epochs": int(ok.sum()), "runs_per_epoch": m_typ, "dof": dof,
            "interval": stats.chi2_average_interval(m_typ, dof, alpha) if m_typ else [None, None],
            "fraction_inside": float(np.mean(inside[ok])) if ok.any() else None,
            "fraction_above": float(np.mean(avg[ok] > hi[ok])) if ok.any() else None,
            "time_average": float(np.mean(avg[ok])) if ok.any() else None,
            "average": avg, "lower": lo, "upper": hi}


def sample_on_grid(t: np.ndarray, values: np.ndarray, grid: np.ndarray, max_age: float) -> np.ndarray:
    """values at the latest t <= each grid time, NaN when none is at most max_age old."""
    k = np.searchsorted(t, grid, side="right") - 1
    out = np.full(len(grid), np.nan)
    ok = k >= 0
    kk = np.clip(k, 0, max(len(t) - 1, 0))
    if len(t):
        ok &= (grid - t[kk]) <= max_age
        out[ok] = values[kk[ok]]
    return out
