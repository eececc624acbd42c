"""scripts/indoor-experiments: the indoor experiments of issue 6 as a Monte Carlo over seeds.

Per seed: kfloc-batch-generate on the indoor scenario, one kfloc-replay with the five
experiment estimators side by side on that one sensor stream (sections of the scenario):

    ekf_fixed      EKF, fixed R: the LRF's nominal sigma         estimator_ekf_fixed
    ekf_fixed_rms  EKF, fixed R: RMS of the adaptive sigma       estimator_ekf_fixed_rms
    ekf_adaptive   EKF, distance-adaptive R                      estimator_ekf_adaptive
    ukf_adaptive   UKF, distance-adaptive R                      estimator_ukf_adaptive
    ekf_diag       EKF, adaptive R, diagonal-only covariances    estimator_ekf_adaptive_diagonal

then every run evaluated as scripts/evaluate does (kfloc_py.evaluation). Printed: per estimator
the mean over runs of the thesis' statistics (E, sigma, Max, RMSE of the position error) with
95 % t-intervals; the comparisons as PAIRED differences over seeds (same sensor data for
both sides of a comparison, so the seed-to-seed variation cancels) with their 95 %
t-intervals, and the relative RMSE improvement; consistency: full-state NEES (x, y, theta;
3 dof) and planar position NEES (2 dof), pooled over runs, with the chi-square acceptance
interval for the effective number of independent epochs (kfloc_py.montecarlo.run_statistics).

Loss of track and relocalisation: `--kidnap T` switches on the scenario's kidnapping
(the robot teleported at simulated time T by `kidnap.offset` and `kidnap.rotation_deg`), and
every run reports per estimator `recovery_s`: the time from T until the position error stays
under 0.05 m to the end of the run (null if it never does). `--global-start` gives every
estimator `initial: unknown` (global localisation) and reports `convergence_s`, the same from
t = 0. Every run also counts, from STATUS_<name>, the estimator's `losses` (entries into
HEALTH_LOST after tracking) and `relocalisations` (entries into HEALTH_RELOCALISING)."""
from __future__ import annotations

import argparse
import concurrent.futures
import json
import os
import pathlib
import shutil
import sys
import tempfile
import time

import numpy as np
import yaml

from ..common.formatting import format_interval, format_mean_ci, markdown_table
from ..common.jsonio import finite_or_null
from ..evaluation import consistency, evaluate
from ..logs import reader
from ..sensors import kinds
from . import executors, run_statistics as mcs
from .binaries import kfloc_binary, run_checked
from .overrides import derived_scenario
from .progress import Progress

SCHEMA = "kfloc.indoor-experiments/1"
# The project's config/indoor.yaml (this file is scripts/kfloc_py/montecarlo/indoor_experiments.py).
DEFAULT_SCENARIO = pathlib.Path(__file__).resolve().parents[3] / "config" / "indoor.yaml"

# name -> (filter, section)
INSTANCES = {
    "ekf_fixed": ("ekf", "estimator_ekf_fixed"),
    "ekf_fixed_rms": ("ekf", "estimator_ekf_fixed_rms"),
    "ekf_adaptive": ("ekf", "estimator_ekf_adaptive"),
    "ukf_adaptive": ("ukf", "estimator_ukf_adaptive"),
    "ekf_diag": ("ekf", "estimator_ekf_adaptive_diagonal"),
}

# (label, baseline, candidate, target): difference = baseline - candidate (> 0: candidate better)
COMPARISONS = (
    ("adaptive vs fixed R at the nominal sigma (EKF), Table 3.2", "ekf_fixed", "ekf_adaptive",
     "adaptive better by >= 15 % RMSE, 95 % interval of the difference excluding 0"),
    ("adaptive vs fixed R at the RMS sigma, the best constant (EKF)", "ekf_fixed_rms", "ekf_adaptive",
     "adaptive better by >= 15 % RMSE, 95 % interval of the difference excluding 0"),
    ("UKF vs EKF (adaptive R), Table 3.4", "ekf_adaptive", "ukf_adaptive",
     "UKF at least as good as the EKF"),
    ("full vs diagonal-only covariances (EKF, adaptive R)", "ekf_diag", "ekf_adaptive",
     "full covariances better, or an honest report"),
)

# The thesis' numbers (SEED_NOTES.md), position error in m.
THESIS = {
    "Table 3.2": {"fixed": {"mean": 0.2903, "std": 0.1934, "max": 0.8257, "rmse": 0.3489},
                  "adaptive": {"mean": 0.2423, "std": 0.1501, "max": 0.7404, "rmse": 0.2850}},
    "Table 3.4": {"ekf": {"mean": 0.2257, "std": 0.1285, "max": 0.4892, "rmse": 0.2597},
                  "ukf": {"mean": 0.2177, "std": 0.1114, "max": 0.4767, "rmse": 0.2445}},
}

