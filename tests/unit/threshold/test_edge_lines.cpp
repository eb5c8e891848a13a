// threshold/edge_lines.h: lines between same-coloured contrasting regions
// (Xu & Kaplan 2008 section 5), drawn in the raster and the SVG.
#include <string>

#include "vector/trace_test_support.h"
#include "wholetone/threshold/edge_lines.h"
#include "wholetone/vector/raster.h"
#include "wholetone/vector/svg.h"

using namespace wt;
using namespace wt::test;

TEST_CASE("edge lines between same-coloured contrasting regions", "[edge-lines]") {
  // Three vertical bands: 0 | 1 | 2. Regions 0 and 1 are both white but
  // very different in colour; 1 and 2 are alike.
  LabelImage labels;
  labels.width = 30, labels.height = 20, labels.numRegions = 3;
  labels.labels.resize(labels.size());
  ImageRGBA8 photo;
  photo.width = 30, photo.height = 20;
  photo.pixels.resize(photo.size() * 4);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 30; ++x) {
      int l = x < 10 ? 0 : x < 20 ? 1 : 2;
      labels.labels[size_t(y) * 30 + x] = l;
      uint8_t v = l == 0 ? 250 : l == 1 ? 40 : 50;
      uint8_t* p = &photo.pixels[(size_t(y) * 30 + x) * 4];
      p[0] = p[1] = p[2] = v, p[3] = 255;
    }
  auto g = buildRegionGraph(labels, photo);
  REQUIRE(g.isOk());
  std::vector<uint8_t> black = {0, 0, 0};
  auto chains = findEdgeChains(labels, g.value(), black, 0.3);
  REQUIRE(chains.isOk());
  REQUIRE(chains.value().size() == 1);
  const EdgeChain& ch = chains.value()[0];
  CHECK(ch.a == 0);
  CHECK(ch.b == 1);
  CHECK_FALSE(ch.closed);
  CHECK_FALSE(ch.white);
  REQUIRE(ch.points.size() == 21);  // the crack x = 10 from y = 0 to 20
  for (const auto& p : ch.points) CHECK(p.x == 10);
  // Opposite colours: no line; threshold 1: no line.
  auto none = findEdgeChains(labels, g.value(), {0, 1, 1}, 0.3);
  REQUIRE(none.isOk());
  CHECK(none.value().empty());
  auto none2 = findEdgeChains(labels, g.value(), black, 1.0);
  REQUIRE(none2.isOk());
  CHECK(none2.value().empty());
  // Smoothed into a straight stroke, drawn into a raster and the SVG.
  auto strokes = fitEdgeLines(chains.value(), TraceOptions{});
  REQUIRE(strokes.size() == 1);
  auto bm = renderRegions(labels, black);
  REQUIRE(bm.isOk());
  Bitmap raster = bm.value();
  drawStrokes(raster, strokes, 2.0, 1.0);
  int64_t inked = 0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 30; ++x) {
      bool b = raster.bits[size_t(y) * 30 + x] != 0;
      inked += b;
      if (b) CHECK((x == 9 || x == 10));
    }
  CHECK(inked >= 36);
  Tracing empty;
  empty.width = 30, empty.height = 20;
  SvgOptions so;
  so.lineWidth = 2;
  auto svg = writeSvg(empty, so, strokes);
  REQUIRE(svg.isOk());
  CHECK(svg.value().find("stroke=\"#000\"") != std::string::npos);
  CHECK(svg.value().find("stroke-width=\"20\"") != std::string::npos);
  // Closed loop: a white square region inside another white, contrasting.
  LabelImage l2 = labels;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 30; ++x)
      l2.labels[size_t(y) * 30 + x] = (x >= 5 && x < 15 && y >= 5 && y < 12) ? 1 : 0;
  l2.numRegions = 2;
  auto g2 = buildRegionGraph(l2, photo);
  REQUIRE(g2.isOk());
  auto loops = findEdgeChains(l2, g2.value(), {1, 1}, 0.0);
  REQUIRE(loops.isOk());
  REQUIRE(loops.value().size() == 1);
  CHECK(loops.value()[0].closed);
  CHECK(loops.value()[0].white);
  CHECK(loops.value()[0].points.size() == 34);
  CHECK_FALSE(findEdgeChains(l2, g2.value(), {1}, 0.0).isOk());
}

TEST_CASE("edge-line fitting: short chains after long ones", "[edge-lines]") {
  // Regression: a one-crack chain must not reuse the previous chain's sums.
  std::vector<EdgeChain> chains(3);
  for (int k = 0; k <= 40; ++k) chains[0].points.push_back({k, k / 3});
  chains[1].points = {{5, 5}, {5, 6}};
  chains[2].points = {{0, 0}};
  for (int k = 0; k <= 12; ++k) chains[2].points.push_back({1 + k, 0});
  auto strokes = fitEdgeLines(chains, TraceOptions{});
  REQUIRE(strokes.size() == 3);
  const Outline& shortLine = strokes[1].outline;
  CHECK(shortLine.start.x == 5);
  CHECK(shortLine.start.y == 5);
  REQUIRE(shortLine.segments.size() == 1);
  CHECK(shortLine.segments[0].c[2].y == 6);
  // Open outlines end exactly at the chain's last point.
  CHECK(strokes[0].outline.segments.back().c[2].x == 40);
  CHECK(strokes[2].outline.segments.back().c[2].x == 13);
}
