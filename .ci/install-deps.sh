#!/bin/sh
# System packages gentrack's build, tests and tools need on Debian/Ubuntu.
set -eu
pkgs="meson ninja-build pkg-config gcc g++ libcmocka-dev valgrind gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi libopencv-dev libinih-dev python3 python3-venv cmake libeigen3-dev"
missing=""
for p in $pkgs; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
echo "installing:$missing"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing
