# engine/ - the C++17 engine (wt_engine, one static library; headers in
# include/wholetone/<subsystem>/, sources in src/<subsystem>/) and the
# `wholetone` CLI (cli/), natively and, under emcmake, for node.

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
  # A corrupt stream can also run out of bits: the bit readers then shifted
  # by a negative count (undefined; found by fuzz_decode). As upstream 2.28
  # does, they return zeros instead; a valid file never runs out.
  string(REPLACE "if (j->code_bits < n) stbi__grow_buffer_unsafe(j);"
    "if (j->code_bits < n) stbi__grow_buffer_unsafe(j);\n   if (j->code_bits < n) return 0;  /* wholetone: out of bits */"
    WT_STB_IMAGE "${WT_STB_IMAGE}")
  string(REPLACE "if (j->code_bits < 1) stbi__grow_buffer_unsafe(j);"
    "if (j->code_bits < 1) stbi__grow_buffer_unsafe(j);\n   if (j->code_bits < 1) return 0;  /* wholetone: out of bits */"
    WT_STB_IMAGE "${WT_STB_IMAGE}")
  string(REPLACE "         s = r & 15; // combined length"
    "         s = r & 15; // combined length\n         if (s > j->code_bits) return stbi__err(\"bad huffman code\", \"Corrupt JPEG\");  /* wholetone: out of bits */"
    WT_STB_IMAGE "${WT_STB_IMAGE}")
  file(WRITE ${CMAKE_BINARY_DIR}/stb-patched/stb_image.h "${WT_STB_IMAGE}")
  set(WT_STB_PATCHED_DIR ${CMAKE_BINARY_DIR}/stb-patched)
else()
  message(STATUS "stb_image.h: Huffman bounds check already present or code changed; using it as is")
  set(WT_STB_PATCHED_DIR ${STB_INCLUDE_DIR})
endif()

