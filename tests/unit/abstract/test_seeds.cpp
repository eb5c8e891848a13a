// abstract/seeds.h: GI 2020 section 3.1 seed placement on synthetic images.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "abstract/synthetic_images.h"
#include "segment/seg_eval_support.h"
#include "test_support.h"
#include "wholetone/abstract/seeds.h"

using namespace wt;
using namespace wt::test;

TEST_CASE("3.1: a flat square gives seeds on its boundary residual", "[regiongrowth]") {
  const Rgb8 in{210, 60, 50}, out{40, 60, 150};
  ImageRGBA8 img = squareImage(64, 64, 20, 20, 24, in, out);
  LabImage lab = toLab(img);
  std::vector<float> detail;
  auto sp = placeSeeds(lab, SeedParams{}, &detail);
  REQUIRE(sp.isOk());
  const auto& seeds = sp.value().seeds;
  // Blur - original is negative inside the (lighter) square near its edge and
  // positive outside it: one ring of each sign, so exactly two seeds.
  REQUIRE(seeds.size() == 2);
  CHECK(sp.value().positiveComponents == 1);
  CHECK(sp.value().negativeComponents == 1);
  for (const auto& s : seeds) {
    // On its residual: |detail| above the threshold at the seed pixel ...
    CHECK(std::fabs(detail[size_t(s.y) * 64 + s.x]) > SeedParams{}.threshold);
    CHECK(s.residual == Approx(std::fabs(detail[size_t(s.y) * 64 + s.x])));
    // ... and within a few pixels of the square's edge (the ring's median is
    // its empty middle, so the nearest ring pixel is taken).
    int dx = std::max({20 - s.x, s.x - 43, 0}), dy = std::max({20 - s.y, s.y - 43, 0});
    bool insideSq = s.x >= 20 && s.x < 44 && s.y >= 20 && s.y < 44;
    int distToEdge =
        insideSq ? std::min({s.x - 20, 43 - s.x, s.y - 20, 43 - s.y}) : std::max(dx, dy) - 1;
    CHECK(distToEdge <= 6);
    CHECK((s.sign < 0) == insideSq);  // the square is lighter than the background
  }
  // Ordered by residual, smaller first.
  CHECK(seeds[0].residual <= seeds[1].residual);
}
