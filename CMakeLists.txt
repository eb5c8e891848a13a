# One CMake tree, three products (see README "Architecture"):
#   native:  libwholetone (wt_engine), the `wholetone` CLI, Catch2 tests (ctest)
#   emcmake: the embind module web/engine/wholetone.{js,wasm}, and the same CLI
#            built for node (build/wasm/wholetone-cli.js, NODERAWFS)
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

option(WT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# libFuzzer targets (tests/fuzz/*.cpp), clang only: scripts/fuzz.sh configures
# build/fuzz with CMAKE_CXX_COMPILER=clang++ -DWT_FUZZ=ON.
option(WT_FUZZ "Build the libFuzzer targets (clang) instead of the CLI and tests" OFF)
if(WT_FUZZ)
  add_compile_options(-g -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
elseif(WT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_path(STB_INCLUDE_DIR stb_image.h HINTS /usr/include/stb NO_CMAKE_FIND_ROOT_PATH REQUIRED)
# Debian's stb_image 2.27 reads outside a Huffman table for a JPEG whose
# entropy-coded data decodes to a symbol id outside 0..255 (found by
# tests/fuzz/fuzz_decode; fixed the same way upstream in 2.28): use a copy of
# the header with that bounds check added. Valid files decode identically.
file(READ ${STB_INCLUDE_DIR}/stb_image.h WT_STB_IMAGE)
set(WT_STB_BAD "c = ((j->code_buffer >> (32 - k)) & stbi__bmask[k]) + h->delta[k];")
string(FIND "${WT_STB_IMAGE}" "${WT_STB_BAD}" WT_STB_AT)
if(WT_STB_AT GREATER -1)
  string(REPLACE "${WT_STB_BAD}" "${WT_STB_BAD}\n   if (c < 0 || c >= 256) return -1;  /* wholetone: bounds check */"
    WT_STB_IMAGE "${WT_STB_IMAGE}")
  file(WRITE ${CMAKE_BINARY_DIR}/stb-patched/stb_image.h "${WT_STB_IMAGE}")
  set(WT_STB_PATCHED_DIR ${CMAKE_BINARY_DIR}/stb-patched)
else()
  message(STATUS "stb_image.h: Huffman bounds check already present or code changed; using it as is")
  set(WT_STB_PATCHED_DIR ${STB_INCLUDE_DIR})
endif()

file(GLOB WT_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/engine/src/*.cpp)
add_library(wt_engine STATIC ${WT_ENGINE_SOURCES})
target_include_directories(wt_engine PUBLIC ${CMAKE_SOURCE_DIR}/engine/include)
target_include_directories(wt_engine SYSTEM PRIVATE ${WT_STB_PATCHED_DIR} ${STB_INCLUDE_DIR})
if(WT_FUZZ OR WT_SANITIZE)
  # stb_image 2.27 calls memcpy(NULL, src, 0) for a PNG whose first IDAT chunk
  # is empty (legal PNG; harmless, found by fuzz_decode). UBSan's nonnull
  # check cannot be suppressed for one header only, so it is off for the one
  # file that includes stb_image.
  set_source_files_properties(${CMAKE_SOURCE_DIR}/engine/src/image.cpp PROPERTIES
    COMPILE_OPTIONS -fno-sanitize=nonnull-attribute)
endif()

# Native builds grow overlapping-region lanes on threads (growth-threads);
# the wasm module is single-threaded and runs the lanes one after another.
if(NOT EMSCRIPTEN)
  find_package(Threads REQUIRED)
  target_link_libraries(wt_engine PUBLIC Threads::Threads)
  target_compile_definitions(wt_engine PRIVATE WT_HAVE_THREADS=1)
endif()

file(GLOB WT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/engine/cli/*.cpp)

if(EMSCRIPTEN)
  # Native wasm exceptions: zero-cost, so hot loops are not routed through JS
  # invoke_ wrappers; the binding catches and rethrows JS Errors.
  set(WASM_FLAGS -fwasm-exceptions -msimd128)
  target_compile_options(wt_engine PUBLIC ${WASM_FLAGS})
  target_link_options(wt_engine PUBLIC ${WASM_FLAGS})
  set(WASM_MEMORY -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=33554432 -sMAXIMUM_MEMORY=2147483648)

  add_executable(wholetone_wasm ${CMAKE_SOURCE_DIR}/wasm/bindings.cpp)
  target_link_libraries(wholetone_wasm PRIVATE wt_engine)
  set_target_properties(wholetone_wasm PROPERTIES OUTPUT_NAME wholetone)
  target_link_options(wholetone_wasm PRIVATE --bind -sMODULARIZE=1 -sEXPORT_NAME=createWholetone
    ${WASM_MEMORY} -sENVIRONMENT=web,worker,node -sEXPORTED_RUNTIME_METHODS=['HEAPU8']
    -sFILESYSTEM=0 --post-js ${CMAKE_SOURCE_DIR}/wasm/api-post.js)
  set_property(TARGET wholetone_wasm APPEND PROPERTY LINK_DEPENDS ${CMAKE_SOURCE_DIR}/wasm/api-post.js)
  add_custom_command(TARGET wholetone_wasm POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_SOURCE_DIR}/web/engine
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_BINARY_DIR}/wholetone.js
            ${CMAKE_CURRENT_BINARY_DIR}/wholetone.wasm ${CMAKE_SOURCE_DIR}/web/engine/)

  # Test only (tests/node/limits.test.mjs): the same module with a 64 MiB
  # maximum memory, to check that allocation failure surfaces as a JS Error
  # and the module stays usable. Not copied to web/.
  add_executable(wholetone_smallmem ${CMAKE_SOURCE_DIR}/wasm/bindings.cpp)
  target_link_libraries(wholetone_smallmem PRIVATE wt_engine)
  target_link_options(wholetone_smallmem PRIVATE --bind -sMODULARIZE=1 -sEXPORT_NAME=createWholetone
    -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=16777216 -sMAXIMUM_MEMORY=67108864 -sENVIRONMENT=node
    -sEXPORTED_RUNTIME_METHODS=['HEAPU8'] -sFILESYSTEM=0 --post-js ${CMAKE_SOURCE_DIR}/wasm/api-post.js)

  add_executable(wholetone_cli_wasm ${WT_CLI_SOURCES})
  target_link_libraries(wholetone_cli_wasm PRIVATE wt_engine)
  set_target_properties(wholetone_cli_wasm PROPERTIES OUTPUT_NAME wholetone-cli)
  target_link_options(wholetone_cli_wasm PRIVATE -sNODERAWFS=1 -sENVIRONMENT=node
    -sEXIT_RUNTIME=1 ${WASM_MEMORY} --pre-js ${CMAKE_SOURCE_DIR}/wasm/cli-pre.js)
  set_property(TARGET wholetone_cli_wasm APPEND PROPERTY LINK_DEPENDS ${CMAKE_SOURCE_DIR}/wasm/cli-pre.js)
elseif(WT_FUZZ)
  file(GLOB WT_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/fuzz/*.cpp)
  foreach(src ${WT_FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE wt_engine)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
else()
  add_executable(wholetone ${WT_CLI_SOURCES})
  target_link_libraries(wholetone PRIVATE wt_engine)
  # A static CLI starts ~0.7 ms faster (no libstdc++ relocation), which
  # matters for whole-process comparisons such as `potrace -s` (issue 5).
  if(NOT WT_SANITIZE)
    target_link_options(wholetone PRIVATE -static)
  endif()

  enable_testing()
  find_package(Catch2 2 REQUIRED CONFIG)
  include(Catch)
  file(GLOB WT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/unit/*.cpp)
  add_executable(wt_tests ${WT_TEST_SOURCES})
  target_link_libraries(wt_tests PRIVATE wt_engine Catch2::Catch2WithMain)
  # Tests find ../shared/data relative to the project root.
  target_compile_definitions(wt_tests PRIVATE WT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  catch_discover_tests(wt_tests WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endif()
