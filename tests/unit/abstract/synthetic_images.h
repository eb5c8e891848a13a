// synthetic_images.h - small images with known answers for the region
// growth tests (flat squares, noisy steps) and a seed at a given pixel.
#pragma once

#include <algorithm>
#include <cstdint>

#include "wholetone/abstract/seeds.h"
#include "wholetone/core/color.h"
#include "wholetone/core/image.h"

namespace wt::test {

// A flat square of colour `in` on a flat background `out`.
inline ImageRGBA8 squareImage(int w, int h, int x0, int y0, int side, Rgb8 in, Rgb8 out) {
  ImageRGBA8 img;
  img.width = w;
  img.height = h;
  img.pixels.resize(img.size() * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      bool inside = x >= x0 && x < x0 + side && y >= y0 && y < y0 + side;
      Rgb8 c = inside ? in : out;
      uint8_t* p = &img.pixels[(size_t(y) * w + x) * 4];
      p[0] = c.r;
      p[1] = c.g;
      p[2] = c.b;
      p[3] = 255;
    }
  return img;
}

// Deterministic noise in [-amp, amp] from a hash of the position.
inline int noiseAt(int x, int y, int amp) {
  uint32_t v = uint32_t(x) * 73856093u ^ uint32_t(y) * 19349663u;
  v ^= v >> 13;
  v *= 0x5bd1e995u;
  v ^= v >> 15;
  return int(v % uint32_t(2 * amp + 1)) - amp;
}

// Left half colour a (with noise), right half colour b (with noise).
inline ImageRGBA8 stepImage(int w, int h, int stepX, Rgb8 a, Rgb8 b, int amp) {
  ImageRGBA8 img;
  img.width = w;
  img.height = h;
  img.pixels.resize(img.size() * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      Rgb8 c = x < stepX ? a : b;
      int n = noiseAt(x, y, amp);
      uint8_t* p = &img.pixels[(size_t(y) * w + x) * 4];
      p[0] = uint8_t(std::min(255, std::max(0, c.r + n)));
      p[1] = uint8_t(std::min(255, std::max(0, c.g + n)));
      p[2] = uint8_t(std::min(255, std::max(0, c.b + n)));
      p[3] = 255;
    }
  return img;
}

inline Seed seedAt(int x, int y) {
  Seed s;
  s.x = x;
  s.y = y;
  return s;
}

}  // namespace wt::test
