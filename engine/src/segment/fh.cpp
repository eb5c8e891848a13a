// fh.cpp - Felzenszwalb & Huttenlocher, "Efficient Graph-Based Image
// Segmentation", IJCV 59(2), 2004.
//
// Colour: like the authors' code and OpenCV's ximgproc, the photo is
// smoothed in sRGB (composited over white, channel values 0..255) and an
// edge weight is the Euclidean RGB distance of the smoothed pixels, so k has
// the same meaning as there (k = 300 on 0..255 RGB).
//
// Cost: O(W*H) for smoothing and edges, an LSD radix sort of the edges on
// their exact float weights (stable, so ties keep raster order), and near-linear union-find.
// fh-graph chooses the paper's 8-connected grid (default) or the 4-connected one of OpenCV's
// ximgproc (which gives more regions for the same k). Memory: 16 bytes per edge (up to 4 edges per
// pixel) plus 12 bytes per pixel.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "methods.h"
#include "wholetone/imgproc/blur.h"

namespace wt::detail {

namespace {

inline uint32_t floatKey(float w) {  // w >= 0: the bit pattern orders like the value
  uint32_t k;
  std::memcpy(&k, &w, sizeof k);
  return k;
}
inline float keyFloat(uint32_t k) {
  float w;
  std::memcpy(&w, &k, sizeof w);
  return w;
}

// LSD radix sort of edges packed as (weight bits << 32 | edge id) on the
// weight bits (11-bit digits, passes whose digit is constant skipped). Items
// arrive in id order and every pass is stable, so equal weights stay in id
// (raster) order: the result is the order of the full 64-bit values.
void radixSort(std::vector<uint64_t>& items, std::vector<uint64_t>& tmp) {
  const size_t n = items.size();
  tmp.resize(n);
  static const int kShift[3] = {32, 43, 54};
  static const uint32_t kMask[3] = {0x7FF, 0x7FF, 0x3FF};
  std::vector<uint32_t> hist(3 * 2048, 0);
  for (size_t i = 0; i < n; ++i) {
    const uint64_t v = items[i];
    ++hist[(v >> 32) & 0x7FF];
    ++hist[2048 + ((v >> 43) & 0x7FF)];
    ++hist[4096 + ((v >> 54) & 0x3FF)];
  }
  for (int pass = 0; pass < 3; ++pass) {
    uint32_t* h = hist.data() + 2048 * pass;
    bool trivial = false;
    for (int b = 0; b < 2048; ++b)
      if (h[b] == n) trivial = true;
    if (trivial) continue;
    uint32_t sum = 0;
    for (int b = 0; b < 2048; ++b) {
      const uint32_t c = h[b];
      h[b] = sum;
      sum += c;
    }
    const int shift = kShift[pass];
    const uint64_t m = kMask[pass];
    const uint64_t* in = items.data();
    uint64_t* out = tmp.data();
    for (size_t i = 0; i < n; ++i) {
      const uint64_t v = in[i];
      out[h[(v >> shift) & m]++] = v;
    }
    items.swap(tmp);
  }
}

struct Node {
  int32_t parent;
  int32_t size;
  float threshold;  // Int(C) + k/|C| of a root (section 3.1, eq. 4)
};

struct Forest {
  std::vector<Node> node;

