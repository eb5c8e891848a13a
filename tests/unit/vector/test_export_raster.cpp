// vector/raster.h, the exports' renderer: output sizes, exact area coverage
// of known shapes, grey only along edges, x and y scaled apart, hard
// sampling equal to the old rasteriser, anti-aliased strokes, layers.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "vector/trace_test_support.h"
#include "wholetone/vector/raster.h"
#include "wholetone/vector/trace.h"

using namespace wt;
using namespace wt::test;

namespace {

// Coverage (0..1) per pixel of closed polygons under the accumulator.
std::vector<double> coverage(int w, int h, const std::vector<std::vector<Point2>>& polys, bool aa,
                             FillRule rule = FillRule::NonZero) {
  ScanlineAccumulator<1> acc(0, 0, w, h, aa);
  const double one = 1;
  for (const auto& p : polys) acc.addPolygon(p, &one);
  std::vector<double> cov(size_t(w) * h, -1);
  acc.sweep([&](int y, const double* v) {
    for (int x = 0; x < w; ++x) {
      double a = std::fabs(v[x]);
      if (rule == FillRule::EvenOdd) {
        a = std::fmod(a, 2.0);
        a = a > 1 ? 2 - a : a;
      }
      cov[size_t(y) * w + x] = std::min(1.0, a);
    }
  });
  return cov;
}

double shoelace(const std::vector<Point2>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Point2& u = p[i];
    const Point2& v = p[(i + 1) % p.size()];
    a += u.x * v.y - v.x * u.y;
  }
  return 0.5 * a;
}

std::vector<Point2> circle(double cx, double cy, double r, int n) {
  std::vector<Point2> p;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * 3.14159265358979323846 * k / n;
    p.push_back({cx + r * std::cos(t), cy + r * std::sin(t)});
  }
  return p;
}

// Distance from the centre of pixel (x, y) to the nearest polygon edge.
double edgeDistance(const std::vector<std::vector<Point2>>& polys, int x, int y) {
  double best = 1e300;
  const double px = x + 0.5, py = y + 0.5;
  for (const auto& p : polys)
    for (size_t i = 0; i < p.size(); ++i) {
      const Point2 a = p[i], b = p[(i + 1) % p.size()];
      const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
      double t = l2 > 0 ? ((px - a.x) * dx + (py - a.y) * dy) / l2 : 0;
      t = std::min(1.0, std::max(0.0, t));
      best = std::min(best, std::hypot(px - a.x - t * dx, py - a.y - t * dy));
    }
  return best;
}

}  // namespace

TEST_CASE("export raster: output sizes are checked", "[raster][export]") {
  CHECK(checkOutputSize(1, 1).isOk());
  CHECK(checkOutputSize(20000, 20000).isOk());  // exactly 400 MP
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {0.0, -1.0, 2.5, std::nan(""), inf, -inf}) {
    Status s = checkOutputSize(bad, 10);
    CHECK(s.code() == StatusCode::InvalidArgument);
    CHECK(s.message().find("output size") != std::string::npos);
    CHECK(checkOutputSize(10, bad).code() == StatusCode::InvalidArgument);
  }
  CHECK(checkOutputSize(20000, 20001).code() == StatusCode::TooLarge);
  CHECK(checkOutputSize(1e9, 1).code() == StatusCode::TooLarge);
  Tracing tr;
  tr.width = 10, tr.height = 10;
  CHECK(renderTracingGrey(tr, {}, 0, 5, RenderOptions{}).status().code() ==
        StatusCode::InvalidArgument);
  CHECK(renderTracingGrey(tr, {}, -3, 5, RenderOptions{}).status().code() ==
        StatusCode::InvalidArgument);
  CHECK(renderTracingGrey(tr, {}, 30000, 30000, RenderOptions{}).status().code() ==
        StatusCode::TooLarge);
  Tracing empty;
  CHECK(renderTracingGrey(empty, {}, 5, 5, RenderOptions{}).status().code() ==
        StatusCode::InvalidArgument);
  RenderOptions badWidth;
  badWidth.lineWidth = std::nan("");
  CHECK_FALSE(renderTracingGrey(tr, {}, 5, 5, badWidth).isOk());
}

