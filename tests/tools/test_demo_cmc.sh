#!/bin/sh
# gentrack-demo's camera-motion compensation (--cmc-file, --cmc) on a short
# gentrack-sim robot-moving scene: the true motion (cmc.txt) and the motion
# estimated from the images both cut the identity switches of tracking
# without compensation; a still camera's identity motion changes nothing;
# bad motion files and flags are refused as docs/tools.md says.
# Identity switches: TrackEval's (tools/gentrack-eval) when its venv exists,
# else a crude count here (greedy IoU matching per frame, a switch when a gt
# id's matched result id changes).
# Usage: test_demo_cmc.sh BUILD_TOOLS_DIR
set -u
bin=$1
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
eval_py=${GENTRACK_VENV:-$HOME/.cache/gentrack/venv}/bin/python
gentrack_eval=${GENTRACK_EVAL:-$repo/tools/gentrack-eval}
for t in gentrack-demo gentrack-sim; do
    [ -x "$bin/$t" ] || { echo "skip: $bin/$t not built"; exit 77; }
done
. "$(cd "$(dirname "$0")" && pwd)/demo_lib.sh"

# identity switches of results $2 against the gt of sequence $1
crude_idsw() {
    awk -F, '
    function iou(a, b,   ix, iy, inter) {
        ix = (gx[a] + gw[a] < rx[b] + rw[b] ? gx[a] + gw[a] : rx[b] + rw[b]) - (gx[a] > rx[b] ? gx[a] : rx[b])
        iy = (gy[a] + gh[a] < ry[b] + rh[b] ? gy[a] + gh[a] : ry[b] + rh[b]) - (gy[a] > ry[b] ? gy[a] : ry[b])
        if (ix <= 0 || iy <= 0) return 0
        inter = ix * iy
        return inter / (gw[a] * gh[a] + rw[b] * rh[b] - inter)
    }
    FNR == 1 { file++ }
    file == 1 && $7 != 0 { k = $1 SUBSEP (++ng[$1]); gid[k] = $2; gx[k] = $3; gy[k] = $4; gw[k] = $5; gh[k] = $6
                           if ($1 > last) last = $1 }
    file == 2 { k = $1 SUBSEP (++nr[$1]); rid[k] = $2; rx[k] = $3; ry[k] = $4; rw[k] = $5; rh[k] = $6
                if ($1 > last) last = $1 }
    END {
        for (f = 1; f <= last; f++) {
            split("", ug); split("", ur)
            for (;;) { # the best remaining pair with IoU >= 0.5, until none is left
                best = 0.5; bi = ""
                for (i = 1; i <= ng[f]; i++) if (!((f SUBSEP i) in ug))
                    for (j = 1; j <= nr[f]; j++) if (!((f SUBSEP j) in ur)) {
                        v = iou(f SUBSEP i, f SUBSEP j)
                        if (v >= best) { best = v; bi = i; bj = j }
                    }
                if (bi == "") break
                ug[f SUBSEP bi] = 1; ur[f SUBSEP bj] = 1
                g = gid[f SUBSEP bi]; r = rid[f SUBSEP bj]
                if ((g in had) && had[g] != r) sw++
                had[g] = r
            }
        }
        print sw + 0
    }' "$1/gt/gt.txt" "$2"
}
use_trackeval=0
[ -x "$eval_py" ] && [ -x "$gentrack_eval" ] && use_trackeval=1
idsw() {
    if [ "$use_trackeval" -eq 1 ] && "$gentrack_eval" --gt "$1" --res "$2" --json "$tmp/eval.json" >/dev/null 2>&1; then
        sed -n 's/.*"IDSW": *\([0-9]*\).*/\1/p' "$tmp/eval.json" | head -n 1
    else
        crude_idsw "$1" "$2"
    fi
}
[ "$use_trackeval" -eq 1 ] && echo "identity switches from TrackEval (gentrack-eval)" \
    || echo "identity switches from the crude count (no gentrack-eval venv at $eval_py)"

# a 60-frame robot-moving scene whose camera turns hard: without compensation
# the tracks of people the image sweeps past are lost and reborn
"$bin/gentrack-sim" --out "$tmp/seq" --preset robot-moving --frames 60 --seed 13 --images >/dev/null 2>&1 \
    || { echo "FAIL: gentrack-sim"; exit 1; }
seq=$tmp/seq

