"""The Markdown tables of docs/results.md from the JSON files of scripts/montecarlo.

    scripts/montecarlo tables DIR

reads DIR/main50.json (the Table 3.11 run), DIR/{base,clean,nocorr,noout}300.json (the
noise-switch comparison) and DIR/sweep_<q>.json (the process-noise sweep) - the commands
that write them are in docs/results.md, "Regenerating" - and prints every table; a
missing file leaves its table out."""
from __future__ import annotations

import json
import pathlib
import sys

import numpy as np

from ..common.formatting import format_interval, format_mean_ci, markdown_table
from . import run_statistics as mcs
from .overrides import as_arguments


def _load(d: pathlib.Path, name: str):
    p = d / f"{name}.json"
    return json.loads(p.read_text()) if p.is_file() else None


def _names(doc):
    return list(doc["estimators"])


def table_3_11(doc) -> str:
    names = _names(doc)
    pair = next(iter(doc["paired"]))
    rows = [["statistic"] + [c for n in names for c in (f"thesis {n}", f"ours {n}: mean [95% CI]")]
            + [f"{pair} (paired)"]]
    for label, key in (("E(error)", "mean"), ("sigma(error)", "std"), ("Max", "max"), ("RMSE", "rmse"),
                       ("median", "median"), ("RMSE N", "rmse_axis[0]"), ("RMSE E", "rmse_axis[1]"),
                       ("RMSE D", "rmse_axis[2]")):
        row = [label]
        for n in names:
            t = doc["estimators"][n].get("thesis") or {}
            row += [f"{t[key]:.4f}" if key in t else "-",
                    format_mean_ci(doc["estimators"][n]["statistics"].get(key))]
        rows.append(row + [format_mean_ci(doc["paired"][pair].get(key), 5)])
    return markdown_table(rows)


def consistency_table(doc) -> str:
    rows = [["estimator", "quantity", "dof", "average (all epochs)", "95% chi2, N_eff", "inside",
             "per-run mean [95% t]", "per-epoch average inside chi2(Mk)/M"]]
    for n, e in doc["estimators"].items():
        items = [("NEES position", e["nees"])]
        if "nees_full" in e:
            items.append(("NEES full state", e["nees_full"]))
        items += [(f"NIS {s}", v) for s, v in e["nis"].items()]
        for label, v in items:
            ep = e["nees_epochwise"] if label == "NEES position" else None
            rows.append([n, label, f"{v['dof']:.0f}", f"{v['average']:.3f}", format_interval(v["interval_n_eff"]),
                         "yes" if v["inside_n_eff"] else "no",
                         f"{v['run_mean']:.3f} {format_interval(v['run_ci'])}",
                         f"{ep['fraction_inside']:.2f} of {ep['epochs']} epochs, M = {ep['runs_per_epoch']}, "
                         f"{format_interval(ep['interval'])}" if ep else ""])
    return markdown_table(rows)


def crlb_table(doc) -> str:
    rows = [["estimator", "RMSE mean [95% CI]", "PCRLB RMSE", "RMSE / PCRLB per run, mean [95% CI]"]]
    for n, e in doc["estimators"].items():
        c = e.get("crlb")
        if c:
            rows.append([n, format_mean_ci(e["statistics"]["rmse"]), format_mean_ci(c["bound_rmse"]),
                         format_mean_ci(c["ratio"], 3)])
    return markdown_table(rows) if len(rows) > 1 else "(no CRLB in this run)"


def gating_table(doc) -> str:
    rows = [["estimator", "sensor", "outliers rejected / seen", "good rejected / seen", "rate (consistent filter)"]]
    for n, e in doc["estimators"].items():
        for s, g in e["gating"].items():
            rows.append([n, s, f"{g['outliers_rejected']} / {g['outliers_seen']}",
                         f"{g['good_rejected']} / {g['good_seen']}",
                         f"{g['good_rejected_rate']:.4f} ({g['good_rejected_expected_rate']:.4f})"
                         if g["good_rejected_rate"] is not None and g["good_rejected_expected_rate"] is not None
                         else "-"])
    return markdown_table(rows)


def _per_run(doc, name, key):
    return {r["seed"]: r["estimators"][name].get(key) for r in doc.get("per_run", []) if name in r["estimators"]}


