"""The Markdown report of `evaluate --report DIR`, with its PNG plots:
trajectories truth vs estimates, error per axis over time with the +-3 sigma
envelope of the filter's own covariance (and the CRLB's), NEES and NIS over time with
their chi-square bounds, and normalized innovation histograms per sensor against
N(0, 1)."""
from __future__ import annotations

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import stats as sps  # noqa: E402

from . import tables  # noqa: E402

COLORS = ["tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange"]


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path.name


def plot_trajectory(path, truth, series):
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5), gridspec_kw={"width_ratios": [3, 2]})
    a.plot(truth.position[:, 1], truth.position[:, 0], "k-", lw=1.5, label="truth")
    for c, s in zip(COLORS, series):
        p = s.est.position[s.idx]
        a.plot(p[:, 1], p[:, 0], "-", color=c, lw=0.8, alpha=0.8, label=s.name)
        b.plot(s.est.t[s.idx], p[:, 2], "-", color=c, lw=0.8, label=s.name)
    b.plot(truth.t, truth.position[:, 2], "k-", lw=1.2, label="truth")
    a.set_xlabel("east (m)")
    a.set_ylabel("north (m)")
    a.set_aspect("equal", adjustable="datalim")
    a.set_title("trajectory (top view)")
    a.legend(loc="best")
    b.invert_yaxis()
    b.set_xlabel("time (s)")
    b.set_ylabel("depth (m)")
    b.set_title("depth")
    for ax in (a, b):
        ax.grid(alpha=0.3)
    return _save(fig, path)


def plot_errors(path, s):
    t = s.est.t[s.idx]
    P = s.est.position_cov[s.idx]
    fig, axes = plt.subplots(4, 1, figsize=(11, 9), sharex=True)
    for i, lab in enumerate(("north", "east", "down")):
        sd = np.sqrt(np.maximum(P[:, i, i], 0))
        ax = axes[i]
        ax.fill_between(t, -3 * sd, 3 * sd, color="tab:blue", alpha=0.2, label="+-3 sigma (filter)")
        ax.plot(t, s.err[:, i], "k-", lw=0.6, label="error")
        ax.set_ylabel(f"{lab} (m)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right")
    norm = np.linalg.norm(s.err, axis=1)
    axes[3].plot(t, norm, "k-", lw=0.6, label="|error|")
    if s.crlb_pos_sd is not None:
        axes[3].plot(t, s.crlb_pos_sd, "tab:green", lw=1.2, label="CRLB sqrt(trace P_pos)")
    axes[3].set_ylabel("|error| (m)")
    axes[3].set_xlabel("time (s)")
    axes[3].legend(loc="upper right")
    axes[3].grid(alpha=0.3)
    fig.suptitle(f"{s.name}: position error and the filter's 3-sigma envelope")
    return _save(fig, path)


def _moving_average(x, n):
    if len(x) < n:
        return x
    c = np.cumsum(np.insert(np.nan_to_num(x), 0, 0.0))
    out = np.full(len(x), np.nan)
    out[n - 1:] = (c[n:] - c[:-n]) / n
    return out


