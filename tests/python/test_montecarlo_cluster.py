"""scripts/montecarlo --cluster: the same per-seed work on a Dask distributed cluster gives
the local pool's results, and reports failed seeds the same way. The cluster is a
distributed.LocalCluster of two worker processes on the loopback interface only."""
import json

import pytest

from kfloc_py.common.jsonio import finite_or_null
from kfloc_py.montecarlo import runner as mc

distributed = pytest.importorskip("distributed")

# What legitimately differs between two runs of the same seeds: times, and where they ran.
NOT_RESULTS = ("wall_time_s", "stage_wall_s", "stage_cpu_s", "jobs", "cluster")


@pytest.fixture(scope="module")
def cluster(build_dir):
    # The workers find the programs as scripts/cluster's do: $KFLOC_BUILD, inherited at start.
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("KFLOC_BUILD", str(build_dir))
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                      dashboard_address=None, protocol="tcp") as c:
            yield c.scheduler_address


def results(doc: dict) -> str:
    """The doc without what is measured on the clock: the times, and the estimators' own
    processing latency (kfloc-replay's wall time per message, in STATUS)."""
    def strip(o):
        if isinstance(o, dict):
            return {k: strip(v) for k, v in o.items()
                    if k not in NOT_RESULTS and not k.startswith("latency.processing")}
        return [strip(v) for v in o] if isinstance(o, list) else o
    return json.dumps(finite_or_null(strip(doc)), sort_keys=True, indent=0)


def monte_carlo(root, tmp_path, name, cluster=None, sets=()):
    workdir = tmp_path / name
    workdir.mkdir()
    return mc.run(root / "config" / "underwater.yaml", runs=3, jobs=2, seed0=5, duration=20.0, sets=list(sets),
                  skip=0.0, keep=False, workdir=workdir, progress=False, cluster=cluster)


def test_a_cluster_gives_the_local_per_seed_results(cluster, root, build_dir, tmp_path, monkeypatch):
    monkeypatch.setenv("KFLOC_BUILD", str(build_dir))   # for the local pool
    local = monte_carlo(root, tmp_path, "local")
    with distributed.Client(cluster) as observer, distributed.get_task_stream(client=observer) as tasks:
        remote = monte_carlo(root, tmp_path, "remote", cluster=cluster)
    assert remote["runs_ok"] == 3 and remote["failed"] == [] and remote["cluster"] == cluster
    assert remote["jobs"] == 2                                        # the cluster's worker threads
    assert results(remote) == results(local)
    assert [r["seed"] for r in remote["per_run"]] == [5, 6, 7]
    # The seeds ran on the cluster's two workers, as tasks of their own.
    seeds = [t for t in tasks.data if t["key"].startswith("seed_task")]
    assert len(seeds) == 3 and len({t["worker"] for t in seeds}) == 2
    assert not list((tmp_path / "remote").glob("run_*"))           # no log in the client's workdir


def test_a_failed_seed_is_reported_as_locally(cluster, root, build_dir, tmp_path, monkeypatch):
    monkeypatch.setenv("KFLOC_BUILD", str(build_dir))
    bad = ["sensors.preset=no-such-preset"]   # kfloc-batch-generate refuses the scenario
    local = monte_carlo(root, tmp_path, "local", sets=bad)
    remote = monte_carlo(root, tmp_path, "remote", cluster=cluster, sets=bad)
    assert remote["runs_ok"] == 0 and sorted(f["seed"] for f in remote["failed"]) == [5, 6, 7]   # as they end
    for f in remote["failed"]:
        assert f["error"].startswith(f"seed {f['seed']}: kfloc-batch-generate failed (exit 2)")
        assert "no-such-preset" in f["error"]
    # the same seeds fail, with the same message but for the per-seed temporary paths
    assert sorted(f["seed"] for f in local["failed"]) == [5, 6, 7]


def test_unreachable_scheduler_and_keep_are_clear_errors(root, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(root)
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    monkeypatch.setattr("kfloc_py.montecarlo.executors.CONNECT_TIMEOUT_S", 2)
    assert mc.main(["config/underwater.yaml", "--runs", "1", "--cluster", "tcp://127.0.0.1:9"]) == 2
    assert "cannot reach the scheduler" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        mc.main(["config/underwater.yaml", "--runs", "1", "--cluster", "tcp://127.0.0.1:9", "--keep"])
    assert "--keep" in capsys.readouterr().err
