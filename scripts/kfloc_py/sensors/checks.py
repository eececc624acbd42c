"""The checks of the generator verification: each compares one statistic computed from
the log with the value the scenario designed, inside an acceptance interval derived
from the sample size.

Statistical checks get their interval from a per-check level alpha that the caller
fixes after counting them (Bonferroni: alpha_family / m, so that a correct generator
fails the whole report with probability at most alpha_family). Deterministic checks
(an annotation must equal the published value, a quantized value must sit on its grid)
have fixed tolerances.
"""
from __future__ import annotations

import dataclasses
from typing import Callable

import numpy as np
from scipy import stats as sps

from ..common import stats
from ..logs.truth import Truth, wrap_angle
from . import kinds

US = 1e-6
# utime is integer microseconds: rounding each instant adds a uniform(-0.5, 0.5) us
# error, so a difference of two carries variance (1 us)^2 / 6.
ROUNDING_VAR_S2 = (1e-6) ** 2 / 6.0
# A measurement's `clean` value must equal the model evaluated at truth interpolated
# to its measurement time. Linear interpolation of the 100 Hz truth is good to 1e-5;
# using the nearest truth sample instead of propagating (Table 2.6) is off by up to
# v * 5 ms (5 mm at 1 m/s) - this tolerance separates the two.
CLEAN_RMS_TOL = 5e-4


@dataclasses.dataclass
class Check:
    sensor: str
    parameter: str
    measured: float
    designed: float | None
    n: int
    method: str                       # normal | chi2 | binomial | exact | bound | info
    interval: Callable | tuple | None = None   # alpha -> (lo, hi), or fixed (lo, hi)
    unit: str = ""
    note: str = ""
    lo: float | None = None
    hi: float | None = None
    passed: bool | None = None        # None for information only

    @property
    def statistical(self) -> bool:
        return callable(self.interval)

    @classmethod
    def info(cls, sensor, parameter, measured, designed=None, n=0, unit="", note="") -> "Check":
        """A number shown beside the checks and tested against nothing (passed stays None)."""
        return cls(sensor, parameter, float(measured), None if designed is None else float(designed),
                   int(n), "info", None, unit, note)

    def finalize(self, alpha: float):
        if self.interval is None:
            return
        lo, hi = self.interval(alpha) if callable(self.interval) else self.interval
        self.lo, self.hi = float(lo), float(hi)
        self.passed = bool(np.isfinite(self.measured) and lo <= self.measured <= hi)


# --- timing ---------------------------------------------------------------------

def timing_checks(s, d) -> list:
    out = [Check.info(s.name, "samples", len(s.utime), n=len(s.utime),
                      note=f"span {(s.utime[-1] - s.utime[0]) * US:.1f} s" if len(s.utime) else "")]
    consecutive = np.diff(s.seq) == 1
    dt = np.diff(s.utime)[consecutive] * US
    n = len(dt)
    if n < 10:
        return out + [Check.info(s.name, "period", np.nan, d.period, n, "s", "fewer than 10 intervals")]
    sd = np.sqrt(d.jitter_sigma ** 2 + ROUNDING_VAR_S2)
    out.append(Check(s.name, "period mean", float(np.mean(dt)), d.period, n, "normal",
                     lambda a, p=d.period, sd=sd, n=n: stats.mean_interval(p, sd, n, a), "s",
                     "utime differences of consecutive seq"))
    if d.jitter_sigma > 0:
        out.append(Check(s.name, "jitter sigma", float(np.std(dt, ddof=1)), d.jitter_sigma, n,
                         "chi2", lambda a, sd=sd, n=n: stats.sigma_interval(sd, n, a), "s"))
    else:
        out.append(Check(s.name, "jitter sigma", float(np.std(dt, ddof=1)), 0.0, n, "bound",
                         (0.0, 1e-6), "s", "no jitter designed: only utime rounding"))
    lag1 = stats.autocorrelation(dt, 1)[1]
    out.append(Check.info(s.name, "period lag-1 autocorr", lag1, 0.0, n, "",
                          "0 for t[i+1] = t[i] + dt + n_t (Table 2.3); -0.5 for jitter around a grid"))
    return out


