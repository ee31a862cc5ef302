#!/bin/sh
# Tests tools/gentrack-eval, the TrackEval wrapper.
#
# 1. Synthetic self-check (always runs, needs no shared data): a tiny MOT17-style
#    sequence made here; results identical to the gt must score 100, one id
#    change must give IDSW 1, --val-half must pick the right frames, and bad
#    input must fail with file:line.
# 2. TUD fixtures from shared data (skipped when absent): TUD-Campus reference
#    tracker must give MOTA 52.6 and IDF1 55.8; TUD-Stadtmitte must run with
#    metrics in [0, 100].
#
# Environment:
#   GENTRACK_EVAL  the script to test (default <repo>/tools/gentrack-eval)
#   GENTRACK_DATA  shared data folder (default <repo>/../shared/data)
#   GENTRACK_VENV  passed through: gentrack-eval's venv (default
#                  ~/.cache/gentrack/venv); the first run creates it (about a minute).
#
# Exit: 0 all run checks passed (TUD part may be skipped, as printed), 1 failure,
# 77 skipped (no python3 at all).
set -u

here=$(CDPATH= cd -- "$(dirname -- "$0")" && pwd) || exit 1
repo=$(CDPATH= cd -- "$here/../.." && pwd) || exit 1
EVAL=${GENTRACK_EVAL:-$repo/tools/gentrack-eval}
DATA=${GENTRACK_DATA:-$repo/../shared/data}

if ! command -v python3 >/dev/null 2>&1; then
    echo "SKIP: python3 not found; gentrack-eval needs it"
    exit 77
fi
if [ ! -f "$EVAL" ]; then
    echo "FAIL: $EVAL not found"
    exit 1
fi

