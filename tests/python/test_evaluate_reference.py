"""The evaluation gives the numbers it gave before it was moved onto numpy columns.

tests/data/evaluation/ holds two short replay logs (underwater with the CRLB, indoor with
the LRF's per-observation gating) and the JSON and terminal output that scripts/evaluate
produced for them with the code of commit cac22a5, before the columns (README there says
how they were made). Every number must agree to 1e-12 (relative to its size, absolutely
below 1) and every other value exactly; the printed tables must be the same text."""
import json
import lzma
import math
import os
import shutil
import subprocess
import sys

import pytest

from kfloc_py.logs import reader

DATA = __import__("pathlib").Path(__file__).resolve().parents[1] / "data" / "evaluation"
LOGS = ("underwater-seed3-3s.lcmlog", "indoor-seed2-2s.lcmlog")
TOL = 1e-12


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    d = tmp_path_factory.mktemp("reference")
    for name in LOGS:
        with lzma.open(DATA / f"{name}.xz") as src, open(d / name, "wb") as dst:
            shutil.copyfileobj(src, dst)
    return d


def differences(ref, new, where="$"):
    """Paths at which `new` differs from `ref`: numbers beyond TOL, anything else unequal."""
    if isinstance(ref, dict) and isinstance(new, dict):
        if set(ref) != set(new):
            return [f"{where}: keys {sorted(set(ref) ^ set(new))}"]
        return [d for k in ref for d in differences(ref[k], new[k], f"{where}.{k}")]
    if isinstance(ref, list) and isinstance(new, list):
        if len(ref) != len(new):
            return [f"{where}: length {len(ref)} != {len(new)}"]
        return [d for i, (a, b) in enumerate(zip(ref, new)) for d in differences(a, b, f"{where}[{i}]")]
    numbers = (int, float)
    if isinstance(ref, numbers) and isinstance(new, numbers) and not isinstance(ref, bool) \
            and not isinstance(new, bool):
        if math.isclose(ref, new, rel_tol=TOL, abs_tol=TOL):
            return []
        return [f"{where}: {ref!r} != {new!r}"]
    return [] if ref == new and type(ref) is type(new) else [f"{where}: {ref!r} != {new!r}"]


def run_evaluate(logs, *args):
    """evaluate as its own process (as the reference was made), in the logs' folder."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    p = subprocess.run([sys.executable, "-m", "kfloc_py.evaluation.evaluate", *args, "--json", "new.json"],
                       cwd=logs, env=env, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    return json.loads((logs / "new.json").read_text()), p.stdout


@pytest.mark.parametrize("name, args", [
    ("both", LOGS),
    ("options", (LOGS[0], "--skip", "0.5", "--crlb-include-correlated")),
])
def test_same_numbers_and_tables_as_before_the_columns(logs, name, args):
    new, printed = run_evaluate(logs, *args)
    ref = json.loads((DATA / f"{name}.reference.json").read_text())
    assert differences(ref, new) == []
    assert printed == (DATA / f"{name}.stdout.txt").read_text()


def test_the_reference_covers_what_it_is_meant_to(logs):
    """The logs exercise the paths the columns replaced: several innovation sizes, injected
    outliers seen by the gate, the CRLB, LRF scans with several observations."""
    ref = json.loads((DATA / "both.reference.json").read_text())
    uw, indoor = ref["logs"]
    assert uw["crlb"]["rmse"] > 0 and indoor["crlb"] is None
    assert {"dvl", "depth", "range1"} <= set(uw["estimators"]["EKF"]["nis"])
    assert sum(g["outliers_seen"] for g in uw["estimators"]["EKF"]["gating"].values()) > 0
    assert indoor["estimators"]["EKF"]["gating"]["lrf"]["outliers_seen"] > 0
    log = reader.read_log(logs / LOGS[0])
    assert len(log.channel("INNOV_EKF").column_groups()) == 3   # nz = 1 and 3, and another layout


def test_a_difference_is_found():
    """The comparison itself can fail (it is what the test above relies on)."""
    assert differences({"a": [1.0, 2.0]}, {"a": [1.0, 2.0 + 1e-9]}) != []
    assert differences({"a": "ekf"}, {"a": "ukf"}) != []
    assert differences({"a": None}, {"a": 0.0}) != []
    assert differences({"a": 1.0}, {"a": 1.0 + 1e-14}) == []
