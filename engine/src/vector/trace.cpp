// trace.cpp - Selinger 2003 tracer; see trace.h. Stages are marked with the
// section of "Potrace: a polygon-based tracing algorithm" they implement.
#include "wholetone/vector/trace.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "wholetone/core/stopwatch.h"

namespace wt {

namespace {

inline double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }
inline Point2 lerp(const Point2& a, const Point2& b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
}
inline Point2 mid(const Point2& a, const Point2& b) {
  return {0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
}

}  // namespace

int64_t Tracing::segmentCount() const {
  int64_t n = 0;
  for (const auto& p : paths) n += int64_t(p.outline.segments.size());
  return n;
}

TraceOptions traceOptionsFromParams(const ParamSet& params) {
  TraceOptions o;
  o.turdSize = params.getInt("turdsize");
  o.alphaMax = params.get("alphamax");
  o.optTolerance = params.get("opttolerance");
  const std::string tp = params.getChoice("turn-policy");
  if (tp == "majority")
    o.turnPolicy = TurnPolicy::Majority;
  else if (tp == "black")
    o.turnPolicy = TurnPolicy::Black;
  else if (tp == "white")
    o.turnPolicy = TurnPolicy::White;
  else
    o.turnPolicy = TurnPolicy::Minority;
  return o;
}

Status validateTraceOptions(const TraceOptions& o) {
  if (o.turdSize < 0) return invalidArgument("turdsize must be >= 0");
  if (!(o.alphaMax >= 0) || !std::isfinite(o.alphaMax))
    return invalidArgument("alphamax must be a finite number >= 0");
  if (!(o.optTolerance >= 0) || !std::isfinite(o.optTolerance))
    return invalidArgument("opttolerance must be a finite number >= 0");
  return Status::ok();
}

Bitmap thresholdHalf(int width, int height, const std::vector<uint8_t>& rgba) {
  Bitmap bm;
  bm.width = width;
  bm.height = height;
  bm.bits.assign(bm.size(), 0);
  for (size_t i = 0; i < bm.size(); ++i) {
    const uint8_t* p = &rgba[i * 4];
    // Rec. 709 luma in integer arithmetic, composited over white.
    int lum = (2126 * p[0] + 7152 * p[1] + 722 * p[2]) / 10000;
    int v = (lum * p[3] + 255 * (255 - p[3])) / 255;
    bm.bits[i] = v < 128 ? 1 : 0;
  }
  return bm;
}

// ============================================================================
// Section 2.1: decomposition into paths.
//
// Every pixel crack between a black and a white pixel is followed exactly
// once, always with black on the right-hand side (screen coordinates), so
// outer boundaries run clockwise and holes anticlockwise (potrace's
// outlines run the other way round; traceBitmap fits in potrace's direction
// and reverses at the end). A path is started at its first crack in raster
// order (the top crack of its top-left pixel), so the start point is a
// corner, and paths are found in the order potrace finds them. Ambiguous
// vertices (2x2 checkerboards) are resolved by the turn policy; minority and
// majority look at the neighbourhood as potrace does (see decomposePaths).
// ============================================================================
namespace {

// Bounds-checked pixel access; outside the image is white.
struct PixelReader {
  const uint8_t* bits;
  int w, h;
  bool at(int x, int y) const {
    return unsigned(x) < unsigned(w) && unsigned(y) < unsigned(h) &&
           bits[size_t(y) * size_t(w) + size_t(x)] != 0;
  }
};

// The horizontal boundary cracks, row by row (CSR): crack (x, Y) separates
// pixel rows Y-1 and Y. Each carries the id of the path that owns it (-1
// until traced). Sized by the number of boundary cracks, not the image.
struct CrackIndex {
  std::vector<int32_t> rowStart, xs, ids;
  void build(const Bitmap& bm) {
    const int W = bm.width, H = bm.height;
    rowStart.assign(size_t(H) + 2, 0);
    xs.clear();
    xs.reserve(size_t(W + H) * 4);
    const std::vector<uint8_t> zero(size_t(W), 0);
    const size_t words = size_t(W) / 8;
    for (int Y = 0; Y <= H; ++Y) {
      rowStart[size_t(Y)] = int32_t(xs.size());
      const uint8_t* a = Y > 0 ? &bm.bits[size_t(Y - 1) * size_t(W)] : zero.data();
      const uint8_t* b = Y < H ? &bm.bits[size_t(Y) * size_t(W)] : zero.data();
      // Eight pixel pairs at a time; most words are equal in both rows.
      for (size_t k = 0; k < words; ++k) {
        uint64_t wa, wb;
        std::memcpy(&wa, a + 8 * k, 8);
        std::memcpy(&wb, b + 8 * k, 8);
        if (wa == wb) continue;
        for (int x = int(8 * k); x < int(8 * k + 8); ++x)
          if ((a[x] != 0) != (b[x] != 0)) xs.push_back(x);
      }
      for (int x = int(8 * words); x < W; ++x)
        if ((a[x] != 0) != (b[x] != 0)) xs.push_back(x);
    }
    rowStart[size_t(H) + 1] = int32_t(xs.size());
    ids.assign(xs.size(), -1);
  }
  size_t index(int x, int Y) const {
    auto b = xs.begin() + rowStart[size_t(Y)], e = xs.begin() + rowStart[size_t(Y) + 1];
    return size_t(std::lower_bound(b, e, x) - xs.begin());
  }
  int32_t& id(int x, int Y) { return ids[index(x, Y)]; }
};

// The working copy of the minority/majority policies, kept as the bitmap
// and a plane of inversion bits, one per pixel, 64 to a word (a full byte
// copy of a large image costs more in fresh memory pages than the whole
// decomposition).
struct BitPlane {
  const uint8_t* orig = nullptr;
  int w = 0, h = 0, words = 0;
  std::vector<uint64_t> bits;
  void init(const Bitmap& bm) {
    orig = bm.bits.data();
    w = bm.width, h = bm.height, words = (w + 63) / 64;
    bits.assign(size_t(words) * size_t(h), 0);
  }
  // The working copy's pixel: the bitmap's, inverted where flipped.
  bool at(int x, int y) const {
    if (unsigned(x) >= unsigned(w) || unsigned(y) >= unsigned(h)) return false;
    const bool flipped = (bits[size_t(y) * size_t(words) + size_t(x >> 6)] >> (x & 63)) & 1;
    return (orig[size_t(y) * size_t(w) + size_t(x)] != 0) != flipped;
  }
  // Inverts pixels x0..x1-1 of row y.
  void flip(int y, int x0, int x1) {
    uint64_t* row = &bits[size_t(y) * size_t(words)];
    int k0 = x0 >> 6, k1 = x1 >> 6;
    uint64_t m0 = ~uint64_t(0) << (x0 & 63), m1 = (x1 & 63) ? ~(~uint64_t(0) << (x1 & 63)) : 0;
    if (k0 == k1) {
      row[k0] ^= m0 & m1;
      return;
    }
    row[k0] ^= m0;
    for (int k = k0 + 1; k < k1; ++k) row[k] = ~row[k];
    if (m1) row[k1] ^= m1;
  }
};

// Black minus white pixels on the ring of "radius" r around vertex (x, y):
// the border of the pixel square x-r..x+r-1, y-r..y+r-1 (the inner rings
// were looked at already). Outside the image counts as white.
int ringBalance(const BitPlane& pb, int x, int y, int r) {
  auto px = [&](int xx, int yy) { return pb.at(xx, yy) ? 1 : -1; };
  int s = 0;
  for (int xx = x - r; xx < x + r; ++xx) s += px(xx, y - r) + px(xx, y + r - 1);
  for (int yy = y - r + 1; yy < y + r - 1; ++yy) s += px(x - r, yy) + px(x + r - 1, yy);
  return s;
}

// True when black is the strict majority on the first unbalanced ring of
// radius 2, 3 or 4 around vertex (x, y) (a tie everywhere: false).
bool blackMajority(const BitPlane& pb, int x, int y) {
  for (int r = 2; r <= 4; ++r) {
    int s = ringBalance(pb, x, y, r);
    if (s != 0) return s > 0;
  }
  return false;
}

// Inverts, in `work`, the pixels enclosed by the closed lattice path `pts`:
// each vertical step flips its pixel row from the step to a reference
// column, and the flips outside the path cancel in pairs.
void xorInterior(BitPlane& work, const std::vector<IPoint>& pts) {
  const size_t n = pts.size();
  const int xa = pts[0].x;
  for (size_t k = 0; k < n; ++k) {
    const IPoint& p = pts[k];
    const IPoint& q = pts[k + 1 < n ? k + 1 : 0];
    if (p.x != q.x || p.x == xa) continue;
    work.flip(std::min(p.y, q.y), std::min(p.x, xa), std::max(p.x, xa));
  }
}

}  // namespace

Result<std::vector<LatticePath>> decomposePaths(const Bitmap& bm, int turdSize, TurnPolicy policy) {
  if (bm.width < 0 || bm.height < 0 || bm.bits.size() != bm.size())
    return invalidArgument("trace: bitmap size " + std::to_string(bm.width) + "x" +
                           std::to_string(bm.height) + " does not match its " +
                           std::to_string(bm.bits.size()) + " pixels");
  if (turdSize < 0) return invalidArgument("turdsize must be >= 0");
  const int W = bm.width, H = bm.height;
  std::vector<LatticePath> out;
  if (W == 0 || H == 0) return out;
  PixelReader pb{bm.bits.data(), W, H};
  CrackIndex cracks;
  cracks.build(bm);
  // The minority and majority policies look at the neighbourhood of an
  // ambiguous vertex as potrace does: in a working copy of the bitmap in
  // which the inside of every path traced so far is inverted (so the path
  // being traced always has "black" inside), the first path to reach the
  // vertex deciding for both. `decided` keeps that decision at the vertex's
  // right-hand horizontal crack (0: not yet, 1: apart, 2: connected).
  const bool byNeighbourhood = policy == TurnPolicy::Minority || policy == TurnPolicy::Majority;
  BitPlane work;
  std::vector<uint8_t> decided;
  if (byNeighbourhood) {
    work.init(bm);
    decided.assign(cracks.xs.size(), 0);
  }
  // All traced paths, kept or not (a dropped hole still names its parent).
  struct Rec {
    int parentAll;  // for holes: index (into all) of the outer path
    int outIndex;   // index in `out`, or -1 when dropped
  };
  std::vector<Rec> all;
  std::vector<IPoint> pts;

  for (int Y = 0; Y <= H; ++Y) {
    for (int ci = cracks.rowStart[size_t(Y)]; ci < cracks.rowStart[size_t(Y) + 1]; ++ci) {
      if (cracks.ids[size_t(ci)] >= 0) continue;
      const int x = cracks.xs[size_t(ci)];
      const bool above = pb.at(x, Y - 1);
      const int id = int(all.size());
      const bool hole = above;  // black above, white below: top crack of a hole
      // Walk with black on the right. Directions: 0 +x, 1 +y, 2 -x, 3 -y.
      static const int kDx[4] = {1, 0, -1, 0}, kDy[4] = {0, 1, 0, -1};
      int px, py, dir;
      if (!hole) {
        px = x, py = Y, dir = 0;
      } else {
        px = x + 1, py = Y, dir = 2;
      }
      const int sx = px, sy = py, sdir = dir;
      pts.clear();
      int64_t area2 = 0;
      do {
        pts.push_back({px, py});
        if (dir == 0)
          cracks.id(px, py) = id;
        else if (dir == 2)
          cracks.id(px - 1, py) = id;
        int nx = px + kDx[dir], ny = py + kDy[dir];
        area2 += int64_t(px) * ny - int64_t(nx) * py;
        px = nx, py = ny;
        // Pixels ahead of vertex (px, py) in direction dir: ahead-right and
        // ahead-left. Pixel (i, j) has corners (i, j)..(i+1, j+1).
        bool ar, al;
        switch (dir) {
          case 0:
            ar = pb.at(px, py);
            al = pb.at(px, py - 1);
            break;
          case 1:
            ar = pb.at(px - 1, py);
            al = pb.at(px, py);
            break;
          case 2:
            ar = pb.at(px - 1, py - 1);
            al = pb.at(px - 1, py);
            break;
          default:
            ar = pb.at(px, py - 1);
            al = pb.at(px - 1, py - 1);
            break;
        }
        if (ar && !al) {
          // straight on
        } else if (!ar && !al) {
          dir = (dir + 1) & 3;  // turn right
        } else if (ar && al) {
          dir = (dir + 3) & 3;  // turn left
        } else {
          // ambiguous: turning left connects the diagonal black pixels
          bool connect = policy == TurnPolicy::Black;
          if (byNeighbourhood) {
            uint8_t& d = decided[cracks.index(px, py)];
            if (d == 0) {
              // In the working copy this path's own colour is "black": the
              // minority policy joins it diagonally unless it is the
              // majority there (ties count as a white majority).
              const bool ownMajority = blackMajority(work, px, py);
              const bool joinOwn = policy == TurnPolicy::Minority ? !ownMajority : ownMajority;
              d = joinOwn != hole ? 2 : 1;  // a hole's own colour is white
            }
            connect = d == 2;
          }
          dir = connect ? (dir + 3) & 3 : (dir + 1) & 3;
        }
      } while (!(px == sx && py == sy && dir == sdir));
      if (byNeighbourhood) xorInterior(work, pts);
      const int64_t area = (area2 < 0 ? -area2 : area2) / 2;
      Rec rec{-1, -1};
      if (hole) {
        // The black pixel above the start crack belongs to the component
        // around this hole; walk up its column to that component's top
        // crack, which lies on a path traced earlier (a smaller Y).
        int yy = Y - 1;
        while (yy > 0 && pb.at(x, yy - 1)) --yy;
        int other = cracks.id(x, yy);
        rec.parentAll = all[size_t(other)].parentAll >= 0 ? all[size_t(other)].parentAll : other;
      }
      if (area > turdSize) {
        LatticePath lp;
        if (hole) {
          // Start at the hole's top-left corner (a polygon vertex for sure).
          lp.points.assign(pts.begin() + 1, pts.end());
          lp.points.push_back(pts[0]);
        } else {
          lp.points = pts;
        }
        lp.area = area;
        lp.hole = hole;
        if (hole) {
          int parentOut = all[size_t(rec.parentAll)].outIndex;
          if (parentOut < 0) {
            // Unreachable by area (a hole is smaller than its outline), but
            // never emit a hole without its outline.
            all.push_back(rec);
            continue;
          }
          lp.parent = parentOut;
        }
        rec.outIndex = int(out.size());
        out.push_back(std::move(lp));
      }
      all.push_back(rec);
    }
  }
  return out;
}

// ============================================================================
// Section 2.2: polygons. 2.2.1 straight paths and possible segments, 2.2.2 to
// 2.2.4 the optimal polygon (fewest segments, then least penalty).
// ============================================================================
namespace {

// Prefix sums over points 0..N (N = number of steps; closed paths repeat
// point 0 as point N), relative to point 0 for numerical range.
struct Sums {
  std::vector<double> x, y, xx, xy, yy;
  void build(const std::vector<IPoint>& P, int N, bool closed) {
    x.assign(size_t(N) + 2, 0), y = x, xx = x, xy = x, yy = x;
    const double ox = P[0].x, oy = P[0].y;
    for (int k = 0; k <= N; ++k) {
      const IPoint& p = P[size_t(closed && k == N ? 0 : k)];
      double px = p.x - ox, py = p.y - oy;
      x[k + 1] = x[k] + px;
      y[k + 1] = y[k] + py;
      xx[k + 1] = xx[k] + px * px;
      xy[k + 1] = xy[k] + px * py;
      yy[k + 1] = yy[k] + py * py;
    }
  }
};

// Scratch buffers of stages 2.2 and 2.3.1, reused from path to path (large
// fresh allocations are costly).
struct PolyWork {
  std::vector<int> len, runEnd, maxJ, clip1, seg0, seg1, from;
  std::vector<double> pen;
  std::vector<IPoint> Q;
  Sums sums;
};

inline IPoint pointAt(const std::vector<IPoint>& P, int N, bool closed, int k) {
  if (closed) {
    k %= N;
    if (k < 0) k += N;
  }
  return P[size_t(k)];
}

// For each i, the largest L such that points i..i+L form a straight path:
// not all four directions occur, and for every k the chord from point i to
// point k passes within L-infinity distance 1 of every point between (the
// paper's straightness condition, with the line anchored at the first point
// and checked incrementally as a cone of admissible directions). Closed
// paths wrap, L < N.
// The two corners of the square (rx, ry) + [-1, 1]^2 (|r|_inf >= 2) that
// bound it as seen from the origin: every other corner v has
// cross(cw, v) >= 0 and cross(v, cc) >= 0. Derived for squares right of the
// origin (rx >= 2) and rotated by quarter turns for the other sides.
inline void extremeCorners(int64_t rx, int64_t ry, int64_t& cwx, int64_t& cwy, int64_t& ccx,
                           int64_t& ccy) {
  int rot = rx >= 2 ? 0 : ry >= 2 ? 1 : rx <= -2 ? 2 : 3;
  int64_t x = rx, y = ry;
  for (int k = 0; k < rot; ++k) {  // rotate by -90 degrees: (x, y) -> (y, -x)
    int64_t t = x;
    x = y, y = -t;
  }
  // Right of the origin: smallest slope (y-1)/x and largest slope (y+1)/x.
  int64_t ax = y >= 1 ? x + 1 : x - 1, ay = y - 1;
  int64_t bx = y <= -1 ? x + 1 : x - 1, by = y + 1;
  for (int k = 0; k < rot; ++k) {  // back by +90 degrees: (x, y) -> (-y, x)
    int64_t t = ax;
    ax = -ay, ay = t;
    t = bx;
    bx = -by, by = t;
  }
  cwx = ax, cwy = ay, ccx = bx, ccy = by;
}

void straightLengths(const std::vector<IPoint>& P, int N, bool closed, std::vector<int>& len,
                     std::vector<IPoint>& Q, std::vector<int>& runEnd) {
  len.assign(size_t(N) + 1, 0);
  const int last = N;  // every start point (closed and open)
  // Unrolled points (closed paths twice round) and, for each index, the end
  // of the straight run of unit steps starting there.
  const int M = closed ? 2 * N : N;
  Q.resize(size_t(M) + 1);
  for (int k = 0; k <= M; ++k) Q[size_t(k)] = P[size_t(closed ? k % N : k)];
  runEnd.resize(size_t(M) + 1);
  runEnd[size_t(M)] = M;
  if (M >= 1) runEnd[size_t(M) - 1] = M;
  for (int k = M - 2; k >= 0; --k) {
    bool same = Q[size_t(k) + 1].x - Q[size_t(k)].x == Q[size_t(k) + 2].x - Q[size_t(k) + 1].x &&
                Q[size_t(k) + 1].y - Q[size_t(k)].y == Q[size_t(k) + 2].y - Q[size_t(k) + 1].y;
    runEnd[size_t(k)] = same ? runEnd[size_t(k) + 1] : k + 1;
  }
  for (int i = 0; i < last; ++i) {
    const IPoint p0 = Q[size_t(i)];
    int dirs = 0;
    // Wedge of admissible ray directions from p0: d with cross(lo, d) >= 0
    // and cross(d, hi) >= 0.
    int64_t lox = 0, loy = 0, hix = 0, hiy = 0;
    bool constrained = false;
    const int kmax = closed ? i + N - 1 : N;
    int c = i, result = kmax;
    // Constraints are applied at the ends of runs (corners): between two
    // corners the points are collinear, so a convex wedge containing both
    // ends contains them all.
    while (true) {
      const int e = std::min(runEnd[size_t(c)], kmax);
      const int dx = Q[size_t(c) + 1].x - Q[size_t(c)].x, dy = Q[size_t(c) + 1].y - Q[size_t(c)].y;
      dirs |= dx > 0 ? 1 : dx < 0 ? 2 : dy > 0 ? 4 : 8;
      if (dirs == 15) {
        result = c;
        break;
      }
      const int64_t rx = Q[size_t(e)].x - p0.x, ry = Q[size_t(e)].y - p0.y;
      // The chord p0 -> Q[e] must lie in the wedge of every earlier
      // square, also when Q[e] is next to p0 (a path turning back near its
      // start is not straight just because its last point is close).
      bool ok = !constrained || (lox * ry - loy * rx >= 0 && rx * hiy - ry * hix >= 0);
      if (ok && std::max(std::llabs(rx), std::llabs(ry)) > 1) {
        // Narrow the wedge by this point's square (a square around a point
        // within distance 1 of p0 contains p0 and constrains nothing).
        int64_t cwx, cwy, ccx, ccy;
        extremeCorners(rx, ry, cwx, cwy, ccx, ccy);
        if (!constrained) {
          constrained = true;
          lox = cwx, loy = cwy, hix = ccx, hiy = ccy;
        } else {
          if (cwx * loy - cwy * lox < 0) lox = cwx, loy = cwy;
          if (ccx * hiy - ccy * hix > 0) hix = ccx, hiy = ccy;
        }
      }
      if (ok) {
        if (e >= kmax) {
          result = kmax;
          break;
        }
        c = e;
        continue;
      }
      // The last admissible point on the run c..e: every condition is
      // linear in the step count t along the run.
      const int64_t cx = Q[size_t(c)].x - p0.x, cy = Q[size_t(c)].y - p0.y;
      int64_t tmax = e - c - 1;
      auto limit = [&](int64_t A, int64_t B) {
        // largest t >= 0 with A + t B >= 0 (A >= 0: Q[c] passed)
        if (B >= 0) return;
        tmax = std::min(tmax, A < 0 ? 0 : A / (-B));
      };
      limit(lox * cy - loy * cx, lox * dy - loy * dx);
      limit(cx * hiy - cy * hix, int64_t(dx) * hiy - int64_t(dy) * hix);
      result = c + int(std::max<int64_t>(0, tmax));
      break;
    }
    len[size_t(i)] = result - i;
  }
  if (!closed) len[size_t(N)] = 0;
  // A straight path's subpaths count as straight too: the end reachable
  // from i never exceeds the end reachable from i+1 (two passes settle the
  // wrap-around of closed paths).
  for (int pass = 0; pass < (closed ? 2 : 1); ++pass)
    for (int i = last - 1; i >= 0; --i) {
      int next = i + 1 < last ? i + 1 : (closed ? 0 : -1);
      if (next < 0) continue;
      int endNext = next + len[size_t(next)] + (next < i ? N : 0);
      if (i + len[size_t(i)] > endNext) len[size_t(i)] = endNext - i;
    }
}

// The paper's penalty of segment (i, j): |v_j - v_i| times the RMS Euclidean
// distance of v_i..v_j from the line v_i v_j, from prefix sums in O(1). The
// second moments are taken about the segment's midpoint (as potrace does):
// the sums are exact integers, so penalties that are equal in exact
// arithmetic round alike and ties between polygons are resolved the same
// way as potrace resolves them.
inline double penalty(const Sums& s, const std::vector<IPoint>& P, int N, bool closed, int i,
                      int j) {
  const IPoint o = P[0];
  IPoint pi = pointAt(P, N, closed, i), pj = pointAt(P, N, closed, j);
  const double k = j - i + 1;
  const double sx = s.x[j + 1] - s.x[i], sy = s.y[j + 1] - s.y[i];
  const double sxx = s.xx[j + 1] - s.xx[i], sxy = s.xy[j + 1] - s.xy[i];
  const double syy = s.yy[j + 1] - s.yy[i];
  const double px = (pi.x + pj.x) / 2.0 - o.x, py = (pi.y + pj.y) / 2.0 - o.y;
  const double ny = pj.x - pi.x, nx = -(pj.y - pi.y);  // normal times |v_j - v_i|
  const double a = (sxx - 2 * sx * px) / k + px * px;
  const double b = (sxy - sx * py - sy * px) / k + px * py;
  const double c = (syy - 2 * sy * py) / k + py * py;
  return std::sqrt(std::max(0.0, nx * nx * a + 2 * nx * ny * b + ny * ny * c));
}

}  // namespace

namespace {

std::vector<int> optimalPolygonWs(const std::vector<IPoint>& pts, bool closed, PolyWork& ws) {
  const int N = closed ? int(pts.size()) : int(pts.size()) - 1;
  if (N <= 0) return {0};
  // The prefix sums are built first: adjustVerticesWs relies on them.
  Sums& sums = ws.sums;
  sums.build(pts, N, closed);
  if (!closed && N == 1) return {0, 1};
  std::vector<int>& len = ws.len;
  straightLengths(pts, N, closed, len, ws.Q, ws.runEnd);
  // maxJ[i]: the furthest j such that (i, j) is a possible segment, i.e. the
  // path v_{i-1}..v_{j+1} is straight (ends of open paths need no margin).
  std::vector<int>& maxJ = ws.maxJ;
  maxJ.resize(size_t(N));
  for (int i = 0; i < N; ++i) {
    int m;
    if (closed) {
      int prev = (i + N - 1) % N;
      m = i + std::min(len[size_t(prev)] - 2, N - 3);
    } else {
      int s = i == 0 ? 0 : i - 1;
      m = s + len[size_t(s)] >= N ? N : s + len[size_t(s)] - 1;
    }
    maxJ[size_t(i)] = std::max(i + 1, std::min(m, N));
  }
  // Fewest segments first, least total penalty second; v_0 is a vertex.
  // Greedy reach gives the fewest segments m and, per vertex rank k, the
  // furthest position seg0[k]; walking back from N with clip1 (the first i
  // that reaches j) gives the nearest seg1[k]. Only positions in
  // [seg1[k], seg0[k]] can be vertex k of an m-segment polygon.
  std::vector<int>& clip1 = ws.clip1;
  clip1.assign(size_t(N) + 1, 0);
  {
    int i = 0;
    for (int j = 1; j <= N; ++j) {
      while (maxJ[size_t(i)] < j) ++i;
      clip1[size_t(j)] = i;
    }
  }
  std::vector<int>& seg0 = ws.seg0;
  seg0.assign(1, 0);
  while (seg0.back() < N) seg0.push_back(maxJ[size_t(seg0.back())]);
  const int m = int(seg0.size()) - 1;
  std::vector<int>& seg1 = ws.seg1;
  seg1.resize(size_t(m) + 1);
  seg1[size_t(m)] = N;
  for (int k = m; k > 0; --k) seg1[size_t(k) - 1] = clip1[size_t(seg1[size_t(k)])];
  std::vector<int>& from = ws.from;
  from.assign(size_t(N) + 1, -1);
  std::vector<double>& pen = ws.pen;
  pen.assign(size_t(N) + 1, 0);
  for (int k = 1; k <= m; ++k) {
    for (int j = seg1[size_t(k)]; j <= seg0[size_t(k)]; ++j) {
      double best = -1;
      int lo = std::max(clip1[size_t(j)], seg1[size_t(k) - 1]);
      int hi = std::min(j - 1, seg0[size_t(k) - 1]);
      for (int i = hi; i >= lo; --i) {
        double p = pen[size_t(i)] + penalty(sums, pts, N, closed, i, j);
        if (best < 0 || p < best) best = p, from[size_t(j)] = i;
      }
      pen[size_t(j)] = best;
    }
  }
  std::vector<int> poly;
  for (int j = N; j > 0; j = from[size_t(j)]) poly.push_back(j);
  poly.push_back(0);
  std::reverse(poly.begin(), poly.end());
  if (closed) poly.pop_back();  // N is point 0 again
  if (closed && poly.size() < 3) {
    // Degenerate (tiny) paths: use every turning point.
    poly.clear();
    for (int k = 0; k < N; ++k) {
      IPoint a = pts[size_t((k + N - 1) % N)], b = pts[size_t(k)], c = pts[size_t((k + 1) % N)];
      if ((b.x - a.x) != (c.x - b.x) || (b.y - a.y) != (c.y - b.y)) poly.push_back(k);
    }
  }
  return poly;
}

}  // namespace

std::vector<int> optimalPolygon(const std::vector<IPoint>& pts, bool closed) {
  PolyWork ws;
  return optimalPolygonWs(pts, closed, ws);
}

// ============================================================================
// Section 2.3.1: vertex adjustment. Each polygon edge gets the least-squares
// line through the path points it replaces; each vertex moves to the point
// of its unit square (centred on the original lattice vertex) minimising the
// summed squared distance to its two lines.
// ============================================================================
namespace {

// `sums` must already hold the prefix sums of pts (optimalPolygonWs builds them).
// A quadratic form on (x, y, 1): q(p) = sum_ab v_a Q_ab v_b, v = (x, y, 1).
struct QuadForm {
  double q[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  void addLine(double nx, double ny, double c, double scale) {
    const double v[3] = {nx, ny, c};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) q[a][b] += v[a] * v[b] / scale;
  }
  double at(double x, double y) const {
    const double v[3] = {x, y, 1};
    double sum = 0;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) sum += v[a] * q[a][b] * v[b];
    return sum;
  }
};

// `sums` must already hold the prefix sums of pts (optimalPolygonWs builds them).
std::vector<Point2> adjustVerticesWs(const std::vector<IPoint>& pts, bool closed,
                                     const std::vector<int>& polygon, const Sums& s) {
  const int N = closed ? int(pts.size()) : int(pts.size()) - 1;
  const int m = int(polygon.size());
  std::vector<Point2> out(static_cast<size_t>(m));
  if (m == 0) return out;
  const double ox = pts[0].x, oy = pts[0].y;
  const int edges = closed ? m : m - 1;
  // Each edge's least-squares line through the path points it replaces, as
  // the quadratic form of the squared distance from it (relative coords).
  // Moments as (sum - sum*sum/k)/k: exact for axis-parallel runs, so lines
  // that are exactly parallel give an exactly singular sum below.
  std::vector<QuadForm> lines(static_cast<size_t>(std::max(edges, 0)));
  for (int k = 0; k < edges; ++k) {
    int i = polygon[size_t(k)];
    int j = k + 1 < m ? polygon[size_t(k) + 1] : N;
    const double n = j - i + 1;
    const double sx = s.x[j + 1] - s.x[i], sy = s.y[j + 1] - s.y[i];
    double a = (s.xx[j + 1] - s.xx[i] - sx * sx / n) / n;
    const double b = (s.xy[j + 1] - s.xy[i] - sx * sy / n) / n;
    double d = (s.yy[j + 1] - s.yy[i] - sy * sy / n) / n;
    // Direction: eigenvector of the larger eigenvalue of [[a b][b d]].
    const double lambda = (a + d + std::sqrt((a - d) * (a - d) + 4 * b * b)) / 2;
    a -= lambda, d -= lambda;
    double ux, uy;
    if (std::fabs(a) >= std::fabs(d)) {
      ux = -b, uy = a;
    } else {
      ux = -d, uy = b;
    }
    const double ul = std::sqrt(ux * ux + uy * uy);
    // Isotropic points (equal eigenvalues) have no best line: the edge then
    // contributes nothing (a zero form).
    if (ul == 0) continue;
    ux /= ul, uy /= ul;
    const double l2 = ux * ux + uy * uy;
    const double cx = sx / n, cy = sy / n;  // the line passes through the centroid
    lines[size_t(k)].addLine(uy, -ux, ux * cy - uy * cx, l2);
  }
  for (int k = 0; k < m; ++k) {
    IPoint v = pointAt(pts, N, closed, polygon[size_t(k)]);
    const double vx = v.x - ox, vy = v.y - oy;
    if (!closed && (k == 0 || k == m - 1)) {
      out[size_t(k)] = {double(v.x), double(v.y)};
      continue;
    }
    // Sum of the squared distances from the lines of the two edges at v.
    QuadForm Q = lines[size_t(k == 0 ? edges - 1 : k - 1)];
    const QuadForm& l1 = lines[size_t(k)];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) Q.q[a][b] += l1.q[a][b];
    double px = 0, py = 0;
    for (int guard = 0; guard < 3; ++guard) {
      const double det = Q.q[0][0] * Q.q[1][1] - Q.q[0][1] * Q.q[1][0];
      if (det != 0) {
        px = (-Q.q[0][2] * Q.q[1][1] + Q.q[1][2] * Q.q[0][1]) / det;
        py = (Q.q[0][2] * Q.q[1][0] - Q.q[1][2] * Q.q[0][0]) / det;
        break;
      }
      // Singular (parallel lines, or a missing line): add the line through
      // the lattice vertex perpendicular to them, so the minimum becomes
      // the vertex's projection onto the line(s).
      double wx, wy;
      if (Q.q[0][0] > Q.q[1][1])
        wx = -Q.q[0][1], wy = Q.q[0][0];
      else if (Q.q[1][1] != 0)
        wx = -Q.q[1][1], wy = Q.q[1][0];
      else
        wx = 1, wy = 0;
      Q.addLine(wx, wy, -(wy * vy + wx * vx), wx * wx + wy * wy);
      px = vx, py = vy;
    }
    if (std::fabs(px - vx) > 0.5 || std::fabs(py - vy) > 0.5) {
      // The minimum lies outside the unit square around v: the constrained
      // minimum is on the square's boundary, on a side (where that side's
      // 1D minimum falls within it) or at a corner. Equal candidates are
      // resolved as potrace resolves them: it works with y pointing up, so
      // it tries the lower side (larger y here) first.
      double best = Q.at(vx, vy), bx = vx, by = vy;
      if (Q.q[0][0] != 0)
        for (int z = 0; z < 2; ++z) {
          const double y = vy + 0.5 - z, x = -(Q.q[0][1] * y + Q.q[0][2]) / Q.q[0][0];
          const double f = Q.at(x, y);
          if (std::fabs(x - vx) <= 0.5 && f < best) best = f, bx = x, by = y;
        }
      if (Q.q[1][1] != 0)
        for (int z = 0; z < 2; ++z) {
          const double x = vx - 0.5 + z, y = -(Q.q[1][0] * x + Q.q[1][2]) / Q.q[1][1];
          const double f = Q.at(x, y);
          if (std::fabs(y - vy) <= 0.5 && f < best) best = f, bx = x, by = y;
        }
      for (int l = 0; l < 2; ++l)
        for (int z = 0; z < 2; ++z) {
          const double x = vx - 0.5 + l, y = vy + 0.5 - z;
          const double f = Q.at(x, y);
          if (f < best) best = f, bx = x, by = y;
        }
      px = bx, py = by;
    }
    out[size_t(k)] = {px + ox, py + oy};
  }
  return out;
}

}  // namespace

