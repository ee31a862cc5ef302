#!/bin/sh
# On MOTChallenge MOT17-04 (skipped when ../shared/data is absent): the
# clustered, global and auto association modes track within 0.5 HOTA of each
# other under the MOT17 val-half protocol (TrackEval via gentrack-eval).
# Usage: test_modes_mot17.sh BUILD_TOOLS_DIR
set -u
bin=$1
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
data=${GENTRACK_DATA:-$repo/../shared/data}
seq=$data/mot17/MOT17-04
eval=${GENTRACK_EVAL:-$repo/tools/gentrack-eval}
if [ ! -f "$seq/gt/gt.txt" ] || [ ! -f "$seq/det/det.txt" ]; then
    echo "skipped: $seq not found (set GENTRACK_DATA)"
    exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for mode in clustered global auto; do
    "$bin/gentrack-demo" --seq "$seq" --out "$tmp/$mode.txt" --assoc "$mode" --quiet || { echo "FAIL: demo $mode"; exit 1; }
    "$eval" --gt "$seq" --res "$tmp/$mode.txt" --val-half --json "$tmp/$mode.json" >/dev/null || { echo "FAIL: eval $mode"; exit 1; }
done
python3 - "$tmp" <<'PY'
import json, sys
hota = {m: json.load(open(f"{sys.argv[1]}/{m}.json"))["metrics"]["HOTA"] for m in ("clustered", "global", "auto")}
for m, h in hota.items():
    print(f"MOT17-04 val-half HOTA {m}: {h:.3f}")
spread = max(hota.values()) - min(hota.values())
print(f"spread {spread:.3f} (bound 0.5)")
print("modes: 1 passed, 0 failed" if spread <= 0.5 else "modes: 0 passed, 1 failed")
sys.exit(0 if spread <= 0.5 else 1)
PY
