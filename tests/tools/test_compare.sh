#!/bin/sh
# Tests tools/gentrack-compare (gentrack against peer trackers, one TrackEval table)
# on the TUD-Campus fixture of the shared data:
#   - gentrack (seeds 1,2), boxmot ByteTrack and trackforge ByteTrack run, exit 0;
#   - the JSON has a COMBINED and a TUD-Campus row for each of them, HOTA/IDF1 in
#     [0,100], MOTA finite and <= 100, IDSW a non-negative integer, and gentrack's
#     row records seeds [1, 2];
#   - the PNG exists and starts with the PNG signature;
#   - an unknown tracker name exits non-zero naming the valid trackers;
#   - a missing --seq folder exits non-zero naming it.
#
# usage: test_compare.sh BUILD_TOOLS_DIR   (the folder holding gentrack-demo)
#
# Environment:
#   GENTRACK_COMPARE        the script to test (default <repo>/tools/gentrack-compare)
#   GENTRACK_COMPARE_VENV   passed through: its venv (default
#                           ~/.cache/gentrack/compare-venv); the first run creates it
#                           (pip and the boxmot native builds: a few minutes).
#
# Exit: 0 passed, 1 failure, 77 skipped (no ../shared/data, or no python3).
set -u

here=$(CDPATH= cd -- "$(dirname -- "$0")" && pwd) || exit 1
repo=$(CDPATH= cd -- "$here/../.." && pwd) || exit 1
COMPARE=${GENTRACK_COMPARE:-$repo/tools/gentrack-compare}
DATA=$(dirname -- "$0")/../../../shared/data
SEQ=$DATA/tud/TUD-Campus

if [ $# -lt 1 ]; then
    echo "usage: $0 BUILD_TOOLS_DIR" >&2
    exit 1
fi
TOOLS=$1
DEMO=$TOOLS/gentrack-demo

if [ ! -d "$DATA" ]; then
    echo "SKIP: $DATA not found (MOTChallenge fixtures are not part of the project)"
    exit 77
fi
if ! command -v python3 >/dev/null 2>&1; then
    echo "SKIP: python3 not found; gentrack-compare needs it"
    exit 77
fi
for f in "$COMPARE" "$DEMO" "$SEQ/seqinfo.ini"; do
    if [ ! -f "$f" ]; then
        echo "FAIL: $f not found"
        exit 1
    fi
done

tmp=$(mktemp -d "${TMPDIR:-/tmp}/gentrack-test-compare.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
trap 'exit 130' INT TERM

passed=0
failed=0
ok()  { passed=$((passed + 1)); echo "ok   - $1"; }
bad() { failed=$((failed + 1)); echo "FAIL - $1"; }
show() { sed 's/^/    | /' "$1" | tail -n "${2:-25}"; }

# run NAME ARGS...: gentrack-compare ARGS, stdout to $tmp/NAME.out, stderr to
# $tmp/NAME.err, exit status in $rc.
run() {
    _name=$1; shift
    python3 "$COMPARE" "$@" >"$tmp/$_name.out" 2>"$tmp/$_name.err"
    rc=$?
    # Show venv set-up (first use) as it happened.
    grep -E '^gentrack-compare: (creating|pip install|compiling|venv ready|waiting)' \
        "$tmp/$_name.err" || :
}

# 1. the comparison itself
start=$(date +%s)
run main --seq "$SEQ" --trackers gentrack,bytetrack,tf-bytetrack --seeds 1,2 \
    --demo "$DEMO" --json "$tmp/out.json" --png "$tmp/out.png"
end=$(date +%s)
if [ "$rc" -eq 0 ]; then
    ok "gentrack-compare on TUD-Campus exits 0 ($((end - start)) s)"
    sed -n '/^COMBINED/,/^$/p' "$tmp/main.out" | sed 's/^/    /'
else
    bad "gentrack-compare on TUD-Campus exited $rc"
    show "$tmp/main.err"
    show "$tmp/main.out"
fi

if [ -f "$tmp/out.json" ]; then
    if python3 - "$tmp/out.json" >"$tmp/json.log" 2>&1 <<'EOF'
import json, math, sys
d = json.load(open(sys.argv[1]))
want = ['gentrack', 'bytetrack', 'tf-bytetrack']
errors = []
for block in ('COMBINED', 'TUD-Campus'):
    rows = {r['tracker']: r for r in d['results'].get(block, [])}
    for t in want:
        r = rows.get(t)
        if r is None:
            errors.append('%s: no row for %s (status: %s)'
                          % (block, t, d['trackers'].get(t)))
            continue
        for k in ('HOTA', 'IDF1'):
            v = r.get(k)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and 0 <= v <= 100):
                errors.append('%s %s: %s = %r not in [0, 100]' % (block, t, k, v))
        v = r.get('MOTA')
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v <= 100):
            errors.append('%s %s: MOTA = %r not finite and <= 100' % (block, t, v))
        v = r.get('IDSW')
        if not (isinstance(v, int) and not isinstance(v, bool) and v >= 0):
            errors.append('%s %s: IDSW = %r not a non-negative integer' % (block, t, v))
    g = rows.get('gentrack')
    if g is not None:
        if g.get('seeds') != [1, 2] or len(g.get('per_seed', [])) != 2:
            errors.append('%s gentrack: seeds %r, %d per-seed rows; want [1, 2] and 2'
                          % (block, g.get('seeds'), len(g.get('per_seed', []))))
        if not g['HOTA_min'] <= g['HOTA'] <= g['HOTA_max']:
            errors.append('%s gentrack: mean HOTA outside its seed range' % block)
