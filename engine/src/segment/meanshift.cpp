// meanshift.cpp - mean shift segmentation in the style of EDISON
// (Comaniciu & Meer 2002, "Mean shift: a robust approach toward feature space
// analysis", PAMI 24(5); section 4 "discontinuity preserving filtering",
// section 5 "mean shift segmentation"). See segment.h for the contract.
//
// Stages (paper section / EDISON step):
//   1. L*u*v* conversion, alpha over white: ms-colour edison (default) uses
//      EDISON's RGBtoLUV (sRGB matrix on the code values, no linearisation;
//      hr = 6.5 is tuned for that scale, and it reproduces EDISON's region
//      counts), cieluv uses color.h toLuv (true CIELUV).
//   2. Joint spatial-range mean-shift filtering, section 4: every pixel's
//      window (uniform kernels: a spatial disc of radius hs times a range ball
//      of radius hr, EDISON's default kernel) climbs to a mode. As in EDISON
//      the L* difference counts double once the window's L* exceeds 80, and a
//      window has converged when its squared shift drops under 0.01.
//      Speed-ups (ms-speedup): none = every pixel climbs on its own;
//      medium = EDISON's basin of attraction: pixels the path crosses whose
//      colour is within hr/sqrt(2) of the window join its mode, and a path that
//      reaches an already converged pixel inherits that pixel's mode; high =
//      medium plus: pixels inside any window of the path whose colour is
//      within sqrt(0.1) hr of the window join its mode.
//   3. Connected components of equal filtered colour (every channel within
//      0.1, EDISON's LUV_treshold; 4-connected here where EDISON uses
//      8-neighbours, so every region is 4-connected by construction).
//   4. Mode fusion, section 5 step 2: adjacent regions whose modes are closer
//      than hr/2 are joined (EDISON's transitive closure), repeated until no
//      pair is joined; a fused region's mode is the area-weighted mean.
//   5. Pruning, section 5 step 3: regions of fewer than min-region pixels
//      are joined to the adjacent region with the closest mode, repeated
//      until none is left.
//
// Synergy (ms-synergy, off by default; Christoudias, Georgescu & Meer,
// "Synergism in low level vision", ICPR 2002, section 3, as EDISON's
// synergistic segmentation does it): the edge weight map w of edges.h
// (Meer & Georgescu's gradient rank and step-edge confidence, mixed by
// ms-edge-mixture) weighs every pixel's contribution to the window sums of
// stage 2 by 1 - w, and stage 4 joins two regions only when, besides their
// modes being close, the mean w along their common border is below
// ms-edge-threshold. Stages 1, 3 and 5 are unchanged; with synergy off the
// code paths are the ones without it (the same labels bit for bit).
//
// The window search walks the spatial lattice row by row over the disc's
// bounding columns, four pixels at a time, with a branch-free spatial and
// range test over planar L/u/v arrays (no bucket lists; padding columns of
// far-away colour remove the scalar tail). Accumulation order is fixed, so
// results are bit-identical natively and in wasm.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "methods.h"
#include "simd4.h"
#include "wholetone/core/color.h"
#include "wholetone/core/detmath.h"
#include "wholetone/core/sort.h"
#include "wholetone/segment/edges.h"
#include "wholetone/segment/segment.h"

namespace wt {

namespace {

// EDISON's constants (ms.h / msImageProcessor.cpp).
constexpr double kConvergence = 0.01;    // squared shift, pixels^2 + Luv^2
constexpr int kMaxIterations = 100;      // EDISON's LIMIT
constexpr double kBasinDistance2 = 0.5;  // TC_DIST_FACTOR, normalised squared range distance
constexpr double kHighDistance2 = 0.1;   // EDISON's speed threshold for HIGH_SPEEDUP
constexpr double kBrightL = 80.0;        // above this L*, L* differences count double
constexpr double kFuseDistance2 = 0.25;  // modes closer than hr/2 are fused
constexpr double kConnectLuv =
    0.1;  // per-channel tolerance of "equal" filtered colour (EDISON's LUV_treshold)
constexpr int kMaxFusePasses = 100;

enum class Speedup { None = 0, Medium = 1, High = 2 };

using detail::bitmask4;
using detail::load4;
using detail::mask;
using detail::splat;
using detail::V4;
using detail::V4i;

// Planar image of normalised range values (Luv / hr).
// Rows have stride w + kPad; the kPad extra columns hold kFar so they never
// fall inside a window.
constexpr int kPad = 3;
constexpr float kFar = 1e18f;
struct RangePlanes {
  int w = 0, h = 0, stride = 0;
  std::vector<float> L, u, v;
  // Synergy only: each pixel's weight 1 - w in the window sums (w = the edge
  // weight map), same layout; empty otherwise.
  std::vector<float> weight;
  size_t at(size_t i) const { return (i / size_t(w)) * size_t(stride) + i % size_t(w); }
};

struct WindowSums {
  int count = 0;
  double mass = 0;  // weighted windows only: the sum of the pixels' weights
  double x = 0, y = 0, L = 0, u = 0, v = 0;
};

// The uniform-kernel window of mean shift: spatial disc (x - cx)^2 + (y - cy)^2
// < hs^2 and range distance (normalised, L weighted by wL) < 1.
class Window {
 public:
  Window(const RangePlanes& p, double hs) : p_(p), hs_(hs), hs2_(hs * hs) {}

