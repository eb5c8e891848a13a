// raster.cpp - bitmap scaling, outline rasterisation, stroke drawing; see vector/raster.h.
#include "wholetone/vector/raster.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "wholetone/core/image_io.h"
#include "wholetone/core/sort.h"
#include "wholetone/core/status.h"

namespace wt {

namespace {

constexpr double kMaxOutputPixels = 400e6;

struct Edge {
  double x0, y0, x1, y1;
};

// Flattens an outline into points (mapped by x * sx, y * sy), appended to pts.
void flatten(const Outline& o, double sx, double sy, std::vector<Point2>& pts) {
  Point2 cur{o.start.x * sx, o.start.y * sy};
  pts.push_back(cur);
  for (const Segment& s : o.segments) {
    Point2 c0{s.c[0].x * sx, s.c[0].y * sy}, c1{s.c[1].x * sx, s.c[1].y * sy},
        c2{s.c[2].x * sx, s.c[2].y * sy};
    if (s.kind == SegmentKind::Curve) {
      double ax = cur.x - 2 * c0.x + c1.x, ay = cur.y - 2 * c0.y + c1.y;
      double bx = c0.x - 2 * c1.x + c2.x, by = c0.y - 2 * c1.y + c2.y;
      double dd = std::max(std::sqrt(ax * ax + ay * ay), std::sqrt(bx * bx + by * by));
      int n = std::max(1, std::min(1000, int(std::ceil(std::sqrt(15.0 * dd)))));
      for (int k = 1; k <= n; ++k) {
        double t = double(k) / n, u = 1 - t;
        double a = u * u * u, b = 3 * u * u * t, c = 3 * u * t * t, d = t * t * t;
        pts.push_back({a * cur.x + b * c0.x + c * c1.x + d * c2.x,
                       a * cur.y + b * c0.y + c * c1.y + d * c2.y});
      }
    } else if (s.kind == SegmentKind::Corner) {
      pts.push_back(c1);
      pts.push_back(c2);
    } else {
      pts.push_back(c2);
    }
    cur = c2;
  }
}

Status checkScale(int w, int h, double scale, int& ow, int& oh) {
  if (!(scale > 0) || !std::isfinite(scale))
    return invalidArgument("scale must be a finite number > 0");
  double fw = std::floor(w * scale + 0.5), fh = std::floor(h * scale + 0.5);
  if (fw * fh > kMaxOutputPixels)
    return tooLarge("scaled output " + std::to_string((long long)fw) + "x" +
                    std::to_string((long long)fh) + " exceeds 400 megapixels");
  if (fw < 1 || fh < 1)
    return invalidArgument("scale " + std::to_string(scale) + " makes the " + std::to_string(w) +
                           "x" + std::to_string(h) + " image smaller than one pixel");
  ow = int(fw), oh = int(fh);
  return Status::ok();
}

}  // namespace

Result<Bitmap> renderRegions(const LabelImage& labels, const std::vector<uint8_t>& black) {
  if (labels.labels.size() != labels.size())
    return invalidArgument("label image size does not match its pixels");
  Bitmap bm;
  bm.width = labels.width, bm.height = labels.height;
  bm.bits.resize(bm.size());
  for (size_t i = 0; i < bm.size(); ++i) {
    int32_t l = labels.labels[i];
    if (l < 0 || size_t(l) >= black.size())
      return invalidArgument("label " + std::to_string(l) + " out of range of " +
                             std::to_string(black.size()) + " regions");
    bm.bits[i] = black[size_t(l)] ? 1 : 0;
  }
  return bm;
}

Result<Bitmap> scaleBitmap(const Bitmap& bm, double scale) {
  int ow = 0, oh = 0;
  WT_RETURN_IF_ERROR(checkScale(bm.width, bm.height, scale, ow, oh));
  if (bm.bits.size() != bm.size()) return invalidArgument("bitmap size does not match its pixels");
  Bitmap out;
  out.width = ow, out.height = oh;
  out.bits.resize(out.size());
  std::vector<int> sx(static_cast<size_t>(ow));
  for (int x = 0; x < ow; ++x) sx[size_t(x)] = std::min(bm.width - 1, int((x + 0.5) / scale));
  for (int y = 0; y < oh; ++y) {
    int yy = std::min(bm.height - 1, int((y + 0.5) / scale));
    const uint8_t* src = &bm.bits[size_t(yy) * size_t(bm.width)];
    uint8_t* dst = &out.bits[size_t(y) * size_t(ow)];
    for (int x = 0; x < ow; ++x) dst[x] = src[sx[size_t(x)]];
  }
  return out;
}

Result<Bitmap> rasterizeTracing(const Tracing& tr, double scale, FillRule rule) {
  int ow = 0, oh = 0;
  WT_RETURN_IF_ERROR(checkScale(tr.width, tr.height, scale, ow, oh));
  Bitmap out;
  out.width = ow, out.height = oh;
  out.bits.assign(out.size(), 0);
  if (ow == 0 || oh == 0) return out;
  // Crossings of every flattened edge with the pixel-centre scanlines,
  // bucketed by row (counting sort), then filled row by row.
  std::vector<Edge> edges;
  std::vector<Point2> pts;
  for (const auto& p : tr.paths) {
    pts.clear();
    flatten(p.outline, scale, scale, pts);
    for (size_t k = 0; k < pts.size(); ++k) {
      const Point2& a = pts[k];
      const Point2& b = pts[(k + 1) % pts.size()];
      if (a.y != b.y) edges.push_back({a.x, a.y, b.x, b.y});
    }
  }
  auto rowRange = [&](const Edge& e, int& r0, int& r1) {
    double ya = std::min(e.y0, e.y1), yb = std::max(e.y0, e.y1);
    // rows Y with ya <= Y + 0.5 < yb
    r0 = std::max(0, int(std::ceil(ya - 0.5)));
    r1 = std::min(oh, int(std::ceil(yb - 0.5)));
  };
  std::vector<int> count(size_t(oh) + 1, 0);
  for (const Edge& e : edges) {
    int r0, r1;
    rowRange(e, r0, r1);
    for (int r = r0; r < r1; ++r) count[size_t(r) + 1]++;
  }
  for (int r = 0; r < oh; ++r) count[size_t(r) + 1] += count[size_t(r)];
  struct Cross {
    double x;
    int w;
  };
  std::vector<Cross> cr(static_cast<size_t>(count[size_t(oh)]));
  std::vector<int> fillPos(count.begin(), count.end() - 1);
  for (const Edge& e : edges) {
    int r0, r1;
    rowRange(e, r0, r1);
    int w = e.y1 > e.y0 ? 1 : -1;
    double inv = (e.x1 - e.x0) / (e.y1 - e.y0);
    for (int r = r0; r < r1; ++r) {
      double yc = r + 0.5;
      cr[size_t(fillPos[size_t(r)]++)] = {e.x0 + (yc - e.y0) * inv, w};
    }
  }
  for (int r = 0; r < oh; ++r) {
    auto b = cr.begin() + count[size_t(r)], en = cr.begin() + count[size_t(r) + 1];
    // Crossings at the same x bound empty spans: their order changes no pixel.
    stableSort(b, en, [](const Cross& p, const Cross& q) { return p.x < q.x; });
    int wind = 0;
    uint8_t* row = &out.bits[size_t(r) * size_t(ow)];
    for (auto it = b; it != en; ++it) {
      wind += it->w;
      bool inside = rule == FillRule::EvenOdd ? (wind & 1) != 0 : wind != 0;
      if (!inside || it + 1 == en) continue;
      int x0 = std::max(0, int(std::ceil(it->x - 0.5)));
      int x1 = std::min(ow, int(std::ceil((it + 1)->x - 0.5)));
      for (int x = x0; x < x1; ++x) row[x] = 1;
    }
  }
  return out;
}

void drawStrokes(Bitmap& out, const std::vector<StrokedOutline>& strokes, double lineWidth,
                 double scale) {
  const double r = 0.5 * lineWidth * scale, r2 = r * r;
  std::vector<Point2> pts;
  for (const auto& st : strokes) {
    pts.clear();
    flatten(st.outline, scale, scale, pts);
    if (st.outline.closed) pts.push_back(pts.front());
    const uint8_t colour = st.white ? 0 : 1;
    for (size_t k = 0; k + 1 < pts.size() || (k == 0 && pts.size() == 1); ++k) {
      const Point2 a = pts[k], b = pts.size() == 1 ? pts[0] : pts[k + 1];
      int x0 = std::max(0, int(std::floor(std::min(a.x, b.x) - r - 0.5)));
      int x1 = std::min(out.width - 1, int(std::ceil(std::max(a.x, b.x) + r)));
      int y0 = std::max(0, int(std::floor(std::min(a.y, b.y) - r - 0.5)));
      int y1 = std::min(out.height - 1, int(std::ceil(std::max(a.y, b.y) + r)));
      double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          double px = x + 0.5 - a.x, py = y + 0.5 - a.y;
          double t = l2 > 0 ? std::min(1.0, std::max(0.0, (px * dx + py * dy) / l2)) : 0;
          double ex = px - t * dx, ey = py - t * dy;
          if (ex * ex + ey * ey <= r2) out.bits[size_t(y) * size_t(out.width) + size_t(x)] = colour;
        }
    }
  }
}