if d['rules']['benchmark'] != 'MOT15':
    errors.append('TUD gt must get MOT15 rules, got %s' % d['rules']['benchmark'])
for e in errors:
    print(e)
c = {r['tracker']: r for r in d['results']['COMBINED']}
print('   ', ', '.join('%s HOTA %.2f IDF1 %.2f MOTA %.2f IDSW %d'
                      % (t, c[t]['HOTA'], c[t]['IDF1'], c[t]['MOTA'], c[t]['IDSW'])
                      for t in want if t in c))
sys.exit(1 if errors else 0)
EOF
    then
        ok "JSON: a finite, in-range row per tracker; gentrack records seeds 1,2"
        cat "$tmp/json.log"
    else
        bad "JSON rows"
        show "$tmp/json.log"
    fi
else
    bad "no JSON file written"
fi

if [ -f "$tmp/out.png" ] && python3 - "$tmp/out.png" <<'EOF'
import sys
sys.exit(0 if open(sys.argv[1], 'rb').read(8) == b'\x89PNG\r\n\x1a\n' else 1)
EOF
then
    ok "PNG written, with the PNG signature"
else
    bad "PNG missing or not a PNG"
fi

# 2. an unknown tracker name
run unknown --seq "$SEQ" --trackers gentrack,nosuchtracker --demo "$DEMO"
if [ "$rc" -ne 0 ] && grep -q 'nosuchtracker' "$tmp/unknown.err" \
        && grep -q 'rf-bytetrack' "$tmp/unknown.err" && grep -q 'tf-ocsort' "$tmp/unknown.err"; then
    ok "unknown tracker: exit $rc, message names the valid trackers"
else
    bad "unknown tracker: exit $rc"
    show "$tmp/unknown.err"
fi

# 3. a missing sequence folder
run noseq --seq "$tmp/no-such-seq" --trackers gentrack --demo "$DEMO"
if [ "$rc" -ne 0 ] && grep -q "no-such-seq" "$tmp/noseq.err"; then
    ok "missing --seq folder: exit $rc, message names it"
else
    bad "missing --seq folder: exit $rc"
    show "$tmp/noseq.err"
fi

# 4. --dev-set: the groups under a data folder, each with its own protocol and
# COMBINED; a group whose folders are missing is left out and named. Here a
# data folder holding only KITTI-17 (the shortest MOT15 sequence).
mkdir -p "$tmp/dev/mot15" "$tmp/empty"
ln -s "$(CDPATH= cd -- "$DATA/mot15/KITTI-17" && pwd)" "$tmp/dev/mot15/KITTI-17"
run dev --dev-set "$tmp/dev" --trackers gentrack --seeds 1 --demo "$DEMO" --json "$tmp/dev.json"
if [ "$rc" -eq 0 ] && grep -q '^==== MOT15: whole sequences' "$tmp/dev.out" && ! grep -q '^==== MOT17' "$tmp/dev.out" \
        && grep -q 'mot17/MOT17-02: no such sequence folder; left out' "$tmp/dev.err" \
        && grep -q 'mot15/Venice-2: no such sequence folder; left out' "$tmp/dev.err" \
        && [ -f "$tmp/dev-MOT15.json" ] && [ ! -f "$tmp/dev-MOT17.json" ] \
        && python3 -c "import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if d['rules']['benchmark'] == 'MOT15' and d['protocol']['mode'] == 'full' and [q['name'] for q in d['sequences']] == ['KITTI-17'] else 1)" "$tmp/dev-MOT15.json"; then
    ok "--dev-set: the MOT15 group alone (whole sequence, MOT15 rules), the missing folders named"
else
    bad "--dev-set: exit $rc"
    show "$tmp/dev.err"
    show "$tmp/dev.out"
fi
run devempty --dev-set "$tmp/empty" --trackers gentrack --demo "$DEMO"
[ "$rc" -eq 1 ] && grep -q "none of the development set" "$tmp/devempty.err" \
    && ok "--dev-set on a folder without the set: exit 1" || { bad "--dev-set on an empty folder: exit $rc"; show "$tmp/devempty.err"; }
run devseq --dev-set "$tmp/dev" --seq "$SEQ" --demo "$DEMO"
run devhalf --dev-set "$tmp/dev" --val-half --demo "$DEMO"
[ "$rc" -eq 2 ] && grep -q "drop --val-half" "$tmp/devhalf.err" && grep -q "not both" "$tmp/devseq.err" \
    && ok "--dev-set with --seq or --val-half: usage errors" || { bad "--dev-set usage errors"; show "$tmp/devseq.err"; }

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
