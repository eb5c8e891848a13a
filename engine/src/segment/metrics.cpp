// metrics.cpp - segmentation metrics of metrics.h (definitions in
// the development data's REFERENCE.md).
#include "wholetone/segment/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "wholetone/core/detmath.h"
#include "wholetone/core/sort.h"

namespace wt {

namespace {

std::string sizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

Status checkSeg(const LabelImage& seg) {
  if (seg.width <= 0 || seg.height <= 0) return invalidArgument("metrics: empty segmentation");
  if (seg.labels.size() != seg.size())
    return invalidArgument("metrics: segmentation has " + std::to_string(seg.labels.size()) +
                           " labels for " + sizeText(seg.width, seg.height) + " pixels");
  for (int32_t v : seg.labels)
    if (v < 0 || v >= seg.numRegions)
      return invalidArgument("metrics: segmentation label " + std::to_string(v) + " outside 0.." +
                             std::to_string(seg.numRegions - 1));
  return Status::ok();
}

Status checkGt(const LabelImage& seg, const IntImage& gt) {
  if (gt.width != seg.width || gt.height != seg.height ||
      gt.values.size() != size_t(gt.width) * size_t(gt.height))
    return invalidArgument("metrics: ground truth is " + sizeText(gt.width, gt.height) +
                           " but the segmentation is " + sizeText(seg.width, seg.height));
  return Status::ok();
}

// Overlap counts |S ∩ G| for every (S, G) pair that occurs, grouped by S.
struct Overlap {
  int32_t s;
  int32_t g;
  int64_t count;
};
std::vector<Overlap> overlaps(const LabelImage& seg, const IntImage& gt) {
  const size_t n = seg.size();
  // Dense ground-truth ids (arbitrary integers) in order of value: a table
  // when the values span a small range, else binary search.
  int32_t lo = gt.values[0], hi = gt.values[0];
  for (int32_t v : gt.values) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  std::vector<uint32_t> g(n);
  uint64_t G = 0;
  if (int64_t(hi) - lo < (int64_t(1) << 20)) {
    std::vector<int32_t> id(size_t(int64_t(hi) - lo + 1), -1);
    for (int32_t v : gt.values) id[size_t(int64_t(v) - lo)] = 0;
    for (int32_t& x : id)
      if (x == 0) x = int32_t(G++);
    for (size_t i = 0; i < n; ++i) g[i] = uint32_t(id[size_t(int64_t(gt.values[i]) - lo)]);
  } else {
    std::vector<int32_t> ids(gt.values);
    stableSort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    G = ids.size();
    for (size_t i = 0; i < n; ++i)
      g[i] = uint32_t(std::lower_bound(ids.begin(), ids.end(), gt.values[i]) - ids.begin());
  }
  std::vector<Overlap> out;
  const uint64_t cells = uint64_t(seg.numRegions) * G;
  if (cells <= 4 * uint64_t(n) + 4096) {
    // Dense contingency table.
    std::vector<int32_t> count(size_t(cells), 0);
    for (size_t i = 0; i < n; ++i) ++count[size_t(uint64_t(seg.labels[i]) * G + g[i])];
    for (size_t c = 0; c < count.size(); ++c)
      if (count[c]) out.push_back({int32_t(c / G), int32_t(c % G), int64_t(count[c])});
    return out;
  }
  std::vector<uint64_t> keys(n);
  for (size_t i = 0; i < n; ++i) keys[i] = uint64_t(seg.labels[i]) * G + g[i];
  stableSort(keys.begin(), keys.end());
  for (size_t i = 0; i < keys.size();) {
    size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    out.push_back({int32_t(keys[i] / G), int32_t(keys[i] % G), int64_t(j - i)});
    i = j;
  }
  return out;
}

// UE and ASA from one overlap table.
void ueAsa(const LabelImage& seg, const std::vector<Overlap>& ov, double& ue, double& asa) {
  std::vector<int64_t> area(size_t(seg.numRegions), 0), best(size_t(seg.numRegions), 0);
  for (const Overlap& o : ov) {
    area[size_t(o.s)] += o.count;
    best[size_t(o.s)] = std::max(best[size_t(o.s)], o.count);
  }
  int64_t err = 0, hit = 0;
  for (const Overlap& o : ov) err += std::min(o.count, area[size_t(o.s)] - o.count);
  for (int64_t b : best) hit += b;
  ue = double(err) / double(seg.size());
  asa = double(hit) / double(seg.size());
}

}  // namespace

std::vector<uint8_t> boundaryMap(const int32_t* lab, int W, int H) {
  std::vector<uint8_t> b(size_t(W) * size_t(H), 0);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = size_t(y) * size_t(W) + size_t(x);
      if ((x + 1 < W && lab[i + 1] != lab[i]) || (y + 1 < H && lab[i + size_t(W)] != lab[i]))
        b[i] = 1;
    }
  return b;
}

Result<double> boundaryRecall(const LabelImage& seg, const IntImage& gt, double r) {
  WT_RETURN_IF_ERROR(checkSeg(seg));
  WT_RETURN_IF_ERROR(checkGt(seg, gt));
  if (!(r >= 0) || r > 1000)
    return invalidArgument("metrics: boundary tolerance r must be in [0, 1000]");
  const int W = seg.width, H = seg.height;
  const std::vector<uint8_t> sb = boundaryMap(seg.labels.data(), W, H);
  const std::vector<uint8_t> gb = boundaryMap(gt.values.data(), W, H);
  // Disk offsets with dx^2 + dy^2 <= r^2, nearest first (early exit).
  const int R = int(std::floor(r));
  std::vector<std::pair<int, int>> disk;
  for (int dy = -R; dy <= R; ++dy)
    for (int dx = -R; dx <= R; ++dx)
      if (double(dx) * dx + double(dy) * dy <= r * r) disk.push_back({dx, dy});
  stableSort(disk.begin(), disk.end(), [](const auto& a, const auto& b) {
    return a.first * a.first + a.second * a.second < b.first * b.first + b.second * b.second;
  });
  int64_t total = 0, hit = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (!gb[size_t(y) * size_t(W) + size_t(x)]) continue;
      ++total;
      for (const auto& d : disk) {
        const int xx = x + d.first, yy = y + d.second;
        if (xx < 0 || yy < 0 || xx >= W || yy >= H) continue;
        if (sb[size_t(yy) * size_t(W) + size_t(xx)]) {
          ++hit;
          break;
        }
      }
    }
  return total == 0 ? 1.0 : double(hit) / double(total);
}

