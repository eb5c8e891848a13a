// resize.cpp - separable area-averaging resampling. See resize.h.
#include "wholetone/imgproc/resize.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace wt {

namespace {

// For each destination index, the source span [first, last] and weights.
struct Span {
  int first = 0;
  std::vector<double> w;
};

std::vector<Span> spans(int srcN, int dstN) {
  std::vector<Span> out(static_cast<size_t>(dstN));
  const double scale = double(srcN) / dstN;
  for (int i = 0; i < dstN; ++i) {
    double a = i * scale, b = (i + 1) * scale;
    if (scale < 1) {  // upscaling: a one-source-pixel-wide box centred on the target
      double c = (i + 0.5) * scale - 0.5;
      a = c;
      b = c + 1;
    }
    int first = std::max(0, int(std::floor(a)));
    int last = std::min(srcN - 1, int(std::ceil(b)) - 1);
    Span s;
    s.first = first;
    double total = 0;
    for (int k = first; k <= last; ++k) {
      double lo = std::max(a, double(k)), hi = std::min(b, double(k + 1));
      double w = std::max(0.0, hi - lo);
      s.w.push_back(w);
      total += w;
    }
    if (total <= 0) {
      s.w.assign(1, 1.0);
      total = 1;
    }
    for (double& w : s.w) w /= total;
    out[size_t(i)] = std::move(s);
  }
  return out;
}

}  // namespace

Result<ImageRGBA8> resizeArea(const ImageRGBA8& src, int width, int height) {
  if (width < 1 || height < 1 || width > 65535 || height > 65535)
    return invalidArgument("resize target " + std::to_string(width) + "x" + std::to_string(height) +
                           " must be between 1 and 65535 per side");
  if (src.width < 1 || src.height < 1) return invalidArgument("cannot resize an empty image");
  const auto sx = spans(src.width, width), sy = spans(src.height, height);
  // Horizontal pass into doubles (width x src.height x 4).
  std::vector<double> tmp(size_t(width) * size_t(src.height) * 4);
  for (int y = 0; y < src.height; ++y) {
    const uint8_t* row = &src.pixels[size_t(y) * size_t(src.width) * 4];
    for (int x = 0; x < width; ++x) {
      const Span& s = sx[size_t(x)];
      double acc[4] = {0, 0, 0, 0};
      for (size_t k = 0; k < s.w.size(); ++k) {
        const uint8_t* p = row + size_t(s.first + int(k)) * 4;
        for (int c = 0; c < 4; ++c) acc[c] += s.w[k] * p[c];
      }
      double* o = &tmp[(size_t(y) * size_t(width) + size_t(x)) * 4];
      for (int c = 0; c < 4; ++c) o[c] = acc[c];
    }
  }
  ImageRGBA8 out;
  out.width = width;
  out.height = height;
  out.pixels.resize(size_t(width) * size_t(height) * 4);
  std::vector<double> acc(size_t(width) * 4);
  for (int y = 0; y < height; ++y) {
    std::fill(acc.begin(), acc.end(), 0.0);
    const Span& s = sy[size_t(y)];
    for (size_t k = 0; k < s.w.size(); ++k) {
      const double* row = &tmp[size_t(s.first + int(k)) * size_t(width) * 4];
      for (size_t j = 0; j < acc.size(); ++j) acc[j] += s.w[k] * row[j];
    }
    uint8_t* o = &out.pixels[size_t(y) * size_t(width) * 4];
    for (size_t j = 0; j < acc.size(); ++j)
      o[j] = uint8_t(std::min(255.0, std::max(0.0, std::floor(acc[j] + 0.5))));
  }
  return out;
}

void fitToPixels(int width, int height, int64_t maxPixels, int& outW, int& outH) {
  outW = width;
  outH = height;
  if (int64_t(width) * height <= maxPixels) return;
  double s = std::sqrt(double(maxPixels) / (double(width) * height));
  outW = std::max(1, int(std::floor(width * s)));
  outH = std::max(1, int(std::floor(height * s)));
  while (int64_t(outW) * outH > maxPixels) {
    if (outW >= outH)
      --outW;
    else
      --outH;
  }
}

