"""Golden replay (like PX4's change-indication files): committed sensor logs and the digest
of the estimates kfloc-replay makes of them. Any change of the estimator's output fails
this test, deliberate or not; a deliberate one is recorded by regenerating the digests:

    scripts/golden-update

and committing tests/data/golden/*.expected.json with the change that explains it.
The inputs are batch-generated logs (kfloc-batch-generate --seed 1 --duration 6), so they
do not change when the sensor simulation does.
"""
import hashlib
import json
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "data" / "golden"
# name: (input log, scenario, [(filter, estimator section)...])
CASES = {
    "underwater": ("underwater-seed1-6s.lcmlog", "config/underwater.yaml",
                   [("ekf", "estimator"), ("ukf", "estimator")]),
    "indoor": ("indoor-seed1-6s.lcmlog", "config/indoor.yaml",
               [("ekf", "estimator_ekf_adaptive"), ("ukf", "estimator_ukf_adaptive")]),
}
SAMPLE_EVERY = 25  # estimates kept readable in the digest, for a diff that says where


def replay(build_dir, name, out):
    log, config, runs = CASES[name]
    argv = [str(build_dir / "bin" / "kfloc-replay"), "--config", str(ROOT / config),
            "--in", str(GOLDEN / log), "--out", str(out), "--estimates-only",
            "--log-level", "warn"]
    for algorithm, section in runs:
        argv += ["--filter", algorithm, "--section", section, "--name", algorithm]
    subprocess.run(argv, check=True)


def digest(path):
    import lcm
    from kfloc import estimate_t, estimator_status_t

    channels = {}
    for event in lcm.EventLog(str(path), "r"):
        c = channels.setdefault(event.channel, {"count": 0, "sha256": hashlib.sha256(),
                                                "samples": []})
        data = event.data
        if event.channel.startswith("STATUS_"):
            # The processing latency is wall-clock time: everything else must be equal.
            s = estimator_status_t.decode(data)
            s.processing_latency_mean = s.processing_latency_max = 0.0
            data = s.encode()
        c["sha256"].update(data)
        if event.channel.startswith("EST_") and c["count"] % SAMPLE_EVERY == 0:
            e = estimate_t.decode(event.data)
            c["samples"].append([e.utime, e.after_update] + [float(f"{v:.9g}") for v in e.state])
        c["count"] += 1
    return {ch: {"count": c["count"], "sha256": c["sha256"].hexdigest(),
                 **({"samples": c["samples"]} if c["samples"] else {})}
            for ch, c in sorted(channels.items())}


def expected_path(name):
    return GOLDEN / f"{name}.expected.json"


def first_difference(want, got):
    for ch in sorted(set(want) | set(got)):
        w, g = want.get(ch), got.get(ch)
        if w == g:
            continue
        if w is None or g is None:
            return f"{ch}: channel {'new' if w is None else 'gone'}"
        if w["count"] != g["count"]:
            return f"{ch}: {g['count']} messages, expected {w['count']}"
        for a, b in zip(w.get("samples", []), g.get("samples", [])):
            if a != b:
                return f"{ch}: at utime {a[0]} expected {a[1:]}, got {b[1:]}"
        return f"{ch}: same count, different bytes (sha256 {g['sha256'][:12]}...)"
    return None


def test_replay_output_equals_the_golden_digest(build_dir, tmp_path):
    for name in CASES:
        out = tmp_path / f"{name}.lcmlog"
        replay(build_dir, name, out)
        got = digest(out)
        want = json.loads(expected_path(name).read_text())
        diff = first_difference(want, got)
        assert diff is None, (f"{name}: the estimator's output changed: {diff}. If the change "
                              f"is deliberate, run scripts/golden-update and commit the digests.")


def render(d):
    """JSON with one line per sample, so that a changed estimate is one changed line."""
    lines = ["{"]
    for i, (ch, c) in enumerate(d.items()):
        lines.append(f'  "{ch}": {{"count": {c["count"]}, "sha256": "{c["sha256"]}"'
                     + (', "samples": [' if "samples" in c else ""))
        rows = [json.dumps(r) for r in c.get("samples", [])]
        lines += [f"    {r}," for r in rows[:-1]] + ([f"    {rows[-1]}"] if rows else [])
        lines.append(("  ]}" if "samples" in c else "  }") + ("," if i < len(d) - 1 else ""))
    return "\n".join(lines + ["}"]) + "\n"


def update(build_dir):
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        for name in CASES:
            out = pathlib.Path(tmp) / f"{name}.lcmlog"
            replay(build_dir, name, out)
            expected_path(name).write_text(render(digest(out)))
            print(f"wrote {expected_path(name)}")


if __name__ == "__main__":
    update(pathlib.Path(sys.argv[1]))