std::vector<Point2> adjustVertices(const std::vector<IPoint>& pts, bool closed,
                                   const std::vector<int>& polygon) {
  if (pts.empty()) return std::vector<Point2>(polygon.size());
  Sums s;
  s.build(pts, closed ? int(pts.size()) : int(pts.size()) - 1, closed);
  return adjustVerticesWs(pts, closed, polygon, s);
}

// ============================================================================
// Section 2.3.3: smoothing and corner analysis. The curve at vertex q runs
// from the midpoint of the incoming edge to the midpoint of the outgoing
// one. alpha = 4 gamma / 3, where gamma places the curve's middle on the
// line parallel to the chord that touches the unit square around q; alpha
// above alphamax makes a corner, otherwise it is clamped to [0.55, 1].
// ============================================================================
namespace {

double vertexAlpha(const Point2& a, const Point2& q, const Point2& b) {
  double dx = b.x - a.x, dy = b.y - a.y;
  double denom = std::fabs(dx) + std::fabs(dy);  // |chord| times the square's normal extent
  if (denom == 0) return 4.0 / 3.0;
  double dd = std::fabs(cross(q.x - a.x, q.y - a.y, dx, dy)) / denom;
  double alpha = dd > 1 ? 1 - 1 / dd : 0;
  return alpha / 0.75;
}

}  // namespace

