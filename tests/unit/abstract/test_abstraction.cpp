// abstract/abstraction.h: the whole pipeline's bad input and documented
// results, and the regiongrowth segmenter's contract.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "abstract/synthetic_images.h"
#include "segment/seg_eval_support.h"
#include "test_support.h"
#include "wholetone/abstract/abstraction.h"
#include "wholetone/core/params.h"
#include "wholetone/segment/segment.h"

using namespace wt;
using namespace wt::test;

TEST_CASE("bad input: clear errors or documented results", "[regiongrowth]") {
  ParamSet ps;
  // Threshold out of range, k <= 0, palette k <= 0: the registry refuses ...
  CHECK_FALSE(ps.set("detail-threshold", 101).isOk());
  CHECK_FALSE(ps.set("detail-threshold", -1).isOk());
  CHECK_FALSE(ps.set("growth-k", 0).isOk());
  CHECK_FALSE(ps.set("growth-k", -5).isOk());
  CHECK_FALSE(ps.set("palette-k", 0).isOk());
  CHECK_FALSE(ps.set("hops", 0).isOk());
  CHECK_FALSE(ps.setFromString("style", "cubist").isOk());
  // ... and so do the functions when called directly.
  LabImage lab = toLab(wt::test::flatImage(8, 8, 1, 2, 3));
  SeedParams bad;
  bad.threshold = -1;
  auto r1 = placeSeeds(lab, bad);
  REQUIRE_FALSE(r1.isOk());
  CHECK(r1.status().message().find("detail-threshold") != std::string::npos);
  bad.threshold = 200;
  CHECK_FALSE(placeSeeds(lab, bad).isOk());
  GrowthParams g0;
  g0.k = 0;
  auto r2 = growRegions(lab, {}, g0);
  REQUIRE_FALSE(r2.isOk());
  CHECK(r2.status().message().find("growth-k") != std::string::npos);
  g0.k = -1;
  CHECK_FALSE(growRegions(lab, {}, g0).isOk());
  CHECK_FALSE(growRegions(lab, {seedAt(8, 0)}, GrowthParams{}).isOk());  // outside
  auto r3 = paletteFromImage(wt::test::flatImage(4, 4, 0, 0, 0), 0);
  REQUIRE_FALSE(r3.isOk());
  CHECK(r3.status().message().find("palette-k") != std::string::npos);
  CHECK_FALSE(paletteFromImage(ImageRGBA8{}, 3).isOk());
  // An unreadable reference palette image is refused with the file named.
  auto ref = loadImageFile(wt::test::sourceDir() + "/tests/data/bad/text.png");
  REQUIRE_FALSE(ref.isOk());
  CHECK(ref.status().message().find("text.png") != std::string::npos);
  // Empty images.
  CHECK_FALSE(placeSeeds(LabImage{}, SeedParams{}).isOk());
  CHECK_FALSE(abstractImage(ImageRGBA8{}, ParamSet{}).isOk());
  // The palette style without a palette.
  AbstractStyle pal = AbstractStyle::Palette;
  CHECK_FALSE(abstractImage(wt::test::flatImage(4, 4, 9, 9, 9), ParamSet{}, &pal).isOk());
}

TEST_CASE("bad input: a flat image gives no seeds and one region", "[regiongrowth]") {
  ImageRGBA8 flat = wt::test::flatImage(33, 21, 90, 140, 200);
  for (double thr : {0.0, 4.0}) {
    ParamSet ps;
    REQUIRE(ps.set("detail-threshold", thr).isOk());
    auto a = abstractImage(flat, ps);
    REQUIRE(a.isOk());
    CHECK(a.value().seeds.seeds.empty());
    CHECK(a.value().regions.numRegions() == 0);
    CHECK(a.value().flat.labels.numRegions == 1);
    CHECK(a.value().flat.sourceRegion == std::vector<int32_t>{-1});
    for (size_t i = 0; i < flat.size(); ++i) CHECK(a.value().image.pixels[4 * i] == 90);
  }
  auto seg = segmentRegionGrowth(flat, ParamSet{});
  REQUIRE(seg.isOk());
  CHECK(seg.value().numRegions == 1);
}

TEST_CASE("segment(): regiongrowth gives dense, 4-connected ids", "[regiongrowth]") {
  // Seeds come from the L* detail layer: the two sides differ in lightness.
  ImageRGBA8 img = stepImage(48, 32, 20, {220, 80, 60}, {30, 50, 120}, 12);
  ParamSet ps;
  REQUIRE(ps.setFromString("method", "regiongrowth").isOk());
  auto seg = segment(img, ps);
  REQUIRE(seg.isOk());
  CHECK(seg.value().numRegions > 1);
  CHECK(wt::test::denseAndConnected(seg.value()));
  auto direct = segmentRegionGrowth(img, ps);
  REQUIRE(direct.isOk());
  CHECK(direct.value().labels == seg.value().labels);
}
