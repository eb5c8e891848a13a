// planar.cpp - a flat-colour picture as a planar map of shared smooth
// boundaries: crack chains between junctions, smoothed once, rasterised by
// colour differences, written as one SVG path per colour. See vector/planar.h.
#include "wholetone/vector/planar.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "wholetone/core/sort.h"
#include "wholetone/vector/raster.h"
#include "wholetone/vector/svg.h"

namespace wt {

namespace {

// Directions on the vertex lattice (y down): 0 = +x, 1 = +y, 2 = -x, 3 = -y.
constexpr int kDx[4] = {1, 0, -1, 0};
constexpr int kDy[4] = {0, 1, 0, -1};

class CrackGraph {
 public:
  CrackGraph(int w, int h, const std::vector<int32_t>& colour)
      : W_(w),
        H_(h),
        colour_(colour),
        usedH_(size_t(h + 1) * size_t(w), 0),
        usedV_(size_t(h) * size_t(w + 1), 0) {}

  int col(int x, int y) const {
    return x < 0 || y < 0 || x >= W_ || y >= H_ ? -1 : colour_[size_t(y) * size_t(W_) + size_t(x)];
  }
  // Whether the crack from vertex (x, y) in direction d exists.
  bool crack(int x, int y, int d) const {
    switch (d) {
      case 0: return x < W_ && col(x, y - 1) != col(x, y);
      case 1: return y < H_ && col(x - 1, y) != col(x, y);
      case 2: return x > 0 && col(x - 1, y - 1) != col(x - 1, y);
      default: return y > 0 && col(x - 1, y - 1) != col(x, y - 1);
    }
  }
  // The colours left and right of the step from (x, y) in direction d.
  void sides(int x, int y, int d, int& left, int& right) const {
    switch (d) {
      case 0: left = col(x, y - 1), right = col(x, y); break;
      case 1: left = col(x, y), right = col(x - 1, y); break;
      case 2: left = col(x - 1, y), right = col(x - 1, y - 1); break;
      default: left = col(x - 1, y - 1), right = col(x, y - 1); break;
    }
  }
  uint8_t& used(int x, int y, int d) {
    switch (d) {
      case 0: return usedH_[size_t(y) * size_t(W_) + size_t(x)];
      case 1: return usedV_[size_t(y) * size_t(W_ + 1) + size_t(x)];
      case 2: return usedH_[size_t(y) * size_t(W_) + size_t(x - 1)];
      default: return usedV_[size_t(y - 1) * size_t(W_ + 1) + size_t(x)];
    }
  }
  int degree(int x, int y) const {
    int n = 0;
    for (int d = 0; d < 4; ++d) n += crack(x, y, d) ? 1 : 0;
    return n;
  }
  bool junction(int x, int y) const {
    if ((x == 0 || x == W_) && (y == 0 || y == H_)) return true;
    return degree(x, y) >= 3;
  }

  // Walks from (x, y) in direction d until a junction (or back to the start).
  void walk(int x, int y, int d, bool fromJunction, std::vector<IPoint>& pts, bool& closed,
            int& left, int& right) {
    pts.clear();
    pts.push_back({x, y});
    sides(x, y, d, left, right);
    const int x0 = x, y0 = y;
    closed = false;
    for (;;) {
      used(x, y, d) = 1;
      x += kDx[d], y += kDy[d];
      if (x == x0 && y == y0) {
        closed = !fromJunction;
        if (!closed) pts.push_back({x, y});
        return;
      }
      pts.push_back({x, y});
      if (junction(x, y)) return;
      // A vertex of degree 2: the crack that is not the way back.
      const int back = (d + 2) & 3;
      int next = -1;
      for (int e = 0; e < 4; ++e)
        if (e != back && crack(x, y, e)) next = e;
      if (next < 0 || used(x, y, next)) return;
      d = next;
    }
  }

