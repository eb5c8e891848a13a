// region_growth.cpp - GI 2020 "Image Abstraction through Overlapping Region
// Growth": seed placement (3.1), growth (3.2, Algorithm 1), ownership and
// flattening (3.3), modal-colour rendering (3.3). See region_growth.h for the
// contracts; section 4 styles live in region_styles.cpp and the driver in
// region_abstraction.cpp.
#include "wholetone/region_growth.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <new>
#if WT_HAVE_THREADS
#include <atomic>
#include <system_error>
#include <thread>
#endif

#include "wholetone/blur.h"

namespace wt {

namespace {

// Composite RGBA over white exactly as color.cpp's toLab does.
inline Rgb8 pixelOverWhite(const uint8_t* p) {
  if (p[3] == 255) return {p[0], p[1], p[2]};
  auto mix = [&](uint8_t c) { return uint8_t((int(c) * p[3] + 255 * (255 - p[3]) + 127) / 255); };
  return {mix(p[0]), mix(p[1]), mix(p[2])};
}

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
  std::sort(out.seeds.begin(), out.seeds.end(), [W](const Seed& a, const Seed& b) {
    if (a.residual != b.residual) return a.residual < b.residual;
    return int64_t(a.y) * W + a.x < int64_t(b.y) * W + b.x;
  });
  if (detailOut) *detailOut = std::move(detail);
  return out;
}

// ============================================================================
// 3.2 Growth mechanism (Algorithm 1)
// ============================================================================

namespace {

// Per-pixel scratch shared by all regions; `stamp` = region id + 1 marks the
// records that belong to the region being grown, so nothing is ever cleared.
// The pixel's colour is copied in, so relaxing a neighbour touches one record.
struct GrowNode {
  float L, a, b;
  float cost;
  int32_t parent;
  int32_t stamp;
  uint8_t depth;   // hops from the seed, saturated at h
  uint8_t border;  // 1 on the image's outer ring (neighbours need bounds checks)
  uint8_t pad[6];
};
static_assert(sizeof(GrowNode) == 32, "GrowNode is one 32-byte record");

// Monotone priority queue (radix heap, Ahuja et al. 1990) over the bit
// patterns of non-negative float costs, which order like the values. Dijkstra
// never pushes a key below the last one popped, so a key lives in the bucket
// given by the highest bit in which it differs from that last key; a pop
// refills bucket 0 by redistributing the first non-empty bucket around its
// minimum. Equal keys come out last-in first-out: deterministic, and any order
// among equal costs is a valid best-first order.
class RadixHeap {
 public:
  // An item is (key << 32 | value), built in a register (two 32-bit stores
  // read back as one 64-bit load would stall store forwarding).
  void clear() {
    for (auto& b : b_) b.clear();
    last_ = 0;
    size_ = 0;
    nonEmpty_ = 0;
  }
  bool empty() const { return size_ == 0; }
  // The item the next pop returns when no push comes first, or nullptr when
  // that needs a redistribution (used only for prefetching).
  const uint64_t* peekCheap() const { return b_[0].empty() ? nullptr : &b_[0].back(); }
  void push(uint32_t key, int32_t value) {
    const int b = bucket(key);
    b_[b].push_back((uint64_t(key) << 32) | uint32_t(value));
    nonEmpty_ |= uint64_t(1) << b;
    ++size_;
  }
  uint64_t pop() {
    if (b_[0].empty()) {
      // First non-empty bucket from the occupancy mask (bit 0 is clear).
      const int i = __builtin_ctzll(nonEmpty_);
      std::vector<uint64_t>& src = b_[i];
      uint64_t m = src[0];
      for (uint64_t it : src) m = std::min(m, it);
      last_ = uint32_t(m >> 32);
      for (uint64_t it : src) {
        const int b = bucket(uint32_t(it >> 32));
        b_[b].push_back(it);
        nonEmpty_ |= uint64_t(1) << b;
      }
      src.clear();
      nonEmpty_ &= ~(uint64_t(1) << i);
    }
    std::vector<uint64_t>& b0 = b_[0];
    uint64_t it = b0.back();
    b0.pop_back();
    if (b0.empty()) nonEmpty_ &= ~uint64_t(1);
    --size_;
    return it;
  }

