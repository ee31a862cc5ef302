#!/bin/sh
# gentrack-demo on a video file (--input): detections from a det.txt, from
# OpenCV's HOG people detector (--detector hog, --save-det), and the bad
# inputs of docs/tools.md. The video is made here: gentrack-sim renders a
# small scene and the demo's own --video turns it into an .avi (the
# annotations drawn on it do not matter: detections come from det.txt).
# Usage: test_demo_video.sh BUILD_TOOLS_DIR
set -u
bin=$1
for t in gentrack-demo gentrack-sim; do
    [ -x "$bin/$t" ] || { echo "skip: $bin/$t not built"; exit 77; }
done
. "$(cd "$(dirname "$0")" && pwd)/demo_lib.sh"
# MOTChallenge results rows: 10 fields, frame in 1..$2, id >= 1, positive size, -1 tail
results_ok() {
    awk -F, -v n="$2" 'NF != 10 || $1 !~ /^[0-9]+$/ || $1 < 1 || $1 > n || $2 !~ /^[0-9]+$/ || $2 < 1 ||
        $5 <= 0 || $6 <= 0 || $7 < 0 || $7 > 1 || $8 != -1 || $9 != -1 || $10 != -1 { bad++ }
        END { exit bad > 0 }' "$1"
}

"$bin/gentrack-sim" --out "$tmp/seq" --preset robot --frames 40 --seed 7 --images >/dev/null 2>&1 \
    || { echo "FAIL: gentrack-sim"; exit 1; }
det=$tmp/seq/det/det.txt
demo --seq "$tmp/seq" --out "$tmp/r0.txt" --video "$tmp/scene.avi" --quiet
[ "$(rc)" -eq 0 ] && [ -s "$tmp/scene.avi" ] || { echo "FAIL: could not make the test video"; cat "$tmp/log"; exit 1; }

# 1. a video with a det.txt: frame rate and size from the video, results for its frames
demo --input "$tmp/scene.avi" --det "$det" --out "$tmp/r1.txt"
if [ "$(rc)" -eq 0 ] && says "scene (video), 40 frames 640x480 at 15 frames/s" && [ -s "$tmp/r1.txt" ] \
    && [ ! -e "$tmp/r1.txt.partial" ] && results_ok "$tmp/r1.txt" 40; then
    ok "--input VIDEO --det: well-formed results for frames 1..40"
else bad "--input with --det (rc $(rc))"; cat "$tmp/log"; fi
ids=$(cut -d, -f2 "$tmp/r1.txt" | sort -u | wc -l)
frames=$(cut -d, -f1 "$tmp/r1.txt" | sort -u | wc -l)
truth=$(cut -d, -f2 "$tmp/seq/gt/gt.txt" | sort -u | wc -l)
# sane ids: at least one, at most twice the people in the scene; most frames have a box
[ "$ids" -ge 1 ] && [ "$ids" -le $((truth * 2)) ] && [ "$frames" -ge 30 ] \
    && ok "ids sane: $ids ids for $truth people, boxes in $frames frames" \
    || bad "ids: $ids for $truth people, $frames frames with boxes"
# the same detections from the sequence folder's images (on which the video
# was drawn): the same rows within a few, the same number of tracks
rows0=$(wc -l <"$tmp/r0.txt") rows1=$(wc -l <"$tmp/r1.txt")
[ "$rows1" -ge $((rows0 * 9 / 10)) ] && [ "$rows1" -le $((rows0 * 11 / 10)) ] \
    && ok "rows like the image-folder run ($rows1 vs $rows0)" || bad "rows $rows1 vs $rows0 from img1/"

# 2. --frames, --no-appearance and --video output with video input
demo --input "$tmp/scene.avi" --det "$det" --out "$tmp/r2.txt" --frames 11:30 --no-appearance \
    --video "$tmp/out2.avi" --quiet
first=$(cut -d, -f1 "$tmp/r2.txt" | sort -n | head -n 1)
last=$(cut -d, -f1 "$tmp/r2.txt" | sort -n | tail -n 1)
[ "$(rc)" -eq 0 ] && [ -n "$first" ] && [ "$first" -ge 11 ] && [ "$last" -le 30 ] && [ -s "$tmp/out2.avi" ] \
    && ok "--frames 11:30 --no-appearance --video: rows in 11..30, video written" \
    || { bad "--frames with --input (rc $(rc), rows $first..$last)"; cat "$tmp/log"; }
demo --input "$tmp/scene.avi" --det "$det" --out "$tmp/r2b.txt" --frames 35:99 --quiet
[ "$(rc)" -eq 0 ] && [ -e "$tmp/r2b.txt" ] && awk -F, '$1 < 35 || $1 > 40 { exit 1 }' "$tmp/r2b.txt" \
    && ok "--frames 35:99 stops at the video's end" || { bad "--frames 35:99 (rc $(rc))"; cat "$tmp/log"; }

# 3. the HOG people detector on the video, its detections saved and read back
demo --input "$tmp/scene.avi" --detector hog --frames 1:8 --out "$tmp/r3.txt" --save-det "$tmp/d3.txt"
if [ "$(rc)" -eq 0 ] && says "HOG detector" && says "detector: HOG" && [ -e "$tmp/r3.txt" ] \
    && [ ! -e "$tmp/r3.txt.partial" ] && [ ! -e "$tmp/d3.txt.partial" ] && results_ok "$tmp/r3.txt" 8; then
    ok "--detector hog runs and writes a well-formed results file ($(wc -l <"$tmp/r3.txt") rows)"