  // Sums over the window centred at (cx, cy, L, u, v). If mark is non-null,
  // pixels with range distance below markD2 whose mark is 0 are set to 2 and
  // appended to list (EDISON's high speed-up). kWeighted: every pixel counts
  // with its weight from p.weight (synergy) instead of 1.
  template <bool kMark, bool kWeighted = false>
  WindowSums sums(double cx, double cy, float cL, float cu, float cv, float wL,
                  uint8_t* mark = nullptr, std::vector<int32_t>* list = nullptr,
                  float markD2 = 0) const {
    const int w = p_.w, h = p_.h;
    const V4 one = splat(1.0f), vcL = splat(cL), vcu = splat(cu), vcv = splat(cv), vwL = splat(wL),
             vmark = splat(markD2);
    const V4 iota = {0.0f, 1.0f, 2.0f, 3.0f};
    V4 aN = splat(0), aX = aN, aY = aN, aL = aN, aU = aN, aV = aN;
    int r0 = int(std::floor(cy - hs_)), r1 = int(std::ceil(cy + hs_));
    r0 = std::max(r0, 0);
    r1 = std::min(r1, h - 1);
    const float fcx = float(cx), hs2f = float(hs2_);
    const int x0 = std::max(0, int(std::floor(cx - hs_)));
    const int x1 = std::min(w - 1, int(std::ceil(cx + hs_)));
    // Column offsets x - cx of the first block (exact in float: small values
    // with the fraction of cx); each block adds 4.
    const V4 dx0 = splat(float(x0) - fcx) + iota, four = splat(4.0f);
    for (int r = r0; r <= r1; ++r) {
      const float dy = float(r) - float(cy);
      const float dy2 = dy * dy;
      const float rem = hs2f - dy2;  // in the disc: dx^2 < rem
      if (!(rem > 0)) continue;
      const size_t base = size_t(r) * size_t(p_.stride);
      const float* Lr = p_.L.data() + base;
      const float* ur = p_.u.data() + base;
      const float* vr = p_.v.data() + base;
      const float* wr = kWeighted ? p_.weight.data() + base : nullptr;
      const V4 vrem = splat(rem);
      V4 rowN = splat(0), dx = dx0;
      // Blocks of 4 pixels over the disc's bounding columns, branch-free
      // (GCC/clang vector extensions: SSE2 natively, simd128 or scalar code
      // in wasm; the same arithmetic everywhere). The planes carry 3 padding
      // columns of far-away colour, so the last block needs no scalar tail.
      for (int x = x0; x <= x1; x += 4) {
        const V4 L = load4(Lr + x), U = load4(ur + x), V = load4(vr + x);
        const V4 dL = L - vcL, du = U - vcu, dv = V - vcv;
        const V4 d = vwL * dL * dL + du * du + dv * dv;
        const V4i in = (d < one) & (dx * dx < vrem);
        if (kWeighted) {
          // Synergy (Christoudias et al. section 3): pixels on strong edges
          // weigh 1 - w, so they pull the window less.
          const V4 wt = mask(in, load4(wr + x));
          rowN += wt;
          aX += wt * dx;
          aL += wt * L;
          aU += wt * U;
          aV += wt * V;
        } else {
          // Masking (the lanes outside get +0) rather than multiplying by 0/1:
          // the same sums bit for bit (an accumulator that starts at +0 never
          // holds -0, so adding +0 or -0 leaves it unchanged), fewer
          // multiplications.
          rowN += mask(in, one);
          aX += mask(in, dx);
          aL += mask(in, L);
          aU += mask(in, U);
          aV += mask(in, V);
        }
        if (kMark) {
          const V4i close = d < vmark;
          // Only the close lanes whose pixel has no mode yet can join the
          // path, and only in a block with a close lane inside the window;
          // in a busy photo most close pixels already have a mode (of the
          // 99 M close lanes of such blocks in a grainy 12 MP photo, 14 M
          // had none). So the four mark bytes are tested at once and the
          // block's tests combined without a branch (the one on "a close
          // lane inside" was a coin toss in a grainy photo); only what is
          // left gets the scalar work. Lanes past x1 are not the window's.
          const size_t rowBase = size_t(r) * size_t(w);
          const unsigned lanes = x1 - x >= 3 ? 0xfu : (1u << (x1 - x + 1)) - 1u;
          const unsigned gate = 0u - unsigned(bitmask4(in & close) != 0);
          const unsigned todo =
              bitmask4(close) & unmarked4(mark + rowBase + size_t(x)) & lanes & gate;
          if (todo) markLanes(todo, rowBase, x, fcx, dy2, hs2f, mark, list);
        }
        dx += four;
      }
      aN += rowN;
      aY += rowN * splat(float(r));
    }
    WindowSums s;
    if (kWeighted) {
      for (int k = 0; k < 4; ++k) {
        s.mass += double(aN[k]);
        s.x += double(aX[k]);
        s.y += double(aY[k]);
        s.L += double(aL[k]);
        s.u += double(aU[k]);
        s.v += double(aV[k]);
      }
      s.x += s.mass * double(fcx);
      return s;
    }
    for (int k = 0; k < 4; ++k) {
      s.count += int(aN[k]);
      s.x += double(aX[k]);  // offsets from cx
      s.y += double(aY[k]);
      s.L += double(aL[k]);
      s.u += double(aU[k]);
      s.v += double(aV[k]);
    }
    s.x += double(s.count) * double(fcx);
    return s;
  }

