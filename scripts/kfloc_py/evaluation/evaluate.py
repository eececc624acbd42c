"""scripts/evaluate: the thesis' error statistics, consistency (NEES, NIS), gating
quality, latency and the Cramer-Rao bound of every estimator in lcm-logs; optional
JSON (schema in docs/evaluation.md), Markdown report with plots, TUM export."""
from __future__ import annotations

import argparse
import dataclasses
import json
import pathlib
import sys

import numpy as np

from ..common import stats
from ..common.jsonio import finite_or_null, json_default
from ..logs import reader
from ..logs.truth import Truth
from ..sensors import design as sensor_design, kinds, samples as sensor_samples
from . import consistency, crlb, estimates, innovations, inputs, latency, tables, thesis, transport, tum

SCHEMA = "kfloc.evaluation/1"


@dataclasses.dataclass
class Options:
    skip: float = 0.0                 # s after an estimator's first estimate left out
    crlb: bool = True
    crlb_accel_sigma: float | None = None   # m/s^2/sqrt(Hz); scenario's, else 0.05
    crlb_p0_position: float = 1.0     # m, sd of the bound's prior on position
    crlb_p0_velocity: float = 0.1     # m/s
    crlb_include_correlated: bool = False


@dataclasses.dataclass
class EstimatorSeries:
    """Per-epoch arrays that the report plots (not part of the JSON)."""
    name: str
    est: estimates.EstimateSeries
    idx: np.ndarray
    truth_at: Truth
    err: np.ndarray
    nees_pos: np.ndarray
    nees_full: np.ndarray | None
    innov: dict
    crlb_pos_sd: np.ndarray | None = None


def _scenario(log):
    ch = log.channel("SIM_SCENARIO")
    if ch is None or not ch.messages:
        return None, {}
    m = ch.messages[0]
    return m, sensor_design.parse_scenario(m.resolved_yaml)


def evaluate_estimator(log, ch, truth, opts) -> tuple[dict, EstimatorSeries]:
    est = estimates.load_estimates(ch)
    name = ch.name[len("EST_"):]
    t = est.t
    inside = truth.covers(t)
    after_skip = t >= t[0] + opts.skip
    idx = np.flatnonzero(inside & after_skip)
    if len(idx) == 0:
        raise ValueError(f"{ch.name}: no estimate inside the truth's time span")
    tr = truth.at(t[idx])
    err = est.position[idx] - tr.position
    res = {"channel": ch.name, "filter": est.filter, "algorithm": est.algorithm, "model": est.model,
           "n_estimates": int(len(est.utime)), "n_evaluated": int(len(idx)),
           "dropped_outside_truth": int((~inside).sum()), "dropped_invalid": est.dropped_invalid,
           "dropped_duplicate_utime": est.dropped_duplicate, "skip_s": opts.skip,
           "t_start": float(t[idx[0]]), "t_end": float(t[idx[-1]])}
    res.update(stats.error_statistics(err))

    nees_pos, pos_dof = consistency.position_nees(err, est.position_cov[idx])
    s = consistency.summary(nees_pos, pos_dof)
    res["anees"], res["anees_dof"] = s.get("average"), pos_dof
    res["anees_interval"], res["anees_n_eff"] = s.get("interval"), s.get("n_eff")
    res["anees_interval_n_eff"], res["nees_fraction_inside"] = s.get("interval_n_eff"), s.get("fraction_inside")
    res["nees_invalid"] = s.get("invalid")

    full = estimates.state_error(est, idx, tr)
    nees_full = None
    if full is not None:
        full_err, cols = full
        names = [est.state_names[j] for j in cols]
        nees_full = consistency.nees(full_err, est.cov[idx][:, cols][:, :, cols])
        f = consistency.summary(nees_full, len(cols))
        res["anees_full"] = {"state_names": names, "dof": len(cols),
                             "average": f.get("average"), "interval": f.get("interval"),
                             "n_eff": f.get("n_eff"), "interval_n_eff": f.get("interval_n_eff"),
                             "fraction_inside": f.get("fraction_inside")}
    else:
        res["anees_full"] = {"state_names": est.state_names, "average": None,
                             "reason": "state names without a known truth counterpart"}

    innov = {}
    ich = log.channel("INNOV_" + name)
    if ich is not None:
        innov, invalid = innovations.load_innovations(ich)
        res["nis"], res["gating"] = innovations.nis_and_gating(log, innov)
        res["innovations_invalid"] = invalid
    else:
        res["nis"], res["gating"] = {}, {}

    res["inputs"] = inputs.input_counts(log.channel("STATUS_" + name))
    res["transport"] = transport.transport_delay(log, name)
    res["latency"] = {"processing": latency.processing(log.channel("STATUS_" + name)),
                      "end_to_end": latency.end_to_end(log, est.utime[idx], est.receive_us[idx])}
    ref = thesis.reference_for(est.model, est.algorithm)
    res["thesis"] = ref
    return res, EstimatorSeries(name, est, idx, tr, err, nees_pos, nees_full, innov)