TEST_CASE("export raster: coverage of a square and a disc is their area", "[raster][export]") {
  // A square with fractional corners: its exact area, 1 inside, 0 outside,
  // grey only in the pixels its edges cross.
  const std::vector<Point2> sq = {{10.3, 20.7}, {30.1, 20.7}, {30.1, 41.9}, {10.3, 41.9}};
  auto cov = coverage(48, 50, {sq}, true);
  double sum = 0;
  for (int y = 0; y < 50; ++y)
    for (int x = 0; x < 48; ++x) {
      const double c = cov[size_t(y) * 48 + x];
      sum += c;
      const bool in = x >= 11 && x < 30 && y >= 21 && y < 41;
      const bool out = x < 10 || x > 30 || y < 20 || y > 41;
      if (in) CHECK(c == Approx(1).margin(1e-12));
      if (out) CHECK(c == Approx(0).margin(1e-12));
    }
  CHECK(sum == Approx((30.1 - 10.3) * (41.9 - 20.7)).epsilon(1e-12));
  // The partial pixel at the top-left corner: (1 - 0.3) * (1 - 0.7).
  CHECK(cov[size_t(20) * 48 + 10] == Approx(0.7 * 0.3).margin(1e-12));
  CHECK(cov[size_t(20) * 48 + 20] == Approx(0.3).margin(1e-12));  // top edge
  CHECK(cov[size_t(30) * 48 + 30] == Approx(0.1).margin(1e-12));  // right edge

  // A disc (polygon of 720 sides), clockwise and anticlockwise alike; grey
  // only within a pixel of its boundary.
  std::vector<Point2> disc = circle(40.25, 30.6, 22.3, 720);
  for (int dir = 0; dir < 2; ++dir) {
    if (dir) std::reverse(disc.begin(), disc.end());
    auto dc = coverage(90, 70, {disc}, true);
    double area = 0;
    for (int y = 0; y < 70; ++y)
      for (int x = 0; x < 90; ++x) {
        const double c = dc[size_t(y) * 90 + x];
        area += c;
        if (c > 1e-9 && c < 1 - 1e-9) CHECK(edgeDistance({disc}, x, y) < 0.7072);
      }
    CHECK(area == Approx(std::fabs(shoelace(disc))).epsilon(1e-9));
    CHECK(std::fabs(shoelace(disc)) == Approx(3.14159265 * 22.3 * 22.3).epsilon(1e-4));
  }
  // A hole: even-odd and non-zero agree for opposite orientations.
  std::vector<Point2> hole = circle(40.25, 30.6, 9.1, 360);
  std::reverse(hole.begin(), hole.end());
  auto nz = coverage(90, 70, {circle(40.25, 30.6, 22.3, 720), hole}, true, FillRule::NonZero);
  auto eo = coverage(90, 70, {circle(40.25, 30.6, 22.3, 720), hole}, true, FillRule::EvenOdd);
  double a1 = 0, maxDiff = 0;
  for (size_t i = 0; i < nz.size(); ++i)
    a1 += nz[i], maxDiff = std::max(maxDiff, std::fabs(nz[i] - eo[i]));
  CHECK(maxDiff < 1e-9);
  CHECK(a1 == Approx(3.14159265 * (22.3 * 22.3 - 9.1 * 9.1)).epsilon(1e-3));
}