# What may be lost between a driver and the log before verification fails: the target for
# an idle or a loaded machine (docs/evaluation.md).
MAX_TRANSPORT_LOSS = 1e-4


def dropout_checks(s, d) -> list:
    """The designed dropout rate, and the transport loss apart from it. Every sample
    instant in the seq span is one of: published (SENSOR_*), annotated as a designed
    dropout or as skipped for lack of truth (SIM_NOISE status), or neither: lost between
    the driver and the log. Logs without status annotations count every gap as a dropout."""
    if len(s.seq) < 2:
        return []
    published = np.unique(s.seq)
    first, last = int(published[0]), int(published[-1])
    expected = last - first + 1
    inside = lambda a: a[(a >= first) & (a <= last)]
    dropout, no_truth = inside(s.dropout_seq), inside(s.no_truth_seq)
    annotated = s.annotated
    gaps = expected - len(published)
    if not annotated:
        dropouts, lost = gaps, 0
    else:
        dropouts = len(dropout)
        lost = gaps - len(np.union1d(dropout, no_truth))
    instants = expected - len(no_truth) - lost  # where the design decides
    rate = dropouts / instants if instants else 0.0
    p = d.dropout_probability
    out = [Check(s.name, "dropout rate", rate, p, instants, "binomial",
                 lambda a, p=p, n=instants: stats.rate_acceptance(p, n, a), "",
                 f"{dropouts} designed dropouts; 95% CI {proportion_ci_text(dropouts, instants)}")]
    if annotated:
        out.append(Check(s.name, "transport loss", lost / expected, 0.0, expected, "bound",
                         (0.0, MAX_TRANSPORT_LOSS), "",
                         f"{lost} samples neither in the log nor annotated as not published; "
                         f"{len(no_truth)} skipped by the driver for lack of truth"))
    return out


def proportion_ci_text(k, n) -> str:
    """The 95 % Clopper-Pearson interval of the rate k / n as "[lo, hi]", for a note."""
    lo, hi = stats.proportion_ci(k, n)
    return f"[{lo:.4g}, {hi:.4g}]"


def latency_checks(s, d, clock: str) -> list:
    ok = s.has_noise
    if not ok.any():
        return []
    lat = s.latency[ok]
    designed = np.full(len(lat), d.latency)
    note = "SIM_NOISE latency vs designed"
    if d.sound_speed > 0:
        designed = designed + s.clean[ok, 0] / d.sound_speed
        note += " (constant + range / sound speed)"
    dev = np.max(np.abs(lat - designed))
    out = [Check(s.name, "latency", float(np.mean(lat)), float(np.mean(designed)), len(lat), "bound",
                 (float(np.mean(designed)) - 1e-6, float(np.mean(designed)) + 1e-6), "s",
                 note + f"; max |dev| {dev:.2e} s")]
    out.append(Check(s.name, "latency max |dev|", float(dev), 0.0, len(lat), "bound", (0.0, 2e-6), "s"))
    if clock == "batch":
        recv = (s.receive_us[ok] - s.utime[ok]) * US
        out.append(Check(s.name, "receive - utime vs latency", float(np.max(np.abs(recv - lat))), 0.0,
                         len(lat), "bound", (0.0, 2e-6), "s",
                         "batch log: event timestamp is the simulated publication time"))
    else:
        out.append(Check.info(s.name, "receive - utime", np.nan, None, len(lat), "s",
                              "live log: receive wall time is not comparable with simulated utime; "
                              "the latency field is what the driver applied"))
    return out


# --- annotation consistency ------------------------------------------------------

def annotation_checks(s, angular: bool) -> list:
    ok = s.has_noise
    out = [Check(s.name, "annotated samples", float(ok.mean()) if len(ok) else 0.0, 1.0, len(ok),
                 "bound", (1.0, 1.0), "", f"SIM_NOISE records without a measurement: {s.noise_only}")]
    if not ok.any():
        return out
    dv = np.nanmax(np.abs(s.value[ok] - s.measured[ok]))
    diff = s.measured[ok] - s.clean[ok]
    if angular:
        diff = wrap_angle(diff)
    de = np.nanmax(np.abs(diff - s.error[ok]))
    scale = max(1.0, float(np.nanmax(np.abs(s.measured[ok]))))
    out.append(Check(s.name, "published == measured", float(dv), 0.0, int(ok.sum()), "bound",
                     (0.0, 1e-9 * scale), "", "SENSOR_* value vs SIM_NOISE_* measured, by seq"))
    out.append(Check(s.name, "error == measured - clean", float(de), 0.0, int(ok.sum()), "bound",
                     (0.0, 1e-9 * scale), ""))
    return out