 private:
  int W_, H_;
  const std::vector<int32_t>& colour_;
  std::vector<uint8_t> usedH_, usedV_;
};

}  // namespace

Outline reverseOutline(const Outline& o) {
  Outline r;
  r.closed = o.closed;
  const size_t n = o.segments.size();
  r.start = n ? o.segments[n - 1].c[2] : o.start;
  r.segments.reserve(n);
  for (size_t i = n; i-- > 0;) {
    const Segment& s = o.segments[i];
    const Point2 from = i ? o.segments[i - 1].c[2] : o.start;
    Segment t = s;
    if (s.kind == SegmentKind::Curve) t.c[0] = s.c[1], t.c[1] = s.c[0];
    t.c[2] = from;
    r.segments.push_back(t);
  }
  return r;
}

Result<ColourMapVector> vectorizeColourMap(const ImageRGBA8& pic, const TraceOptions& o) {
  const int W = pic.width, H = pic.height;
  if (W <= 0 || H <= 0 || pic.pixels.size() != pic.size() * 4)
    return invalidArgument("colour map: the picture has no pixels or a buffer of the wrong size");
  WT_RETURN_IF_ERROR(validateTraceOptions(o));
  ColourMapVector m;
  m.width = W, m.height = H;
  // Colour indices in order of 24-bit value.
  const size_t N = pic.size();
  std::vector<uint32_t> packed(N);
  for (size_t i = 0; i < N; ++i) {
    const uint8_t* p = &pic.pixels[4 * i];
    packed[i] = (uint32_t(p[0]) << 16) | (uint32_t(p[1]) << 8) | p[2];
  }
  std::vector<uint32_t> distinct = packed;
  stableSort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  std::vector<int32_t> colour(N);
  m.area.assign(distinct.size(), 0);
  for (size_t i = 0; i < N; ++i) {
    const int32_t c =
        int32_t(std::lower_bound(distinct.begin(), distinct.end(), packed[i]) - distinct.begin());
    colour[i] = c;
    m.area[size_t(c)]++;
  }
  packed = {};
  for (uint32_t v : distinct) m.colours.push_back({uint8_t(v >> 16), uint8_t(v >> 8), uint8_t(v)});

  CrackGraph g(W, H, colour);
  std::vector<IPoint> pts;
  auto emit = [&](bool closed, int left, int right) {
    ColourChain ch;
    ch.left = left, ch.right = right;
    if (left < 0 || right < 0) {
      // Along the border: straight from junction to junction.
      ch.outline.closed = false;
      ch.outline.start = {double(pts.front().x), double(pts.front().y)};
      Segment s;
      s.kind = SegmentKind::Line;
      s.c[2] = {double(pts.back().x), double(pts.back().y)};
      ch.outline.segments.push_back(s);
    } else {
      ch.outline = fitLatticePath(pts, closed, o);
    }
    m.chains.push_back(std::move(ch));
  };
  bool closed = false;
  int left = -1, right = -1;
  // Chains from every junction, in raster order of the vertices.
  for (int y = 0; y <= H; ++y)
    for (int x = 0; x <= W; ++x) {
      if (!g.junction(x, y)) continue;
      for (int d = 0; d < 4; ++d) {
        if (!g.crack(x, y, d) || g.used(x, y, d)) continue;
        g.walk(x, y, d, true, pts, closed, left, right);
        emit(false, left, right);
      }
    }
  // The closed loops that meet no junction, from their first crack in raster order.
  for (int y = 0; y <= H; ++y)
    for (int x = 0; x <= W; ++x)
      for (int d = 0; d < 2; ++d) {
        if (!g.crack(x, y, d) || g.used(x, y, d)) continue;
        g.walk(x, y, d, false, pts, closed, left, right);
        emit(closed, left, right);
      }
  return m;
}

Result<ImageRGBA8> rasterizeColourMap(const ColourMapVector& m, int outW, int outH,
                                      bool antialias) {
  WT_RETURN_IF_ERROR(checkOutputSize(outW, outH));
  if (m.width <= 0 || m.height <= 0) return invalidArgument("colour map: no size");
  const double sx = double(outW) / m.width, sy = double(outH) / m.height;
  ScanlineAccumulator<3> acc(0, 0, outW, outH, antialias);
  std::vector<Point2> pts;
  const int nc = int(m.colours.size());
  auto value = [&](int c, int k) -> double {
    if (c < 0 || c >= nc) return 0;
    const Rgb8& v = m.colours[size_t(c)];
    return k == 0 ? v.r : (k == 1 ? v.g : v.b);
  };
  for (const ColourChain& ch : m.chains) {
    // Crossing the chain in +x while it runs down goes from its right to its left.
    double v[3];
    for (int k = 0; k < 3; ++k) v[k] = value(ch.left, k) - value(ch.right, k);
    if (v[0] == 0 && v[1] == 0 && v[2] == 0) continue;
    pts.clear();
    flattenOutline(ch.outline, sx, sy, pts);
    if (ch.outline.closed) {
      acc.addPolygon(pts, v);
    } else {
      for (size_t k = 0; k + 1 < pts.size(); ++k) acc.addEdge(pts[k], pts[k + 1], v);
    }
  }
  ImageRGBA8 out;
  out.width = outW, out.height = outH;
  out.pixels.assign(size_t(outW) * size_t(outH) * 4, 255);
  acc.sweep([&](int y, const double* v) {
    uint8_t* row = &out.pixels[size_t(y) * size_t(outW) * 4];
    for (size_t i = 0; i < size_t(outW); ++i)
      for (size_t k = 0; k < 3; ++k) {
        const double c = std::floor(v[3 * i + k] + 0.5);
        row[4 * i + k] = uint8_t(c < 0 ? 0 : (c > 255 ? 255 : c));
      }
  });
  return out;
}

Result<std::string> colourMapSvg(const ColourMapVector& m, int outW, int outH,
                                 const ImageRGBA8& underlay, double physicalWidthMm) {
  WT_RETURN_IF_ERROR(checkOutputSize(outW, outH));
  if (m.width <= 0 || m.height <= 0) return invalidArgument("colour map: no size");
  if (!(physicalWidthMm >= 0) || !std::isfinite(physicalWidthMm))
    return invalidArgument("physical-width must be a finite number >= 0");
  const double sx = double(outW) / m.width, sy = double(outH) / m.height;
  const int nc = int(m.colours.size());
  // Half chains: each chain forward for the colour on its right, reversed
  // for the colour on its left, keyed (colour, start vertex).
  struct Half {
    int colour;
    int64_t from, to;
    int chain;
    bool reversed;
  };
  const int64_t VW = int64_t(m.width) + 1;
  auto key = [&](const Point2& p) { return int64_t(std::llround(p.y)) * VW + std::llround(p.x); };
  std::vector<Half> halves;
  for (size_t i = 0; i < m.chains.size(); ++i) {
    const ColourChain& ch = m.chains[i];
    const Outline& o = ch.outline;
    const Point2 end = o.segments.empty() ? o.start : o.segments.back().c[2];
    // Closed loops match nothing else (a key no vertex has).
    const int64_t a = o.closed ? -1 - int64_t(i) : key(o.start), b = o.closed ? a : key(end);
    if (ch.right >= 0 && ch.right < nc) halves.push_back({ch.right, a, b, int(i), false});
    if (ch.left >= 0 && ch.left < nc) halves.push_back({ch.left, b, a, int(i), true});
  }
  stableSort(halves.begin(), halves.end(), [](const Half& p, const Half& q) {
    return p.colour != q.colour ? p.colour < q.colour : p.from < q.from;
  });
  // Colours largest first (ties by index).
  std::vector<int> order(static_cast<size_t>(nc));
  for (int c = 0; c < nc; ++c) order[size_t(c)] = c;
  stableSort(order.begin(), order.end(),
             [&](int p, int q) { return m.area[size_t(p)] > m.area[size_t(q)]; });
  std::vector<uint8_t> used(halves.size(), 0);
  std::vector<SvgFill> fills;
  for (int c : order) {
    auto lo = std::lower_bound(halves.begin(), halves.end(), c,
                               [](const Half& h, int col) { return h.colour < col; });
    auto hi = std::upper_bound(lo, halves.end(), c,
                               [](int col, const Half& h) { return col < h.colour; });
    if (lo == hi) continue;
    SvgFill f;
    f.colour = m.colours[size_t(c)];
    const size_t b = size_t(lo - halves.begin()), e = size_t(hi - halves.begin());
    auto oriented = [&](const Half& h) {
      const Outline& src = m.chains[size_t(h.chain)].outline;
      return h.reversed ? reverseOutline(src) : src;
    };
    for (size_t i = b; i < e; ++i) {
      if (used[i]) continue;
      // One loop: follow the half chains of this colour from vertex to vertex.
      Outline loop;
      loop.closed = true;
      const Half& first = halves[i];
      Outline part = oriented(first);
      loop.start = part.start;
      loop.segments = std::move(part.segments);
      used[i] = 1;
      int64_t at = first.to;
      while (at != first.from) {
        auto it =
            std::lower_bound(halves.begin() + std::ptrdiff_t(b), halves.begin() + std::ptrdiff_t(e),
                             at, [](const Half& h, int64_t v) { return h.from < v; });
        size_t k = size_t(it - halves.begin());
        while (k < e && halves[k].from == at && used[k]) ++k;
        if (k >= e || halves[k].from != at) break;  // cannot happen: every vertex balances
        used[k] = 1;
        part = oriented(halves[k]);
        loop.segments.insert(loop.segments.end(), part.segments.begin(), part.segments.end());
        at = halves[k].to;
      }
      // Scale to the out size (exactly 1 at the source size: nothing moves).
      if (sx != 1 || sy != 1) {
        loop.start.x *= sx, loop.start.y *= sy;
        for (Segment& s : loop.segments)
          for (Point2& p : s.c) p.x *= sx, p.y *= sy;
      }
      f.outlines.push_back(std::move(loop));
    }
    fills.push_back(std::move(f));
  }
  return writeFillsSvg(outW, outH, fills, underlay, 2, Rgb8{255, 255, 255}, physicalWidthMm);
}

}  // namespace wt