TEST_CASE("export raster: shapes outside and across the window", "[raster][export]") {
  // A square sticking out on all sides: what is inside the window is covered.
  auto cov = coverage(20, 10, {{{-5.5, -3.2}, {25.7, -3.2}, {25.7, 14.0}, {-5.5, 14.0}}}, true);
  for (double c : cov) CHECK(c == Approx(1).margin(1e-12));
  // A slanted edge crossing x = 0: the exact area right of it.
  auto tri = coverage(10, 10, {{{-4, 0}, {6, 10}, {-4, 10}}}, true);
  double sum = 0;
  for (double c : tri) sum += c;
  CHECK(sum == Approx(18).epsilon(1e-12));  // the part of the triangle with x >= 0
  // A window in the middle of a shape sees only its part.
  ScanlineAccumulator<1> acc(100, 50, 10, 10, true);
  const double one = 1;
  acc.addPolygon({{95.5, 45}, {105.5, 45}, {105.5, 65}, {95.5, 65}}, &one);
  double s2 = 0;
  int rows = 0;
  acc.sweep([&](int y, const double* v) {
    CHECK(y == 50 + rows++);
    for (int x = 0; x < 10; ++x) s2 += std::fabs(v[x]);
  });
  CHECK(rows == 10);
  CHECK(s2 == Approx(55).epsilon(1e-12));  // columns 100..105.5 of 10 rows
}

TEST_CASE("export raster: x and y scale apart, and the picture covers the out size",
          "[raster][export]") {
  Bitmap b = blankBitmap(64, 48);
  disc(b, 30, 24, 16);
  rect(b, 40, 5, 60, 15);
  rect(b, 50, 36, 64, 48);  // touches the right and bottom borders
  auto tr = traceBitmap(b, TraceOptions{});
  REQUIRE(tr.isOk());
  const int W = 203, H = 97;  // sx 3.17, sy 2.02
  for (bool aa : {true, false}) {
    RenderOptions ro;
    ro.antialias = aa;
    auto grey = renderTracingGrey(tr.value(), {}, W, H, ro);
    REQUIRE(grey.isOk());
    REQUIRE(grey.value().size() == size_t(W) * H);
    const std::vector<uint8_t>& g = grey.value();
    // The far corner is black: the border rectangle reaches the out size.
    CHECK(g[size_t(H - 1) * W + W - 1] == 0);
    CHECK(g[0] == 255);
    // Sampled back at each source pixel's centre: the bitmap, away from edges.
    int64_t agree = 0, total = 0;
    for (int y = 2; y < 46; ++y)
      for (int x = 2; x < 62; ++x) {
        bool uniform = true;
        for (int dy = -2; dy <= 2; ++dy)
          for (int dx = -2; dx <= 2; ++dx) uniform &= b.black(x + dx, y + dy) == b.black(x, y);
        if (!uniform) continue;
        const int ox = int((x + 0.5) * W / 64), oy = int((y + 0.5) * H / 48);
        ++total;
        agree += (g[size_t(oy) * W + ox] < 128) == b.black(x, y);
      }
    CHECK(total > 1500);
    CHECK(agree == total);
    // Black area scales by sx * sy (the tracer's curves cut a little off
    // the pixel disc's staircase: 792 of its 812 pixels).
    double black = 0, src = 0;
    for (uint8_t v : g) black += (255 - v) / 255.0;
    for (uint8_t v : b.bits) src += v;
    CHECK(black / (double(W) * H) == Approx(src / (64.0 * 48)).epsilon(0.04));
    // Anti-aliasing gives grey only near the outline; hard sampling none.
    int greys = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const uint8_t v = g[size_t(y) * W + x];
        if (v == 0 || v == 255) continue;
        ++greys;
        // The source pixel under this one is next to a colour change.
        const int sx0 = int((x + 0.5) * 64 / W), sy0 = int((y + 0.5) * 48 / H);
        bool edge = false;
        for (int dy = -2; dy <= 2; ++dy)
          for (int dx = -2; dx <= 2; ++dx) {
            const int xx = std::min(63, std::max(0, sx0 + dx)),
                      yy = std::min(47, std::max(0, sy0 + dy));
            edge |= b.black(xx, yy) != b.black(sx0, sy0);
          }
        CHECK(edge);
      }
    if (aa)
      CHECK(greys > 200);
    else
      CHECK(greys == 0);
  }
}