STATS = (("E(error)", "mean"), ("sigma(error)", "std"), ("Max", "max"), ("RMSE", "rmse"))

RECOVERY_THRESHOLD_M = 0.05  # m: recovered once the error stays below this
HEALTH_LOST, HEALTH_RELOCALISING = 4, 5  # estimator_status_t


def recovery_time(t, err_norm, t0: float, threshold: float = RECOVERY_THRESHOLD_M):
    """Seconds from t0 until the error stays below `threshold` to the end of the series (the
    first epoch after the last one at or above it); None when the last epoch is still above
    (never recovered) or there is no epoch after t0."""
    t, e = np.asarray(t, dtype=float), np.asarray(err_norm, dtype=float)
    after = t >= t0
    if not after.any():
        return None
    tt, ee = t[after], e[after]
    bad = np.flatnonzero(~(ee < threshold))  # NaN counts as not recovered
    if len(bad) == 0:
        return float(tt[0] - t0)
    if bad[-1] == len(tt) - 1:
        return None
    return float(tt[bad[-1] + 1] - t0)


def track_events(status_channel) -> dict:
    """Entries into HEALTH_LOST (from another health) and into HEALTH_RELOCALISING, counted over
    the STATUS_<name> messages (a status goes out at every change of the track state)."""
    out = {"losses": 0, "relocalisations": 0, "lost_at_start": False}
    if status_channel is None:
        return out
    previous = None
    for m in status_channel.messages:
        h = m.health
        if h == HEALTH_LOST and previous != HEALTH_LOST:
            if previous is None:
                out["lost_at_start"] = True
            else:
                out["losses"] += 1
        if h == HEALTH_RELOCALISING and previous != HEALTH_RELOCALISING:
            out["relocalisations"] += 1
        previous = h
    return out


def run_one(seed: int, scenario: str, workdir: str, duration, skip: float, keep: bool,
            kidnap=None, global_start: bool = False) -> dict:
    """Generate, replay (all INSTANCES side by side) and evaluate one seed."""
    w = pathlib.Path(workdir)
    raw, est = w / f"run_{seed:05d}_sensors.lcm", w / f"run_{seed:05d}.lcm"
    t0 = time.monotonic()
    gen = [kfloc_binary("kfloc-batch-generate"), "--config", scenario, "--seed", str(seed), "--out", str(raw),
           "--log-level", "warn"]
    if duration is not None:
        gen += ["--duration", repr(duration)]
    run_checked(gen, f"seed {seed}: kfloc-batch-generate")
    rep = [kfloc_binary("kfloc-replay"), "--config", scenario, "--in", str(raw), "--out", str(est),
           "--log-level", "warn"]
    for name, (filt, section) in INSTANCES.items():
        rep += ["--filter", filt, "--section", section, "--name", name]
    t1 = time.monotonic()
    run_checked(rep, f"seed {seed}: kfloc-replay")
    t2 = time.monotonic()
    if not keep:
        raw.unlink()
    doc, series, _ = evaluate.evaluate_log(str(est), evaluate.Options(skip=skip, crlb=False))
    log = reader.read_log(str(est))
    if not keep:
        est.unlink()
    out = {}
    for s in series:
        r = doc["estimators"][s.name]
        cov2 = s.est.position_cov[s.idx][:, :2, :2]
        nees2 = consistency.nees(s.err[:, :2], cov2)
        e = {k: r.get(k) for k in ("mean", "std", "max", "rmse", "n_evaluated")}
        e["nees_pos2"] = _chi2_run(nees2, 2)
        e["nees_full"] = _chi2_run(s.nees_full, 3) if s.nees_full is not None else None
        e["nis"] = {k: {"average": v.get("average"), "n": v.get("n"), "n_eff": v.get("n_eff"),
                        "dof": v.get("dof")} for k, v in (r.get("nis") or {}).items()}
        e["gating"] = r.get("gating")
        t, err = s.est.t[s.idx], np.linalg.norm(s.err[:, :2], axis=1)
        if kidnap is not None:
            e["recovery_s"] = recovery_time(t, err, kidnap)
        if global_start:
            e["convergence_s"] = recovery_time(t, err, 0.0)
        e.update(track_events(log.channel("STATUS_" + s.name)))
        out[s.name.lower()] = e  # channels are EST_<NAME IN CAPITALS>
    return {"seed": seed, "estimators": out,
            "wall": {"generate": t1 - t0, "replay": t2 - t1, "evaluate": time.monotonic() - t2}}


