"""scripts/mutate: applies each mutant of tests/mutations.yaml to a copy of the tree, rebuilds
its suite's targets incrementally, runs the suite's tests and reports whether a test caught
the bug, and which one. The working tree is never modified: the copy (build-mutate/src) and
its build tree (build-mutate/build) persist between runs, so a second run only recompiles
what the mutants touch.

  scripts/mutate                      every mutant of the list
  scripts/mutate --only gate-4x-loose the named mutants
  scripts/mutate --python             also the PyPI mutation tool on the listed modules
  scripts/mutate --python-only        only that (use another --work while a run is going)
  scripts/mutate --list               the list, nothing run

Exit 0 when every mutant without an `accepted` reason was caught, 1 when one escaped (the
Python tool's score is reported, not gating), 2 on a usage or list error (a `find` text that no longer matches exactly once names the mutant)."""
from __future__ import annotations

import argparse
import json
import os
import pathlib
import re
import subprocess
import sys
import sysconfig
import time

from . import catalogue as cat
from . import python_tool

ROOT = pathlib.Path(__file__).resolve().parents[3]


def tracked_files(root: pathlib.Path) -> list:
    out = subprocess.run(["git", "-C", str(root), "ls-files", "-z", "--cached", "--others",
                          "--exclude-standard"], check=True, capture_output=True).stdout
    return [p for p in out.decode().split("\0") if p and (root / p).is_file()]


def sync_copy(root: pathlib.Path, dest: pathlib.Path):
    """Makes `dest` hold exactly the project's files; unchanged files keep their mtime so that
    the copy's build stays incremental."""
    files = tracked_files(root)
    wanted = set(files)
    for path in files:
        src, dst = root / path, dest / path
        data = src.read_bytes()
        if not dst.is_file() or dst.read_bytes() != data:
            dst.parent.mkdir(parents=True, exist_ok=True)
            dst.write_bytes(data)
            dst.chmod(src.stat().st_mode)
    if dest.is_dir():
        for p in sorted(dest.rglob("*"), reverse=True):
            rel = p.relative_to(dest).as_posix()
            if p.is_file() and rel not in wanted:
                p.unlink()


def configure(src: pathlib.Path, build: pathlib.Path):
    if (build / "CMakeCache.txt").is_file():
        return
    lcm_dir = pathlib.Path(sysconfig.get_paths()["platlib"]) / "lib" / "lcm" / "cmake"
    # -O1 without debug information: the mutants are rebuilt one after another, and this
    # halves each rebuild; NDEBUG as in the normal build, so the same code is tested.
    subprocess.run(["cmake", "-S", str(src), "-B", str(build), "-G", "Ninja",
                    "-DCMAKE_BUILD_TYPE=RelWithDebInfo",
                    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g0 -DNDEBUG",
                    "-DKFLOC_BUILD_BENCHMARKS=OFF",
                    f"-Dlcm_DIR={lcm_dir}", f"-DPython_EXECUTABLE={sys.executable}"],
                   check=True, stdout=subprocess.DEVNULL)


def build_targets(build: pathlib.Path, targets=()) -> subprocess.CompletedProcess:
    cmd = ["cmake", "--build", str(build), "-j", str(os.cpu_count() or 2)]
    for t in targets:
        cmd += ["--target", t]
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def test_env(src: pathlib.Path, build: pathlib.Path) -> dict:
    # KFLOC_VENV: the copy's scripts use this environment instead of setting up their own.
    env = dict(os.environ, KFLOC_ROOT=str(src), KFLOC_BUILD=str(build), KFLOC_NO_SKIP="1",
               KFLOC_VENV=sys.prefix, PYTHONPATH=f"{build / 'lcmtypes'}:{src / 'scripts'}")
    env["PATH"] = f"{build / 'bin'}:{env.get('PATH', '')}"
    env.pop("LCM_DEFAULT_URL", None)
    return env


def failed_tests(output: str) -> list:
    """Names of the failing tests in ctest's and pytest's summaries."""
    # (a typed test's name may hold spaces: "...Ekf<kfloc::models::UnderwaterProcessT<6> >")
    names = re.findall(r"^\s*\d+ - (.+?) \((?:Failed|Timeout|SEGFAULT|Subprocess aborted|"
                       r"Exception|Child aborted)[^)]*\)$", output, re.M)
    names += re.findall(r"^(?:FAILED|ERROR) (\S+)", output, re.M)
    return names


def run_suite(suite: cat.Suite, src, build, timeout) -> tuple:
    """(passed, failing test names, seconds, output tail) of one run of the suite's tests."""
    start, outputs, passed = time.monotonic(), [], True
    env = test_env(src, build)
    commands = []
    if suite.ctest:
        # Only the tests of the binaries this suite rebuilt (ctest labels are binary names):
        # another binary may still hold an earlier mutant.
        binaries = "^(" + "|".join(re.escape(t) for t in suite.build) + ")$"
        commands.append(["ctest", "--test-dir", str(build), "-R", suite.ctest, "-L", binaries,
                         "--output-on-failure", "-j", str(os.cpu_count() or 2),
                         "--no-tests=error"])
    if suite.pytest:
        commands.append([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider",
                         *suite.pytest])
    for cmd in commands:
        left = timeout - (time.monotonic() - start)
        try:
            p = subprocess.run(cmd, cwd=src, env=env, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True, timeout=max(left, 1))
        except subprocess.TimeoutExpired:
            return False, [f"timeout after {timeout:.0f} s: {' '.join(cmd[:4])}"], \
                time.monotonic() - start, ""
        outputs.append(p.stdout)
        if p.returncode != 0:
            passed = False
            break
    text = "\n".join(outputs)
    return passed, failed_tests(text), time.monotonic() - start, text[-3000:]


