# wasm/ - the only binding layer: the embind module (bindings.cpp +
# api-post.js) copied to web/engine/wholetone.{js,wasm} for the page, the
# worker and the npm package. Configured only under emcmake.

# DYNAMIC_EXECUTION=0: embind builds its invokers without `new Function`, so
# a page whose Content-Security-Policy (sent with the worker's script too)
# allows 'wasm-unsafe-eval' but not 'unsafe-eval' can run it; and the module
# starts sooner (node, fresh process: start-up and the registry 21-23 ms ->
# 13-16 ms; the studio's first picture waits for it).
set(WT_EMBIND_OPTIONS --bind -sMODULARIZE=1 -sEXPORT_NAME=createWholetone
  -sEXPORTED_RUNTIME_METHODS=['HEAPU8'] -sFILESYSTEM=0 -sDYNAMIC_EXECUTION=0
  --post-js ${CMAKE_CURRENT_SOURCE_DIR}/api-post.js
  --js-library ${CMAKE_CURRENT_SOURCE_DIR}/embind-overrides.js)

# bindings.cpp is compiled once and linked three ways: the UMD module (node,
# the studio's classic workers), the ES module for the npm package's module
# workers (wholetone.mjs: bundlers follow its imports; web and worker only,
# so it has no require('fs') a browser bundler would choke on) and the
# test-only small-memory module.
add_library(wt_bindings OBJECT bindings.cpp)
target_link_libraries(wt_bindings PRIVATE wt_engine)
# Glue code only: compiled for size, as the engine's cold files
# (engine/CMakeLists.txt, WT_WASM_SIZE_FILES, has the measurements).
target_compile_options(wt_bindings PRIVATE -Os)

add_executable(wholetone_wasm $<TARGET_OBJECTS:wt_bindings>)
target_link_libraries(wholetone_wasm PRIVATE wt_engine)
set_target_properties(wholetone_wasm PROPERTIES OUTPUT_NAME wholetone
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_options(wholetone_wasm PRIVATE ${WT_EMBIND_OPTIONS} ${WT_WASM_MEMORY}
  -sENVIRONMENT=web,worker,node)
set_property(TARGET wholetone_wasm APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/api-post.js
  ${CMAKE_CURRENT_SOURCE_DIR}/embind-overrides.js)
# After the link: copy the module to web/engine/ and generate the parameter
# names' TypeScript union from the registry itself (scripts/gen-types.mjs runs
# the module just built and reads paramSpecs(), as the page's sliders do).
add_custom_command(TARGET wholetone_wasm POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_SOURCE_DIR}/web/engine
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_BINARY_DIR}/wholetone.js ${CMAKE_BINARY_DIR}/wholetone.wasm
          ${PROJECT_SOURCE_DIR}/web/engine/
  COMMAND ${CMAKE_CROSSCOMPILING_EMULATOR} ${PROJECT_SOURCE_DIR}/scripts/gen-types.mjs
          ${CMAKE_BINARY_DIR}/wholetone.js ${PROJECT_SOURCE_DIR}/web/engine/params.d.mts)
set_property(TARGET wholetone_wasm APPEND PROPERTY LINK_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/gen-types.mjs)

# The ES module build (same wasm code, so it shares wholetone.wasm: both links
# produce identical wasm bytes from the same objects, checked below; only the
# JS glue differs). Built in esm/ under the same name, so the glue's own
# `new URL('wholetone.wasm', import.meta.url)` names a file that exists beside
# it (bundlers resolve that reference). web/worker/load-engine.mjs imports it
# and hands it the .wasm itself.
add_executable(wholetone_esm $<TARGET_OBJECTS:wt_bindings>)
target_link_libraries(wholetone_esm PRIVATE wt_engine)
set_target_properties(wholetone_esm PROPERTIES OUTPUT_NAME wholetone SUFFIX .mjs
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/esm)
target_link_options(wholetone_esm PRIVATE ${WT_EMBIND_OPTIONS} ${WT_WASM_MEMORY}
  -sEXPORT_ES6=1 -sENVIRONMENT=web,worker)
set_property(TARGET wholetone_esm APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/api-post.js
  ${CMAKE_CURRENT_SOURCE_DIR}/embind-overrides.js)
add_dependencies(wholetone_esm wholetone_wasm)
add_custom_command(TARGET wholetone_esm POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E compare_files ${CMAKE_BINARY_DIR}/wholetone.wasm ${CMAKE_BINARY_DIR}/esm/wholetone.wasm
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_BINARY_DIR}/esm/wholetone.mjs ${PROJECT_SOURCE_DIR}/web/engine/)

# Test only (tests/node/limits.test.mjs): the same module with a 64 MiB
# maximum memory, to check that allocation failure surfaces as a JS Error
# and the module stays usable. Not copied to web/.
add_executable(wholetone_smallmem $<TARGET_OBJECTS:wt_bindings>)
target_link_libraries(wholetone_smallmem PRIVATE wt_engine)
set_target_properties(wholetone_smallmem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_options(wholetone_smallmem PRIVATE ${WT_EMBIND_OPTIONS} -sALLOW_MEMORY_GROWTH=1
  -sINITIAL_MEMORY=16777216 -sMAXIMUM_MEMORY=67108864 -sENVIRONMENT=node)
set_property(TARGET wholetone_smallmem APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/api-post.js)
