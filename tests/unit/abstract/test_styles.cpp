// abstract/styles.h: GI 2020 section 4, contours, RDP, Fourier descriptors,
// the shapes' SVG, k-means palette and per-region black and white.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "abstract/synthetic_images.h"
#include "segment/seg_eval_support.h"
#include "test_support.h"
#include "wholetone/abstract/abstraction.h"

using namespace wt;
using namespace wt::test;

TEST_CASE("4: contours reproduce each region exactly, holes included", "[regiongrowth]") {
  // A 7x7 ring (hole in the middle) plus a pixel touching it diagonally.
  const int W = 12, H = 10;
  ImageRGBA8 photo = wt::test::flatImage(W, H, 10, 200, 30);
  std::vector<int32_t> members;
  for (int y = 1; y <= 7; ++y)
    for (int x = 1; x <= 7; ++x)
      if (!(x >= 3 && x <= 5 && y >= 3 && y <= 5)) members.push_back(y * W + x);
  members.push_back(8 * W + 8);  // diagonal neighbour of (7,7)
  RegionCollector rc;
  rc.onRegion(0, members.data(), members.size(), false);
  std::vector<RegionShape> shapes = traceRegionContours(photo, rc);
  REQUIRE(shapes.size() == 1);
  int outer = 0, holes = 0;
  for (auto& c : shapes[0].contours) (c.hole ? holes : outer)++;
  CHECK(outer == 1);  // the diagonal pixel stays in the outer contour
  CHECK(holes == 1);
  CHECK(shapes[0].area == int64_t(members.size()));
  ImageRGBA8 bg = wt::test::flatImage(W, H, 0, 0, 0);
  shapes[0].colour = {255, 255, 255};
  ImageRGBA8 out = renderShapes(bg, shapes);
  std::set<int32_t> in(members.begin(), members.end());
  for (int i = 0; i < W * H; ++i) CHECK((out.pixels[size_t(i) * 4] == 255) == (in.count(i) == 1));
}

TEST_CASE("4: Ramer-Douglas-Peucker keeps corners and drops small wiggles", "[regiongrowth]") {
  // A 20x10 rectangle with extra collinear points and a 1-pixel bump.
  std::vector<PointF> poly = {{0, 0},  {5, 0},  {10, 0},  {10, 1},  {11, 1},
                              {11, 0}, {20, 0}, {20, 10}, {10, 10}, {0, 10}};
  std::vector<PointF> s = simplifyRdp(poly, 4.0);
  REQUIRE(s.size() == 4);
  std::set<std::pair<double, double>> got;
  for (auto& p : s) got.insert({p.x, p.y});
  CHECK(got == std::set<std::pair<double, double>>{{0, 0}, {20, 0}, {20, 10}, {0, 10}});
  // epsilon 0 keeps the bump but not the collinear points.
  CHECK(simplifyRdp(poly, 0.0).size() == 8);
  // Degenerate input.
  CHECK(simplifyRdp({{0, 0}, {1, 1}}, 1).empty());
}

TEST_CASE("4: Fourier descriptors smooth a shape towards an ellipse", "[regiongrowth]") {
  // A 40x40 square: keeping 7 coefficients (frequencies -3..3) rounds its
  // corners while the centroid and roughly the area stay.
  std::vector<PointF> sq = {{0, 0}, {40, 0}, {40, 40}, {0, 40}};
  std::vector<PointF> f = smoothFourier(sq, 7);
  REQUIRE(f.size() >= 8);
  double cx = 0, cy = 0, area = 0, maxR = 0, minR = 1e9;
  for (size_t i = 0; i < f.size(); ++i) {
    cx += f[i].x / f.size();
    cy += f[i].y / f.size();
    const PointF& a = f[i];
    const PointF& b = f[(i + 1) % f.size()];
    area += 0.5 * (a.x * b.y - b.x * a.y);
  }
  for (auto& p : f) {
    double r = std::hypot(p.x - 20, p.y - 20);
    maxR = std::max(maxR, r);
    minR = std::min(minR, r);
  }
  CHECK(cx == Approx(20).margin(0.5));
  CHECK(cy == Approx(20).margin(0.5));
  CHECK(std::fabs(area) == Approx(1600).epsilon(0.15));
  CHECK(maxR < 28.28);  // the corners (at 28.3) are cut
  CHECK(minR > 17);
  // More coefficients follow the square more closely.
  std::vector<PointF> f2 = smoothFourier(sq, 41);
  double maxR2 = 0;
  for (auto& p : f2) maxR2 = std::max(maxR2, std::hypot(p.x - 20, p.y - 20));
  CHECK(maxR2 > maxR);
  CHECK(smoothFourier(sq, 1).empty());
}