 private:
  // The lanes of a block (bit k: pixel x + k) whose mark byte is 0, from the
  // four bytes at m (marks are 0, 1 or 2: a byte's bit 7 is set after
  // adding 0x7f to its low 7 bits exactly when it is not 0, with no carry
  // into the next byte). The table has 3 bytes of padding after the last
  // pixel, so the last row can be read four at a time.
  static unsigned unmarked4(const uint8_t* m) {
    uint32_t word;
    std::memcpy(&word, m, sizeof word);
    const uint32_t nonzero = (((word & 0x7f7f7f7fu) + 0x7f7f7f7fu) | word) & 0x80808080u;
    const uint32_t zero = ~nonzero & 0x80808080u;  // little-endian: byte k is lane k
    return ((zero >> 7) & 1u) | ((zero >> 14) & 2u) | ((zero >> 21) & 4u) | ((zero >> 28) & 8u);
  }

  // EDISON's high speed-up: in-window pixels closer than markD2 in colour
  // that have no mode yet join the current path. todo holds the block's
  // lanes with d < markD2 (the same d as the scalar formula, computed in
  // the vector) and no mode yet; each gets the disc test in its scalar form
  // and, inside, is marked and appended in order of x.
  static void markLanes(unsigned todo, size_t imageBase, int xa, float cx, float dy2, float hs2,
                        uint8_t* mark, std::vector<int32_t>* list) {
    for (; todo; todo &= todo - 1) {
      const int x = xa + __builtin_ctz(todo);
      uint8_t& m = mark[imageBase + size_t(x)];
      const float dx = float(x) - cx;
      if (!(dx * dx + dy2 < hs2)) continue;
      m = 2;
      list->push_back(int32_t(imageBase + size_t(x)));
    }
  }

  const RangePlanes& p_;
  double hs_, hs2_;
};

// Stage 2: mean-shift filtering (section 4).
void meanShiftFilter(const RangePlanes& p, double hs, double hr, Speedup speed,
                     std::vector<float>& mode) {
  const int w = p.w, h = p.h;
  const size_t n = size_t(w) * size_t(h);
  mode.assign(n * 3, 0.0f);
  const Window win(p, hs);
  const float brightL = float(kBrightL / hr);
  const double hr2 = hr * hr;
  std::vector<uint8_t> table;  // 0 = no mode yet, 1 = mode known, 2 = on the current path
  std::vector<int32_t> list;
  if (speed != Speedup::None) {
    table.assign(n + 3, 0);  // 3 bytes of padding for Window::unmarked4
    list.reserve(4096);
  }
  const float highD2 = float(kHighDistance2);
  const bool weighted = !p.weight.empty();

  // Progress (methods.h) about every 1/256 of the pixels, by a countdown (no
  // division per pixel).
  const size_t every = std::max<size_t>(1, n / 256);
  size_t untilReport = 1;
  for (size_t i = 0; i < n; ++i) {
    if (--untilReport == 0) {
      untilReport = every;
      detail::reportSegmentProgress(0.95 * double(i) / double(n));
    }
    if (speed != Speedup::None && table[i] == 1) continue;
    list.clear();
    const size_t pi = p.at(i);
    double y[5] = {double(i % size_t(w)), double(i / size_t(w)), p.L[pi], p.u[pi], p.v[pi]};
    auto windowMean = [&](double m[5]) {
      const float cL = float(y[2]);
      const float wL = cL > brightL ? 4.0f : 1.0f;
      WindowSums s;
      if (weighted)
        s = speed == Speedup::High
                ? win.sums<true, true>(y[0], y[1], cL, float(y[3]), float(y[4]), wL, table.data(),
                                       &list, highD2)
                : win.sums<false, true>(y[0], y[1], cL, float(y[3]), float(y[4]), wL);
      else
        s = speed == Speedup::High ? win.sums<true>(y[0], y[1], cL, float(y[3]), float(y[4]), wL,
                                                    table.data(), &list, highD2)
                                   : win.sums<false>(y[0], y[1], cL, float(y[3]), float(y[4]), wL);
      const double total = weighted ? s.mass : double(s.count);
      if (!(total > 0)) {
        for (int k = 0; k < 5; ++k) m[k] = y[k];
        return;
      }
      const double inv = 1.0 / total;
      m[0] = s.x * inv;
      m[1] = s.y * inv;
      m[2] = s.L * inv;
      m[3] = s.u * inv;
      m[4] = s.v * inv;
    };
    auto shift2 = [&](const double m[5]) {
      const double dx = m[0] - y[0], dy = m[1] - y[1];
      const double dL = m[2] - y[2], du = m[3] - y[3], dv = m[4] - y[4];
      return dx * dx + dy * dy + (dL * dL + du * du + dv * dv) * hr2;
    };

    double m[5];
    windowMean(m);
    double mv = shift2(m);
    bool inherited = false;
    for (int it = 1; mv >= kConvergence && it < kMaxIterations; ++it) {
      for (int k = 0; k < 5; ++k) y[k] = m[k];
      if (speed != Speedup::None) {
        // Basin of attraction (EDISON's medium speed-up).
        const int cx = int(y[0] + 0.5), cy = int(y[1] + 0.5);
        const size_t c = size_t(cy) * size_t(w) + size_t(cx);
        if (c != i && table[c] != 2) {
          const size_t pc = p.at(c);
          const double dL = p.L[pc] - y[2], du = p.u[pc] - y[3], dv = p.v[pc] - y[4];
          if (dL * dL + du * du + dv * dv < kBasinDistance2) {
            if (table[c] == 0) {
              table[c] = 2;
              list.push_back(int32_t(c));
            } else {
              y[2] = mode[3 * c];
              y[3] = mode[3 * c + 1];
              y[4] = mode[3 * c + 2];
              inherited = true;
              break;
            }
          }
        }
      }
      windowMean(m);
      mv = shift2(m);
    }
    if (!inherited)
      for (int k = 0; k < 5; ++k) y[k] = m[k];
    const float mL = float(y[2]), mu = float(y[3]), mvv = float(y[4]);
    mode[3 * i] = mL;
    mode[3 * i + 1] = mu;
    mode[3 * i + 2] = mvv;
    if (speed != Speedup::None) {
      table[i] = 1;
      for (int32_t q : list) {
        table[size_t(q)] = 1;
        mode[3 * size_t(q)] = mL;
        mode[3 * size_t(q) + 1] = mu;
        mode[3 * size_t(q) + 2] = mvv;
      }
    }
  }
}

// Union-find over region ids; the smaller id becomes the root.
struct UnionFind {
  std::vector<int32_t> parent;
  void reset(int n) {
    parent.resize(size_t(n));
    for (int i = 0; i < n; ++i) parent[size_t(i)] = i;
  }
  int32_t find(int32_t a) {
    while (parent[size_t(a)] != a) {
      parent[size_t(a)] = parent[size_t(parent[size_t(a)])];
      a = parent[size_t(a)];
    }
    return a;
  }
  bool unite(int32_t a, int32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (a < b)
      parent[size_t(b)] = a;
    else
      parent[size_t(a)] = b;
    return true;
  }
};

// Regions with their modes (normalised Luv) and areas.
struct Regions {
  int count = 0;
  std::vector<int32_t> labels;  // per pixel
  std::vector<double> mode;     // 3 per region
  std::vector<int64_t> area;
};

// Stage 3: 4-connected components of equal filtered colour; the region's mode
// is its first pixel's (EDISON's Connect/Fill, with 4-neighbours). Two scans
// instead of a flood fill (a grainy 12 MP photo has ~2 M components, and the
// fill's stack wandered over the 144 MB of modes): the first links each
// pixel to its left and upper neighbour when their colours are the same,
// with union-find on pixel indices in which a root is always the smallest
// pixel of its tree; the second gives ids in pixel order. A component's
// root is then its first pixel (no earlier pixel of it can be its left or
// upper neighbour, and a union keeps the smaller root), so ids, modes and
// areas are the flood fill's: ids in order of the first pixels, each mode
// its first pixel's.
void connectModes(int w, int h, const std::vector<float>& mode, double tol, Regions& R) {
  const size_t n = size_t(w) * size_t(h);
  std::vector<int32_t>& link = R.labels;  // pass 1: parent pixel (<= itself)
  link.resize(n);
  R.mode.clear();
  R.area.clear();
  const float t = float(tol);
  // Branch-free (& rather than &&: the same value; in a grainy photo the
  // outcome is a coin toss, so branches were mispredicted).
  auto same = [&](size_t a, size_t b) {
    return bool(int(std::fabs(mode[3 * a] - mode[3 * b]) < t) &
                int(std::fabs(mode[3 * a + 1] - mode[3 * b + 1]) < t) &
                int(std::fabs(mode[3 * a + 2] - mode[3 * b + 2]) < t));
  };
  auto find = [&](int32_t a) {
    while (link[size_t(a)] != a) {
      link[size_t(a)] = link[size_t(link[size_t(a)])];  // path halving keeps parents <= children
      a = link[size_t(a)];
    }
    return a;
  };
  size_t roots = 0;  // trees left after pass 1: the number of components
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t p = size_t(y) * size_t(w) + size_t(x);
      const bool left = x > 0 && same(p, p - 1);
      const bool up = y > 0 && same(p, p - size_t(w));
      if (left && up) {
        const int32_t a = find(link[p - 1]), b = find(link[p - size_t(w)]);
        if (a < b)
          link[size_t(b)] = a;
        else if (b < a)
          link[size_t(a)] = b;
        roots -= a != b;
        link[p] = std::min(a, b);
      } else if (left) {
        link[p] = link[p - 1];
      } else if (up) {
        link[p] = link[p - size_t(w)];
      } else {
        link[p] = int32_t(p);
        ++roots;
      }
    }
  // Exact sizes: no regrowth copies (2 M components: 63 MB of modes and areas).
  R.mode.reserve(3 * roots);
  R.area.reserve(roots);
  // Pass 2, in pixel order: a root starts a region; any other pixel's parent
  // is an earlier pixel of its component, whose entry already holds the id.
  int32_t next = 0;
  for (size_t p = 0; p < n; ++p) {
    if (link[p] == int32_t(p)) {
      link[p] = next++;
      R.mode.push_back(mode[3 * p]);
      R.mode.push_back(mode[3 * p + 1]);
      R.mode.push_back(mode[3 * p + 2]);
      R.area.push_back(1);
    } else {
      link[p] = link[size_t(link[p])];
      ++R.area[size_t(link[p])];
    }
  }
  R.count = next;
}

// The regions' adjacency for stages 4 and 5: the distinct pairs (a < b) of
// 4-adjacent regions, sorted. Fusion and pruning work on this list and on the
// regions' modes and areas only; the pixels are relabelled once, at the end
// (finishLabels). Every pass is a function of the *set* of adjacent pairs, so
// this gives the same regions as passes over the pixels (which EDISON does),
// at a fraction of the cost on big photos.
struct Adjacency {
  std::vector<uint64_t> pairs;  // (a << 32) | b, a < b, sorted, unique
  std::vector<int64_t> start;   // scratch of sortUnique
  std::vector<uint32_t> second;
};

// Sorts pairs (a << 32 | b, a < b < n) and drops repeats: a counting sort by
// a, then each a's short list of b sorted on its own (O(pairs + n), where one
// std::sort of millions of pairs took a tenth of a 12 MP segmentation).
void sortUnique(std::vector<uint64_t>& v, int n, std::vector<int64_t>& start,
                std::vector<uint32_t>& second) {
  start.assign(size_t(n) + 1, 0);
  for (uint64_t k : v) ++start[size_t(k >> 32) + 1];
  for (size_t a = 0; a < size_t(n); ++a) start[a + 1] += start[a];
  second.resize(v.size());
  for (uint64_t k : v) second[size_t(start[size_t(k >> 32)]++)] = uint32_t(k & 0xffffffffu);
  // start[a] is now the end of a's list (the beginning of a + 1's).
  size_t out = 0, begin = 0;
  for (size_t a = 0; a < size_t(n); ++a) {
    const size_t end = size_t(start[a]);
    std::sort(second.begin() + std::ptrdiff_t(begin), second.begin() + std::ptrdiff_t(end));
    for (size_t j = begin; j < end; ++j)
      if (j == begin || second[j] != second[j - 1]) v[out++] = (uint64_t(a) << 32) | second[j];
    begin = end;
  }
  v.resize(out);
}

// Pairs of 4-adjacent pixels with different labels, once per pair of regions.
void buildAdjacency(int w, int h, const std::vector<int32_t>& labels, int count, Adjacency& A) {
  A.pairs.clear();
  for (int y = 0; y < h; ++y) {
    const int32_t* row = labels.data() + size_t(y) * size_t(w);
    const int32_t* below = y + 1 < h ? row + w : nullptr;
    uint64_t lastRight = ~uint64_t(0), lastDown = ~uint64_t(0);
    for (int x = 0; x < w; ++x) {
      const int32_t a = row[x];
      auto key = [](int32_t p, int32_t q) {
        return p < q ? (uint64_t(uint32_t(p)) << 32) | uint32_t(q)
                     : (uint64_t(uint32_t(q)) << 32) | uint32_t(p);
      };
      if (x + 1 < w && row[x + 1] != a) {
        const uint64_t k = key(a, row[x + 1]);
        if (k != lastRight) A.pairs.push_back(lastRight = k);
      }
      if (below && below[x] != a) {
        const uint64_t k = key(a, below[x]);
        if (k != lastDown) A.pairs.push_back(lastDown = k);
      }
    }
  }
  sortUnique(A.pairs, count, A.start, A.second);
}

// Applies the unions in uf to the regions: new dense ids in order of the old
// ids' roots (the smallest old id of each group, so ids stay in order of the
// regions' first pixels), area-weighted modes summed in order of the old ids
// (EDISON's step 4 of TransitiveClosure and Prune), the adjacency mapped to
// the new ids, and toRegion (original region -> current) composed with it.
void applyUnions(UnionFind& uf, Regions& R, Adjacency& A, std::vector<int32_t>& toRegion,
                 std::vector<int32_t>& remap, std::vector<double>& modeBuf,
                 std::vector<int64_t>& areaBuf) {
  const int n = R.count;
  remap.assign(size_t(n), -1);
  int next = 0;
  for (int i = 0; i < n; ++i) {
    const int32_t root = uf.find(i);
    if (remap[size_t(root)] < 0) remap[size_t(root)] = next++;
    remap[size_t(i)] = remap[size_t(root)];
  }
  modeBuf.assign(size_t(next) * 3, 0.0);
  areaBuf.assign(size_t(next), 0);
  for (int i = 0; i < n; ++i) {
    const size_t j = size_t(remap[size_t(i)]);
    const double a = double(R.area[size_t(i)]);
    modeBuf[3 * j] += a * R.mode[3 * size_t(i)];
    modeBuf[3 * j + 1] += a * R.mode[3 * size_t(i) + 1];
    modeBuf[3 * j + 2] += a * R.mode[3 * size_t(i) + 2];
    areaBuf[j] += R.area[size_t(i)];
  }
  for (int j = 0; j < next; ++j) {
    const double inv = 1.0 / double(areaBuf[size_t(j)]);
    for (int k = 0; k < 3; ++k) modeBuf[3 * size_t(j) + size_t(k)] *= inv;
  }
  for (auto& t : toRegion) t = remap[size_t(t)];
  size_t out = 0;
  for (uint64_t k : A.pairs) {
    const int32_t a = remap[size_t(k >> 32)], b = remap[size_t(k & 0xffffffffu)];
    if (a != b)
      A.pairs[out++] = a < b ? (uint64_t(uint32_t(a)) << 32) | uint32_t(b)
                             : (uint64_t(uint32_t(b)) << 32) | uint32_t(a);
  }
  A.pairs.resize(out);
  sortUnique(A.pairs, next, A.start, A.second);
  R.mode.swap(modeBuf);
  R.area.swap(areaBuf);
  R.count = next;
}

// Synergy: the edge weight along the regions' common borders (Christoudias,
// Georgescu & Meer, "Synergism in low level vision", section 3; EDISON's
// ComputeEdgeStrengths). Every pair of 4-adjacent pixels with different
// labels, away from the image border (the current pixel in rows and columns
// 1..size-2, its right and bottom neighbours, as EDISON scans), adds the weights
// of both pixels and 2 to the count of its pair of regions; a border's
// strength is the mean weight. (EDISON counts only the bottom pixel when a
// pixel differs from both neighbours; here both crossings count alike, so a
// border's sums are the sums of its pieces and can be carried through the
// unions.) Weights are summed in fixed point (2^-24), so the sums do not
// depend on the order of the pieces.
constexpr double kWeightScale = 16777216.0;  // 2^24
struct BorderSum {
  uint64_t key;  // (a << 32) | b, a < b: regions of the original connected components
  int64_t sum;   // weights in units of 2^-24
  int64_t count;
};

// Sorts by key and merges equal keys (the sums are integers: any order).
void reduceBorders(std::vector<BorderSum>& v) {
  stableSort(v.begin(), v.end(),
             [](const BorderSum& a, const BorderSum& b) { return a.key < b.key; });
  size_t out = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    if (out > 0 && v[out - 1].key == v[i].key) {
      v[out - 1].sum += v[i].sum;
      v[out - 1].count += v[i].count;
    } else {
      v[out++] = v[i];
    }
  }
  v.resize(out);
}

