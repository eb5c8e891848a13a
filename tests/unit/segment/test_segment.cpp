// The segmentation contract (segment.h) for the segmenters in this build:
// relabelConnected, dispatch, dense 4-connected ids, determinism, bad input.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../../../engine/src/segment/methods.h"  // labPlanes (internal)
#include "test_support.h"
#include "wholetone/core/color.h"
#include "wholetone/core/image_io.h"
#include "wholetone/core/params.h"
#include "wholetone/core/rng.h"
#include "wholetone/segment/segment.h"

using namespace wt;

namespace {

LabelImage labels(int w, int h, std::vector<int32_t> v) {
  LabelImage l;
  l.width = w;
  l.height = h;
  l.labels = std::move(v);
  return l;
}

// Independent check (flood fill, not relabelConnected): ids dense in
// 0..N-1, each id one 4-connected component.
bool denseAndConnected(const LabelImage& l, std::string* why) {
  const int W = l.width, H = l.height;
  if (l.labels.size() != size_t(W) * size_t(H)) return *why = "size", false;
  std::vector<int> seen(size_t(std::max(l.numRegions, 0)), 0);
  for (int32_t v : l.labels)
    if (v < 0 || v >= l.numRegions) return *why = "id out of range", false;
  std::vector<uint8_t> done(l.labels.size(), 0);
  std::vector<size_t> stack;
  for (size_t s = 0; s < l.labels.size(); ++s) {
    if (done[s]) continue;
    const int32_t id = l.labels[s];
    if (seen[size_t(id)]++) return *why = "region " + std::to_string(id) + " not connected", false;
    stack.assign(1, s);
    done[s] = 1;
    while (!stack.empty()) {
      const size_t p = stack.back();
      stack.pop_back();
      const int x = int(p % size_t(W)), y = int(p / size_t(W));
      const size_t nb[4] = {p - 1, p + 1, p - size_t(W), p + size_t(W)};
      const bool ok[4] = {x > 0, x + 1 < W, y > 0, y + 1 < H};
      for (int k = 0; k < 4; ++k)
        if (ok[k] && !done[nb[k]] && l.labels[nb[k]] == id) {
          done[nb[k]] = 1;
          stack.push_back(nb[k]);
        }
    }
  }
  for (size_t i = 0; i < seen.size(); ++i)
    if (!seen[i]) return *why = "id " + std::to_string(i) + " unused", false;
  return true;
}

// Blocks of colour with noise: a small photo-like test image.
ImageRGBA8 synthetic(int w, int h, uint64_t seed) {
  ImageRGBA8 img;
  img.width = w;
  img.height = h;
  img.pixels.resize(size_t(w) * size_t(h) * 4);
  Pcg32 rng(seed);
  uint8_t palette[6][3];
  for (auto& c : palette)
    for (auto& v : c) v = uint8_t(rng.below(256));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      // Regions: a disc, two bands and the background.
      int r = 0;
      const int dx = x - w / 3, dy = y - h / 2;
      if (dx * dx + dy * dy < (h / 4) * (h / 4))
        r = 1;
      else if (x > 2 * w / 3)
        r = y < h / 2 ? 2 : 3;
      else if (y < h / 5)
        r = 4;
      uint8_t* p = &img.pixels[(size_t(y) * size_t(w) + size_t(x)) * 4];
      for (int c = 0; c < 3; ++c)
        p[c] = uint8_t(std::min(255, std::max(0, int(palette[r][c]) + int(rng.below(21)) - 10)));
      p[3] = 255;
    }
  return img;
}

ParamSet method(const char* m) {
  ParamSet p;
  REQUIRE(p.setFromString("method", m).isOk());
  return p;
}

const char* kOurs[] = {"fh", "slic", "slico"};

}  // namespace