 private:
  int bucket(uint32_t key) const { return key == last_ ? 0 : 32 - __builtin_clz(key ^ last_); }
  std::vector<uint64_t> b_[33];
  uint32_t last_ = 0;
  size_t size_ = 0;
  uint64_t nonEmpty_ = 0;  // bit b set when bucket b holds items
};

inline uint32_t floatBits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
inline float bitsFloat(uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

}  // namespace

namespace {

Status checkGrowthInput(const LabImage& lab, const std::vector<Seed>& seeds,
                        const GrowthParams& gp) {
  if (lab.width <= 0 || lab.height <= 0 || lab.pixels.size() != lab.size())
    return invalidArgument("growRegions: image has no pixels");
  if (gp.hops < 1 || gp.hops > 255) return invalidArgument("hops must be in [1, 255]");
  if (!(gp.k > 0) || !std::isfinite(gp.k)) return invalidArgument("growth-k must be > 0");
  if (gp.budget < 0) return invalidArgument("growth-budget must be >= 0 (0: unlimited)");
  const int W = lab.width, H = lab.height;
  const size_t N = lab.size();
  if (N > size_t(std::numeric_limits<int32_t>::max() / 2))
    return tooLarge("growRegions: image too large");
  for (size_t i = 0; i < seeds.size(); ++i)
    if (seeds[i].x < 0 || seeds[i].x >= W || seeds[i].y < 0 || seeds[i].y >= H)
      return invalidArgument("growRegions: seed " + std::to_string(i) + " lies outside the image");
  return Status::ok();
}

// The straightforward implementation of Algorithm 1 (GrowthMode::Reference):
// one 32-byte record per pixel, an (h-1)-float ring of ancestor costs per
// pixel, every region grown to completion. Kept as the check for the fast
// path below, which must give byte-identical regions.
OverlappingRegions growRegionsReference(const LabImage& lab, const std::vector<Seed>& seeds,
                                        const GrowthParams& gp, RegionSink* sink) {
  const int W = lab.width, H = lab.height;
  const size_t N = lab.size();
  OverlappingRegions out;
  out.width = W;
  out.height = H;
  out.seeds = seeds;
  out.sizes.reserve(seeds.size());
  out.baseline.reserve(seeds.size());

  const int h = gp.hops;
  // Path costs of the last h-1 ancestors, per pixel: ring(u)[j] = cost of the
  // node j hops above u (the seed, cost 0, once the path is shorter). Then the
  // node h hops above a child of u is ring(parent(u))[h-2]: one cache line per
  // pop instead of walking h-1 parent links.
  const int R = h - 1;
  std::vector<GrowNode> node(N);
  for (size_t i = 0; i < N; ++i) {
    node[i].L = lab.pixels[i].L;
    node[i].a = lab.pixels[i].a;
    node[i].b = lab.pixels[i].b;
    node[i].stamp = 0;
    const int x = int(i % size_t(W)), y = int(i / size_t(W));
    node[i].border = (x == 0 || y == 0 || x == W - 1 || y == H - 1) ? 1 : 0;
  }
  std::vector<float> ring(N * size_t(R));
  std::vector<int32_t> members;
  members.reserve(std::min<size_t>(N, size_t(1) << 20));
  RadixHeap heap;
  const float k = float(gp.k);
  const int64_t budget = gp.budget;
  const Lab* px = lab.pixels.data();
  const int offs[8] = {-W - 1, -W, -W + 1, -1, 1, W - 1, W, W + 1};
  const int ddx[8] = {-1, 0, 1, -1, 1, -1, 0, 1};
  const int ddy[8] = {-1, -1, -1, 0, 0, 1, 1, 1};
  int64_t touched = 0, visited = 0;

  for (size_t r = 0; r < seeds.size(); ++r) {
    const int32_t stamp = int32_t(r + 1);
    const int32_t s = int32_t(size_t(seeds[r].y) * W + seeds[r].x);
    const Lab sc = px[s];
    // Algorithm 1, lines 2-4: costs are "infinite" unless stamped; seed cost 0.
    GrowNode& ns = node[size_t(s)];
    ns.cost = 0.0f;
    ns.parent = -1;
    ns.stamp = stamp;
    ns.depth = 0;
    ++touched;
    members.clear();
    heap.clear();
    heap.push(0u, s);
    bool haveT = false;
    float T = -1, Tk = 0;
    bool capped = false;
    while (!heap.empty()) {
      if (budget > 0 && int64_t(members.size()) >= budget) {
        capped = true;
        break;
      }
      // Lines 6-8: pop the cheapest pixel, C = its cost, add it to R.
      const uint64_t top = heap.pop();
      const int32_t u = int32_t(uint32_t(top));
      const float C = bitsFloat(uint32_t(top >> 32));
      members.push_back(u);
      const GrowNode& nu = node[size_t(u)];
      const int du = nu.depth;
      const int dv = du < h ? du + 1 : h;
      // A = the node h hops back along a child's path (cost(A) = costA).
      float costA;
      if (R == 0) {
        costA = C;
      } else {
        float* ru = &ring[size_t(u) * R];
        if (nu.parent < 0) {
          for (int j = 0; j < R; ++j) ru[j] = 0.0f;
          costA = 0.0f;
        } else {
          const float* rp = &ring[size_t(nu.parent) * R];
          costA = rp[R - 1];
          if (R == 9)  // the paper's h = 10: a fixed-size copy the compiler inlines
            std::memcpy(ru + 1, rp, sizeof(float) * 8);
          else
            std::memcpy(ru + 1, rp, sizeof(float) * size_t(R - 1));
          ru[0] = C;
        }
      }
      const bool border = nu.border != 0;
      const int ux = border ? u % W : 0, uy = border ? u / W : 0;
      // Lines 9-19: relax the 8 neighbours.
      for (int j = 0; j < 8; ++j) {
        if (border) {
          int nx = ux + ddx[j], ny = uy + ddy[j];
          if (nx < 0 || ny < 0 || nx >= W || ny >= H) continue;
        }
        const int32_t v = u + offs[j];
        GrowNode& nv = node[size_t(v)];
        // A stamped node already has its final (minimal) cost: weights sit on
        // nodes and pops come in cost order, so alt < v.cost cannot hold.
        if (nv.stamp == stamp) continue;
        ++touched;
        const float dL = nv.L - sc.L, da = nv.a - sc.a, db = nv.b - sc.b;
        const float alt = C + (dL * dL + da * da + db * db);  // D(s, v)^2
        nv.cost = alt;
        nv.parent = u;
        nv.stamp = stamp;
        nv.depth = uint8_t(dv);
        if (!haveT) {
          if (dv == h) {  // first node h hops from the seed: baseline T
            haveT = true;
            T = alt;
            Tk = T * k;
          } else {
            heap.push(floatBits(alt), v);
            continue;
          }
        }
        const float Wh = alt - costA;  // weight of v's most recent h edges
        const bool grow = T > 0 ? Wh < Tk : Wh <= 0.0f;
        if (grow) heap.push(floatBits(alt), v);
      }
    }
    visited += int64_t(members.size());
    out.sizes.push_back(int64_t(members.size()));
    out.baseline.push_back(T);
    out.capped.push_back(capped ? 1 : 0);
    out.hidden.push_back(0);
    out.numCapped += capped ? 1 : 0;
    if (sink) sink->onRegion(int(r), members.data(), members.size(), capped);
  }
  out.visited = visited;
  out.touched = touched;
  return out;
}

// The fast path (GrowthMode::Fast and Full): the same Algorithm 1, the same
// radix heap, keys and push order (so equal costs pop in the same order and
// the regions are identical), with the per-pixel state cut to what a
// neighbour test needs:
//  - one 16-byte record per pixel of a grid padded by a one-pixel frame: the
//    colour and a 32-bit stamp (region id + 1; 0xFFFFFFFF on the frame), so
//    `stamp >= current` rejects both "already reached by this region" and
//    "outside the image" in one compare (no border tests), and the colour of
//    a new neighbour is in the same cache line as its stamp (measured ~10 %
//    faster than a separate 16-bit stamp array; no stamp wrap either);
//  - everything else (the h-1 ancestor costs, depth, pixel index) lives in a
//    small pool of frontier slots, one per queued pixel, taken at push and
//    released at pop through a LIFO free list: the pool is as large as the
//    largest frontier, so it stays in the first-level caches.
// `hideAgainst` (optional, also fed as a sink) enables the early stop of
// regions that provably own no pixel (see growRegions in the header).
struct alignas(16) Colour4 {
  float L, a, b;
  uint32_t stamp;  // region id + 1 that reached this pixel; kFrame outside the image
};

struct SlotHead {
  int32_t q;      // padded pixel index
  int32_t orig;   // y * W + x
  int32_t depth;  // hops from the seed, saturated at h
  int32_t pad;
};

// A frontier slot is its head followed by the parent's ring of h-1 ancestor
// costs, in whole 64-byte lines: for the paper's h = 10 that is 16 + 36 bytes,
// one cache line per push and per pop.
struct alignas(64) SlotLine {
  unsigned char bytes[64];
};

OverlappingRegions growRegionsFast(const LabImage& lab, const std::vector<Seed>& seeds,
                                   const GrowthParams& gp, RegionSink* sink,
                                   const Ownership* hideAgainst) {
  const int W = lab.width, H = lab.height;
  const size_t N = lab.size();
  const int Wp = W + 2;
  const size_t Np = size_t(Wp) * size_t(H + 2);
  OverlappingRegions out;
  out.width = W;
  out.height = H;
  out.seeds = seeds;
  out.sizes.reserve(seeds.size());
  out.baseline.reserve(seeds.size());
  out.capped.reserve(seeds.size());
  out.hidden.reserve(seeds.size());

  constexpr uint32_t kFrame = 0xFFFFFFFFu;  // above every stamp: region ids are int32
  std::vector<Colour4> col(Np, Colour4{0, 0, 0, kFrame});
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t q = size_t(y + 1) * Wp + size_t(x + 1);
      const Lab& c = lab.pixels[size_t(y) * W + x];
      col[q] = Colour4{c.L, c.a, c.b, 0};
    }