def clean_vs_truth_check(s, d, truth: Truth | None) -> list:
    if truth is None or not s.has_noise.any():
        return []
    ok = s.has_noise & truth.covers(s.t)
    if not ok.any():
        return []
    tr = truth.at(s.t[ok])
    name = s.name
    kind = kinds.find_kind(name)
    if kind is None or kind.indoor:  # the indoor sensors have checks of their own (indoor_checks.py)
        return []
    # The measurement model of the kind at the truth (sensors/src/kinds/<name>.cpp).
    if kind.truth_model is None:
        raise ValueError(f"{name}: no measurement model of kind {kind.name} for the clean-vs-truth check")
    if kind.anchor is not None and d.beacon_position is None:
        return [Check.info(name, "clean vs truth", np.nan, note="no beacon or transceiver position "
                           "in the scenario")]
    model = kind.truth_model(tr, d.beacon_position, s.dim)
    diff = s.clean[ok] - model
    angles = list(kind.angle_channels)
    if angles:
        diff[:, angles] = wrap_angle(diff[:, angles])
    rms = float(np.sqrt(np.mean(diff ** 2)))
    return [Check(name, "clean vs truth RMS", rms, 0.0, int(ok.sum()), "bound", (0.0, CLEAN_RMS_TOL), "",
                  "model at truth interpolated to utime (Table 2.6 propagation)")]


# --- noise ---------------------------------------------------------------------------

def _labels(name, n):
    """What the check names call the n values of a sensor: the sensor itself when it has
    one, else its kind's channel names (numbers for a sensor of no known kind)."""
    if n == 1:
        return [name]
    kind = kinds.find_kind(name)
    if kind is not None and n <= kind.dimension:
        return list(kind.channel_names[:n])
    return [str(i) for i in range(n)]


def gaussian_checks(s, d) -> list:
    """The white part: mean zero and the designed covariance. With relative noise
    (sigma_i^2 = R_ii + (k |clean|)^2, varying per sample) the variances are tested on
    the standardized values g_i / sigma_i, which are N(0, 1)."""
    good = s.has_noise & ~s.outlier
    g = s.gaussian[good]
    n = len(g)
    if n < 10 or d.noise_cov is None:
        return []
    cov = d.noise_cov
    m = min(s.dim, cov.shape[0])
    rel_var = (d.relative_sigma * np.linalg.norm(s.clean[good], axis=1)) ** 2
    sd = np.sqrt(np.diag(cov)[None, :m] + rel_var[:, None])  # per sample, per channel
    out = []
    labels = _labels(s.name, s.dim)
    for i in range(m):
        lab = labels[i]
        if not (sd[:, i] > 0).all():
            out.append(Check(s.name, f"gaussian sigma {lab}", float(np.std(g[:, i])), 0.0, n, "bound",
                             (0.0, 0.0)))
            continue
        z = g[:, i] / sd[:, i]
        out.append(Check(s.name, f"gaussian mean {lab} / sigma", float(np.mean(z)), 0.0, n, "normal",
                         lambda a, n=n: stats.mean_interval(0.0, 1.0, n, a), "",
                         f"mean {np.mean(g[:, i]):.3g}"))
        if d.relative_sigma == 0:
            sig = float(sd[0, i])
            out.append(Check(s.name, f"gaussian sigma {lab}", float(np.std(g[:, i], ddof=1)), sig, n, "chi2",
                             lambda a, sig=sig, n=n: stats.sigma_interval(sig, n, a)))
        else:
            out.append(Check(s.name, f"gaussian sigma {lab} / designed", float(np.std(z, ddof=1)), 1.0, n, "chi2",
                             lambda a, n=n: stats.sigma_interval(1.0, n, a), "",
                             f"includes relative_sigma {d.relative_sigma:g} x |clean|"))
    for i in range(m):
        for j in range(i + 1, m):
            sij = float(np.cov(g[:, i], g[:, j])[0, 1])
            vi, vj = float(np.mean(sd[:, i] ** 2)), float(np.mean(sd[:, j] ** 2))
            out.append(Check(s.name, f"gaussian cov {labels[i]},{labels[j]}", sij, cov[i, j], n, "normal",
                             lambda a, vi=vi, vj=vj, c=cov[i, j], n=n: stats.covariance_interval(vi, vj, c, n, a)))
    # The whole published error without outliers: its mean holds the bias, its sigma
    # every term together; shown for the reader, not tested (terms are time-correlated).
    e = s.error[good]
    for i in range(m):
        total = np.sqrt(np.mean(sd[:, i] ** 2) + d.correlated_sigma[i] ** 2 + d.bias_gm_sigma[i] ** 2)
        out.append(Check.info(s.name, f"error mean/sigma {labels[i]}", float(np.mean(e[:, i])),
                              float(d.bias_constant[i]), n, "",
                              f"sigma {np.std(e[:, i]):.4g} vs white+corr+GM {total:.4g}"))
    return out