TEST_CASE("relabelConnected splits components and numbers them in raster order", "[segment]") {
  // 0 0 1      0 0 1
  // 1 0 1  ->  2 0 1
  LabelImage a = labels(3, 2, {0, 0, 1, 1, 0, 1});
  relabelConnected(a);
  CHECK(a.labels == std::vector<int32_t>{0, 0, 1, 2, 0, 1});
  CHECK(a.numRegions == 3);
  // Checkerboard: four regions.
  LabelImage b = labels(2, 2, {5, 9, 9, 5});
  relabelConnected(b);
  CHECK(b.labels == std::vector<int32_t>{0, 1, 2, 3});
  CHECK(b.numRegions == 4);
  // A U shape joined only in its last row keeps the id of its first pixel.
  LabelImage u = labels(3, 3, {1, 0, 1, 1, 0, 1, 1, 1, 1});
  relabelConnected(u);
  CHECK(u.labels == std::vector<int32_t>{0, 1, 0, 0, 1, 0, 0, 0, 0});
  CHECK(u.numRegions == 2);
  // Arbitrary ids (negative, large) are fine; an empty image has 0 regions.
  LabelImage c = labels(3, 1, {-4, -4, 1 << 30});
  relabelConnected(c);
  CHECK(c.labels == std::vector<int32_t>{0, 0, 1});
  LabelImage e;
  relabelConnected(e);
  CHECK(e.numRegions == 0);
}

TEST_CASE("every segmenter gives dense 4-connected ids, deterministically", "[segment]") {
  const ImageRGBA8 img = synthetic(64, 48, 7);
  for (const char* m : kOurs) {
    INFO(m);
    SegmentStats st;
    auto r = segment(img, method(m), &st);
    REQUIRE(r.isOk());
    std::string why;
    CHECK(denseAndConnected(r.value(), &why));
    INFO(why);
    CHECK(r.value().numRegions > 1);
    CHECK(st.milliseconds >= 0);
    auto again = segment(img, method(m));
    REQUIRE(again.isOk());
    CHECK(again.value().labels == r.value().labels);
  }
  // The 8-connected FH also stays connected with tiny minimum sizes.
  ParamSet p = method("fh");
  REQUIRE(p.set("fh-min-size", 0).isOk());
  REQUIRE(p.set("fh-k", 50).isOk());
  auto r = segment(synthetic(64, 48, 3), p);
  REQUIRE(r.isOk());
  std::string why;
  CHECK(denseAndConnected(r.value(), &why));
}

TEST_CASE("segmenters find the blocks of a clean synthetic image", "[segment]") {
  // Five noise-free blocks. Without smoothing FH returns exactly the blocks
  // (with sigma > 0 the blurred seams become thin regions of their own).
  ImageRGBA8 img;
  img.width = 40;
  img.height = 30;
  img.pixels.resize(40 * 30 * 4);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      const int r = (x < 20 ? 0 : 1) + (y < 15 ? 0 : 2) + (x >= 30 && y >= 20 ? 1 : 0);
      uint8_t* p = &img.pixels[size_t(y * 40 + x) * 4];
      p[0] = uint8_t(40 * r);
      p[1] = uint8_t(200 - 35 * r);
      p[2] = uint8_t((r * 97) % 256);
      p[3] = 255;
    }
  ParamSet p = method("fh");
  REQUIRE(p.set("fh-sigma", 0).isOk());
  auto fh = segment(img, p);
  REQUIRE(fh.isOk());
  CHECK(fh.value().numRegions == 5);
  CHECK(fh.value().labels[0] != fh.value().labels[39]);
  CHECK(fh.value().labels[29 * 40] != fh.value().labels[29 * 40 + 39]);
}

TEST_CASE("tiny, flat and transparent images", "[segment][bad]") {
  ImageRGBA8 one;
  one.width = one.height = 1;
  one.pixels = {10, 20, 30, 255};
  ImageRGBA8 flat;
  flat.width = 33;
  flat.height = 17;
  flat.pixels.assign(33 * 17 * 4, 128);
  for (size_t i = 3; i < flat.pixels.size(); i += 4) flat.pixels[i] = 255;
  // Alpha: opaque white on the left, transparent black on the right: after
  // compositing over white the image is flat.
  ImageRGBA8 alpha = flat;
  for (int y = 0; y < 17; ++y)
    for (int x = 0; x < 33; ++x) {
      uint8_t* p = &alpha.pixels[size_t(y * 33 + x) * 4];
      const bool left = x < 16;
      p[0] = p[1] = p[2] = left ? 255 : 0;
      p[3] = left ? 255 : 0;
    }
  // A half-transparent red over a photo-like image still segments fine.
  ImageRGBA8 semi = synthetic(40, 30, 11);
  for (size_t i = 3; i < semi.pixels.size(); i += 8) semi.pixels[i] = 100;
  for (const char* m : kOurs) {
    INFO(m);
    for (const ImageRGBA8* img : {&one, &flat, &alpha}) {
      auto r = segment(*img, method(m));
      REQUIRE(r.isOk());
      CHECK(r.value().numRegions == 1);
      CHECK(r.value().labels == std::vector<int32_t>(img->size(), 0));
    }
    auto s = segment(semi, method(m));
    REQUIRE(s.isOk());
    std::string why;
    CHECK(denseAndConnected(s.value(), &why));
  }
  // Two-pixel and one-row images.
  ImageRGBA8 row = synthetic(50, 1, 5);
  for (const char* m : kOurs) {
    auto r = segment(row, method(m));
    REQUIRE(r.isOk());
    std::string why;
    CHECK(denseAndConnected(r.value(), &why));
  }
}