  void reset(size_t n, float k) {
    node.resize(n);
    for (size_t i = 0; i < n; ++i) node[i] = {int32_t(i), 1, k};
  }
  int32_t find(int32_t i) {
    Node* p = node.data();
    while (p[i].parent != i) {
      p[i].parent = p[p[i].parent].parent;  // path halving
      i = p[i].parent;
    }
    return i;
  }
  int32_t join(int32_t a, int32_t b) {  // roots; union by size, ties to the smaller id
    Node* p = node.data();
    if (p[a].size < p[b].size || (p[a].size == p[b].size && b < a)) std::swap(a, b);
    p[b].parent = a;
    p[a].size += p[b].size;
    return a;
  }
  // Per pixel: does its component have fewer than minSize pixels now? (A
  // component that is large stays large, so edges between two large
  // components can be skipped by every later minimum-size pass.)
  void smallFlags(int minSize, std::vector<uint8_t>& small) {
    small.resize(node.size());
    for (size_t i = 0; i < node.size(); ++i)
      small[i] = node[size_t(find(int32_t(i)))].size < minSize;
  }
};

// Gaussian smoothing of interleaved RGB floats (kernel and clamped borders of
// blur.h), with a clamp-free interior loop.
void blurRgb(const float* src, float* dst, std::vector<float>& tmp, int W, int H, double sigma) {
  const std::vector<float> k = gaussianKernel(sigma);
  const int r = int(k.size() / 2);
  const size_t n3 = size_t(W) * size_t(H) * 3;
  if (r == 0) {
    std::copy(src, src + n3, dst);
    return;
  }
  tmp.resize(n3);
  for (int y = 0; y < H; ++y) {
    const float* row = src + size_t(y) * size_t(W) * 3;
    float* out = tmp.data() + size_t(y) * size_t(W) * 3;
    for (int x = 0; x < W; ++x) {
      float a0 = 0, a1 = 0, a2 = 0;
      if (x >= r && x + r < W) {
        const float* q = row + size_t(x - r) * 3;
        for (int i = 0; i <= 2 * r; ++i, q += 3) {
          a0 += k[size_t(i)] * q[0];
          a1 += k[size_t(i)] * q[1];
          a2 += k[size_t(i)] * q[2];
        }
      } else {
        for (int i = -r; i <= r; ++i) {
          const float* q = row + size_t(std::min(W - 1, std::max(0, x + i))) * 3;
          a0 += k[size_t(i + r)] * q[0];
          a1 += k[size_t(i + r)] * q[1];
          a2 += k[size_t(i + r)] * q[2];
        }
      }
      out[3 * size_t(x)] = a0;
      out[3 * size_t(x) + 1] = a1;
      out[3 * size_t(x) + 2] = a2;
    }
  }
  const size_t stride = size_t(W) * 3;
  for (int y = 0; y < H; ++y) {
    float* out = dst + size_t(y) * stride;
    std::fill(out, out + stride, 0.0f);
    for (int i = -r; i <= r; ++i) {
      const float* in = tmp.data() + size_t(std::min(H - 1, std::max(0, y + i))) * stride;
      const float w = k[size_t(i + r)];
      for (size_t j = 0; j < stride; ++j) out[j] += w * in[j];
    }
  }
}

}  // namespace

Result<LabelImage> segmentFh(const ImageRGBA8& photo, const ParamSet& params) {
  const double sigma = params.get("fh-sigma");
  const float k = float(params.get("fh-k"));
  const int minSize = params.getInt("fh-min-size");
  const int numDirs = params.getChoice("fh-graph") == "4-connected" ? 2 : 4;
  const int W = photo.width, H = photo.height;
  const size_t n = photo.size();
  if (n > (size_t(1) << 29)) return tooLarge("fh: images above 2^29 pixels are not supported");

  // Smoothing (section 4: the image is smoothed with a Gaussian of
  // deviation sigma = fh-sigma before the graph is built).
  std::vector<float> rgb, smooth(3 * n), scratch;
  compositeRgbFloat(photo, rgb);
  blurRgb(rgb.data(), smooth.data(), scratch, W, H, sigma);
  rgb = std::vector<float>();
  scratch = std::vector<float>();

  // Section 4: the 8-connected grid graph; each pixel owns its edges to the
  // right, down, down-right and up-right neighbours (fh-graph 4-connected:
  // right and down only). Edge id = pixel*4+dir.
  const ptrdiff_t off[4] = {1, W, ptrdiff_t(W) + 1, 1 - ptrdiff_t(W)};
  std::vector<uint64_t> items, tmp;
  items.reserve(size_t(numDirs) * n);
  const float* s = smooth.data();
  auto addEdge = [&](size_t p, int d) {
    const float* a = s + 3 * p;
    const float* b = s + 3 * size_t(ptrdiff_t(p) + off[d]);
    const float d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
    const uint32_t key = floatKey(std::sqrt(d0 * d0 + d1 * d1 + d2 * d2));
    items.push_back(uint64_t(key) << 32 | uint64_t(p * 4 + size_t(d)));
  };
  for (int y = 0; y < H; ++y) {
    const size_t row = size_t(y) * size_t(W);
    for (int x = 0; x < W; ++x) {
      const size_t p = row + size_t(x);
      if (x + 1 < W) addEdge(p, 0);
      if (y + 1 < H) addEdge(p, 1);
      if (numDirs == 4 && x + 1 < W) {
        if (y + 1 < H) addEdge(p, 2);
        if (y > 0) addEdge(p, 3);
      }
    }
  }
  smooth = std::vector<float>();
  // Step 0: sort E into non-decreasing edge weight.
  radixSort(items, tmp);
  tmp = std::vector<uint64_t>();

  // Steps 1-3: Kruskal-like merging with the adaptive threshold
  // D(C1,C2) merges when w <= min(Int(C1) + k/|C1|, Int(C2) + k/|C2|).
  Forest f;
  f.reset(n, k);
  const size_t E = items.size();
  auto ends = [&](uint64_t v, int32_t& p, int32_t& q) {
    const uint32_t id = uint32_t(v);
    p = int32_t(id >> 2);
    q = int32_t(ptrdiff_t(p) + off[id & 3]);
  };
  constexpr size_t kAhead = 16;  // prefetch distance (edges): node reads are random
  for (size_t e = 0; e < E; ++e) {
    if (e + kAhead < E) {
      int32_t pp, qq;
      ends(items[e + kAhead], pp, qq);
      __builtin_prefetch(&f.node[size_t(pp)]);
      __builtin_prefetch(&f.node[size_t(qq)]);
    }
    int32_t p, q;
    ends(items[e], p, q);
    int32_t a = f.find(p), b = f.find(q);
    if (a == b) continue;
    const float w = keyFloat(uint32_t(items[e] >> 32));
    if (w <= f.node[size_t(a)].threshold && w <= f.node[size_t(b)].threshold) {
      a = f.join(a, b);
      // Edges arrive in weight order, so w is the largest MST edge: Int(C).
      f.node[size_t(a)].threshold = w + k / float(f.node[size_t(a)].size);
    }
  }
  // Post-processing (as in the authors' code): merge components smaller
  // than the minimum size along the remaining edges, lightest first.
  std::vector<uint8_t> small;
  auto mergeSmall = [&](bool fourOnly) {
    f.smallFlags(minSize, small);
    for (size_t e = 0; e < E; ++e) {
      int32_t p, q;
      const uint64_t v = items[e];
      if (fourOnly && (v & 3) > 1) continue;  // diagonal edge
      ends(v, p, q);
      if (!small[size_t(p)] && !small[size_t(q)]) continue;
      const int32_t a = f.find(p), b = f.find(q);
      if (a != b && (f.node[size_t(a)].size < minSize || f.node[size_t(b)].size < minSize))
        f.join(a, b);
    }
  };
  if (minSize > 1) mergeSmall(false);

  LabelImage out;
  out.width = W;
  out.height = H;
  out.labels.resize(n);
  int32_t* lab = out.labels.data();
  for (size_t i = 0; i < n; ++i) lab[i] = f.find(int32_t(i));
  if (numDirs == 2) return out;  // 4-connected graph: components are 4-connected

  // Our contract wants 4-connected regions, but the 8-connected graph joins
  // pixels that touch only diagonally, which would leave many tiny
  // fragments after splitting. So the minimum-size rule is applied once
  // more to the 4-connected pieces, along 4-neighbour edges only, lightest
  // first: each small fragment joins its most similar 4-neighbour.
  f.reset(n, k);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t p = size_t(y) * size_t(W) + size_t(x);
      if (x + 1 < W && lab[p] == lab[p + 1]) {
        const int32_t a = f.find(int32_t(p)), b = f.find(int32_t(p + 1));
        if (a != b) f.join(a, b);
      }
      if (y + 1 < H && lab[p] == lab[p + size_t(W)]) {
        const int32_t a = f.find(int32_t(p)), b = f.find(int32_t(p + size_t(W)));
        if (a != b) f.join(a, b);
      }
    }
  if (minSize > 1) mergeSmall(true);
  for (size_t i = 0; i < n; ++i) lab[i] = f.find(int32_t(i));  // dense ids: segment()
  return out;
}

}  // namespace wt::detail