def _bias_summary(biases: list) -> str:
    """The bound's error states in one phrase, e.g. "error states: ahrs attitude x3 (bias),
    depth (bias), range1+range2+range3+range4 (correlated)"."""
    if not biases:
        return "no error states"
    names = {}
    for b in biases:
        who = "ahrs attitude" if b["attitude_axis"] is not None else "+".join(b["sensors"])
        key = f"{who} ({b['source']})"
        names[key] = names.get(key, 0) + 1
    return "error states: " + ", ".join(k if n == 1 else f"{k} x{n}" for k, n in names.items())


def add_crlb(log, truth, scenario, series: list, results: dict, opts) -> dict | None:
    designs = sensor_design.sensor_designs(scenario)
    meas_t = {}
    for n in crlb.bound_sensors(sensor_samples.sensor_names(log)):  # (not decoding the AHRS: no use)
        ch = log.channel(kinds.sensor_channel(n))
        if ch is not None:
            meas_t[n] = ch.columns()["utime"].astype(float) * 1e-6
    meas = crlb.measurement_list(meas_t, designs, opts.crlb_include_correlated)
    if not meas:
        return None
    turn_psd = np.zeros((3, 3))
    if opts.crlb_accel_sigma is not None:
        Sa, source = np.eye(3) * opts.crlb_accel_sigma ** 2, "command line"
    else:
        section = sensor_design.estimator_section(scenario)
        Sa, source = sensor_design.estimator_process_noise(scenario), f"{section}.process.acceleration_noise"
        if Sa is not None:
            k = sensor_design.estimator_turn_noise(scenario)
            turn_psd = np.outer(k, k)
    if Sa is None:
        Sa, source = np.eye(3) * 0.05 ** 2, "default (0.05 m/s^2/sqrt(Hz))"
    all_t = np.unique(np.concatenate([s.est.t[s.idx] for s in series]))
    all_t = all_t[truth.covers(all_t)]
    # The bound starts with its prior at the start of the truth and takes every measurement
    # from there, as the estimators can: they initialise from the first ones (0.2 s of ranges
    # under water) before their first estimate. Starting it at that estimate instead left
    # those measurements out and put the 1 m prior where the estimators already had a fix:
    # the "bound" was then above their own error for the first seconds.
    t0 = truth.t[0]
    meas = [m for m in meas if truth.t[0] <= m[0] <= truth.t[-1]]
    P0 = np.diag([opts.crlb_p0_position ** 2] * 3 + [opts.crlb_p0_velocity ** 2] * 3)
    # The t_gap terms are states unless they were added to R as white noise instead.
    biases = crlb.bias_states(designs, set(meas_t), correlated=not opts.crlb_include_correlated)
    P = crlb.bound(truth, meas, all_t, Sa, P0, t0=t0, biases=biases, turn_psd=turn_psd)
    pos_var = np.trace(P[:, :3, :3], axis1=1, axis2=2)
    info = {"accel_psd": Sa.tolist(), "accel_psd_source": source,
            "p0_position": opts.crlb_p0_position, "p0_velocity": opts.crlb_p0_velocity,
            "include_correlated": opts.crlb_include_correlated,
            "biases": [dataclasses.asdict(b) for b in biases],
            "sensors": sorted({n for n in meas_t if n in designs}),
            "rmse": float(np.sqrt(np.mean(pos_var)))}
    if np.any(turn_psd > 0):   # only then: the JSON of a model without it is unchanged
        # k^2 for the same k on every axis (as before per-axis k), else k k'
        same = np.all(turn_psd == turn_psd[0, 0])
        info["turn_psd"] = float(turn_psd[0, 0]) if same else turn_psd.tolist()
    for s in series:
        k = np.searchsorted(all_t, s.est.t[s.idx])
        ok = (k < len(all_t))
        k = np.clip(k, 0, len(all_t) - 1)
        s.crlb_pos_sd = np.where(ok, np.sqrt(pos_var[k]), np.nan)
        b = float(np.sqrt(np.nanmean(s.crlb_pos_sd ** 2)))
        r = results[s.name]
        r["crlb"] = {"rmse": b, "ratio": r["rmse"] / b if b > 0 else None}
    return info


