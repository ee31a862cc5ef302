#!/bin/sh
# README command one: install what is missing, build, and run the main job on
# the bundled default. Today the main job is the static-arena example; the
# demo pipeline (simulate -> track -> evaluate -> video) replaces it when the
# tools land.
set -eu
cd "$(dirname "$0")/.."
sh .ci/install-deps.sh
if [ -d build/meson-private ]; then meson setup --reconfigure build >/dev/null; else meson setup build >/dev/null; fi
ninja -C build
./build/examples/gentrack-example-static