def outlier_checks(s, d) -> list:
    ok = s.has_noise
    n = int(ok.sum())
    if n == 0:
        return []
    k = int(s.outlier[ok].sum())
    p = d.outlier_probability
    return [Check(s.name, "outlier rate", k / n, p, n, "binomial",
                  lambda a, p=p, n=n: stats.rate_acceptance(p, n, a), "",
                  f"{k} flagged; 95% CI {proportion_ci_text(k, n)}")]


def correlated_checks(s, d) -> list:
    """The t_gap term is piecewise constant, redrawn when t passes t_update + t_gap
    (Table 2.8): its change points are t_gap apart (each within one sample period),
    its block values are N(0, sigma_c), and its autocorrelation is the triangle
    max(0, 1 - tau / t_gap), whose integral (the correlation time) is t_gap / 2."""
    ok = s.has_noise
    c = s.correlated[ok]
    t = s.t[ok]
    out = []
    if len(c) < 10:
        return out
    for i in range(s.dim):
        sig = float(d.correlated_sigma[i]) if i < len(d.correlated_sigma) else 0.0
        lab = _labels(s.name, s.dim)[i]
        if sig == 0:
            out.append(Check(s.name, f"correlated {lab}", float(np.max(np.abs(c[:, i]))), 0.0, len(c),
                             "bound", (0.0, 0.0), "", "no correlated term designed"))
            continue
        change = np.flatnonzero(np.diff(c[:, i]) != 0) + 1
        if len(change) < 3:
            out.append(Check.info(s.name, f"t_gap {lab}", np.nan, d.t_gap, len(change), "s",
                                  "fewer than 3 redraws in the log"))
            continue
        gaps = np.diff(t[change])
        period = d.period
        out.append(Check(s.name, f"t_gap {lab}", float(np.mean(gaps)), d.t_gap, len(gaps), "bound",
                         (d.t_gap - period, d.t_gap + period), "s",
                         "mean interval between redraws; each is t_gap to within one period"))
        blocks = c[np.concatenate([[0], change]), i][1:]  # skip the partial first block
        nb = len(blocks)
        out.append(Check(s.name, f"correlated sigma {lab}", float(np.sqrt(np.mean(blocks ** 2))), sig, nb,
                         "chi2", lambda a, sig=sig, nb=nb: stats.sigma_interval(sig, nb, a, mean_known=True),
                         "", "one value per t_gap block, mean known zero"))
        # Correlation time from the autocorrelation of the term at the sensor rate.
        max_lag = min(len(c) - 1, int(4 * d.t_gap / period) + 1)
        rho = stats.autocorrelation(c[:, i], max_lag)
        first_neg = np.flatnonzero(rho <= 0)
        upto = first_neg[0] if len(first_neg) else len(rho)
        tau_int = period * (0.5 + np.sum(rho[1:upto]))
        out.append(Check.info(s.name, f"corr. time {lab}", 2 * tau_int, d.t_gap, len(c), "s",
                              "2 x integrated autocorrelation (= t_gap for the block process)"))
    return out


