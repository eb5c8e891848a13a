// exact_support.h - synthetic images and checks shared by the exact-growth
// and lane tests: the fast kernel (with and without the early stop of hidden
// regions) against GrowthMode::Reference.
#pragma once

#include <string>
#include <vector>

#include "segment/seg_eval_support.h"
#include "test_support.h"
#include "wholetone/abstract/abstraction.h"

namespace wt::test {

inline ImageRGBA8 synthetic(int w, int h, int kind) {
  ImageRGBA8 img;
  img.width = w;
  img.height = h;
  img.pixels.assign(img.size() * 4, 255);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint32_t v = uint32_t(x) * 73856093u ^ uint32_t(y) * 19349663u;
      v ^= v >> 13;
      v *= 0x5bd1e995u;
      v ^= v >> 15;
      int r = 0, g = 0, b = 0;
      switch (kind) {
        case 0:  // flat squares on a flat background: ties everywhere, T = 0
          r = ((x / 9 + y / 7) % 3) * 90;
          g = 60;
          b = (x > w / 2) ? 200 : 40;
          break;
        case 1:  // noisy step
          r = (x < w / 3 ? 80 : 170) + int(v % 17) - 8;
          g = r;
          b = 100 + int(v % 5);
          break;
        case 2:  // gradient with sparse speckles
          r = x * 255 / w;
          g = y * 255 / h;
          b = (v % 29 == 0) ? 255 : 128;
          break;
        default:  // coarse noise blobs
          r = int((uint32_t(x / 3) * 2654435761u ^ uint32_t(y / 3) * 40503u) % 256u);
          g = (r * 3) % 256;
          b = int(v % 64);
          break;
      }
      uint8_t* p = &img.pixels[(size_t(y) * w + x) * 4];
      p[0] = uint8_t(std::min(255, std::max(0, r)));
      p[1] = uint8_t(std::min(255, std::max(0, g)));
      p[2] = uint8_t(std::min(255, std::max(0, b)));
    }
  return img;
}

struct Grown {
  OverlappingRegions regions;
  RegionCollector members;
  std::vector<int32_t> owner;
};

inline Grown grow(const LabImage& lab, const std::vector<Seed>& seeds, GrowthParams gp,
                  GrowthMode mode, bool hide) {
  gp.mode = mode;
  Grown g;
  Ownership own(lab.width, lab.height);
  SinkList sinks({&own, &g.members});
  auto r = growRegions(lab, seeds, gp, &sinks, hide ? &own : nullptr);
  REQUIRE(r.isOk());
  g.regions = r.take();
  g.owner = own.owner();
  return g;
}

// Checks every equivalence on one image and set of seeds; returns the number
// of hidden regions (to show the early stop is exercised).
inline int checkEquivalent(const LabImage& lab, const std::vector<Seed>& seeds,
                           const GrowthParams& gp) {
  const int W = lab.width, H = lab.height;
  Grown ref = grow(lab, seeds, gp, GrowthMode::Reference, false);
  Grown full = grow(lab, seeds, gp, GrowthMode::Full, true);  // hideAgainst ignored
  Grown fast = grow(lab, seeds, gp, GrowthMode::Fast, true);
  // Full: byte-identical regions.
  CHECK(full.regions.numHidden == 0);
  CHECK(full.members.offset == ref.members.offset);
  CHECK(full.members.pixels == ref.members.pixels);
  CHECK(full.members.capped == ref.members.capped);
  CHECK(full.regions.sizes == ref.regions.sizes);
  CHECK(full.regions.baseline == ref.regions.baseline);
  CHECK(full.regions.capped == ref.regions.capped);
  CHECK(full.regions.visited == ref.regions.visited);
  CHECK(full.regions.touched == ref.regions.touched);
  CHECK(full.owner == ref.owner);
  // Fast with the early stop: identical ownership and flattening.
  CHECK(fast.owner == ref.owner);
  FlatRegions fr = flattenRegions(ref.owner, W, H), ff = flattenRegions(fast.owner, W, H);
  CHECK(ff.labels.labels == fr.labels.labels);
  CHECK(ff.sourceRegion == fr.sourceRegion);
  std::vector<uint8_t> owns(seeds.size(), 0);
  for (int32_t o : ref.owner)
    if (o >= 0) owns[size_t(o)] = 1;
  int hidden = 0;
  for (size_t r = 0; r < seeds.size(); ++r) {
    if (fast.regions.hidden[r]) {
      ++hidden;
      CHECK(owns[r] == 0);  // the claim the early stop rests on
      CHECK(fast.regions.sizes[r] < ref.regions.sizes[r]);
      // What was grown is the reference's first members, in order.
      CHECK(std::equal(fast.members.begin(int(r)), fast.members.end(int(r)),
                       ref.members.begin(int(r))));
    } else {
      CHECK(fast.regions.sizes[r] == ref.regions.sizes[r]);
      CHECK(fast.regions.capped[r] == ref.regions.capped[r]);
    }
  }
  CHECK(fast.regions.numHidden == hidden);
  CHECK(fast.regions.visited <= ref.regions.visited);
  return hidden;
}

inline std::vector<Seed> seedsOf(const LabImage& lab) {
  auto s = placeSeeds(lab, SeedParams{});
  REQUIRE(s.isOk());
  return s.value().seeds;
}

// The photo's seeds plus extra ones on a lattice (rows y0, y0 + dy, ...,
// columns x0, x0 + dx, ...) so every image has many overlapping regions.
inline std::vector<Seed> seedsWithLattice(const LabImage& lab, int y0, int dy, int x0, int dx) {
  std::vector<Seed> seeds = seedsOf(lab);
  for (int y = y0; y < lab.height; y += dy)
    for (int x = x0; x < lab.width; x += dx) {
      Seed s;
      s.x = x;
      s.y = y;
      seeds.push_back(s);
    }
  return seeds;
}

}  // namespace wt::test
