// raster.h - raster export of the binary result (Xu & Kaplan 2008 section 5:
// "render every pixel in S_i using colour b_i", and the vectorised result):
// either the bitmap itself scaled by nearest neighbour, or the traced
// outlines rasterised at any scale (a scanline filler of the Bezier paths,
// which also lets tests check the tracer against its input), optionally
// with edge lines drawn on top in their colour and width.
//
// Sampling: an output pixel is black when its centre is inside the fill
// (even-odd or non-zero winding); strokes cover the pixels whose centre is
// within half the line width of the line. Curves are flattened to within
// 0.05 output pixels.
// Complexity: O(output pixels + flattened edges * scanlines they span) time,
// O(output pixels + flattened edges) memory.
// Bad input: a scale <= 0, non-finite, or an output above 400 megapixels
// gives InvalidArgument / TooLarge.
#pragma once

#include <vector>

#include "wholetone/core/image.h"
#include "wholetone/core/status.h"
#include "wholetone/vector/svg.h"
#include "wholetone/vector/trace.h"

namespace wt {

// The thresholded picture itself: pixel black when its region is black
// (labels must be in range of `black`, else InvalidArgument).
Result<Bitmap> renderRegions(const LabelImage& labels, const std::vector<uint8_t>& black);

// Nearest-neighbour scaling of a bitmap (scale 1: a copy).
Result<Bitmap> scaleBitmap(const Bitmap& bm, double scale);

// The fills of a tracing at `scale` (output size round(W*scale) x round(H*scale)).
Result<Bitmap> rasterizeTracing(const Tracing& tr, double scale, FillRule rule);

// Draws strokes (in source pixel coordinates, width in source pixels) onto
// a bitmap that is `scale` times the source size.
void drawStrokes(Bitmap& out, const std::vector<StrokedOutline>& strokes, double lineWidth,
                 double scale);

// Grey PNG of a bitmap: black 0, white 255.
std::vector<uint8_t> encodeBitmapPng(const Bitmap& bm);

}  // namespace wt
