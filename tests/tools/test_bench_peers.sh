#!/bin/sh
# Tests tools/gentrack-bench-peers (gentrack against trackforge, timed in one run)
# on a short simulated robot scene (no data files needed):
#   - it exits 0 and prints one row for gentrack and one per trackforge tracker,
#     each with positive median <= p90 <= p99 times, and a gentrack/peer ratio;
#   - the summary line of gentrack-bench is passed through;
#   - arguments after -- reach gentrack-bench (--assoc global shows as assoc_mode=0);
#   - gentrack's instructions per frame: from perf events, or else from callgrind
#     where valgrind is installed (a positive count, the same in a second run
#     of the same scene), or else "unavailable"; --no-instructions: "not counted";
#   - gentrack-bench --callgrind itself: each run's line names its source (perf,
#     callgrind or none) with a positive count for perf and callgrind, the same
#     callgrind count in every run, and --times works beside it;
#   - an unknown peer and --rounds 0 are refused with exit 2, naming the problem;
#   - --scaling 5,10 (20 frames, one round, --plot): one row per target count in
#     the ms-per-frame and the per-target tables, each with the target count, a
#     width proportional to it and positive numbers for the four gentrack modes
#     and the three peers; per-stage and counter tables; a PNG; a bad target list,
#     an unknown mode and --plot without --scaling are refused with exit 2.
#
# usage: test_bench_peers.sh BUILD_TOOLS_DIR   (the folder holding gentrack-bench)
# Environment: GENTRACK_BENCH_VENV passed through (default ~/.cache/gentrack/bench-venv;
# the first run creates it: pip install trackforge and numpy).
# Exit: 0 passed, 1 failure, 77 skipped (no python3 or no venv module).
set -u
here=$(CDPATH= cd -- "$(dirname -- "$0")" && pwd) || exit 1
repo=$(CDPATH= cd -- "$here/../.." && pwd) || exit 1
SCRIPT=$repo/tools/gentrack-bench-peers
[ $# -ge 1 ] || { echo "usage: $0 BUILD_TOOLS_DIR" >&2; exit 1; }
BENCH=$1/gentrack-bench
if ! command -v python3 >/dev/null 2>&1 || ! python3 -c 'import venv, ensurepip' 2>/dev/null; then
    echo "SKIP: python3 with venv/ensurepip not found"
    exit 77
fi
pass=0 fail=0
ok() { pass=$((pass + 1)); echo "ok: $*"; }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT

python3 "$SCRIPT" --preset robot --frames 60 --rounds 2 --bench "$BENCH" -- --assoc global \
    >"$tmp/out" 2>"$tmp/err"
rc=$?
if [ $rc -ne 0 ]; then
    bad "run exited $rc"; cat "$tmp/err"
else
    ok "run exits 0"
    rows=$(grep -cE '^(gentrack|trackforge (SORT|BYTETRACK|OCSORT)) ' "$tmp/out")
    [ "$rows" -eq 4 ] && ok "four tracker rows" || { bad "rows: $rows"; cat "$tmp/out"; }
    if awk '/^(gentrack|trackforge) / { n = ($1 == "gentrack") ? 2 : 3;
              m = $n; p = $(n + 1); q = $(n + 2);
              if (!(m > 0 && m <= p && p <= q)) bad = 1;
              if ($1 == "trackforge" && $(n + 3) !~ /^[0-9.]+x$/) bad = 1 }
            END { exit bad }' "$tmp/out"; then
        ok "median <= p90 <= p99, ratios printed"
    else
        bad "times or ratios malformed"; cat "$tmp/out"
    fi
    grep -q '^gentrack-bench .*assoc_mode=0 ' "$tmp/out" && ok "arguments after -- reach gentrack-bench" \
        || { bad "no assoc_mode=0 summary"; cat "$tmp/out"; }
    instr=$(sed -n 's/^gentrack_step instructions per frame: //p' "$tmp/out")
    if grep -q 'instructions_per_frame=[0-9]' "$tmp/out"; then
        case $instr in [1-9]*" (perf events)") ok "instructions from perf: $instr" ;;
                       *) bad "instructions line with perf: '$instr'" ;; esac
    elif command -v valgrind >/dev/null 2>&1; then
        case $instr in
            [1-9]*" (callgrind, gentrack_step inclusive, 60 frames)")
                ok "instructions from callgrind: $instr"
                python3 "$SCRIPT" --preset robot --frames 60 --rounds 1 --peers SORT --bench "$BENCH" \
                    -- --assoc global >"$tmp/out2" 2>"$tmp/err"
                again=$(sed -n 's/^gentrack_step instructions per frame: //p' "$tmp/out2")
                [ "$again" = "$instr" ] && ok "the same count in a second run" \
                    || bad "callgrind counts differ: '$instr' then '$again'" ;;
            *) bad "instructions line with valgrind: '$instr'" ;;
        esac
    else
        case $instr in "unavailable (gentrack-bench: --callgrind: valgrind not found;"*) ok "instructions unavailable" ;;
                       *) bad "instructions line without perf or valgrind: '$instr'" ;; esac
    fi
fi

