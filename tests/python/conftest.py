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
