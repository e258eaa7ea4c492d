#!/usr/bin/env bash
# One entry point for a fresh clone on Debian 12 or 13 (run as root, or with sudo available):
#   bash scripts/dev.sh demo   install what is missing, then plan the built-in example
#   bash scripts/dev.sh test   install what is missing (OMPL and ccache too), then run ctest, the
#                              sanitizer ctest and pytest, and print each phase's seconds
# Safe to run again: each step skips what is already done and the build is incremental (ccache,
# its cache in build/ccache, makes a rebuild after a one-file change cheap).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="$ROOT/.venv"
BUILD_DIR="$ROOT/build/dev"
SANITIZE_DIR="$ROOT/build/sanitize"
MODE="${1:-demo}"
shift || true

APT_PACKAGES=(build-essential cmake ninja-build git pkg-config python3 python3-venv python3-dev
              libcgal-dev libeigen3-dev libbox2d-dev nlohmann-json3-dev doctest-dev libcli11-dev)
# pybind11 >= 2.12 comes from PyPI: Debian 12's 2.10 crashes with numpy 2 when returning Eigen arrays.
PIP_BUILD=("scikit-build-core>=0.10" "pybind11>=2.12" "numpy>=1.22")
PIP_RUN=("matplotlib>=3.5" "pillow>=9" "tqdm>=4.60")
PIP_TEST=("pytest>=7" "pytest-xdist>=3" "shapely>=2" "hypothesis>=6" "dask[distributed]" "toppra>=0.6")
# The test command only: the viewer's test loads the page in a real headless browser
# (tests/python/test_viewer.py); OMPL builds hga_ompl, the benchmarks' peer, so that its tests run
# (the demo and `pip install .` keep it optional); ccache makes rebuilds cheap.
APT_TEST=(chromium libompl-dev ccache)

log() { printf '\033[1m[hgaplan]\033[0m %s\n' "$*" >&2; }

