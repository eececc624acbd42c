"""scripts/verify-sensors: prove from a log that the generated sensor data has the
designed statistics (issue 3 item 4; the thesis validates its generator the same way,
its equation (22)). Exit code 0 when every check passes, 1 on any failure, 2 when the
log cannot be verified at all."""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from ..logs import reader
from ..logs.truth import Truth
from . import checks as sc, design, indoor_checks as ic, kinds, samples

# The sensors of the thesis' equation (22): the joint covariance of their errors.
JOINT_SENSORS = ["range1", "range2", "range3", "range4", "depth"]


def scenario_of(log) -> dict:
    ch = log.channel("SIM_SCENARIO")
    if ch is None or not ch.messages:
        raise ValueError(f"{log.path}: no SIM_SCENARIO message: the log does not name its scenario")
    return design.parse_scenario(ch.messages[0].resolved_yaml)


def verify(log, alpha: float = 0.01) -> dict:
    scenario = scenario_of(log)
    designs = design.sensor_designs(scenario)
    truth_ch = log.channel("SIM_TRUTH")
    truth = Truth.from_messages(truth_ch.messages) if truth_ch and truth_ch.messages else None
    series, checks, missing = {}, [], []
    for name in samples.sensor_names(log):
        kind = kinds.find_kind(name)
        kind_name = kind.name if kind else None
        if kind_name == "lrf" and name in designs:  # variable number of observations per scan
            scans, s = ic.load_lrf(log)
            if s is None or not len(s.utime):
                continue
            d = designs[name]
            series[name] = s
            checks += sc.timing_checks(s, d) + sc.dropout_checks(s, d) + sc.latency_checks(s, d, log.clock)
            checks += ic.lrf_checks(scans, s, d, scenario, truth)
            continue
        s = samples.load_sensor(log, name)
        if s is None or len(s.utime) == 0:
            continue
        d = designs.get(name)
        if d is None:
            checks.append(sc.Check.info(name, "design", np.nan, note="sensor not in the scenario"))
            continue
        series[name] = s
        if kind_name == "odometry":
            by_seq = {m.seq: m for m in log.channel(kinds.sensor_channel(name)).messages}
            checks += sc.timing_checks(s, d) + sc.dropout_checks(s, d)
            checks += sc.annotation_checks(s, False) + sc.latency_checks(s, d, log.clock)
            checks += ic.odometry_checks(s, d, scenario, truth, by_seq)
            continue
        checks += sc.timing_checks(s, d)
        checks += sc.dropout_checks(s, d)
        checks += sc.annotation_checks(s, bool(kind and kind.angle_channels))
        checks += sc.clean_vs_truth_check(s, d, truth)
        checks += sc.gaussian_checks(s, d)
        checks += sc.outlier_checks(s, d)
        checks += sc.correlated_checks(s, d)
        checks += sc.bias_checks(s, d)
        checks += sc.scale_factor_checks(s, d)
        checks += sc.quantization_checks(s, d)
        checks += sc.latency_checks(s, d, log.clock)
    for name in designs:
        if name not in series:
            missing.append(name)
    jc = sc.joint_covariance(series, designs, JOINT_SENSORS)
    checks += sc.joint_covariance_checks(jc)
    m = sum(c.statistical for c in checks)
    alpha_each = alpha / max(m, 1)
    for c in checks:
        c.finalize(alpha_each)
    failed = [c for c in checks if c.passed is False]
    return {"log": log.path, "clock": log.clock, "alpha": alpha, "n_statistical": m,
            "alpha_per_check": alpha_each, "checks": checks, "joint": jc,
            "designed_but_absent": missing, "failed": len(failed),
            "passed": not failed and not missing and bool(series)}


def _fmt(v):
    if v is None:
        return "-"
    if isinstance(v, float) and not np.isfinite(v):
        return "n/a"
    return f"{v:.6g}"


