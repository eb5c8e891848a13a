// segment.cpp - the segmenter dispatch and the common relabelling step
// (segment.h). The segmenters live in segment_<method>.cpp.
#include "wholetone/segment/segment.h"

#include <algorithm>
#include <string>
#include <vector>

#include "methods.h"
#include "wholetone/abstract/abstraction.h"
#include "wholetone/core/color.h"
#include "wholetone/core/detmath.h"
#include "wholetone/core/stopwatch.h"

namespace wt {

namespace detail {

void compositeRgbFloat(const ImageRGBA8& photo, std::vector<float>& rgb3) {
  const size_t n = photo.size();
  rgb3.resize(3 * n);
  const uint8_t* p = photo.pixels.data();
  for (size_t i = 0; i < n; ++i, p += 4) {
    const int a = p[3];
    for (int c = 0; c < 3; ++c) {
      // c*a/255 + 255*(1 - a/255), exact in float for 8-bit inputs.
      rgb3[3 * i + size_t(c)] = a == 255 ? float(p[c]) : float(p[c] * a + 255 * (255 - a)) / 255.0f;
    }
  }
}

namespace {

struct LabTables {
  static constexpr int kSteps = 8192;
  float linear[256];       // sRGB 8-bit -> linear
  float cbrt[kSteps + 2];  // cbrt(i / kSteps), one spare entry for t = 1
  LabTables() {
    for (int i = 0; i < 256; ++i) linear[i] = float(srgbToLinear(i / 255.0));
    for (int i = 0; i <= kSteps + 1; ++i) cbrt[i] = float(det::cbrt(double(i) / kSteps));
  }
  // CIELAB's f(t) for t in [0, 1].
  float f(float t) const {
    constexpr float kEps = 216.0f / 24389.0f, kKappa = 24389.0f / 27.0f;
    if (t <= kEps) return (kKappa * t + 16.0f) / 116.0f;
    t = std::min(t, 1.0f);
    const float x = t * float(kSteps);
    const int i = int(x);
    const float frac = x - float(i);
    return cbrt[i] + (cbrt[i + 1] - cbrt[i]) * frac;
  }
};

const LabTables& labTables() {
  static const LabTables t;
  return t;
}

}  // namespace

void labPlanes(const ImageRGBA8& photo, std::vector<float>& L, std::vector<float>& A,
               std::vector<float>& B) {
  const size_t n = photo.size();
  L.resize(n);
  A.resize(n);
  B.resize(n);
  const LabTables& t = labTables();
  // IEC 61966-2-1 matrix divided by the D65 white (color.h).
  const Xyz rx = linearRgbToXyz(1, 0, 0), gx = linearRgbToXyz(0, 1, 0),
            bx = linearRgbToXyz(0, 0, 1);
  const float m[9] = {float(rx.X / kD65X), float(gx.X / kD65X), float(bx.X / kD65X),
                      float(rx.Y / kD65Y), float(gx.Y / kD65Y), float(bx.Y / kD65Y),
                      float(rx.Z / kD65Z), float(gx.Z / kD65Z), float(bx.Z / kD65Z)};
  const uint8_t* p = photo.pixels.data();
  uint32_t last = 0xFFFFFFFFu;
  float lastL = 0, lastA = 0, lastB = 0;
  for (size_t i = 0; i < n; ++i, p += 4) {
    uint8_t c[3] = {p[0], p[1], p[2]};
    if (p[3] != 255)  // composite over white, rounded like color.h
      for (int k = 0; k < 3; ++k)
        c[k] = uint8_t((int(p[k]) * p[3] + 255 * (255 - p[3]) + 127) / 255);
    const uint32_t key = uint32_t(c[0]) << 16 | uint32_t(c[1]) << 8 | c[2];
    if (key != last) {
      last = key;
      const float r = t.linear[c[0]], g = t.linear[c[1]], b = t.linear[c[2]];
      const float fx = t.f(m[0] * r + m[1] * g + m[2] * b);
      const float fy = t.f(m[3] * r + m[4] * g + m[5] * b);
      const float fz = t.f(m[6] * r + m[7] * g + m[8] * b);
      lastL = 116.0f * fy - 16.0f;
      lastA = 500.0f * (fx - fy);
      lastB = 200.0f * (fy - fz);
    }
    L[i] = lastL;
    A[i] = lastA;
    B[i] = lastB;
  }
}

}  // namespace detail

namespace {

int findRoot(std::vector<int32_t>& parent, int32_t i) {
  while (parent[size_t(i)] != i) {
    parent[size_t(i)] = parent[size_t(parent[size_t(i)])];  // path halving
    i = parent[size_t(i)];
  }
  return i;
}

// Unites the components of a and b; the root is always the smaller pixel
// index, so a component's root is its first pixel in raster order.
void unite(std::vector<int32_t>& parent, int32_t a, int32_t b) {
  a = findRoot(parent, a);
  b = findRoot(parent, b);
  if (a < b)
    parent[size_t(b)] = a;
  else if (b < a)
    parent[size_t(a)] = b;
}

// True when every pixel has the same colour once composited over white.
bool isFlat(const ImageRGBA8& photo) {
  auto rgb = [&](size_t i, float* out) {
    const uint8_t* p = &photo.pixels[4 * i];
    for (int c = 0; c < 3; ++c) out[c] = float(p[c] * p[3] + 255 * (255 - p[3]));  // x255
  };
  float a[3], b[3];
  rgb(0, a);
  for (size_t i = 1; i < photo.size(); ++i) {
    rgb(i, b);
    if (a[0] != b[0] || a[1] != b[1] || a[2] != b[2]) return false;
  }
  return true;
}

}  // namespace

void relabelConnected(LabelImage& img) {
  const int W = img.width, H = img.height;
  const size_t n = img.size();
  if (n == 0 || img.labels.size() != n) {
    img.numRegions = 0;
    return;
  }
  std::vector<int32_t> parent(n);
  int32_t* lab = img.labels.data();
  for (int y = 0; y < H; ++y) {
    const size_t row = size_t(y) * size_t(W);
    for (int x = 0; x < W; ++x) {
      const size_t i = row + size_t(x);
      parent[i] = int32_t(i);
      if (x > 0 && lab[i] == lab[i - 1]) unite(parent, int32_t(i), int32_t(i - 1));
      if (y > 0 && lab[i] == lab[i - size_t(W)]) unite(parent, int32_t(i), int32_t(i - size_t(W)));
    }
  }
  // Roots are first pixels: by the time a pixel is visited its root already
  // carries its final id in lab[root].
  int32_t next = 0;
  for (size_t i = 0; i < n; ++i) {
    const int32_t r = findRoot(parent, int32_t(i));
    lab[i] = (size_t(r) == i) ? next++ : lab[size_t(r)];
  }
  img.numRegions = next;
}

namespace {

using SegmenterFn = Result<LabelImage> (*)(const ImageRGBA8&, const ParamSet&);

Result<LabelImage> runSlic(const ImageRGBA8& p, const ParamSet& s) {
  return detail::segmentSlic(p, s, false);
}
Result<LabelImage> runSlico(const ImageRGBA8& p, const ParamSet& s) {
  return detail::segmentSlic(p, s, true);
}

// One row per segmenter in this build ("method" choice name -> function);
// choices without a row are reported as not available.
// canonical: the segmenter's own labels are already relabelConnected's
// (4-connected regions numbered in raster order of first pixel; see
// meanshift.cpp, and the test that checks it), so segment() need not pay a
// second pass over the pixels (a quarter of a second at 12 MP).
struct SegmenterRow {
  const char* method;
  SegmenterFn run;
  bool canonical;
};
const SegmenterRow kSegmenters[] = {
    {"meanshift", &segmentMeanShift, true},
    {"fh", &detail::segmentFh, false},
    {"slic", &runSlic, false},
    {"slico", &runSlico, false},
    {"quickshift", &segmentQuickShift, false},
    {"regiongrowth", &segmentRegionGrowth, false},
};

}  // namespace

Status checkRegionLimit(int64_t numRegions, const ParamSet& params, const std::string& what) {
  const int64_t limit = int64_t(params.get("max-regions"));
  if (numRegions <= limit) return Status::ok();
  return tooLarge(what + " has " + std::to_string(numRegions) + " regions, above the limit of " +
                  std::to_string(limit) +
                  " (--max-regions); use larger regions or a smaller image");
}

namespace detail {
namespace {
thread_local const std::function<void(double)>* tProgress = nullptr;
}
void reportSegmentProgress(double done) {
  if (tProgress && *tProgress) (*tProgress)(std::min(1.0, std::max(0.0, done)));
}
SegmentProgressScope::SegmentProgressScope(const std::function<void(double)>* hook)
    : previous_(tProgress) {
  tProgress = hook;
}
SegmentProgressScope::~SegmentProgressScope() { tProgress = previous_; }
}  // namespace detail

Result<LabelImage> segment(const ImageRGBA8& photo, const ParamSet& params, SegmentStats* stats,
                           const SegmentProgress& progress) {
  if (photo.width <= 0 || photo.height <= 0)
    return invalidArgument("segment: the image has no pixels (" + std::to_string(photo.width) +
                           "x" + std::to_string(photo.height) + ")");
  if (photo.pixels.size() != photo.size() * 4)
    return invalidArgument("segment: pixel buffer size does not match " +
                           std::to_string(photo.width) + "x" + std::to_string(photo.height) +
                           " RGBA");
  const std::string method = params.getChoice("method");
  SegmenterFn run = nullptr;
  bool canonical = false;
  for (const SegmenterRow& row : kSegmenters)
    if (method == row.method) {
      run = row.run;
      canonical = row.canonical;
    }
  if (!run) return invalidArgument("segmenter '" + method + "' is not available in this build");

  Stopwatch clock;
  const detail::SegmentProgressScope scope(&progress);
  LabelImage out;
  if (isFlat(photo)) {
    // A flat image is one region whatever the method (contract of segment.h).
    out.width = photo.width;
    out.height = photo.height;
    out.labels.assign(photo.size(), 0);
    out.numRegions = 1;
  } else {
    Result<LabelImage> r = run(photo, params);
    if (!r) return r.status();
    out = r.take();
    if (!canonical) relabelConnected(out);
  }
  WT_RETURN_IF_ERROR(checkRegionLimit(out.numRegions, params, "the " + method + " segmentation"));
  if (stats) stats->milliseconds = clock.ms();
  detail::reportSegmentProgress(1.0);
  return out;
}

Result<LabelImage> segmentGiven(const ImageRGBA8& photo, const ParamSet& params, LabelImage raw) {
  if (photo.width <= 0 || photo.height <= 0 || photo.pixels.size() != photo.size() * 4)
    return invalidArgument("segment: the image has no pixels");
  if (raw.width != photo.width || raw.height != photo.height || raw.labels.size() != photo.size())
    return invalidArgument("segment: the given labels are not the photo's size");
  if (isFlat(photo)) raw.labels.assign(photo.size(), 0);
  relabelConnected(raw);
  WT_RETURN_IF_ERROR(checkRegionLimit(raw.numRegions, params,
                                      "the " + params.getChoice("method") + " segmentation"));
  return raw;
}

}  // namespace wt
