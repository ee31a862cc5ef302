#!/bin/sh
# System packages gentrack's build, tests and tools need on Debian/Ubuntu.
set -eu
# libcmocka-dev is named with the native architecture: with the i386 copy
# installed too (below), the plain name would count either as installed.
native=$(dpkg --print-architecture)
pkgs="meson ninja-build pkg-config gcc g++ libcmocka-dev:$native valgrind gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi qemu-system-arm libopencv-dev libinih-dev python3 python3-venv cmake libeigen3-dev clang libclang-rt-14-dev"
missing=""
for p in $pkgs; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
if [ -n "$missing" ]; then
    echo "installing:$missing"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing
fi

# The 32-bit build of tests/run_all.sh: gcc -m32 and the i386 cmocka. The
# i386 packages need the foreign architecture and package lists that have it.
missing32=""
for p in gcc-multilib libcmocka-dev:i386; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing32="$missing32 $p"
done
if [ -n "$missing32" ]; then
    dpkg --print-foreign-architectures | grep -qx i386 || $SUDO dpkg --add-architecture i386
    echo "installing:$missing32"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing32
fi
