#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# One entry point that does its own set-up on a fresh Debian 12 machine:
#   ./dev.sh demo    install packages, build, run mkmip on a sample in data/
#   ./dev.sh test    install packages, build, run the whole test suite, then
#                    pip install . into a virtual environment (BUILD_DIR/venv)
#                    and run the Python package's tests against the tools
#   ./dev.sh build   install packages and build only
#   ./dev.sh sanitize  build with ASan + UBSan in ./build-asan and run the unit,
#                    command-line and fuzz-corpus replay tests there
# The build goes to ./build (override with BUILD_DIR).
set -euo pipefail
cd "$(dirname "$0")"
build=${BUILD_DIR:-build}

packages=(cmake ninja-build g++ make pkg-config
          libopenimageio-dev libopencolorio-dev libopenexr-dev libimath-dev
          libcli11-dev nlohmann-json3-dev libgtest-dev libtiff-dev libdeflate-dev libxxhash-dev nettle-dev libturbojpeg0-dev libzstd-dev libastcenc-dev openimageio-tools groff-base python3
          python3-dev python3-venv python3-openimageio python3-numpy fonts-dejavu-core)

install_packages() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  [ ${#missing[@]} = 0 ] && return
  echo "dev.sh: installing ${missing[*]}" >&2
  local sudo=()
  [ "$(id -u)" = 0 ] || sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
}

build() {
  install_packages
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DMIP_BUILD_TESTS=ON -DMIP_BUILD_TOOLS=ON >/dev/null
  cmake --build "$build" -j "$(nproc)"
}

# The Python package (python/README.md) as a user gets it: pip install . into
# a fresh virtual environment (nanobind and scikit-build-core come from PyPI;
# the CMake build is kept in BUILD_DIR/pip for the next run), then its
# pytest suite, which checks it against the tools just built.
python_test() {
  local python=${PYTHON:-/usr/bin/python3} venv=$build/venv
  [ -x "$venv/bin/python" ] || "$python" -m venv "$venv"
  "$venv/bin/python" -m pip install -q --upgrade pip
  "$venv/bin/python" -m pip install -q -C build-dir="$PWD/$build/pip" ".[test]"
  MIPKIT_TOOLS=$PWD/$build/tools "$venv/bin/python" -m pytest -q -p no:cacheprovider python/tests
}

case "${1:-}" in
  build) build ;;
  demo)
    build
    mkdir -p out
    "$build/tools/mkmip/mkmip" data/photo_500.png -o out/photo_500.tx --filter lanczos3 -v
    iinfo -v out/photo_500.tx | sed -n '1,4p'
    "$build/tools/texstrip/texstrip" -o out/strip.png --error-bands --plot out/strip.svg --json out/strip.json
    ;;
  test)
    build
    # Every other fuzz-corpus file through the tools' command lines (half of
    # this run's time otherwise: each run loads OpenImageIO); every one is
    # still replayed in-process by the fuzz_replay tests, and ctest run by
    # hand takes them all.
    CORPUS_CLI_STRIDE=${CORPUS_CLI_STRIDE:-2} ctest --test-dir "$build" --output-on-failure -j "$(nproc)"
    python_test
    ;;
  sanitize)
    install_packages
    build=${BUILD_DIR:-build-asan}
    # -O1 -g1 (line tables: the sanitizers' stack traces keep their files,
    # lines and functions): a third of -O2 -g's build time, and the tests
    # run no slower under the sanitizers.
    cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMIP_SANITIZE=ON \
          -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
          -DMIP_BUILD_TESTS=ON -DMIP_BUILD_TOOLS=ON -DMIP_BUILD_BENCH=OFF >/dev/null
    cmake --build "$build" -j "$(nproc)"
    # OpenImageIO 2.4 frees with a mismatched delete (not mipkit's code). The
    # slow unwinder records allocation stacks through the loader, which the
    # leak suppressions (tests/fuzz/lsan.supp) name. An allocation past 1 GiB
    # fails the test: no test needs one, and a hostile header that gets one
    # past mipkit's checks is a finding (malloc returns null, new aborts).
    export ASAN_OPTIONS=new_delete_type_mismatch=0:detect_leaks=1:abort_on_error=1:fast_unwind_on_malloc=0:max_allocation_size_mb=1024:allocator_may_return_null=1
    export LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    # Unit, command-line and corpus-replay tests; not the installed-package
    # build (consumer) or the source checks (layers, man pages), which the
    # sanitizers add nothing to.
    # The tools under the sanitizers take about 3 s a run: corpus_cli takes
    # every 32nd corpus file (and every regression file) here, all of them in
    # ./dev.sh test.
    # truncation_cli likewise takes one cut of each file (a different point
    # for each) and one mutation, the bomb as in ./dev.sh test.
    CORPUS_CLI_STRIDE=32 TRUNCATION_STRIDE=16 MUTATIONS=1 \
      ctest --test-dir "$build" --output-on-failure -j "$(nproc)" -E '^(consumer|layers|.*_man)$'
    ;;
  *)
    echo "usage: ./dev.sh demo|test|build|sanitize" >&2
    exit 2
    ;;
esac