TEST_CASE("export raster: hard sampling is the old rasteriser's at a uniform scale",
          "[raster][export]") {
  Bitmap b = blankBitmap(64, 48);
  disc(b, 30, 24, 16);
  disc(b, 30, 24, 6, 0);
  rect(b, 40, 5, 60, 15);
  auto tr = traceBitmap(b, TraceOptions{});
  REQUIRE(tr.isOk());
  // Edge lines of one colour, so drawing order does not matter.
  std::vector<StrokedOutline> lines(2);
  lines[0].outline.start = {3, 40};
  lines[0].outline.closed = false;
  Segment seg;
  seg.kind = SegmentKind::Line;
  seg.c[2] = {25.5, 44.25};
  lines[0].outline.segments.push_back(seg);
  seg.kind = SegmentKind::Curve;
  seg.c[0] = {30, 47}, seg.c[1] = {40, 30}, seg.c[2] = {55, 33};
  lines[0].outline.segments.push_back(seg);
  lines[1].outline.start = {50, 2};
  lines[1].outline.closed = false;
  seg.kind = SegmentKind::Line;
  seg.c[2] = {50, 2};  // a dot
  lines[1].outline.segments.push_back(seg);
  for (double scale : {1.0, 3.0}) {
    for (FillRule rule : {FillRule::EvenOdd, FillRule::NonZero}) {
      auto old = rasterizeTracing(tr.value(), scale, rule);
      REQUIRE(old.isOk());
      Bitmap withLines = old.value();
      drawStrokes(withLines, lines, 2.5, scale);
      RenderOptions ro;
      ro.antialias = false;
      ro.rule = rule;
      ro.lineWidth = 2.5;
      auto fills = renderTracingGrey(tr.value(), {}, old.value().width, old.value().height, ro);
      auto both = renderTracingGrey(tr.value(), lines, old.value().width, old.value().height, ro);
      REQUIRE(fills.isOk());
      REQUIRE(both.isOk());
      CHECK(encodePngGray8(old.value().width, old.value().height, fills.value()) ==
            encodeBitmapPng(old.value()));
      CHECK(encodePngGray8(old.value().width, old.value().height, both.value()) ==
            encodeBitmapPng(withLines));
    }
  }
}

TEST_CASE("export raster: anti-aliased strokes cover their area", "[raster][export]") {
  auto strokeArea = [](std::vector<Point2> pts, double r, int w, int h, double* maxCov) {
    StrokeCoverage sc(w, r, true);
    sc.addPolyline(pts);
    std::vector<double> row(static_cast<size_t>(w));
    double sum = 0;
    *maxCov = 0;
    for (int y = 0; y < h; ++y) {
      sc.row(y, row.data());
      for (double c : row) {
        CHECK(c >= 0);
        CHECK(c <= 1 + 1e-12);
        sum += c;
        *maxCov = std::max(*maxCov, c);
      }
    }
    return sum;
  };
  const double pi = 3.14159265358979323846;
  double mx = 0;
  // Horizontal, slanted (30 degrees) and thin lines: length x width plus
  // the two round caps.
  for (double angle : {0.0, 30.0, 45.0, 77.0}) {
    const double t = angle * pi / 180, L = 40, r = 1.5;
    const Point2 a{10.3, 20.45}, b{a.x + L * std::cos(t), a.y + L * std::sin(t)};
    const double area = strokeArea({a, b}, r, 80, 80, &mx);
    CHECK(area == Approx(2 * r * L + pi * r * r).epsilon(0.01));
    CHECK(mx == Approx(1).margin(1e-9));
  }
  // A half-pixel line: exactly half a pixel per column along it (its two
  // tiny caps count about 0.25 each instead of pi r^2 / 2 = 0.1: the
  // distance approximation at caps is coarse below a pixel), never a full pixel.
  const double thin = strokeArea({{5.5, 10.2}, {45.5, 10.2}}, 0.25, 60, 30, &mx);
  CHECK(thin == Approx(0.5 * 40 + pi * 0.0625).epsilon(0.03));
  CHECK(mx < 0.75);
  {
    StrokeCoverage sc(60, 0.25, true);
    sc.addPolyline({{5.5, 10.2}, {45.5, 10.2}});
    std::vector<double> r9(60), r10(60);
    for (int y = 0; y <= 10; ++y) sc.row(y, y == 9 ? r9.data() : r10.data());
    CHECK(r9[20] + r10[20] == Approx(0.5).margin(1e-12));
    CHECK(r10[20] == Approx(0.45).margin(1e-12));
  }
  // A closed polyline (a square of side 20, r = 1) does not darken its
  // corners twice: the outer offset (A + P r + pi r^2) minus the inner one
  // ((20 - 2r)^2).
  const double ring =
      strokeArea({{10, 10}, {30, 10}, {30, 30}, {10, 30}, {10, 10}}, 1, 40, 40, &mx);
  CHECK(ring == Approx(80 * 2 + pi - 4).epsilon(0.02));
  // A dot is a disc.
  CHECK(strokeArea({{20.2, 20.7}}, 3, 40, 40, &mx) == Approx(pi * 9).epsilon(0.02));
  // Hard strokes: only 0 and 1.
  StrokeCoverage hard(40, 1.5, false);
  hard.addPolyline({{5, 5}, {35, 25}});
  std::vector<double> row(40);
  for (int y = 0; y < 40; ++y) {
    hard.row(y, row.data());
    for (double c : row) CHECK((c == 0 || c == 1));
  }
}