std::vector<uint8_t> encodeBitmapPng(const Bitmap& bm) {
  std::vector<uint8_t> grey(bm.size());
  for (size_t i = 0; i < grey.size(); ++i) grey[i] = bm.bits[i] ? 0 : 255;
  return encodePngGray8(bm.width, bm.height, grey);
}

// ============================================================================
// Exports at an output size: checks, scanline coverage, strokes
// ============================================================================

Status checkOutputSize(double width, double height) {
  const std::string size = formatNumber(width) + "x" + formatNumber(height);
  if (!std::isfinite(width) || !std::isfinite(height) || width != std::floor(width) ||
      height != std::floor(height))
    return invalidArgument("output size " + size + " must be whole numbers of pixels");
  if (width < 1 || height < 1)
    return invalidArgument("output size " + size + " must be at least 1x1 pixels");
  if (width * height > kMaxOutputPixels)
    return tooLarge("output size " + size + " exceeds 400 megapixels");
  return Status::ok();
}

void flattenOutline(const Outline& o, double sx, double sy, std::vector<Point2>& pts) {
  flatten(o, sx, sy, pts);
}

namespace {

// The cells of one row piece of an edge (font-rs's accumulation): the piece
// runs from x = xs (top) to x = xe (bottom) inside [0, w], over a height
// |d| of the row (d < 0: the edge runs up). Cell i receives d times the
// part of cell i to the right of the piece, minus that of cell i - 1, so
// the running sum along the row is the covered area. sink.add(i, weight).
template <typename Sink>
void addCells(Sink& sink, double xs, double xe, double d) {
  const double x0 = std::min(xs, xe), x1 = std::max(xs, xe);
  const double x0floor = std::floor(x0), x1ceil = std::ceil(x1);
  const int x0i = int(x0floor), x1i = int(x1ceil);
  if (x1i <= x0i + 1) {
    const double xmf = 0.5 * (xs + xe) - x0floor;
    sink.add(x0i, d - d * xmf);
    sink.add(x0i + 1, d * xmf);
    return;
  }
  const double s = 1.0 / (x1 - x0);
  const double x0f = x0 - x0floor;
  const double a0 = 0.5 * s * (1 - x0f) * (1 - x0f);
  const double x1f = x1 - x1ceil + 1;
  const double am = 0.5 * s * x1f * x1f;
  sink.add(x0i, d * a0);
  if (x1i == x0i + 2) {
    sink.add(x0i + 1, d * (1 - a0 - am));
  } else {
    const double a1 = s * (1.5 - x0f);
    sink.add(x0i + 1, d * (a1 - a0));
    for (int xi = x0i + 2; xi < x1i - 1; ++xi) sink.add(xi, d * s);
    const double a2 = a1 + (x1i - x0i - 3) * s;
    sink.add(x1i - 1, d * (1 - a2 - am));
  }
  sink.add(x1i, d * am);
}

// A row piece anywhere in x: the part left of the window counts as a
// vertical edge at x = 0 (it is left of every pixel), the part right of it
// is dropped (right of every pixel).
template <typename Sink>
void addPiece(Sink& sink, int w, double xs, double xe, double d) {
  const double W = w;
  const double lo = std::min(xs, xe), hi = std::max(xs, xe);
  if (hi <= 0) {
    sink.add(0, d);
    return;
  }
  if (lo >= W) return;
  if (lo >= 0 && hi <= W) {
    addCells(sink, xs, xe, d);
    return;
  }
  // Split where the piece crosses x = 0 and x = W (lo < hi here).
  const double dx = xe - xs;
  double ts[4];
  int n = 0;
  ts[n++] = 0;
  double t0 = (0 - xs) / dx, tw = (W - xs) / dx;
  if (t0 > tw) std::swap(t0, tw);
  if (t0 > 0 && t0 < 1) ts[n++] = t0;
  if (tw > 0 && tw < 1) ts[n++] = tw;
  ts[n++] = 1;
  for (int k = 0; k + 1 < n; ++k) {
    const double ta = ts[k], tb = ts[k + 1];
    if (!(tb > ta)) continue;
    const double xm = xs + 0.5 * (ta + tb) * dx;
    const double dd = d * (tb - ta);
    if (xm <= 0) {
      sink.add(0, dd);
    } else if (xm < W) {
      const double xa = std::min(W, std::max(0.0, ta == 0 ? xs : xs + ta * dx));
      const double xb = std::min(W, std::max(0.0, tb == 1 ? xe : xs + tb * dx));
      addCells(sink, xa, xb, dd);
    }
  }
}

// Adds weight * value (C channels) into a row of cells.
template <int C>
struct DenseSink {
  double* acc;
  const double* v;
  void add(int i, double wgt) {
    for (int c = 0; c < C; ++c) acc[size_t(i) * C + size_t(c)] += wgt * v[c];
  }
};

// Lists (cell, weight) pairs, for layers whose rows are mostly empty.
struct Cell {
  int x;
  double w;
};
struct SparseSink {
  std::vector<Cell>* cells;
  void add(int i, double wgt) { cells->push_back({i, wgt}); }
};

// The piece of an edge (x0, y0) - (x1, y1) inside the row [top, top + 1]:
// its x at the top and bottom of the piece and its signed height (> 0
// running down). False when the edge does not reach into the row.
bool rowPiece(double x0, double y0, double x1, double y1, double top, double& xs, double& xe,
              double& d) {
  const bool down = y0 < y1;
  const double xa = down ? x0 : x1, ya = down ? y0 : y1;
  const double xb = down ? x1 : x0, yb = down ? y1 : y0;
  const double y0p = std::max(ya, top), y1p = std::min(yb, top + 1.0);
  if (!(y1p > y0p)) return false;
  const double dxdy = (xb - xa) / (yb - ya);
  xs = y0p == ya ? xa : xa + (y0p - ya) * dxdy;
  xe = y1p == yb ? xb : xa + (y1p - ya) * dxdy;
  d = down ? y1p - y0p : y0p - y1p;
  return true;
}

// Coverage of an accumulated winding integral w under a fill rule.
inline double ruleCoverage(double w, bool evenOdd, bool antialias) {
  w = std::fabs(w);
  if (!antialias) return (evenOdd ? (int64_t(w) & 1) != 0 : w != 0) ? 1 : 0;
  if (evenOdd) {
    const double f = std::fmod(w, 2.0);
    return f > 1 ? 2 - f : f;
  }
  return std::min(1.0, w);
}

}  // namespace