def plot_nees(path, s, window=100):
    t = s.est.t[s.idx]
    rows = [("position NEES", s.nees_pos, 3)]
    if s.nees_full is not None:
        rows.append((f"full-state NEES ({', '.join(s.est.state_names)})", s.nees_full, len(s.est.state_names)))
    fig, axes = plt.subplots(len(rows), 1, figsize=(11, 3.4 * len(rows)), sharex=True, squeeze=False)
    for ax, (label, v, k) in zip(axes[:, 0], rows):
        ax.semilogy(t, v, ".", ms=1.5, color="0.6", label="per epoch")
        ax.semilogy(t, _moving_average(v, window), "k-", lw=1.0, label=f"moving average ({window})")
        lo, hi = sps.chi2.ppf([0.025, 0.975], k)
        ax.axhline(k, color="tab:green", lw=1, label=f"E = {k}")
        ax.axhline(lo, color="tab:red", ls="--", lw=0.8, label="95% chi2 per epoch")
        ax.axhline(hi, color="tab:red", ls="--", lw=0.8)
        alo, ahi = sps.chi2.ppf([0.025, 0.975], window * k) / window
        ax.axhspan(alo, ahi, color="tab:green", alpha=0.15, label=f"95% of a {window}-average (indep.)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, which="both")
        ax.legend(loc="upper right", fontsize=8)
    axes[-1, 0].set_xlabel("time (s)")
    fig.suptitle(f"{s.name}: NEES")
    return _save(fig, path)


def plot_nis(path, s, window=50):
    sensors = list(s.innov)
    if not sensors:
        return None
    fig, axes = plt.subplots(len(sensors), 1, figsize=(11, 2.2 * len(sensors) + 0.6), sharex=True, squeeze=False)
    for ax, name in zip(axes[:, 0], sensors):
        utime, nis, nz, gate, fused = s.innov[name].arrays()
        t = utime * 1e-6
        k = int(np.median(nz))
        ax.semilogy(t[fused], nis[fused], ".", ms=1.5, color="0.5", label="fused")
        ax.semilogy(t[~fused], nis[~fused], "x", ms=3, color="tab:red", label="rejected")
        ax.semilogy(t, _moving_average(nis, window), "k-", lw=1.0, label=f"average ({window})")
        ax.axhline(k, color="tab:green", lw=1)
        ax.axhline(sps.chi2.ppf(0.975, k), color="tab:red", ls="--", lw=0.8, label="97.5% chi2")
        if len(gate) and np.isfinite(np.median(gate)):
            ax.axhline(np.median(gate), color="tab:orange", ls=":", lw=1, label="gate")
        ax.set_ylabel(f"{name} NIS")
        ax.grid(alpha=0.3, which="both")
    axes[0, 0].legend(loc="upper right", fontsize=8, ncol=5)
    axes[-1, 0].set_xlabel("time (s)")
    fig.suptitle(f"{s.name}: NIS per sensor")
    return _save(fig, path)


def plot_innovation_hist(path, s):
    sensors = list(s.innov)
    if not sensors:
        return None
    cols = min(3, len(sensors))
    rows = int(np.ceil(len(sensors) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 3 * rows), squeeze=False)
    x = np.linspace(-5, 5, 200)
    for ax, name in zip(axes.flat, sensors):
        v = np.concatenate([np.ravel(a) for a in s.innov[name].normalized]) if len(s.innov[name].normalized) else []
        v = np.asarray(v)
        v = v[np.isfinite(v)]
        inside = v[np.abs(v) <= 5]
        ax.hist(inside, bins=60, range=(-5, 5), density=True, color="tab:blue", alpha=0.6)
        ax.plot(x, sps.norm.pdf(x), "k-", lw=1, label="N(0,1)")
        ax.set_title(f"{name}: {len(v)} values, {np.mean(np.abs(v) > 5) * 100:.1f}% beyond 5")
        ax.set_xlabel("innovation / sqrt(S_ii)")
    for ax in list(axes.flat)[len(sensors):]:
        ax.axis("off")
    axes[0, 0].legend(loc="upper right", fontsize=8)
    fig.suptitle(f"{s.name}: normalized innovations")
    return _save(fig, path)


def write(directory, all_series, combined) -> pathlib.Path:
    d = pathlib.Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    md = ["# kfloc evaluation report", ""]
    for run, (doc, series, truth) in enumerate(all_series):
        pre = f"run{run}_" if len(all_series) > 1 else ""
        sc = doc["scenario"]
        md += [f"## {doc['path']}", "",
               f"{doc['clock']} log, {doc['duration_s']:.1f} s of truth"
               + (f", scenario `{sc['name']}` ({sc['path']}), seed {sc['seed']}" if sc else ""), ""]
        if not series:
            md += ["No estimator channels.", ""]
            continue
        md += ["### Position error (m)", "", tables.table_3_11(doc), "",
               "E, sigma (population), Max, RMSE of the Euclidean position error per epoch, as in the "
               "thesis' Table 3.11; the thesis' columns are its published numbers.", "",
               "### NIS and gating", "", tables.nis_table(doc), "", "### Latency", "", tables.latency_table(doc), ""]
        md += ["### Plots", "", f"![trajectory]({plot_trajectory(d / (pre + 'trajectory.png'), truth, series)})", ""]
        for s in series:
            md += [f"#### {s.name}", "", f"![errors]({plot_errors(d / f'{pre}error_{s.name}.png', s)})", "",
                   f"![nees]({plot_nees(d / f'{pre}nees_{s.name}.png', s)})", ""]
            nis = plot_nis(d / f"{pre}nis_{s.name}.png", s)
            if nis:
                md += [f"![nis]({nis})", ""]
            h = plot_innovation_hist(d / f"{pre}innovations_{s.name}.png", s)
            if h:
                md += [f"![innovations]({h})", ""]
    if combined:
        md += ["## Over all logs", "", "| estimator | runs | pooled RMSE | run RMSE mean | sd | ANEES over runs |",
               "|---|---|---|---|---|---|"]
        for n, c in combined.items():
            md.append(f"| {n} | {c['runs']} | {c['rmse_pooled']:.4f} | {c['rmse_mean']:.4f} | {c['rmse_std']:.4f} | "
                      f"{c.get('anees_over_runs', float('nan')):.3f} |")
        md.append("")
    out = d / "report.md"
    out.write_text("\n".join(md))
    return out