def comparison_table(docs: dict, reference: str = "clean300") -> str:
    """Noise switches on the same seeds: RMSE, max, ANEES, depth NIS and the RMSE ratio to
    the clean case (ratio of the means, and the per-seed ratio's t-interval)."""
    ref = docs.get(reference)
    rows = [["case", "estimator", "RMSE mean [95% CI]", "RMSE / clean: of means; per seed [95% CI]",
             "Max mean", "ANEES (3) all epochs", "ANIS depth"]]
    for case, doc in docs.items():
        if doc is None:
            continue
        for n, e in doc["estimators"].items():
            st = e["statistics"]
            ratio = "-"
            if ref is not None and n in ref["estimators"]:
                a, b = _per_run(doc, n, "rmse"), _per_run(ref, n, "rmse")
                seeds = sorted(set(a) & set(b))
                per_seed = mcs.t_interval([a[s] / b[s] for s in seeds])
                ratio = (f"{st['rmse']['mean'] / ref['estimators'][n]['statistics']['rmse']['mean']:.3f}; "
                         f"{format_mean_ci(per_seed, 3)}")
            nis_d = e["nis"].get("depth", {})
            rows.append([case, n, format_mean_ci(st["rmse"]), ratio, f"{st['max']['mean']:.3f}",
                         f"{e['nees']['average']:.3f}", f"{nis_d.get('average', float('nan')):.3f}"])
    return markdown_table(rows)


def sweep_table(docs: dict) -> str:
    rows = [["acceleration_noise (m/s^1.5)", "estimator", "RMSE mean [95% CI]", "ANEES (3) [95% t over runs]",
             "95% chi2, N_eff", "ANEES full (6)", "ANIS dvl (3)", "ANIS range1 (1)"]]
    for q, doc in docs.items():
        if doc is None:
            continue
        for n, e in doc["estimators"].items():
            rows.append([q, n, format_mean_ci(e["statistics"]["rmse"]),
                         f"{e['nees']['average']:.3f} {format_interval(e['nees']['run_ci'])}",
                         format_interval(e["nees"]["interval_n_eff"]),
                         f"{e['nees_full']['average']:.3f}" if "nees_full" in e else "-",
                         f"{e['nis'].get('dvl', {}).get('average', float('nan')):.3f}",
                         f"{e['nis'].get('range1', {}).get('average', float('nan')):.3f}"])
    return markdown_table(rows)


def header(doc) -> str:
    return (f"`{doc['scenario']}`{' ' + as_arguments(doc['overrides']) if doc['overrides'] else ''}: "
            f"{doc['runs_ok']} runs, seeds {doc['seeds'][0]}..{doc['seeds'][-1]}, "
            f"{str(doc['duration_s']) + ' s' if doc['duration_s'] else 'the scenario duration'} each; wall {doc['wall_time_s']:.0f} s with {doc['jobs']} jobs")


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    d = pathlib.Path(argv[0])
    main50 = _load(d, "main50")
    if main50:
        print("## Table 3.11\n\n" + header(main50) + "\n\n" + table_3_11(main50))
        print("\n## Consistency\n\n" + consistency_table(main50))
        print("\n## PCRLB\n\n" + crlb_table(main50))
        print("\n## Gating\n\n" + gating_table(main50))
    cases = {c: _load(d, f"{c}300") for c in ("base", "clean", "nocorr", "noout")}
    cases = {f"{k}300": v for k, v in cases.items() if v}
    if cases:
        print("\n## Noise switches\n")
        for v in cases.values():
            print("- " + header(v))
        print("\n" + comparison_table(cases))
        if "base300" in cases:
            print("\n" + gating_table(cases["base300"]))
    sweep = {}
    for p in sorted(d.glob("sweep_*.json"), key=lambda p: float(p.stem[len("sweep_"):])):
        sweep[p.stem[len("sweep_"):]] = json.loads(p.read_text())
    if sweep:
        print("\n## Tuning sweep\n\n" + header(next(iter(sweep.values()))).split(" --set")[0] + "\n")
        print(sweep_table(sweep))
    return 0


if __name__ == "__main__":
    sys.exit(main())