  const int h = gp.hops;
  const int R = h - 1;  // ancestor costs kept per frontier slot
  const size_t lps = (sizeof(SlotHead) + sizeof(float) * size_t(R) + 63) / 64;  // lines per slot
  std::vector<SlotLine> slots;
  std::vector<int32_t> freeSlots;
  slots.reserve(4096 * lps);
  freeSlots.reserve(4096);
  auto slotBytes = [&](int32_t s) { return slots[size_t(s) * lps].bytes; };
  auto readHead = [&](int32_t s) {
    SlotHead hd;
    std::memcpy(&hd, slotBytes(s), sizeof hd);
    return hd;
  };
  auto writeHead = [&](int32_t s, const SlotHead& hd) {
    std::memcpy(slotBytes(s), &hd, sizeof hd);
  };
  auto ringOf = [&](int32_t s) { return slotBytes(s) + sizeof(SlotHead); };
  std::vector<int32_t> members;
  members.reserve(std::min<size_t>(N, size_t(1) << 20));
  RadixHeap heap;
  const float k = float(gp.k);
  const int poffs[8] = {-Wp - 1, -Wp, -Wp + 1, -1, 1, Wp - 1, Wp, Wp + 1};
  const int ooffs[8] = {-W - 1, -W, -W + 1, -1, 1, W - 1, W, W + 1};
  int64_t touched = 0, visited = 0;
  float ru[256];  // ring of the popped pixel: ru[j] = cost j hops above it
  uint32_t cur = 0;