std::vector<BorderSum> borderSums(int w, int h, const std::vector<int32_t>& labels,
                                  const std::vector<float>& weight) {
  std::vector<int64_t> q(weight.size());
  for (size_t i = 0; i < weight.size(); ++i)
    q[i] = int64_t(std::floor(double(weight[i]) * kWeightScale + 0.5));
  std::vector<BorderSum> v;
  auto add = [&](size_t p, size_t o) {
    const int32_t a = labels[p], b = labels[o];
    if (a == b) return;
    const uint64_t key = a < b ? (uint64_t(uint32_t(a)) << 32) | uint32_t(b)
                               : (uint64_t(uint32_t(b)) << 32) | uint32_t(a);
    if (!v.empty() && v.back().key == key) {
      v.back().sum += q[p] + q[o];
      v.back().count += 2;
    } else {
      v.push_back({key, q[p] + q[o], 2});
    }
  };
  for (int y = 1; y + 1 < h; ++y)
    for (int x = 1; x + 1 < w; ++x) {
      const size_t p = size_t(y) * size_t(w) + size_t(x);
      add(p, p + 1);
      add(p, p + size_t(w));
    }
  reduceBorders(v);
  return v;
}

// The strength of every current adjacent pair (A.pairs order): the original
// borders mapped through toRegion and merged; pairs that touch only along the
// image border get 0, as in EDISON.
void borderStrengths(const std::vector<BorderSum>& base, const std::vector<int32_t>& toRegion,
                     const Adjacency& A, std::vector<BorderSum>& scratch,
                     std::vector<double>& strength) {
  scratch.clear();
  for (const BorderSum& b : base) {
    const int32_t x = toRegion[size_t(b.key >> 32)], y = toRegion[size_t(b.key & 0xffffffffu)];
    if (x == y) continue;
    const uint64_t key = x < y ? (uint64_t(uint32_t(x)) << 32) | uint32_t(y)
                               : (uint64_t(uint32_t(y)) << 32) | uint32_t(x);
    scratch.push_back({key, b.sum, b.count});
  }
  reduceBorders(scratch);
  strength.assign(A.pairs.size(), 0.0);
  size_t j = 0;
  for (size_t i = 0; i < A.pairs.size(); ++i) {
    while (j < scratch.size() && scratch[j].key < A.pairs[i]) ++j;
    if (j < scratch.size() && scratch[j].key == A.pairs[i] && scratch[j].count > 0)
      strength[i] = double(scratch[j].sum) / (double(scratch[j].count) * kWeightScale);
  }
}

