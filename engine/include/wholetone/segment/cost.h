// cost.h - how long a segmentation will take, said before it runs.
//
// Purpose: some allowed settings make segment() take minutes (mean shift
// with speed-up "none" and a wide spatial bandwidth, a wide QuickShift
// kernel, the exact GI 2020 region growth on a megapixel photo). The studio
// asks before starting one it estimates as long and shows progress while it
// runs, instead of bounding the ranges (issue 21: no allowed setting hangs
// the page; the CLI runs what it is told).
//
// Model: seconds = pixels x (per-pixel cost of the method), where the
// per-pixel cost follows each segmenter's complexity (segment.h) with
// constants measured on the reference machine (one core, native, CPU time;
// 451x300 sample, hs 4-32, kernels 2-20, budgets 2,000-20,000):
//   meanshift   0.37 us + c x (2 hs + 1)^2, c = 16 ns (none), 2 ns (medium),
//               0.45 ns (high); + 0.3 us with ms-synergy (the edge maps);
//   quickshift  0.3 us + 1 ns x (2 ceil(3 sigma) + 1)^2;
//   slic/slico  0.1 us + 15 ns x iterations;  fh 0.15 us;
//   regiongrowth 0.3 ns x min(budget, B) visits per pixel, B (what the
//               exact growth visits per pixel) = 118,000 x (pixels /
//               135,000)^0.58 (issue 16's measured visit counts).
// It is a guide, right within a factor of about 2 (mean shift's speed-ups
// and the growth depend on the photo); the page scales it by what its own
// segmentations measured. `cause` names what makes it long, in the
// registry's words, for the question the page asks.
//
// Complexity: O(1). Bad input: none (sizes <= 0 give 0 seconds).
#pragma once

#include <string>

#include "wholetone/core/params.h"

namespace wt {

struct SegmentEstimate {
  double seconds = 0;  // on one core of the reference machine, native
  std::string cause;   // e.g. "Spatial bandwidth 96 with Mean shift speed-up none"
};

SegmentEstimate estimateSegmentation(const ParamSet& params, int width, int height);

}  // namespace wt
