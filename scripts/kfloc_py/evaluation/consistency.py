"""Filter consistency: NEES of the estimation error and NIS of the innovations
(Bar-Shalom, Li, Kirubarajan, "Estimation with Applications to Tracking and
Navigation", 2001, sections 5.4.2 and 5.4.3).

A consistent filter has NEES_k = e_k' P_k^-1 e_k ~ chi2(n) and NIS_k ~ chi2(nz). The
time average of N of them lies in chi2(N n)/N's 95% interval - if the epochs were
independent. Epochs of one run are not (consecutive errors are strongly
correlated), so the summary also gives the interval for the effective sample size
N_eff of the series: the nominal interval is far too narrow for a single run and
only means what it says for an average over independent Monte Carlo runs.
"""
from __future__ import annotations

import numpy as np
from scipy import stats as sps

from ..common import stats


def nees(err: np.ndarray, cov: np.ndarray):
    """e' P^-1 e per epoch, NaN where P is not positive definite or e, P not finite."""
    err = np.asarray(err, dtype=float)
    cov = np.asarray(cov, dtype=float)
    out = np.full(len(err), np.nan)
    if len(err) == 0:
        return out
    good = np.all(np.isfinite(cov), axis=(1, 2)) & np.all(np.isfinite(err), axis=1)
    ok = good.copy()
    L = np.zeros_like(cov)
    try:  # all epochs at once; one P that is not positive definite fails it, then one by one
        L[good] = np.linalg.cholesky(cov[good])
    except np.linalg.LinAlgError:
        for k in np.flatnonzero(good):
            try:
                L[k] = np.linalg.cholesky(cov[k])
            except np.linalg.LinAlgError:
                ok[k] = False
    y = np.linalg.solve(L[ok], err[ok][..., None])[..., 0]
    out[ok] = np.einsum("ki,ki->k", y, y)
    return out


def position_nees(err: np.ndarray, cov: np.ndarray):
    """Position NEES and its degrees of freedom. A planar estimator (the indoor robot) knows
    z exactly and publishes a zero z variance: its NEES is then taken over the x-y block
    (2 dof) instead of being NaN for every epoch."""
    err = np.asarray(err, dtype=float)
    cov = np.asarray(cov, dtype=float)
    if len(cov) and np.all(cov[:, 2, 2] == 0.0) and np.all(cov[:, 2, :2] == 0.0):
        return nees(err[:, :2], cov[:, :2, :2]), 2
    return nees(err, cov), 3


def summary(values: np.ndarray, dof, alpha: float = 0.05) -> dict:
    """Average of chi2 values with its nominal and autocorrelation-aware intervals,
    and the fraction of single values inside the per-sample interval."""
    values = np.asarray(values, dtype=float)
    dof = np.broadcast_to(np.asarray(dof, dtype=float), values.shape)
    ok = np.isfinite(values)
    v, k = values[ok], dof[ok]
    n = len(v)
    if n == 0:
        return {"n": 0, "invalid": int((~ok).sum())}
    mean_dof = float(np.mean(k))
    n_eff = stats.effective_sample_size(v)
    # The per-sample interval for each distinct dof once (a run has one or two), not per value.
    dofs, which = np.unique(k, return_inverse=True)
    lo1, hi1 = sps.chi2.ppf(alpha / 2, dofs)[which], sps.chi2.ppf(1 - alpha / 2, dofs)[which]
    return {
        "n": int(n), "invalid": int((~ok).sum()), "dof": mean_dof,
        "average": float(np.mean(v)),
        "interval": stats.chi2_average_interval(n, mean_dof, alpha),
        "n_eff": n_eff,
        "interval_n_eff": stats.chi2_average_interval(max(int(n_eff), 1), mean_dof, alpha),
        "fraction_inside": float(np.mean((v >= lo1) & (v <= hi1))),
        "normalized": float(np.mean(v) / mean_dof),
    }
