"""Shared pytest fixtures: project paths and the built tree."""
import os
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("KFLOC_BUILD", ROOT / "build"))
sys.path.insert(0, str(ROOT / "scripts"))
sys.path.insert(0, str(BUILD / "lcmtypes"))


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def build_dir():
    if not (BUILD / "CMakeCache.txt").is_file():
        pytest.fail(f"{BUILD} is not a build tree: build first (scripts/test does)")
    return BUILD


@pytest.fixture(scope="session")
def installed_prefix(build_dir, tmp_path_factory):
    """`cmake --install` of the build tree into a temporary prefix, once per test run."""
    import subprocess
    prefix = tmp_path_factory.mktemp("kfloc") / "install"
    subprocess.run(["cmake", "--install", str(build_dir), "--prefix", str(prefix)],
                   check=True, capture_output=True)
    return prefix


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_makereport(item, call):
    """With KFLOC_NO_SKIP=1 (scripts/test sets it on CI) a test that would skip fails: on
    the project's own machines every prerequisite is installed, so a skip is a defect."""
    if os.environ.get("KFLOC_NO_SKIP") != "1" or call.excinfo is None:
        return None
    if call.excinfo.errisinstance(pytest.skip.Exception):
        from _pytest.reports import TestReport
        report = TestReport.from_item_and_call(item, call)
        report.outcome = "failed"
        report.longrepr = f"skipped, but KFLOC_NO_SKIP=1 forbids skips: {call.excinfo.value}"
        return report
    return None
