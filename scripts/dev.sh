#!/usr/bin/env bash
# One entry point for a fresh clone on Debian 12 or 13 (run as root, or with sudo available):
#   bash scripts/dev.sh demo   install what is missing, then plan the built-in example
#   bash scripts/dev.sh test   install what is missing, then run ctest and pytest
# Safe to run again: each step skips what is already done and the build is incremental.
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
PIP_TEST=("pytest>=7" "shapely>=2" "hypothesis>=6" "dask[distributed]" "toppra>=0.6")
# The plan viewer's test loads the page in a real headless browser (tests/python/test_viewer.py).
APT_TEST=(chromium)

log() { printf '\033[1m[hgaplan]\033[0m %s\n' "$*" >&2; }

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
    "$VENV/bin/python" -m pip install -q --disable-pip-version-check --no-build-isolation --no-deps \
        --config-settings=build-dir="$BUILD_DIR" --config-settings=cmake.define.HGAPLAN_BUILD_TESTS=ON --config-settings=cmake.build-type=Release "$ROOT"
}

sanitizer_tests() {
    # The core, hga_plan and the C++ tests again with AddressSanitizer + UndefinedBehaviorSanitizer
    # (cmake option HGAPLAN_SANITIZE, no Python module); any report aborts its test with exit code 86,
    # distinct from hga_plan's own codes. HGAPLAN_SKIP_SANITIZE=1 skips this step.
    if [ "${HGAPLAN_SKIP_SANITIZE:-0}" = 1 ]; then
        log "sanitizer build skipped (HGAPLAN_SKIP_SANITIZE=1)"
        return
    fi
    log "sanitizer build and ctest (build tree: $SANITIZE_DIR)"
    cmake -S "$ROOT" -B "$SANITIZE_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHGAPLAN_SANITIZE=ON \
        -DHGAPLAN_BUILD_PYTHON=OFF -DHGAPLAN_BUILD_TESTS=ON >/dev/null
    cmake --build "$SANITIZE_DIR" -j2
    ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:exitcode=86:detect_stack_use_after_return=1:check_initialization_order=1:strict_string_checks=1 \
    UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=86 \
        ctest --test-dir "$SANITIZE_DIR" --output-on-failure -j2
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
        install_system_packages
        setup_python
        build_package
        log "ctest"
        ctest --test-dir "$BUILD_DIR" --output-on-failure -j2
        sanitizer_tests
        log "pytest"
        cd "$ROOT"
        PATH="$VENV/bin:$PATH" "$VENV/bin/python" -m pytest "$@"
        ;;
    *)
        echo "usage: bash scripts/dev.sh demo|test [extra arguments]" >&2
        exit 2
        ;;
esac