  auto takeSlot = [&]() -> int32_t {
    if (!freeSlots.empty()) {
      const int32_t s = freeSlots.back();
      freeSlots.pop_back();
      return s;
    }
    const int32_t s = int32_t(slots.size() / lps);
    slots.resize(slots.size() + lps);
    return s;
  };

  for (size_t r = 0; r < seeds.size(); ++r) {
    ++cur;
    // Stop rule (see the header): a region whose popped count reaches the
    // largest owner size of the regions before it owns no pixel.
    int64_t stopAt = std::numeric_limits<int64_t>::max();
    int64_t hideAt = stopAt;
    if (gp.budget > 0) stopAt = gp.budget;
    if (hideAgainst) {
      hideAt = hideAgainst->largestOwnerSize();
      stopAt = std::min(stopAt, hideAt);
    }
    const int32_t so = int32_t(size_t(seeds[r].y) * W + seeds[r].x);
    const int32_t sq = int32_t(size_t(seeds[r].y + 1) * Wp + size_t(seeds[r].x + 1));
    const Colour4 sc = col[size_t(sq)];
    col[size_t(sq)].stamp = cur;
    ++touched;
    members.clear();
    heap.clear();
    freeSlots.clear();
    for (int32_t s = int32_t(slots.size() / lps) - 1; s >= 0; --s) freeSlots.push_back(s);
    {
      const int32_t s = takeSlot();
      writeHead(s, SlotHead{sq, so, 0, 0});
      heap.push(0u, s);
    }
    bool haveT = false;
    float T = -1, Tk = 0;
    bool stopped = false;
    while (!heap.empty()) {
      if (int64_t(members.size()) >= stopAt) {
        stopped = true;
        break;
      }
      // Lines 6-8: pop the cheapest pixel, C = its cost, add it to R.
      const uint64_t top = heap.pop();
      const int32_t slot = int32_t(uint32_t(top));
      const float C = bitsFloat(uint32_t(top >> 32));
      const SlotHead hu = readHead(slot);
      members.push_back(hu.orig);
      const int dv = hu.depth < h ? hu.depth + 1 : h;
      // A = the node h hops back along a child's path (cost(A) = costA); the
      // slot holds the parent's ring (cost j hops above the parent).
      float costA;
      if (R == 0) {
        costA = C;
      } else if (hu.depth == 0) {  // the seed
        for (int j = 0; j < R; ++j) ru[j] = 0.0f;
        costA = 0.0f;
      } else {
        const unsigned char* rp = ringOf(slot);
        std::memcpy(&costA, rp + sizeof(float) * size_t(R - 1), sizeof(float));
        ru[0] = C;
        if (R == 9)
          std::memcpy(ru + 1, rp, sizeof(float) * 8);
        else
          std::memcpy(ru + 1, rp, sizeof(float) * size_t(R - 1));
      }
      freeSlots.push_back(slot);
      if (const uint64_t* nx = heap.peekCheap()) {
        // Warm the colour rows of the pixel popped next (no effect on results).
        const int32_t nq = readHead(int32_t(uint32_t(*nx))).q;
        __builtin_prefetch(&col[size_t(nq - Wp)]);
        __builtin_prefetch(&col[size_t(nq)]);
        __builtin_prefetch(&col[size_t(nq + Wp)]);
      }
      // Lines 9-19: relax the 8 neighbours.
      for (int j = 0; j < 8; ++j) {
        const int32_t v = hu.q + poffs[j];
        Colour4& c = col[size_t(v)];
        if (c.stamp >= cur) continue;  // reached by this region, or the frame
        c.stamp = cur;
        ++touched;
        const float dL = c.L - sc.L, da = c.a - sc.a, db = c.b - sc.b;
        const float alt = C + (dL * dL + da * da + db * db);  // D(s, v)^2
        if (haveT || dv == h) {
          if (!haveT) {  // first node h hops from the seed: baseline T
            haveT = true;
            T = alt;
            Tk = T * k;
          }
          const float Wh = alt - costA;  // weight of v's most recent h edges
          const bool grow = T > 0 ? Wh < Tk : Wh <= 0.0f;
          if (!grow) continue;
        }
        const int32_t s = takeSlot();
        writeHead(s, SlotHead{v, hu.orig + ooffs[j], dv, 0});
        if (R == 9)
          std::memcpy(ringOf(s), ru, sizeof(float) * 9);
        else if (R > 0)
          std::memcpy(ringOf(s), ru, sizeof(float) * size_t(R));
        heap.push(floatBits(alt), s);
      }
    }
    const bool hidden = stopped && int64_t(members.size()) >= hideAt;
    const bool capped = stopped && !hidden;
    visited += int64_t(members.size());
    out.sizes.push_back(int64_t(members.size()));
    out.baseline.push_back(T);
    out.capped.push_back(capped ? 1 : 0);
    out.hidden.push_back(hidden ? 1 : 0);
    out.numCapped += capped ? 1 : 0;
    out.numHidden += hidden ? 1 : 0;
    if (sink) sink->onRegion(int(r), members.data(), members.size(), stopped);
  }
  out.visited = visited;
  out.touched = touched;
  return out;
}

}  // namespace

Result<OverlappingRegions> growRegions(const LabImage& lab, const std::vector<Seed>& seeds,
                                       const GrowthParams& gp, RegionSink* sink,
                                       const Ownership* hideAgainst) {
  WT_RETURN_IF_ERROR(checkGrowthInput(lab, seeds, gp));
  if (gp.mode == GrowthMode::Reference) return growRegionsReference(lab, seeds, gp, sink);
  return growRegionsFast(lab, seeds, gp, sink, gp.mode == GrowthMode::Fast ? hideAgainst : nullptr);
}

// ============================================================================
// 3.3 Ownership and flattening
// ============================================================================

Ownership::Ownership(int width, int height)
    : owner_(size_t(std::max(width, 0)) * size_t(std::max(height, 0)), -1),
      ownerSize_(owner_.size(), std::numeric_limits<int64_t>::max()),
      sizeCount_(owner_.size() + 2, 0),
      largest_(int64_t(owner_.size()) + 1) {
  sizeCount_[owner_.size() + 1] = int32_t(owner_.size());  // every pixel unowned
  if (owner_.empty()) largest_ = 0;
}

void Ownership::onRegion(int id, const int32_t* m, size_t n, bool capped) {
  const int64_t sz = int64_t(n) + (capped ? 1 : 0);
  const int64_t top = int64_t(owner_.size()) + 1;  // histogram bin of "unowned"
  const size_t bin = size_t(std::min(sz, top));
  for (size_t i = 0; i < n; ++i) {
    const size_t p = size_t(m[i]);
    // Strictly smaller wins: on equal sizes the lower id (seen first) stays.
    if (sz < ownerSize_[p]) {
      sizeCount_[size_t(std::min(ownerSize_[p], top))]--;
      sizeCount_[bin]++;
      ownerSize_[p] = sz;
      owner_[p] = id;
    }
  }
  while (largest_ > 0 && sizeCount_[size_t(largest_)] == 0) --largest_;
}

std::vector<int32_t> assignOwnership(const RegionCollector& regions, int width, int height) {
  Ownership own(width, height);
  for (int r = 0; r < regions.numRegions(); ++r)
    own.onRegion(r, regions.begin(r), size_t(regions.size(r)), regions.capped[size_t(r)] != 0);
  return own.owner();
}

// ============================================================================
// 3.2 + 3.3 in lanes (see growOwnedRegions in the header)
// ============================================================================

namespace {

// Regions grown so far over all lanes; reports to `fn` from the calling
// thread only, at every further 1 % and at the end.
class ProgressCounter {
 public:
  ProgressCounter(const GrowthProgress& fn, int total)
      : fn_(fn), total_(total), step_(std::max(1, (total + 99) / 100)) {
#if WT_HAVE_THREADS
    caller_ = std::this_thread::get_id();
#endif
  }
  void regionDone() {
    if (!fn_) return;
#if WT_HAVE_THREADS
    const int done = done_.fetch_add(1) + 1;
    if (std::this_thread::get_id() != caller_) return;
#else
    const int done = ++done_;
#endif
    if (done >= next_ && done < total_) {
      next_ = done + step_;
      fn_(done, total_);
    }
  }
  void finish() {
    if (fn_) fn_(total_, total_);
  }

