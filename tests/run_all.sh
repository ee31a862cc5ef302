#!/bin/sh
# The whole test job: what README calls "run the tests" and what CI runs.
#   1. release build: unit, scenario, header, symbol and tool tests (with the
#      end-to-end sim -> demo run and the TrackEval wrapper check), then the
#      library and parser suites again under valgrind (memcheck, leaks are
#      errors; OpenCV's and the scripts' suites are left to ASan);
#   2. debug build: the library's suites with arena guard bytes compiled in;
#   3. ASan + UBSan build: everything but the scripts;
#   4. a consumer project that pulls gentrack in as a Meson subproject;
#   5. the library alone for Cortex-M7 (arm-none-eabi, newlib): built, its
#      heap/stdio symbol check, and its code and data size.
# Build folders go under ${GENTRACK_BUILD_ROOT:-build-tests}. Exits non-zero
# on the first failure; the last line counts the tests.
set -eu
cd "$(dirname "$0")/.."
root=${GENTRACK_BUILD_ROOT:-build-tests}
mkdir -p "$root"
passed=0 failed=0 skipped=0

count() { # meson test's summary of the run just finished
    log=$1/meson-logs/testlog${2:+-$2}.txt
    ok=$(sed -n 's/^Ok: *\([0-9]*\).*/\1/p' "$log" | tail -n 1)
    fl=$(sed -n 's/^Fail: *\([0-9]*\).*/\1/p' "$log" | tail -n 1)
    sk=$(sed -n 's/^Skipped: *\([0-9]*\).*/\1/p' "$log" | tail -n 1)
    passed=$((passed + ${ok:-0})); failed=$((failed + ${fl:-0})); skipped=$((skipped + ${sk:-0}))
}

step() { printf '\n==== %s ====\n' "$*"; }

run_suite() { # dir [setup] [meson test args...]
    d=$1; su=${2:-}; shift; [ $# -gt 0 ] && shift
    if [ -n "$su" ]; then
        meson test -C "$d" --print-errorlogs --setup="$su" "$@" || { count "$d" "$su"; summary; exit 1; }
        count "$d" "$su"
    else
        meson test -C "$d" --print-errorlogs "$@" || { count "$d"; summary; exit 1; }
        count "$d"
    fi
}

summary() { printf '\ngentrack: %d passed, %d failed, %d skipped\n' "$passed" "$failed" "$skipped"; }

setup() { # builddir [options...]; a trailing plain path is the source dir
    d=$1; shift
    if [ -d "$d/meson-private" ]; then meson setup --reconfigure "$d" "$@" >/dev/null
    else meson setup "$d" "$@" >/dev/null; fi
}

step "release build"
setup "$root/release" -Dbuildtype=release -Dtests=enabled
ninja -C "$root/release"
run_suite "$root/release"

step "release build under valgrind"
run_suite "$root/release" valgrind

step "debug build (arena guards on; the library's suites)"
setup "$root/debug" -Dbuildtype=debug -Dtests=enabled -Dtools=disabled
ninja -C "$root/debug"
run_suite "$root/debug"

step "ASan + UBSan build"
setup "$root/asan" -Dbuildtype=debug -Dtests=enabled -Db_sanitize=address,undefined -Db_lundef=false
ninja -C "$root/asan"
# the scripts suite (end-to-end, TrackEval) already ran in the release build
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    run_suite "$root/asan" "" --no-suite scripts

step "gentrack as a Meson subproject of another project"
rm -rf "$root/consumer-src"
mkdir -p "$root/consumer-src/subprojects"
cp tests/consumer/meson.build tests/consumer/main.c "$root/consumer-src/"
ln -s "$(pwd)" "$root/consumer-src/subprojects/gentrack"
setup "$root/consumer" "$root/consumer-src"
ninja -C "$root/consumer"
run_suite "$root/consumer"

step "Cortex-M7 library (arm-none-eabi)"
if command -v arm-none-eabi-gcc >/dev/null 2>&1; then
    setup "$root/arm" --cross-file cross/arm-none-eabi-cortex-m7.ini -Dtests=disabled \
        -Dtools=disabled -Dexamples=disabled -Dbuildtype=minsize
    ninja -C "$root/arm"
    if sh tests/check_symbols.sh --no-double arm-none-eabi-nm "$root/arm/src/libgentrack.a"; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1)); summary; exit 1
    fi
    echo "code and data size of the Cortex-M7 library (bytes):"
    arm-none-eabi-size -t "$root/arm/src/libgentrack.a" | tail -n 1
    echo "largest stack frames (bytes):"
    cat "$root"/arm/src/*.p/*.su 2>/dev/null | sort -t"$(printf '\t')" -k2 -n -r | head -n 5 || true
else
    echo "arm-none-eabi-gcc not installed: skipping (run .ci/install-deps.sh)"
    skipped=$((skipped + 1))
fi

summary
[ "$failed" -eq 0 ]
