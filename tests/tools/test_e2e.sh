#!/bin/sh
# End to end: gentrack-sim writes a small scene with images, gentrack-demo
# tracks it (HoG appearance, video), and the results file is checked; then
# the motion-only path and the bad-input paths. Usage: test_e2e.sh BUILD_TOOLS_DIR
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
ok() { pass=$((pass + 1)); echo "ok: $1"; }
bad() { fail=$((fail + 1)); echo "FAIL: $1"; }

"$bin/gentrack-sim" --out "$tmp/seq" --preset robot --frames 60 --seed 3 --images >"$tmp/sim.log" 2>&1 \
    && ok "sim wrote a sequence" || { bad "sim failed"; cat "$tmp/sim.log"; }
n_img=$(ls "$tmp/seq/img1" 2>/dev/null | wc -l)
[ "$n_img" -eq 60 ] && ok "60 images" || bad "expected 60 images, got $n_img"

"$bin/gentrack-demo" --seq "$tmp/seq" --out "$tmp/res.txt" --video "$tmp/vid.avi" >"$tmp/demo.log" 2>&1 \
    && ok "demo ran with appearance" || { bad "demo failed"; cat "$tmp/demo.log"; }
grep -q "hog-colour appearance" "$tmp/demo.log" && ok "demo used hog-colour appearance" || bad "demo did not say it used appearance"
[ -s "$tmp/vid.avi" ] && ok "video written" || bad "no video"
[ ! -e "$tmp/res.txt.partial" ] && ok "no partial file left" || bad "partial file left behind"
# format: 10 fields, integer frame in 1..60, positive integer id, positive size, -1 tail
awk -F, 'NF != 10 || $1 !~ /^[0-9]+$/ || $1 < 1 || $1 > 60 || $2 !~ /^[0-9]+$/ || $2 < 1 ||
         $5 <= 0 || $6 <= 0 || $8 != -1 || $9 != -1 || $10 != -1 { bad++ } END { exit bad > 0 }' "$tmp/res.txt" \
    && ok "results are MOTChallenge rows" || bad "malformed results rows"
rows=$(wc -l < "$tmp/res.txt")
truth=$(awk -F, '$1 <= 60' "$tmp/seq/gt/gt.txt" | wc -l)
# a sane tracker reports between a third and 1.5x as many boxes as there are truth boxes
[ "$rows" -gt $((truth / 3)) ] && [ "$rows" -lt $((truth * 3 / 2)) ] \
    && ok "row count $rows plausible against $truth truth boxes" || bad "row count $rows vs $truth truth boxes"
ids=$(cut -d, -f2 "$tmp/res.txt" | sort -u | wc -l)
people=$(cut -d, -f2 "$tmp/seq/gt/gt.txt" | sort -u | wc -l)
[ "$ids" -ge 1 ] && [ "$ids" -le $((people * 3)) ] \
    && ok "$ids ids for $people people" || bad "$ids ids for $people people"
# every frame has at most one row per id
dups=$(cut -d, -f1,2 "$tmp/res.txt" | sort | uniq -d | wc -l)
[ "$dups" -eq 0 ] && ok "ids unique per frame" || bad "$dups duplicate (frame, id) pairs"

# motion only: no img1/
mkdir -p "$tmp/noimg/det"
cp "$tmp/seq/seqinfo.ini" "$tmp/noimg/"
cp "$tmp/seq/det/det.txt" "$tmp/noimg/det/"
"$bin/gentrack-demo" --seq "$tmp/noimg" --out "$tmp/res2.txt" >"$tmp/demo2.log" 2>&1 \
    && grep -q "motion alone" "$tmp/demo2.log" && ok "motion-only run says so" || { bad "motion-only run"; cat "$tmp/demo2.log"; }
"$bin/gentrack-demo" --seq "$tmp/noimg" --out "$tmp/res3.txt" --frames 10:20 --quiet >/dev/null 2>&1 \
    && [ "$(cut -d, -f1 "$tmp/res3.txt" | sort -un | head -n 1)" -ge 10 ] \
    && [ "$(cut -d, -f1 "$tmp/res3.txt" | sort -un | tail -n 1)" -le 20 ] \
    && ok "--frames 10:20 limits the output" || bad "--frames"

# bad input: a malformed line is an error naming file and line, and leaves no results file
printf '1,-1,10,10,40,100,0.9\n2,-1,abc,10,40,100,0.9\n' > "$tmp/noimg/det/det.txt"
if "$bin/gentrack-demo" --seq "$tmp/noimg" --out "$tmp/res4.txt" >"$tmp/demo4.log" 2>&1; then
    bad "malformed det.txt accepted"
else
    grep -q "det.txt:2" "$tmp/demo4.log" && ok "malformed line reported with file:line" || { bad "error message"; cat "$tmp/demo4.log"; }
fi
[ ! -e "$tmp/res4.txt" ] && [ ! -e "$tmp/res4.txt.partial" ] && ok "no results file after an error" || bad "results file after an error"
"$bin/gentrack-demo" --seq "$tmp/missing" --out "$tmp/res5.txt" >/dev/null 2>&1 && bad "missing folder accepted" || ok "missing folder rejected"
"$bin/gentrack-demo" --seq "$tmp/noimg" --out "$tmp/r.txt" --assoc nonsense >/dev/null 2>&1 && bad "bad --assoc accepted" || ok "bad --assoc rejected"
"$bin/gentrack-demo" --seq "$tmp/seq" --print-config >"$tmp/cfg.txt" 2>&1 && grep -q "^max_targets *= *256" "$tmp/cfg.txt" \
    && ok "--print-config" || bad "--print-config"
echo "max_targetz = 3" > "$tmp/bad.cfg"
"$bin/gentrack-demo" --seq "$tmp/seq" --out "$tmp/r.txt" --config "$tmp/bad.cfg" >"$tmp/cfg.log" 2>&1 && bad "unknown key accepted" \
    || { grep -q "max_targets" "$tmp/cfg.log" && ok "unknown config key rejected with the valid keys" || bad "unknown key message"; }

echo "e2e: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