def run_mutant(m: cat.Mutant, src, build, timeout) -> dict:
    path = src / m.file
    original = path.read_text()
    mutated = cat.apply(original, m)
    path.write_text(mutated)
    try:
        built = build_targets(build, m.suite.build)
        if built.returncode != 0:
            return {"id": m.id, "result": "build-error", "by": [], "output": built.stdout[-2000:]}
        passed, failing, seconds, tail = run_suite(m.suite, src, build, timeout)
    finally:
        path.write_text(original)
    if passed:
        result = "accepted" if m.accepted else "escaped"
    else:
        result = "caught"
    return {"id": m.id, "result": result, "by": failing, "seconds": round(seconds, 1),
            "output": "" if not passed else tail}


def print_row(r, m):
    by = ", ".join(r["by"][:2]) if r["result"] == "caught" else (m.accepted or m.bug)
    print(f"{r['id']:<34} {r['result']:<11} {by}", flush=True)


def run_python(catalogue, src, build, json_path) -> int:
    """The PyPI tool alone. Its score is reported, not gating: a generated mutant set always
    holds equivalent mutants (e.g. a changed default of an argument every caller passes).
    The listed modules' tests need the generated Python types only, not the C++ build."""
    if build_targets(build, ["kfloc_lcmtypes_python"]).returncode != 0:
        return 2
    results = python_tool.run(catalogue.python, src, build, test_env(src, build))
    if json_path:
        json_path.write_text(json.dumps({"schema": "kfloc.mutate/1", "python": results},
                                        indent=1) + "\n")
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="scripts/mutate", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n\n".join(__doc__.split("\n\n")[1:]))
    ap.add_argument("--list-file", type=pathlib.Path, default=ROOT / "tests" / "mutations.yaml")
    ap.add_argument("--work", type=pathlib.Path, default=ROOT / "build-mutate",
                    help="copy of the tree and its build (default build-mutate/)")
    ap.add_argument("--only", nargs="+", metavar="ID",
                    help="run these mutants only, in this order")
    ap.add_argument("--python", action="store_true",
                    help="also run the PyPI mutation tool (cosmic-ray) on the listed modules")
    ap.add_argument("--python-only", action="store_true",
                    help="run only the PyPI mutation tool, none of the listed mutants")
    ap.add_argument("--list", action="store_true", help="print the list and exit")
    ap.add_argument("--timeout", type=float, default=600, help="seconds per mutant's tests")
    ap.add_argument("--json", type=pathlib.Path, help="write the results here")
    args = ap.parse_args(argv)
    try:
        catalogue = cat.load(args.list_file)
    except (OSError, cat.CatalogueError, ValueError) as e:
        print(f"mutate: {e}", file=sys.stderr)
        return 2
    mutants = [] if args.python_only else catalogue.mutants
    args.python = args.python or args.python_only
    if args.only:
        unknown = set(args.only) - {m.id for m in mutants}
        if unknown:
            print(f"mutate: no mutant named {sorted(unknown)}", file=sys.stderr)
            return 2
        by_id = {m.id: m for m in mutants}
        mutants = [by_id[i] for i in dict.fromkeys(args.only)]   # in the order given
    if args.list:
        for m in mutants:
            print(f"{m.id:<34} {m.suite.name:<12} {m.file}")
        return 0
    for m in mutants:   # every `find` must match before anything is built
        try:
            cat.apply((ROOT / m.file).read_text(), m)
        except (OSError, cat.CatalogueError) as e:
            print(f"mutate: {e}", file=sys.stderr)
            return 2
    src, build = args.work / "src", args.work / "build"
    print(f"copying the tree to {src}", file=sys.stderr)
    sync_copy(ROOT, src)
    configure(src, build)
    if not mutants:
        return run_python(catalogue, src, build, args.json)
    print("building the unmutated copy", file=sys.stderr)
    built = build_targets(build)
    if built.returncode != 0:
        print(built.stdout[-3000:], file=sys.stderr)
        return 2
    for suite in {m.suite.name: m.suite for m in mutants}.values():
        passed, failing, seconds, tail = run_suite(suite, src, build, args.timeout)
        print(f"baseline {suite.name}: {'pass' if passed else 'FAIL'} in {seconds:.0f} s",
              file=sys.stderr)
        if not passed:
            print(f"mutate: suite {suite.name} fails without a mutant: {failing}\n{tail}",
                  file=sys.stderr)
            return 2
    results = []
    print(f"{'mutant':<34} {'result':<11} caught by / bug")
    for m in mutants:
        try:
            r = run_mutant(m, src, build, args.timeout)
        except cat.CatalogueError as e:
            print(f"mutate: {e}", file=sys.stderr)
            return 2
        results.append(r)
        print_row(r, m)
    build_targets(build)   # leave the copy's build matching its sources
    caught = sum(r["result"] == "caught" for r in results)
    accepted = sum(r["result"] == "accepted" for r in results)
    escaped = [r["id"] for r in results if r["result"] in ("escaped", "build-error")]
    total = len(results)
    print(f"\n{caught} of {total} caught ({100.0 * caught / max(total, 1):.1f} %), "
          f"{accepted} accepted survivors, {len(escaped)} escaped"
          + (f": {', '.join(escaped)}" if escaped else ""))
    summary = {"schema": "kfloc.mutate/1", "caught": caught, "total": total,
               "accepted": accepted, "escaped": escaped, "mutants": results}
    if args.python:
        summary["python"] = python_tool.run(catalogue.python, src, build, test_env(src, build))
    if args.json:
        args.json.write_text(json.dumps(summary, indent=1) + "\n")
    return 1 if escaped else 0


if __name__ == "__main__":
    sys.exit(main())
