// QuickShift (engine/src/segment/quickshift.cpp): synthetic images with known answers,
// invariants, bad input and quality on the BSDS development photos.
#include <chrono>
#include <cstdio>

#include "segment/seg_eval_support.h"
#include "test_support.h"
#include "wholetone/core/params.h"
#include "wholetone/core/rng.h"
#include "wholetone/segment/segment.h"

using namespace wt;
using namespace wt::test;

namespace {

ParamSet qsParams(double kernel = 5, double maxDist = 10, double ratio = 1) {
  ParamSet p;
  REQUIRE(p.set("qs-kernel-size", kernel).isOk());
  REQUIRE(p.set("qs-max-dist", maxDist).isOk());
  REQUIRE(p.set("qs-ratio", ratio).isOk());
  return p;
}

PhotoScore scoreQs(const std::string& dir, const std::string& id, const ParamSet& p) {
  return scoreBsds(dir, id, [&](const ImageRGBA8& img) { return segmentQuickShift(img, p); });
}

const char* kPhotos[] = {"3096", "42049", "189080", "253027", "108005"};

}  // namespace

ImageRGBA8 halvesQs(int w, int h, uint8_t a, uint8_t b, int noise = 0) {
  ImageRGBA8 img = flatImage(w, h, a, a, a);
  Pcg32 rng(11);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        const int base = x < w / 2 ? a : b;
        const int v = base + (noise ? int(rng.below(uint32_t(2 * noise + 1))) - noise : 0);
        img.pixels[(size_t(y) * size_t(w) + size_t(x)) * 4 + size_t(c)] =
            uint8_t(std::min(255, std::max(0, v)));
      }
  return img;
}

TEST_CASE("quickshift: a flat image is one region", "[quickshift]") {
  auto r = segmentQuickShift(flatImage(33, 21, 200, 100, 50), qsParams());
  REQUIRE(r.isOk());
  CHECK(r.value().numRegions == 1);
  CHECK(denseAndConnected(r.value()));
}

TEST_CASE("quickshift: two flat halves give two regions split at the edge", "[quickshift]") {
  const int w = 40, h = 24;
  auto r = segmentQuickShift(halvesQs(w, h, 30, 220), qsParams());
  REQUIRE(r.isOk());
  const LabelImage& li = r.value();
  REQUIRE(li.numRegions == 2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) CHECK(li.labels[size_t(y) * w + size_t(x)] == (x < w / 2 ? 0 : 1));
}

TEST_CASE("quickshift: weak noise does not split a region, max-dist cuts links", "[quickshift]") {
  // +-2 code values of noise (about 1 Lab unit): still one region per half.
  auto r = segmentQuickShift(halvesQs(40, 24, 30, 220, 2), qsParams());
  REQUIRE(r.isOk());
  CHECK(r.value().numRegions == 2);
  CHECK(denseAndConnected(r.value()));
  // A small max-dist with a kernel that cannot see far: a flat image still
  // links pixel to neighbouring pixel (distance 1), so one region...
  auto flat = segmentQuickShift(flatImage(20, 20, 90, 90, 90), qsParams(2, 1, 1));
  REQUIRE(flat.isOk());
  CHECK(flat.value().numRegions == 1);
  // ...but halves 60 Lab units apart with ratio 1 and max-dist 10 never link
  // across, while ratio 0 (space only) merges them.
  auto spaceOnly = segmentQuickShift(halvesQs(40, 24, 30, 220), qsParams(5, 10, 0));
  REQUIRE(spaceOnly.isOk());
  CHECK(spaceOnly.value().numRegions == 1);
}

TEST_CASE("quickshift: bad and edge input", "[quickshift]") {
  SECTION("1x1 image") {
    auto r = segmentQuickShift(flatImage(1, 1, 5, 6, 7), qsParams());
    REQUIRE(r.isOk());
    CHECK(r.value().numRegions == 1);
  }
  SECTION("empty image") {
    ImageRGBA8 empty;
    auto r = segmentQuickShift(empty, qsParams());
    REQUIRE_FALSE(r.isOk());
    CHECK(r.status().code() == StatusCode::InvalidArgument);
  }
  SECTION("out-of-range parameters are refused by the registry") {
    ParamSet p;
    CHECK_FALSE(p.set("qs-kernel-size", 0).isOk());
    CHECK_FALSE(p.set("qs-max-dist", 0).isOk());
    CHECK_FALSE(p.set("qs-ratio", -0.5).isOk());
  }
  SECTION("alpha is composited over white") {
    ImageRGBA8 img = halvesQs(20, 10, 255, 0);
    for (int y = 0; y < 10; ++y)
      for (int x = 10; x < 20; ++x) img.pixels[(size_t(y) * 20 + size_t(x)) * 4 + 3] = 0;
    auto r = segmentQuickShift(img, qsParams());
    REQUIRE(r.isOk());
    CHECK(r.value().numRegions == 1);
  }
}

TEST_CASE("quickshift: deterministic, dense ids, 4-connected", "[quickshift]") {
  auto img = loadImageFile(sourceDir() + "/tests/data/small.png");
  REQUIRE(img.isOk());
  for (double k : {2.0, 5.0}) {
    auto a = segmentQuickShift(img.value(), qsParams(k, 10, 1));
    auto b = segmentQuickShift(img.value(), qsParams(k, 10, 1));
    REQUIRE(a.isOk());
    REQUIRE(b.isOk());
    CHECK(a.value().labels == b.value().labels);
    CHECK(denseAndConnected(a.value()));
  }
}

TEST_CASE("quickshift quality on the BSDS photos (defaults)", "[quickshift][quality]") {
  WT_REQUIRE_SHARED_DATA(dir);
  ParamSet p;  // registry defaults: kernel 5, max-dist 10, ratio 1 (scikit-image's)
  // Levels reached by this implementation (see the issue note), pinned just below;
  // region counts must stay within a factor 1.3 of today's.
  const double kPinnedBr[] = {0.837, 0.956, 0.846, 0.928, 0.777};
  const int kRegions[] = {362, 1035, 631, 4920, 2527};
  double meanBr = 0;
  for (int k = 0; k < 5; ++k) {
    PhotoScore s = scoreQs(dir, kPhotos[k], p);
    INFO("bsds_" << kPhotos[k] << ": " << s.regions << " regions, BR " << s.br);
    CHECK(s.br >= kPinnedBr[k]);
    CHECK(double(s.regions) <= 1.3 * kRegions[k]);
    CHECK(double(s.regions) >= kRegions[k] / 1.3);
    meanBr += s.br / 5;
  }
  CHECK(meanBr >= 0.870);
}

TEST_CASE("quickshift metric table on the BSDS photos (prints)", "[.bench][quickshift]") {
  WT_REQUIRE_SHARED_DATA(dir);
  for (double k : {3.0, 5.0}) {
    ParamSet p = qsParams(k, 10, 1);
    double meanBr = 0;
    std::printf("qs-kernel-size %.0f max-dist 10 ratio 1\n", k);
    for (const char* id : kPhotos) {
      PhotoScore s = scoreQs(dir, id, p);
      meanBr += s.br / 5;
      std::printf("  bsds_%-7s regions %5d  BR %.3f  UE %.3f  ASA %.3f  %7.1f ms\n", id, s.regions,
                  s.br, s.ue, s.asa, s.ms);
    }
    std::printf("  mean BR %.4f\n", meanBr);
  }
}