void workingSize(int width, int height, int64_t budget, int& outW, int& outH) {
  outW = width;
  outH = height;
  if (budget > 0) fitToPixels(width, height, budget, outW, outH);
}

ImageRGBA8 downscaleBox(const ImageRGBA8& img, int f) {
  if (f < 1) f = 1;
  ImageRGBA8 out;
  out.width = (img.width + f - 1) / f;
  out.height = (img.height + f - 1) / f;
  out.pixels.assign(out.size() * 4, 255);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      int acc[3] = {0, 0, 0}, n = 0;
      for (int yy = y * f; yy < std::min(img.height, y * f + f); ++yy)
        for (int xx = x * f; xx < std::min(img.width, x * f + f); ++xx) {
          const uint8_t* p = &img.pixels[(size_t(yy) * size_t(img.width) + size_t(xx)) * 4];
          acc[0] += p[0];
          acc[1] += p[1];
          acc[2] += p[2];
          ++n;
        }
      for (int c = 0; c < 3; ++c)
        out.pixels[(size_t(y) * size_t(out.width) + size_t(x)) * 4 + size_t(c)] =
            uint8_t((acc[c] + n / 2) / n);
    }
  return out;
}

namespace {

// Source index and 8-bit weight of the next one for each output coordinate:
// centre (2x + 1) * n / (2 * out) - 1/2, in integers.
void bilinearTaps(int n, int out, std::vector<int>& idx, std::vector<int>& wgt) {
  idx.resize(size_t(out));
  wgt.resize(size_t(out));
  const int64_t den = 2 * int64_t(out);
  for (int x = 0; x < out; ++x) {
    const int64_t num = (2 * int64_t(x) + 1) * n - out;  // (centre) * den
    int64_t i = num >= 0 ? num / den : -((-num + den - 1) / den);
    int64_t frac = num - i * den;  // in [0, den)
    int w = int((frac * 256 + den / 2) / den);
    if (w == 256) ++i, w = 0;
    if (i < 0) i = 0, w = 0;
    if (i >= n - 1) i = n - 1, w = 0;
    idx[size_t(x)] = int(i);
    wgt[size_t(x)] = w;
  }
}

}  // namespace

ImageRGBA8 resizeBilinear(const ImageRGBA8& src, int width, int height) {
  ImageRGBA8 out;
  if (width < 1 || height < 1 || src.width < 1 || src.height < 1 ||
      src.pixels.size() != src.size() * 4)
    return out;
  out.width = width, out.height = height;
  out.pixels.assign(size_t(width) * size_t(height) * 4, 255);
  std::vector<int> xi, xw, yi, yw;
  bilinearTaps(src.width, width, xi, xw);
  bilinearTaps(src.height, height, yi, yw);
  const size_t stride = size_t(src.width) * 4;
  for (int y = 0; y < height; ++y) {
    const int wy = yw[size_t(y)];
    const uint8_t* r0 = &src.pixels[size_t(yi[size_t(y)]) * stride];
    const uint8_t* r1 = wy ? r0 + stride : r0;
    uint8_t* dst = &out.pixels[size_t(y) * size_t(width) * 4];
    for (int x = 0; x < width; ++x) {
      const int wx = xw[size_t(x)];
      const size_t a = size_t(xi[size_t(x)]) * 4, b = wx ? a + 4 : a;
      for (int c = 0; c < 3; ++c) {
        const int top = (256 - wx) * r0[a + size_t(c)] + wx * r0[b + size_t(c)];
        const int bot = (256 - wx) * r1[a + size_t(c)] + wx * r1[b + size_t(c)];
        dst[4 * x + c] = uint8_t(((256 - wy) * top + wy * bot + 32768) >> 16);
      }
    }
  }
  return out;
}

}  // namespace wt
