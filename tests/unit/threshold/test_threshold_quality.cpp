// test_threshold_quality.cpp - stability of artistic thresholding on BSDS
// photos (Xu & Kaplan 2008, section 7: "re-running the optimization with the
// same weights produced nearly identical results ... the images differed
// from each other over only a few percent of their pixels"): over 10 seeds
// the spread of final energies is under 0.5% and any two results differ in
// under 5% of the pixels. Regions come from mean shift when the build has
// it, else Felzenszwalb (the test says which).
#include <catch2/catch.hpp>

#include "test_support.h"
#include "wholetone/segment/segment.h"
#include "wholetone/threshold/anneal.h"
#include "wholetone/threshold/region_graph.h"

using namespace wt;

TEST_CASE("threshold: stable over 10 seeds on BSDS photos", "[anneal][quality]") {
  WT_REQUIRE_SHARED_DATA(dir);
  for (const char* name : {"bsds_3096.jpg", "bsds_42049.jpg"}) {
    auto photo = loadImageFile(dir + "/" + name);
    REQUIRE(photo.isOk());
    ParamSet seg;
    REQUIRE(seg.setFromString("method", "meanshift").isOk());
    auto labels = segment(photo.value(), seg);
    std::string used = "meanshift";
    if (!labels.isOk()) {
      REQUIRE(seg.setFromString("method", "fh").isOk());
      REQUIRE(seg.set("fh-k", 100).isOk());
      labels = segment(photo.value(), seg);
      used = "fh (k 100; mean shift not in this build)";
    }
    REQUIRE(labels.isOk());
    auto graph = buildRegionGraph(labels.value(), photo.value());
    REQUIRE(graph.isOk());
    const RegionGraph& g = graph.value();
    WARN(std::string(name) + ": " + used + ", " + std::to_string(g.numRegions) + " regions");
    EnergyParams p;  // defaults: colour + boundary
    std::vector<Assignment> results;
    std::vector<double> energies;
    for (uint64_t seed = 1; seed <= 10; ++seed) {
      AnnealOptions o;
      o.seed = seed;
      Annealer a;
      REQUIRE(a.init(g, p, o).isOk());
      Progress pr = a.run();
      REQUIRE(pr.done);
      results.push_back(a.best());
      energies.push_back(pr.best.total);
    }
    double lo = *std::min_element(energies.begin(), energies.end());
    double hi = *std::max_element(energies.begin(), energies.end());
    INFO(name << " energies " << lo << " .. " << hi);
    CHECK((hi - lo) / lo < 0.005);
    double worst = 0;
    for (size_t s = 0; s < results.size(); ++s)
      for (size_t t = s + 1; t < results.size(); ++t) {
        int64_t px = 0;
        for (int i = 0; i < g.numRegions; ++i)
          if (results[s][size_t(i)] != results[t][size_t(i)]) px += g.area[size_t(i)];
        worst = std::max(worst, double(px) / double(g.totalArea()));
      }
    INFO(name << " worst pixel difference " << worst);
    CHECK(worst < 0.05);
  }
}
