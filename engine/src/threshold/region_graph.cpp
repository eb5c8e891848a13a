// region_graph.cpp - the region adjacency graph (Xu & Kaplan 2008, section 2)
// and the split of regions along high-level feature boundaries.
#include "wholetone/threshold/region_graph.h"

#include <algorithm>
#include <string>

#include "wholetone/core/sort.h"

namespace wt {

namespace {

std::string sizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// Dense ids for arbitrary integer feature values, in raster order of first
// appearance; negative values (no feature) map to -1 and are not counted.
// O(WH log F) time, O(F) memory beyond the output.
std::vector<int32_t> denseFeatures(const IntImage& f, int& numFeatures) {
  std::vector<int32_t> uniq(f.values.begin(), f.values.end());
  stableSort(uniq.begin(), uniq.end());
  uniq.erase(std::unique(uniq.begin(), uniq.end()), uniq.end());
  std::vector<int32_t> order(uniq.size(), -1);
  std::vector<int32_t> out(f.values.size());
  int next = 0;
  for (size_t p = 0; p < f.values.size(); ++p) {
    if (f.values[p] < 0) {
      out[p] = -1;
      continue;
    }
    size_t k = size_t(std::lower_bound(uniq.begin(), uniq.end(), f.values[p]) - uniq.begin());
    if (order[k] < 0) order[k] = next++;
    out[p] = order[k];
  }
  numFeatures = next;
  return out;
}

// Open-addressing map (a,b) -> edge index; O(E) memory, grows by doubling.
class PairTable {
 public:
  explicit PairTable(size_t expected) {
    size_t cap = 64;
    while (cap < expected * 2) cap <<= 1;
    keys_.assign(cap, kEmpty);
    vals_.assign(cap, 0);
  }
  // Returns the slot value for key, inserting `fresh` when absent.
  int findOrInsert(uint64_t key, int fresh, bool& inserted) {
    if ((count_ + 1) * 2 > keys_.size()) grow();
    size_t mask = keys_.size() - 1;
    size_t h = size_t((key * 0x9E3779B97F4A7C15ULL) >> 17) & mask;
    while (true) {
      if (keys_[h] == kEmpty) {
        keys_[h] = key;
        vals_[h] = fresh;
        ++count_;
        inserted = true;
        return fresh;
      }
      if (keys_[h] == key) {
        inserted = false;
        return vals_[h];
      }
      h = (h + 1) & mask;
    }
  }

 private:
  static constexpr uint64_t kEmpty = ~uint64_t(0);
  void grow() {
    std::vector<uint64_t> oldK;
    std::vector<int> oldV;
    oldK.swap(keys_);
    oldV.swap(vals_);
    keys_.assign(oldK.size() * 2, kEmpty);
    vals_.assign(oldK.size() * 2, 0);
    count_ = 0;
    bool ins;
    for (size_t i = 0; i < oldK.size(); ++i)
      if (oldK[i] != kEmpty) findOrInsert(oldK[i], oldV[i], ins);
  }
  std::vector<uint64_t> keys_;
  std::vector<int> vals_;
  size_t count_ = 0;
};

}  // namespace

// ---- Section 2: "we simply divide any segmentation regions that cross
// feature boundaries" -------------------------------------------------------
Result<LabelImage> splitByFeatures(const LabelImage& labels, const IntImage& features) {
  const int w = labels.width, h = labels.height;
  if (w <= 0 || h <= 0 || labels.labels.size() != labels.size())
    return invalidArgument("splitByFeatures: label image is empty or malformed");
  if (features.width != w || features.height != h ||
      features.values.size() != size_t(w) * size_t(h))
    return invalidArgument("feature map is " + sizeText(features.width, features.height) +
                           " but the label image is " + sizeText(w, h));
  for (size_t p = 0; p < labels.labels.size(); ++p) {
    int32_t l = labels.labels[p];
    if (l < 0 || l >= labels.numRegions)
      return invalidArgument("label image: id " + std::to_string(l) + " at pixel (" +
                             std::to_string(p % size_t(w)) + ", " + std::to_string(p / size_t(w)) +
                             ") is outside 0.." + std::to_string(labels.numRegions - 1));
  }
  // 4-connected components of equal (label, feature value): union-find over
  // pixels, then dense ids in raster order of each component's first pixel.
  const size_t n = labels.size();
  std::vector<int32_t> parent(n);
  for (size_t p = 0; p < n; ++p) parent[p] = int32_t(p);
  auto find = [&](int32_t x) {
    while (parent[size_t(x)] != x) {
      parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
      x = parent[size_t(x)];
    }
    return x;
  };
  auto unite = [&](int32_t a, int32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b)
      parent[size_t(b)] = a;
    else
      parent[size_t(a)] = b;
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      size_t p = size_t(y) * size_t(w) + size_t(x);
      if (x + 1 < w && labels.labels[p] == labels.labels[p + 1] &&
          features.values[p] == features.values[p + 1])
        unite(int32_t(p), int32_t(p + 1));
      if (y + 1 < h && labels.labels[p] == labels.labels[p + size_t(w)] &&
          features.values[p] == features.values[p + size_t(w)])
        unite(int32_t(p), int32_t(p + size_t(w)));
    }
  }
  LabelImage out;
  out.width = w;
  out.height = h;
  out.labels.resize(n);
  int next = 0;
  for (size_t p = 0; p < n; ++p) {
    int32_t r = find(int32_t(p));
    if (size_t(r) == p) {
      out.labels[p] = next++;
    } else {
      out.labels[p] = out.labels[size_t(r)];  // r < p: already labelled
    }
  }
  out.numRegions = next;
  return out;
}