// Stage 4: mode fusion (EDISON's transitive closure with InWindow; the L*
// weighting applies when both modes are bright, since EDISON tests both
// orders of each pair). With synergy (borders non-null), a pair is joined
// only when, in addition, its border's mean edge weight is below
// edgeThreshold (EDISON's TransitiveClosure with a weight map: "regions
// joined across weak boundaries only"); the strengths are recomputed for the
// current regions before every pass, as EDISON recomputes them before every
// transitive closure.
void fuseModes(double brightL, Regions& R, Adjacency& A, std::vector<int32_t>& toRegion,
               const std::vector<BorderSum>* borders = nullptr, double edgeThreshold = 1) {
  UnionFind uf;
  std::vector<int32_t> remap;
  std::vector<double> modeBuf, strength;
  std::vector<int64_t> areaBuf;
  std::vector<BorderSum> scratch;
  for (int pass = 0; pass < kMaxFusePasses; ++pass) {
    uf.reset(R.count);
    if (borders) borderStrengths(*borders, toRegion, A, scratch, strength);
    bool merged = false;
    for (size_t i = 0; i < A.pairs.size(); ++i) {
      const uint64_t k = A.pairs[i];
      const int32_t a = int32_t(k >> 32), b = int32_t(k & 0xffffffffu);
      const double* ma = &R.mode[3 * size_t(a)];
      const double* mb = &R.mode[3 * size_t(b)];
      const double dL = ma[0] - mb[0], du = ma[1] - mb[1], dv = ma[2] - mb[2];
      const double wL = (ma[0] > brightL && mb[0] > brightL) ? 4.0 : 1.0;
      if (wL * dL * dL + du * du + dv * dv < kFuseDistance2 &&
          (!borders || strength[i] < edgeThreshold))
        merged |= uf.unite(a, b);
    }
    if (!merged) break;
    applyUnions(uf, R, A, toRegion, remap, modeBuf, areaBuf);
  }
}