def _chi2_run(values, dof: int) -> dict:
    s = consistency.summary(values, dof)
    return {"n": int(np.isfinite(values).sum()), "average": s.get("average"), "n_eff": s.get("n_eff"),
            "dof": dof}


def summarize(runs: list) -> dict:
    names = [n for n in INSTANCES if all(n in r["estimators"] for r in runs)]
    est = {}
    for n in names:
        rs = [r["estimators"][n] for r in runs]
        e = {k: mcs.t_interval([x[k] for x in rs]) for _, k in STATS}
        e["nees_pos2"] = mcs.pooled_chi2_average([x["nees_pos2"] for x in rs])
        if all(x["nees_full"] for x in rs):
            e["nees_full"] = mcs.pooled_chi2_average([x["nees_full"] for x in rs])
        sensors = sorted({k for x in rs for k in x["nis"]})
        e["nis"] = {k: mcs.pooled_chi2_average([x["nis"][k] for x in rs if k in x["nis"]]) for k in sensors}
        est[n] = e
    comps = []
    for label, base, cand, target in COMPARISONS:
        if base not in names or cand not in names:
            continue
        b = np.array([r["estimators"][base]["rmse"] for r in runs])
        c = np.array([r["estimators"][cand]["rmse"] for r in runs])
        diff = {k: mcs.t_interval([r["estimators"][base][k] - r["estimators"][cand][k] for r in runs])
                for _, k in STATS}
        rel = mcs.t_interval(1.0 - c / b)
        ci = diff["rmse"]["ci"]
        comps.append({"label": label, "baseline": base, "candidate": cand, "target": target,
                      "difference": diff, "relative_rmse_improvement": rel,
                      "ratio_of_mean_rmse": float(c.mean() / b.mean()),
                      "candidate_better_in_runs": int((c < b).sum()), "runs": len(runs),
                      "significant": bool(ci[0] is not None and (ci[0] > 0 or ci[1] < 0))})
    return {"estimators": est, "comparisons": comps}


def track_summary(runs: list, kidnap, global_start: bool) -> dict:
    """Per estimator over the runs: recovery (or convergence) times, runs recovered within 5 s,
    losses and relocalisations (false ones when nothing was kidnapped)."""
    out = {}
    for n in INSTANCES:
        rs = [r["estimators"][n] for r in runs if n in r["estimators"]]
        if not rs:
            continue
        e = {"runs": len(rs), "losses": int(sum(x["losses"] for x in rs)),
             "relocalisations": int(sum(x["relocalisations"] for x in rs)),
             "runs_with_relocalisation": int(sum(1 for x in rs if x["relocalisations"] > 0))}
        for key in ("recovery_s", "convergence_s"):
            if (key == "recovery_s" and kidnap is None) or (key == "convergence_s" and not global_start):
                continue
            v = [x.get(key) for x in rs]
            ok = [x for x in v if x is not None]
            e[key] = {"within_5s": int(sum(1 for x in ok if x <= 5.0)), "never": int(sum(1 for x in v if x is None)),
                      "max": max(ok) if ok else None, "median": float(np.median(ok)) if ok else None,
                      "values": v}
        out[n] = e
    return out


def print_track(track: dict, out=sys.stdout):
    rows = [["estimator", "runs", "losses", "relocalisations", "recovery <= 5 s", "recovery max (s)",
             "convergence <= 5 s", "convergence max (s)"]]
    for n, e in track.items():
        r, c = e.get("recovery_s"), e.get("convergence_s")
        fmt = lambda x: "-" if x is None else f"{x:.2f}"
        rows.append([n, str(e["runs"]), str(e["losses"]), str(e["relocalisations"]),
                     "-" if r is None else f"{r['within_5s']} of {e['runs']} (never: {r['never']})",
                     "-" if r is None else fmt(r["max"]),
                     "-" if c is None else f"{c['within_5s']} of {e['runs']} (never: {c['never']})",
                     "-" if c is None else fmt(c["max"])])
    print("\nLoss of track and relocalisation (recovery: error under "
          f"{RECOVERY_THRESHOLD_M} m from then to the end of the run):", file=out)
    print(markdown_table(rows), file=out)