TEST_CASE("export raster: layers composite front to back like painting bottom first",
          "[raster][export]") {
  // Three overlapping squares, half-transparent edges; compare with
  // compositing each layer's own coverage bottom to top.
  std::vector<ColourLayer> layers(3);
  layers[0].colour = {200, 10, 10};
  layers[0].polygons = {{{2.3, 2.6}, {40.2, 2.6}, {40.2, 30.4}, {2.3, 30.4}}};
  layers[1].colour = {10, 200, 10};
  layers[1].polygons = {circle(25.1, 15.3, 9.7, 200)};
  layers[2].colour = {10, 10, 200};
  layers[2].polygons = {{{20.5, 10.5}, {44.0, 12.25}, {30.0, 33.0}},
                        {{25, 15}, {30, 15}, {30, 20}, {25, 20}}};  // with a hole
  ImageRGBA8 img;
  img.width = 46, img.height = 36;
  img.pixels.assign(img.size() * 4, 255);
  for (size_t i = 0; i < img.size(); ++i) img.pixels[4 * i] = uint8_t(i % 256);
  ImageRGBA8 base = img;
  paintLayers(img, layers, true);
  std::vector<double> ref(img.size() * 3);
  for (size_t i = 0; i < img.size(); ++i)
    for (int c = 0; c < 3; ++c) ref[3 * i + c] = base.pixels[4 * i + c];
  for (const auto& l : layers) {
    auto cov = coverage(46, 36, l.polygons, true, FillRule::EvenOdd);
    const double col[3] = {double(l.colour.r), double(l.colour.g), double(l.colour.b)};
    for (size_t i = 0; i < img.size(); ++i)
      for (int c = 0; c < 3; ++c) ref[3 * i + c] += (col[c] - ref[3 * i + c]) * cov[i];
  }
  int maxDiff = 0;
  for (size_t i = 0; i < img.size(); ++i)
    for (int c = 0; c < 3; ++c)
      maxDiff = std::max(
          maxDiff, std::abs(int(img.pixels[4 * i + c]) - int(std::floor(ref[3 * i + c] + 0.5))));
  CHECK(maxDiff <= 1);
  // Hard: exactly the colour of the topmost layer whose inside has the pixel centre.
  ImageRGBA8 hard = base;
  paintLayers(hard, layers, false);
  CHECK(hard.pixels[(size_t(5) * 46 + 5) * 4 + 0] == 200);
  CHECK(hard.pixels[(size_t(17) * 46 + 27) * 4 + 1] == 200);  // the hole shows the disc
  CHECK(hard.pixels[(size_t(25) * 46 + 30) * 4 + 2] == 200);  // the triangle on top
  CHECK(hard.pixels[(size_t(34) * 46 + 44) * 4 + 0] == base.pixels[(size_t(34) * 46 + 44) * 4]);
}
