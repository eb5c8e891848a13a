#!/usr/bin/env bash
# build.sh - incremental builds under build/ (one CMake tree, see CMakeLists.txt).
#   scripts/build.sh native   build/native: libwholetone, CLI, Catch2 tests
#   scripts/build.sh asan     build/asan: the same under AddressSanitizer + UBSan
#   scripts/build.sh wasm     build/wasm: web/engine/wholetone.{js,wasm} + wholetone-cli.js,
#                             then the npm package in build/package/ (scripts/package.mjs)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${WT_JOBS:-2}"
# emcc's optimiser needs acorn from Debian's node modules (docs/toolchain.md).
export NODE_PATH=/usr/share/nodejs
for target in "$@"; do
  case "$target" in
    native)
      [ -f build/native/CMakeCache.txt ] || cmake -S . -B build/native -DCMAKE_BUILD_TYPE=Release >/dev/null
      cmake --build build/native -j"$jobs" ;;
    asan)
      # -O1 -g1 (line tables): the usual level for ASan, and half the compile
      # time of -O2 -g (the sanitized tree is built from scratch by every CI run).
      [ -f build/asan/CMakeCache.txt ] || cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWT_SANITIZE=ON \
        "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" >/dev/null
      cmake --build build/asan -j"$jobs" ;;
    wasm)
      [ -f build/wasm/CMakeCache.txt ] || emcmake cmake -S . -B build/wasm -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_CROSSCOMPILING_EMULATOR=/usr/bin/node >/dev/null
      cmake --build build/wasm -j"$jobs"
      node scripts/package.mjs ;;
    *) echo "build.sh: unknown target '$target' (native|asan|wasm)" >&2; exit 2 ;;
  esac
done
