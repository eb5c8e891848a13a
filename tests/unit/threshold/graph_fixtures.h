// graph_fixtures.h - random label images / photos / region graphs for the
// region graph, energy and annealer tests.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "wholetone/core/image_io.h"
#include "wholetone/core/rng.h"
#include "wholetone/threshold/region_graph.h"

namespace wt::test {

// A w x h photo whose pixels take the colour of the nearest of `sites`
// random sites (squared Euclidean distance, ties to the lower index), with
// per-site random colours; labels are the 4-connected components of the
// site map (via splitByFeatures with a constant label image).
struct RandomScene {
  ImageRGBA8 photo;
  LabelImage labels;
};

inline RandomScene randomScene(int w, int h, int sites, uint64_t seed, bool greyish = false) {
  Pcg32 rng(seed);
  std::vector<int> sx(static_cast<size_t>(sites)), sy(static_cast<size_t>(sites));
  std::vector<uint8_t> col(size_t(sites) * 3);
  for (int s = 0; s < sites; ++s) {
    sx[size_t(s)] = int(rng.below(uint32_t(w)));
    sy[size_t(s)] = int(rng.below(uint32_t(h)));
    uint8_t grey = uint8_t(rng.below(256));
    for (int c = 0; c < 3; ++c)
      col[size_t(s) * 3 + size_t(c)] =
          greyish ? uint8_t(std::min(255, std::max(0, int(grey) + int(rng.below(21)) - 10)))
                  : uint8_t(rng.below(256));
  }
  RandomScene sc;
  sc.photo.width = w;
  sc.photo.height = h;
  sc.photo.pixels.resize(size_t(w) * size_t(h) * 4);
  IntImage site;
  site.width = w;
  site.height = h;
  site.values.resize(size_t(w) * size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int best = 0;
      long bd = -1;
      for (int s = 0; s < sites; ++s) {
        long dx = x - sx[size_t(s)], dy = y - sy[size_t(s)];
        long d = dx * dx + dy * dy;
        if (bd < 0 || d < bd) {
          bd = d;
          best = s;
        }
      }
      size_t p = size_t(y) * size_t(w) + size_t(x);
      site.values[p] = best;
      for (int c = 0; c < 3; ++c)
        sc.photo.pixels[p * 4 + size_t(c)] = col[size_t(best) * 3 + size_t(c)];
      sc.photo.pixels[p * 4 + 3] = 255;
    }
  LabelImage one;
  one.width = w;
  one.height = h;
  one.numRegions = 1;
  one.labels.assign(size_t(w) * size_t(h), 0);
  sc.labels = splitByFeatures(one, site).take();
  return sc;
}

inline RegionGraph randomGraph(int w, int h, int sites, uint64_t seed, bool greyish = false) {
  RandomScene sc = randomScene(w, h, sites, seed, greyish);
  return buildRegionGraph(sc.labels, sc.photo).take();
}

// Same, with a random feature map of `features` vertical bands and regions
// split along them.
inline RegionGraph randomFeatureGraph(int w, int h, int sites, int features, uint64_t seed) {
  RandomScene sc = randomScene(w, h, sites, seed);
  IntImage f;
  f.width = w;
  f.height = h;
  f.values.resize(size_t(w) * size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      f.values[size_t(y) * size_t(w) + size_t(x)] = 1000 + (x * features) / w * 7;
  LabelImage split = splitByFeatures(sc.labels, f).take();
  return buildRegionGraph(split, sc.photo, &f).take();
}

// Two large background regions (left and right half, adjacent: two hubs of
// degree > 24) around a lattice of small blocks with random colours; in
// every other lattice row the blocks touch their right neighbour, so there
// are small-small, small-hub and hub-hub boundaries.
inline RegionGraph hubGraph(int w, int h, uint64_t seed) {
  Pcg32 rng(seed);
  LabelImage lab;
  lab.width = w;
  lab.height = h;
  lab.labels.assign(size_t(w) * size_t(h), 0);
  for (int y = 0; y < h; ++y)
    for (int x = w / 2; x < w; ++x) lab.labels[size_t(y) * size_t(w) + size_t(x)] = 1;
  int next = 2;
  for (int by = 1; by + 2 < h; by += 4)
    for (int bx = 1; bx + 4 < w; bx += 4) {
      const int bw = (by / 4) % 2 == 0 && bx + 8 < w ? 4 : 2;
      for (int y = by; y < by + 2; ++y)
        for (int x = bx; x < bx + bw; ++x) lab.labels[size_t(y) * size_t(w) + size_t(x)] = next;
      ++next;
    }
  lab.numRegions = next;
  std::vector<uint8_t> col(size_t(next) * 3);
  for (auto& c : col) c = uint8_t(rng.below(256));
  ImageRGBA8 photo;
  photo.width = w;
  photo.height = h;
  photo.pixels.resize(size_t(w) * size_t(h) * 4);
  for (size_t p = 0; p < lab.labels.size(); ++p) {
    for (int c = 0; c < 3; ++c)
      photo.pixels[p * 4 + size_t(c)] = col[size_t(lab.labels[p]) * 3 + size_t(c)];
    photo.pixels[p * 4 + 3] = 255;
  }
  return buildRegionGraph(lab, photo).take();
}

}  // namespace wt::test