# The phases' seconds, printed at the end (also when a phase fails): a regression in any of them
# is then visible in every CI log.
PHASES=()
PHASE_START=$SECONDS
RUN_START=$SECONDS
CURRENT_PHASE=""
phase() {
    [ -z "$CURRENT_PHASE" ] || PHASES+=("$CURRENT_PHASE $((SECONDS - PHASE_START))")
    CURRENT_PHASE="$1"
    PHASE_START=$SECONDS
}
print_phases() {
    local status=$? entry
    [ -z "$CURRENT_PHASE" ] || PHASES+=("$CURRENT_PHASE $((SECONDS - PHASE_START))$([ "$status" -eq 0 ] || echo " (failed)")")
    CURRENT_PHASE=""
    [ ${#PHASES[@]} -gt 0 ] || return "$status"
    printf '\033[1m[hgaplan]\033[0m phases (seconds):\n' >&2
    for entry in "${PHASES[@]}"; do
        printf '  %-16s %s\n' "${entry%% *}" "${entry#* }" >&2
    done
    printf '  %-16s %s%s\n' total "$((SECONDS - RUN_START))" "$([ "$status" -eq 0 ] || echo " (exit $status)")" >&2
    return "$status"
}

# ccache as the compiler launcher of both builds when it is installed (the test command installs
# it), with its cache in the build directory: a rebuild after a one-file change recompiles one file,
# even in pip's build, which reconfigures.
launcher_args() {
    command -v ccache >/dev/null 2>&1 && printf '%s\n' "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"
    return 0
}
export CCACHE_DIR="${CCACHE_DIR:-$ROOT/build/ccache}"
# The C++ tests use a precompiled header (tests/cpp/CMakeLists.txt): ccache caches such compiles
# only with these sloppinesses (else a rerun recompiles every test). include_file_mtime/ctime:
# a fresh clone's headers are younger than ccache's safety margin.
export CCACHE_SLOPPINESS="${CCACHE_SLOPPINESS:-pch_defines,time_macros,include_file_mtime,include_file_ctime}"

# apt-get, waiting for a lock that someone else's apt or unattended-upgrades holds: dpkg's lock
# by apt's own timeout, the package lists' lock (apt-get update) by retrying.
apt_get() {
    local sudo="" attempt
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    for attempt in 1 2 3 4 5 6 7 8 9 10; do
        if DEBIAN_FRONTEND=noninteractive $sudo apt-get -o DPkg::Lock::Timeout=300 "$@"; then
            return 0
        fi
        [ "$attempt" -lt 10 ] || break
        log "apt-get $1 failed (attempt $attempt; another apt may hold its lock): retrying in 15 s"
        sleep 15
    done
    return 1
}

install_system_packages() {
    local wanted=("${APT_PACKAGES[@]}") missing=()
    [ "$MODE" = "test" ] && wanted+=("${APT_TEST[@]}")
    for p in "${wanted[@]}"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
    done
    [ ${#missing[@]} -eq 0 ] && return
    log "installing Debian packages: ${missing[*]}"
    apt_get update -qq
    apt_get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

setup_python() {
    # The system Python (3.11 on Debian 12, 3.13 on Debian 13), in a virtual environment.
    if [ ! -x "$VENV/bin/python" ]; then
        log "creating the virtual environment $VENV"
        /usr/bin/python3 -m venv "$VENV"
    fi
    local wanted=("${PIP_BUILD[@]}" "${PIP_RUN[@]}")
    [ "$MODE" = "test" ] && wanted+=("${PIP_TEST[@]}")
    log "installing Python packages"
    "$VENV/bin/python" -m pip install -q --disable-pip-version-check "${wanted[@]}"
}

build_package() {
    # One CMake build tree serves the wheel and ctest, so the C++ is compiled once.
    log "building and installing hgaplan (build tree: $BUILD_DIR)"
    local extra=()
    command -v ccache >/dev/null 2>&1 && extra+=(--config-settings=cmake.define.CMAKE_CXX_COMPILER_LAUNCHER=ccache)
    # With the sanitizer build running beside it, one compile job per core (ninja's default is the
    # cores + 2), so that the two builds together do not crowd the machine's memory.
    local jobs=()
    [ -z "$SANITIZE_PID" ] || jobs=(env "CMAKE_BUILD_PARALLEL_LEVEL=${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc 2>/dev/null || echo 2)}")
    "${jobs[@]}" "$VENV/bin/python" -m pip install -q --disable-pip-version-check --no-build-isolation --no-deps \
        --config-settings=build-dir="$BUILD_DIR" --config-settings=cmake.define.HGAPLAN_BUILD_TESTS=ON \
        --config-settings=cmake.build-type=Release "${extra[@]}" "$ROOT"
}

# The sanitizer build: what ctest runs, again with AddressSanitizer + UndefinedBehaviorSanitizer
# (cmake option HGAPLAN_SANITIZE): the core, hga_plan and the C++ tests; not the Python module nor
# hga_ompl, which ctest does not run. At -O1 (with line tables for the reports' stack traces), which
# compiles the CGAL-heavy core in much less time than -O2; hga_plan, the JSON reader and writer and
# most C++ tests at -O0 (cheap to run, costly to compile: hgaplan_sanitize_light in cmake/). Any report aborts its test with exit
# code 86, distinct from hga_plan's own codes. HGAPLAN_SKIP_SANITIZE=1 skips this step.
# It needs only the Debian packages, so the test command starts it in the background (its output in
# build/sanitize.log) as soon as they are installed: it then uses the cores that pip's downloads,
# the tail of the release build and ctest leave idle, and the sanitizer-build phase is only the part
# of it not done by then. Not niced: on a quiet machine that would change only which build goes
# first (everything after ctest waits for both), on a shared one it would hand our cores to others.
SANITIZE_PID=""
SANITIZE_LOG="$ROOT/build/sanitize.log"
sanitizer_build() {
    cmake -S "$ROOT" -B "$SANITIZE_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" -DHGAPLAN_SANITIZE=ON \
        -DHGAPLAN_BUILD_PYTHON=OFF -DHGAPLAN_BUILD_OMPL=OFF -DHGAPLAN_BUILD_TESTS=ON $(launcher_args) >/dev/null
    cmake --build "$SANITIZE_DIR" -j2
}
start_sanitizer_build() {
    [ "${HGAPLAN_SKIP_SANITIZE:-0}" = 1 ] && return
    log "sanitizer build started in the background (build tree: $SANITIZE_DIR, output: $SANITIZE_LOG)"
    mkdir -p "$(dirname "$SANITIZE_LOG")"
    # In its own process group (job control on for this one command), so that it can be stopped
    # as a whole.
    set -m
    bash "$ROOT/scripts/dev.sh" sanitizer-build >"$SANITIZE_LOG" 2>&1 </dev/null &
    SANITIZE_PID=$!
    set +m
}
# On exit (a failed phase) a sanitizer build still running is stopped: its process group only.
stop_sanitizer_build() {
    [ -z "$SANITIZE_PID" ] || kill -- "-$SANITIZE_PID" 2>/dev/null || true
}
sanitizer_tests() {
    if [ "${HGAPLAN_SKIP_SANITIZE:-0}" = 1 ]; then
        log "sanitizer build skipped (HGAPLAN_SKIP_SANITIZE=1)"
        return
    fi
    log "waiting for the sanitizer build"
    local status=0
    wait "$SANITIZE_PID" || status=$?
    SANITIZE_PID=""
    if [ "$status" -ne 0 ]; then
        tail -n 60 "$SANITIZE_LOG" >&2
        log "sanitizer build failed (exit $status; its output: $SANITIZE_LOG)"
        return "$status"
    fi
    tail -n 1 "$SANITIZE_LOG" >&2
    phase "sanitizer-ctest"
    ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:exitcode=86:detect_stack_use_after_return=1:check_initialization_order=1:strict_string_checks=1 \
    UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=86 \
        ctest --test-dir "$SANITIZE_DIR" --output-on-failure -j2
}

workers() {
    local n
    n="$(nproc 2>/dev/null || echo 1)"
    echo $((n < 2 ? 1 : 2))
}

case "$MODE" in
    demo)
        install_system_packages
        setup_python
        build_package
        cd "$ROOT"
        "$VENV/bin/python" -m hgaplan demo --out "$ROOT/out" "$@"
        ;;
    test)
        trap 'stop_sanitizer_build; print_phases' EXIT
        phase install
        install_system_packages
        start_sanitizer_build
        setup_python
        phase build
        build_package
        phase ctest
        log "ctest"
        ctest --test-dir "$BUILD_DIR" --output-on-failure -j2
        phase sanitizer-build
        sanitizer_tests
        phase pytest
        log "pytest"
        cd "$ROOT"
        # Over the cores (at most 2: the machines CI runs on have 2). HGAPLAN_PYTEST_WORKERS=1
        # runs in one process.
        PATH="$VENV/bin:$PATH" "$VENV/bin/python" -m pytest -n "${HGAPLAN_PYTEST_WORKERS:-$(workers)}" "$@"
        ;;
    sanitizer-build)
        # The test command's background step (see start_sanitizer_build), not meant to be run alone.
        sanitizer_build
        ;;
    *)
        echo "usage: bash scripts/dev.sh demo|test [extra arguments]" >&2
        exit 2
        ;;
esac