"$BENCH" --preset robot --frames 20 --repeat 2 --no-stages --callgrind --times "$tmp/times" >"$tmp/cg" 2>"$tmp/err"
rc=$?
src=$(sed -n 's/.* instructions_source=\([a-z]*\).*/\1/p' "$tmp/cg" | sort -u)
counts=$(sed -n 's/.* instructions_per_frame=\([^ ]*\) .*/\1/p' "$tmp/cg" | sort -u)
if [ $rc -ne 0 ] || [ "$(grep -c '^gentrack-bench ' "$tmp/cg")" -ne 2 ]; then
    bad "gentrack-bench --callgrind (rc $rc)"; cat "$tmp/cg" "$tmp/err"
elif [ "$src" = perf ]; then
    case $counts in *unavailable*) bad "perf source without a count" ;; *) ok "gentrack-bench: perf counts" ;; esac
elif command -v valgrind >/dev/null 2>&1; then
    case $src:$counts in
        callgrind:[1-9]*) [ "$(printf '%s\n' "$counts" | wc -l)" -eq 1 ] \
            && ok "gentrack-bench --callgrind: $counts a frame in both runs" || bad "callgrind counts differ: $counts" ;;
        *) bad "gentrack-bench --callgrind: source '$src', count '$counts'" ;;
    esac
else
    [ "$src:$counts" = "none:unavailable" ] && ok "gentrack-bench --callgrind without valgrind: unavailable" \
        || bad "without valgrind: '$src' '$counts'"
fi
[ "$(grep -c . "$tmp/times")" -eq 20 ] && ok "--times with --callgrind: 20 frames" || bad "--times file: $(wc -l <"$tmp/times") lines"

python3 "$SCRIPT" --preset robot --frames 20 --rounds 1 --peers SORT --no-instructions --bench "$BENCH" \
    >"$tmp/out" 2>"$tmp/err"
# (a perf count comes with every run, so it is printed even then)
if grep -q '^gentrack_step instructions per frame: not counted (--no-instructions)$' "$tmp/out" ||
   { grep -q 'instructions_source=perf' "$tmp/out" &&
     grep -q '^gentrack_step instructions per frame: [1-9][0-9,]* (perf events)$' "$tmp/out"; }; then
    ok "--no-instructions: no callgrind run"
else
    bad "--no-instructions"; cat "$tmp/out" "$tmp/err"
fi

python3 "$SCRIPT" --preset robot --peers FOO --bench "$BENCH" >/dev/null 2>"$tmp/err"
rc=$?
[ $rc -eq 2 ] && grep -q "unknown peer 'FOO'" "$tmp/err" && ok "unknown peer refused" || bad "unknown peer (rc $rc)"
python3 "$SCRIPT" --preset robot --rounds 0 --bench "$BENCH" >/dev/null 2>"$tmp/err"
rc=$?
[ $rc -eq 2 ] && grep -q "rounds" "$tmp/err" && ok "--rounds 0 refused" || bad "--rounds 0 (rc $rc)"

python3 "$SCRIPT" --scaling 5,10 --frames 20 --rounds 1 --plot "$tmp/scaling.png" --bench "$BENCH" \
    >"$tmp/out" 2>"$tmp/err"
rc=$?
if [ $rc -ne 0 ]; then
    bad "--scaling exited $rc"; cat "$tmp/err"
else
    ok "--scaling exits 0"
    # rows of the two timing tables: | N | width | dets/frame | 4 modes | 3 peers |
    for table in "median ms per frame" "microseconds per target"; do
        if awk -v want="$table" '
              index($0, want) == 1 { on = 1; next }
              on && /^(median|microseconds|gentrack) / { on = 0 }
              on && /^\| [0-9]/ { n = split($0, c, "|"); rows++
                  if (n - 2 != 10) bad = 1
                  ns = ns " " c[2] + 0
                  if (c[3] + 0 != 16 * (c[2] + 0)) bad = 1
                  for (i = 4; i <= 11; i++) if (!(c[i] + 0 > 0)) bad = 1 }
              END { if (rows != 2 || ns != " 5 10") bad = 1; exit bad }' "$tmp/out"; then
            ok "--scaling: '$table' has one row per N with positive numbers"
        else
            bad "--scaling: '$table' malformed"; cat "$tmp/out"
        fi
    done
    grep -q '^| auto | pso | ' "$tmp/out" && grep -q '^| region | 10 | ' "$tmp/out" \
        && ok "--scaling: per-stage and counter tables" || { bad "no stage or counter rows"; cat "$tmp/out"; }
    if [ "$(head -c 4 "$tmp/scaling.png" 2>/dev/null | od -An -c | tr -d ' ')" = "211PNG" ]; then
        ok "--plot writes a PNG"
    else
        bad "--plot: no PNG"; cat "$tmp/err"
    fi
fi
for args in "--scaling 0,10" "--scaling ten" "--scaling 5 --modes nearest" "--preset robot --plot $tmp/x.png"; do
    # shellcheck disable=SC2086
    python3 "$SCRIPT" $args --bench "$BENCH" >/dev/null 2>"$tmp/err"
    rc=$?
    [ $rc -eq 2 ] && [ -s "$tmp/err" ] && ok "refused: $args" || bad "not refused (rc $rc): $args"
done

echo "bench-peers: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
