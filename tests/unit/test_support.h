// test_support.h - shared helpers for the Catch2 tests.
#pragma once

#include <sys/stat.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "wholetone/core/image_io.h"
#include "wholetone/threshold/session.h"

namespace wt::test {

inline std::string sourceDir() { return WT_SOURCE_DIR; }

// ../shared/data relative to the project root, or "" when the folder is absent.
inline std::string dataDir() {
  std::string d = sourceDir() + "/../shared/data";
  struct stat st;
  return ::stat(d.c_str(), &st) == 0 && S_ISDIR(st.st_mode) ? d : "";
}

// A w x h integer map (features, ground truths) from raster-order values.
inline IntImage intImage(int w, int h, std::vector<int32_t> values) {
  IntImage m;
  m.width = w;
  m.height = h;
  m.values = std::move(values);
  return m;
}

// A w x h label image from raster-order ids; numRegions = max id + 1.
inline LabelImage labelImage(int w, int h, std::vector<int32_t> ids) {
  LabelImage l;
  l.width = w;
  l.height = h;
  l.labels = std::move(ids);
  int mx = -1;
  for (int32_t v : l.labels) mx = std::max(mx, int(v));
  l.numRegions = mx + 1;
  return l;
}

// A Session holding tests/data/small.png (64x43), set to `method` with
// SLIC regions of `slicRegionSize` pixels.
inline Session smallSession(const char* method, double slicRegionSize) {
  Session s;
  auto bytes = readFileBytes(sourceDir() + "/tests/data/small.png");
  REQUIRE(bytes.isOk());
  REQUIRE(s.loadImage(bytes.value().data(), bytes.value().size()).isOk());
  REQUIRE(s.setParamText("method", method).isOk());
  REQUIRE(s.setParam("slic-region-size", slicRegionSize).isOk());
  return s;
}

// Steps a session's optimiser until it reports done.
inline Progress runToEnd(Session& s) {
  Progress p;
  for (int i = 0; i < 100000 && !p.done; ++i) p = s.step(500);
  REQUIRE(p.done);
  return p;
}

}  // namespace wt::test

// Skip the rest of a test case, loudly, when ../shared/data is absent.
#define WT_REQUIRE_SHARED_DATA(dirVar)                                            \
  const std::string dirVar = ::wt::test::dataDir();                               \
  if (dirVar.empty()) {                                                           \
    WARN("SKIPPED: ../shared/data not found next to the project; test needs it"); \
    return;                                                                       \
  }
