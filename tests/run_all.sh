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
#   5. the library for Cortex-M7 (arm-none-eabi, newlib): built, its
#      heap/stdio symbol check, its code and data size; then the Cortex-M7
#      example (examples/cortex-m7) under QEMU's mps2-an500, whose per-frame
#      checksums must equal the host build's; stack per public call (measured
#      on the target and from the static call graph) within 1 KiB, code within
#      its regression ceiling (the 28 KiB target reported), instructions per
#      step reported; then the firmware profile (features left out, see
#      docs/porting.md): its example's checksums equal to the full build's,
#      its linked code within 28 KiB, and the features suite on the host
#      with every switch left out;
#      then what each switch saves on its own, reported.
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

linked_sizes() { # linker map: the library's code, its data+bss, libc's code, the app's code, data+bss
    # the input sections from libgentrack.a (text and rodata are code, in flash)
    awk 'function hex(s,  i, v) { v = 0; s = tolower(s); sub(/^0x/, "", s)
                 for (i = 1; i <= length(s); i++) v = v * 16 + index("0123456789abcdef", substr(s, i, 1)) - 1
                 return v }
             function add(sec, size, file,  kind, who) {
                 if (sec ~ /^\.(text|rodata|ARM\.ex)/) kind = "code"; else if (sec ~ /^\.data/) kind = "data"
                 else if (sec ~ /^(\.bss|COMMON)/) kind = "bss"; else return
                 who = file ~ /libgentrack\.a\(/ ? "lib" : (file ~ /\/lib[a-z_]*\.a\(/ ? "libc" : "app")
                 sum[who "," kind] += hex(size) }
             /^Linker script and memory map/ { on = 1; next }
             !on { next }
             /^ [.A-Za-z_][^ ]*$/ { sec = $1; next }
             /^ [.A-Za-z_][^ ]* +0x[0-9a-f]+ +0x[0-9a-f]+ +[^ ]/ { add($1, $3, $4); sec = ""; next }
             sec != "" && /^ +0x[0-9a-f]+ +0x[0-9a-f]+ +[^ ]/ { add(sec, $2, $3) }
             { sec = "" }
             END { printf "%d %d %d %d %d\n", sum["lib,code"], sum["lib,data"] + sum["lib,bss"], sum["libc,code"],
                   sum["app,code"], sum["app,data"] + sum["app,bss"] }' "$1"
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
# Built as a static library only (-Ddefault_library=static), so the build
# files' single-kind path is built and tested too (the others build both).
printf 'int main(void) { return 0; }\n' >"$root/m32-probe.c"
if ! gcc -m32 "$root/m32-probe.c" -o "$root/m32-probe" 2>/dev/null; then
    echo "gcc -m32 does not link (gcc-multilib not installed): skipping (run .ci/install-deps.sh)"
    skipped=$((skipped + 1))
elif ! PKG_CONFIG_LIBDIR=/usr/lib/i386-linux-gnu/pkgconfig pkg-config --exists cmocka; then
    echo "no i386 cmocka (libcmocka-dev:i386 not installed): skipping (run .ci/install-deps.sh)"
    skipped=$((skipped + 1))
else
    setup "$root/i386" --native-file cross/i686-linux-gnu.ini -Dbuildtype=debugoptimized \
        -Ddefault_library=static -Dtests=enabled -Dtools=disabled -Dexamples=disabled
    ninja -C "$root/i386"
    run_suite "$root/i386"
fi

step "libFuzzer harnesses (bounded)"
# tests/fuzz (docs/security.md, "Fuzzing"): fuzz_tracker (the library's API
# with edge-value configurations, detections and calls; invariants and
# determinism asserted), fuzz_tracker_quick (the same on 8 operations and one
# run: breadth, over two thousand executions a second) and fuzz_parsers
# (det.txt, seqinfo.ini, config files), built with clang, libFuzzer, ASan
# and UBSan, each run for
# ${GENTRACK_FUZZ_SECONDS:-20} s on a fresh copy of its seed corpus (the tree
# stays clean). A crash, a sanitizer report, a broken invariant, a leak or a
# hang fails the job; the input that did it is left in $root/fuzz/.
printf 'int LLVMFuzzerTestOneInput(const unsigned char *d, unsigned long n) { (void)d; (void)n; return 0; }\n' \
    >"$root/fuzz-probe.c"
if ! command -v clang >/dev/null 2>&1 || ! command -v clang++ >/dev/null 2>&1; then
    echo "clang not installed: skipping (run .ci/install-deps.sh)"
    skipped=$((skipped + 1))
elif ! clang -fsanitize=fuzzer "$root/fuzz-probe.c" -o "$root/fuzz-probe" 2>/dev/null; then
    echo "clang -fsanitize=fuzzer does not link (libclang-rt-14-dev not installed): skipping (run .ci/install-deps.sh)"
    skipped=$((skipped + 1))
else
    (CC=clang CXX=clang++ && export CC CXX &&
        setup "$root/fuzz" -Dbuildtype=debug -Dfuzz=enabled -Dtools=disabled -Dexamples=disabled)
    ninja -C "$root/fuzz" tests/fuzz/fuzz_tracker tests/fuzz/fuzz_tracker_quick tests/fuzz/fuzz_parsers
    for h in tracker tracker_quick parsers; do
        work=$(mktemp -d "${TMPDIR:-/tmp}/gentrack-fuzz-$h.XXXXXX")
        cp tests/fuzz/corpus/${h%_quick}/* "$work/"
        dict=""
        [ -f "tests/fuzz/$h.dict" ] && dict="-dict=tests/fuzz/$h.dict"
        log="$root/fuzz/fuzz_$h.log"
        if "$root/fuzz/tests/fuzz/fuzz_$h" -max_total_time="${GENTRACK_FUZZ_SECONDS:-20}" -max_len=4096 \
            -timeout=10 -rss_limit_mb=1024 -print_final_stats=1 -artifact_prefix="$root/fuzz/$h-" \
            $dict "$work" >"$log" 2>&1; then
            passed=$((passed + 1))
            echo "fuzz_$h: $(sed -n 's/^stat::number_of_executed_units: *//p' "$log") runs," \
                "$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log") per second, no failure"
            rm -rf "$work"
        else
            failed=$((failed + 1))
            tail -n 40 "$log"
            echo "FAIL: fuzz_$h (log $log; the input is $root/fuzz/$h-*; reproduce:" \
                "$root/fuzz/tests/fuzz/fuzz_$h <that file>)"
            rm -rf "$work"
            summary; exit 1
        fi
    done
fi

step "Cortex-M7 library (arm-none-eabi)"
if command -v arm-none-eabi-gcc >/dev/null 2>&1; then
    # the whole library as firmware builds it (README's cross command without
    # the firmware profile's switches): -Os, no asserts, no guard bytes
    setup "$root/arm" --cross-file cross/arm-none-eabi-cortex-m7.ini -Dtests=disabled \
        -Dtools=disabled -Dexamples=enabled -Dbuildtype=minsize -Db_ndebug=true
    ninja -C "$root/arm"
    if sh tests/check_symbols.sh --no-double arm-none-eabi-nm "$root/arm/src/libgentrack.a"; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1)); summary; exit 1
    fi
    echo "code and data size of the Cortex-M7 library (bytes):"
    arm-none-eabi-size -t "$root/arm/src/libgentrack.a" | tail -n 1
    echo "largest stack frames (bytes, -fstack-usage):"
    cat "$root"/arm/src/libgentrack.a.p/*.su 2>/dev/null | sort -t"$(printf '\t')" -k2 -n -r | head -n 5 || true
    # every public call's deepest path in GCC's call graph (-fcallgraph-info=su
    # in the cross file) against the stack budget: a hard failure
    echo "worst stack per public call (bytes, static call graph):"
    if python3 tests/stackusage/worst_stack.py include/gentrack/gentrack.h "${GENTRACK_STACK_BUDGET:-1024}" \
        "$root/arm/src/libgentrack.a.p" | sed 's/^/  /'; then
        passed=$((passed + 1))
    else
        echo "FAIL: a public call needs more stack than the budget on the Cortex-M7"
        failed=$((failed + 1)); summary; exit 1
    fi

    # The Cortex-M7 example: the same scene and checksums under QEMU and on
    # the host (release build). A checksum that differs fails hard; the sizes,
    # stacks and instruction counts are reported for CI.
    # Budgets (GENTRACK_STACK_BUDGET / GENTRACK_CODE_BUDGET /
    # GENTRACK_CODE_CEILING change them): STACK_BUDGET, the stack of every
    # public call measured on the target, fails the run. CODE_BUDGET (28 KiB)
    # is issue 11's target for the code: the firmware profile below must fit
    # it (a failure); the full library, with the whole 0.2 API, is reported
    # against it, and CODE_CEILING, a regression ceiling about 5% above its
    # size, fails the run (GENTRACK_ENFORCE_BUDGETS=1 makes CODE_BUDGET fail
    # for the full library too). 0.3's camera estimate and score reading
    # (about 4 KB) moved the ceiling from 40 to 43 KiB.
    STACK_BUDGET=${GENTRACK_STACK_BUDGET:-1024}
    CODE_BUDGET=${GENTRACK_CODE_BUDGET:-28672}
    CODE_CEILING=${GENTRACK_CODE_CEILING:-44032}
    enforce=${GENTRACK_ENFORCE_BUDGETS:-0}
    m7=$root/arm/examples/cortex-m7
    if command -v qemu-system-arm >/dev/null 2>&1; then
        # QEMU 7.2 writes semihosting output to stderr
        rc=0
        timeout 300 qemu-system-arm -M mps2-an500 -nographic -semihosting -icount shift=0 \
            -kernel "$m7/gentrack-m7.elf" </dev/null >"$m7/qemu-stdout.txt" 2>"$m7/target.txt" || rc=$?
        if [ "$rc" -ne 0 ]; then
            echo "FAIL: the Cortex-M7 example under QEMU exited with status $rc (124: timed out):"
            tail -n 5 "$m7/target.txt" "$m7/qemu-stdout.txt"
            failed=$((failed + 1)); summary; exit 1
        fi
        rc=0
        "$root/release/examples/gentrack-example-m7-host" >"$m7/host.txt" || rc=$?
        if [ "$rc" -ne 0 ]; then
            echo "FAIL: the host variant of the Cortex-M7 example exited with status $rc:"
            tail -n 5 "$m7/host.txt"
            failed=$((failed + 1)); summary; exit 1
        fi
        grep -E '^(frame|total) ' "$m7/target.txt" >"$m7/target.crc" || true
        grep -E '^(frame|total) ' "$m7/host.txt" >"$m7/host.crc" || true
        grep '^pan ' "$m7/target.txt" >"$m7/target.pan" || true
        grep '^pan ' "$m7/host.txt" >"$m7/host.pan" || true
        if [ "$(grep -c '^frame ' "$m7/target.crc")" -eq 300 ] && cmp -s "$m7/target.crc" "$m7/host.crc" &&
            [ "$(grep -c '^pan ' "$m7/target.pan")" -eq 60 ] && cmp -s "$m7/target.pan" "$m7/host.pan"; then
            echo "OK: the 300 frame checksums and the total are the same on the Cortex-M7 and on the host," \
                "and the 60 of the panning scene, whose camera motion is estimated from the boxes" \
                "($(awk '$6 == 2' "$m7/target.pan" | wc -l) steps applied an estimate)"
            passed=$((passed + 1))
        else
            echo "FAIL: the Cortex-M7 example's checksums are not the host's:"
            awk 'NR == FNR { t[FNR] = $0; n = FNR; next }
                 t[FNR] != $0 { printf "  first difference, line %d\n  target: %s\n  host:   %s\n", FNR, t[FNR], $0; d = 1; exit }
                 END { if (!d) printf "  target %d lines, host %d (300 frames and a total expected)\n", n, FNR }' \
                "$m7/target.crc" "$m7/host.crc"
            diff "$m7/target.pan" "$m7/host.pan" | head -n 4
            failed=$((failed + 1)); summary; exit 1
        fi
        over=0
        # library code linked into the example
        linked_sizes "$m7/gentrack-m7.map" >"$m7/linked.txt"
        read -r lib_code lib_ram libc_code app_code app_ram <"$m7/linked.txt"
        whole=$(arm-none-eabi-size -t "$root/arm/src/libgentrack.a" | tail -n 1 | awk '{print $1}')
        echo "Cortex-M7 code size (bytes): libgentrack.a $whole in all; linked into the example:" \
            "the library $lib_code code + $lib_ram data, libc/libm $libc_code, the example $app_code code" \
            "+ $app_ram data and bss (its arena; the stack is 16 KiB more)"
        for c in "whole libgentrack.a:$whole" "library code linked:$lib_code"; do
            if [ "${c##*:}" -gt "$CODE_CEILING" ]; then
                echo "FAIL: ${c%:*} ${c##*:} bytes: above CODE_CEILING=$CODE_CEILING (code grew)"
                failed=$((failed + 1)); summary; exit 1
            elif [ "${c##*:}" -gt "$CODE_BUDGET" ]; then
                echo "  ${c%:*} ${c##*:}: over budget (CODE_BUDGET=$CODE_BUDGET), within CODE_CEILING=$CODE_CEILING"
                over=1
            else
                echo "  ${c%:*} ${c##*:}: within CODE_BUDGET=$CODE_BUDGET"
            fi
        done
        echo "Cortex-M7 stack per public call (bytes, painted and measured on the target):"
        grep '^stack ' "$m7/target.txt" >"$m7/stack.txt" || true
        stack_over=0
        while read -r _ fn bytes; do
            if [ "$bytes" -gt "$STACK_BUDGET" ]; then
                echo "  stack $fn $bytes: over budget (STACK_BUDGET=$STACK_BUDGET)"; stack_over=1
            else
                echo "  stack $fn $bytes (budget $STACK_BUDGET)"
            fi
        done <"$m7/stack.txt"
        if [ "$stack_over" -eq 1 ] || [ ! -s "$m7/stack.txt" ]; then
            echo "FAIL: a public call's measured stack is over STACK_BUDGET (or none was measured)"
            failed=$((failed + 1)); summary; exit 1
        fi
        passed=$((passed + 1))
        echo "Cortex-M7 instructions per gentrack_step (300 frames):"
        grep -E '^(clock|calibration|insns_per_step|arena) ' "$m7/target.txt" | sed 's/^/  /'
        if ! grep -q '^calibration .* ok$' "$m7/target.txt"; then
            echo "  warning: the instruction counts are not to be trusted (see the calibration line)"
        fi
        if [ "$over" -eq 1 ]; then
            if [ "$enforce" = 1 ]; then
                echo "FAIL: over a Cortex-M7 budget (GENTRACK_ENFORCE_BUDGETS=1)"
                failed=$((failed + 1)); summary; exit 1
            fi
            echo "over a Cortex-M7 budget: reported only for now (GENTRACK_ENFORCE_BUDGETS=1 fails on it)"
        fi

        # The firmware profile, README's cross command (docs/porting.md,
        # "Leaving features out"): a
        # robot's firmware keeps camera motion, groups, classes, time, track
        # history and save/restore, and leaves out the appearance descriptors,
        # the global association mode (the paper's ablation baseline), the
        # camera estimate from the boxes (a robot passes its odometry) and the
        # status sentences. Its example must give the full build's checksums
        # for the 300 frames (none of those changes the ids or boxes of this
        # motion-only, clustered scene of a still camera; the panning scene
        # after it does differ without the estimate) and the library code it
        # links must fit CODE_BUDGET: both hard failures. The features suite runs on the
        # host with every switch left out, so each one's refusals are tested.
        fw="-Dstatus_strings=false -Dleave_out=appearance,global_assoc,camera_estimate"
        all_out="-Dstatus_strings=false -Dleave_out=appearance,groups,camera,global_assoc"
        # shellcheck disable=SC2086
        setup "$root/arm-fw" --cross-file cross/arm-none-eabi-cortex-m7.ini -Dtests=disabled \
            -Dtools=disabled -Dexamples=enabled -Dbuildtype=minsize -Db_ndebug=true $fw
        ninja -C "$root/arm-fw"
        if ! sh tests/check_symbols.sh --no-double arm-none-eabi-nm "$root/arm-fw/src/libgentrack.a"; then
            failed=$((failed + 1)); summary; exit 1
        fi
        # shellcheck disable=SC2086
        setup "$root/fw" -Dbuildtype=release -Dtests=enabled -Dtools=disabled -Dexamples=enabled $all_out
        ninja -C "$root/fw"
        run_suite "$root/fw"
        fwm7=$root/arm-fw/examples/cortex-m7
        rc=0
        timeout 300 qemu-system-arm -M mps2-an500 -nographic -semihosting -icount shift=0 \
            -kernel "$fwm7/gentrack-m7.elf" </dev/null >"$fwm7/qemu-stdout.txt" 2>"$fwm7/target.txt" || rc=$?
        grep -E '^(frame|total) ' "$fwm7/target.txt" >"$fwm7/target.crc" || true
        if [ "$rc" -ne 0 ] || ! cmp -s "$fwm7/target.crc" "$m7/host.crc"; then
            echo "FAIL: the firmware profile's Cortex-M7 example (status $rc) does not give the full build's checksums"
            failed=$((failed + 1)); summary; exit 1
        fi
        linked_sizes "$fwm7/gentrack-m7.map" >"$fwm7/linked.txt"
        read -r fw_code _ _ _ _ <"$fwm7/linked.txt"
        echo "firmware profile ($fw): library code linked into the example $fw_code bytes," \
            "$(grep '^insns_per_step' "$fwm7/target.txt"), the same checksums as the full build"
        if [ "$fw_code" -gt "$CODE_BUDGET" ]; then
            echo "FAIL: the firmware profile links $fw_code bytes of library code: above CODE_BUDGET=$CODE_BUDGET"
            failed=$((failed + 1)); summary; exit 1
        fi
        echo "  within CODE_BUDGET=$CODE_BUDGET"
        passed=$((passed + 1))

        # What each switch saves on its own, left out of the full library:
        # the library code the example links, reported (docs/memory.md).
        echo "Cortex-M7 library code each switch saves, left out of the full build alone ($lib_code bytes):"
        for sw in appearance groups camera camera_estimate global_assoc status_strings; do
            if [ "$sw" = status_strings ]; then opt=-Dstatus_strings=false; else opt=-Dleave_out=$sw; fi
            setup "$root/arm-no-$sw" --cross-file cross/arm-none-eabi-cortex-m7.ini -Dtests=disabled \
                -Dtools=disabled -Dexamples=enabled -Dbuildtype=minsize -Db_ndebug=true "$opt"
            ninja -C "$root/arm-no-$sw" examples/cortex-m7/gentrack-m7.elf >/dev/null
            sw_code=$(linked_sizes "$root/arm-no-$sw/examples/cortex-m7/gentrack-m7.map" | cut -d ' ' -f 1)
            echo "  $opt: $sw_code bytes, $((lib_code - sw_code)) saved"
        done
    else
        echo "qemu-system-arm not installed: skipped the Cortex-M7 example (run .ci/install-deps.sh)"
        skipped=$((skipped + 1))
    fi
else
    echo "arm-none-eabi-gcc not installed: skipping (run .ci/install-deps.sh)"
    skipped=$((skipped + 1))
fi

summary
[ "$failed" -eq 0 ]