// ---- Section 2: vertices (A_i, c_i) and edges (l_ij) ------------------------
Result<RegionGraph> buildRegionGraph(const LabelImage& labels, const ImageRGBA8& photo,
                                     const IntImage* features) {
  const int w = labels.width, h = labels.height;
  if (w <= 0 || h <= 0) return invalidArgument("label image is empty (" + sizeText(w, h) + ")");
  if (labels.labels.size() != labels.size())
    return invalidArgument("label image holds " + std::to_string(labels.labels.size()) +
                           " ids for " + sizeText(w, h) + " pixels");
  if (photo.width != w || photo.height != h || photo.pixels.size() != photo.size() * 4)
    return invalidArgument("photo is " + sizeText(photo.width, photo.height) +
                           " but the label image is " + sizeText(w, h));
  if (labels.numRegions <= 0) return invalidArgument("label image has no regions");
  if (features && (features->width != w || features->height != h ||
                   features->values.size() != size_t(w) * size_t(h)))
    return invalidArgument("feature map is " + sizeText(features->width, features->height) +
                           " but the photo is " + sizeText(w, h));

  const int n = labels.numRegions;
  const size_t np = labels.size();
  RegionGraph g;
  g.width = w;
  g.height = h;
  g.numRegions = n;
  g.area.assign(size_t(n), 0);
  g.lab.assign(size_t(n), Lab{});
  g.rgb.assign(size_t(n), Rgb8{});
  g.bbox.assign(size_t(n), BBox{w, h, 0, 0});
  g.feature.assign(size_t(n), -1);

  for (size_t p = 0; p < np; ++p) {
    int32_t l = labels.labels[p];
    if (l < 0 || l >= n)
      return invalidArgument("label image: id " + std::to_string(l) + " at pixel (" +
                             std::to_string(p % size_t(w)) + ", " + std::to_string(p / size_t(w)) +
                             ") is outside 0.." + std::to_string(n - 1));
  }

  // Mean colour: CIELAB averaged over the pixels (alpha composited over white,
  // as color.h's toLab does), and the mean sRGB for display.
  LabCache toLab;  // per pixel, as toLab(photo) would give, without the image
  std::vector<double> sum(size_t(n) * 6, 0.0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      size_t p = size_t(y) * size_t(w) + size_t(x);
      size_t r = size_t(labels.labels[p]);
      g.area[r]++;
      BBox& bb = g.bbox[r];
      bb.x0 = std::min(bb.x0, x);
      bb.y0 = std::min(bb.y0, y);
      bb.x1 = std::max(bb.x1, x + 1);
      bb.y1 = std::max(bb.y1, y + 1);
      const Lab c = toLab(&photo.pixels[p * 4]);
      double* s = &sum[r * 6];
      s[0] += c.L;
      s[1] += c.a;
      s[2] += c.b;
      const uint8_t* px = &photo.pixels[p * 4];
      double al = px[3] / 255.0;
      s[3] += px[0] * al + 255.0 * (1 - al);
      s[4] += px[1] * al + 255.0 * (1 - al);
      s[5] += px[2] * al + 255.0 * (1 - al);
    }
  }
  for (int r = 0; r < n; ++r) {
    if (g.area[size_t(r)] == 0)
      return invalidArgument("label image: region id " + std::to_string(r) +
                             " has no pixels (ids must be dense 0.." + std::to_string(n - 1) + ")");
    double inv = 1.0 / double(g.area[size_t(r)]);
    const double* s = &sum[size_t(r) * 6];
    g.lab[size_t(r)] = Lab{float(s[0] * inv), float(s[1] * inv), float(s[2] * inv)};
    auto q = [](double v) { return uint8_t(std::min(255.0, std::max(0.0, v + 0.5))); };
    g.rgb[size_t(r)] = Rgb8{q(s[3] * inv), q(s[4] * inv), q(s[5] * inv)};
  }
  sum = std::vector<double>{};

  // Features: each region must lie inside one feature.
  if (features) {
    int nf = 0;
    std::vector<int32_t> dense = denseFeatures(*features, nf);
    g.numFeatures = nf;
    std::vector<uint8_t> seen(size_t(n), 0);
    for (size_t p = 0; p < np; ++p) {
      size_t r = size_t(labels.labels[p]);
      if (!seen[r]) {
        seen[r] = 1;
        g.feature[r] = dense[p];
      } else if (g.feature[r] != dense[p]) {
        return invalidArgument("region " + std::to_string(r) + " crosses a feature boundary at (" +
                               std::to_string(p % size_t(w)) + ", " +
                               std::to_string(p / size_t(w)) +
                               "): split the labels with splitByFeatures first");
      }
    }
  }

  // Edges: l_ab counts horizontally or vertically adjacent pixel pairs with
  // labels a != b. Consecutive pixels usually repeat the same pair: cache it.
  PairTable table(size_t(n) * 3);
  std::vector<RegionEdge> edges;
  edges.reserve(size_t(n) * 3);
  uint64_t lastKey = ~uint64_t(0);
  int lastIdx = -1;
  auto count = [&](int32_t a, int32_t b) {
    if (a > b) std::swap(a, b);
    uint64_t key = (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
    if (key != lastKey) {
      bool inserted;
      lastIdx = table.findOrInsert(key, int(edges.size()), inserted);
      if (inserted) {
        RegionEdge e;
        e.a = a;
        e.b = b;
        edges.push_back(e);
      }
      lastKey = key;
    }
    edges[size_t(lastIdx)].length++;
  };
  for (int y = 0; y < h; ++y) {
    const int32_t* row = &labels.labels[size_t(y) * size_t(w)];
    for (int x = 0; x + 1 < w; ++x)
      if (row[x] != row[x + 1]) count(row[x], row[x + 1]);
    if (y + 1 < h) {
      const int32_t* below = row + w;
      for (int x = 0; x < w; ++x)
        if (row[x] != below[x]) count(row[x], below[x]);
    }
  }
  // A total order: one edge per region pair.
  stableSort(edges.begin(), edges.end(), [](const RegionEdge& u, const RegionEdge& v) {
    return u.a != v.a ? u.a < v.a : u.b < v.b;
  });
  for (auto& e : edges) {
    e.d = colourDistance(g.lab[size_t(e.a)], g.lab[size_t(e.b)]);
    e.crossesFeature = g.feature[size_t(e.a)] != g.feature[size_t(e.b)];
  }
  g.edges = std::move(edges);

  // CSR adjacency; each vertex's neighbours in increasing id order.
  g.adjOffset.assign(size_t(n) + 1, 0);
  for (const auto& e : g.edges) {
    g.adjOffset[size_t(e.a) + 1]++;
    g.adjOffset[size_t(e.b) + 1]++;
  }
  for (int i = 0; i < n; ++i) g.adjOffset[size_t(i) + 1] += g.adjOffset[size_t(i)];
  g.adjNeighbour.assign(g.edges.size() * 2, 0);
  g.adjEdge.assign(g.edges.size() * 2, 0);
  std::vector<int> fill(g.adjOffset.begin(), g.adjOffset.end() - 1);
  // Edges sorted by (a, b): for vertex v, neighbours u < v come from edges
  // (u, v) visited in order of u, then neighbours u > v from edges (v, u).
  // Two passes keep each list sorted.
  for (size_t k = 0; k < g.edges.size(); ++k) {
    const auto& e = g.edges[k];
    // e.a is the smaller id: as a neighbour of e.b it precedes larger ones.
    size_t s = size_t(fill[size_t(e.b)]++);
    g.adjNeighbour[s] = e.a;
    g.adjEdge[s] = int(k);
  }
  for (size_t k = 0; k < g.edges.size(); ++k) {
    const auto& e = g.edges[k];
    size_t s = size_t(fill[size_t(e.a)]++);
    g.adjNeighbour[s] = e.b;
    g.adjEdge[s] = int(k);
  }
  return g;
}

}  // namespace wt
