#!/bin/sh
# gentrack-demo against hostile sequence folders, configs and flags: each case
# must end in a defined way (an error naming its origin, or a correct run)
# and never leave a results file behind after an error. Runs in the ASan
# build too, where a write past a buffer aborts the demo and fails the case.
# Usage: test_demo_input.sh BUILD_TOOLS_DIR
set -u
bin=$1
. "$(cd "$(dirname "$0")" && pwd)/demo_lib.sh"

"$bin/gentrack-sim" --out "$tmp/seq" --preset robot --frames 20 --seed 5 --images >/dev/null 2>&1 \
    || { echo "FAIL: gentrack-sim"; exit 1; }

# 1. a config whose descriptor_len is not the descriptor's length: refused
#    before the callback could write 128 (hog-colour) or 72 (hog) floats per
#    box into space for fewer
for len in 16 127 129 0; do
    echo "descriptor_len = $len" >"$tmp/desc.cfg"
    demo --seq "$tmp/seq" --out "$tmp/r1.txt" --config "$tmp/desc.cfg" --quiet
    if [ "$(rc)" -eq 1 ] && says "desc.cfg: descriptor_len = $len" && says "128 floats" && no_results "$tmp/r1.txt"; then
        ok "descriptor_len = $len with hog-colour refused, naming the config"
    else bad "descriptor_len = $len (rc $(rc))"; cat "$tmp/log"; fi
done
for len in 16 71 73 128; do
    echo "descriptor_len = $len" >"$tmp/desc.cfg"
    demo --seq "$tmp/seq" --out "$tmp/r1.txt" --config "$tmp/desc.cfg" --appearance hog --quiet
    if [ "$(rc)" -eq 1 ] && says "descriptor_len = $len" && says "72 floats" && no_results "$tmp/r1.txt"; then
        ok "descriptor_len = $len with hog refused"
    else bad "descriptor_len = $len, --appearance hog (rc $(rc))"; cat "$tmp/log"; fi
done
echo "descriptor_len = 16" >"$tmp/desc.cfg"
demo --seq "$tmp/seq" --out "$tmp/r1.txt" --config "$tmp/desc.cfg" --no-appearance --quiet
[ "$(rc)" -eq 0 ] && [ -s "$tmp/r1.txt" ] && ok "descriptor_len = 16 without appearance runs" || bad "descriptor_len 16, --no-appearance"

# 2. a seqinfo.ini that claims 2e9 frames for a 20-frame det.txt: memory and
#    time follow the detections (the old demo allocated one vector per frame)
mkdir -p "$tmp/long/det"
cp "$tmp/seq/det/det.txt" "$tmp/long/det/"
sed 's/^seqLength=.*/seqLength=2000000000/' "$tmp/seq/seqinfo.ini" >"$tmp/long/seqinfo.ini"
mkdir -p "$tmp/short/det"
cp "$tmp/seq/det/det.txt" "$tmp/short/det/"
cp "$tmp/seq/seqinfo.ini" "$tmp/short/"
timeout 60 "$bin/gentrack-demo" --seq "$tmp/long" --out "$tmp/r2.txt" --quiet >"$tmp/log" 2>&1
r=$?
"$bin/gentrack-demo" --seq "$tmp/short" --out "$tmp/r2s.txt" --quiet >/dev/null 2>&1
# the same rows for the 20 real frames; after them only coasting tracks,
# reported for at most report_coast_s (0.17 s: 2 frames at 15 fps)
awk -F, '$1 <= 20' "$tmp/r2.txt" >"$tmp/r2a.txt"
last=$(cut -d, -f1 "$tmp/r2.txt" | sort -n | tail -n 1)
[ "$r" -eq 0 ] && cmp -s "$tmp/r2a.txt" "$tmp/r2s.txt" && [ "$last" -le 22 ] \
    && ok "seqLength 2e9: finishes at once with the results of the real length" || { bad "seqLength 2e9 (rc $r, last $last)"; cat "$tmp/log"; }