// Stage 5: pruning of regions smaller than minRegion (EDISON's Prune): each
// small region joins its adjacent region of closest mode (ties: the smaller
// id), repeated until none is left.
void pruneSmall(int64_t minRegion, Regions& R, Adjacency& A, std::vector<int32_t>& toRegion) {
  UnionFind uf;
  std::vector<int32_t> remap, best;
  std::vector<double> bestD, modeBuf;
  std::vector<int64_t> areaBuf;
  for (;;) {
    bool anySmall = false;
    for (int i = 0; i < R.count; ++i) anySmall |= R.area[size_t(i)] < minRegion;
    if (!anySmall) break;
    best.assign(size_t(R.count), -1);
    bestD.assign(size_t(R.count), std::numeric_limits<double>::infinity());
    auto consider = [&](int32_t a, int32_t b) {
      if (R.area[size_t(a)] >= minRegion) return;
      const double* ma = &R.mode[3 * size_t(a)];
      const double* mb = &R.mode[3 * size_t(b)];
      const double dL = ma[0] - mb[0], du = ma[1] - mb[1], dv = ma[2] - mb[2];
      const double d = dL * dL + du * du + dv * dv;
      if (d < bestD[size_t(a)] || (d == bestD[size_t(a)] && b < best[size_t(a)])) {
        bestD[size_t(a)] = d;
        best[size_t(a)] = b;
      }
    };
    for (uint64_t k : A.pairs) {
      const int32_t a = int32_t(k >> 32), b = int32_t(k & 0xffffffffu);
      consider(a, b);
      consider(b, a);
    }
    uf.reset(R.count);
    bool merged = false;
    for (int i = 0; i < R.count; ++i)
      if (best[size_t(i)] >= 0) merged |= uf.unite(i, best[size_t(i)]);
    if (!merged) break;  // small regions without neighbours (a tiny image)
    applyUnions(uf, R, A, toRegion, remap, modeBuf, areaBuf);
  }
}

// EDISON's RGB -> LUV (msImageProcessor::RGBtoLUV): the 8-bit sRGB code
// values go through the sRGB/D65 matrix *without* linearisation, then the
// CIE L*u*v* formulas (Lt = 0.008856, 903.3 below it). hr = 6.5 is tuned for
// this scale. Alpha is composited over white first, as toLuv does.
// Each pixel's L*u*v* goes to put(i, L, u, v), in pixel order.
template <typename Put>
void edisonLuv(const ImageRGBA8& img, Put put) {
  constexpr double kUn = 0.19784977571475, kVn = 0.46834507665248;
  const size_t n = img.size();
  uint32_t lastKey = 0xffffffffu;
  float last[3] = {0, 0, 0};
  // Beyond the last colour, a direct-mapped cache of recent opaque colours
  // (the conversion is a pure function of the key: the same floats).
  constexpr uint32_t kCacheBits = 16;
  std::vector<uint32_t> cacheKey(size_t(1) << kCacheBits, 0xffffffffu);
  std::vector<float> cacheLuv(size_t(3) << kCacheBits);
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* px = &img.pixels[4 * i];
    double c[3];
    const double a = px[3] / 255.0;
    for (int k = 0; k < 3; ++k) c[k] = px[3] == 255 ? double(px[k]) : px[k] * a + 255.0 * (1 - a);
    uint32_t key =
        px[3] == 255 ? (uint32_t(px[0]) << 16 | uint32_t(px[1]) << 8 | px[2]) : 0xfffffffeu;
    const uint32_t slot = (key * 2654435761u) >> (32 - kCacheBits);
    if (key != lastKey && key != 0xfffffffeu && cacheKey[slot] == key) {
      for (int k = 0; k < 3; ++k) last[k] = cacheLuv[3 * slot + k];
      lastKey = key;
    } else if (key != lastKey || key == 0xfffffffeu) {
      const double x = 0.4125 * c[0] + 0.3576 * c[1] + 0.1804 * c[2];
      const double y = 0.2125 * c[0] + 0.7154 * c[1] + 0.0721 * c[2];
      const double z = 0.0193 * c[0] + 0.1192 * c[1] + 0.9502 * c[2];
      const double l0 = y / 255.0;
      const double L = l0 > 0.008856 ? 116.0 * det::cbrt(l0) - 16.0 : 903.3 * l0;
      const double d = x + 15 * y + 3 * z;
      const double up = d != 0 ? 4 * x / d : 4.0, vp = d != 0 ? 9 * y / d : 9.0 / 15.0;
      last[0] = float(L);
      last[1] = float(13 * L * (up - kUn));
      last[2] = float(13 * L * (vp - kVn));
      lastKey = key;
      if (key != 0xfffffffeu) {
        cacheKey[slot] = key;
        for (int k = 0; k < 3; ++k) cacheLuv[3 * slot + k] = last[k];
      }
    }
    put(i, last[0], last[1], last[2]);
  }
}

}  // namespace

