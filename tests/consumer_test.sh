#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# consumer_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
# Installs the build into a fresh prefix, then builds tests/consumer against it
# twice, as users do: with find_package(mipkit) and with pkg-config. Each
# program must resample and write a 500x500 texture of 9 levels.
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null
fail() { echo "consumer_test: $*" >&2; exit 1; }
[ -f "$prefix/include/mip/jobs/make_texture.h" ] || fail "headers not installed"
check() {  # check PROGRAM
  "$1" "$src/data/photo_500.png" "$work/out.tx" >"$work/said.txt" || fail "$1 failed"
  grep -qx 'consumer: 9 levels, level 0 500x500' "$work/said.txt" || fail "$1 said: $(cat "$work/said.txt")"
  rm -f "$work/out.tx"
}
# CMake, with only the fresh prefix to find mipkit in.
cmake -S "$src/tests/consumer" -B "$work/cmake" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$prefix" >"$work/configure.log" 2>&1 || { cat "$work/configure.log" >&2; fail "configure failed"; }
cmake --build "$work/cmake" >"$work/build.log" 2>&1 || { cat "$work/build.log" >&2; fail "build failed"; }
check "$work/cmake/consumer"
# pkg-config, the library static, so its dependencies come from Requires.private.
pc=$(find "$prefix" -name mipkit.pc)
[ -n "$pc" ] || fail "no mipkit.pc installed"
flags=$(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --cflags --libs --static mipkit) || fail "pkg-config failed"
c++ -O1 "$src/tests/consumer/main.cpp" -o "$work/pkgconfig_consumer" $flags || fail "pkg-config build failed"
check "$work/pkgconfig_consumer"
echo "consumer_test: find_package and pkg-config consumers built and ran against $prefix"
