"""scripts/cross-build: the cheap part only (the cross build itself takes about 30 minutes
and runs by hand, docs/cross-build.md): --help and usage errors have no side effects, and
the toolchain file configures a project."""
import os
import shutil
import subprocess

from conftest import ROOT

SCRIPT = ROOT / "scripts" / "cross-build"
TOOLCHAIN = ROOT / "cmake" / "toolchains" / "aarch64-linux-gnu.cmake"


def run_script(args, tmp_path):
    build = tmp_path / "build-aarch64"
    env = dict(os.environ, KFLOC_CROSS_BUILD=str(build))
    result = subprocess.run([str(SCRIPT), *args], capture_output=True, text=True, env=env,
                            timeout=20)
    return result, build


def test_help_exits_0_and_touches_nothing(tmp_path):
    for flag in ("--help", "-h"):
        result, build = run_script(["aarch64", flag], tmp_path)
        assert result.returncode == 0, result.stderr
        assert "scripts/cross-build aarch64" in result.stdout
        assert "--build-only" in result.stdout
        assert not build.exists()


def test_usage_errors_exit_2_before_any_step(tmp_path):
    for args in ([], ["armhf"], ["aarch64", "--no-such-option"], ["aarch64", "--jobs"],
                 ["aarch64", "--jobs", "x"], ["aarch64", "aarch64"]):
        result, build = run_script(args, tmp_path)
        assert result.returncode == 2, (args, result.stderr)
        assert "usage error" in result.stderr, args
        assert not build.exists(), args


def test_toolchain_file_configures_a_project(tmp_path):
    """A project without languages needs no cross compiler: it checks that the file parses
    and sets what the cross build relies on."""
    sysroot = tmp_path / "sysroot"
    (sysroot / "usr").mkdir(parents=True)
    source = tmp_path / "src"
    source.mkdir()
    (source / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.21)\n"
        "project(probe NONE)\n"
        "foreach(v CMAKE_SYSTEM_NAME CMAKE_SYSTEM_PROCESSOR CMAKE_CROSSCOMPILING\n"
        "          CMAKE_LIBRARY_ARCHITECTURE CMAKE_PREFIX_PATH CMAKE_EXE_LINKER_FLAGS_INIT\n"
        "          CMAKE_CROSSCOMPILING_EMULATOR)\n"
        "  message(STATUS \"probe ${v}=${${v}}\")\n"
        "endforeach()\n")
    result = subprocess.run(
        ["cmake", "-S", str(source), "-B", str(tmp_path / "build"),
         f"-DCMAKE_TOOLCHAIN_FILE={TOOLCHAIN}", f"-DKFLOC_AARCH64_SYSROOT={sysroot}"],
        capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stdout + result.stderr
    values = dict(line.split("probe ", 1)[1].split("=", 1)
                  for line in result.stdout.splitlines() if "probe " in line)
    assert values["CMAKE_SYSTEM_NAME"] == "Linux"
    assert values["CMAKE_SYSTEM_PROCESSOR"] == "aarch64"
    assert values["CMAKE_CROSSCOMPILING"] == "TRUE"
    assert values["CMAKE_LIBRARY_ARCHITECTURE"] == "aarch64-linux-gnu"
    assert values["CMAKE_PREFIX_PATH"].split(";")[0] == f"{sysroot}/usr"
    assert f"-Wl,-rpath-link,{sysroot}/usr/lib/aarch64-linux-gnu" in \
        values["CMAKE_EXE_LINKER_FLAGS_INIT"]
    if shutil.which("qemu-aarch64"):
        emulator = values["CMAKE_CROSSCOMPILING_EMULATOR"].split(";")
        assert emulator[0].endswith("qemu-aarch64") and "-L" in emulator
        assert f"LD_LIBRARY_PATH={sysroot}/usr/lib/aarch64-linux-gnu:" \
               f"{sysroot}/lib/aarch64-linux-gnu" in emulator


def test_a_missing_sysroot_is_a_configure_error(tmp_path):
    source = tmp_path / "src"
    source.mkdir()
    (source / "CMakeLists.txt").write_text("cmake_minimum_required(VERSION 3.21)\n"
                                           "project(probe NONE)\n")
    result = subprocess.run(
        ["cmake", "-S", str(source), "-B", str(tmp_path / "build"),
         f"-DCMAKE_TOOLCHAIN_FILE={TOOLCHAIN}",
         f"-DKFLOC_AARCH64_SYSROOT={tmp_path / 'nowhere'}"],
        capture_output=True, text=True, timeout=60)
    assert result.returncode != 0
    assert "has no usr/ folder" in result.stdout + result.stderr
