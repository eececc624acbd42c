"""The Python side of the mutation check: cosmic-ray (PyPI) generates every mutant of a
module (operators, comparisons, constants, break/continue, ...) and runs the module's tests
on each, in the tree copy of scripts/mutate (cosmic-ray edits files in place). It is
installed into the project's virtual environment on first use (requirements-mutate.txt)."""
from __future__ import annotations

import json
import pathlib
import shlex
import subprocess
import sys

REQUIREMENTS = pathlib.Path(__file__).resolve().parents[3] / "requirements-mutate.txt"


def ensure_installed():
    probe = subprocess.run([sys.executable, "-c", "import cosmic_ray"], capture_output=True)
    if probe.returncode != 0:
        subprocess.run([sys.executable, "-m", "pip", "install", "-q", "-r", str(REQUIREMENTS)],
                       check=True)


# Operators left out: a bitwise or shift operator in place of arithmetic on floats raises a
# TypeError that any test kills, so they only add run time.
EXCLUDED_OPERATORS = [r"core/ReplaceBinaryOperator_\w+_(BitOr|BitAnd|BitXor|LShift|RShift)",
                      r"core/ReplaceBinaryOperator_(BitOr|BitAnd|BitXor|LShift|RShift)_\w+"]


def config_text(module: str, pytest_args, timeout: float) -> str:
    command = " ".join(shlex.quote(a) for a in
                       [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider",
                        *pytest_args])
    return (f"[cosmic-ray]\nmodule-path = {json.dumps(module)}\ntimeout = {timeout}\n"
            f"excluded-modules = []\ntest-command = {json.dumps(command)}\n\n"
            f"[cosmic-ray.distributor]\nname = \"local\"\n\n"
            f"[cosmic-ray.filters.operators-filter]\n"
            f"exclude-operators = {json.dumps(EXCLUDED_OPERATORS)}\n")


def outcomes(session: pathlib.Path, src: pathlib.Path, env: dict) -> dict:
    """Counts of killed and surviving mutants from `cosmic-ray dump` (one JSON per job), with
    the survivors' operator and line."""
    dump = subprocess.run([sys.executable, "-m", "cosmic_ray.cli", "dump", str(session)],
                          cwd=src, env=env, check=True, capture_output=True, text=True).stdout
    killed, survivors, errors = 0, [], 0
    for line in dump.splitlines():
        job, result = json.loads(line)
        if not result:
            continue
        outcome = result.get("test_outcome")
        if result.get("worker_outcome") == "skipped":   # left out by the operator filter
            continue
        if result.get("worker_outcome") != "normal":
            errors += 1
        elif outcome == "killed":
            killed += 1
        elif outcome == "survived":
            m = job["mutations"][0]
            survivors.append(f"{m['operator_name']} at line {m['start_pos'][0]}")
    return {"killed": killed, "survived": len(survivors), "errors": errors,
            "survivors": survivors}


def run(targets, src: pathlib.Path, build: pathlib.Path, env: dict, timeout: float = 120) -> list:
    ensure_installed()
    results = []
    for t in targets:
        work = build / "cosmic-ray" / t.module.replace("/", "_")
        work.mkdir(parents=True, exist_ok=True)
        config, session = work / "config.toml", work / "session.sqlite"
        config.write_text(config_text(t.module, t.pytest, timeout))
        session.unlink(missing_ok=True)
        cr = [sys.executable, "-m", "cosmic_ray.cli"]
        subprocess.run(cr + ["init", str(config), str(session)], cwd=src, env=env, check=True,
                       capture_output=True)
        subprocess.run([sys.executable, "-m", "cosmic_ray.tools.filters.operators_filter",
                        str(session), str(config)], cwd=src, env=env, check=True,
                       capture_output=True)
        subprocess.run(cr + ["exec", str(config), str(session)], cwd=src, env=env, check=True,
                       capture_output=True)
        counts = outcomes(session, src, env)
        total = counts["killed"] + counts["survived"]
        counts.update(module=t.module, total=total,
                      score=round(100.0 * counts["killed"] / max(total, 1), 1))
        print(f"python {t.module}: {counts['killed']} of {total} killed ({counts['score']} %), "
              f"{counts['errors']} errors", flush=True)
        results.append(counts)
    return results
