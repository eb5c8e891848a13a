// Region growth on the BSDS development photos (../shared/data; skipped
// loudly when absent): irregularity against SLIC at a similar region count
// (Schick compactness, metrics.h), every pixel owned, determinism, and the
// section 4 styles end to end. Photos are box-downscaled to 1/3 (160x107) so
// the exact (unbudgeted) growth stays well under a second per photo.
#include <string>
#include <vector>

#include "segment/seg_eval_support.h"
#include "test_support.h"
#include "wholetone/abstract/abstraction.h"
#include "wholetone/core/params.h"
#include "wholetone/segment/metrics.h"
#include "wholetone/segment/segment.h"

using namespace wt;

namespace {

const char* kPhotos[] = {"bsds_3096.jpg", "bsds_42049.jpg", "bsds_189080.jpg", "bsds_253027.jpg",
                         "bsds_108005.jpg"};

ImageRGBA8 smallPhoto(const std::string& dir, const char* name) {
  auto img = loadImageFile(dir + "/" + name);
  REQUIRE(img.isOk());
  const ImageRGBA8& p = img.value();
  return wt::test::resized(p, p.width / 3, p.height / 3);
}

}  // namespace

TEST_CASE("photos: regions are far less compact than SLIC's at a similar count",
          "[regiongrowth][photos]") {
  WT_REQUIRE_SHARED_DATA(dir);
  double sumOurs = 0, sumSlic = 0;
  for (const char* name : kPhotos) {
    ImageRGBA8 photo = smallPhoto(dir, name);
    ParamSet ps;
    auto ours = segmentRegionGrowth(photo, ps);
    REQUIRE(ours.isOk());
    const LabelImage& L = ours.value();
    REQUIRE(wt::test::denseAndConnected(L));
    // SLIC with the region size that gives about as many superpixels.
    int side = std::max(2, int(std::lround(std::sqrt(double(photo.size()) / L.numRegions))));
    ParamSet sp;
    REQUIRE(sp.setFromString("method", "slic").isOk());
    REQUIRE(sp.set("slic-region-size", side).isOk());
    auto slic = segment(photo, sp);
    REQUIRE(slic.isOk());
    auto coOurs = compactness(L);
    auto coSlic = compactness(slic.value());
    REQUIRE(coOurs.isOk());
    REQUIRE(coSlic.isOk());
    WARN(std::string(name) << " " << photo.width << "x" << photo.height << ": region growth "
                           << L.numRegions << " regions, compactness " << coOurs.value()
                           << "; SLIC (size " << side << ") " << slic.value().numRegions
                           << " regions, compactness " << coSlic.value());
    CHECK(coOurs.value() < 0.7 * coSlic.value());
    sumOurs += coOurs.value();
    sumSlic += coSlic.value();
  }
  CHECK(sumOurs < 0.5 * sumSlic);
}

TEST_CASE("photos: every pixel is owned, the result is deterministic", "[regiongrowth][photos]") {
  WT_REQUIRE_SHARED_DATA(dir);
  ImageRGBA8 photo = smallPhoto(dir, "bsds_253027.jpg");
  ParamSet ps;
  auto a = abstractImage(photo, ps);
  auto b = abstractImage(photo, ps);
  REQUIRE(a.isOk());
  REQUIRE(b.isOk());
  const Abstraction& A = a.value();
  CHECK(A.seeds.seeds.size() > 10);
  // Every pixel belongs to exactly one flattened region with a dense id, and
  // each flattened region comes from one grown region (or from no region).
  CHECK(wt::test::denseAndConnected(A.flat.labels));
  for (int32_t l : A.flat.labels.labels) {
    REQUIRE(l >= 0);
    REQUIRE(l < A.flat.labels.numRegions);
  }
  CHECK(int(A.flat.sourceRegion.size()) == A.flat.labels.numRegions);
  for (int32_t s : A.flat.sourceRegion) CHECK(s < A.regions.numRegions());
  // Regions overlap: the sum of their sizes exceeds the image.
  CHECK(A.regions.visited > int64_t(photo.size()));
  // Same input, same everything.
  CHECK(A.flat.labels.labels == b.value().flat.labels.labels);
  CHECK(A.image.pixels == b.value().image.pixels);
  CHECK(A.regions.sizes == b.value().regions.sizes);
  CHECK(A.regions.visited == b.value().regions.visited);
}

TEST_CASE("photos: the section 4 styles run end to end", "[regiongrowth][photos]") {
  WT_REQUIRE_SHARED_DATA(dir);
  ImageRGBA8 photo = smallPhoto(dir, "bsds_42049.jpg");
  ParamSet ps;
  for (AbstractStyle st : {AbstractStyle::Rdp, AbstractStyle::Fourier}) {
    auto a = abstractImage(photo, ps, &st);
    REQUIRE(a.isOk());
    const Abstraction& A = a.value();
    CHECK(!A.shapes.empty());
    CHECK(int(A.shapes.size()) <= A.regions.numRegions());
    CHECK(A.image.width == photo.width);
    auto again = abstractImage(photo, ps, &st);
    REQUIRE(again.isOk());
    CHECK(A.image.pixels == again.value().image.pixels);
    std::string svg =
        shapesToSvg(photo.width, photo.height, A.shapes, A.background, {255, 255, 255}, 3);
    CHECK(svg.find("<path") != std::string::npos);
    CHECK(svg.find("<script") == std::string::npos);
  }
  // With epsilon 0 the RDP shapes are the exact regions: drawn largest first
  // over the background, every pixel a region reached shows a region colour.
  ParamSet exact;
  REQUIRE(exact.set("rdp-epsilon", 0).isOk());
  AbstractStyle rdp = AbstractStyle::Rdp;
  auto e = abstractImage(photo, exact, &rdp);
  REQUIRE(e.isOk());
  CHECK(!e.value().shapes.empty());
  // Budgeted growth (opt-in, not the paper) is faster and still owns every pixel.
  ParamSet budget;
  REQUIRE(budget.set("growth-budget", 500).isOk());
  auto bg = abstractImage(photo, budget);
  REQUIRE(bg.isOk());
  CHECK(bg.value().regions.visited <= int64_t(500) * bg.value().regions.numRegions());
  CHECK(wt::test::denseAndConnected(bg.value().flat.labels));
}
