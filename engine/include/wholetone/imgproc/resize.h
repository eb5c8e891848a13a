// resize.h - image resampling.
//
// resizeBilinear: bilinear interpolation (upscaling smooth images).
// resizeArea: exact area-averaging (box) resampling in sRGB space, good for
// downscaling photos (every source pixel contributes by its overlap with the
// destination pixel); for upscaling it degenerates to nearest-area blending.
// O(W*H + w*h) time with separable passes, one intermediate buffer.
// downscaleBox: integer-factor box averaging (see below).
// Bad input: a target size < 1 or above 65535 per side is InvalidArgument.
#pragma once

#include "wholetone/core/image.h"
#include "wholetone/core/status.h"

namespace wt {

Result<ImageRGBA8> resizeArea(const ImageRGBA8& src, int width, int height);
// Box-filtered downscale by an integer factor f >= 1: each output pixel is
// the rounded mean RGB of its f x f block (blocks at the right and bottom
// edges may be smaller), alpha 255; ceil(W/f) x ceil(H/f). Integer
// arithmetic, O(W*H). Used for embedded previews (the SVG background).
ImageRGBA8 downscaleBox(const ImageRGBA8& src, int factor);
// Bilinear resampling to width x height (pixel centres aligned: output
// centre (x + 0.5) * W / width - 0.5 in the source, clamped at the edges),
// for smooth images such as the abstraction's blurred background; RGB with
// 8-bit fixed-point weights (integer arithmetic), alpha 255. O(width *
// height). Sizes < 1 or an empty source give an empty image.
ImageRGBA8 resizeBilinear(const ImageRGBA8& src, int width, int height);
// The largest size with the same aspect ratio and at most maxPixels pixels.
void fitToPixels(int width, int height, int64_t maxPixels, int& outW, int& outH);
// The working size of a photo under a pixel budget ("working-pixels"): the
// photo's own size when the budget is 0 or the photo fits, else fitToPixels
// (at least 1 pixel a side; never larger than the photo). Both sessions
// (threshold/session.h, abstract/session.h) make their working copy so.
void workingSize(int width, int height, int64_t budget, int& outW, int& outH);

}  // namespace wt