def evaluate_log(path, opts: Options):
    log = reader.read_log(path)
    tch = log.channel("SIM_TRUTH")
    if tch is None or not len(tch.columns()["utime"]):
        raise ValueError(f"{path}: no SIM_TRUTH: nothing to evaluate against")
    truth = Truth.from_channel(tch)
    sc_msg, scenario = _scenario(log)
    results, series = {}, []
    for name, ch in sorted(log.of_type("estimate_t").items()):
        if not name.startswith("EST_") or not len(ch.columns()["utime"]):  # (all corrupt: as if absent)
            continue
        r, s = evaluate_estimator(log, ch, truth, opts)
        results[s.name] = r
        series.append(s)
    crlb_info = None
    if opts.crlb and series and scenario:
        crlb_info = add_crlb(log, truth, scenario, series, results, opts)
    doc = {"path": str(path), "clock": log.clock,
           "scenario": None if sc_msg is None else {"name": sc_msg.name, "path": sc_msg.path, "seed": sc_msg.seed},
           "duration_s": float(truth.t[-1] - truth.t[0]), "undecodable": log.undecodable,
           "estimators": results, "crlb": crlb_info}
    return doc, series, truth


def combine(docs: list) -> dict:
    """Statistics over several logs: epochs pooled per estimator name; the ANEES over
    runs (each run's ANEES is one independent sample) with its chi-square interval."""
    names = sorted({n for d in docs for n in d["estimators"]})
    out = {}
    for n in names:
        rs = [d["estimators"][n] for d in docs if n in d["estimators"]]
        N = sum(r["n"] for r in rs)
        ms = np.array([r["rmse"] for r in rs])
        out[n] = {"runs": len(rs), "n": N,
                  "rmse_pooled": float(np.sqrt(sum(r["rmse"] ** 2 * r["n"] for r in rs) / N)),
                  "rmse_mean": float(np.mean(ms)), "rmse_std": float(np.std(ms)),
                  "mean": float(sum(r["mean"] * r["n"] for r in rs) / N),
                  "max": float(max(r["max"] for r in rs))}
        an = [r["anees"] for r in rs if r.get("anees") is not None]
        if an:
            out[n]["anees_over_runs"] = float(np.mean(an))
            dof = rs[0].get("anees_dof", 3)
            out[n]["anees_over_runs_interval"] = stats.chi2_average_interval(len(an), dof)
    return out


# --- printing ----------------------------------------------------------------------

def print_doc(doc, out=sys.stdout):
    sc = doc["scenario"]
    print(f"\n{doc['path']}  ({doc['clock']} log, {doc['duration_s']:.1f} s of truth"
          + (f", scenario {sc['name']} seed {sc['seed']})" if sc else ")"), file=out)
    if not doc["estimators"]:
        print("no EST_* channels", file=out)
        return
    print("\nPosition error (m), like the thesis' Table 3.11:", file=out)
    print(tables.table_3_11(doc), file=out)
    print("\nNIS per sensor and gating against the injected outliers:", file=out)
    print(tables.nis_table(doc), file=out)
    print("\nWhat each sensor's messages became (the estimator's last status; docs/estimator-inputs.md):",
          file=out)
    print(tables.inputs_table(doc), file=out)
    print("\nLatency:", file=out)
    print(tables.latency_table(doc), file=out)
    if any(r.get("transport") for r in doc["estimators"].values()):
        print("\nTransport delay (estimator receive - logger receive, ms; the link's delay when the "
              "logger runs on the sending host):", file=out)
        print(tables.transport_table(doc), file=out)
    if doc["crlb"]:
        c = doc["crlb"]
        sa = np.sqrt(np.diag(c["accel_psd"]))
        print(f"\nPCRLB: sensors {', '.join(c['sensors'])}; acceleration sd {np.array2string(sa, precision=3)} "
              f"m/s^2/sqrt(Hz) from {c['accel_psd_source']}; prior sd {c['p0_position']:g} m / "
              f"{c['p0_velocity']:g} m/s at the truth's start; {_bias_summary(c['biases'])}; "
              f"bound position RMSE {c['rmse']:.4f} m", file=out)
    print("\nANEES intervals: (N) assumes independent epochs, valid for averages over independent runs; "
          "(N_eff) accounts for the autocorrelation within this run.", file=out)