def print_summary(doc: dict, out=sys.stdout):
    s = doc["summary"]
    est = s["estimators"]
    print(f"\n{doc['scenario']}: {doc['runs_ok']} runs (seeds {doc['seeds'][0]}..{doc['seeds'][-1]}), "
          f"{doc['duration_s'] if doc['duration_s'] is not None else 'scenario'} s each, skip {doc['skip_s']} s, "
          f"{doc['wall_time_s']:.0f} s wall", file=out)
    print("\nPosition error (m), mean over runs [95% t-interval]:", file=out)
    rows = [["statistic"] + list(est)]
    for label, k in STATS:
        rows.append([label] + [format_mean_ci(est[n][k]) for n in est])
    print(markdown_table(rows), file=out)

    print("\nComparisons: paired difference baseline - candidate over seeds (> 0: candidate better), "
          "mean [95% t-interval]:", file=out)
    for c in s["comparisons"]:
        print(f"\n  {c['label']}: {c['baseline']} -> {c['candidate']}   (target: {c['target']})", file=out)
        rows = [["statistic", "difference (m)"]]
        for label, k in STATS:
            rows.append([label, format_mean_ci(c["difference"][k])])
        rows.append(["RMSE improvement (%)", format_mean_ci(c["relative_rmse_improvement"], 1, 100.0)])
        print("  " + markdown_table(rows).replace("\n", "\n  "), file=out)
        print(f"  candidate better in {c['candidate_better_in_runs']} of {c['runs']} runs; "
              f"RMSE difference {'significant' if c['significant'] else 'NOT significant'} at 95 %", file=out)

    print("\nThe thesis beside ours (RMSE etc. in m):", file=out)
    pairs = (("Table 3.2", "fixed", "ekf_fixed"), ("Table 3.2", "adaptive", "ekf_adaptive"),
             ("Table 3.4", "ekf", "ekf_adaptive"), ("Table 3.4", "ukf", "ukf_adaptive"))
    rows = [["table", "column", "thesis E / sigma / Max / RMSE", "ours E / sigma / Max / RMSE"]]
    for table, col, ours in pairs:
        t = THESIS[table][col]
        o = est.get(ours)
        rows.append([table, f"{col} ({ours})", " / ".join(f"{t[k]:.4f}" for _, k in STATS),
                     "-" if o is None else " / ".join(f"{o[k]['mean']:.4f}" for _, k in STATS)])
    print(markdown_table(rows), file=out)

    print("\nConsistency, pooled over runs (95% chi-square interval for the effective number of "
          "independent epochs):", file=out)
    rows = [["estimator", "quantity", "dof", "average", "interval (N_eff)", "inside", "per-run mean [95% CI]"]]
    for n, e in est.items():
        items = [("NEES x,y,theta", e.get("nees_full")), ("NEES x,y", e["nees_pos2"])]
        items += [(f"NIS {k}", v) for k, v in e["nis"].items()]
        for label, v in items:
            if not v or v.get("average") is None:
                continue
            rows.append([n, label, f"{v['dof']:.0f}", f"{v['average']:.3f}", format_interval(v["interval_n_eff"]),
                         "yes" if v["inside_n_eff"] else "NO",
                         f"{v['run_mean']:.3f} " + format_interval(v["run_ci"])])
    print(markdown_table(rows), file=out)


