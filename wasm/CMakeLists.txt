# wasm/ - the only binding layer: the embind module (bindings.cpp +
# api-post.js) copied to web/engine/wholetone.{js,wasm} for the page, the
# worker and the npm package. Configured only under emcmake.

set(WT_EMBIND_OPTIONS --bind -sMODULARIZE=1 -sEXPORT_NAME=createWholetone
  -sEXPORTED_RUNTIME_METHODS=['HEAPU8'] -sFILESYSTEM=0 --post-js ${CMAKE_CURRENT_SOURCE_DIR}/api-post.js)

add_executable(wholetone_wasm bindings.cpp)
target_link_libraries(wholetone_wasm PRIVATE wt_engine)
set_target_properties(wholetone_wasm PROPERTIES OUTPUT_NAME wholetone
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_options(wholetone_wasm PRIVATE ${WT_EMBIND_OPTIONS} ${WT_WASM_MEMORY}
  -sENVIRONMENT=web,worker,node)
set_property(TARGET wholetone_wasm APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/api-post.js)
add_custom_command(TARGET wholetone_wasm POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_SOURCE_DIR}/web/engine
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_BINARY_DIR}/wholetone.js ${CMAKE_BINARY_DIR}/wholetone.wasm
          ${PROJECT_SOURCE_DIR}/web/engine/)

# Test only (tests/node/limits.test.mjs): the same module with a 64 MiB
# maximum memory, to check that allocation failure surfaces as a JS Error
# and the module stays usable. Not copied to web/.
add_executable(wholetone_smallmem bindings.cpp)
target_link_libraries(wholetone_smallmem PRIVATE wt_engine)
set_target_properties(wholetone_smallmem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_options(wholetone_smallmem PRIVATE ${WT_EMBIND_OPTIONS} -sALLOW_MEMORY_GROWTH=1
  -sINITIAL_MEMORY=16777216 -sMAXIMUM_MEMORY=67108864 -sENVIRONMENT=node)
set_property(TARGET wholetone_smallmem APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/api-post.js)
