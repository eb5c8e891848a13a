// Region growth (GI 2020): the fast growth kernel and the early stop of
// hidden regions give exactly the straightforward implementation's result
// (GrowthMode::Reference, kept as the check, like a brute-force mode):
//  - GrowthMode::Full: every region's member list (in pop order), size,
//    baseline T and touched count byte-identical to the reference;
//  - GrowthMode::Fast with hideAgainst: the ownership map and the flattened
//    labels byte-identical; every hidden region owns no pixel in the
//    reference result, and its reported size is a lower bound;
//  - the same with the opt-in growth budget, and through the whole pipeline
//    (abstractImage, segmentRegionGrowth).
// On synthetic images (flat areas with many exactly equal costs, steps, noise,
// gradients) and small real photos (../shared/data, box-downscaled to 1/4).
#include <string>
#include <vector>

#include "abstract/exact_support.h"
#include "wholetone/core/params.h"

using namespace wt;
using namespace wt::test;

TEST_CASE("exact growth: fast and reference agree on synthetic images", "[regiongrowth][exact]") {
  for (int kind = 0; kind < 4; ++kind) {
    INFO("synthetic kind " << kind);
    LabImage lab = toLab(synthetic(61, 47, kind));
    std::vector<Seed> seeds = seedsWithLattice(lab, 3, 11, 2, 13);
    for (int hops : {1, 2, 10, 17}) {
      for (double k : {3.0, 100.0}) {
        INFO("hops " << hops << " k " << k);
        GrowthParams gp;
        gp.hops = hops;
        gp.k = k;
        checkEquivalent(lab, seeds, gp);
        gp.budget = 200;  // the approximation agrees too
        checkEquivalent(lab, seeds, gp);
      }
    }
  }
}

TEST_CASE("exact growth: more regions than 16 bits can number", "[regiongrowth][exact]") {
  // 66,000 regions on a tiny image (stamps past 0xFFFF, which the frame used
  // when stamps had 16 bits): every region must still match the reference.
  LabImage lab = toLab(synthetic(9, 7, 3));
  std::vector<Seed> seeds;
  for (int i = 0; i < 66000; ++i) {
    Seed s;
    s.x = (i * 7) % 9;
    s.y = (i * 5 / 9) % 7;
    seeds.push_back(s);
  }
  GrowthParams gp;
  gp.k = 2;
  checkEquivalent(lab, seeds, gp);
}

TEST_CASE("exact growth: fast and reference agree on small photos",
          "[regiongrowth][exact][photos]") {
  WT_REQUIRE_SHARED_DATA(dir);
  int hiddenTotal = 0;
  for (const char* name : {"bsds_108005.jpg", "bsds_253027.jpg", "bsds_42049.jpg", "bsds_3096.jpg",
                           "bsds_189080.jpg", "skimage_coffee.png"}) {
    INFO(name);
    auto img = loadImageFile(dir + "/" + name);
    REQUIRE(img.isOk());
    const ImageRGBA8 photo =
        wt::test::resized(img.value(), img.value().width / 4, img.value().height / 4);
    LabImage lab = toLab(photo);
    std::vector<Seed> seeds = seedsOf(lab);
    GrowthParams gp;
    const int hidden = checkEquivalent(lab, seeds, gp);
    WARN(name << " " << photo.width << "x" << photo.height << ": " << seeds.size() << " seeds, "
              << hidden << " regions stopped early (hidden)");
    hiddenTotal += hidden;
    gp.budget = 300;
    checkEquivalent(lab, seeds, gp);
  }
  CHECK(hiddenTotal > 0);  // the early stop is exercised, not vacuous
}

TEST_CASE("exact growth: the pipeline gives the reference result in every mode",
          "[regiongrowth][exact][photos]") {
  WT_REQUIRE_SHARED_DATA(dir);
  auto img = loadImageFile(dir + "/bsds_253027.jpg");  // many hidden regions at 1/4
  REQUIRE(img.isOk());
  const ImageRGBA8 photo =
      wt::test::resized(img.value(), img.value().width / 4, img.value().height / 4);
  ParamSet ref;
  REQUIRE(ref.setFromString("growth-mode", "reference").isOk());
  ParamSet modes[2];
  REQUIRE(modes[0].setFromString("growth-mode", "fast").isOk());
  REQUIRE(modes[1].setFromString("growth-mode", "full").isOk());
  for (AbstractStyle st : {AbstractStyle::Modal, AbstractStyle::Rdp}) {
    auto b = abstractImage(photo, ref, &st);
    REQUIRE(b.isOk());
    for (int m = 0; m < 2; ++m) {
      INFO(abstractStyleName(st) << (m == 0 ? " fast" : " full"));
      auto a = abstractImage(photo, modes[m], &st);
      REQUIRE(a.isOk());
      CHECK(a.value().image.pixels == b.value().image.pixels);
      CHECK(a.value().flat.labels.labels == b.value().flat.labels.labels);
      if (st == AbstractStyle::Rdp) {
        // The shape style draws every region, so it never stops one early.
        CHECK(a.value().regions.numHidden == 0);
        CHECK(a.value().regions.sizes == b.value().regions.sizes);
      } else if (m == 0) {
        CHECK(a.value().regions.numHidden > 0);
      }
    }
  }
  auto sb = segmentRegionGrowth(photo, ref);
  auto sa = segmentRegionGrowth(photo, modes[0]);
  REQUIRE(sa.isOk());
  REQUIRE(sb.isOk());
  CHECK(sa.value().labels == sb.value().labels);
}
