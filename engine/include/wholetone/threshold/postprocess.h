// postprocess.h - Xu & Kaplan 2008 section 5 in one place: from an annealed
// assignment to the finished picture. Graph OPEN/CLOSE (morphology.h), edge
// lines between same-coloured contrasting regions (edge_lines.h), the binary
// raster, and its vectorisation (trace.h, svg.h). The CLI's `threshold` and
// the Session (the web page) both call these, so both give the same picture.
//
// Exports at an output size (issue 15: the studio optimises a working copy
// of a large photo and exports at the photo's size): picturePngAt and
// pictureSvgAt trace the working-size bitmap once and draw the vectors at
// outW x outH, source pixel (x, y) at (x * outW / W, y * outH / H) (x and y
// scale apart: a working copy is round(W*s) x round(H*s)). The PNG always
// comes from the vectors, also at the bitmap's own size, so every size
// looks alike and "antialias" always holds; picturePng stays the bitmap
// itself (the CLI's -o at full resolution, byte for byte as before). The
// SVG at the bitmap's own size without a print size is pictureSvg's, byte
// for byte. Neither ever falls back to the bitmap's size: a bad size is an
// error.
//
// With "connect" black or white (connect.h) the bitmap, after the edge
// lines are drawn into it, gets the frame and the bridges that make the
// chosen colour one piece; PNG and SVG are both drawn from that bitmap.
//
// Parameters: registry groups "post" and "trace". Fixed regions (fixedMask:
// -1 free, 0 white, 1 black) are never changed by the morphology.
// Complexity: morphology O(iterations * (N + E)); raster O(W*H); tracing as
// trace.h; the exports as vector/raster.h (one byte per output pixel plus
// the flattened edges; a 12 MP PNG in about 0.5 s natively, see
// renderTracingGrey). Bad input: options out of range or sizes that do not
// match give InvalidArgument; output sizes as checkOutputSize (not whole
// numbers >= 1: InvalidArgument; above 400 megapixels: TooLarge).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wholetone/core/image.h"
#include "wholetone/core/params.h"
#include "wholetone/core/status.h"
#include "wholetone/threshold/connect.h"
#include "wholetone/threshold/region_graph.h"
#include "wholetone/vector/svg.h"
#include "wholetone/vector/trace.h"

namespace wt {

struct Picture {
  std::vector<uint8_t> black;         // per region, after OPEN/CLOSE (1 = black)
  Bitmap bitmap;                      // every pixel of region i drawn in black[i]
  std::vector<StrokedOutline> lines;  // edge lines (empty when "edge-lines" is 1)
  double lineWidth = 1.5;
  // "connect" (connect.h): islands found, bridges painted into the bitmap.
  // With connect on, the edge lines are drawn into the bitmap first (and
  // `lines` is empty), so that they are part of what is connected and the
  // SVG traces them as fills.
  ConnectResult connect;
};

Result<Picture> postProcess(const LabelImage& labels, const RegionGraph& g,
                            const std::vector<uint8_t>& assignment,
                            const std::vector<int8_t>& fixedMask, const ParamSet& params);
// The raster with edge lines drawn, as a PNG (black and white, RGBA).
std::vector<uint8_t> picturePng(const Picture& p);
// The traced vector: fills as paths and edge lines as strokes.
Result<std::string> pictureSvg(const Picture& p, const ParamSet& params);

// The export as a grey PNG of exactly outW x outH: the bitmap traced with
// the "trace" options (as pictureSvg), fills and edge lines rendered from
// the vectors (vector/raster.h renderTracingGrey) with "fill-rule", the
// picture's line width scaled by sqrt(sx * sy), and "antialias": exact area
// coverage (grey along edges) or hard black and white (pixel centres).
Result<std::vector<uint8_t>> picturePngAt(const Picture& p, const ParamSet& params, int outW,
                                          int outH);
// The traced vector at outW x outH: coordinates, viewBox, width and height
// in the out size's pixels; with "physical-width" > 0 in millimetres (that
// width, the height by outH / outW; coordinates in hundredths of a mm).
// Edge lines scale as in picturePngAt.
Result<std::string> pictureSvgAt(const Picture& p, const ParamSet& params, int outW, int outH);

}  // namespace wt