Result<LabelImage> segmentMeanShift(const ImageRGBA8& photo, const ParamSet& params) {
  const double hs = params.get("hs");
  const double hr = params.get("hr");
  const int64_t minRegion = int64_t(params.get("min-region"));
  const int speedIdx = params.getInt("ms-speedup");
  const int colour = params.getInt("ms-colour");
  const bool synergy = params.get("ms-synergy") != 0;
  const double mixture = params.get("ms-edge-mixture");
  const double edgeThreshold = params.get("ms-edge-threshold");
  const int edgeRadius = params.getInt("ms-edge-radius");
  if (photo.width <= 0 || photo.height <= 0 || photo.pixels.size() != photo.size() * 4)
    return invalidArgument("meanshift: the image is empty or its pixel buffer has the wrong size");
  if (!(hs > 0)) return invalidArgument("meanshift: parameter 'hs' must be > 0");
  if (!(hr > 0)) return invalidArgument("meanshift: parameter 'hr' must be > 0");
  if (speedIdx < 0 || speedIdx > 2)
    return invalidArgument("meanshift: parameter 'ms-speedup' must be none, medium or high");
  if (synergy && !(mixture >= 0 && mixture <= 1))
    return invalidArgument("meanshift: parameter 'ms-edge-mixture' must be in [0, 1]");
  if (synergy && !(edgeThreshold >= 0 && edgeThreshold <= 1))
    return invalidArgument("meanshift: parameter 'ms-edge-threshold' must be in [0, 1]");
  const Speedup speed = Speedup(speedIdx);
  const int w = photo.width, h = photo.height;
  const size_t n = photo.size();

  // Stage 1: CIELUV, normalised by hr, as planes (written straight into
  // them: a 12 MP photo's interleaved copy alone would be 144 MB).
  RangePlanes planes;
  planes.w = w;
  planes.h = h;
  planes.stride = w + kPad;
  const size_t np = size_t(planes.stride) * size_t(h);
  planes.L.assign(np, kFar);
  planes.u.assign(np, kFar);
  planes.v.assign(np, kFar);
  const float invHr = float(1.0 / hr);
  size_t q = 0;  // planes index of pixel i (row by row, skipping the padding)
  int x = 0;
  auto put = [&](size_t, float L, float u, float v) {
    planes.L[q] = L * invHr;
    planes.u[q] = u * invHr;
    planes.v[q] = v * invHr;
    ++q;
    if (++x == w) {
      x = 0;
      q += size_t(kPad);
    }
  };
  if (colour == 0) {
    edisonLuv(photo, put);
  } else {
    std::vector<float> luv;
    toLuv(photo, luv);
    for (size_t i = 0; i < n; ++i) put(i, luv[3 * i], luv[3 * i + 1], luv[3 * i + 2]);
  }

  // Synergy (Christoudias, Georgescu & Meer 2002, section 3): the edge
  // weight map w from the confidence and rank maps (edges.h); the filter
  // weighs each pixel by 1 - w, fusion respects borders of mean w >= the
  // threshold.
  std::vector<float> edgeWeight;
  if (synergy) {
    auto maps = edgeConfidence(photo, edgeRadius);
    if (!maps.isOk()) return maps.status();
    edgeWeight = edgeWeights(maps.value(), mixture);
    planes.weight.assign(np, 0.0f);
    for (size_t i = 0; i < n; ++i) planes.weight[planes.at(i)] = 1.0f - edgeWeight[i];
  }

  // Stage 2: filtering.
  std::vector<float> mode;
  meanShiftFilter(planes, hs, hr, speed, mode);
  // The planes (144 MB at 12 MP) and, after stage 3, the modes are not used
  // again: freed now, the later stages' buffers can take their place, and
  // the peak is lower.
  planes = RangePlanes();

  // Stages 3-5: components, then fusion and pruning on their adjacency.
  Regions R;
  connectModes(w, h, mode, kConnectLuv / hr, R);
  mode = std::vector<float>();
  Adjacency A;
  buildAdjacency(w, h, R.labels, R.count, A);
  std::vector<int32_t> toRegion(size_t(R.count));
  for (int i = 0; i < R.count; ++i) toRegion[size_t(i)] = i;
  if (synergy) {
    const std::vector<BorderSum> borders = borderSums(w, h, R.labels, edgeWeight);
    fuseModes(kBrightL / hr, R, A, toRegion, &borders, edgeThreshold);
  } else {
    fuseModes(kBrightL / hr, R, A, toRegion);
  }
  if (minRegion > 1) pruneSmall(minRegion, R, A, toRegion);

  // Every region is 4-connected (components of 4-neighbours, joined only to
  // 4-adjacent ones) and the ids follow the regions' first pixels (see
  // applyUnions), so this is already relabelConnected's labelling.
  LabelImage out;
  out.width = w;
  out.height = h;
  out.labels.swap(R.labels);
  for (auto& l : out.labels) l = toRegion[size_t(l)];
  out.numRegions = R.count;
  return out;
}

}  // namespace wt