template <int C>
ScanlineAccumulator<C>::ScanlineAccumulator(int x0, int y0, int width, int height, bool antialias)
    : x0_(x0), y0_(y0), w_(std::max(0, width)), h_(std::max(0, height)), aa_(antialias) {}

template <int C>
void ScanlineAccumulator<C>::addEdge(Point2 a, Point2 b, const double* value) {
  if (a.y == b.y) return;
  if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y))
    return;
  Edge e;
  e.x0 = a.x - x0_, e.y0 = a.y - y0_, e.x1 = b.x - x0_, e.y1 = b.y - y0_;
  e.ymin = std::min(e.y0, e.y1), e.ymax = std::max(e.y0, e.y1);
  // Rows outside the window, or right of every column: no effect.
  if (e.ymax <= 0 || e.ymin >= h_ || std::min(e.x0, e.x1) >= w_) return;
  for (int c = 0; c < C; ++c) e.v[c] = value[c];
  edges_.push_back(e);
}

template <int C>
void ScanlineAccumulator<C>::addPolygon(const std::vector<Point2>& pts, const double* value) {
  for (size_t k = 0; k < pts.size(); ++k) addEdge(pts[k], pts[(k + 1) % pts.size()], value);
}

template <int C>
void ScanlineAccumulator<C>::sweep(const std::function<void(int, const double*)>& row) {
  if (w_ == 0 || h_ == 0) return;
  stableSort(edges_.begin(), edges_.end(),
             [](const Edge& p, const Edge& q) { return p.ymin < q.ymin; });
  std::vector<double> acc(size_t(w_ + 2) * C, 0.0), out(size_t(w_) * C);
  std::vector<size_t> active;
  size_t next = 0;
  const size_t n = edges_.size();
  for (int r = 0; r < h_; ++r) {
    const double top = r, bottom = r + 1.0, yc = r + 0.5;
    if (aa_)
      while (next < n && edges_[next].ymin < bottom) active.push_back(next++);
    else
      while (next < n && edges_[next].ymin <= yc) active.push_back(next++);
    size_t keep = 0;
    for (size_t k = 0; k < active.size(); ++k) {
      const Edge& e = edges_[active[k]];
      if (aa_) {
        if (e.ymax <= top) continue;
        double xs, xe, d;
        if (rowPiece(e.x0, e.y0, e.x1, e.y1, top, xs, xe, d)) {
          DenseSink<C> sink{acc.data(), e.v};
          addPiece(sink, w_, xs, xe, d);
        }
        if (e.ymax > bottom) active[keep++] = active[k];
      } else {
        if (e.ymax <= yc) continue;
        // As rasterizeTracing: the crossing with the centre line; the
        // pixels from ceil(x - 0.5) on are right of it.
        const double inv = (e.x1 - e.x0) / (e.y1 - e.y0);
        const double cx = std::ceil(e.x0 + (yc - e.y0) * inv - 0.5);
        if (std::isfinite(cx)) {
          const size_t ix = size_t(std::min(double(w_), std::max(0.0, cx)));
          const double sign = e.y1 > e.y0 ? 1.0 : -1.0;
          for (int c = 0; c < C; ++c) acc[ix * C + c] += sign * e.v[c];
        }
        active[keep++] = active[k];
      }
    }
    active.resize(keep);
    double run[C];
    for (int c = 0; c < C; ++c) run[c] = 0;
    for (size_t i = 0; i < size_t(w_) * C; i += C)
      for (int c = 0; c < C; ++c) {
        run[c] += acc[i + size_t(c)];
        out[i + size_t(c)] = run[c];
      }
    std::fill(acc.begin(), acc.end(), 0.0);
    row(y0_ + r, out.data());
  }
}

