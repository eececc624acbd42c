"""An installed kfloc: every process starts with an empty environment, the configurations
come along, and separate CMake projects build against it with find_package(kfloc): the
message types with LCM, the filter core alone with nothing but Eigen and Boost headers."""
import subprocess
import sys
import sysconfig
import pathlib

import pytest


def lcm_cmake_dir():
    return pathlib.Path(sysconfig.get_paths()["platlib"]) / "lib" / "lcm" / "cmake"


PROCESSES = ["kfloc-simulator", "kfloc-driver", "kfloc-batch-generate", "kfloc-estimator",
             "kfloc-replay", "kfloc-bridge", "kfloc-logger"]


@pytest.fixture(scope="module")
def prefix(installed_prefix):
    return installed_prefix


def test_installed_processes_start_with_an_empty_environment(prefix):
    for name in PROCESSES:
        run = subprocess.run(["env", "-i", str(prefix / "bin" / name), "--help"],
                             capture_output=True, text=True)
        assert run.returncode == 0 and "Usage" in run.stdout, (name, run.stderr)
    config = prefix / "share" / "kfloc" / "config"
    assert (config / "underwater.yaml").is_file() and (config / "launch" / "underwater.yaml").is_file()


def test_filter_only_consumer_needs_no_lcm(prefix, root, tmp_path):
    build = tmp_path / "filter_consumer"
    configure = subprocess.run(["cmake", "-S", str(root / "tests" / "data" / "consumer_filter"),
                                "-B", str(build), f"-DCMAKE_PREFIX_PATH={prefix}"],
                               capture_output=True, text=True)
    assert configure.returncode == 0, configure.stdout + configure.stderr
    built = subprocess.run(["cmake", "--build", str(build)], capture_output=True, text=True)
    assert built.returncode == 0, built.stdout + built.stderr
    run = subprocess.run([str(build / "filter_consumer")], capture_output=True, text=True)
    assert run.returncode == 0 and "n=1.000" in run.stdout, run.stdout + run.stderr


def test_consumer_project_builds_and_runs(prefix, root, tmp_path):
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
