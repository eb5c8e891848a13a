# tests/ - the native test tiers built by CMake: Catch2 unit tests (unit/,
# mirroring the engine's subsystems; one ctest entry per TEST_CASE) and, in
# the WT_FUZZ build, the libFuzzer targets (fuzz/). The node, browser and
# corpus tiers are run by scripts/test-all.sh.

if(WT_FUZZ)
  foreach(name fuzz_decode fuzz_threshold fuzz_features fuzz_json)
    add_executable(${name} fuzz/${name}.cpp)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
    target_link_libraries(${name} PRIVATE wt_engine)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
  return()
endif()

find_package(Catch2 2 REQUIRED CONFIG)
include(Catch)
add_executable(wt_tests
  # core
  unit/core/test_color.cpp
  unit/core/test_detmath.cpp
  unit/core/test_exif.cpp
  unit/core/test_hugepages.cpp
  unit/core/test_image_io.cpp
  unit/core/test_json.cpp
  unit/core/test_params.cpp
  unit/core/test_rng.cpp
  unit/core/test_sort.cpp
  # imgproc
  unit/imgproc/test_blur.cpp
  # segment
  unit/segment/test_segment.cpp
  unit/segment/test_meanshift.cpp
  unit/segment/test_edges.cpp
  unit/segment/test_quickshift.cpp
  unit/segment/test_segment_quality.cpp
  unit/segment/test_metrics.cpp
  unit/segment/test_cost.cpp
  # threshold
  unit/threshold/test_region_graph.cpp
  unit/threshold/test_energy.cpp
  unit/threshold/test_anneal.cpp
  unit/threshold/test_anneal_parts.cpp
  unit/threshold/test_morphology.cpp
  unit/threshold/test_edge_lines.cpp
  unit/threshold/test_session.cpp
  unit/threshold/test_session_features.cpp
  unit/threshold/test_working_copy.cpp
  unit/threshold/test_threshold_quality.cpp
  unit/threshold/test_export.cpp
  unit/threshold/test_connect.cpp
  # abstract
  unit/abstract/test_seeds.cpp
  unit/abstract/test_growth.cpp
  unit/abstract/test_growth_exact.cpp
  unit/abstract/test_growth_queue.cpp
  unit/abstract/test_ownership.cpp
  unit/abstract/test_lanes.cpp
  unit/abstract/test_styles.cpp
  unit/abstract/test_abstraction.cpp
  unit/abstract/test_abstraction_photos.cpp
  unit/abstract/test_progressive.cpp
  unit/abstract/test_export_styles.cpp
  # vector
  unit/vector/test_trace.cpp
  unit/vector/test_svg.cpp
  unit/vector/test_raster.cpp
  unit/vector/test_export_raster.cpp
  unit/vector/test_planar.cpp
)
target_include_directories(wt_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
# Catch2 v2 is one large header: precompiled once instead of parsed by each
# of the test files (halves the tests' build time).
target_precompile_headers(wt_tests PRIVATE <catch2/catch.hpp>)
target_link_libraries(wt_tests PRIVATE wt_engine Catch2::Catch2WithMain)
# Tests find ../shared/data relative to the project root.
target_compile_definitions(wt_tests PRIVATE WT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(wt_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
