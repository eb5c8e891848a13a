// abstract/ownership.h: GI 2020 section 3.3, ownership, flattening and the
// modal colour.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "abstract/synthetic_images.h"
#include "segment/seg_eval_support.h"
#include "test_support.h"
#include "wholetone/abstract/growth.h"
#include "wholetone/abstract/ownership.h"

using namespace wt;
using namespace wt::test;

TEST_CASE("3.3: ownership takes the smallest region, flattening splits fragments",
          "[regiongrowth]") {
  // Hand-made overlapping regions on a 6x1 strip: A = all 6 pixels, B = the
  // middle two. Owner: B in the middle, A elsewhere; A is split in two.
  RegionCollector rc;
  const int32_t a[] = {0, 1, 2, 3, 4, 5}, b[] = {2, 3};
  rc.onRegion(0, a, 6, false);
  rc.onRegion(1, b, 2, false);
  std::vector<int32_t> owner = assignOwnership(rc, 6, 1);
  CHECK(owner == std::vector<int32_t>{0, 0, 1, 1, 0, 0});
  FlatRegions flat = flattenRegions(owner, 6, 1);
  CHECK(flat.labels.numRegions == 3);
  CHECK(flat.labels.labels == std::vector<int32_t>{0, 0, 1, 1, 2, 2});
  CHECK(flat.sourceRegion == std::vector<int32_t>{0, 1, 0});
  // Equal sizes: the lower id (smaller residual) keeps the pixel.
  RegionCollector tie;
  const int32_t c[] = {0, 1}, d[] = {1, 2};
  tie.onRegion(0, c, 2, false);
  tie.onRegion(1, d, 2, false);
  CHECK(assignOwnership(tie, 3, 1) == std::vector<int32_t>{0, 0, 1});
  // Unreached pixels become their own components.
  std::vector<int32_t> partial = {-1, 0, -1};
  FlatRegions f2 = flattenRegions(partial, 3, 1);
  CHECK(f2.labels.numRegions == 3);
  CHECK(f2.sourceRegion == std::vector<int32_t>{-1, 0, -1});
  // A capped region counts as larger than any complete one.
  RegionCollector capped;
  const int32_t e[] = {0, 1}, f[] = {1, 2};
  capped.onRegion(0, e, 2, true);   // budget 2 reached: more than 2 pixels
  capped.onRegion(1, f, 2, false);  // complete with 2
  CHECK(assignOwnership(capped, 3, 1) == std::vector<int32_t>{0, 1, 1});
}

TEST_CASE("3.3: modal colour is the fullest 4-bit bin's mean", "[regiongrowth]") {
  ImageRGBA8 img;
  img.width = 5;
  img.height = 1;
  // Three pixels near (200,10,10) in one bin, two blue ones.
  const uint8_t px[] = {200, 10,  10, 255, 0,   0,   250, 255, 202, 12,
                        10,  255, 0,  0,   240, 255, 204, 14,  10,  255};
  img.pixels.assign(px, px + 20);
  std::vector<int32_t> labels(5, 0);
  std::vector<Rgb8> m = modalColours(img, labels, 1);
  REQUIRE(m.size() == 1);
  CHECK(int(m[0].r) == 202);
  CHECK(int(m[0].g) == 12);
  CHECK(int(m[0].b) == 10);
}