Outline smoothPolygon(const std::vector<Point2>& v, bool closed, double alphaMax) {
  Outline out;
  out.closed = closed;
  const int m = int(v.size());
  if (m == 0) return out;
  if (!closed && m <= 2) {
    out.start = v[0];
    Segment s;
    s.kind = SegmentKind::Line;
    s.c[2] = v[size_t(m - 1)];
    out.segments.push_back(s);
    return out;
  }
  auto vertexSegment = [&](int k) {
    const Point2& a = v[size_t((k + m - 1) % m)];
    const Point2& q = v[size_t(k)];
    const Point2& b = v[size_t((k + 1) % m)];
    double alpha = vertexAlpha(a, q, b);
    Point2 m0 = mid(a, q), m1 = mid(q, b);
    Segment s;
    if (alpha >= alphaMax) {
      s.kind = SegmentKind::Corner;
      s.c[0] = q;
      s.c[1] = q;
      s.c[2] = m1;
    } else {
      alpha = std::min(1.0, std::max(0.55, alpha));
      s.kind = SegmentKind::Curve;
      s.c[0] = lerp(m0, q, alpha);
      s.c[1] = lerp(m1, q, alpha);
      s.c[2] = m1;
    }
    return s;
  };
  if (closed) {
    out.start = mid(v[size_t(m - 1)], v[0]);
    for (int k = 0; k < m; ++k) out.segments.push_back(vertexSegment(k));
  } else {
    out.start = v[0];
    Segment first;
    first.kind = SegmentKind::Line;
    first.c[2] = mid(v[0], v[1]);
    out.segments.push_back(first);
    for (int k = 1; k < m - 1; ++k) out.segments.push_back(vertexSegment(k));
    Segment last;
    last.kind = SegmentKind::Line;
    last.c[2] = v[size_t(m - 1)];
    out.segments.push_back(last);
  }
  return out;
}