 private:
  const GrowthProgress& fn_;
  int total_, step_;
  int next_ = 1;  // touched by the calling thread only
#if WT_HAVE_THREADS
  std::atomic<int> done_{0};
  std::thread::id caller_;
#else
  int done_ = 0;
#endif
};

// One lane: its regions' global ids are lane, lane + lanes, ...; the lane's
// Ownership and the optional extra sink see global ids.
class LaneSink : public RegionSink {
 public:
  LaneSink(int lane, int lanes, int width, int height, RegionSink* extra, ProgressCounter* progress)
      : own(width, height), lane_(lane), lanes_(lanes), extra_(extra), progress_(progress) {}
  void onRegion(int local, const int32_t* m, size_t n, bool capped) override {
    const int id = lane_ + lanes_ * local;
    own.onRegion(id, m, n, capped);
    if (extra_) extra_->onRegion(id, m, n, capped);
    progress_->regionDone();
  }
  Ownership own;

 private:
  int lane_, lanes_;
  RegionSink* extra_;
  ProgressCounter* progress_;
};

// Grows lane `lane` of `lanes` (inputs already checked).
Result<GrownLane> growLaneChecked(const LabImage& lab, const std::vector<Seed>& seeds,
                                  const GrowthParams& gp, int lane, int lanes, RegionSink* extra,
                                  ProgressCounter* progress) {
  try {
    std::vector<Seed> mine;
    for (size_t r = size_t(lane); r < seeds.size(); r += size_t(lanes)) mine.push_back(seeds[r]);
    LaneSink sink(lane, lanes, lab.width, lab.height, extra, progress);
    auto grown = growRegions(lab, mine, gp, &sink, &sink.own);
    if (!grown) return grown.status();
    GrownLane out;
    out.lane = lane;
    out.lanes = lanes;
    out.regions = grown.take();
    sink.own.release(out.owner, out.ownerSize);
    return out;
  } catch (const std::bad_alloc&) {  // never thrown across a thread
    return tooLarge("region growth ran out of memory (try fewer growth threads)");
  } catch (const std::exception& e) {
    return Status(StatusCode::Internal, std::string("region growth failed: ") + e.what());
  }
}

Status checkLanes(int lanes) {
  if (lanes < 1 || lanes > 64) return invalidArgument("growth-threads must be in [1, 64]");
  return Status::ok();
}

}  // namespace

void Ownership::release(std::vector<int32_t>& owner, std::vector<int64_t>& ownerSize) {
  owner = std::move(owner_);
  ownerSize = std::move(ownerSize_);
  *this = Ownership(0, 0);
}

Status Ownership::merge(const std::vector<int32_t>& owner, const std::vector<int64_t>& ownerSize) {
  const size_t N = owner_.size();
  if (owner.size() != N || ownerSize.size() != N)
    return invalidArgument("lane ownership map has " + std::to_string(owner.size()) +
                           " pixels, expected " + std::to_string(N));
  for (size_t p = 0; p < N; ++p)
    if (owner[p] >= 0 && ownerSize[p] < 1)
      return invalidArgument("lane ownership map has a region size below 1");
  const int64_t top = int64_t(N) + 1;
  for (size_t p = 0; p < N; ++p) {
    const int32_t id = owner[p];
    if (id < 0) continue;
    const int64_t sz = ownerSize[p];
    if (sz < ownerSize_[p] || (sz == ownerSize_[p] && id < owner_[p])) {
      sizeCount_[size_t(std::min(ownerSize_[p], top))]--;
      sizeCount_[size_t(std::min(sz, top))]++;
      ownerSize_[p] = sz;
      owner_[p] = id;
    }
  }
  while (largest_ > 0 && sizeCount_[size_t(largest_)] == 0) --largest_;
  return Status::ok();
}

Result<GrownLane> growLane(const LabImage& lab, const std::vector<Seed>& seeds,
                           const GrowthParams& gp, int lane, int lanes,
                           const GrowthProgress& progress, RegionSink* extra) {
  WT_RETURN_IF_ERROR(checkGrowthInput(lab, seeds, gp));
  WT_RETURN_IF_ERROR(checkLanes(lanes));
  if (lane < 0 || lane >= lanes)
    return invalidArgument("lane " + std::to_string(lane) + " is not in [0, " +
                           std::to_string(lanes - 1) + "]");
  const int total = int((seeds.size() + size_t(lanes) - 1 - size_t(lane)) / size_t(lanes));
  ProgressCounter counter(progress, total);
  auto r = growLaneChecked(lab, seeds, gp, lane, lanes, extra, &counter);
  if (r) counter.finish();
  return r;
}

Result<OverlappingRegions> mergeLanes(const std::vector<Seed>& seeds, int width, int height,
                                      std::vector<GrownLane>& lanes, Ownership& ownership) {
  const int L = int(lanes.size());
  WT_RETURN_IF_ERROR(checkLanes(L));
  std::vector<uint8_t> seen(size_t(L), 0);
  const size_t n = seeds.size();
  for (const GrownLane& g : lanes) {
    if (g.lanes != L || g.lane < 0 || g.lane >= L || seen[size_t(g.lane)])
      return invalidArgument("lane results must be lanes 0.." + std::to_string(L - 1) + " of " +
                             std::to_string(L) + ", each once");
    seen[size_t(g.lane)] = 1;
    const size_t mine = (n + size_t(L) - 1 - size_t(g.lane)) / size_t(L);
    const OverlappingRegions& o = g.regions;
    if (o.sizes.size() != mine || o.baseline.size() != mine || o.capped.size() != mine ||
        o.hidden.size() != mine)
      return invalidArgument("lane " + std::to_string(g.lane) + " has " +
                             std::to_string(o.sizes.size()) + " regions, expected " +
                             std::to_string(mine) + " (grown from other seeds?)");
    for (int32_t id : g.owner)
      if (id >= 0 && (size_t(id) >= n || id % L != g.lane))
        return invalidArgument("lane " + std::to_string(g.lane) + " names region " +
                               std::to_string(id) + ", which is not one of its regions");
  }
  OverlappingRegions out;
  out.width = width;
  out.height = height;
  out.seeds = seeds;
  out.sizes.assign(n, 0);
  out.baseline.assign(n, -1.0f);
  out.capped.assign(n, 0);
  out.hidden.assign(n, 0);
  for (GrownLane& g : lanes) {
    const OverlappingRegions& o = g.regions;
    for (size_t i = 0; i < o.sizes.size(); ++i) {
      const size_t r = size_t(g.lane) + size_t(L) * i;
      out.sizes[r] = o.sizes[i];
      out.baseline[r] = o.baseline[i];
      out.capped[r] = o.capped[i];
      out.hidden[r] = o.hidden[i];
    }
    out.numCapped += o.numCapped;
    out.numHidden += o.numHidden;
    out.visited += o.visited;
    out.touched += o.touched;
    WT_RETURN_IF_ERROR(ownership.merge(g.owner, g.ownerSize));
    g.owner = {};  // the lane's map is no longer needed
    g.ownerSize = {};
  }
  return out;
}

Result<OverlappingRegions> growOwnedRegions(const LabImage& lab, const std::vector<Seed>& seeds,
                                            const GrowthParams& gp, int lanes, Ownership& ownership,
                                            const LaneSinkFactory& laneSink,
                                            const GrowthProgress& progress) {
  WT_RETURN_IF_ERROR(checkGrowthInput(lab, seeds, gp));
  WT_RETURN_IF_ERROR(checkLanes(lanes));
  lanes = int(std::min<size_t>(size_t(lanes), std::max<size_t>(seeds.size(), 1)));
  ProgressCounter counter(progress, int(seeds.size()));
  if (lanes == 1) {
    RegionSink* extra = laneSink ? laneSink(0) : nullptr;
    struct Counting : RegionSink {
      ProgressCounter* c = nullptr;
      void onRegion(int, const int32_t*, size_t, bool) override { c->regionDone(); }
    } counting;
    counting.c = &counter;
    std::vector<RegionSink*> sinks = {&ownership};
    if (extra) sinks.push_back(extra);
    if (progress) sinks.push_back(&counting);
    SinkList sink(sinks);
    auto r = growRegions(lab, seeds, gp, &sink, &ownership);
    if (r) counter.finish();
    return r;
  }

  std::vector<RegionSink*> extra(size_t(lanes), nullptr);
  if (laneSink)
    for (int l = 0; l < lanes; ++l) extra[size_t(l)] = laneSink(l);
  std::vector<Result<GrownLane>> grown(size_t(lanes), Result<GrownLane>(GrownLane{}));
  auto runLane = [&](int l) {
    grown[size_t(l)] = growLaneChecked(lab, seeds, gp, l, lanes, extra[size_t(l)], &counter);
  };
#if WT_HAVE_THREADS
  {
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    const int nThreads = int(std::min<unsigned>(unsigned(lanes), hw));
    std::atomic<int> next{0};
    auto work = [&]() {
      for (int l; (l = next.fetch_add(1)) < lanes;) runLane(l);
    };
    std::vector<std::thread> pool;
    try {
      for (int t = 1; t < nThreads; ++t) pool.emplace_back(work);
    } catch (const std::system_error&) {
      // No more threads available: the ones started (and this one) take
      // every lane; the result does not depend on how many ran.
    }
    work();
    for (auto& th : pool) th.join();
  }
#else
  for (int l = 0; l < lanes; ++l) runLane(l);
#endif
  std::vector<GrownLane> done;
  for (auto& g : grown) {
    if (!g) return g.status();
    done.push_back(g.take());
  }
  auto merged = mergeLanes(seeds, lab.width, lab.height, done, ownership);
  if (merged) counter.finish();
  return merged;
}

FlatRegions flattenRegions(const std::vector<int32_t>& owner, int width, int height) {
  FlatRegions out;
  const size_t N = size_t(width) * size_t(height);
  out.labels.width = width;
  out.labels.height = height;
  out.labels.labels.assign(N, -1);
  if (owner.size() != N || N == 0) return out;
  int32_t* lab = out.labels.labels.data();
  std::vector<int32_t> stack;
  int32_t next = 0;
  for (size_t s = 0; s < N; ++s) {
    if (lab[s] >= 0) continue;
    const int32_t id = next++;
    const int32_t o = owner[s];
    out.sourceRegion.push_back(o);
    lab[s] = id;
    stack.assign(1, int32_t(s));
    while (!stack.empty()) {
      int32_t q = stack.back();
      stack.pop_back();
      int qx = q % width, qy = q / width;
      if (qx > 0 && lab[q - 1] < 0 && owner[size_t(q - 1)] == o) {
        lab[q - 1] = id;
        stack.push_back(q - 1);
      }
      if (qx + 1 < width && lab[q + 1] < 0 && owner[size_t(q + 1)] == o) {
        lab[q + 1] = id;
        stack.push_back(q + 1);
      }
      if (qy > 0 && lab[q - width] < 0 && owner[size_t(q - width)] == o) {
        lab[q - width] = id;
        stack.push_back(q - width);
      }
      if (qy + 1 < height && lab[q + width] < 0 && owner[size_t(q + width)] == o) {
        lab[q + width] = id;
        stack.push_back(q + width);
      }
    }
  }
  out.labels.numRegions = next;
  return out;
}

// ============================================================================
// 3.3 Rendering: modal colours
// ============================================================================

namespace {
constexpr int kModeBins = 4096;  // 4 bits per channel
}  // namespace

ModalColour::ModalColour() : count_(kModeBins, 0), sum_(size_t(kModeBins) * 3, 0) {
  used_.reserve(kModeBins);
}

Rgb8 ModalColour::of(const ImageRGBA8& photo, const int32_t* begin, const int32_t* end) {
  const uint8_t* P = photo.pixels.data();
  int32_t bestCount = 0, bestBin = 0;
  for (const int32_t* q = begin; q != end; ++q) {
    Rgb8 c = pixelOverWhite(P + 4 * size_t(*q));
    int bin = ((c.r >> 4) << 8) | ((c.g >> 4) << 4) | (c.b >> 4);
    if (count_[size_t(bin)] == 0) used_.push_back(bin);
    int32_t cnt = ++count_[size_t(bin)];
    sum_[size_t(bin) * 3] += c.r;
    sum_[size_t(bin) * 3 + 1] += c.g;
    sum_[size_t(bin) * 3 + 2] += c.b;
    if (cnt > bestCount) {  // strict: the first bin to reach the top count wins
      bestCount = cnt;
      bestBin = bin;
    }
  }
  Rgb8 out;
  if (bestCount > 0) {
    auto avg = [&](int ch) {
      return uint8_t((sum_[size_t(bestBin) * 3 + ch] + bestCount / 2) / bestCount);
    };
    out = {avg(0), avg(1), avg(2)};
  }
  for (int32_t b : used_) {
    count_[size_t(b)] = 0;
    sum_[size_t(b) * 3] = sum_[size_t(b) * 3 + 1] = sum_[size_t(b) * 3 + 2] = 0;
  }
  used_.clear();
  return out;
}

std::vector<Rgb8> modalColours(const ImageRGBA8& photo, const std::vector<int32_t>& labels,
                               int numLabels) {
  std::vector<Rgb8> out(size_t(std::max(numLabels, 0)));
  const size_t N = photo.size();
  if (numLabels <= 0 || labels.size() != N) return out;
  // Group pixels by label (counting sort keeps raster order within a label).
  std::vector<int64_t> start(size_t(numLabels) + 1, 0);
  for (size_t i = 0; i < N; ++i)
    if (labels[i] >= 0 && labels[i] < numLabels) start[size_t(labels[i]) + 1]++;
  for (int l = 0; l < numLabels; ++l) start[size_t(l) + 1] += start[size_t(l)];
  std::vector<int32_t> order(static_cast<size_t>(start[size_t(numLabels)]));
  {
    std::vector<int64_t> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < N; ++i)
      if (labels[i] >= 0 && labels[i] < numLabels)
        order[size_t(fill[size_t(labels[i])]++)] = int32_t(i);
  }
  ModalColour modal;
  for (int l = 0; l < numLabels; ++l)
    out[size_t(l)] =
        modal.of(photo, order.data() + start[size_t(l)], order.data() + start[size_t(l) + 1]);
  return out;
}

