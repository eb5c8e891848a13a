// overlay.cpp - boundaries and dots over a photo. See imgproc/overlay.h.
#include "wholetone/imgproc/overlay.h"

#include <string>

namespace wt {

Status drawBoundaries(ImageRGBA8& img, const std::vector<int32_t>& labels, Rgb8 colour,
                      bool opaque) {
  const int w = img.width, h = img.height;
  if (labels.size() != img.size())
    return invalidArgument("overlay: " + std::to_string(labels.size()) + " labels for a " +
                           std::to_string(w) + "x" + std::to_string(h) + " image");
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * size_t(w) + size_t(x);
      const int32_t l = labels[i];
      const bool edge =
          (x + 1 < w && labels[i + 1] != l) || (y + 1 < h && labels[i + size_t(w)] != l);
      uint8_t* p = &img.pixels[4 * i];
      if (edge) {
        p[0] = colour.r;
        p[1] = colour.g;
        p[2] = colour.b;
      }
      if (edge || opaque) p[3] = 255;
    }
  return Status::ok();
}

void drawDots(ImageRGBA8& img, const std::vector<std::pair<int, int>>& points, int radius,
              Rgb8 colour) {
  for (const auto& pt : points)
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dx = -radius; dx <= radius; ++dx) {
        const int x = pt.first + dx, y = pt.second + dy;
        if (x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
        uint8_t* p = &img.pixels[(size_t(y) * size_t(img.width) + size_t(x)) * 4];
        p[0] = colour.r;
        p[1] = colour.g;
        p[2] = colour.b;
        p[3] = 255;
      }
}

}  // namespace wt