else bad "--detector hog (rc $(rc))"; cat "$tmp/log"; fi
# det.txt rows: frame in 1..8, id -1, positive size, confidence in [0, 1]
if [ -e "$tmp/d3.txt" ] && awk -F, 'NF != 10 || $1 !~ /^[0-9]+$/ || $1 < 1 || $1 > 8 || $2 != -1 ||
        $5 <= 0 || $6 <= 0 || $7 < 0 || $7 > 1 { bad++ } END { exit bad > 0 }' "$tmp/d3.txt"; then
    ok "--save-det writes det.txt rows ($(wc -l <"$tmp/d3.txt") detections)"
else bad "--save-det rows"; head -n 5 "$tmp/d3.txt"; fi
if [ -s "$tmp/d3.txt" ]; then
    n=$(wc -l <"$tmp/d3.txt")
    demo --input "$tmp/scene.avi" --det "$tmp/d3.txt" --frames 1:8 --out "$tmp/r3b.txt"
    [ "$(rc)" -eq 0 ] && says ", $n detections;" && ! says "warning" && results_ok "$tmp/r3b.txt" 8 \
        && ok "the saved detections read back with --det: all $n, no warning" \
        || { bad "--det on the saved detections (rc $(rc))"; cat "$tmp/log"; }
fi
# and on a sequence folder's img1/, without a det.txt
mkdir -p "$tmp/nodet" && cp "$tmp/seq/seqinfo.ini" "$tmp/nodet/" && cp -r "$tmp/seq/img1" "$tmp/nodet/"
demo --seq "$tmp/nodet" --detector hog --frames 1:3 --out "$tmp/r3c.txt" --quiet
[ "$(rc)" -eq 0 ] && [ -e "$tmp/r3c.txt" ] && ok "--seq with --detector hog needs no det.txt" \
    || { bad "--seq --detector hog (rc $(rc))"; cat "$tmp/log"; }

# 4. bad input: the documented exit code, a message naming the problem, no results
check() { # expected rc, message, description, demo args...
    want=$1 msg=$2 what=$3
    shift 3
    rm -f "$tmp/bad.txt"
    demo "$@" --out "$tmp/bad.txt" --quiet
    if [ "$(rc)" -eq "$want" ] && says "$msg" && no_results "$tmp/bad.txt"; then ok "$what: exit $want"
    else bad "$what (rc $(rc), expected $want and '$msg')"; cat "$tmp/log"; fi
}
echo "not a video" >"$tmp/text.avi"
: >"$tmp/empty.avi"
check 1 "missing.avi: no such file" "missing video" --input "$tmp/missing.avi" --det "$det"
check 1 "text.avi: cannot open as a video" "a text file as video" --input "$tmp/text.avi" --det "$det"
check 1 "empty.avi: cannot open as a video" "an empty file as video" --input "$tmp/empty.avi" --det "$det"
check 1 "is a directory" "a folder as video" --input "$tmp/seq" --det "$det"
# an AVI cut right after its 'movi' tag: headers, but not one frame
off=$(grep -obUa movi "$tmp/scene.avi" 2>/dev/null | head -n 1 | cut -d: -f1)
if [ -n "$off" ]; then
    head -c $((off + 4)) "$tmp/scene.avi" >"$tmp/zero.avi"
    check 1 "zero.avi: no frame could be read" "a video with zero frames" --input "$tmp/zero.avi" --det "$det"
else echo "skip: no movi tag found to make a zero-frame AVI"; fi
check 1 "selects no frame" "--frames past the video's end" --input "$tmp/scene.avi" --det "$det" --frames 41:50
check 2 "needs detections" "--input without --det or --detector" --input "$tmp/scene.avi"
check 2 "exclude each other" "--det and --detector" --input "$tmp/scene.avi" --det "$det" --detector hog
check 2 "unknown detector 'yolo'; available: hog" "unknown detector" --input "$tmp/scene.avi" --detector yolo
check 2 "exclude each other" "--seq and --input" --seq "$tmp/seq" --input "$tmp/scene.avi" --det "$det"
check 2 "--seq DIR or --input VIDEO is required" "neither --seq nor --input"
check 2 "--save-det needs --detector" "--save-det without --detector" --input "$tmp/scene.avi" --det "$det" \
    --save-det "$tmp/d.txt"
check 2 "also an output file" "--video over the input" --input "$tmp/scene.avi" --det "$det" --video "$tmp/scene.avi"
check 2 "at least 64" "--detector-width 10" --input "$tmp/scene.avi" --detector hog --detector-width 10
mkdir -p "$tmp/noimg" && cp "$tmp/seq/seqinfo.ini" "$tmp/noimg/"
check 1 "needs the sequence's images" "--detector hog without img1/" --seq "$tmp/noimg" --detector hog
[ -s "$tmp/scene.avi" ] && ok "the input video is intact" || bad "the input video was overwritten"

echo "demo-video: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