add_library(wt_engine STATIC
  # core: status, image types and I/O, EXIF orientation, colour, deterministic maths, JSON,
  # the parameter registry
  src/core/color.cpp
  src/core/detmath.cpp
  src/core/exif.cpp
  src/core/hugepages.cpp
  src/core/image_io.cpp
  src/core/json.cpp
  src/core/params.cpp
  # imgproc: blur, resize
  src/imgproc/blur.cpp
  src/imgproc/resize.cpp
  src/imgproc/overlay.cpp
  # segment: the oversegmentation suite and its metrics
  src/segment/segment.cpp
  src/segment/meanshift.cpp
  src/segment/edges.cpp
  src/segment/fh.cpp
  src/segment/slic.cpp
  src/segment/quickshift.cpp
  src/segment/metrics.cpp
  src/segment/cost.cpp
  # threshold: artistic thresholding (Xu & Kaplan 2008)
  src/threshold/region_graph.cpp
  src/threshold/energy.cpp
  src/threshold/anneal_options.cpp
  src/threshold/schedule.cpp
  src/threshold/moves.cpp
  src/threshold/polish.cpp
  src/threshold/anneal.cpp
  src/threshold/morphology.cpp
  src/threshold/edge_lines.cpp
  src/threshold/connect.cpp
  src/threshold/postprocess.cpp
  src/threshold/fixes.cpp
  src/threshold/report.cpp
  src/threshold/session.cpp
  # abstract: overlapping region growth (GI 2020)
  src/abstract/seeds.cpp
  src/abstract/growth.cpp
  src/abstract/ownership.cpp
  src/abstract/lanes.cpp
  src/abstract/styles.cpp
  src/abstract/abstraction.cpp
  src/abstract/session.cpp
  src/abstract/report.cpp
  # vector: the Selinger tracer, SVG, raster output, PBM
  src/vector/trace.cpp
  src/vector/svg.cpp
  src/vector/raster.cpp
  src/vector/planar.cpp
  src/vector/pbm.cpp
)
target_include_directories(wt_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# build/<kind>/libwt_engine.a (benchmark peers link it).
set_target_properties(wt_engine PROPERTIES ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_include_directories(wt_engine SYSTEM PRIVATE ${WT_STB_PATCHED_DIR} ${STB_INCLUDE_DIR})
if(WT_FUZZ OR WT_SANITIZE)
  # stb_image 2.27 calls memcpy(NULL, src, 0) for a PNG whose first IDAT chunk
  # is empty (legal PNG; harmless, found by fuzz_decode). UBSan's nonnull
  # check cannot be suppressed for one header only, so it is off for the one
  # file that includes stb_image.
  set_source_files_properties(src/core/image_io.cpp PROPERTIES
    COMPILE_OPTIONS -fno-sanitize=nonnull-attribute)
endif()

# Native builds grow overlapping-region lanes on threads (growth-threads);
# the wasm module is single-threaded and runs the lanes one after another.
if(NOT EMSCRIPTEN)
  find_package(Threads REQUIRED)
  target_link_libraries(wt_engine PUBLIC Threads::Threads)
  target_compile_definitions(wt_engine PRIVATE WT_HAVE_THREADS=1)
endif()

if(EMSCRIPTEN)
  # Native wasm exceptions: zero-cost, so hot loops are not routed through JS
  # invoke_ wrappers; the binding catches and rethrows JS Errors.
  set(WASM_FLAGS -fwasm-exceptions -msimd128)
  target_compile_options(wt_engine PUBLIC ${WASM_FLAGS})
  target_link_options(wt_engine PUBLIC ${WASM_FLAGS})
  set(WT_WASM_MEMORY -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=33554432 -sMAXIMUM_MEMORY=2147483648
    PARENT_SCOPE)
  set(WT_WASM_MEMORY -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=33554432 -sMAXIMUM_MEMORY=2147483648)
  # Download size (issue 18: the npm package under 300 KB gzipped; the .wasm
  # is most of it): the files that do no per-pixel or per-sweep work are
  # compiled for size (-Os), the kernels stay at -O3. Cold: EXIF, parameters,
  # JSON, reports, the sessions (orchestration), SVG and PBM text, metrics, the
  # segmentation time estimate; the
  # binding (wasm/CMakeLists.txt) likewise. Warm: the abstraction's styles,
  # lane merging and assembly, which run once per picture after the growth.
  # Measured from 5dcef03 (`npm run bench -- pack`, gzipped): wholetone.wasm
  # 315.9 KB -> 286.7 KB, the tarball 388.6 -> 359.7 KB; the benchmark stages'
  # wasm times showed no systematic change (medians within the machine's
  # noise, +-15% on a loaded 2-core machine; the commit messages have the
  # tables). image_io.cpp (stb_image) stays at -O3: at -Os the .wasm is 19 KB
  # smaller but decoding a photo took 15-40% longer (fastest of 25 in-process
  # decodes: RainDrops.jpg 61 -> 71 ms, progressive FreshFlower.jpg 28 -> 41 ms,
  # coffee.png 7.0 -> 9.0 ms). -Os on the kernels too (segment/, the annealer,
  # the growth, vector/ tracing and raster, imgproc/) would save ~45 KB more
  # but makes the engine 2.5-3x slower. Outputs are the same bits
  # (-ffp-contract=off everywhere; tests/node check native == wasm).
  set(WT_WASM_SIZE_FILES
    src/core/exif.cpp src/core/json.cpp src/core/params.cpp
    src/threshold/anneal_options.cpp src/threshold/fixes.cpp src/threshold/report.cpp
    src/threshold/session.cpp src/abstract/report.cpp src/abstract/session.cpp
    src/vector/svg.cpp src/vector/pbm.cpp src/imgproc/overlay.cpp src/segment/metrics.cpp
    src/abstract/styles.cpp src/abstract/abstraction.cpp src/abstract/lanes.cpp
    src/segment/cost.cpp)
  set_source_files_properties(${WT_WASM_SIZE_FILES} PROPERTIES COMPILE_OPTIONS -Os)
endif()

if(WT_FUZZ)
  return()  # the fuzz build makes only the library and the fuzz targets (tests/)
endif()

set(WT_CLI_SOURCES
  cli/main.cpp
  cli/cli.cpp
  cli/cmd_info.cpp
  cli/cmd_image.cpp
  cli/cmd_segment.cpp
  cli/cmd_threshold.cpp
  cli/cmd_abstract.cpp
  cli/cmd_trace.cpp
)
if(EMSCRIPTEN)
  # The same CLI for node (NODERAWFS): byte-identical results to the native one.
  add_executable(wholetone_cli_wasm ${WT_CLI_SOURCES})
  target_link_libraries(wholetone_cli_wasm PRIVATE wt_engine)
  set_target_properties(wholetone_cli_wasm PROPERTIES OUTPUT_NAME wholetone-cli
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  target_link_options(wholetone_cli_wasm PRIVATE -sNODERAWFS=1 -sENVIRONMENT=node
    -sEXIT_RUNTIME=1 ${WT_WASM_MEMORY} --pre-js ${PROJECT_SOURCE_DIR}/wasm/cli-pre.js)
  set_property(TARGET wholetone_cli_wasm APPEND PROPERTY LINK_DEPENDS ${PROJECT_SOURCE_DIR}/wasm/cli-pre.js)
else()
  # cli/alloc.cpp: operator new with huge pages for big buffers (native only;
  # not under the sanitizers, which bring their own operator new).
  if(WT_SANITIZE)
    add_executable(wholetone ${WT_CLI_SOURCES})
  else()
    add_executable(wholetone ${WT_CLI_SOURCES} cli/alloc.cpp)
  endif()
  target_link_libraries(wholetone PRIVATE wt_engine)
  set_target_properties(wholetone PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  # A static CLI starts ~0.7 ms faster (no libstdc++ relocation), which
  # matters for whole-process comparisons such as `potrace -s` (issue 5).
  if(NOT WT_SANITIZE)
    target_link_options(wholetone PRIVATE -static)
  endif()
endif()
