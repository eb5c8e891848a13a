// postprocess.h - Xu & Kaplan 2008 section 5 in one place: from an annealed
// assignment to the finished picture. Graph OPEN/CLOSE (morphology.h), edge
// lines between same-coloured contrasting regions (edge_lines.h), the binary
// raster, and its vectorisation (trace.h, svg.h). The CLI's `threshold` and
// the Session (the web page) both call these, so both give the same picture.
//
// Parameters: registry groups "post" and "trace". Fixed regions (fixedMask:
// -1 free, 0 white, 1 black) are never changed by the morphology.
// Complexity: morphology O(iterations * (N + E)); raster O(W*H); tracing as
// trace.h. Bad input: options out of range or sizes that do not match give
// InvalidArgument.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wholetone/core/image.h"
#include "wholetone/core/params.h"
#include "wholetone/core/status.h"
#include "wholetone/threshold/region_graph.h"
#include "wholetone/vector/svg.h"
#include "wholetone/vector/trace.h"

namespace wt {

struct Picture {
  std::vector<uint8_t> black;         // per region, after OPEN/CLOSE (1 = black)
  Bitmap bitmap;                      // every pixel of region i drawn in black[i]
  std::vector<StrokedOutline> lines;  // edge lines (empty when "edge-lines" is 1)
  double lineWidth = 1.5;
};

Result<Picture> postProcess(const LabelImage& labels, const RegionGraph& g,
                            const std::vector<uint8_t>& assignment,
                            const std::vector<int8_t>& fixedMask, const ParamSet& params);
// The raster with edge lines drawn, as a PNG (black and white, RGBA).
std::vector<uint8_t> picturePng(const Picture& p);
// The traced vector: fills as paths and edge lines as strokes.
Result<std::string> pictureSvg(const Picture& p, const ParamSet& params);

}  // namespace wt
