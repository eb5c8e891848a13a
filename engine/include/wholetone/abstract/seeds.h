// seeds.h - GI 2020 section 3.1, seed placement ("Image Abstraction through Overlapping Region
// Growth", Graphics Interface 2020): the detail layer blur(L*) - L*, split by sign and thresholded;
// 8-connected components of each sign; components under minSize pixels dropped; one seed per
// component at its median pixel; seeds ordered by |residual| ascending (region id = seed index).
// Complexity: O(W*H*sigma) (the blur) + O(W*H) components.
// Bad input: an empty image, sigma < 0, threshold outside [0, 100] or
// minSize < 1 give InvalidArgument naming the parameter. A flat image yields
// no seeds (documented, not an error).
#pragma once

#include <vector>

#include "wholetone/core/image.h"
#include "wholetone/core/status.h"

namespace wt {

struct SeedParams {
  double sigma = 2.0;      // Gaussian sigma of the smoothed copy (pixels)
  double threshold = 3.0;  // |blur(L*) - L*| above this is "high" (L* units)
  int minSize = 10;        // components smaller than this are dropped (paper: 10)
};

struct Seed {
  int x = 0, y = 0;
  float residual = 0;     // |detail| at the seed pixel (ordering key)
  int sign = 0;           // +1: blur > original (darker detail), -1: brighter
  int componentSize = 0;  // pixels in the detail component that made the seed
};

struct SeedPlacement {
  std::vector<Seed> seeds;  // ordered by residual ascending, ties by raster index
  int positiveComponents = 0, negativeComponents = 0;  // before the size filter
  int droppedComponents = 0;                           // smaller than minSize
};

// Seeds from the detail layer of the L* channel. The seed is the component's
// median pixel: the coordinate-wise median (lower median) when that pixel
// belongs to the component, else the component pixel nearest to it (squared
// Euclidean distance, ties by raster order) - so a seed always lies on its
// residual (the median of a ring-shaped component is its empty middle).
// `detail` (optional) receives blur - original, W*H floats.
Result<SeedPlacement> placeSeeds(const LabImage& lab, const SeedParams& params,
                                 std::vector<float>* detail = nullptr);

}  // namespace wt
