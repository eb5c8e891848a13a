// abstract/growth.h: GI 2020 section 3.2, Algorithm 1 and its halting rule,
// on synthetic images with known answers.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "abstract/synthetic_images.h"
#include "segment/seg_eval_support.h"
#include "test_support.h"
#include "wholetone/abstract/growth.h"
#include "wholetone/abstract/seeds.h"

using namespace wt;
using namespace wt::test;

TEST_CASE("3.2: the region grown from each square seed stops at the square's edge",
          "[regiongrowth]") {
  const Rgb8 in{210, 60, 50}, out{40, 60, 150};
  ImageRGBA8 img = squareImage(64, 64, 20, 20, 24, in, out);
  LabImage lab = toLab(img);
  auto sp = placeSeeds(lab, SeedParams{});
  REQUIRE(sp.isOk());
  RegionCollector regions;
  auto gr = growRegions(lab, sp.value().seeds, GrowthParams{}, &regions);
  REQUIRE(gr.isOk());
  REQUIRE(regions.numRegions() == 2);
  for (int r = 0; r < 2; ++r) {
    const Seed& s = sp.value().seeds[size_t(r)];
    bool seedInside = s.x >= 20 && s.x < 44 && s.y >= 20 && s.y < 44;
    // The flat area is exactly the seed colour, so T = 0 and only zero-cost
    // paths continue: the region is the seed's side of the edge, plus at most
    // the few pixels across it that were queued before the baseline existed
    // (within h hops of the seed), never more than one pixel deep.
    int64_t same = 0, across = 0;
    for (const int32_t* p = regions.begin(r); p != regions.end(r); ++p) {
      int x = *p % 64, y = *p / 64;
      bool inside = x >= 20 && x < 44 && y >= 20 && y < 44;
      if (inside == seedInside) {
        ++same;
      } else {
        ++across;
        int depth = inside ? std::min({x - 20, 43 - x, y - 20, 43 - y})
                           : std::max({20 - x, x - 43, 20 - y, y - 43}) - 1;
        CHECK(depth == 0);
      }
    }
    const int64_t sideArea = seedInside ? 24 * 24 : 64 * 64 - 24 * 24;
    CHECK(same == sideArea);                       // the whole flat side ...
    CHECK(across <= 2 * GrowthParams{}.hops + 1);  // ... and essentially nothing else
    CHECK(gr.value().baseline[size_t(r)] == 0.0f);
  }
}

TEST_CASE("3.2: T = 0 floods a flat area exactly up to its first colour change", "[regiongrowth]") {
  // Seed more than h pixels from every edge: nothing can be queued across
  // the edge before the baseline exists, so the region is exactly the square.
  ImageRGBA8 img = squareImage(80, 80, 10, 10, 60, {120, 120, 120}, {121, 120, 120});
  LabImage lab = toLab(img);
  RegionCollector regions;
  auto gr = growRegions(lab, {seedAt(40, 40)}, GrowthParams{}, &regions);
  REQUIRE(gr.isOk());
  CHECK(gr.value().baseline[0] == 0.0f);
  CHECK(regions.size(0) == 60 * 60);
  for (const int32_t* p = regions.begin(0); p != regions.end(0); ++p) {
    int x = *p % 80, y = *p / 80;
    CHECK((x >= 10 && x < 70 && y >= 10 && y < 70));
  }
}

TEST_CASE("3.2: the halting rule stops at a strong colour step within a few pixels",
          "[regiongrowth]") {
  // Noisy dark-green left part, noisy light-orange right part (about 60 CIELAB
  // units apart); the seed sits 20 pixels left of the step.
  const int W = 72, H = 40, step = 40;
  ImageRGBA8 img = stepImage(W, H, step, {60, 100, 60}, {240, 170, 90}, 6);
  LabImage lab = toLab(img);
  RegionCollector regions;
  auto gr = growRegions(lab, {seedAt(20, 20)}, GrowthParams{}, &regions);
  REQUIRE(gr.isOk());
  REQUIRE(gr.value().baseline[0] > 0.0f);
  int maxX = 0;
  int64_t left = 0;
  for (const int32_t* p = regions.begin(0); p != regions.end(0); ++p) {
    maxX = std::max(maxX, *p % W);
    left += (*p % W) < step;
  }
  CHECK(maxX <= step + 3);                    // stops within a few pixels of the step
  CHECK(left >= int64_t(step) * H * 9 / 10);  // but covers the noisy side
  // The rule is what stops it: with an enormous k the region crosses.
  RegionCollector loose;
  GrowthParams gp;
  gp.k = 1e9;
  REQUIRE(growRegions(lab, {seedAt(20, 20)}, gp, &loose).isOk());
  CHECK(loose.size(0) == W * H);
}

TEST_CASE("3.2: growth is Algorithm 1's best-first order with h-hop windows", "[regiongrowth]") {
  // h = 1: the window is the last edge alone, so a pixel is refused exactly
  // when its own weight |c - c_seed|^2 reaches T * k with T = the weight of the
  // first neighbour relaxed. Check that against a direct computation.
  ImageRGBA8 img = stepImage(30, 20, 15, {100, 100, 100}, {110, 100, 100}, 4);
  LabImage lab = toLab(img);
  GrowthParams gp;
  gp.hops = 1;
  gp.k = 3;
  RegionCollector regions;
  auto gr = growRegions(lab, {seedAt(7, 10)}, gp, &regions);
  REQUIRE(gr.isOk());
  const float T = gr.value().baseline[0];
  REQUIRE(T > 0);
  const Lab sc = lab.pixels[size_t(10) * 30 + 7];
  std::set<int32_t> members(regions.begin(0), regions.end(0));
  for (int32_t p : members) {
    if (p == 10 * 30 + 7) continue;
    const Lab c = lab.pixels[size_t(p)];
    float w =
        (c.L - sc.L) * (c.L - sc.L) + (c.a - sc.a) * (c.a - sc.a) + (c.b - sc.b) * (c.b - sc.b);
    // Every member except possibly the baseline node itself passed W < T k.
    CHECK(w < T * 3.0f + 1e-3f);
  }
  // Every 8-neighbour of a member that is not a member itself was refused.
  for (int32_t p : members) {
    int x = p % 30, y = p / 30;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        int nx = x + dx, ny = y + dy;
        if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= 30 || ny >= 20) continue;
        int32_t q = ny * 30 + nx;
        if (members.count(q)) continue;
        const Lab c = lab.pixels[size_t(q)];
        float w =
            (c.L - sc.L) * (c.L - sc.L) + (c.a - sc.a) * (c.a - sc.a) + (c.b - sc.b) * (c.b - sc.b);
        CHECK(w >= T * 3.0f - 1e-3f);
      }
  }
}
