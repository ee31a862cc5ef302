#!/bin/sh
# The whole test job: what README calls "run the tests" and what CI runs.
#   1. release build: unit, scenario, header, symbol and tool tests (with the
#      end-to-end sim -> demo run and the TrackEval wrapper check), then the
#      library and parser suites again under valgrind (memcheck, leaks are
#      errors; OpenCV's and the scripts' suites are left to ASan);
#   2. debug build: the library's suites with arena guard bytes compiled in;
#   3. ASan + UBSan build: everything but the scripts;
#   4. a consumer project that pulls gentrack in as a Meson subproject;
#      two trackers in two threads under ThreadSanitizer; a 32-bit (i386)
#      build with its unit, header and symbol tests;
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

step "ThreadSanitizer: two trackers in two threads"
# tests/test_threads.c: two trackers run at once, then one after the other,
# with bit-identical results; TSan reports any access the two threads share.
# TSan needs its runtime (libtsan) and a memory layout it knows: on a kernel
# whose mmap randomisation it does not expect it dies before main ("FATAL:
# ThreadSanitizer: unexpected memory mapping"). A probe decides: as is, with
# ASLR off (setarch -R), or skipped.
printf 'int main(void) { return 0; }\n' >"$root/tsan-probe.c"
tsan_wrap="" tsan_skip=""
if ! ${CC:-cc} -fsanitize=thread "$root/tsan-probe.c" -o "$root/tsan-probe" 2>/dev/null; then
    tsan_skip="${CC:-cc} -fsanitize=thread does not link (no libtsan)"
elif ! "$root/tsan-probe" >/dev/null 2>"$root/tsan-probe.err"; then
    if setarch "$(uname -m)" -R "$root/tsan-probe" >/dev/null 2>&1; then
        tsan_wrap="setarch $(uname -m) -R"
        echo "TSan needs ASLR off here: running under $tsan_wrap"
    else
        tsan_skip="TSan cannot run here, not even under setarch -R: $(head -n 1 "$root/tsan-probe.err")"
    fi
fi
if [ -n "$tsan_skip" ]; then
    echo "$tsan_skip: skipping"
    skipped=$((skipped + 1))
else
    setup "$root/tsan" -Db_sanitize=thread -Dbuildtype=debug -Dtools=disabled -Dtests=enabled
    ninja -C "$root/tsan" tests/test_threads
    if [ -n "$tsan_wrap" ]; then
        # (run_suite cannot pass a wrapper: meson names the log after it)
        TSAN_OPTIONS=halt_on_error=1 meson test -C "$root/tsan" --print-errorlogs --no-rebuild \
            --wrapper "$tsan_wrap" threads || { count "$root/tsan" setarch; summary; exit 1; }
        count "$root/tsan" setarch
    else
        TSAN_OPTIONS=halt_on_error=1 run_suite "$root/tsan" "" --no-rebuild threads
    fi
fi

step "32-bit build (i386)"
# 32-bit pointers and size_t: every test of the build (unit, portable-ctz,
# threads, headers, symbols) with asserts and guard bytes on. Needs
# gcc-multilib and libcmocka-dev:i386 (.ci/install-deps.sh); the tools need
# OpenCV, which is not installed for i386. See cross/i686-linux-gnu.ini.
printf 'int main(void) { return 0; }\n' >"$root/m32-probe.c"
if ! gcc -m32 "$root/m32-probe.c" -o "$root/m32-probe" 2>/dev/null; then
    echo "gcc -m32 does not link (gcc-multilib not installed): skipping (run .ci/install-deps.sh)"
    skipped=$((skipped + 1))
elif ! PKG_CONFIG_LIBDIR=/usr/lib/i386-linux-gnu/pkgconfig pkg-config --exists cmocka; then
    echo "no i386 cmocka (libcmocka-dev:i386 not installed): skipping (run .ci/install-deps.sh)"
    skipped=$((skipped + 1))
else
    setup "$root/i386" --native-file cross/i686-linux-gnu.ini -Dbuildtype=debugoptimized \
        -Dtests=enabled -Dtools=disabled -Dexamples=disabled
    ninja -C "$root/i386"
    run_suite "$root/i386"
fi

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