def quantization_checks(s, d) -> list:
    res = np.asarray(d.resolution if d.resolution is not None else [], dtype=float)
    if not (res > 0).any() or not s.has_noise.any():
        return []
    out = []
    v = s.value[s.has_noise]
    for i in np.flatnonzero(res > 0):
        q = v[:, i] / res[i]
        dev = float(np.max(np.abs(q - np.round(q))))
        out.append(Check(s.name, f"on resolution grid {_labels(s.name, s.dim)[i]}", dev, 0.0, len(q), "bound",
                         (0.0, 1e-6), "steps", f"published value / {res[i]:g} is an integer"))
    return out


def bias_checks(s, d) -> list:
    """The bias part of SIM_NOISE. Without a Gauss-Markov part it is one constant for the
    whole run: the configured one, or, with bias.constant_sigma > 0, this run's unit's draw
    from N(constant, constant_sigma^2) (scenario/.../sensor_params.hpp), which is tested
    against that distribution (one draw per run: a z test, n = 1)."""
    ok = s.has_noise
    if not ok.any():
        return []
    b = s.bias[ok]
    out = []
    labels = _labels(s.name, s.dim)
    for i in range(s.dim):
        const = float(d.bias_constant[i]) if i < len(d.bias_constant) else 0.0
        spread = float(d.bias_constant_sigma[i]) if d.bias_constant_sigma is not None and i < len(d.bias_constant_sigma) else 0.0
        gm = float(d.bias_gm_sigma[i]) if i < len(d.bias_gm_sigma) else 0.0
        if gm == 0 and spread == 0:
            dev = float(np.max(np.abs(b[:, i] - const)))
            out.append(Check(s.name, f"bias {labels[i]}", float(np.mean(b[:, i])), const, len(b), "bound",
                             (const - 1e-9, const + 1e-9), "", f"constant; max |dev| {dev:.2e}"))
        elif gm == 0:
            drawn = float(b[0, i])
            dev = float(np.max(np.abs(b[:, i] - drawn)))
            out.append(Check(s.name, f"bias {labels[i]} constant over the run", dev, 0.0, len(b), "bound",
                             (0.0, 1e-9), "", f"max |bias - first| (this unit's draw {drawn:.6g})"))
            out.append(Check(s.name, f"bias {labels[i]} draw", drawn, const, 1, "normal",
                             lambda a, c=const, sd=spread: stats.mean_interval(c, sd, 1, a), "",
                             f"this run's unit, N({const:g}, {spread:g}^2)"))
        else:
            note = f"Gauss-Markov sd {np.std(b[:, i]):.4g} vs {gm:.4g} (tau {d.bias_gm_tau:g} s)"
            if spread > 0:
                note += f"; constant drawn with sd {spread:g}"
            out.append(Check.info(s.name, f"bias {labels[i]}", float(np.mean(b[:, i])), const, len(b), "", note))
    return out


def scale_factor_checks(s, d) -> list:
    """What remains of the error after the white, correlated and bias parts is the
    scale-factor term s * clean (measured = (1 + s) clean + ...) plus quantization:
    one slope through the origin over all channels (a channel at constant speed alone
    cannot separate a slope from an offset). With scale_factor_sigma > 0 the slope is this
    run's unit's draw from N(scale_factor, scale_factor_sigma^2), tested against that
    distribution widened by the slope's standard error."""
    good = s.has_noise & ~s.outlier
    spread = float(d.scale_factor_sigma)
    if (d.scale_factor == 0 and spread == 0) or good.sum() < 10:
        return []
    rest = (s.error[good] - s.gaussian[good] - s.correlated[good] - s.bias[good]).ravel()
    x = s.clean[good].ravel()
    xx = float(x @ x)
    if xx == 0:
        return []
    slope = float(x @ rest) / xx
    resid = rest - slope * x
    stderr = np.sqrt(resid @ resid / max(len(x) - 1, 1) / xx)
    if spread > 0:
        sd = float(np.hypot(spread, stderr))
        return [Check(s.name, "scale factor draw", slope, d.scale_factor, int(good.sum()), "normal",
                      lambda a, c=d.scale_factor, sd=sd: stats.mean_interval(c, sd, 1, a), "",
                      f"slope of the residual error on the clean value: this run's unit, "
                      f"N({d.scale_factor:g}, {spread:g}^2), slope s.e. {stderr:.2g}")]
    tol = max(4 * stderr, 1e-9)
    return [Check(s.name, "scale factor", slope, d.scale_factor, int(good.sum()), "bound",
                  (d.scale_factor - tol, d.scale_factor + tol), "",
                  "slope of the residual error on the clean value (4 standard errors)")]


