"""Paired comparison of two Monte Carlo runs over the same seeds.

    scripts/montecarlo compare BASELINE.json CANDIDATE.json [--estimator EKF] [--json OUT]

BASELINE and CANDIDATE are `scripts/montecarlo --json` files of the same scenario and seeds
with one setting changed (e.g. a fixed range R against the adaptive one). Both sides of each
difference come from the same sensor data, so the seed-to-seed variation cancels: per
statistic of each run (RMSE, mean, max, ANEES) the difference baseline - candidate over the
seeds both hold, its 95 % t-interval (run_statistics.paired) and the relative change of the
means. A difference > 0 means the candidate is lower (better, for the error statistics).
"""
from __future__ import annotations

import argparse
import json
import sys

from . import run_statistics as mcs

STATISTICS = ("rmse", "mean", "max", "anees")


def paired_by_seed(base: dict, cand: dict, estimator: str) -> dict:
    """statistic -> {"baseline", "candidate": means, "difference": t-interval of base - cand,
    "relative": (base - cand) / base, "runs"} over the seeds both files ran."""
    def runs(doc):
        return {r["seed"]: r["estimators"][estimator] for r in doc["per_run"]
                if estimator in r.get("estimators", {})}
    a, b = runs(base), runs(cand)
    seeds = sorted(set(a) & set(b))
    if not seeds:
        raise ValueError(f"no seed has estimator {estimator!r} in both files")
    pa, pb = [a[s] for s in seeds], [b[s] for s in seeds]
    diff = mcs.paired(pa, pb)
    out = {}
    for k in STATISTICS:
        if k not in diff:
            continue
        ma = mcs.t_interval([r.get(k) for r in pa])["mean"]
        mb = mcs.t_interval([r.get(k) for r in pb])["mean"]
        out[k] = {"baseline": ma, "candidate": mb, "difference": diff[k],
                  "relative": (ma - mb) / ma if ma else None, "runs": len(seeds)}
    return {"seeds": seeds, "estimator": estimator, "statistics": out}


def render(result: dict, base_name: str, cand_name: str) -> str:
    lines = [f"{result['estimator']}, {len(result['seeds'])} seeds ({result['seeds'][0]}.."
             f"{result['seeds'][-1]}): baseline {base_name}, candidate {cand_name}",
             "| statistic | baseline | candidate | baseline - candidate [95% CI] | relative |",
             "|---|---|---|---|---|"]
    for k, s in result["statistics"].items():
        d = s["difference"]
        lines.append(f"| {k} | {s['baseline']:.4f} | {s['candidate']:.4f} | {d['mean']:+.4f} "
                     f"[{d['ci'][0]:+.4f}, {d['ci'][1]:+.4f}] | {100 * s['relative']:+.1f} % |")
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="scripts/montecarlo compare", description=__doc__.splitlines()[0])
    p.add_argument("baseline", help="scripts/montecarlo --json file")
    p.add_argument("candidate", help="scripts/montecarlo --json file, same seeds")
    p.add_argument("--estimator", default="EKF", help="estimator name in both files (default EKF)")
    p.add_argument("--json", help="write the comparison as JSON")
    args = p.parse_args(argv)
    try:
        with open(args.baseline) as f:
            base = json.load(f)
        with open(args.candidate) as f:
            cand = json.load(f)
        result = paired_by_seed(base, cand, args.estimator)
    except (OSError, ValueError, KeyError) as e:
        print(f"scripts/montecarlo compare: {e}", file=sys.stderr)
        return 1
    print(render(result, args.baseline, args.candidate))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
