// growth.cpp - GI 2020 section 3.2, the growth mechanism (Algorithm 1):
// the reference implementation and the fast kernel. See abstract/growth.h.
// Algorithm: per seed, best-first growth with node weights D(s, v)^2 and the
// h-hop halting rule; the fast kernel (issue 16 item 2) keeps the seed's
// weights in a grid filled row by row, tests the 8 neighbours as a bit mask
// and queues in RunRadixHeap (growth_queue.h), which pops in exactly the
// reference's RadixHeap order, so both give the same regions byte for byte
// (tests/unit/abstract/test_growth_exact.cpp, test_growth_queue.cpp).
// Complexity: O(V) for V pixels visited by all regions (plus O(W) per row a
// region reaches, to fill its weights); memory in growth.h.
// Failure: checkGrowthInput's InvalidArgument / TooLarge before any work;
// the kernels themselves cannot fail (std::bad_alloc aside).
#include "wholetone/abstract/growth.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <new>

#include "wholetone/abstract/growth_queue.h"
#include "wholetone/abstract/ownership.h"

namespace wt {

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

namespace {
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
// neighbour test needs (issue 16 item 2):
//  - a per-region weight grid: one float per pixel of a grid padded by a
//    one-pixel frame, holding the pixel's node weight D(s, v)^2 for the
//    current seed s while v is unreached, and -1 once this region has reached
//    it (and always on the frame). The weights of a row are computed when the
//    region first needs that row (a row stamp per row: region id + 1), with
//    exactly the reference's float expression, so a relaxation is one 4-byte
//    load, a compare and an add: no colour loads, no per-pixel stamps, no
//    border tests, and the grid is 4 bytes per pixel (the tiger's 624 KB
//    stays in a core's L2, the 16-byte colour + stamp record did not). A
//    region that floods the photo computes each row once (a sequential,
//    vectorised pass, small beside the ~8 random neighbour tests per visit);
//    a budgeted region computes only the rows it reaches.
//  - the 8 neighbour tests are made first into a bit mask (branch-free), and
//    only the new neighbours are walked, in the reference's order (that
//    order decides the push order, so ties).
//  - everything else (the h-1 ancestor costs, depth, pixel index) lives in a
//    small pool of frontier slots, one per queued pixel, taken at push and
//    released at pop through a LIFO free list: the pool is as large as the
//    largest frontier, so it stays in the first-level caches.
// `hideAgainst` (optional, also fed as a sink) enables the early stop of
// regions that provably own no pixel (see growRegions in the header).
struct SlotHead {
  int32_t q;      // padded pixel index
  int32_t orig;   // y * W + x
  int32_t depth;  // hops from the seed, saturated at h
  int32_t row;    // padded row of q (y + 1)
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

  // The colours as three padded planes (read row by row to fill the weight
  // grid) and the weight grid itself: 16 bytes per padded pixel in all.
  constexpr float kReached = -1.0f;  // node weights are >= 0
  // Left uninitialised (fresh pages cost page faults on first touch): a fill
  // reads only the interior, written here; the frame's weights are -1.
  std::unique_ptr<float[]> planeL(new float[Np]), planeA(new float[Np]), planeB(new float[Np]);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t q = size_t(y + 1) * Wp + size_t(x + 1);
      const Lab& c = lab.pixels[size_t(y) * W + x];
      planeL[q] = c.L;
      planeA[q] = c.a;
      planeB[q] = c.b;
    }
  std::vector<float> wgt(Np, kReached);
  // rowStamp[row] = id + 1 of the region whose weights the padded row holds;
  // the frame rows hold no weights and are never filled.
  constexpr uint32_t kFrameRow = 0xFFFFFFFFu;  // above every stamp: region ids are int32
  std::vector<uint32_t> rowStamp(size_t(H + 2), 0);
  rowStamp[0] = rowStamp[size_t(H + 1)] = kFrameRow;

  const int h = gp.hops;
  const int R = h - 1;  // ancestor costs kept per frontier slot
  const size_t lps = (sizeof(SlotHead) + sizeof(float) * size_t(R) + 63) / 64;  // lines per slot
  std::vector<SlotLine> slots;
  std::vector<int32_t> freeSlots;  // LIFO; as long as the pool, nfree of them free
  size_t nfree = 0;
  slots.reserve(4096 * lps);
  freeSlots.reserve(4096);  // grows with the pool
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
  // A region pops each pixel at most once; uninitialised, so a budgeted run
  // touches only the pages its regions fill.
  std::unique_ptr<int32_t[]> members(new int32_t[N]);
  size_t nm = 0;
  RunRadixHeap heap;
  const float k = float(gp.k);
  const int poffs[8] = {-Wp - 1, -Wp, -Wp + 1, -1, 1, Wp - 1, Wp, Wp + 1};
  const int ooffs[8] = {-W - 1, -W, -W + 1, -1, 1, W - 1, W, W + 1};
  int64_t touched = 0, visited = 0;
  float ru[256];  // ring of the popped pixel: ru[j] = cost j hops above it
  uint32_t cur = 0;
  float sL = 0, sA = 0, sB = 0;  // the current seed's colour
  // Columns [fx0, fx1) a row fill covers: a region that stops after L pops
  // pops pixels at most L-1 hops from its seed and tests neighbours at most L
  // hops away, so a budgeted region fills only the columns it can reach.
  int fx0 = 0, fx1 = W;