Result<double> undersegmentationError(const LabelImage& seg, const IntImage& gt) {
  WT_RETURN_IF_ERROR(checkSeg(seg));
  WT_RETURN_IF_ERROR(checkGt(seg, gt));
  double ue, asa;
  ueAsa(seg, overlaps(seg, gt), ue, asa);
  return ue;
}

Result<double> achievableSegmentationAccuracy(const LabelImage& seg, const IntImage& gt) {
  WT_RETURN_IF_ERROR(checkSeg(seg));
  WT_RETURN_IF_ERROR(checkGt(seg, gt));
  double ue, asa;
  ueAsa(seg, overlaps(seg, gt), ue, asa);
  return asa;
}

Result<double> explainedVariation(const LabelImage& seg, const ImageRGBA8& photo) {
  WT_RETURN_IF_ERROR(checkSeg(seg));
  if (photo.width != seg.width || photo.height != seg.height ||
      photo.pixels.size() != photo.size() * 4)
    return invalidArgument("metrics: photo is " + sizeText(photo.width, photo.height) +
                           " but the segmentation is " + sizeText(seg.width, seg.height));
  const size_t n = seg.size();
  std::vector<double> sum(size_t(seg.numRegions) * 3, 0.0);
  std::vector<int64_t> area(size_t(seg.numRegions), 0);
  double mean[3] = {0, 0, 0};
  auto channel = [&](size_t i, int c) {
    const uint8_t* p = &photo.pixels[4 * i];
    return (double(p[c]) * p[3] + 255.0 * (255 - p[3])) / 255.0;
  };
  for (size_t i = 0; i < n; ++i) {
    const size_t s = size_t(seg.labels[i]);
    ++area[s];
    for (int c = 0; c < 3; ++c) {
      const double v = channel(i, c);
      sum[3 * s + size_t(c)] += v;
      mean[c] += v;
    }
  }
  for (double& m : mean) m /= double(n);
  double total = 0, between = 0;
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const double d = channel(i, c) - mean[c];
      total += d * d;
    }
  for (size_t s = 0; s < area.size(); ++s) {
    if (area[s] == 0) continue;
    for (int c = 0; c < 3; ++c) {
      const double d = sum[3 * s + size_t(c)] / double(area[s]) - mean[c];
      between += double(area[s]) * d * d;
    }
  }
  return total <= 0 ? 1.0 : between / total;
}

Result<double> compactness(const LabelImage& seg) {
  WT_RETURN_IF_ERROR(checkSeg(seg));
  const int W = seg.width, H = seg.height;
  std::vector<int64_t> area(size_t(seg.numRegions), 0), perim(size_t(seg.numRegions), 0);
  const int32_t* lab = seg.labels.data();
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = size_t(y) * size_t(W) + size_t(x);
      const size_t s = size_t(lab[i]);
      ++area[s];
      // Each pixel side on the image border or between two regions counts.
      if (x == 0 || lab[i - 1] != lab[i]) ++perim[s];
      if (x + 1 == W || lab[i + 1] != lab[i]) ++perim[s];
      if (y == 0 || lab[i - size_t(W)] != lab[i]) ++perim[s];
      if (y + 1 == H || lab[i + size_t(W)] != lab[i]) ++perim[s];
    }
  double co = 0;
  for (size_t s = 0; s < area.size(); ++s) {
    if (area[s] == 0) continue;
    const double p = double(perim[s]);
    co += double(area[s]) * (4.0 * det::kPi * double(area[s]) / (p * p));
  }
  return co / double(seg.size());
}

Result<SegmentationMetrics> evaluateSegmentation(const LabelImage& seg, const ImageRGBA8* photo,
                                                 const std::vector<IntImage>& gts, double r) {
  WT_RETURN_IF_ERROR(checkSeg(seg));
  SegmentationMetrics m;
  m.numRegions = seg.numRegions;
  m.numGroundTruths = int(gts.size());
  for (size_t i = 0; i < gts.size(); ++i) {
    auto br = boundaryRecall(seg, gts[i], r);
    if (!br)
      return Status(br.status().code(),
                    br.status().message() + " (ground truth " + std::to_string(i + 1) + ")");
    double ue, asa;
    ueAsa(seg, overlaps(seg, gts[i]), ue, asa);
    m.boundaryRecall += br.value();
    m.undersegmentationError += ue;
    m.achievableSegmentationAccuracy += asa;
  }
  if (!gts.empty()) {
    m.boundaryRecall /= double(gts.size());
    m.undersegmentationError /= double(gts.size());
    m.achievableSegmentationAccuracy /= double(gts.size());
  }
  if (photo) {
    auto ev = explainedVariation(seg, *photo);
    if (!ev) return ev.status();
    m.explainedVariation = ev.value();
  }
  auto co = compactness(seg);
  if (!co) return co.status();
  m.compactness = co.value();
  return m;
}

}  // namespace wt
