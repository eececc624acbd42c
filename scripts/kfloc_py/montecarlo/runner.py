"""scripts/montecarlo: N seeds of a scenario through kfloc-batch-generate and kfloc-replay
(EKF and UKF), each run evaluated like scripts/evaluate, then per estimator the mean and
95 % interval over runs of every statistic, NEES/NIS over runs with their chi-square
intervals, the PCRLB ratio and the paired EKF - UKF difference. How the numbers are
defined: kfloc_py/montecarlo/run_statistics.py and docs/results.md."""
from __future__ import annotations

import argparse
import concurrent.futures
import json
import os
import pathlib
import resource
import shutil
import sys
import tempfile
import time

import numpy as np
import yaml

from ..common.formatting import format_interval, format_mean_ci, markdown_table
from ..common.jsonio import finite_or_null
from ..evaluation import evaluate, thesis
from . import executors, run_statistics as mcs
from .binaries import kfloc_binary, run_checked
from .overrides import as_arguments, derived_scenario, unset
from .progress import Progress

SCHEMA = "kfloc.montecarlo/1"
NEES_GRID_S = 1.0   # s: spacing of the common epochs of the per-epoch NEES average


# --- one run ------------------------------------------------------------------------

def run_one(seed: int, scenario: str, workdir: str, duration: float | None, skip: float,
            keep: bool, with_crlb: bool = True) -> dict:
    """Generate, replay and evaluate one seed. Returns the evaluation document, the
    per-epoch NEES on the common grid and the wall and CPU time of each stage (CPU: the
    programs' user + system time, this process's for the evaluation; unlike the wall time
    it does not grow when other work shares the cores)."""
    w = pathlib.Path(workdir)
    raw, est = w / f"run_{seed:05d}_sensors.lcm", w / f"run_{seed:05d}.lcm"
    c0 = _children_cpu()
    t0 = time.monotonic()
    gen = [kfloc_binary("kfloc-batch-generate"), "--config", scenario, "--seed", str(seed), "--out", str(raw)]
    if duration is not None:
        gen += ["--duration", repr(duration)]
    run_checked(gen + ["--log-level", "warn"], f"seed {seed}: kfloc-batch-generate")
    t1, c1 = time.monotonic(), _children_cpu()
    run_checked([kfloc_binary("kfloc-replay"), "--config", scenario, "--in", str(raw), "--out", str(est),
                 "--filter", "ekf", "--filter", "ukf", "--log-level", "warn"], f"seed {seed}: kfloc-replay")
    t2, c2 = time.monotonic(), _children_cpu()
    if not keep:
        raw.unlink()  # the replayed log holds the inputs too
    p2 = time.process_time()
    doc, series, truth = evaluate.evaluate_log(str(est), evaluate.Options(skip=skip, crlb=with_crlb))
    t3, p3 = time.monotonic(), time.process_time()
    grid = np.arange(0.0, truth.t[-1] - truth.t[0] + 1e-9, NEES_GRID_S)
    nees = {}
    for s in series:
        t = s.est.t[s.idx] - truth.t[0]
        nees[s.name] = mcs.sample_on_grid(t, s.nees_pos, grid, NEES_GRID_S).tolist()
    if not keep:
        est.unlink()
    return {"seed": seed, "doc": finite_or_null(doc), "nees_grid": nees,
            "wall": {"generate": t1 - t0, "replay": t2 - t1, "evaluate": t3 - t2},
            "cpu": {"generate": c1 - c0, "replay": c2 - c1, "evaluate": p3 - p2}}