def print_table(result, out=sys.stdout):
    rows = [("sensor", "parameter", "measured", "designed", "accepted", "n", "result", "note")]
    for c in result["checks"]:
        acc = "-" if c.lo is None else f"[{c.lo:.6g}, {c.hi:.6g}]"
        res = {True: "PASS", False: "FAIL", None: "info"}[c.passed]
        rows.append((c.sensor, c.parameter, _fmt(c.measured), _fmt(c.designed), acc, str(c.n), res, c.note))
    widths = [max(len(r[i]) for r in rows) for i in range(7)]
    for k, r in enumerate(rows):
        print("  ".join(r[i].ljust(widths[i]) for i in range(7)) + "  " + r[7], file=out)
        if k == 0:
            print("  ".join("-" * w for w in widths), file=out)
    jc = result["joint"]
    if jc:
        print(f"\nEq. (22): sample covariance of the ({', '.join(jc['sensors'])}) errors, "
              f"outliers removed, {jc['n_error']} time-paired tuples (units m^2)", file=out)
        for label, mat in (("total error", jc["sample_error"]), ("designed total", jc["designed_total"]),
                           ("white Gaussian part", jc["sample_gaussian"]), ("designed white", jc["designed_white"])):
            print(f"  {label}:", file=out)
            if mat is None:
                print("    (too few pairs)", file=out)
                continue
            for row in np.atleast_2d(mat):
                print("    " + " ".join(f"{v:9.5f}" for v in row), file=out)
    print(f"\n{result['n_statistical']} statistical checks at alpha {result['alpha']:g} "
          f"(Bonferroni: {result['alpha_per_check']:.2g} each); clock: {result['clock']}", file=out)
    if result["designed_but_absent"]:
        print(f"designed but absent from the log: {', '.join(result['designed_but_absent'])}", file=out)
    print(("PASS" if result["passed"] else f"FAIL ({result['failed']} checks)"), file=out)


def to_json(result) -> dict:
    def mat(m):
        return None if m is None else np.asarray(m).tolist()
    jc = result["joint"]
    return {
        "schema": "kfloc.verify-sensors/1",
        "log": result["log"], "clock": result["clock"], "passed": result["passed"],
        "alpha": result["alpha"], "alpha_per_check": result["alpha_per_check"],
        "n_statistical": result["n_statistical"], "failed": result["failed"],
        "designed_but_absent": result["designed_but_absent"],
        "checks": [{"sensor": c.sensor, "parameter": c.parameter, "measured": _num(c.measured),
                    "designed": _num(c.designed), "lower": _num(c.lo), "upper": _num(c.hi), "n": c.n,
                    "method": c.method, "unit": c.unit, "passed": c.passed, "note": c.note}
                   for c in result["checks"]],
        "joint_covariance": None if not jc else {
            "sensors": jc["sensors"], "pairs": jc["n_error"],
            "sample_error": mat(jc["sample_error"]), "sample_gaussian": mat(jc["sample_gaussian"]),
            "designed_total": mat(jc["designed_total"]), "designed_white": mat(jc["designed_white"])},
    }


def _num(v):
    return None if v is None or not np.isfinite(v) else float(v)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="verify-sensors", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("log", help="lcm-log with SIM_SCENARIO, SENSOR_* and SIM_NOISE_* channels")
    p.add_argument("--json", metavar="FILE", help="write every check as JSON")
    p.add_argument("--alpha", type=float, default=0.01,
                   help="family-wise false-failure probability, split over the checks (default 0.01)")
    args = p.parse_args(argv)
    try:
        log = reader.read_log(args.log)
        result = verify(log, args.alpha)
    except (FileNotFoundError, OSError, ValueError) as e:
        print(f"verify-sensors: {e}", file=sys.stderr)
        return 2
    print_table(result)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(to_json(result), f, indent=1)
    return 0 if result["passed"] else 1


if __name__ == "__main__":
    sys.exit(main())
