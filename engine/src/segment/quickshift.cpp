// quickshift.cpp - QuickShift (Vedaldi & Soatto 2008, "Quick shift
// and kernel methods for mode seeking", ECCV; section 3 "quick shift"), with
// the conventions of scikit-image's quickshift. See segment.h for the contract.
//
// Stages:
//   1. Features: CIELAB (color.h toLab, alpha over white) times qs-ratio,
//      plus the pixel position; d^2 = dx^2 + dy^2 + ratio^2 |Lab_i - Lab_j|^2.
//   2. Parzen density (section 3, eq. for P(x)): E_i = sum over the square
//      window |dx|, |dy| <= W = ceil(3 sigma) of exp(-d^2 / (2 sigma^2)).
//      Each pair is evaluated once and added to both pixels, four at a time.
//      exp() is a polynomial built from +, -, * only (relative error < 2e-6;
//      arguments beyond 32 contribute 0), so densities are identical
//      natively and in wasm.
//   3. Quick shift (section 3): every pixel links to the nearest pixel (in d)
//      of higher density inside the window; equal densities are ordered by
//      pixel index (a strict total order, so the links form a forest;
//      scikit-image adds random noise instead). Links longer than
//      qs-max-dist are cut. Only offsets up to min(W, max-dist) can win, so
//      the search window is clipped to that.
//   4. The trees are the regions; they are split into 4-connected pieces
//      and numbered densely in raster order.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "methods.h"
#include "simd4.h"
#include "wholetone/core/color.h"
#include "wholetone/segment/segment.h"

namespace wt {

namespace {

constexpr float kExpMax = 32.0f;  // exp(-32) ~ 1e-14: treated as 0

using detail::load4;
using detail::splat;
using detail::store4;
using detail::V4;
using detail::V4i;

// exp(-u) for u >= 0 from +, -, *, and exponent-bit assembly only (so it is
// bit-identical on every target): exp(-u) = 2^n * 2^f with n = floor(-u
// log2 e), f in [0, 1), 2^f by its degree-7 Taylor polynomial (relative error
// < 2e-6). Lanes with u >= kExpMax give 0.
inline V4 negExp4(V4 u) {
  const V4 t = u * splat(-1.4426950408889634f);
  V4i n = __builtin_convertvector(t, V4i);  // truncates toward 0; t <= 0
  const V4 fn = __builtin_convertvector(n, V4);
  n += (fn > t);  // -1 where truncation rounded up: floor
  const V4 f = (t - __builtin_convertvector(n, V4)) * splat(0.6931471805599453f);
  V4 p = splat(1.0f / 5040.0f);
  p = p * f + splat(1.0f / 720.0f);
  p = p * f + splat(1.0f / 120.0f);
  p = p * f + splat(1.0f / 24.0f);
  p = p * f + splat(1.0f / 6.0f);
  p = p * f + splat(0.5f);
  p = p * f + splat(1.0f);
  p = p * f + splat(1.0f);
  const V4i live = u < splat(kExpMax);
  const V4i bits = ((n + 127) << 23) & live;  // n >= -47 where live
  V4 scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

}  // namespace

Result<LabelImage> segmentQuickShift(const ImageRGBA8& photo, const ParamSet& params) {
  const double sigma = params.get("qs-kernel-size");
  const double maxDist = params.get("qs-max-dist");
  const double ratio = params.get("qs-ratio");
  if (photo.width <= 0 || photo.height <= 0 || photo.pixels.size() != photo.size() * 4)
    return invalidArgument("quickshift: the image is empty or its pixel buffer has the wrong size");
  if (!(sigma > 0)) return invalidArgument("quickshift: parameter 'qs-kernel-size' must be > 0");
  if (!(maxDist > 0)) return invalidArgument("quickshift: parameter 'qs-max-dist' must be > 0");
  if (!(ratio >= 0)) return invalidArgument("quickshift: parameter 'qs-ratio' must be >= 0");
  const int w = photo.width, h = photo.height;
  const size_t n = photo.size();

  // Stage 1: features.
  const LabImage lab = toLab(photo);
  std::vector<float> fL(n), fa(n), fb(n);
  for (size_t i = 0; i < n; ++i) {
    fL[i] = float(ratio * lab.pixels[i].L);
    fa[i] = float(ratio * lab.pixels[i].a);
    fb[i] = float(ratio * lab.pixels[i].b);
  }

  // Stage 2: density, each unordered pair once, four neighbours at a time.
  // The kernel argument is (spatial^2 + colour^2) / (2 sigma^2); the spatial
  // part per offset is precomputed. Densities are floats (relative error
  // ~1e-6, about what scikit-image's tie-breaking noise adds).
  const int W = int(std::ceil(3.0 * sigma));
  const float inv2s2 = float(1.0 / (2.0 * sigma * sigma));
  const int span = 2 * W + 1;
  std::vector<float> spatialU(size_t(W + 1) * size_t(span));
  for (int dy = 0; dy <= W; ++dy)
    for (int dx = -W; dx <= W; ++dx)
      spatialU[size_t(dy) * size_t(span) + size_t(dx + W)] = float(dx * dx + dy * dy) * inv2s2;
  std::vector<float> density(n, 1.0f);  // the pixel itself: exp(0)
  const V4 vInv = splat(inv2s2);
  for (int y = 0; y < h; ++y) {
    detail::reportSegmentProgress(0.5 * double(y) / double(h));  // density: the first half
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * size_t(w) + size_t(x);
      const V4 Li = splat(fL[i]), ai = splat(fa[i]), bi = splat(fb[i]);
      V4 acc = splat(0.0f);
      float accTail = 0;
      for (int dy = 0; dy <= W && y + dy < h; ++dy) {
        const int dxStart = dy == 0 ? 1 : std::max(-W, -x);
        const int dxEnd = std::min(W, w - 1 - x);
        const float* su = &spatialU[size_t(dy) * size_t(span) + size_t(W)];
        const ptrdiff_t rowJ = ptrdiff_t(i) + ptrdiff_t(dy) * w;
        const float* Lj = fL.data() + rowJ;
        const float* aj = fa.data() + rowJ;
        const float* bj = fb.data() + rowJ;
        float* dj = density.data() + rowJ;
        int dx = dxStart;
        for (; dx + 3 <= dxEnd; dx += 4) {
          const V4 dL = Li - load4(Lj + dx), da = ai - load4(aj + dx), db = bi - load4(bj + dx);
          const V4 u = load4(su + dx) + (dL * dL + da * da + db * db) * vInv;
          const V4 k = negExp4(u);
          acc += k;
          store4(dj + dx, load4(dj + dx) + k);
        }
        for (; dx <= dxEnd; ++dx) {
          const float dL = fL[i] - Lj[dx], da = fa[i] - aj[dx], db = fb[i] - bj[dx];
          const float u = su[dx] + (dL * dL + da * da + db * db) * inv2s2;
          const float k = negExp4(splat(u))[0];
          accTail += k;
          dj[dx] += k;
        }
      }
      density[i] += (acc[0] + acc[1]) + (acc[2] + acc[3]) + accTail;
    }
  }

