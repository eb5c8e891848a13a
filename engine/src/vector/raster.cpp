// raster.cpp - bitmap scaling, outline rasterisation, stroke drawing; see vector/raster.h.
#include "wholetone/vector/raster.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "wholetone/core/image_io.h"

namespace wt {

namespace {

constexpr double kMaxOutputPixels = 400e6;

struct Edge {
  double x0, y0, x1, y1;
};

// Flattens an outline into points (scaled), appended to pts.
void flatten(const Outline& o, double scale, std::vector<Point2>& pts) {
  Point2 cur{o.start.x * scale, o.start.y * scale};
  pts.push_back(cur);
  for (const Segment& s : o.segments) {
    Point2 c0{s.c[0].x * scale, s.c[0].y * scale}, c1{s.c[1].x * scale, s.c[1].y * scale},
        c2{s.c[2].x * scale, s.c[2].y * scale};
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
    flatten(p.outline, scale, pts);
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
    std::sort(b, en, [](const Cross& p, const Cross& q) { return p.x < q.x; });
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
    flatten(st.outline, scale, pts);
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

}  // namespace wt
