"""Where a Monte Carlo's per-seed work runs: a local process pool (the default), or the
workers of a Dask distributed cluster (--cluster ADDRESS; docs/results.md, "Monte Carlo on
a cluster").

Both are concurrent.futures executors, so scripts/montecarlo and scripts/indoor-experiments
submit the same per-seed function with the same arguments and collect results, progress
and failures the same way. On a cluster two things differ, and seed_task() hides both:

- the function is named by module and name (kfloc_py.montecarlo.runner.run_one) rather than
  pickled, so that a worker runs the project's code as installed on it, even when the
  client runs the module as __main__ (python -m);
- the client's temporary directory is not on the workers: the (derived) scenario travels as
  text and is written into a temporary directory of the worker, with its presets linked from
  the same absolute path as on the client (the project is at the same path on every
  machine, or on a shared file system), and the logs of a seed stay on its worker.
"""
from __future__ import annotations

import concurrent.futures
import contextlib
import dataclasses
import importlib
import pathlib
import shutil
import tempfile

CONNECT_TIMEOUT_S = 30


@dataclasses.dataclass(frozen=True)
class ScenarioFiles:
    """A scenario file as text, with the presets folder it refers to (absolute path)."""
    name: str
    text: str
    presets: str | None

    @staticmethod
    def of(path: pathlib.Path) -> "ScenarioFiles":
        presets = path.parent / "presets"
        return ScenarioFiles(path.name, path.read_text(),
                             str(presets.resolve()) if presets.exists() else None)

    def write(self, directory: pathlib.Path) -> pathlib.Path:
        out = directory / self.name
        out.write_text(self.text)
        if self.presets is not None:
            (directory / "presets").symlink_to(self.presets)
        return out


def seed_task(function: str, seed: int, scenario: ScenarioFiles, *args):
    """Runs `function` ("module:name") as function(seed, scenario_path, workdir, *args) in a
    temporary directory of this machine that holds the scenario, and removes it after."""
    module, name = function.split(":")
    fn = getattr(importlib.import_module(module), name)
    workdir = pathlib.Path(tempfile.mkdtemp(prefix="kfloc-seed-"))
    try:
        return fn(seed, str(scenario.write(workdir)), str(workdir), *args)
    finally:
        shutil.rmtree(workdir, ignore_errors=True)


class SeedPool:
    """submit(seed, *args) -> a concurrent.futures.Future of the per-seed function's result."""

    def __init__(self, executor, function: str, scenario: pathlib.Path, workdir: pathlib.Path, remote: bool,
                 slots: int):
        self.executor, self.function, self.remote = executor, function, remote
        self.slots = slots   # how many seeds run at once: local processes, or the cluster's threads
        self.scenario, self.workdir = scenario, workdir
        self.files = ScenarioFiles.of(scenario) if remote else None

    def submit(self, seed: int, *args) -> concurrent.futures.Future:
        if self.remote:
            return self.executor.submit(seed_task, self.function, seed, self.files, *args)
        module, name = self.function.split(":")
        fn = getattr(importlib.import_module(module), name)
        return self.executor.submit(fn, seed, str(self.scenario), str(self.workdir), *args)


@contextlib.contextmanager
def seed_pool(function: str, scenario: pathlib.Path, workdir: pathlib.Path, jobs: int,
              cluster: str | None = None):
    """A SeedPool on `jobs` local processes, or on the Dask scheduler at `cluster`
    (tcp://host:8786), whose workers decide the parallelism."""
    if cluster is None:
        with concurrent.futures.ProcessPoolExecutor(max_workers=jobs) as pool:
            yield SeedPool(pool, function, scenario, workdir, remote=False, slots=jobs)
        return
    try:
        from distributed import Client
    except ImportError:
        raise RuntimeError("--cluster needs the Python packages dask and distributed "
                           "(requirements.txt; scripts/setup installs them)") from None
    try:
        client = Client(cluster, timeout=CONNECT_TIMEOUT_S, set_as_default=False)
    except OSError as e:
        raise RuntimeError(f"--cluster {cluster}: cannot reach the scheduler: {e}") from None
    try:
        # pure=False: every submission is its own task (two seeds never share a result).
        slots = sum(w.get("nthreads", 1) for w in client.scheduler_info()["workers"].values())
        with client.get_executor(pure=False) as pool:
            yield SeedPool(pool, function, scenario, workdir, remote=True, slots=slots)
    finally:
        client.close()