# 1. the true motion from the file
demo --seq "$seq" --out "$tmp/none.txt" --no-appearance --seed 1
[ "$(rc)" -eq 0 ] && says "hint: .*cmc.txt holds the camera's motion" \
    && ok "no compensation unless asked; a hint names $seq/cmc.txt" || { bad "run without cmc (rc $(rc))"; cat "$tmp/log"; }
demo --seq "$seq" --out "$tmp/file.txt" --no-appearance --seed 1 --cmc-file "$seq/cmc.txt"
if [ "$(rc)" -eq 0 ] && says "camera motion from $seq/cmc.txt (60 lines)" && says "a motion in 59 of 60 steps" \
    && says "tracks not mapped 0" && ! says "hint:"; then
    ok "--cmc-file cmc.txt: a motion in every step after the first"
else bad "--cmc-file (rc $(rc))"; cat "$tmp/log"; fi
sw_none=$(idsw "$seq" "$tmp/none.txt")
sw_file=$(idsw "$seq" "$tmp/file.txt")
[ -n "$sw_none" ] && [ -n "$sw_file" ] && [ $((sw_file * 2)) -lt "$sw_none" ] \
    && ok "the true motion cuts identity switches from $sw_none to $sw_file" \
    || bad "identity switches: $sw_none without compensation, $sw_file with cmc.txt"
demo --seq "$seq" --out "$tmp/affine.txt" --no-appearance --seed 1 --cmc-file "$seq/cmc_affine.txt"
sw_affine=$(idsw "$seq" "$tmp/affine.txt")
[ "$(rc)" -eq 0 ] && [ $((sw_affine * 2)) -lt "$sw_none" ] \
    && ok "cmc_affine.txt (an affine per line) too: $sw_affine switches" \
    || { bad "cmc_affine.txt: rc $(rc), $sw_affine switches"; cat "$tmp/log"; }

# 2. the motion estimated from the images
demo --seq "$seq" --out "$tmp/est.txt" --no-appearance --seed 1 --cmc --save-cmc "$tmp/est-cmc.txt"
fell=$(sed -n 's/.*59 frames: [0-9]* moving, [0-9]* still ([^)]*), \([0-9]*\) fell back.*/\1/p' "$tmp/log")
moving=$(sed -n 's/.*59 frames: \([0-9]*\) moving.*/\1/p' "$tmp/log")
if [ "$(rc)" -eq 0 ] && says "camera motion estimated (homography)" && [ -n "$fell" ] && [ "$fell" -le 3 ] \
    && [ "$moving" -ge 55 ] && [ -s "$tmp/est-cmc.txt" ] && [ ! -e "$tmp/est-cmc.txt.partial" ]; then
    ok "--cmc: $moving of 59 frames moving, fell back in $fell"
else bad "--cmc (rc $(rc), fell back '$fell')"; cat "$tmp/log"; fi
sw_est=$(idsw "$seq" "$tmp/est.txt")
[ -n "$sw_est" ] && [ $((sw_est * 2)) -lt "$sw_none" ] \
    && ok "the estimated motion cuts identity switches from $sw_none to $sw_est" \
    || bad "identity switches: $sw_none without compensation, $sw_est with --cmc"
# the saved estimate read back gives the same results, as does the other model
demo --seq "$seq" --out "$tmp/est2.txt" --no-appearance --seed 1 --cmc-file "$tmp/est-cmc.txt" --quiet
[ "$(rc)" -eq 0 ] && cmp -s "$tmp/est.txt" "$tmp/est2.txt" \
    && ok "--save-cmc's file as --cmc-file: the same results" || bad "--save-cmc round trip (rc $(rc))"
demo --seq "$seq" --out "$tmp/esth.txt" --no-appearance --seed 1 --cmc --cmc-model similarity --cmc-width 320
[ "$(rc)" -eq 0 ] && says "estimated similarity at 320x240" \
    && ok "--cmc-model similarity --cmc-width 320 runs at 320x240" || { bad "--cmc-model (rc $(rc))"; cat "$tmp/log"; }

# 3. --frames: the first selected frame has no previous one; rows stay in range
demo --seq "$seq" --out "$tmp/frames.txt" --no-appearance --cmc-file "$seq/cmc.txt" --frames 20:50
[ "$(rc)" -eq 0 ] && says "a motion in 30 of 31 steps" && awk -F, '$1 < 20 || $1 > 50 { exit 1 }' "$tmp/frames.txt" \
    && ok "--frames 20:50 --cmc-file: a motion in 30 of 31 steps" || { bad "--frames with --cmc-file (rc $(rc))"; cat "$tmp/log"; }