// ============================================================================
// Section 2.4: curve optimisation. A run of curve segments i..j (all
// turning the same way, every edge within 179 degrees of the first one) is
// replaced by one Bezier from the start of i to the end of j with its control
// points on the end tangents, placed so the enclosed area is unchanged. The
// run is accepted when, for every polygon edge it replaces, the new curve's
// point with a tangent parallel to the edge lies within opttolerance of the
// edge and over it (not beyond its ends), and for every replaced curve, the
// new curve's point with a tangent parallel to that curve's chord is not
// more than opttolerance nearer the chord than the replaced curve's apex
// (0.75 alpha of the way to the vertex). The fewest segments, then the least
// summed squared deviation, are chosen by dynamic programming.
// ============================================================================
namespace {

Point2 bezierAt(const Point2& p0, const Point2& p1, const Point2& p2, const Point2& p3, double t) {
  double s = 1 - t;
  double a = s * s * s, b = 3 * s * s * t, c = 3 * s * t * t, d = t * t * t;
  return {a * p0.x + b * p1.x + c * p2.x + d * p3.x, a * p0.y + b * p1.y + c * p2.y + d * p3.y};
}

// The parameter t in [0, 1] where the curve's tangent is parallel to (dx, dy),
// or -1 when there is none.
double tangentParam(const Point2& p0, const Point2& p1, const Point2& p2, const Point2& p3,
                    double dx, double dy) {
  // B'(t)/3 = (1-t)^2 A + 2 t (1-t) B + t^2 C with A = p1-p0, B = p2-p1, C = p3-p2.
  double A = cross(p1.x - p0.x, p1.y - p0.y, dx, dy);
  double B = cross(p2.x - p1.x, p2.y - p1.y, dx, dy);
  double C = cross(p3.x - p2.x, p3.y - p2.y, dx, dy);
  // cross(B'(t), d) = (A - 2B + C) t^2 + 2(B - A) t + A
  double a = A - 2 * B + C, b = 2 * (B - A), c = A;
  // a == 0 (the two end tangents mirror each other about the direction's
  // normal) is treated as "no tangent point", as potrace does: the join is
  // refused rather than judged from a degenerate equation.
  if (a == 0) return -1;
  double disc = b * b - 4 * a * c;
  if (disc < 0) return -1;
  double sq = std::sqrt(disc);
  double r1 = (-b + sq) / (2 * a), r2 = (-b - sq) / (2 * a);
  if (r1 >= 0 && r1 <= 1) return r1;
  if (r2 >= 0 && r2 <= 1) return r2;
  return -1;
}

// Swept area (1/2) int (x dy - y dx) of a cubic, relative to origin o.
double sweptArea(const Point2& o, const Point2& a, const Point2& b, const Point2& c,
                 const Point2& d) {
  double x0 = a.x - o.x, y0 = a.y - o.y, x1 = b.x - o.x, y1 = b.y - o.y;
  double x2 = c.x - o.x, y2 = c.y - o.y, x3 = d.x - o.x, y3 = d.y - o.y;
  auto cr = [](double ax, double ay, double bx, double by) { return ax * by - ay * bx; };
  return (6 * cr(x0, y0, x1, y1) + 3 * cr(x0, y0, x2, y2) + cr(x0, y0, x3, y3) +
          3 * cr(x1, y1, x2, y2) + 3 * cr(x1, y1, x3, y3) + 6 * cr(x2, y2, x3, y3)) /
         20.0;
}

struct Seq {
  // Vertex-curve k (0..n-1): polygon vertex q[k], incoming edge from a[k],
  // outgoing edge to b[k]; curve from s[k] to e[k] with controls c0, c1.
  std::vector<Point2> q, a, b, st, c0, c1, en;
  std::vector<int> conv;      // turn sign
  std::vector<double> alpha;  // the curve's (clamped) alpha
  std::vector<char> curve;    // 1 when a curve (not a corner)
};

// Curves i..j may be joined only if they turn the same way and every
// outgoing edge of q[i+1..j] is turned by less than 179 degrees from the
// incoming edge of q[i], in the turning direction (the joined curve then
// bends by less than 179 degrees).
bool convexRun(const Seq& S, int i, int j) {
  const int conv = S.conv[size_t(i)];
  if (conv == 0) return false;
  const double fx = S.q[size_t(i)].x - S.a[size_t(i)].x, fy = S.q[size_t(i)].y - S.a[size_t(i)].y;
  const double fl = std::sqrt(fx * fx + fy * fy);
  const double kCos179 = -0.999847695156;
  for (int k = i + 1; k <= j; ++k) {
    if (S.conv[size_t(k)] != conv) return false;
    const double ex = S.b[size_t(k)].x - S.q[size_t(k)].x, ey = S.b[size_t(k)].y - S.q[size_t(k)].y;
    const double cr = cross(fx, fy, ex, ey);
    if ((cr > 0 ? 1 : cr < 0 ? -1 : 0) != conv) return false;
    if (fx * ex + fy * ey < fl * std::sqrt(ex * ex + ey * ey) * kCos179) return false;
  }
  return true;
}

// Tries to join curves i..j (inclusive) into one; on success writes the
// controls and the penalty.
bool joinCurves(const Seq& S, int i, int j, double tol, Segment& seg, double& pen) {
  const Point2 P0 = S.st[size_t(i)], P3 = S.en[size_t(j)];
  double t0x = S.q[size_t(i)].x - S.a[size_t(i)].x, t0y = S.q[size_t(i)].y - S.a[size_t(i)].y;
  double t1x = S.b[size_t(j)].x - S.q[size_t(j)].x, t1y = S.b[size_t(j)].y - S.q[size_t(j)].y;
  double den = cross(t0x, t0y, t1x, t1y);
  if (std::fabs(den) < 1e-12) return false;
  // O = P0 + s t0 = P3 - u t1
  double wx = P3.x - P0.x, wy = P3.y - P0.y;
  double sPar = cross(wx, wy, t1x, t1y) / den;
  double uPar = cross(t0x, t0y, wx, wy) / den;
  if (sPar <= 0 || uPar <= 0) return false;
  Point2 O{P0.x + sPar * t0x, P0.y + sPar * t0y};
  double T = 0.5 * cross(O.x - P0.x, O.y - P0.y, P3.x - P0.x, P3.y - P0.y);
  if (std::fabs(T) < 1e-12) return false;
  double area = 0;
  for (int k = i; k <= j; ++k)
    area += sweptArea(P0, S.st[size_t(k)], S.c0[size_t(k)], S.c1[size_t(k)], S.en[size_t(k)]);
  // The new curve's swept area is 0.3 alpha (4 - alpha) T.
  double R = area / T;
  if (R < 0) return false;
  double disc = 4 - R / 0.3;
  if (disc < 0) return false;
  double alpha = 2 - std::sqrt(disc);
  Point2 P1 = lerp(P0, O, alpha), P2 = lerp(P3, O, alpha);
  pen = 0;
  // The polygon edges being replaced (k -> k+1 for k = i..j-1).
  for (int k = i; k < j; ++k) {
    const Point2& ea = S.q[size_t(k)];
    const Point2& eb = S.q[size_t(k) + 1];
    double dx = eb.x - ea.x, dy = eb.y - ea.y;
    double l = std::sqrt(dx * dx + dy * dy);
    if (l == 0) return false;
    double t = tangentParam(P0, P1, P2, P3, dx, dy);
    if (t < 0) return false;
    Point2 c = bezierAt(P0, P1, P2, P3, t);
    double d = cross(dx, dy, c.x - ea.x, c.y - ea.y) / l;
    if (std::fabs(d) > tol) return false;
    // The tangent point must lie over the edge, not beyond either end.
    if (dx * (c.x - ea.x) + dy * (c.y - ea.y) < 0 || dx * (c.x - eb.x) + dy * (c.y - eb.y) > 0)
      return false;
    pen += d * d;
  }
  // The replaced curves: their apexes lie 0.75 alpha of the way from the
  // chord to the vertex; the new curve may pass outside an apex freely but
  // not more than tol inside it.
  for (int k = i; k <= j; ++k) {
    const Point2& cs = S.st[size_t(k)];
    const Point2& ce = S.en[size_t(k)];
    double dx = ce.x - cs.x, dy = ce.y - cs.y;
    double l = std::sqrt(dx * dx + dy * dy);
    if (l == 0) return false;
    double t = tangentParam(P0, P1, P2, P3, dx, dy);
    if (t < 0) return false;
    Point2 c = bezierAt(P0, P1, P2, P3, t);
    double d1 = cross(dx, dy, c.x - cs.x, c.y - cs.y) / l;
    double d2 = cross(dx, dy, S.q[size_t(k)].x - cs.x, S.q[size_t(k)].y - cs.y) / l;
    d2 *= 0.75 * S.alpha[size_t(k)];
    if (d2 < 0) d1 = -d1, d2 = -d2;
    if (d1 < d2 - tol) return false;
    if (d1 < d2) pen += (d1 - d2) * (d1 - d2);
  }
  seg.kind = SegmentKind::Curve;
  seg.c[0] = P1;
  seg.c[1] = P2;
  seg.c[2] = P3;
  return true;
}

}  // namespace

