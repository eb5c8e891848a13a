// edge_lines.cpp - crack chains between same-coloured, high-contrast regions
// (Xu & Kaplan 2008, section 5); see edge_lines.h.
#include "wholetone/threshold/edge_lines.h"

#include <algorithm>
#include <string>

#include "wholetone/core/sort.h"

namespace wt {

Result<std::vector<EdgeChain>> findEdgeChains(const LabelImage& labels, const RegionGraph& g,
                                              const std::vector<uint8_t>& black, double threshold) {
  const int W = labels.width, H = labels.height;
  if (W != g.width || H != g.height)
    return invalidArgument("edge lines: labels " + std::to_string(W) + "x" + std::to_string(H) +
                           " but graph " + std::to_string(g.width) + "x" +
                           std::to_string(g.height));
  if (labels.labels.size() != labels.size())
    return invalidArgument("edge lines: label image size does not match its pixels");
  if (black.size() != size_t(g.numRegions))
    return invalidArgument("edge lines: " + std::to_string(black.size()) + " black flags for " +
                           std::to_string(g.numRegions) + " regions");
  std::vector<EdgeChain> out;
  // Selected pairs, keyed a * numRegions + b (edges are sorted by (a, b)).
  std::vector<int64_t> keys;
  std::vector<uint8_t> involved(size_t(g.numRegions), 0);
  for (const RegionEdge& e : g.edges) {
    if (e.a < 0 || e.b >= g.numRegions || e.a >= e.b)
      return invalidArgument("edge lines: graph edge (" + std::to_string(e.a) + ", " +
                             std::to_string(e.b) + ") out of range");
    if (e.d > threshold && (black[size_t(e.a)] != 0) == (black[size_t(e.b)] != 0)) {
      keys.push_back(int64_t(e.a) * g.numRegions + e.b);
      involved[size_t(e.a)] = involved[size_t(e.b)] = 1;
    }
  }
  if (keys.empty()) return out;
  stableSort(keys.begin(), keys.end());
  // Cracks as (pair index, vertex u, vertex v), vertices keyed y * (W + 1) + x.
  struct Crack {
    int pair;
    int64_t u, v;
  };
  std::vector<Crack> cracks;
  const int64_t VW = W + 1;
  auto pairOf = [&](int la, int lb) -> int {
    if (!involved[size_t(la)] || !involved[size_t(lb)]) return -1;
    int64_t k = la < lb ? int64_t(la) * g.numRegions + lb : int64_t(lb) * g.numRegions + la;
    auto it = std::lower_bound(keys.begin(), keys.end(), k);
    return it != keys.end() && *it == k ? int(it - keys.begin()) : -1;
  };
  for (int y = 0; y < H; ++y) {
    const int32_t* row = &labels.labels[size_t(y) * size_t(W)];
    const int32_t* next = y + 1 < H ? row + W : nullptr;
    for (int x = 0; x < W; ++x) {
      int la = row[x];
      if (la < 0 || la >= g.numRegions)
        return invalidArgument("edge lines: label " + std::to_string(la) + " at (" +
                               std::to_string(x) + ", " + std::to_string(y) + ") out of range");
      if (x + 1 < W && row[x + 1] != la) {
        int p = pairOf(la, row[x + 1]);
        if (p >= 0) cracks.push_back({p, y * VW + x + 1, (y + 1) * VW + x + 1});
      }
      if (next && next[x] != la) {
        int p = pairOf(la, next[x]);
        if (p >= 0) cracks.push_back({p, (y + 1) * VW + x, (y + 1) * VW + x + 1});
      }
    }
  }
  stableSort(cracks.begin(), cracks.end(),
             [](const Crack& p, const Crack& q) { return p.pair < q.pair; });
  // Per pair: incidence list (vertex, crack) sorted by vertex; chains start
  // at vertices whose degree is not 2, then the remaining loops.
  struct Inc {
    int64_t vtx;
    int crack;
  };
  std::vector<Inc> inc;
  std::vector<uint8_t> used;
  for (size_t s = 0; s < cracks.size();) {
    size_t e = s;
    while (e < cracks.size() && cracks[e].pair == cracks[s].pair) ++e;
    const int pair = cracks[s].pair;
    inc.clear();
    for (size_t k = s; k < e; ++k) {
      inc.push_back({cracks[k].u, int(k - s)});
      inc.push_back({cracks[k].v, int(k - s)});
    }
    // Equal incidences are identical (vertex and crack are all they have).
    stableSort(inc.begin(), inc.end(), [](const Inc& p, const Inc& q) {
      return p.vtx != q.vtx ? p.vtx < q.vtx : p.crack < q.crack;
    });
    used.assign(e - s, 0);
    auto range = [&](int64_t v, size_t& lo, size_t& hi) {
      lo = size_t(std::lower_bound(inc.begin(), inc.end(), v,
                                   [](const Inc& p, int64_t x) { return p.vtx < x; }) -
                  inc.begin());
      hi = lo;
      while (hi < inc.size() && inc[hi].vtx == v) ++hi;
    };
    const int a = int(keys[size_t(pair)] / g.numRegions),
              b = int(keys[size_t(pair)] % g.numRegions);
    auto walk = [&](int64_t start, int firstCrack) {
      EdgeChain ch;
      ch.a = a, ch.b = b, ch.white = black[size_t(a)] != 0;
      int64_t v = start;
      int c = firstCrack;
      ch.points.push_back({int32_t(v % VW), int32_t(v / VW)});
      while (true) {
        used[size_t(c)] = 1;
        const Crack& ck = cracks[s + size_t(c)];
        v = ck.u == v ? ck.v : ck.u;
        if (v == start) {
          ch.closed = true;
          break;
        }
        ch.points.push_back({int32_t(v % VW), int32_t(v / VW)});
        size_t lo, hi;
        range(v, lo, hi);
        if (hi - lo != 2) break;  // an end or a junction
        int nc = inc[lo].crack == c ? inc[lo + 1].crack : inc[lo].crack;
        if (used[size_t(nc)]) break;
        c = nc;
      }
      out.push_back(std::move(ch));
    };
    for (size_t k = 0; k < inc.size();) {
      size_t hi = k;
      while (hi < inc.size() && inc[hi].vtx == inc[k].vtx) ++hi;
      if (hi - k != 2)
        for (size_t t = k; t < hi; ++t)
          if (!used[size_t(inc[t].crack)]) walk(inc[t].vtx, inc[t].crack);
      k = hi;
    }
    for (size_t k = 0; k < inc.size(); ++k)
      if (!used[size_t(inc[k].crack)]) walk(inc[k].vtx, inc[k].crack);
    s = e;
  }
  return out;
}

std::vector<StrokedOutline> fitEdgeLines(const std::vector<EdgeChain>& chains,
                                         const TraceOptions& o) {
  std::vector<StrokedOutline> out;
  out.reserve(chains.size());
  for (const auto& ch : chains) {
    StrokedOutline s;
    s.white = ch.white;
    s.outline = fitLatticePath(ch.points, ch.closed, o);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace wt
