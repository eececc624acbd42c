"""scripts/indoor-experiments --kidnap / --global-start: the recovery time and the
STATUS event counting on numbers with known answers, and one short kidnapped run of the real
pipeline (generate, replay, evaluate) whose JSON gives recovery_s per estimator."""
import json
import os
import subprocess
from types import SimpleNamespace

import numpy as np

from kfloc_py.montecarlo.indoor_experiments import recovery_time, track_events


def test_recovery_time_is_from_t0_until_the_error_stays_under_the_threshold():
    t = np.arange(0.0, 10.0, 0.5)
    e = np.full_like(t, 0.01)
    e[(t >= 4.0) & (t < 6.0)] = 5.0          # kidnapped at 4 s, back at 6 s
    e[t == 7.0] = 0.06                        # one more excursion: "stays" under starts after it
    assert recovery_time(t, e, 4.0) == 7.5 - 4.0
    assert recovery_time(t, e, 8.0) == 0.0    # nothing above after t0: at once
    e[-1] = 1.0
    assert recovery_time(t, e, 4.0) is None   # still above at the end: never
    assert recovery_time(t, e, 20.0) is None  # no epoch after t0
    e[3] = np.nan
    assert recovery_time(t[:5], e[:5], 0.0) == t[4]   # NaN counts as not recovered


def test_track_events_count_entries_into_lost_and_relocalising():
    def status(*healths):
        return SimpleNamespace(messages=[SimpleNamespace(health=h) for h in healths])
    # OK, LOST, RELOCALISING, OK, RELOCALISING (lost passed within one measurement), OK
    ev = track_events(status(1, 4, 4, 5, 5, 1, 5, 1))
    assert ev == {"losses": 1, "relocalisations": 2, "lost_at_start": False}
    ev = track_events(status(4, 4, 5, 1))     # global localisation: lost at start is no loss
    assert ev == {"losses": 0, "relocalisations": 1, "lost_at_start": True}
    assert track_events(None)["relocalisations"] == 0


def test_short_kidnapped_run_gives_recovery_per_estimator(root, build_dir, tmp_path):
    out = tmp_path / "k.json"
    env = dict(os.environ, KFLOC_BUILD=str(build_dir))
    p = subprocess.run([str(root / "scripts" / "indoor-experiments"), "--runs", "1", "--seed0", "11",
                        "--duration", "110", "--kidnap", "100", "--jobs", "1", "--json", str(out)],
                       capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    doc = json.loads(out.read_text())
    assert doc["kidnap_s"] == 100.0 and "kidnap.enabled=true" in doc["overrides"]
    run = doc["per_run"][0]["estimators"]
    for name in ("ekf_adaptive", "ukf_adaptive"):
        # teleported 10 m and 90 deg at 100 s: found again within 5 s (measured ~1 s)
        assert run[name]["recovery_s"] is not None and run[name]["recovery_s"] < 5.0, run[name]
        assert run[name]["relocalisations"] == 1
    assert "recovery_s" in doc["summary"]["track"]["ekf_adaptive"]