def export_tum(directory, log_index, doc, series, truth):
    d = pathlib.Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    prefix = f"run{log_index}_" if log_index is not None else ""
    files = {}
    for s in series:
        t = s.est.t[s.idx]
        # The orientation the estimator published (estimate_t.attitude).
        att = s.est.attitude[s.idx].copy()
        tpath, epath = d / f"{prefix}truth_{s.name}.tum", d / f"{prefix}{s.name}.tum"
        tum.write(tpath, t, s.truth_at.position, s.truth_at.attitude)
        tum.write(epath, t, s.est.position[s.idx], att)
        files[s.name] = {"truth": str(tpath), "estimate": str(epath)}
    return files


def to_json(docs, combined):
    return {"schema": SCHEMA, "logs": docs, "combined": combined}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="evaluate", description=__doc__)
    p.add_argument("logs", nargs="+", metavar="LOG")
    p.add_argument("--json", metavar="FILE", help="write every number as JSON (docs/evaluation.md)")
    p.add_argument("--report", metavar="DIR", help="write a Markdown report with PNG plots")
    p.add_argument("--tum", metavar="DIR", help="write truth and each estimate as TUM files")
    p.add_argument("--skip", type=float, default=0.0, metavar="S",
                   help="leave out each estimator's first S seconds (warm-up); default 0: nothing")
    p.add_argument("--no-crlb", action="store_true", help="skip the Cramer-Rao bound")
    p.add_argument("--crlb-accel-sigma", type=float, metavar="Q",
                   help="bound's white-acceleration sd, m/s^2/sqrt(Hz) (default: scenario, else 0.05)")
    p.add_argument("--crlb-p0", type=float, nargs=2, default=[1.0, 0.1], metavar=("POS", "VEL"),
                   help="bound's prior sd of position (m) and velocity (m/s); default 1 0.1")
    p.add_argument("--crlb-include-correlated", action="store_true",
                   help="add the correlated term's variance to the bound's white noise")
    args = p.parse_args(argv)
    opts = Options(skip=args.skip, crlb=not args.no_crlb, crlb_accel_sigma=args.crlb_accel_sigma,
                   crlb_p0_position=args.crlb_p0[0], crlb_p0_velocity=args.crlb_p0[1],
                   crlb_include_correlated=args.crlb_include_correlated)
    docs, all_series = [], []
    for i, path in enumerate(args.logs):
        try:
            doc, series, truth = evaluate_log(path, opts)
        except (OSError, ValueError) as e:
            print(f"evaluate: {e}", file=sys.stderr)
            return 2
        print_doc(doc)
        if args.tum:
            doc["tum"] = export_tum(args.tum, i if len(args.logs) > 1 else None, doc, series, truth)
        docs.append(doc)
        all_series.append((doc, series, truth))
    combined = combine(docs) if len(docs) > 1 else None
    if combined:
        print("\nOver all logs:", file=sys.stdout)
        for n, c in combined.items():
            print(f"  {n}: {c['runs']} runs, pooled RMSE {c['rmse_pooled']:.4f} m, "
                  f"run RMSE {c['rmse_mean']:.4f} +- {c['rmse_std']:.4f}", file=sys.stdout)
    if args.report:
        from . import report  # matplotlib only when asked for
        path = report.write(args.report, all_series, combined)
        print(f"\nreport: {path}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(finite_or_null(to_json(docs, combined)), f, indent=1, default=json_default,
                      allow_nan=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
