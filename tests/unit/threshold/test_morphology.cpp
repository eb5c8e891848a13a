// threshold/morphology.h: graph OPEN/CLOSE (Xu & Kaplan 2008 section 5) on
// hand-made region graphs.
#include "vector/trace_test_support.h"
#include "wholetone/threshold/morphology.h"

using namespace wt;
using namespace wt::test;

namespace {

// A star: region 0 in the middle (small), regions 1..4 around it (large),
// chained 1-2-3-4-1 as well.
RegionGraph star(double dCentre, int64_t centreArea = 10) {
  return handGraph({centreArea, 500, 500, 500, 500}, {{0, 1, dCentre},
                                                      {0, 2, dCentre},
                                                      {0, 3, dCentre},
                                                      {0, 4, dCentre},
                                                      {1, 2, 0.1},
                                                      {2, 3, 0.1},
                                                      {3, 4, 0.1},
                                                      {4, 1, 0.1}});
}

}  // namespace

TEST_CASE("OPEN removes an isolated small black pocket", "[morphology]") {
  RegionGraph g = star(0.2);
  std::vector<uint8_t> black = {1, 0, 0, 0, 0};
  MorphologyOptions o;
  o.open = 1;
  o.areaThreshold = 50;
  o.edgeThreshold = 0.5;
  auto r = applyGraphMorphology(g, black, {}, o);
  REQUIRE(r.isOk());
  CHECK(r.value() == std::vector<uint8_t>{0, 0, 0, 0, 0});
  // CLOSE alone leaves it (it only adds black).
  MorphologyOptions c;
  c.close = 1;
  c.edgeThreshold = 0.5;
  auto rc = applyGraphMorphology(g, black, {}, c);
  REQUIRE(rc.isOk());
  CHECK(rc.value()[0] == 1);
}

TEST_CASE("CLOSE fills a small white hole", "[morphology]") {
  RegionGraph g = star(0.2);
  std::vector<uint8_t> black = {0, 1, 1, 1, 1};
  MorphologyOptions o;
  o.close = 1;
  o.areaThreshold = 50;
  o.edgeThreshold = 0.5;
  auto r = applyGraphMorphology(g, black, {}, o);
  REQUIRE(r.isOk());
  CHECK(r.value() == std::vector<uint8_t>{1, 1, 1, 1, 1});
  // OPEN leaves a black ring around a white hole black.
  MorphologyOptions op = o;
  op.close = 0, op.open = 1;
  auto ro = applyGraphMorphology(g, black, {}, op);
  REQUIRE(ro.isOk());
  CHECK(ro.value() == black);
}

TEST_CASE("a high-contrast neighbour blocks OPEN and CLOSE", "[morphology]") {
  RegionGraph g = star(0.9);  // the centre differs strongly from all neighbours
  MorphologyOptions o;
  o.open = 1, o.close = 1;
  o.edgeThreshold = 0.5;
  auto pocket = applyGraphMorphology(g, {1, 0, 0, 0, 0}, {}, o);
  REQUIRE(pocket.isOk());
  CHECK(pocket.value()[0] == 1);
  auto hole = applyGraphMorphology(g, {0, 1, 1, 1, 1}, {}, o);
  REQUIRE(hole.isOk());
  CHECK(hole.value()[0] == 0);
  // Only one strong edge: the other neighbours still act.
  RegionGraph g2 = handGraph({10, 500, 500}, {{0, 1, 0.9}, {0, 2, 0.1}});
  auto one = applyGraphMorphology(g2, {1, 1, 0}, {}, MorphologyOptions{1, 0, 0, 0.5});
  REQUIRE(one.isOk());
  CHECK(one.value() == std::vector<uint8_t>{0, 1, 0});
}

TEST_CASE("the area threshold silences small neighbours", "[morphology]") {
  // Region 0 (large, black) touches only small white regions: with the area
  // threshold above their size they do not erode it.
  RegionGraph g = handGraph({400, 5, 5, 5}, {{0, 1, 0.1}, {0, 2, 0.1}, {0, 3, 0.1}});
  MorphologyOptions o;
  o.open = 1, o.edgeThreshold = 1;
  o.areaThreshold = 0;
  auto eroded = applyGraphMorphology(g, {1, 0, 0, 0}, {}, o);
  REQUIRE(eroded.isOk());
  CHECK(eroded.value()[0] == 0);
  o.areaThreshold = 10;
  auto kept = applyGraphMorphology(g, {1, 0, 0, 0}, {}, o);
  REQUIRE(kept.isOk());
  CHECK(kept.value()[0] == 1);
}

TEST_CASE("fixed regions never change, iterations reach further", "[morphology]") {
  RegionGraph g = star(0.2);
  MorphologyOptions o;
  o.open = 1, o.areaThreshold = 50, o.edgeThreshold = 0.5;
  auto r = applyGraphMorphology(g, {1, 0, 0, 0, 0}, {1, -1, -1, -1, -1}, o);
  REQUIRE(r.isOk());
  CHECK(r.value()[0] == 1);
  // A fixed white region is white whatever black says.
  auto w = applyGraphMorphology(g, {1, 1, 1, 1, 1}, {0, -1, -1, -1, -1}, MorphologyOptions{});
  REQUIRE(w.isOk());
  CHECK(w.value()[0] == 0);
  // A chain 0-1-2-3-4 of equal regions, black 0..2: one erosion step
  // shrinks the black run by one region, two steps by two.
  RegionGraph chain =
      handGraph({100, 100, 100, 100, 100}, {{0, 1, 0.1}, {1, 2, 0.1}, {2, 3, 0.1}, {3, 4, 0.1}});
  auto e1 = erodeGraph(chain, {1, 1, 1, 0, 0}, {}, MorphologyOptions{});
  REQUIRE(e1.isOk());
  CHECK(e1.value() == std::vector<uint8_t>{1, 1, 0, 0, 0});
  auto d1 = dilateGraph(chain, {1, 1, 0, 0, 0}, {}, MorphologyOptions{});
  REQUIRE(d1.isOk());
  CHECK(d1.value() == std::vector<uint8_t>{1, 1, 1, 0, 0});
  MorphologyOptions o2;
  o2.open = 2;
  auto open2 = applyGraphMorphology(chain, {0, 1, 1, 1, 0}, {}, o2);
  REQUIRE(open2.isOk());
  CHECK(open2.value() == std::vector<uint8_t>{0, 0, 0, 0, 0});
  auto open1 = applyGraphMorphology(chain, {0, 1, 1, 1, 0}, {}, MorphologyOptions{1, 0, 0, 1});
  REQUIRE(open1.isOk());
  CHECK(open1.value() == std::vector<uint8_t>{0, 1, 1, 1, 0});
}

TEST_CASE("morphology rejects bad input", "[morphology]") {
  RegionGraph g = star(0.2);
  CHECK_FALSE(applyGraphMorphology(g, {1, 0}, {}, MorphologyOptions{}).isOk());
  CHECK_FALSE(
      applyGraphMorphology(g, {1, 0, 0, 0, 0}, {2, 0, 0, 0, 0}, MorphologyOptions{}).isOk());
  CHECK_FALSE(applyGraphMorphology(g, {1, 0, 0, 0, 0}, {0, 0}, MorphologyOptions{}).isOk());
  CHECK_FALSE(applyGraphMorphology(g, {1, 0, 0, 0, 0}, {}, MorphologyOptions{-1, 0, 0, 1}).isOk());
}
