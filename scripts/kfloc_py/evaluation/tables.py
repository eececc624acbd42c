"""The tables of one evaluation document (evaluate.evaluate_log), printed by
scripts/evaluate and written into the Markdown report: position error beside the thesis'
Table 3.11, NIS and gating per sensor, latency."""
from __future__ import annotations

from ..common.formatting import format_interval, format_value, markdown_table


def table_3_11(doc) -> str:
    """Rows: statistics; columns: our estimators, then the thesis' where it has one."""
    est = doc["estimators"]
    cols = [(n, r) for n, r in est.items()]
    thesis_cols = [(f"thesis {r['algorithm'].upper()}", r["thesis"]) for n, r in cols if r.get("thesis")]
    header = ["statistic"] + [n for n, _ in cols] + [n for n, _ in thesis_cols]
    rows = [header]
    for label, key in (("E(error)", "mean"), ("sigma(error)", "std"), ("Max", "max"), ("RMSE", "rmse"),
                       ("median", "median"), ("min", "min")):
        rows.append([label] + [f"{r[key]:.4f}" for _, r in cols] +
                    [f"{t[key]:.4f}" if key in t else "-" for _, t in thesis_cols])
    for i, ax in enumerate("NED"):
        rows.append([f"RMSE {ax}"] + [f"{r['rmse_axis'][i]:.4f}" for _, r in cols] + ["-"] * len(thesis_cols))
    none = ["-"] * len(thesis_cols)
    rows.append(["ANEES (3)"] + [format_value(r.get("anees")) for _, r in cols] + none)
    rows.append(["ANEES 95%"] + [format_interval(r.get("anees_interval")) for _, r in cols] + none)
    rows.append(["  N_eff 95%"] + [format_interval(r.get("anees_interval_n_eff")) for _, r in cols] + none)
    rows.append(["ANEES full"] + [format_value(r["anees_full"].get("average")) for _, r in cols] + none)
    if any("crlb" in r for _, r in cols):
        rows.append(["CRLB RMSE"] + [format_value(r.get("crlb", {}).get("rmse")) for _, r in cols] + none)
        rows.append(["RMSE/CRLB"] + [format_value(r.get("crlb", {}).get("ratio"), 2) for _, r in cols] + none)
    rows.append(["epochs"] + [str(r["n"]) for _, r in cols] + none)
    return markdown_table(rows)


def nis_table(doc) -> str:
    rows = [["estimator", "sensor", "updates", "ANIS", "dof", "95% (N)", "95% (N_eff)", "inside",
             "outl. rej/seen", "good rej (exp.)"]]
    for n, r in doc["estimators"].items():
        for sensor, s in r["nis"].items():
            g = r["gating"].get(sensor, {})
            rows.append([n, sensor, str(s.get("updates", 0)), format_value(s.get("average"), 3),
                         format_value(s.get("dof"), 0), format_interval(s.get("interval")),
                         format_interval(s.get("interval_n_eff")), format_value(s.get("fraction_inside"), 3),
                         f"{g['outliers_rejected']}/{g['outliers_seen']}" if g else "-",
                         f"{g['good_rejected']} ({g['good_rejected_expected_rate'] * g['good_seen']:.0f})"
                         if g and g.get("good_rejected_expected_rate") is not None else "-"])
    return markdown_table(rows) if len(rows) > 1 else "(no INNOV_* channels)"


def inputs_table(doc) -> str:
    reasons = ["fused", "input_or_init", "gate", "invalid", "out_of_range", "late", "future",
               "duplicate", "unknown_id", "numeric"]
    rows = [["estimator", "sensor", "received"] + [r.replace("_", " ") for r in reasons]]
    for n, r in doc["estimators"].items():
        for sensor, c in r.get("inputs", {}).items():
            rows.append([n, sensor, str(c["received"])]
                        + ["-" if c[k] is None else str(c[k]) for k in reasons])
    return markdown_table(rows) if len(rows) > 1 else "(no STATUS_* channels)"


def transport_table(doc) -> str:
    rows = [["estimator", "sensor", "n", "p50", "p99", "max"]]
    for n, r in doc["estimators"].items():
        for sensor, d in r.get("transport", {}).items():
            if d.get("n"):
                rows.append([n, sensor, str(d["n"])] + [f"{d[k] * 1e3:.3f}" for k in ("p50", "p99", "max")])
    return markdown_table(rows)


def latency_table(doc) -> str:
    rows = [["estimator", "processing mean p50/p99 (ms)", "end-to-end p50/p90/p99/max (ms)", "method"]]
    for n, r in doc["estimators"].items():
        p = r["latency"]["processing"].get("mean_of_status", {})
        e = r["latency"]["end_to_end"]
        rows.append([n, f"{p['p50'] * 1e3:.2f} / {p['p99'] * 1e3:.2f}" if p.get("n") else "-",
                     " / ".join(f"{e[k] * 1e3:.1f}" for k in ("p50", "p90", "p99", "max")) if e.get("n") else "-",
                     e.get("method", "")])
    return markdown_table(rows)