# 4. a still camera: cmc.txt is the identity, the results do not change at all
"$bin/gentrack-sim" --out "$tmp/still" --preset robot --frames 40 --seed 13 >/dev/null 2>&1 \
    || { echo "FAIL: gentrack-sim still"; exit 1; }
# (without the library's own estimate from the boxes, which a given motion
# replaces: an identity given must be the same as none at all)
printf 'camera_estimate = 0\n' >"$tmp/noest.cfg"
demo --seq "$tmp/still" --out "$tmp/s0.txt" --seed 1 --config "$tmp/noest.cfg"
! says "hint:" && ok "no hint for a still camera's identity cmc.txt" || bad "hint for a still camera"
demo --seq "$tmp/still" --out "$tmp/s1.txt" --seed 1 --cmc-file "$tmp/still/cmc.txt" --quiet
demo --seq "$tmp/still" --out "$tmp/s2.txt" --seed 1 --cmc-file "$tmp/still/cmc_affine.txt" --quiet
cmp -s "$tmp/s0.txt" "$tmp/s1.txt" && cmp -s "$tmp/s0.txt" "$tmp/s2.txt" \
    && ok "identity homographies and affines leave the results byte-identical" || bad "identity motion changed the results"
# the estimate on a still camera's images: every frame still, nothing changes
"$bin/gentrack-sim" --out "$tmp/still-img" --preset robot --frames 30 --seed 13 --images >/dev/null 2>&1 \
    || { echo "FAIL: gentrack-sim still --images"; exit 1; }
demo --seq "$tmp/still-img" --out "$tmp/si0.txt" --seed 1 --no-appearance --quiet
demo --seq "$tmp/still-img" --out "$tmp/si1.txt" --seed 1 --no-appearance --cmc
[ "$(rc)" -eq 0 ] && says "29 frames: 0 moving, 29 still" && cmp -s "$tmp/si0.txt" "$tmp/si1.txt" \
    && ok "--cmc on a still camera: every frame still, the same results" \
    || { bad "--cmc on a still camera (rc $(rc))"; cat "$tmp/log"; }
# no images: --cmc is refused, --cmc-file works
demo --seq "$tmp/still" --out "$tmp/s3.txt" --cmc
[ "$(rc)" -eq 1 ] && says "img1: no such folder; --cmc estimates" && no_results "$tmp/s3.txt" \
    && ok "--cmc without img1/: exit 1" || { bad "--cmc without images (rc $(rc))"; cat "$tmp/log"; }

# 5. bad motion files: exit 1, the file and line named, no results file
l1=$(head -n 1 "$seq/cmc.txt")
refused() { # content, expected message, what
    printf '%s\n' "$l1" >"$tmp/bad.txt"
    printf "$1" >>"$tmp/bad.txt"
    demo --seq "$seq" --out "$tmp/bad-out.txt" --no-appearance --cmc-file "$tmp/bad.txt"
    if [ "$(rc)" -eq 1 ] && says "$2" && no_results "$tmp/bad-out.txt"; then ok "refused: $3"
    else bad "$3 (rc $(rc))"; cat "$tmp/log"; fi
}
refused '2,1,0,0\n' "bad.txt:2: expected the frame and 9 values" "a line of 4 fields"
refused '2,1,0,x,0,1,0\n' "bad.txt:2: field 4 (a13) is not a number: 'x'" "a field that is not a number"
refused '2.5,1,0,0,0,1,0\n' "bad.txt:2: frame '2.5' is not an integer" "a fractional frame"
refused '# c\n0,1,0,0,0,1,0\n' "bad.txt:3: frame 0 is before the first frame" "frame 0"
refused '3,1,0,0,0,1,0\n2,1,0,0,0,1,0\n' "bad.txt:3: frame 2 after frame 3 (line 2): frames must increase" "frames out of order"
refused '2,1,0,0,0,1,0\n2,1,0,0,0,1,0\n' "bad.txt:3: frame 2 after frame 2" "a repeated frame"
refused '2,1,0,nan,0,1,0\n' "bad.txt:2: a13 = 'nan' is not finite" "a NaN"
refused '2,1,0,0,0,1,0,0,0,inf\n' "bad.txt:2: h33 = 'inf' is not finite" "an infinite value"
refused '2,-1,0,640,0,1,0\n' "bad.txt:2: frame 2: the affine is not a camera motion gentrack accepts" "a mirrored affine"
refused '2,0,0,5,0,0,5\n' "bad.txt:2: frame 2: the affine is not a camera motion" "a singular affine"
refused '2,1,0,0,0,1,0,0,-0.01,1\n' "bad.txt:2: frame 2: the homography is not a camera motion" \
    "a homography that sends the image centre past the horizon"