tmp=$(mktemp -d "${TMPDIR:-/tmp}/gentrack-test-eval.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
trap 'exit 130' INT TERM

passed=0
failed=0
ok()  { passed=$((passed + 1)); echo "ok   - $1"; }
bad() { failed=$((failed + 1)); echo "FAIL - $1"; }

# run NAME ARGS...: gentrack-eval ARGS, stdout+stderr to $tmp/NAME.log, rc in $rc.
run() {
    _name=$1; shift
    python3 "$EVAL" "$@" >"$tmp/$_name.log" 2>&1
    rc=$?
    # Show venv set-up (first use) as it happens in the log.
    grep -E '^gentrack-eval: (creating|installing|venv ready|waiting)' "$tmp/$_name.log" || :
}

# jcheck JSON 'python boolean expression' : d = the JSON document, m = d['metrics'].
jcheck() {
    python3 - "$1" "$2" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
m = d['metrics']
sys.exit(0 if eval(sys.argv[2]) else 1)
EOF
}

# jshow JSON : print the headline metrics on one line.
jshow() {
    python3 - "$1" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
m = d['metrics']
print('   ', ', '.join('%s %s' % (k, v if k == 'IDSW' else '%.3f' % v) for k, v in m.items()),
      '|', d['protocol']['description'], '|', d['rules']['benchmark'])
EOF
}

# expect_ok NAME DESCRIPTION 'check' : gentrack-eval exited 0 and the JSON check holds.
expect_ok() {
    if [ "$rc" -ne 0 ]; then
        bad "$2: gentrack-eval exited $rc"
        sed 's/^/    | /' "$tmp/$1.log" | tail -n 25
        return
    fi
    jshow "$tmp/$1.json"
    if jcheck "$tmp/$1.json" "$3"; then
        ok "$2"
    else
        bad "$2: expected $3"
        sed 's/^/    | /' "$tmp/$1.log"
    fi
}

# expect_fail NAME DESCRIPTION PATTERN : gentrack-eval exited 1 with PATTERN in its output.
expect_fail() {
    if [ "$rc" -eq 1 ] && grep -q -- "$3" "$tmp/$1.log"; then
        ok "$2"
        sed 's/^/    | /' "$tmp/$1.log"
    else
        bad "$2: expected exit 1 and '$3', got exit $rc"
        sed 's/^/    | /' "$tmp/$1.log"
    fi
}

echo "gentrack-eval: $EVAL"
echo "venv: ${GENTRACK_VENV:-$HOME/.cache/gentrack/venv} (created on first use, about a minute)"

# ---------------------------------------------------------------- synthetic
# 10 frames, 640x480: pedestrians 1 and 2 walk towards each other on separate
# rows; id 3 is a static_person distractor (class 7, conf 0) that TrackEval's
# MOT17 rules remove together with any result box matching it.
seq="$tmp/SYN-01"
mkdir -p "$seq/gt"
cat >"$seq/seqinfo.ini" <<'EOF'
[Sequence]
name=SYN-01
imDir=img1
frameRate=10
seqLength=10
imWidth=640
imHeight=480
imExt=.jpg
EOF
f=1
: >"$seq/gt/gt.txt"
: >"$tmp/switch.txt"
while [ "$f" -le 10 ]; do
    x1=$((10 + 5 * f)); x2=$((400 - 5 * f))
    echo "$f,1,$x1,50,40,100,1,1,1" >>"$seq/gt/gt.txt"
    echo "$f,2,$x2,250,40,100,1,1,1" >>"$seq/gt/gt.txt"
    echo "$f,3,560,200,30,80,0,7,1" >>"$seq/gt/gt.txt"
    # One id switch: from frame 6 on, object 1 is reported with a new id 4.
    if [ "$f" -ge 6 ]; then id1=4; else id1=1; fi
    echo "$f,$id1,$x1,50,40,100,-1,-1,-1,-1" >>"$tmp/switch.txt"
    echo "$f,2,$x2,250,40,100,-1,-1,-1,-1" >>"$tmp/switch.txt"
    f=$((f + 1))
done
cp "$seq/gt/gt.txt" "$tmp/same.txt"      # distractor box included: must not count as FP

run syn_same --gt "$seq" --res "$tmp/same.txt" --json "$tmp/syn_same.json"
expect_ok syn_same "synthetic: results == gt -> HOTA, IDF1, MOTA = 100" \
    "abs(m['HOTA']-100)<1e-9 and abs(m['IDF1']-100)<1e-9 and abs(m['MOTA']-100)<1e-9 and m['IDSW']==0 and d['rules']['benchmark']=='MOT17' and d['protocol']['num_frames']==10"

run syn_switch --gt "$seq" --res "$tmp/switch.txt" --json "$tmp/syn_switch.json"
expect_ok syn_switch "synthetic: one id switch -> IDSW = 1, MOTA = 95" \
    "m['IDSW']==1 and abs(m['MOTA']-95)<1e-9 and m['IDF1']<100"

run syn_val2 --gt "$seq" --res "$tmp/switch.txt" --val-half --json "$tmp/syn_val2.json"
expect_ok syn_val2 "synthetic: --val-half (plus2) evaluates frames 7..10 only" \
    "d['protocol']['first_frame']==7 and d['protocol']['num_frames']==4 and m['IDSW']==0 and abs(m['MOTA']-100)<1e-9 and d['counts']['res_boxes']==8"

run syn_val1 --gt "$seq" --res "$tmp/switch.txt" --val-half --val-start plus1 --json "$tmp/syn_val1.json"
expect_ok syn_val1 "synthetic: --val-half --val-start plus1 evaluates frames 6..10" \
    "d['protocol']['first_frame']==6 and d['protocol']['num_frames']==5 and d['counts']['res_boxes']==10"

sed '3s/.*/3,1,abc,50,40,100,-1,-1,-1,-1/' "$tmp/switch.txt" >"$tmp/bad_line.txt"
run syn_badline --gt "$seq" --res "$tmp/bad_line.txt"
expect_fail syn_badline "synthetic: malformed results line is reported as file:line" "bad_line.txt:3:"

cp "$tmp/switch.txt" "$tmp/bad_frame.txt"
echo "11,1,10,50,40,100,-1,-1,-1,-1" >>"$tmp/bad_frame.txt"
run syn_badframe --gt "$seq" --res "$tmp/bad_frame.txt"
expect_fail syn_badframe "synthetic: results frame outside the sequence is an error" "bad_frame.txt:21: results frame 11 is outside the sequence"

run syn_nogt --gt "$tmp/no-such-seq" --res "$tmp/switch.txt"
expect_fail syn_nogt "synthetic: missing sequence folder is an error" "no such directory"

# ---------------------------------------------------------------- TUD fixtures
tud_ran=0
if [ -f "$DATA/tud/TUD-Campus/gt/gt.txt" ] && [ -f "$DATA/tud/TUD-Campus/reference/tracker.txt" ]; then
    tud_ran=1
    s="$DATA/tud/TUD-Campus"
    run campus --gt "$s" --res "$s/reference/tracker.txt" --json "$tmp/campus.json"
    expect_ok campus "TUD-Campus reference: MOTA 52.6, IDF1 55.8" \
        "round(m['MOTA'], 1)==52.6 and round(m['IDF1'], 1)==55.8"
    s="$DATA/tud/TUD-Stadtmitte"
    if [ -f "$s/gt/gt.txt" ] && [ -f "$s/reference/tracker.txt" ]; then
        run stadtmitte --gt "$s" --res "$s/reference/tracker.txt" --json "$tmp/stadtmitte.json"
        expect_ok stadtmitte "TUD-Stadtmitte reference: runs, metrics in [0, 100]" \
            "all(0 <= m[k] <= 100 for k in ('HOTA','DetA','AssA','IDF1','MOTA','ATA')) and m['IDSW'] >= 0"
    else
        echo "SKIP: $s absent"
    fi
else
    echo "SKIP: TUD checks: $DATA/tud/TUD-Campus not found (set GENTRACK_DATA); synthetic checks ran"
fi

echo
echo "$passed passed, $failed failed"
[ "$tud_ran" -eq 1 ] || echo "(TUD fixture checks skipped: no shared data)"
[ "$failed" -eq 0 ] || exit 1
exit 0