def fixed_sigma(scenario: pathlib.Path, seed: int, workdir: pathlib.Path) -> float:
    """RMS over one generated run's true LRF observations of the adaptive sigma_r(d) =
    range_sigma + range_slope d: the one constant a user would choose for a fixed R."""
    from kfloc import lrf_scan_t, sensor_noise_t  # noqa: F401  (generated types)
    import lcm
    with open(scenario) as f:
        doc = yaml.safe_load(f)
    n = doc["sensors"]["lrf"]["noise"]
    raw = workdir / "fixed_sigma.lcm"
    run_checked([kfloc_binary("kfloc-batch-generate"), "--config", str(scenario), "--seed", str(seed),
                 "--out", str(raw), "--log-level", "warn"], "kfloc-batch-generate")
    ranges = []
    for ev in lcm.EventLog(str(raw), "r"):
        if ev.channel == kinds.sensor_channel("lrf"):
            ranges += [o.range for o in lrf_scan_t.decode(ev.data).observations if o.landmark_id >= 0]
    r = np.array(ranges)
    return float(np.sqrt(np.mean((n["range_sigma"] + n["range_slope"] * r) ** 2)))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="indoor-experiments", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scenario", type=pathlib.Path, default=DEFAULT_SCENARIO,
                   help="indoor scenario with the experiment sections (default: config/indoor.yaml)")
    p.add_argument("--runs", type=int, default=20, metavar="N", help="number of seeds (default 20)")
    p.add_argument("--seed0", type=int, default=1, metavar="K", help="seeds K..K+N-1 (default 1)")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, metavar="J", help="parallel runs")
    p.add_argument("--duration", type=float, metavar="S", help="simulated seconds per run (default: the scenario's)")
    p.add_argument("--skip", type=float, default=0.0, metavar="S", help="leave out each estimator's first S seconds")
    p.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scenario key in a temporary copy (repeatable), e.g. sensors.lrf.known_ids=false")
    p.add_argument("--kidnap", type=float, metavar="T",
                   help="kidnap the robot at simulated time T (the scenario's kidnap offset and rotation); "
                        "per run and estimator recovery_s in the JSON")
    p.add_argument("--global-start", action="store_true",
                   help="no initial pose (initial: unknown) for every estimator: global localisation; "
                        "per run and estimator convergence_s in the JSON")
    p.add_argument("--json", metavar="FILE", help="write every number as JSON")
    p.add_argument("--keep", action="store_true", help="keep the temporary directory with the logs")
    p.add_argument("--fixed-sigma", action="store_true",
                   help="print the RMS adaptive range sigma over the LRF's observations of seed --seed0 and exit")
    p.add_argument("--cluster", metavar="ADDRESS",
                   help="run the seeds on the Dask distributed cluster whose scheduler is at ADDRESS "
                        "(tcp://host:8786; docs/results.md) instead of --jobs local processes")
    args = p.parse_args(argv)
    if args.cluster and args.keep:
        p.error("--keep cannot be used with --cluster (each seed's logs are on its worker)")
    if args.runs < 1 or args.jobs < 1:
        p.error("--runs and --jobs must be >= 1")
    if not args.scenario.is_file():
        print(f"indoor-experiments: {args.scenario}: no such file", file=sys.stderr)
        return 2
    if args.kidnap is not None and not args.kidnap >= 0.0:
        p.error("--kidnap T needs T >= 0")
    sets = list(args.sets)
    if args.kidnap is not None:
        sets += ["kidnap.enabled=true", f"kidnap.time={args.kidnap!r}"]
    if args.global_start:
        sets += [f"{section}.initial=unknown" for _, section in INSTANCES.values()]
    workdir = pathlib.Path(tempfile.mkdtemp(prefix="kfloc-indoor-"))
    try:
        derived = derived_scenario(args.scenario, sets, workdir)
        if args.fixed_sigma:
            print(f"{fixed_sigma(derived, args.seed0, workdir):.4f}")
            return 0
        seeds = list(range(args.seed0, args.seed0 + args.runs))
        runs, failed = [], []
        t0 = time.monotonic()
        bar = Progress(len(seeds))
        with executors.seed_pool("kfloc_py.montecarlo.indoor_experiments:run_one", derived, workdir,
                                 args.jobs, args.cluster) as pool:
            futs = {pool.submit(s, args.duration, args.skip, args.keep, args.kidnap, args.global_start): s
                    for s in seeds}
            for f in concurrent.futures.as_completed(futs):
                try:
                    runs.append(f.result())
                    bar.step()
                except Exception as e:  # a failed run is reported, the others still count
                    failed.append({"seed": futs[f], "error": str(e)})
                    bar.step(f"seed {futs[f]} FAILED")
        runs.sort(key=lambda r: r["seed"])
        doc = {"schema": SCHEMA, "scenario": str(args.scenario), "overrides": sets, "seeds": seeds,
               "kidnap_s": args.kidnap, "global_start": args.global_start,
               "runs_ok": len(runs), "duration_s": args.duration, "skip_s": args.skip,
               "wall_time_s": time.monotonic() - t0, "cluster": args.cluster, "failed": failed, "instances": INSTANCES,
               "thesis": THESIS}
        for f in failed:
            print(f"indoor-experiments: {f['error']}", file=sys.stderr)
        if runs:
            doc["summary"] = summarize(runs)
            keys = ("mean", "std", "max", "rmse", "recovery_s", "convergence_s", "losses", "relocalisations",
                    "lost_at_start")
            doc["per_run"] = [{"seed": r["seed"], "estimators": {n: {k: e[k] for k in keys if k in e}
                                                              for n, e in r["estimators"].items()}} for r in runs]
            doc["summary"]["track"] = track_summary(runs, args.kidnap, args.global_start)
            print_summary(doc)
            print_track(doc["summary"]["track"])
        if args.json:
            with open(args.json, "w") as f:
                json.dump(finite_or_null(doc), f, indent=1, allow_nan=False)
        return 0 if runs and not failed else 1
    except (OSError, ValueError, RuntimeError, yaml.YAMLError) as e:
        print(f"indoor-experiments: {e}", file=sys.stderr)
        return 2
    finally:
        if args.keep:
            print(f"indoor-experiments: logs kept in {workdir}", file=sys.stderr)
        else:
            shutil.rmtree(workdir, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
