"""A separate CMake project builds against an installed kfloc with find_package(kfloc)."""
import subprocess
import sys
import sysconfig
import pathlib

import pytest


def lcm_cmake_dir():
    return pathlib.Path(sysconfig.get_paths()["platlib"]) / "lib" / "lcm" / "cmake"


def test_consumer_project_builds_and_runs(build_dir, root, tmp_path):
    prefix = tmp_path / "install"
    subprocess.run(["cmake", "--install", str(build_dir), "--prefix", str(prefix)],
                   check=True, capture_output=True)
    assert (prefix / "lib" / "cmake" / "kfloc" / "kflocConfig.cmake").is_file()
    assert (prefix / "share" / "java" / "kfloc-types.jar").is_file()
    consumer_build = tmp_path / "consumer"
    configure = subprocess.run(
        ["cmake", "-S", str(root / "tests" / "data" / "consumer"), "-B", str(consumer_build),
         f"-DCMAKE_PREFIX_PATH={prefix};{lcm_cmake_dir()}"],
        capture_output=True, text=True)
    assert configure.returncode == 0, configure.stdout + configure.stderr
    build = subprocess.run(["cmake", "--build", str(consumer_build), "-j2"],
                           capture_output=True, text=True)
    assert build.returncode == 0, build.stdout + build.stderr
    run = subprocess.run([str(consumer_build / "consumer")], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert "encoded" in run.stdout and "n=1.000" in run.stdout, run.stdout