Outline optimizeCurve(const Outline& smooth, const std::vector<Point2>& v, double tol) {
  if (tol <= 0) return smooth;
  const int m = int(v.size());
  const bool closed = smooth.closed;
  // The vertex-curves that may be joined: all (closed) or the interior ones.
  const int first = closed ? 0 : 1;
  const int n = closed ? m : m - 2;
  if (n < 2 || int(smooth.segments.size()) != m) return smooth;
  Seq S;
  S.q.resize(size_t(n)), S.a = S.q, S.b = S.q, S.st = S.q, S.c0 = S.q, S.c1 = S.q, S.en = S.q;
  S.conv.resize(size_t(n));
  S.alpha.resize(size_t(n));
  S.curve.resize(size_t(n));
  for (int t = 0; t < n; ++t) {
    int k = first + t;
    const Segment& sg = smooth.segments[size_t(k)];
    S.q[size_t(t)] = v[size_t(k)];
    S.a[size_t(t)] = v[size_t((k + m - 1) % m)];
    S.b[size_t(t)] = v[size_t((k + 1) % m)];
    const Segment& prevSeg = smooth.segments[size_t(closed ? (k + m - 1) % m : k - 1)];
    S.st[size_t(t)] = prevSeg.c[2];
    S.c0[size_t(t)] = sg.c[0];
    S.c1[size_t(t)] = sg.c[1];
    S.en[size_t(t)] = sg.c[2];
    S.curve[size_t(t)] = sg.kind == SegmentKind::Curve;
    double ax = S.q[size_t(t)].x - S.a[size_t(t)].x, ay = S.q[size_t(t)].y - S.a[size_t(t)].y;
    double bx = S.b[size_t(t)].x - S.q[size_t(t)].x, by = S.b[size_t(t)].y - S.q[size_t(t)].y;
    double cr = cross(ax, ay, bx, by);
    // Corners take no part in joins (turn sign 0).
    S.conv[size_t(t)] = !S.curve[size_t(t)] ? 0 : cr > 0 ? 1 : cr < 0 ? -1 : 0;
    S.alpha[size_t(t)] =
        std::min(1.0, std::max(0.55, vertexAlpha(S.a[size_t(t)], S.q[size_t(t)], S.b[size_t(t)])));
  }
  // DP over boundaries 0..n: best[b] = fewest segments covering curves 0..b-1.
  std::vector<int> cnt(size_t(n) + 1, 1 << 30), from(size_t(n) + 1, -1);
  std::vector<double> pen(size_t(n) + 1, 0);
  std::vector<Segment> joined(size_t(n) + 1);
  cnt[0] = 0;
  for (int bnd = 1; bnd <= n; ++bnd) {
    // Single segment.
    cnt[size_t(bnd)] = cnt[size_t(bnd) - 1] + 1;
    pen[size_t(bnd)] = pen[size_t(bnd) - 1];
    from[size_t(bnd)] = bnd - 1;
    const int j = bnd - 1;
    if (S.conv[size_t(j)] == 0) continue;
    for (int i = j - 1; i >= 0; --i) {
      if (!convexRun(S, i, j)) break;
      Segment seg;
      double p;
      if (!joinCurves(S, i, j, tol, seg, p)) break;
      int c = cnt[size_t(i)] + 1;
      double pp = pen[size_t(i)] + p;
      if (c < cnt[size_t(bnd)] || (c == cnt[size_t(bnd)] && pp < pen[size_t(bnd)])) {
        cnt[size_t(bnd)] = c;
        pen[size_t(bnd)] = pp;
        from[size_t(bnd)] = i;
        joined[size_t(bnd)] = seg;
      }
    }
  }
  std::vector<Segment> mids;
  for (int bnd = n; bnd > 0; bnd = from[size_t(bnd)]) {
    int i = from[size_t(bnd)];
    if (i == bnd - 1)
      mids.push_back(smooth.segments[size_t(first + bnd - 1)]);
    else
      mids.push_back(joined[size_t(bnd)]);
  }
  std::reverse(mids.begin(), mids.end());
  Outline out;
  out.closed = closed;
  out.start = smooth.start;
  if (!closed) out.segments.push_back(smooth.segments.front());
  out.segments.insert(out.segments.end(), mids.begin(), mids.end());
  if (!closed) out.segments.push_back(smooth.segments.back());
  return out;
}