  // Stage 3: link to the nearest higher-density pixel within the window
  // (nearest in d; equal distances go to the smaller pixel index), four
  // candidates at a time with per-lane bests.
  const int R = std::min(W, int(std::floor(maxDist)));
  const float maxD2 = float(maxDist * maxDist);
  std::vector<int32_t> parent(n);
  const V4i iota = {0, 1, 2, 3};
  const int32_t kNone = std::numeric_limits<int32_t>::max();
  for (int y = 0; y < h; ++y) {
    detail::reportSegmentProgress(0.5 + 0.5 * double(y) / double(h));  // links: the second
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * size_t(w) + size_t(x);
      const float e = density[i];
      const V4 ve = splat(e), Li = splat(fL[i]), ai = splat(fa[i]), bi = splat(fb[i]);
      const V4i vi = V4i{int32_t(i), int32_t(i), int32_t(i), int32_t(i)};
      V4 bestD = splat(maxD2);
      V4i bestJ = V4i{kNone, kNone, kNone, kNone};
      float tailD = maxD2;
      int32_t tailJ = kNone;
      const int x0 = std::max(0, x - R), x1 = std::min(w - 1, x + R);
      for (int yy = std::max(0, y - R); yy <= std::min(h - 1, y + R); ++yy) {
        const float dy2 = float(yy - y) * float(yy - y);
        const size_t row = size_t(yy) * size_t(w);
        const float* Er = density.data() + row;
        const float* Lr = fL.data() + row;
        const float* ar = fa.data() + row;
        const float* br = fb.data() + row;
        int xx = x0;
        for (; xx + 3 <= x1; xx += 4) {
          const V4 ej = load4(Er + xx);
          const V4i j = V4i{int32_t(row), int32_t(row), int32_t(row), int32_t(row)} + xx + iota;
          const V4i higher = (ej > ve) | ((ej == ve) & (j > vi));
          const V4 fx = __builtin_convertvector(xx + iota - x, V4);
          const V4 dL = Li - load4(Lr + xx), da = ai - load4(ar + xx), db = bi - load4(br + xx);
          const V4 d2 = (splat(dy2) + fx * fx) + (dL * dL + da * da + db * db);
          const V4i better = higher & ((d2 < bestD) | ((d2 == bestD) & (j < bestJ)));
          bestD = better ? d2 : bestD;
          bestJ = better ? j : bestJ;
        }
        for (; xx <= x1; ++xx) {
          const int32_t j = int32_t(row) + xx;
          const float ej = Er[xx];
          if (!(ej > e || (ej == e && j > int32_t(i)))) continue;
          const float fx = float(xx - x);
          const float dL = fL[i] - Lr[xx], da = fa[i] - ar[xx], db = fb[i] - br[xx];
          const float d2 = (dy2 + fx * fx) + (dL * dL + da * da + db * db);
          if (d2 < tailD || (d2 == tailD && j < tailJ)) {
            tailD = d2;
            tailJ = j;
          }
        }
      }
      for (int k = 0; k < 4; ++k)
        if (bestD[k] < tailD || (bestD[k] == tailD && bestJ[k] < tailJ)) {
          tailD = bestD[k];
          tailJ = bestJ[k];
        }
      parent[i] = tailJ == kNone ? int32_t(i) : tailJ;
    }
  }

  // Stage 4: roots of the forest are the regions.
  LabelImage out;
  out.width = w;
  out.height = h;
  out.labels.resize(n);
  for (size_t i = 0; i < n; ++i) {
    size_t r = i;
    while (size_t(parent[r]) != r) r = size_t(parent[r]);
    // Path compression keeps this linear overall.
    size_t c = i;
    while (size_t(parent[c]) != r) {
      const size_t next = size_t(parent[c]);
      parent[c] = int32_t(r);
      c = next;
    }
    out.labels[i] = int32_t(r);
  }
  relabelConnected(out);
  return out;
}

}  // namespace wt