TEST_CASE("4: SVG output is minimal, well formed and self-contained", "[regiongrowth]") {
  RegionShape a;
  a.region = 0;
  a.area = 100;
  a.colour = {255, 0, 0};
  a.contours.push_back({{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, false});
  RegionShape b = a;
  b.region = 1;
  b.area = 4;
  b.colour = {0, 0, 255};
  b.contours[0].points = {{2, 2}, {4, 2}, {4, 4}, {2, 4}};
  ImageRGBA8 bg = wt::test::flatImage(10, 10, 128, 128, 128);
  std::string svg = shapesToSvg(10, 10, {b, a}, bg, {255, 255, 255}, 2);
  CHECK(svg.rfind("<?xml", 0) == 0);
  CHECK(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\"") != std::string::npos);
  CHECK(svg.find("</svg>") != std::string::npos);
  CHECK(svg.find("<script") == std::string::npos);
  CHECK(svg.find("href=\"http") == std::string::npos);
  CHECK(svg.find("data:image/png;base64,") != std::string::npos);
  // Largest first: the red square's path comes before the blue one's.
  size_t red = svg.find("fill=\"#ff0000\""), blue = svg.find("fill=\"#0000ff\"");
  REQUIRE(red != std::string::npos);
  REQUIRE(blue != std::string::npos);
  CHECK(red < blue);
  CHECK(svg.find("d=\"M20 20l20 0 0 20-20 0z\"") != std::string::npos);  // tenths, relative
  // Balanced angle brackets and quotes.
  CHECK(std::count(svg.begin(), svg.end(), '<') == std::count(svg.begin(), svg.end(), '>'));
  CHECK(std::count(svg.begin(), svg.end(), '"') % 2 == 0);
}

TEST_CASE("4: k-means palette and per-region black and white", "[regiongrowth]") {
  // Reference with exactly three colours: k = 8 gives exactly those three.
  ImageRGBA8 ref = squareImage(20, 20, 5, 5, 6, {255, 0, 0}, {0, 0, 255});
  for (int x = 0; x < 20; ++x) {
    uint8_t* p = &ref.pixels[size_t(x) * 4];
    p[0] = p[1] = p[2] = 255;
  }
  auto pal = paletteFromImage(ref, 8);
  REQUIRE(pal.isOk());
  CHECK(pal.value().distinctColours == 3);
  CHECK(pal.value().requestedK == 8);
  REQUIRE(pal.value().colours.size() == 3);
  std::set<uint32_t> got;
  for (auto& c : pal.value().colours) got.insert((uint32_t(c.r) << 16) | (c.g << 8) | c.b);
  CHECK(got == std::set<uint32_t>{0xff0000u, 0x0000ffu, 0xffffffu});
  // k = 2 on two well separated clusters finds one colour per cluster.
  ImageRGBA8 two = stepImage(40, 20, 20, {30, 30, 30}, {220, 220, 220}, 5);
  auto p2 = paletteFromImage(two, 2);
  REQUIRE(p2.isOk());
  REQUIRE(p2.value().colours.size() == 2);
  CHECK(int(p2.value().colours[0].r) == Approx(30).margin(4));
  CHECK(int(p2.value().colours[1].r) == Approx(220).margin(4));
  // Recolouring a photo-like step image: every pixel gets a palette colour,
  // each side its nearest one.
  ImageRGBA8 photo = stepImage(40, 20, 20, {60, 40, 40}, {200, 190, 180}, 8);
  ParamSet ps;
  auto seg = segmentRegionGrowth(photo, ps);
  REQUIRE(seg.isOk());
  FlatRegions flat;
  flat.labels = seg.value();
  ImageRGBA8 out = renderPalette(photo, flat, p2.value().colours);
  CHECK(int(out.pixels[0]) == int(p2.value().colours[0].r));
  CHECK(int(out.pixels[(20 * 40 - 1) * 4]) == int(p2.value().colours[1].r));
  ImageRGBA8 bw = renderBlackWhite(photo, flat);
  size_t agree = 0;
  for (size_t i = 0; i < bw.size(); ++i) {
    uint8_t v = bw.pixels[4 * i];
    CHECK((v == 0 || v == 255));
    agree += v == ((i % 40) < 20 ? 0 : 255);
  }
  // Each side is one region thresholded on its own (a region may reach a
  // pixel across the step, see the growth tests).
  CHECK(agree >= bw.size() * 97 / 100);
}
