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
  src/core/png_encode.cpp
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
  # Link-time optimisation and emmalloc are for the download size (below).
  set(WASM_FLAGS -fwasm-exceptions -msimd128 -flto)
  target_compile_options(wt_engine PUBLIC ${WASM_FLAGS})
  target_link_options(wt_engine PUBLIC ${WASM_FLAGS} -sMALLOC=emmalloc)
  set(WT_WASM_MEMORY -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=33554432 -sMAXIMUM_MEMORY=2147483648
    PARENT_SCOPE)
  set(WT_WASM_MEMORY -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=33554432 -sMAXIMUM_MEMORY=2147483648)
  # Download size (issue 18: the npm package under 300 KB gzipped; the .wasm
  # is most of it). Outputs are the same bits whatever the choice here
  # (-ffp-contract=off everywhere; tests/node check native == wasm). Sizes
  # are `npm run bench -- pack` (gzipped); speeds the fastest of 3-7
  # in-process runs in node, interleaved, on this project's 2-core machine.
  # - The files that do no per-pixel or per-sweep work are compiled for size
  #   (-Os), the kernels stay at -O3. Cold: EXIF, parameters, JSON, reports,
  #   the sessions (orchestration), SVG and PBM text, metrics, the
  #   segmentation time estimate; the binding (wasm/CMakeLists.txt) likewise.
  #   Warm: the abstraction's styles, lane merging and assembly, which run
  #   once per picture after the growth. From 5dcef03: wholetone.wasm 315.9
  #   -> 286.7 KB, no systematic change in the benchmark stages.
  # - Decoding (image_io.cpp, stb_image) at -Os: 17 KB smaller. A 12 MP JPEG
  #   decodes in 131 ms instead of 122 (+7%), RainDrops.jpg 38 instead of 34,
  #   the progressive FreshFlower.jpg 25 instead of 21, coffee.png 6.3
  #   instead of 5.1: a few per cent of opening a photo, which segments for
  #   seconds. Encoding (png_encode.cpp, stb_image_write) stays at -O3: at
  #   -Os a 12 MP PNG export took 332 ms instead of 231.
  # - Once-per-segmentation or once-per-export work at -Os too: the region
  #   graph, tracing (vector/trace.cpp, planar.cpp), the abstraction's seeds
  #   and ownership. With the above, 10.7 KB smaller; segmenting (graph
  #   included) 1-3% slower, an SVG export of a 1 MP picture 26 ms instead of
  #   20, a PNG export (which traces too) 0-10% slower, the abstraction
  #   unchanged. imgproc/resize.cpp stays at -O3: at -Os
  #   opening a 12 MP photo (decoding and the working copy) took 21% longer.
  # - -flto (link-time optimisation over the engine and the binding): 7.3 KB
  #   smaller, no stage slower (within +-3%; the fh segmenter 8% faster).
  # - emmalloc instead of dlmalloc: 2.7 KB smaller, no stage slower (+-1%).
  # - Measured and not taken: -Oz at link (7 KB smaller, but decoding 70%
  #   slower, PNG export 27%, segmenting 7%); -Os on the kernels (segment/,
  #   the annealer, the growth, raster, imgproc/; about 45 KB, but 2.5-3x
  #   slower).
  set(WT_WASM_SIZE_FILES
    src/core/exif.cpp src/core/json.cpp src/core/params.cpp
    src/threshold/anneal_options.cpp src/threshold/fixes.cpp src/threshold/report.cpp
    src/threshold/session.cpp src/abstract/report.cpp src/abstract/session.cpp
    src/vector/svg.cpp src/vector/pbm.cpp src/imgproc/overlay.cpp src/segment/metrics.cpp
    src/abstract/styles.cpp src/abstract/abstraction.cpp src/abstract/lanes.cpp
    src/segment/cost.cpp src/core/image_io.cpp src/threshold/region_graph.cpp
    src/vector/trace.cpp src/vector/planar.cpp src/abstract/ownership.cpp src/abstract/seeds.cpp)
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