template class ScanlineAccumulator<1>;
template class ScanlineAccumulator<3>;

namespace {

// Area of the unit pixel square (centred on 0) where n . p >= t, for a unit
// normal with |n.x|, |n.y| sorted into a >= b: the square projected on n is
// a trapezoid density (a box when b = 0).
double halfPlaneArea(double t, double a, double b) {
  const double u1 = 0.5 * (a + b);
  if (t >= u1) return 0;
  if (t <= -u1) return 1;
  const double s = std::fabs(t), u0 = 0.5 * (a - b);
  const double v = s <= u0 ? 0.5 - s / a : (u1 - s) * (u1 - s) / (2 * a * b);
  return t < 0 ? 1 - v : v;
}

}  // namespace

StrokeCoverage::StrokeCoverage(int width, double radius, bool antialias)
    : w_(std::max(0, width)), r_(radius), aa_(antialias) {}

void StrokeCoverage::addPolyline(const std::vector<Point2>& pts) {
  auto add = [&](Point2 a, Point2 b) {
    if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y))
      return;
    segs_.push_back({a, b, std::min(a.y, b.y), std::max(a.y, b.y)});
  };
  if (pts.size() == 1) add(pts[0], pts[0]);
  for (size_t k = 0; k + 1 < pts.size(); ++k) add(pts[k], pts[k + 1]);
  sorted_ = false;
}