def _children_cpu() -> float:
    """User + system CPU seconds of this process's finished child processes."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


# --- aggregation --------------------------------------------------------------------

def summarize(runs: list) -> dict:
    """Per estimator: every statistic over runs, NEES/NIS over runs, gating totals; and
    the paired differences between estimators."""
    names = []
    for r in runs:
        for n in r["doc"]["estimators"]:
            if n not in names:
                names.append(n)
    out, flat = {}, {}
    for n in names:
        rs = [r for r in runs if n in r["doc"]["estimators"]]
        res = [r["doc"]["estimators"][n] for r in rs]
        flat[n] = [mcs.flatten(x) for x in res]
        e = {"runs": len(rs), "seeds": [r["seed"] for r in rs],
             "algorithm": res[0].get("algorithm"), "model": res[0].get("model"),
             "thesis": thesis.reference_for(res[0].get("model"), res[0].get("algorithm")),
             "statistics": mcs.aggregate(flat[n])}
        e["nees"] = mcs.pooled_chi2_average(
            [{"n": x.get("n"), "average": x.get("anees"), "n_eff": x.get("anees_n_eff"),
              "dof": x.get("anees_dof", 3)} for x in res])
        ep = mcs.epochwise_average([r["nees_grid"][n] for r in rs if n in r["nees_grid"]],
                                   res[0].get("anees_dof", 3))
        e["nees_epochwise"] = {k: v for k, v in ep.items() if not isinstance(v, np.ndarray)}
        e["nees_epochwise"]["grid_s"] = NEES_GRID_S
        full = [x["anees_full"] for x in res if x.get("anees_full", {}).get("average") is not None]
        if full:
            e["nees_full"] = mcs.pooled_chi2_average(
                [{"n": x2.get("n"), "average": f["average"], "n_eff": f.get("n_eff"), "dof": f["dof"]}
                 for x2, f in zip([x for x in res if x.get("anees_full", {}).get("average") is not None], full)])
            e["nees_full"]["state_names"] = full[0].get("state_names")
        sensors = sorted({s for x in res for s in x.get("nis", {})})
        e["nis"] = {s: mcs.pooled_chi2_average([x["nis"][s] for x in res if s in x.get("nis", {})])
                    for s in sensors}
        e["gating"] = gating_totals(res)
        b = [x.get("crlb", {}).get("rmse") for x in res]
        if all(v is not None for v in b):
            rm = np.array([x["rmse"] for x in res])
            e["crlb"] = {"bound_rmse": mcs.t_interval(b), "ratio": mcs.t_interval([x["crlb"]["ratio"] for x in res]),
                         "ratio_of_rms": float(np.sqrt(np.mean(rm ** 2)) / np.sqrt(np.mean(np.square(b))))}
        out[n] = e
    pairs = {}
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            both = [r for r in runs if a in r["doc"]["estimators"] and b in r["doc"]["estimators"]]
            pa = [mcs.flatten(r["doc"]["estimators"][a]) for r in both]
            pb = [mcs.flatten(r["doc"]["estimators"][b]) for r in both]
            pairs[f"{a}-{b}"] = mcs.paired(pa, pb)
    return {"estimators": out, "paired": pairs}


def gating_totals(res: list) -> dict:
    """Counts summed over runs, with the rates they give."""
    out = {}
    keys = ("outliers_injected", "outliers_seen", "outliers_rejected", "outliers_fused",
            "good_seen", "good_rejected", "unmatched_updates")
    for s in sorted({s for x in res for s in x.get("gating", {})}):
        g = [x["gating"][s] for x in res if s in x.get("gating", {})]
        t = {k: int(sum(v.get(k) or 0 for v in g)) for k in keys}
        t["outlier_rejection_rate"] = t["outliers_rejected"] / t["outliers_seen"] if t["outliers_seen"] else None
        t["good_rejected_rate"] = t["good_rejected"] / t["good_seen"] if t["good_seen"] else None
        exp = [v["good_rejected_expected_rate"] for v in g if v.get("good_rejected_expected_rate") is not None]
        t["good_rejected_expected_rate"] = float(np.mean(exp)) if exp else None
        out[s] = t
    return out


# --- printing -----------------------------------------------------------------------

MAIN_STATS = (("E(error)", "mean"), ("sigma(error)", "std"), ("Max", "max"), ("RMSE", "rmse"),
              ("median", "median"), ("min", "min"), ("RMSE N", "rmse_axis[0]"), ("RMSE E", "rmse_axis[1]"),
              ("RMSE D", "rmse_axis[2]"), ("ANEES (3)", "anees"), ("ANEES full", "anees_full.average"),
              ("CRLB RMSE", "crlb.rmse"), ("RMSE/CRLB", "crlb.ratio"))


def statistics_table(summary: dict) -> str:
    est = summary["estimators"]
    names = list(est)
    pair = next(iter(summary["paired"]), None)
    header = ["statistic"] + [f"{n} mean [95% CI]" for n in names]
    if pair:
        header.append(f"{pair} [95% CI]")
    header += [f"thesis {est[n]['algorithm'].upper()}" for n in names if est[n].get("thesis")]
    rows = [header]
    for label, key in MAIN_STATS:
        if not any(key in est[n]["statistics"] for n in names):
            continue
        row = [label] + [format_mean_ci(est[n]["statistics"].get(key)) for n in names]
        if pair:
            row.append(format_mean_ci(summary["paired"][pair].get(key)))
        row += [f"{est[n]['thesis'][key]:.4f}" if key in est[n]["thesis"] else "-"
                for n in names if est[n].get("thesis")]
        rows.append(row)
    return markdown_table(rows)


def consistency_table(summary: dict) -> str:
    rows = [["estimator", "quantity", "dof", "average", "95% chi2 (N_eff)", "inside", "runs: mean [95% CI]",
             "nominal chi2 (N)", "per-epoch inside"]]
    for n, e in summary["estimators"].items():
        items = [("NEES pos", e["nees"])]
        if "nees_full" in e:
            items.append(("NEES full", e["nees_full"]))
        items += [(f"NIS {s}", v) for s, v in e["nis"].items()]
        for label, v in items:
            if v.get("average") is None:
                continue
            epi = e["nees_epochwise"] if label == "NEES pos" else {}
            rows.append([n, label, f"{v['dof']:.0f}", f"{v['average']:.3f}",
                         format_interval(v["interval_n_eff"]), "yes" if v["inside_n_eff"] else "NO",
                         f"{v['run_mean']:.3f} " + format_interval(v["run_ci"]),
                         format_interval(v["interval_nominal"]),
                         f"{epi['fraction_inside']:.2f} of {epi['epochs']} (M={epi['runs_per_epoch']})"
                         if epi.get("fraction_inside") is not None else "-"])
    return markdown_table(rows)


def gating_table(summary: dict) -> str:
    rows = [["estimator", "sensor", "outliers rejected/seen", "good rejected/seen", "rate (expected)"]]
    for n, e in summary["estimators"].items():
        for s, g in e["gating"].items():
            rate = g["good_rejected_rate"]
            exp = g["good_rejected_expected_rate"]
            rows.append([n, s, f"{g['outliers_rejected']}/{g['outliers_seen']}",
                         f"{g['good_rejected']}/{g['good_seen']}",
                         "-" if rate is None else f"{rate:.4f} ({exp:.4f})" if exp is not None else f"{rate:.4f}"])
    return markdown_table(rows) if len(rows) > 1 else "(no gating data)"


def print_summary(doc: dict, out=sys.stdout):
    print(f"\n{doc['scenario']}{' ' + as_arguments(doc['overrides']) if doc['overrides'] else ''}: "
          f"{doc['runs_ok']} runs (seeds {doc['seeds'][0]}..{doc['seeds'][-1]}), "
          f"{doc['duration_s'] if doc['duration_s'] is not None else 'scenario'} s each, "
          f"{doc['jobs']} jobs, {doc['wall_time_s']:.1f} s wall", file=out)
    print("\nPosition error (m) over runs: mean of the per-run statistic and its 95% t-interval:", file=out)
    print(statistics_table(doc), file=out)
    print("\nConsistency over runs (chi-square intervals: see docs/results.md):", file=out)
    print(consistency_table(doc), file=out)
    print("\nGating over all runs:", file=out)
    print(gating_table(doc), file=out)
    for n, e in doc["estimators"].items():
        c = e.get("crlb")
        if c:
            print(f"PCRLB {n}: bound RMSE {format_mean_ci(c['bound_rmse'])} m, "
                  f"RMSE/bound {format_mean_ci(c['ratio'], 3)}", file=out)


# --- driver -------------------------------------------------------------------------

def run(scenario: pathlib.Path, runs: int, jobs: int, seed0: int, duration, sets: list, skip: float,
        keep: bool, workdir: pathlib.Path, progress=True, with_crlb=True, cluster: str | None = None) -> dict:
    """Every seed through run_one on `jobs` local processes, or on the Dask cluster whose
    scheduler is at `cluster` (montecarlo/executors.py), then the statistics over runs."""
    derived = derived_scenario(scenario, sets, workdir)
    seeds = list(range(seed0, seed0 + runs))
    results, failed = [], []
    t0 = time.monotonic()
    bar = Progress(runs) if progress else None
    with executors.seed_pool("kfloc_py.montecarlo.runner:run_one", derived, workdir, jobs, cluster) as pool:
        jobs = pool.slots
        futs = {pool.submit(s, duration, skip, keep, with_crlb): s for s in seeds}
        for f in concurrent.futures.as_completed(futs):
            try:
                results.append(f.result())
                note = ""
            except Exception as e:  # a failed run is reported, the others still count
                failed.append({"seed": futs[f], "error": str(e)})
                note = f"seed {futs[f]} FAILED"
            if bar:
                bar.step(note)
    wall = time.monotonic() - t0
    results.sort(key=lambda r: r["seed"])
    doc = {"schema": SCHEMA, "scenario": str(scenario), "overrides": list(sets), "runs": runs,
           "runs_ok": len(results), "seeds": seeds, "seed0": seed0, "duration_s": duration, "skip_s": skip,
           "jobs": jobs, "cluster": cluster, "wall_time_s": wall,
           "stage_wall_s": {k: float(np.sum([r["wall"][k] for r in results])) for k in ("generate", "replay", "evaluate")}
           if results else {},
           "stage_cpu_s": {k: float(np.sum([r["cpu"][k] for r in results])) for k in ("generate", "replay", "evaluate")}
           if results else {},
           "failed": failed}
    if results:
        doc.update(summarize(results))
        doc["per_run"] = [{"seed": r["seed"], "estimators": {
            n: {k: x.get(k) for k in ("rmse", "mean", "std", "max", "anees")} |
               {"crlb_ratio": (x.get("crlb") or {}).get("ratio")}
            for n, x in r["doc"]["estimators"].items()}} for r in results]
    return doc


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="montecarlo", description=__doc__)
    p.add_argument("scenario", metavar="SCENARIO", type=pathlib.Path, help="scenario YAML, e.g. config/underwater.yaml")
    p.add_argument("--runs", type=int, required=True, metavar="N", help="number of seeds")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, metavar="J",
                   help="parallel runs (default: all cores)")
    p.add_argument("--json", metavar="FILE", help="write every number as JSON (docs/results.md)")
    p.add_argument("--duration", type=float, metavar="S", help="simulated seconds per run (default: the scenario's)")
    p.add_argument("--seed0", type=int, default=1, metavar="K", help="seeds K..K+N-1 (default 1)")
    p.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scenario key in a temporary copy (repeatable), e.g. sensors.outliers=false")
    p.add_argument("--unset", dest="sets", action="append", type=unset, metavar="KEY",
                   help="remove a scenario key in the copy (repeatable), e.g. estimator.sensors.usbl "
                        "to leave a sensor out of the estimator")
    p.add_argument("--skip", type=float, default=0.0, metavar="S",
                   help="leave out each estimator's first S seconds (as scripts/evaluate --skip)")
    p.add_argument("--keep", action="store_true", help="keep the temporary directory with the logs")
    p.add_argument("--no-crlb", action="store_true", help="skip the Cramer-Rao bound (a quarter of the evaluation time)")
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--cluster", metavar="ADDRESS",
                   help="run the seeds on the Dask distributed cluster whose scheduler is at ADDRESS "
                        "(tcp://host:8786; docs/results.md) instead of --jobs local processes")
    args = p.parse_args(argv)
    if args.cluster and args.keep:
        p.error("--keep cannot be used with --cluster (each seed's logs are on its worker)")
    if args.runs < 1 or args.jobs < 1:
        p.error("--runs and --jobs must be >= 1")
    if args.duration is not None and not args.duration > 0:
        p.error("--duration must be > 0")
    if not args.scenario.is_file():
        print(f"montecarlo: {args.scenario}: no such file", file=sys.stderr)
        return 2
    workdir = pathlib.Path(tempfile.mkdtemp(prefix="kfloc-montecarlo-"))
    try:
        doc = run(args.scenario, args.runs, args.jobs, args.seed0, args.duration, args.sets, args.skip,
                  args.keep, workdir, progress=not args.no_progress,
                  with_crlb=not args.no_crlb, cluster=args.cluster)
    except (OSError, ValueError, RuntimeError, yaml.YAMLError) as e:
        print(f"montecarlo: {e}", file=sys.stderr)
        shutil.rmtree(workdir, ignore_errors=True)
        return 2
    finally:
        if args.keep:
            print(f"montecarlo: logs kept in {workdir}", file=sys.stderr)
        else:
            shutil.rmtree(workdir, ignore_errors=True)
    for f in doc["failed"]:
        print(f"montecarlo: {f['error']}", file=sys.stderr)
    if doc["runs_ok"]:
        print_summary(doc)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(finite_or_null(doc), f, indent=1, allow_nan=False)
    return 0 if not doc["failed"] else 1


if __name__ == "__main__":
    sys.exit(main())
