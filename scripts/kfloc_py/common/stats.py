"""Statistics shared by the evaluation and the generator verification.

- the thesis' position-error statistics (E, population sigma, Max, RMSE of the
  Euclidean error norm; RMSE^2 = E^2 + sigma^2 by construction);
- chi-square intervals of averaged NEES/NIS (Bar-Shalom, Li, Kirubarajan 2001, 5.4):
  the sum of N independent chi2(k) is chi2(N k), so the time average lies in
  [chi2.ppf(a/2, N k), chi2.ppf(1-a/2, N k)] / N with probability 1 - a;
- an effective sample size for autocorrelated series (the averaged NEES of one run is
  built from strongly correlated epochs, which the nominal interval ignores);
- acceptance intervals of the generator checks: normal for a mean, chi-square for a
  variance, exact binomial (Clopper-Pearson) for a rate.
"""
from __future__ import annotations

import numpy as np
from scipy import stats as sps


def error_statistics(err) -> dict:
    """Statistics of the per-epoch error vectors `err` (N, d): of the norm and per axis."""
    err = np.asarray(err, dtype=float)
    if err.ndim != 2 or len(err) == 0:
        raise ValueError("error_statistics needs a non-empty (N, d) array")
    norm = np.linalg.norm(err, axis=1)
    return {
        "n": int(len(norm)),
        "mean": float(np.mean(norm)),
        "std": float(np.std(norm)),          # population sigma, as in the thesis
        "max": float(np.max(norm)),
        "rmse": float(np.sqrt(np.mean(norm ** 2))),
        "median": float(np.median(norm)),
        "min": float(np.min(norm)),
        "rmse_axis": [float(v) for v in np.sqrt(np.mean(err ** 2, axis=0))],
        "mean_axis": [float(v) for v in np.mean(err, axis=0)],
    }


def chi2_average_interval(n: int, dof: float, alpha: float = 0.05):
    """Interval that the average of n independent chi2(dof) values lies in with
    probability 1 - alpha (dof may be the mean dof when it varies per sample)."""
    if n <= 0:
        return [float("nan"), float("nan")]
    total = n * dof
    return [float(sps.chi2.ppf(alpha / 2, total) / n), float(sps.chi2.ppf(1 - alpha / 2, total) / n)]


def effective_sample_size(x) -> float:
    """N / (1 + 2 sum rho_k), the autocorrelation sum truncated at the first
    non-positive lag (Geyer's initial positive sequence, simplified)."""
    x = np.asarray(x, dtype=float)
    n = len(x)
    if n < 4:
        return float(n)
    rho = autocorrelation(x, max_lag=min(n - 1, 10000))
    s = 0.0
    for r in rho[1:]:
        if r <= 0:
            break
        s += r
    return float(n / (1.0 + 2.0 * s))


def autocorrelation(x, max_lag: int) -> np.ndarray:
    """Normalized sample autocorrelation rho[0..max_lag] (biased estimator, via FFT)."""
    x = np.asarray(x, dtype=float) - np.mean(x)
    n = len(x)
    var = np.dot(x, x)
    if var == 0.0:
        out = np.zeros(max_lag + 1)
        out[0] = 1.0
        return out
    size = 1 << int(np.ceil(np.log2(2 * n)))
    f = np.fft.rfft(x, size)
    acf = np.fft.irfft(f * np.conj(f), size)[: max_lag + 1]
    return acf / var


def percentiles(x) -> dict:
    x = np.asarray(x, dtype=float)
    if len(x) == 0:
        return {"n": 0}
    p = np.percentile(x, [50, 90, 99])
    return {"n": int(len(x)), "mean": float(np.mean(x)), "p50": float(p[0]),
            "p90": float(p[1]), "p99": float(p[2]), "max": float(np.max(x))}


# --- acceptance intervals for the generator checks ------------------------------

def mean_interval(designed_mean: float, sigma: float, n: int, alpha: float):
    """Where the mean of n independent samples of sd sigma lies with prob 1 - alpha."""
    half = sps.norm.ppf(1 - alpha / 2) * sigma / np.sqrt(n)
    return designed_mean - half, designed_mean + half


def sigma_interval(designed_sigma: float, n: int, alpha: float, mean_known: bool = False):
    """Where the sample standard deviation of n Gaussian samples lies with prob
    1 - alpha: (n - 1) s^2 / sigma^2 ~ chi2(n - 1) (chi2(n) when the mean is known)."""
    dof = n if mean_known else n - 1
    lo = designed_sigma * np.sqrt(sps.chi2.ppf(alpha / 2, dof) / dof)
    hi = designed_sigma * np.sqrt(sps.chi2.ppf(1 - alpha / 2, dof) / dof)
    return lo, hi


def covariance_interval(s_ii: float, s_jj: float, s_ij: float, n: int, alpha: float):
    """Normal approximation for an off-diagonal sample covariance of Gaussian data:
    var(s_ij) = (s_ii s_jj + s_ij^2) / n."""
    half = sps.norm.ppf(1 - alpha / 2) * np.sqrt((s_ii * s_jj + s_ij ** 2) / n)
    return s_ij - half, s_ij + half


def rate_acceptance(p: float, n: int, alpha: float):
    """Counts k of n Bernoulli(p) trials that an exact two-sided binomial test at
    level alpha accepts, as a rate interval [k_lo / n, k_hi / n]."""
    if n == 0:
        return 0.0, 1.0
    if p <= 0.0:
        return 0.0, 0.0
    if p >= 1.0:
        return 1.0, 1.0
    k = np.arange(n + 1)
    # Binomial test p-value of every count; the accepted counts form an interval.
    pmf = sps.binom.pmf(k, n, p)
    order = np.argsort(pmf)
    cum = np.cumsum(pmf[order])
    rejected = order[cum <= alpha * (1 + 1e-7)]
    accepted = np.setdiff1d(k, rejected)
    return accepted.min() / n, accepted.max() / n


def proportion_ci(k: int, n: int, level: float = 0.95):
    """Clopper-Pearson confidence interval of a rate k / n (scipy.stats.binomtest)."""
    if n == 0:
        return [0.0, 1.0]
    ci = sps.binomtest(int(k), int(n)).proportion_ci(confidence_level=level, method="exact")
    return [float(ci.low), float(ci.high)]