demo --seq "$seq" --out "$tmp/bad-out.txt" --cmc-file "$tmp/nonexistent.txt"
[ "$(rc)" -eq 1 ] && says "nonexistent.txt: cannot open" && no_results "$tmp/bad-out.txt" \
    && ok "refused: a missing file" || { bad "missing file (rc $(rc))"; cat "$tmp/log"; }
# accepted: comments, blank lines, exponents, spaces, CRLF, missing frames, a
# homography given with a negative scale, both kinds mixed
printf '# motions\r\n\r\n1, 1,0,0, 0,1,0\r\n5,1e0,0,-2.5e1,0,1.0,0\r\n9,-1,0,4,0,-1,0,0,0,-1\r\n' >"$tmp/good.txt"
demo --seq "$seq" --out "$tmp/good-out.txt" --no-appearance --cmc-file "$tmp/good.txt"
[ "$(rc)" -eq 0 ] && says "(3 lines)" && says "a motion in 2 of 60 steps" \
    && ok "accepted: comments, blanks, CRLF, exponents, gaps, mixed kinds, a negative scale" \
    || { bad "a well-formed unusual file (rc $(rc))"; cat "$tmp/log"; }
: >"$tmp/empty.txt"
demo --seq "$seq" --out "$tmp/empty-out.txt" --no-appearance --cmc-file "$tmp/empty.txt"
[ "$(rc)" -eq 0 ] && says "warning: .*empty.txt: empty: every frame taken as still" && says "a motion in 0 of 60 steps" \
    && ok "an empty file: a warning, no motion" || { bad "an empty file (rc $(rc))"; cat "$tmp/log"; }
printf '1,1,0,0,0,1,0\n99,1,0,0,0,1,0\n' >"$tmp/long.txt"
demo --seq "$seq" --out "$tmp/long-out.txt" --no-appearance --cmc-file "$tmp/long.txt"
[ "$(rc)" -eq 0 ] && says "warning: .*long.txt: 1 line for frames after seqLength 60 (first at line 2): not used" \
    && ok "lines after seqLength: a warning" || { bad "lines after seqLength (rc $(rc))"; cat "$tmp/log"; }

# 6. bad flags: exit 2
flag_refused() { # message, args...
    msg=$1
    shift
    demo --seq "$seq" --out "$tmp/flag-out.txt" "$@"
    if [ "$(rc)" -eq 2 ] && says "$msg" && no_results "$tmp/flag-out.txt"; then ok "exit 2: $*"
    else bad "$* (rc $(rc))"; cat "$tmp/log"; fi
}
flag_refused "--cmc and --cmc-file exclude each other" --cmc --cmc-file "$seq/cmc.txt"
flag_refused "--cmc-model: unknown model 'sift'" --cmc --cmc-model sift
flag_refused "--cmc-model needs --cmc" --cmc-model affine
flag_refused "--save-cmc needs --cmc" --cmc-file "$seq/cmc.txt" --save-cmc "$tmp/x.txt"
flag_refused "--cmc-width must be 0 or at least 64" --cmc --cmc-width 10
cp "$seq/cmc.txt" "$tmp/cmc-copy.txt"
flag_refused "is also an output file" --cmc-file "$tmp/cmc-copy.txt" --video "$tmp/cmc-copy.txt"

# 7. a video: --input with --cmc (the video is drawn from the scene by the
# demo's --video; its annotations are on the people, whom the estimate masks)
demo --seq "$seq" --out "$tmp/v0.txt" --frames 1:25 --no-appearance --video "$tmp/scene.avi" --quiet
demo --input "$tmp/scene.avi" --det "$seq/det/det.txt" --out "$tmp/v1.txt" --no-appearance --cmc
fell=$(sed -n 's/.*24 frames: [0-9]* moving, [0-9]* still ([^)]*), \([0-9]*\) fell back.*/\1/p' "$tmp/log")
[ "$(rc)" -eq 0 ] && [ -n "$fell" ] && [ "$fell" -le 2 ] && [ -s "$tmp/v1.txt" ] \
    && ok "--input VIDEO --cmc: fell back in $fell of 24 frames" || { bad "--cmc on a video (rc $(rc))"; cat "$tmp/log"; }

echo "demo-cmc: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
