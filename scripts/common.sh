# Sourced by the bash entry points in scripts/: project paths and small helpers.
KFLOC_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
KFLOC_VENV="${KFLOC_VENV:-$KFLOC_ROOT/.venv}"
KFLOC_BUILD="${KFLOC_BUILD:-$KFLOC_ROOT/build}"
KFLOC_PYTHON="$KFLOC_VENV/bin/python"

say() { printf '\033[1m[%s]\033[0m %s\n' "$(basename "$0")" "$*" >&2; }
die() { printf '\033[1;31m[%s] error:\033[0m %s\n' "$(basename "$0")" "$*" >&2; exit 1; }

# Directory holding lcmConfig.cmake inside the lcm wheel of the venv.
kfloc_lcm_cmake_dir() {
  "$KFLOC_PYTHON" - <<'PY'
import os, sysconfig
print(os.path.join(sysconfig.get_paths()["platlib"], "lib", "lcm", "cmake"))
PY
}

# Runs scripts/setup when the venv or the build tools are missing (fast when done).
kfloc_ensure_setup() {
  if [[ ! -x "$KFLOC_PYTHON" || ! -f "$KFLOC_VENV/.kfloc-setup-done" ]] ||
     ! cmp -s "$KFLOC_ROOT/requirements.txt" "$KFLOC_VENV/.kfloc-setup-done"; then
    "$KFLOC_ROOT/scripts/setup"
  fi
}

# Configures (once) and builds the tree into $KFLOC_BUILD.
kfloc_build() {
  kfloc_ensure_setup
  if [[ ! -f "$KFLOC_BUILD/CMakeCache.txt" ]]; then
    say "configuring $KFLOC_BUILD"
    cmake -S "$KFLOC_ROOT" -B "$KFLOC_BUILD" -G Ninja \
      -DCMAKE_BUILD_TYPE="${KFLOC_BUILD_TYPE:-RelWithDebInfo}" \
      -Dlcm_DIR="$(kfloc_lcm_cmake_dir)" \
      -DPython_EXECUTABLE="$KFLOC_PYTHON" >&2
  fi
  say "building ($(nproc) jobs)"
  cmake --build "$KFLOC_BUILD" -j "$(nproc)" >&2
}

# Environment for Python tools: the generated types and our Python package.
kfloc_python_env() {
  export PYTHONPATH="$KFLOC_BUILD/lcmtypes:$KFLOC_ROOT/scripts${PYTHONPATH:+:$PYTHONPATH}"
  export PATH="$KFLOC_BUILD/bin:$KFLOC_VENV/bin:$PATH"
  export KFLOC_ROOT KFLOC_BUILD
}

# --help without side effects. `kfloc_help "$@"` prints the script's leading comment and
# exits 0 when -h or --help is among the arguments. `kfloc_help_python "$@"` leaves the help
# to the Python tool's own argparse when the environment is ready (nothing to install or
# build first), and prints the comment otherwise.
kfloc_wants_help() {
  local a
  for a in "$@"; do [[ "$a" == "-h" || "$a" == "--help" ]] && return 0; done
  return 1
}
kfloc_print_header() { sed -n '2,/^[^#]/{/^#/s/^# \{0,1\}//p}' "$0"; }
kfloc_help() {
  if kfloc_wants_help "$@"; then kfloc_print_header; exit 0; fi
}
kfloc_help_python() {
  if kfloc_wants_help "$@" && { [[ ! -x "$KFLOC_PYTHON" ]] || [[ ! -d "$KFLOC_BUILD/lcmtypes/kfloc" ]]; }; then
    kfloc_print_header; exit 0
  fi
}