void StrokeCoverage::row(int y, double* cov) {
  std::fill(cov, cov + w_, 0.0);
  if (!sorted_) {
    stableSort(segs_.begin(), segs_.end(),
               [](const Seg& p, const Seg& q) { return p.ymin < q.ymin; });
    sorted_ = true;
    active_.clear();
    next_ = 0;
  }
  const double r = r_, r2 = r * r, R = r + 1, yc = y + 0.5;
  const double reach = r + 0.7072, reach2 = reach * reach;  // beyond it no coverage
  while (next_ < segs_.size() && segs_[next_].ymin - R <= yc) active_.push_back(next_++);
  size_t keep = 0;
  for (size_t k = 0; k < active_.size(); ++k) {
    const Seg& s = segs_[active_[k]];
    if (s.ymax + R < yc) continue;
    active_[keep++] = active_[k];
    const Point2 a = s.a, b = s.b;
    const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
    // Columns the stroke can reach on this row.
    double xl = std::min(a.x, b.x), xr = std::max(a.x, b.x);
    if (dy != 0) {
      double ta = (yc - R - a.y) / dy, tb = (yc + R - a.y) / dy;
      if (ta > tb) std::swap(ta, tb);
      ta = std::max(0.0, ta), tb = std::min(1.0, tb);
      if (ta > tb) continue;
      const double xa = a.x + ta * dx, xb = a.x + tb * dx;
      xl = std::min(xa, xb), xr = std::max(xa, xb);
    }
    const double c0d = std::max(0.0, std::floor(xl - R)),
                 c1d = std::min(w_ - 1.0, std::ceil(xr + R));
    if (!(c0d <= c1d)) continue;
    const int c0 = int(c0d), c1 = int(c1d);
    const double len = l2 > 0 ? std::sqrt(l2) : 0;
    for (int x = c0; x <= c1; ++x) {
      // drawStrokes' nearest point of the segment to the pixel centre.
      const double px = x + 0.5 - a.x, py = y + 0.5 - a.y;
      const double t = l2 > 0 ? std::min(1.0, std::max(0.0, (px * dx + py * dy) / l2)) : 0;
      const double ex = px - t * dx, ey = py - t * dy, d2 = ex * ex + ey * ey;
      if (!aa_) {
        if (d2 <= r2) cov[x] = 1;
        continue;
      }
      if (d2 >= reach2) continue;
      const double d = std::sqrt(d2);
      double nx = 1, ny = 0;
      if (l2 > 0 && t > 0 && t < 1)
        nx = dy / len, ny = dx / len;
      else if (d > 0)
        nx = ex / d, ny = ey / d;
      nx = std::fabs(nx), ny = std::fabs(ny);
      const double na = std::max(nx, ny), nb = std::min(nx, ny);
      const double c = halfPlaneArea(d - r, na, nb) - halfPlaneArea(d + r, na, nb);
      if (c > cov[x]) cov[x] = c;
    }
  }
  active_.resize(keep);
}