  // Fills padded row `row` with the current seed's node weights D(s, v)^2,
  // the reference's expression term by term (-ffp-contract=off: the same
  // float operations in the same order, so the same bits).
  auto fillRow = [&](int row) {
    rowStamp[size_t(row)] = cur;
    const size_t o = size_t(row) * Wp + 1;
    const float* L = planeL.get() + o;
    const float* A = planeA.get() + o;
    const float* B = planeB.get() + o;
    float* w = wgt.data() + o;
    for (int x = fx0; x < fx1; ++x) {
      const float dL = L[x] - sL, da = A[x] - sA, db = B[x] - sB;
      w[x] = dL * dL + da * da + db * db;
    }
  };

  auto takeSlot = [&]() -> int32_t {
    if (nfree > 0) return freeSlots[--nfree];
    const int32_t s = int32_t(slots.size() / lps);
    slots.resize(slots.size() + lps);
    freeSlots.resize(slots.size() / lps);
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
    const int srow = seeds[r].y + 1;
    const int32_t sq = int32_t(size_t(srow) * Wp + size_t(seeds[r].x + 1));
    sL = planeL[size_t(sq)];
    sA = planeA[size_t(sq)];
    sB = planeB[size_t(sq)];
    {
      const int64_t reach = std::min<int64_t>(stopAt, W);  // no overflow
      fx0 = int(std::max<int64_t>(0, int64_t(seeds[r].x) - reach));
      fx1 = int(std::min<int64_t>(W, int64_t(seeds[r].x) + reach + 1));
    }
    fillRow(srow);
    wgt[size_t(sq)] = kReached;
    ++touched;
    nm = 0;
    heap.clear();
    nfree = slots.size() / lps;
    for (size_t s = 0; s < nfree; ++s) freeSlots[s] = int32_t(nfree - 1 - s);
    {
      const int32_t s = takeSlot();
      writeHead(s, SlotHead{sq, so, 0, srow});
      heap.push(0u, s);
    }
    bool haveT = false;
    float T = -1, Tk = 0;
    bool stopped = false;
    while (!heap.empty()) {
      if (int64_t(nm) >= stopAt) {
        stopped = true;
        break;
      }
      // Lines 6-8: pop the cheapest pixel, C = its cost, add it to R.
      const uint64_t top = heap.pop();
      const int32_t slot = int32_t(uint32_t(top));
      const float C = bitsFloat(uint32_t(top >> 32));
      const SlotHead hu = readHead(slot);
      members[nm++] = hu.orig;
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
      freeSlots[nfree++] = slot;
      if (const uint64_t* nx = heap.peek())  // the slot popped next (no effect on results)
        __builtin_prefetch(slotBytes(int32_t(uint32_t(*nx))));
      // The weights of the rows above and below, if this region has not
      // needed them yet (the popped pixel's own row is always filled).
      if (rowStamp[size_t(hu.row - 1)] < cur) fillRow(hu.row - 1);
      if (rowStamp[size_t(hu.row + 1)] < cur) fillRow(hu.row + 1);
      // Lines 9-19: relax the 8 neighbours. Unreached ones first, as a mask.
      const float* w = wgt.data() + hu.q;
      unsigned fresh = unsigned(w[-Wp - 1] >= 0.0f) | unsigned(w[-Wp] >= 0.0f) << 1 |
                       unsigned(w[-Wp + 1] >= 0.0f) << 2 | unsigned(w[-1] >= 0.0f) << 3 |
                       unsigned(w[1] >= 0.0f) << 4 | unsigned(w[Wp - 1] >= 0.0f) << 5 |
                       unsigned(w[Wp] >= 0.0f) << 6 | unsigned(w[Wp + 1] >= 0.0f) << 7;
      while (fresh) {
        const int j = __builtin_ctz(fresh);
        fresh &= fresh - 1;
        const int32_t v = hu.q + poffs[j];
        float& wv = wgt[size_t(v)];
        const float alt = C + wv;  // D(s, v)^2 added to the path cost
        wv = kReached;
        ++touched;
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
        writeHead(s, SlotHead{v, hu.orig + ooffs[j], dv, hu.row + (j < 3 ? -1 : j < 5 ? 0 : 1)});
        if (R == 9)
          std::memcpy(ringOf(s), ru, sizeof(float) * 9);
        else if (R > 0)
          std::memcpy(ringOf(s), ru, sizeof(float) * size_t(R));
        heap.push(floatBits(alt), s);
      }
    }
    const bool hidden = stopped && int64_t(nm) >= hideAt;
    const bool capped = stopped && !hidden;
    visited += int64_t(nm);
    out.sizes.push_back(int64_t(nm));
    out.baseline.push_back(T);
    out.capped.push_back(capped ? 1 : 0);
    out.hidden.push_back(hidden ? 1 : 0);
    out.numCapped += capped ? 1 : 0;
    out.numHidden += hidden ? 1 : 0;
    if (sink) sink->onRegion(int(r), members.get(), nm, stopped);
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

}  // namespace wt