namespace {

// The same closed outline walked the other way round.
Outline reverseOutline(const Outline& o) {
  Outline r;
  r.closed = o.closed;
  r.start = o.start;
  const size_t n = o.segments.size();
  r.segments.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const Segment& s = o.segments[n - 1 - k];
    // This segment ran from the end of the one before it to s.c[2].
    const Point2& from = n - 1 - k > 0 ? o.segments[n - 2 - k].c[2] : o.start;
    Segment& t = r.segments[k];
    t.kind = s.kind;
    t.c[0] = s.kind == SegmentKind::Curve ? s.c[1] : s.c[0];
    t.c[1] = s.kind == SegmentKind::Curve ? s.c[0] : s.c[1];
    t.c[2] = from;
  }
  return r;
}

}  // namespace

Outline fitLatticePath(const std::vector<IPoint>& pts, bool closed, const TraceOptions& o) {
  if (pts.empty()) return Outline{};
  PolyWork ws;
  std::vector<int> poly = optimalPolygonWs(pts, closed, ws);
  std::vector<Point2> v = adjustVerticesWs(pts, closed, poly, ws.sums);
  Outline sm = smoothPolygon(v, closed, o.alphaMax);
  return optimizeCurve(sm, v, o.optTolerance);
}

Result<Tracing> traceBitmap(const Bitmap& bm, const TraceOptions& o) {
  WT_RETURN_IF_ERROR(validateTraceOptions(o));
  Stopwatch clock;
  auto paths = decomposePaths(bm, o.turdSize, o.turnPolicy);
  if (!paths) return paths.status();
  Tracing tr;
  tr.width = bm.width;
  tr.height = bm.height;
  tr.timings.decomposeMs = clock.lap();
  tr.paths.resize(paths.value().size());
  double polyMs = 0;
  PolyWork ws;
  std::vector<IPoint> rev;
  for (size_t i = 0; i < paths.value().size(); ++i) {
    const LatticePath& lp = paths.value()[i];
    Stopwatch polyClock;
    // Stages 2.2 to 2.4 depend on the direction a path is walked and on
    // where it starts (the straightness test looks forward from each point,
    // the polygon and curve optimisations start at a fixed point). They run
    // in potrace's conventions, so equal bitmaps give the same outlines:
    // every path walked with its inside on the left (anticlockwise on
    // screen: outer paths reversed, holes as traced) from its top-left
    // corner; then holes reversed; the curve optimisation starting at the
    // middle of the first edge. The outline is reversed at the end to our
    // orientation (outer clockwise, holes anticlockwise).
    const std::vector<IPoint>* pts = &lp.points;
    if (!lp.hole) {
      rev.assign(1, lp.points[0]);
      rev.insert(rev.end(), lp.points.rbegin(), lp.points.rend() - 1);
      pts = &rev;
    }
    std::vector<int> poly = optimalPolygonWs(*pts, true, ws);
    std::vector<Point2> v = adjustVerticesWs(*pts, true, poly, ws.sums);
    polyMs += polyClock.ms();
    if (lp.hole) std::reverse(v.begin(), v.end());
    if (v.size() > 1) std::rotate(v.begin(), v.begin() + 1, v.end());
    Outline sm = smoothPolygon(v, true, o.alphaMax);
    tr.paths[i].outline = reverseOutline(optimizeCurve(sm, v, o.optTolerance));
    tr.paths[i].hole = lp.hole;
    tr.paths[i].parent = lp.parent;
  }
  tr.timings.polygonMs = polyMs;
  tr.timings.smoothMs = clock.ms() - polyMs;
  return tr;
}

}  // namespace wt