void paintLayers(ImageRGBA8& img, const std::vector<ColourLayer>& layers, bool antialias) {
  const int W = img.width, H = img.height;
  if (W <= 0 || H <= 0 || img.pixels.size() != img.size() * 4 || layers.empty()) return;
  struct LEdge {
    double x0, y0, x1, y1, ymin, ymax;
  };
  struct Layer {
    std::vector<LEdge> edges;  // by ymin
    std::vector<uint32_t> active;
    size_t next = 0;
    double ymin = 1e300, ymax = -1e300;
  };
  std::vector<Layer> L(layers.size());
  for (size_t i = 0; i < layers.size(); ++i) {
    Layer& l = L[i];
    for (const auto& poly : layers[i].polygons)
      for (size_t k = 0; k < poly.size(); ++k) {
        const Point2 a = poly[k], b = poly[(k + 1) % poly.size()];
        if (a.y == b.y || !std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) ||
            !std::isfinite(b.y))
          continue;
        LEdge e{a.x, a.y, b.x, b.y, std::min(a.y, b.y), std::max(a.y, b.y)};
        if (e.ymax <= 0 || e.ymin >= H || std::min(a.x, b.x) >= W) continue;
        l.ymin = std::min(l.ymin, e.ymin), l.ymax = std::max(l.ymax, e.ymax);
        l.edges.push_back(e);
      }
    stableSort(l.edges.begin(), l.edges.end(),
               [](const LEdge& p, const LEdge& q) { return p.ymin < q.ymin; });
  }
  struct Run {
    int a, b;
    double c;
  };
  std::vector<Cell> cells;
  std::vector<Run> runs;
  std::vector<std::pair<int, int>> freeNow, freeNext, touched;
  std::vector<double> col(size_t(W) * 3, 0.0), alpha(size_t(W), 0.0);
  for (int r = 0; r < H; ++r) {
    const double top = r, bottom = r + 1.0, yc = r + 0.5;
    freeNow.assign(1, {0, W});
    touched.clear();
    // Front to back: the top layer first.
    for (size_t li = L.size(); li-- > 0 && !freeNow.empty();) {
      Layer& l = L[li];
      if (l.edges.empty() || l.ymax <= top || l.ymin >= bottom) continue;
      // This layer's cells on row r (catching up on rows it skipped).
      cells.clear();
      SparseSink sink{&cells};
      if (antialias)
        while (l.next < l.edges.size() && l.edges[l.next].ymin < bottom)
          l.active.push_back(uint32_t(l.next++));
      else
        while (l.next < l.edges.size() && l.edges[l.next].ymin <= yc)
          l.active.push_back(uint32_t(l.next++));
      size_t keep = 0;
      for (size_t k = 0; k < l.active.size(); ++k) {
        const LEdge& e = l.edges[l.active[k]];
        if (antialias) {
          if (e.ymax <= top) continue;
          double xs, xe, d;
          if (rowPiece(e.x0, e.y0, e.x1, e.y1, top, xs, xe, d)) addPiece(sink, W, xs, xe, d);
          if (e.ymax > bottom) l.active[keep++] = l.active[k];
        } else {
          if (e.ymax <= yc) continue;
          const double inv = (e.x1 - e.x0) / (e.y1 - e.y0);
          const double cx = std::ceil(e.x0 + (yc - e.y0) * inv - 0.5);
          if (std::isfinite(cx))
            sink.add(int(std::min(double(W), std::max(0.0, cx))), e.y1 > e.y0 ? 1.0 : -1.0);
          l.active[keep++] = l.active[k];
        }
      }
      l.active.resize(keep);
      if (cells.empty()) continue;
      // Runs of constant coverage: from each touched cell to the next.
      stableSort(cells.begin(), cells.end(),
                 [](const Cell& p, const Cell& q) { return p.x < q.x; });
      runs.clear();
      double sum = 0;
      for (size_t k = 0; k < cells.size();) {
        const int x = cells[k].x;
        while (k < cells.size() && cells[k].x == x) sum += cells[k++].w;
        if (x >= W) break;
        const int end = k < cells.size() ? std::min(W, cells[k].x) : W;
        const double c = ruleCoverage(sum, true, antialias);
        if (c > 1e-12 && end > x) runs.push_back({x, end, c >= 1 - 1e-9 ? 1.0 : c});
      }
      if (runs.empty()) continue;
      // Composite into the still-visible intervals; full coverage closes them.
      const Rgb8 colour = layers[li].colour;
      const double cr = colour.r, cg = colour.g, cb = colour.b;
      freeNext.clear();
      size_t j = 0;
      for (const auto& f : freeNow) {
        int cur = f.first;
        while (j < runs.size() && runs[j].b <= f.first) ++j;
        size_t k = j;
        for (; k < runs.size() && runs[k].a < f.second; ++k) {
          const Run& ru = runs[k];
          const int lo = std::max(ru.a, f.first), hi = std::min(ru.b, f.second);
          if (lo < hi) {
            touched.push_back({lo, hi});
            for (int x = lo; x < hi; ++x) {
              const double t = (1 - alpha[size_t(x)]) * ru.c;
              col[3 * size_t(x)] += t * cr;
              col[3 * size_t(x) + 1] += t * cg;
              col[3 * size_t(x) + 2] += t * cb;
              alpha[size_t(x)] += t;
            }
            if (ru.c == 1) {
              if (lo > cur) freeNext.push_back({cur, lo});
              cur = std::max(cur, hi);
            }
          }
          if (ru.b > f.second) break;  // continues into the next interval
        }
        j = k;
        if (cur < f.second) freeNext.push_back({cur, f.second});
      }
      freeNow.swap(freeNext);
    }
    // What the layers left uncovered shows the image; reset the row state.
    uint8_t* row = &img.pixels[size_t(r) * size_t(W) * 4];
    for (const auto& t : touched)
      for (int x = t.first; x < t.second; ++x) {
        const double rest = 1 - alpha[size_t(x)];
        for (int c = 0; c < 3; ++c) {
          const double v = std::floor(col[3 * size_t(x) + size_t(c)] + rest * row[4 * x + c] + 0.5);
          row[4 * x + c] = uint8_t(v < 0 ? 0 : (v > 255 ? 255 : v));
          col[3 * size_t(x) + size_t(c)] = 0;
        }
        row[4 * x + 3] = 255;
        alpha[size_t(x)] = 0;
      }
  }
}