std::vector<Rgb8> meanColours(const ImageRGBA8& photo, const std::vector<int32_t>& labels,
                              int numLabels) {
  std::vector<Rgb8> out(size_t(std::max(numLabels, 0)));
  const size_t N = photo.size();
  if (numLabels <= 0 || labels.size() != N) return out;
  std::vector<int64_t> acc(size_t(numLabels) * 4, 0);
  for (size_t i = 0; i < N; ++i) {
    int32_t l = labels[i];
    if (l < 0 || l >= numLabels) continue;
    Rgb8 c = pixelOverWhite(&photo.pixels[4 * i]);
    acc[size_t(l) * 4] += c.r;
    acc[size_t(l) * 4 + 1] += c.g;
    acc[size_t(l) * 4 + 2] += c.b;
    acc[size_t(l) * 4 + 3] += 1;
  }
  for (int l = 0; l < numLabels; ++l) {
    int64_t n = acc[size_t(l) * 4 + 3];
    if (n == 0) continue;
    auto avg = [&](int ch) { return uint8_t((acc[size_t(l) * 4 + ch] + n / 2) / n); };
    out[size_t(l)] = {avg(0), avg(1), avg(2)};
  }
  return out;
}

ImageRGBA8 paintLabels(const LabelImage& labels, const std::vector<Rgb8>& colours) {
  ImageRGBA8 img;
  img.width = labels.width;
  img.height = labels.height;
  img.pixels.assign(labels.size() * 4, 255);
  for (size_t i = 0; i < labels.size(); ++i) {
    int32_t l = labels.labels[i];
    if (l < 0 || size_t(l) >= colours.size()) continue;
    img.pixels[4 * i] = colours[size_t(l)].r;
    img.pixels[4 * i + 1] = colours[size_t(l)].g;
    img.pixels[4 * i + 2] = colours[size_t(l)].b;
  }
  return img;
}

ImageRGBA8 renderModal(const ImageRGBA8& photo, const FlatRegions& flat) {
  return paintLabels(flat.labels, modalColours(photo, flat.labels.labels, flat.labels.numRegions));
}

}  // namespace wt
