// blur.cpp - separable Gaussian blur with clamped borders. See blur.h.
#include "wholetone/imgproc/blur.h"

#include <algorithm>
#include <cmath>

#include "wholetone/core/detmath.h"

namespace wt {

std::vector<float> gaussianKernel(double sigma) {
  if (!(sigma > 0)) return {1.0f};
  int r = int(std::ceil(3.0 * sigma));
  std::vector<double> k(size_t(2 * r + 1));
  double sum = 0;
  for (int i = -r; i <= r; ++i) {
    k[size_t(i + r)] = det::exp(-double(i) * i / (2.0 * sigma * sigma));
    sum += k[size_t(i + r)];
  }
  std::vector<float> out(k.size());
  for (size_t i = 0; i < k.size(); ++i) out[i] = float(k[i] / sum);
  return out;
}

void gaussianBlur(const float* src, float* dst, int width, int height, int channels, double sigma) {
  const size_t n = size_t(width) * size_t(height) * size_t(channels);
  std::vector<float> k = gaussianKernel(sigma);
  const int r = int(k.size() / 2);
  if (r == 0) {
    std::copy(src, src + n, dst);
    return;
  }
  std::vector<float> tmp(n);
  const int C = channels;
  // Horizontal pass: src -> tmp.
  for (int y = 0; y < height; ++y) {
    const float* row = src + size_t(y) * width * C;
    float* out = tmp.data() + size_t(y) * width * C;
    for (int x = 0; x < width; ++x) {
      for (int c = 0; c < C; ++c) {
        float acc = 0;
        for (int i = -r; i <= r; ++i) {
          int xx = std::min(width - 1, std::max(0, x + i));
          acc += k[size_t(i + r)] * row[size_t(xx) * C + c];
        }
        out[size_t(x) * C + c] = acc;
      }
    }
  }
  // Vertical pass: tmp -> dst, row-wise accumulation for cache locality.
  const size_t stride = size_t(width) * C;
  for (int y = 0; y < height; ++y) {
    float* out = dst + size_t(y) * stride;
    std::fill(out, out + stride, 0.0f);
    for (int i = -r; i <= r; ++i) {
      int yy = std::min(height - 1, std::max(0, y + i));
      const float* in = tmp.data() + size_t(yy) * stride;
      const float w = k[size_t(i + r)];
      for (size_t j = 0; j < stride; ++j) out[j] += w * in[j];
    }
  }
}

LabImage gaussianBlur(const LabImage& img, double sigma) {
  LabImage out;
  out.width = img.width;
  out.height = img.height;
  out.pixels.resize(img.size());
  static_assert(sizeof(Lab) == 3 * sizeof(float), "Lab must be three packed floats");
  gaussianBlur(reinterpret_cast<const float*>(img.pixels.data()),
               reinterpret_cast<float*>(out.pixels.data()), img.width, img.height, 3, sigma);
  return out;
}

}  // namespace wt