Result<std::vector<uint8_t>> renderTracingGrey(const Tracing& tr,
                                               const std::vector<StrokedOutline>& strokes, int outW,
                                               int outH, const RenderOptions& o) {
  WT_RETURN_IF_ERROR(checkOutputSize(outW, outH));
  if (tr.width <= 0 || tr.height <= 0)
    return invalidArgument("render: the tracing has no size (" + std::to_string(tr.width) + "x" +
                           std::to_string(tr.height) + ")");
  if (!(o.lineWidth > 0) || !std::isfinite(o.lineWidth))
    return invalidArgument("line-width must be a finite number > 0");
  const double sx = double(outW) / tr.width, sy = double(outH) / tr.height;
  ScanlineAccumulator<1> fill(0, 0, outW, outH, o.antialias);
  std::vector<Point2> pts;
  const double one = 1;
  for (const auto& p : tr.paths) {
    pts.clear();
    flatten(p.outline, sx, sy, pts);
    fill.addPolygon(pts, &one);
  }
  const double r = 0.5 * o.lineWidth * std::sqrt(sx * sy);
  StrokeCoverage black(outW, r, o.antialias), white(outW, r, o.antialias);
  for (const auto& st : strokes) {
    pts.clear();
    flatten(st.outline, sx, sy, pts);
    if (st.outline.closed) pts.push_back(pts.front());
    (st.white ? white : black).addPolyline(pts);
  }
  const bool hasBlack = !black.empty(), hasWhite = !white.empty();
  const bool evenOdd = o.rule == FillRule::EvenOdd, aa = o.antialias;
  std::vector<uint8_t> out(size_t(outW) * size_t(outH));
  std::vector<double> cb(static_cast<size_t>(outW)), cw(static_cast<size_t>(outW));
  fill.sweep([&](int y, const double* v) {
    if (hasBlack) black.row(y, cb.data());
    if (hasWhite) white.row(y, cw.data());
    uint8_t* row = &out[size_t(y) * size_t(outW)];
    for (int x = 0; x < outW; ++x) {
      const double c = ruleCoverage(v[x], evenOdd, aa);
      double g = 1 - c;
      if (hasBlack) g *= 1 - cb[size_t(x)];
      if (hasWhite) g = g * (1 - cw[size_t(x)]) + cw[size_t(x)];
      row[x] = uint8_t(std::floor(g * 255 + 0.5));
    }
  });
  return out;
}

}  // namespace wt