# 3. an error inside the frame loop (an unreadable image) leaves no .partial
cp -r "$tmp/seq" "$tmp/broken"
echo "not a jpeg" >"$tmp/broken/img1/000010.jpg"
demo --seq "$tmp/broken" --out "$tmp/r3.txt" --quiet
[ "$(rc)" -eq 1 ] && says "000010.jpg" && no_results "$tmp/r3.txt" \
    && ok "error in frame 10: named, no results or .partial file" || { bad "frame-loop error (rc $(rc))"; cat "$tmp/log"; ls "$tmp"; }

# 4. --frames beyond the integer range is an error, never a wrap to 1:3
demo --seq "$tmp/short" --out "$tmp/r4.txt" --frames 4294967297:3
[ "$(rc)" -eq 2 ] && says "4294967297" && no_results "$tmp/r4.txt" \
    && ok "--frames 4294967297:3 refused" || { bad "--frames overflow (rc $(rc))"; cat "$tmp/log"; }
demo --seq "$tmp/short" --out "$tmp/r4.txt" --frames 3:99999999999
[ "$(rc)" -eq 2 ] && ok "--frames 3:99999999999 refused" || bad "--frames B overflow (rc $(rc))"
demo --seq "$tmp/short" --out "$tmp/r4.txt" --frames 5:2147483647 --quiet
[ "$(rc)" -eq 0 ] && [ "$(cut -d, -f1 "$tmp/r4.txt" | sort -n | head -n 1)" -ge 5 ] \
    && ok "--frames 5:INT_MAX runs" || bad "--frames 5:INT_MAX (rc $(rc))"

# 5. an image too large for the default grid: the error names seqinfo.ini and
#    the grid_cell that would work; that grid_cell then runs
mkdir -p "$tmp/huge/det"
cp "$tmp/seq/det/det.txt" "$tmp/huge/det/"
sed 's/^imWidth=.*/imWidth=16384/; s/^imHeight=.*/imHeight=16384/' "$tmp/seq/seqinfo.ini" >"$tmp/huge/seqinfo.ini"
demo --seq "$tmp/huge" --out "$tmp/r5.txt" --quiet
cell=$(sed -n 's/.*needs grid_cell >= \([0-9]*\).*/\1/p' "$tmp/log")
[ "$(rc)" -eq 1 ] && says "huge/seqinfo.ini" && [ -n "$cell" ] && no_results "$tmp/r5.txt" \
    && ok "16384x16384: error names seqinfo.ini and grid_cell >= $cell" || { bad "16384 image (rc $(rc))"; cat "$tmp/log"; }
if [ -n "$cell" ]; then
    echo "grid_cell = $cell" >"$tmp/cell.cfg"
    demo --seq "$tmp/huge" --out "$tmp/r5.txt" --config "$tmp/cell.cfg" --quiet
    [ "$(rc)" -eq 0 ] && ok "grid_cell = $cell then runs" || { bad "grid_cell $cell (rc $(rc))"; cat "$tmp/log"; }
    echo "grid_cell = $((cell - 1))" >"$tmp/cell.cfg"
    demo --seq "$tmp/huge" --out "$tmp/r5.txt" --config "$tmp/cell.cfg" --quiet
    [ "$(rc)" -eq 1 ] && ok "grid_cell = $((cell - 1)) is still refused" || bad "grid_cell $((cell - 1)) (rc $(rc))"
fi

# 6. an arena larger than any memory: an error naming the size and the config
#    (not a bare std::bad_alloc, and not an allocator abort under ASan: the
#    demo compares the size with the machine's memory before allocating).
printf 'max_targets = 4096\nparticles = 1024\ndescriptor_len = 4096\n' >"$tmp/huge.cfg"
demo --seq "$tmp/short" --out "$tmp/r6.txt" --config "$tmp/huge.cfg" --quiet
[ "$(rc)" -eq 1 ] && says "arena of [0-9]* bytes" && says "huge.cfg" && no_results "$tmp/r6.txt" \
    && ok "arena too large: named with its size and config" || { bad "huge arena (rc $(rc))"; cat "$tmp/log"; }

echo "demo-input: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
