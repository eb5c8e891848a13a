# One CMake tree, three products (see README "Architecture"):
#   native:  the engine library (engine/), the `wholetone` CLI, Catch2 tests (tests/)
#   emcmake: the embind module web/engine/wholetone.{js,wasm} (wasm/), and the
#            same CLI built for node (build/wasm/wholetone-cli.js, NODERAWFS)
#   WT_FUZZ: the libFuzzer targets (tests/), clang only
cmake_minimum_required(VERSION 3.16)
project(wholetone CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Determinism: no fused multiply-add on either target (same bits natively and in wasm).
add_compile_options(-ffp-contract=off -Wall -Wextra)
# Strict by default (what `npm test` builds): every warning is an error.
option(WT_WERROR "Treat compiler warnings as errors" ON)
if(WT_WERROR)
  add_compile_options(-Werror)
endif()

option(WT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# libFuzzer targets (tests/fuzz/*.cpp): scripts/fuzz.sh configures build/fuzz
# with CMAKE_CXX_COMPILER=clang++ -DWT_FUZZ=ON.
option(WT_FUZZ "Build the libFuzzer targets (clang) instead of the CLI and tests" OFF)
if(WT_FUZZ)
  add_compile_options(-g -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
elseif(WT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(engine)
if(EMSCRIPTEN)
  add_subdirectory(wasm)
else()
  enable_testing()
  add_subdirectory(tests)
endif()
