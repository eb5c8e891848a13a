// seg_eval_support.h - test-side helpers for the mean shift and QuickShift
// tests: BSDS ground-truth loading and scoring with the shared metrics
// (metrics.h, the definitions of ../shared/data/REFERENCE.md), synthetic
// images, and the label-image invariants (dense ids, 4-connected regions).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "test_support.h"
#include "wholetone/core/image_io.h"
#include "wholetone/imgproc/resize.h"
#include "wholetone/segment/metrics.h"

namespace wt::test {

// Ground-truth label maps bsds_ID_gt1.png, gt2, ... that exist in dir.
inline std::vector<IntImage> loadGroundTruth(const std::string& dir, const std::string& id) {
  std::vector<IntImage> out;
  for (int k = 1; k <= 20; ++k) {
    auto bytes = readFileBytes(dir + "/bsds_" + id + "_gt" + std::to_string(k) + ".png");
    if (!bytes.isOk()) break;
    auto img = decodeIntImage(bytes.value().data(), bytes.value().size());
    REQUIRE(img.isOk());
    out.push_back(img.take());
  }
  return out;
}

struct PhotoScore {
  int regions = 0;
  double br = 0, ue = 0, asa = 0, ms = 0;
};

// Runs seg(photo) on bsds_ID.jpg and scores it against all annotators.
template <typename Seg>
PhotoScore scoreBsds(const std::string& dir, const std::string& id, Seg seg) {
  auto img = loadImageFile(dir + "/bsds_" + id + ".jpg");
  REQUIRE(img.isOk());
  const auto t0 = std::chrono::steady_clock::now();
  Result<LabelImage> r = seg(img.value());
  const auto t1 = std::chrono::steady_clock::now();
  REQUIRE(r.isOk());
  auto gts = loadGroundTruth(dir, id);
  REQUIRE(!gts.empty());
  auto m = evaluateSegmentation(r.value(), nullptr, gts, 2.0);
  REQUIRE(m.isOk());
  PhotoScore s;
  s.regions = r.value().numRegions;
  s.br = m.value().boundaryRecall;
  s.ue = m.value().undersegmentationError;
  s.asa = m.value().achievableSegmentationAccuracy;
  s.ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  return s;
}

// Boundary recall of label image `found` against label image `truth` (r = 2).
inline double boundaryAgreement(const LabelImage& truth, const LabelImage& found) {
  IntImage gt;
  gt.width = truth.width;
  gt.height = truth.height;
  gt.values = truth.labels;
  auto br = boundaryRecall(found, gt, 2.0);
  REQUIRE(br.isOk());
  return br.value();
}

inline ImageRGBA8 resized(const ImageRGBA8& src, int w, int h) {
  auto r = resizeArea(src, w, h);
  REQUIRE(r.isOk());
  return r.take();
}

// Dense ids 0..N-1, all used, and every region one 4-connected component.
inline bool denseAndConnected(const LabelImage& li) {
  const int w = li.width, h = li.height;
  if (li.labels.size() != size_t(w) * size_t(h) || li.numRegions <= 0) return false;
  std::vector<int64_t> seen(size_t(li.numRegions), 0);
  for (auto l : li.labels) {
    if (l < 0 || l >= li.numRegions) return false;
    ++seen[size_t(l)];
  }
  for (auto s : seen)
    if (s == 0) return false;
  std::vector<uint8_t> done(li.labels.size(), 0);
  std::vector<size_t> stack;
  int comps = 0;
  for (size_t s = 0; s < li.labels.size(); ++s) {
    if (done[s]) continue;
    ++comps;
    done[s] = 1;
    stack.assign(1, s);
    while (!stack.empty()) {
      const size_t p = stack.back();
      stack.pop_back();
      const int x = int(p % size_t(w)), y = int(p / size_t(w));
      const size_t nb[4] = {x + 1 < w ? p + 1 : p, x > 0 ? p - 1 : p, y + 1 < h ? p + size_t(w) : p,
                            y > 0 ? p - size_t(w) : p};
      for (size_t q : nb)
        if (!done[q] && li.labels[q] == li.labels[p]) {
          done[q] = 1;
          stack.push_back(q);
        }
    }
  }
  return comps == li.numRegions;
}

inline ImageRGBA8 flatImage(int w, int h, uint8_t r, uint8_t g, uint8_t b, uint8_t a = 255) {
  ImageRGBA8 img;
  img.width = w;
  img.height = h;
  img.pixels.resize(size_t(w) * size_t(h) * 4);
  for (size_t i = 0; i < img.size(); ++i) {
    img.pixels[4 * i] = r;
    img.pixels[4 * i + 1] = g;
    img.pixels[4 * i + 2] = b;
    img.pixels[4 * i + 3] = a;
  }
  return img;
}

}  // namespace wt::test
