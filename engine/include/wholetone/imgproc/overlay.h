// overlay.h - region boundaries and points drawn over a photo: the studio's
// Segments view, `segment --overlay` and `abstract --regions-overlay`.
//
// A boundary pixel is one whose right or bottom 4-neighbour has another label
// (the definition segment/metrics.h's boundaryMap uses for boundary recall).
// drawBoundaries paints boundary pixels in `colour` with alpha 255; with
// `opaque` every other pixel's alpha becomes 255 too (a view to show on any
// background). drawDots paints (2r+1)^2 squares clipped to the image.
// O(W*H). `labels` must hold W*H ids (InvalidArgument otherwise).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "wholetone/core/color.h"
#include "wholetone/core/image.h"
#include "wholetone/core/status.h"

namespace wt {

Status drawBoundaries(ImageRGBA8& img, const std::vector<int32_t>& labels, Rgb8 colour,
                      bool opaque);
void drawDots(ImageRGBA8& img, const std::vector<std::pair<int, int>>& points, int radius,
              Rgb8 colour);

}  // namespace wt
