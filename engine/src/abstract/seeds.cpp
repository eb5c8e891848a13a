// seeds.cpp - GI 2020 section 3.1, seed placement. See abstract/seeds.h.
#include "wholetone/abstract/seeds.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "wholetone/core/sort.h"
#include "wholetone/imgproc/blur.h"

namespace wt {

namespace {

// |detail| at or below this is a numerical zero of the float blur (the blur
// of a constant is not bit-exactly the constant); far below the 8-bit step of
// L* (about 0.4), so a threshold of 0 still never seeds a flat image.
constexpr float kDetailEpsilon = 1e-3f;

}  // namespace

// ============================================================================
// 3.1 Seed placement
// ============================================================================

Result<SeedPlacement> placeSeeds(const LabImage& lab, const SeedParams& p,
                                 std::vector<float>* detailOut) {
  if (lab.width <= 0 || lab.height <= 0 || lab.pixels.size() != lab.size())
    return invalidArgument("placeSeeds: image has no pixels");
  if (!(p.sigma >= 0 && p.sigma <= 100)) return invalidArgument("detail-sigma must be in [0, 100]");
  if (!(p.threshold >= 0 && p.threshold <= 100))
    return invalidArgument("detail-threshold must be in [0, 100] (L* units)");
  if (p.minSize < 1) return invalidArgument("seed-min-size must be at least 1");

  const int W = lab.width, H = lab.height;
  const size_t N = lab.size();
  // Detail layer: blurred L* minus L*.
  std::vector<float> L(N), detail(N);
  for (size_t i = 0; i < N; ++i) L[i] = lab.pixels[i].L;
  gaussianBlur(L.data(), detail.data(), W, H, 1, p.sigma);
  for (size_t i = 0; i < N; ++i) detail[i] -= L[i];

  // Three labels: 1 high positive, 2 high negative, 0 neutral.
  const float thr = std::max(float(p.threshold), kDetailEpsilon);
  std::vector<uint8_t> cls(N);
  for (size_t i = 0; i < N; ++i) cls[i] = detail[i] > thr ? 1 : (detail[i] < -thr ? 2 : 0);

  // 8-connected components of each sign, flood filled in raster order of
  // their first pixel; members are collected contiguously (CSR).
  std::vector<int32_t> comp(N, -1);
  std::vector<int32_t> members;
  members.reserve(N / 4);
  std::vector<int64_t> start;
  std::vector<uint8_t> compSign;
  std::vector<int32_t> stack;
  for (size_t s = 0; s < N; ++s) {
    if (cls[s] == 0 || comp[s] >= 0) continue;
    const int32_t id = int32_t(start.size());
    start.push_back(int64_t(members.size()));
    compSign.push_back(cls[s]);
    const uint8_t c = cls[s];
    comp[s] = id;
    stack.assign(1, int32_t(s));
    while (!stack.empty()) {
      int32_t q = stack.back();
      stack.pop_back();
      members.push_back(q);
      int qx = q % W, qy = q / W;
      for (int dy = -1; dy <= 1; ++dy) {
        int ny = qy + dy;
        if (ny < 0 || ny >= H) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          int nx = qx + dx;
          if ((dx == 0 && dy == 0) || nx < 0 || nx >= W) continue;
          size_t n = size_t(ny) * W + nx;
          if (cls[n] == c && comp[n] < 0) {
            comp[n] = id;
            stack.push_back(int32_t(n));
          }
        }
      }
    }
  }
  start.push_back(int64_t(members.size()));

  SeedPlacement out;
  std::vector<int> xs, ys;
  const int numComp = int(compSign.size());
  for (int c = 0; c < numComp; ++c) {
    (compSign[size_t(c)] == 1 ? out.positiveComponents : out.negativeComponents)++;
    const int64_t b = start[size_t(c)], e = start[size_t(c) + 1];
    const int64_t n = e - b;
    if (n < p.minSize) {
      out.droppedComponents++;
      continue;
    }
    xs.resize(size_t(n));
    ys.resize(size_t(n));
    for (int64_t i = 0; i < n; ++i) {
      xs[size_t(i)] = members[size_t(b + i)] % W;
      ys[size_t(i)] = members[size_t(b + i)] / W;
    }
    const size_t mid = size_t((n - 1) / 2);  // lower median
    std::nth_element(xs.begin(), xs.begin() + mid, xs.end());
    std::nth_element(ys.begin(), ys.begin() + mid, ys.end());
    int mx = xs[mid], my = ys[mid];
    size_t seedIdx = size_t(my) * W + mx;
    if (comp[seedIdx] != c) {
      // The median lies outside the component (e.g. inside a ring): take the
      // nearest member, ties by raster index.
      int64_t best = std::numeric_limits<int64_t>::max();
      size_t bestIdx = 0;
      for (int64_t i = b; i < e; ++i) {
        int32_t q = members[size_t(i)];
        int64_t ddx = q % W - mx, ddy = q / W - my;
        int64_t d = ddx * ddx + ddy * ddy;
        if (d < best || (d == best && size_t(q) < bestIdx)) {
          best = d;
          bestIdx = size_t(q);
        }
      }
      seedIdx = bestIdx;
    }
    Seed sd;
    sd.x = int(seedIdx % W);
    sd.y = int(seedIdx / W);
    sd.residual = std::fabs(detail[seedIdx]);
    sd.sign = compSign[size_t(c)] == 1 ? 1 : -1;
    sd.componentSize = int(n);
    out.seeds.push_back(sd);
  }
  // Smaller residuals expand first: the order is the region id order.
  // A total order: each seed is a pixel of its own component.
  stableSort(out.seeds.begin(), out.seeds.end(), [W](const Seed& a, const Seed& b) {
    if (a.residual != b.residual) return a.residual < b.residual;
    return int64_t(a.y) * W + a.x < int64_t(b.y) * W + b.x;
  });
  if (detailOut) *detailOut = std::move(detail);
  return out;
}

}  // namespace wt