# --- eq. (22): joint covariance of range and depth errors --------------------------

def paired_errors(series: dict, names: list, field: str = "error"):
    """Joint error samples of several sensors: every sample of the first sensor is
    paired with the nearest-in-time sample of each other sensor, if one lies within
    half the first sensor's period; tuples with a missing partner or an outlier in any
    member are dropped. White noise is independent across sensors whatever the pairing;
    a term shared across channels (t_gap) is the same in a pair whenever both samples
    fall in one block, which nearest-time pairing makes the rule."""
    ref = series[names[0]]
    ok_ref = ref.has_noise & ~ref.outlier
    t_ref = ref.t[ok_ref]
    if len(t_ref) < 2:
        return np.empty((0, len(names)))
    half = 0.5 * np.median(np.diff(t_ref))
    cols = [getattr(ref, field)[ok_ref, 0]]
    keep = np.ones(len(t_ref), bool)
    for name in names[1:]:
        s = series[name]
        ok = s.has_noise
        t = s.t[ok]
        vals = getattr(s, field)[ok, 0]
        outl = s.outlier[ok]
        if len(t) == 0:
            return np.empty((0, len(names)))
        j = np.clip(np.searchsorted(t, t_ref), 1, len(t) - 1)
        j = np.where(np.abs(t[j - 1] - t_ref) <= np.abs(t[j] - t_ref), j - 1, j)
        keep &= (np.abs(t[j] - t_ref) <= half) & ~outl[j]
        cols.append(vals[j])
    return np.column_stack(cols)[keep]


def joint_covariance(series: dict, designs: dict, names: list) -> dict:
    """Sample covariance of the (r1..r4, depth) errors beside the designed one."""
    names = [n for n in names if n in series and n in designs and designs[n].noise_cov is not None]
    if len(names) < 2:
        return {}
    white = np.diag([designs[n].noise_cov[0, 0]
                     + (designs[n].relative_sigma ** 2) * np.nanmean(series[n].clean[:, 0] ** 2) for n in names])
    corr = np.diag([designs[n].correlated_sigma[0] ** 2 for n in names])
    for a, na in enumerate(names):  # a shared t_gap term correlates the channels that share it
        for b, nb in enumerate(names):
            if a != b and designs[na].shared and designs[na].shared == designs[nb].shared:
                corr[a, b] = designs[na].correlated_sigma[0] * designs[nb].correlated_sigma[0]
    out = {"sensors": names, "designed_white": white, "designed_total": white + corr}
    for field in ("gaussian", "error"):
        x = paired_errors(series, names, field)
        out[f"n_{field}"] = len(x)
        out[f"sample_{field}"] = np.cov(x.T) if len(x) > 2 else None
    return out


def joint_covariance_checks(jc: dict) -> list:
    """Per element of the white part's sample covariance: chi-square for a variance,
    normal approximation for a covariance (both at the designed matrix)."""
    if not jc or jc.get("sample_gaussian") is None:
        return []
    S, C, n, names = jc["sample_gaussian"], jc["designed_white"], jc["n_gaussian"], jc["sensors"]
    out = []
    for i in range(len(names)):
        for j in range(i, len(names)):
            label = f"eq22 cov {names[i]},{names[j]}"
            if i == j:
                sig = np.sqrt(C[i, i])
                out.append(Check("joint", label, float(S[i, i]), float(C[i, i]), n, "chi2",
                                 lambda a, sig=sig, n=n: tuple(v ** 2 for v in stats.sigma_interval(sig, n, a))))
            else:
                out.append(Check("joint", label, float(S[i, j]), float(C[i, j]), n, "normal",
                                 lambda a, C=C, i=i, j=j, n=n:
                                 stats.covariance_interval(C[i, i], C[j, j], C[i, j], n, a)))
    return out
