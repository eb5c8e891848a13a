// resize.h - image resampling.
//
// resizeArea: exact area-averaging (box) resampling in sRGB space, good for
// downscaling photos (every source pixel contributes by its overlap with the
// destination pixel); for upscaling it degenerates to nearest-area blending.
// O(W*H + w*h) time with separable passes, one intermediate buffer.
// Bad input: a target size < 1 or above 65535 per side is InvalidArgument.
#pragma once

#include "wholetone/core/image.h"
#include "wholetone/core/status.h"

namespace wt {

Result<ImageRGBA8> resizeArea(const ImageRGBA8& src, int width, int height);
// The largest size with the same aspect ratio and at most maxPixels pixels.
void fitToPixels(int width, int height, int64_t maxPixels, int& outW, int& outH);

}  // namespace wt
