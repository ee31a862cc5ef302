#!/bin/sh
# tools/gentrack-derive: frame stride and the synthetic camera motion, on a
# hand-made sequence whose transformed boxes are known.
set -u
derive=$(dirname "$0")/../../tools/gentrack-derive
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
ok() { pass=$((pass + 1)); echo "ok: $1"; }
bad() { fail=$((fail + 1)); echo "FAIL: $1"; }
mkdir -p "$tmp/src/det" "$tmp/src/gt"
printf '[Sequence]\nname=src\nframeRate=30\nseqLength=300\nimWidth=1000\nimHeight=500\n' >"$tmp/src/seqinfo.ini"
for f in 1 2 3 151; do
    echo "$f,-1,400,200,100,50,0.9,-1,-1,-1" >>"$tmp/src/det/det.txt"
    echo "$f,7,400,200,100,50,1,1,1.0" >>"$tmp/src/gt/gt.txt"
done
python3 "$derive" --seq "$tmp/src" --out "$tmp/s2" --stride 2 >/dev/null \
    && ok "stride 2 ran" || bad "stride 2 failed"
[ "$(cut -d, -f1 "$tmp/s2/det/det.txt" | tr '\n' ' ')" = "1 2 76 " ] \
    && ok "frames 1, 3, 151 kept as 1, 2, 76" || bad "frames: $(cut -d, -f1 "$tmp/s2/det/det.txt" | tr '\n' ' ')"
grep -q '^frameRate=15$' "$tmp/s2/seqinfo.ini" && grep -q '^seqLength=150$' "$tmp/s2/seqinfo.ini" \
    && ok "frameRate 15, seqLength 150" || bad "seqinfo.ini"
# zoom 0.2, no pan: frame 1 unchanged; frame 151 (half a period) scaled by
# 0.8 about the centre (500, 250): x = (400-500)*0.8+500 = 420, y = 210, 80 x 40
python3 "$derive" --seq "$tmp/src" --out "$tmp/z" --zoom 0.2 >/dev/null || bad "zoom failed"
[ "$(sed -n 1p "$tmp/z/gt/gt.txt")" = "1,7,400.00,200.00,100.00,50.00,1,1,1.0" ] \
    && ok "frame 1 unmoved" || bad "frame 1: $(sed -n 1p "$tmp/z/gt/gt.txt")"
[ "$(sed -n 4p "$tmp/z/gt/gt.txt")" = "151,7,420.00,210.00,80.00,40.00,1,1,1.0" ] \
    && ok "frame 151 zoomed out to 0.8" || bad "frame 151: $(sed -n 4p "$tmp/z/gt/gt.txt")"
python3 "$derive" --seq "$tmp/src" --out "$tmp/src" >/dev/null 2>&1 && bad "--out = --seq accepted" || ok "--out = --seq refused"
python3 "$derive" --seq "$tmp/missing" --out "$tmp/m" >/dev/null 2>&1 && bad "missing --seq accepted" || ok "missing --seq refused"
echo "derive: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
