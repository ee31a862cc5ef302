#!/bin/sh
# README command one. On a fresh Debian/Ubuntu machine: installs the system
# packages it needs, builds gentrack and its tools, simulates a small robot
# scene with images, tracks it with HoG and colour appearance, evaluates the result with
# TrackEval and writes results, metrics and an annotated video into one
# folder. Nothing is downloaded beyond the package registries (apt, PyPI).
#   sh tools/quickstart.sh [OUTDIR]      (default: out/quickstart)
set -eu
cd "$(dirname "$0")/.."
out=${1:-out/quickstart}
sh .ci/install-deps.sh
if [ -d build/meson-private ]; then meson setup --reconfigure build >/dev/null
else meson setup build >/dev/null; fi
ninja -C build >/dev/null
mkdir -p "$out"
echo "== simulating a robot scene (gentrack-sim --preset robot --images)"
./build/tools/gentrack-sim --out "$out/scene" --preset robot --frames 300 --seed 7 --images
echo "== tracking it (gentrack-demo)"
./build/tools/gentrack-demo --seq "$out/scene" --out "$out/results.txt" --video "$out/tracks.mp4"
echo "== evaluating (gentrack-eval, TrackEval)"
./tools/gentrack-eval --gt "$out/scene" --res "$out/results.txt" --json "$out/metrics.json" | tee "$out/metrics.txt"
cat <<DONE

Everything is in $out/:
  scene/         the simulated MOTChallenge sequence (seqinfo.ini, img1/, det/, gt/)
  results.txt    tracker output, MOTChallenge format
  tracks.mp4     annotated video (boxes coloured by id, weak tracks dashed)
  metrics.txt    HOTA, IDF1, MOTA ... from TrackEval (also metrics.json)
On your own MOTChallenge sequence:
  ./build/tools/gentrack-demo --seq /path/to/MOT17-04 --out MOT17-04.txt --video MOT17-04.mp4
DONE
