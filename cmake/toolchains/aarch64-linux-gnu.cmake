# Cross build for 64-bit ARM Linux (aarch64) with Debian's cross toolchain
# (g++-aarch64-linux-gnu) on an x86-64 Debian machine. scripts/cross-build aarch64 uses it
# (docs/cross-build.md); by hand:
#
#   cmake -S . -B build-aarch64 -G Ninja \
#     -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake \
#     -DKFLOC_AARCH64_SYSROOT=<folder with Debian's arm64 packages unpacked> \
#     -Dlcm_DIR=<the aarch64 lcm wheel, unpacked>/lib/lcm/cmake \
#     -DKFLOC_HOST_LCM_GEN=<an lcm-gen that runs on this machine>
#
# The C library and libstdc++ are the cross toolchain's (/usr/aarch64-linux-gnu). Every
# other arm64 library (yaml-cpp, spdlog, fmt, GoogleTest, Google Benchmark, GLib for liblcm)
# comes from KFLOC_AARCH64_SYSROOT, searched before the build machine's /usr. Header-only,
# architecture-independent packages (Eigen, CLI11, Boost.Math) come from the build machine's
# /usr/include and /usr/share. With qemu-aarch64 on PATH the test executables run under it
# (CMAKE_CROSSCOMPILING_EMULATOR: gtest_discover_tests and ctest use it).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(KFLOC_AARCH64_CROSS_ROOT /usr/aarch64-linux-gnu)
# GCC's note that the aarch64 passing of some structs changed in GCC 10.1 (-Wpsabi) is
# about linking with code built by an older GCC; every part here is built by GCC 12.
string(APPEND CMAKE_CXX_FLAGS_INIT " -Wno-psabi")

# try_compile() projects read this file again: hand them the sysroot too.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES KFLOC_AARCH64_SYSROOT)

set(_kfloc_libdirs "")
if(KFLOC_AARCH64_SYSROOT)
  if(NOT IS_DIRECTORY "${KFLOC_AARCH64_SYSROOT}/usr")
    message(FATAL_ERROR "KFLOC_AARCH64_SYSROOT=${KFLOC_AARCH64_SYSROOT} has no usr/ folder")
  endif()
  list(PREPEND CMAKE_PREFIX_PATH "${KFLOC_AARCH64_SYSROOT}/usr")
  set(_kfloc_libdirs "${KFLOC_AARCH64_SYSROOT}/usr/lib/aarch64-linux-gnu"
                     "${KFLOC_AARCH64_SYSROOT}/lib/aarch64-linux-gnu")
  # liblcm needs libglib-2.0.so.0, which needs libpcre2, libmount, ...: the linker looks for
  # those indirect libraries here (they are not linked by name).
  foreach(_dir IN LISTS _kfloc_libdirs)
    string(APPEND CMAKE_EXE_LINKER_FLAGS_INIT " -Wl,-rpath-link,${_dir}")
    string(APPEND CMAKE_SHARED_LINKER_FLAGS_INIT " -Wl,-rpath-link,${_dir}")
  endforeach()
  set(ENV{PKG_CONFIG_LIBDIR} "${KFLOC_AARCH64_SYSROOT}/usr/lib/aarch64-linux-gnu/pkgconfig")
endif()

# Programs (java, lcm-gen, python) are the build machine's; libraries and packages are
# searched as usual (CMAKE_LIBRARY_ARCHITECTURE keeps the x86-64 ones out of reach).
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)

find_program(KFLOC_QEMU_AARCH64 NAMES qemu-aarch64 qemu-aarch64-static)
if(KFLOC_QEMU_AARCH64)
  # -L: the dynamic loader and libc of the cross toolchain; LD_LIBRARY_PATH: the sysroot's
  # libraries that the executables need indirectly (GLib under liblcm).
  string(REPLACE ";" ":" _kfloc_ld_path "${_kfloc_libdirs}")
  set(CMAKE_CROSSCOMPILING_EMULATOR "${KFLOC_QEMU_AARCH64};-L;${KFLOC_AARCH64_CROSS_ROOT}")
  if(_kfloc_ld_path)
    list(APPEND CMAKE_CROSSCOMPILING_EMULATOR "-E" "LD_LIBRARY_PATH=${_kfloc_ld_path}")
  endif()
endif()