TEST_CASE("bad input: empty images, parameters out of range, missing methods", "[segment][bad]") {
  ImageRGBA8 empty;
  auto r = segment(empty, method("slic"));
  REQUIRE_FALSE(r.isOk());
  CHECK(r.status().code() == StatusCode::InvalidArgument);
  ImageRGBA8 broken;
  broken.width = 4;
  broken.height = 4;
  broken.pixels.resize(10);
  CHECK_FALSE(segment(broken, method("fh")).isOk());
  // Out-of-range parameters are refused by the registry.
  ParamSet p;
  CHECK_FALSE(p.set("fh-k", -1).isOk());
  CHECK_FALSE(p.set("fh-sigma", -0.5).isOk());
  CHECK_FALSE(p.set("slic-region-size", 1).isOk());
  CHECK_FALSE(p.set("slic-compactness", 0).isOk());
  CHECK_FALSE(p.set("slic-iterations", 0).isOk());
  CHECK_FALSE(p.setFromString("fh-graph", "6-connected").isOk());
  // A region size larger than the image gives a single region.
  ParamSet big = method("slic");
  REQUIRE(big.set("slic-region-size", 1000).isOk());
  auto one = segment(synthetic(70, 46, 2), big);
  REQUIRE(one.isOk());
  CHECK(one.value().numRegions == 1);
  REQUIRE(big.setFromString("method", "slico").isOk());
  auto oneo = segment(synthetic(70, 46, 2), big);
  REQUIRE(oneo.isOk());
  CHECK(oneo.value().numRegions == 1);
  // Every method of the registry either works or says it is not built in.
  const ParamSpec* spec = findParam("method");
  REQUIRE(spec);
  for (const std::string& m : enumChoices(*spec)) {
    INFO(m);
    auto s = segment(synthetic(24, 16, 1), method(m.c_str()));
    if (s.isOk()) {
      std::string why;
      CHECK(denseAndConnected(s.value(), &why));
    } else {
      CHECK(s.status().code() == StatusCode::InvalidArgument);
      CHECK(s.status().message() == "segmenter '" + m + "' is not available in this build");
    }
  }
}

TEST_CASE("fast CIELAB planes agree with color.h's toLab", "[segment][color]") {
  // Every grey, every pure ramp of each channel, random colours, and
  // partly transparent pixels (composited over white by both).
  ImageRGBA8 img;
  img.width = 256;
  img.height = 8;
  img.pixels.resize(256 * 8 * 4);
  Pcg32 rng(99);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 256; ++x) {
      uint8_t* p = &img.pixels[size_t(y * 256 + x) * 4];
      const uint8_t v = uint8_t(x);
      if (y == 0) p[0] = p[1] = p[2] = v;
      if (y >= 1 && y <= 3) p[y - 1] = v;
      if (y >= 4)
        for (int c = 0; c < 3; ++c) p[c] = uint8_t(rng.below(256));
      p[3] = y == 7 ? uint8_t(rng.below(256)) : 255;
    }
  std::vector<float> L, A, B;
  detail::labPlanes(img, L, A, B);
  const LabImage ref = toLab(img);
  double worst = 0;
  for (size_t i = 0; i < img.size(); ++i) {
    worst = std::max(worst, double(std::abs(L[i] - ref.pixels[i].L)));
    worst = std::max(worst, double(std::abs(A[i] - ref.pixels[i].a)));
    worst = std::max(worst, double(std::abs(B[i] - ref.pixels[i].b)));
  }
  INFO("largest difference " << worst);
  CHECK(worst < 1e-3);
}
