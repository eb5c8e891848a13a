// vector/trace.h - the Selinger 2003 tracer: stage behaviour, topology on
// synthetic shapes, and fidelity checked with an independent renderer
// (rsvg-convert).
#include <algorithm>
#include <string>

#include "vector/trace_test_support.h"
#include "wholetone/segment/segment.h"
#include "wholetone/threshold/morphology.h"
#include "wholetone/threshold/region_graph.h"
#include "wholetone/vector/raster.h"
#include "wholetone/vector/svg.h"
#include "wholetone/vector/trace.h"

using namespace wt;
using namespace wt::test;

namespace {

int64_t shoelace2(const std::vector<IPoint>& p) {
  int64_t s = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const IPoint& a = p[i];
    const IPoint& b = p[(i + 1) % p.size()];
    s += int64_t(a.x) * b.y - int64_t(b.x) * a.y;
  }
  return s;
}

// The synthetic test sheet: squares, discs, rings and letter-like shapes.
Bitmap shapeSheet(int& shapes, int& holes) {
  Bitmap b = blankBitmap(260, 140);
  rect(b, 10, 10, 40, 40);                       // square
  disc(b, 70, 25, 15);                           // disc
  disc(b, 115, 25, 17), disc(b, 115, 25, 9, 0);  // ring
  // "B": a bar with two rectangular bowls (two holes)
  rect(b, 150, 8, 185, 62), rect(b, 158, 15, 177, 31, 0), rect(b, 158, 39, 177, 55, 0);
  // "A": two legs and a crossbar (one hole)
  thickSegment(b, 200, 62, 215, 10, 4), thickSegment(b, 215, 10, 230, 62, 4);
  thickSegment(b, 206, 42, 224, 42, 3);
  // "O" with a dot inside it (a black island in a hole)
  disc(b, 40, 100, 28), disc(b, 40, 100, 19, 0), disc(b, 40, 100, 6);
  // "e"-like: ring with a bar and a cut
  disc(b, 110, 100, 25), disc(b, 110, 100, 16, 0), rect(b, 92, 97, 128, 103);
  rect(b, 112, 104, 140, 112, 0);
  // Thin diagonal stroke and a tiny speck (removed by turdsize 2)
  thickSegment(b, 150, 80, 250, 130, 2.5);
  rect(b, 245, 10, 247, 11);
  // Ground truth from pixel connectivity (4 and 8 agree on this sheet).
  int black4 = countComponents(b, 1, false), black8 = countComponents(b, 1, true);
  int white4 = countComponents(b, 0, false), white8 = countComponents(b, 0, true);
  REQUIRE(black4 == black8);
  REQUIRE(white4 == white8);
  shapes = black4 - 1;  // minus the 2-pixel speck
  holes = white4 - 1;   // minus the background
  return b;
}

}  // namespace

TEST_CASE("decomposePaths: orientation, areas, holes and turd size", "[trace]") {
  Bitmap b = blankBitmap(20, 20);
  rect(b, 2, 2, 12, 12);
  rect(b, 5, 5, 8, 9, 0);   // hole of 3x4 = 12 pixels
  rect(b, 15, 15, 16, 17);  // 2-pixel speck
  auto r = decomposePaths(b, 2, TurnPolicy::Minority);
  REQUIRE(r.isOk());
  const auto& paths = r.value();
  REQUIRE(paths.size() == 2);
  CHECK_FALSE(paths[0].hole);
  CHECK(paths[0].area == 100);
  CHECK(shoelace2(paths[0].points) == 200);  // clockwise on screen: positive
  CHECK(paths[1].hole);
  CHECK(paths[1].area == 12);
  CHECK(shoelace2(paths[1].points) == -24);  // holes run the other way
  CHECK(paths[1].parent == 0);
  // turdsize 0 keeps the speck
  auto r0 = decomposePaths(b, 0, TurnPolicy::Minority);
  REQUIRE(r0.isOk());
  CHECK(r0.value().size() == 3);
  // bad input
  Bitmap bad = b;
  bad.bits.pop_back();
  CHECK_FALSE(decomposePaths(bad, 2, TurnPolicy::Minority).isOk());
  CHECK_FALSE(decomposePaths(b, -1, TurnPolicy::Minority).isOk());
}

TEST_CASE("turn policy decides diagonal connections", "[trace]") {
  // Two black pixels touching at a corner, in a mostly white neighbourhood:
  // black is the minority, so "minority" joins them into one path.
  Bitmap b = blankBitmap(10, 10);
  rect(b, 3, 3, 5, 5);
  rect(b, 5, 5, 7, 7);
  auto joined = decomposePaths(b, 0, TurnPolicy::Minority);
  auto apart = decomposePaths(b, 0, TurnPolicy::White);
  auto black = decomposePaths(b, 0, TurnPolicy::Black);
  REQUIRE(joined.isOk());
  REQUIRE(apart.isOk());
  CHECK(joined.value().size() == 1);
  CHECK(joined.value()[0].area == 8);
  CHECK(apart.value().size() == 2);
  CHECK(black.value().size() == 1);
}

TEST_CASE("optimal polygon of a square is its four corners", "[trace]") {
  Bitmap b = blankBitmap(30, 30);
  rect(b, 5, 5, 25, 25);
  auto r = decomposePaths(b, 2, TurnPolicy::Minority);
  REQUIRE(r.isOk());
  REQUIRE(r.value().size() == 1);
  const auto& pts = r.value()[0].points;
  auto poly = optimalPolygon(pts, true);
  REQUIRE(poly.size() == 4);
  auto v = adjustVertices(pts, true, poly);
  for (const auto& p : v) {
    bool cornerX = std::fabs(p.x - 5) < 1e-9 || std::fabs(p.x - 25) < 1e-9;
    bool cornerY = std::fabs(p.y - 5) < 1e-9 || std::fabs(p.y - 25) < 1e-9;
    CHECK(cornerX);
    CHECK(cornerY);
  }
  // alphamax 1: right angles of a large square are corners
  Outline o = smoothPolygon(v, true, 1.0);
  REQUIRE(o.segments.size() == 4);
  for (const auto& s : o.segments) CHECK(s.kind == SegmentKind::Corner);
  // alphamax above 4/3: no corners at all
  Outline round = smoothPolygon(v, true, 1.34);
  for (const auto& s : round.segments) CHECK(s.kind == SegmentKind::Curve);
}

// ---- details of Selinger 2003 as potrace 1.16 implements them -------------
// (regressions: each of these once differed from potrace, which made the
// traced photos slightly less faithful than potrace's; the expected values
// are potrace's.)

TEST_CASE("2.2.1: a path turning back next to its start is not straight", "[trace]") {
  // A 3x1 bar walked from its top-left corner with the inside on the left.
  // Points 1..7 lie within 1/2 of the line y = 1/2, but seen from point 1
  // the chord to point 7, (0,1) -> (1,0), misses point 4 (3,1) by far: so
  // (2, 6) is no possible segment and the polygon is 0 -> 3 -> 5.
  const std::vector<IPoint> bar = {{0, 0}, {0, 1}, {1, 1}, {2, 1}, {3, 1}, {3, 0}, {2, 0}, {1, 0}};
  CHECK(optimalPolygon(bar, true) == std::vector<int>{0, 3, 5});
}

TEST_CASE("2.2.3: equal penalties resolve as potrace resolves them", "[trace]") {
  // A 12-step hole whose polygons 0-3-6-8-10 and 0-3-5-8-10 have the same
  // penalty in exact arithmetic; the midpoint form of the penalty picks the
  // one potrace picks.
  const std::vector<IPoint> hole = {{1, 0}, {1, 1}, {0, 1}, {0, 2}, {1, 2}, {1, 3},
                                    {2, 3}, {2, 2}, {3, 2}, {3, 1}, {3, 0}, {2, 0}};
  CHECK(optimalPolygon(hole, true) == std::vector<int>{0, 3, 6, 8, 10});
}

TEST_CASE("2.3.1: nearly parallel lines put the vertex on its square's boundary", "[trace]") {
  // An open path: 20 steps along y = 0, then a shallow digital line (one
  // step up at x = 60). The two least-squares lines meet about 1 degree
  // apart, far to the right of the vertex (20, 0); the best point of the
  // unit square is then on its right side, not near the lattice vertex.
  std::vector<IPoint> path;
  for (int x = 0; x <= 60; ++x) path.push_back({x, 0});
  for (int x = 60; x <= 100; ++x) path.push_back({x, 1});
  const std::vector<int> poly = {0, 20, int(path.size()) - 1};
  auto v = adjustVertices(path, false, poly);
  REQUIRE(v.size() == 3);
  CHECK(v[1].x == 20.5);
  CHECK(v[1].y < -0.1);
  CHECK(v[1].y > -0.13);
}

TEST_CASE("2.1: the minority turn policy decides in potrace's working copy", "[trace]") {
  // Potrace inverts the inside of every traced path before tracing on and
  // looks at the neighbourhood of an ambiguous vertex in that copy; here
  // this joins two single pixels into one path of area 2 (deciding on the
  // original bitmap left them apart).
  const char* rows[] = {"###.#..#", "..##.#.#", "##....#.", "##..####",
                        "#.#..###", "##.#.#..", "###.###.", "##.#.#.."};
  Bitmap b = blankBitmap(8, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) b.bits[size_t(y) * 8 + size_t(x)] = rows[y][x] == '#';
  auto r = decomposePaths(b, 0, TurnPolicy::Minority);
  REQUIRE(r.isOk());
  std::vector<int64_t> areas;
  for (const auto& p : r.value()) {
    CHECK_FALSE(p.hole);
    areas.push_back(p.area);
  }
  std::sort(areas.begin(), areas.end());
  CHECK(areas == std::vector<int64_t>{2, 7, 28});  // potrace 1.16, turdsize 0
}

TEST_CASE("curve optimisation joins the arcs of a disc", "[trace]") {
  Bitmap b = blankBitmap(120, 120);
  disc(b, 60, 60, 45);
  TraceOptions noOpt;
  noOpt.optTolerance = 0;
  auto plain = traceBitmap(b, noOpt);
  auto opt = traceBitmap(b, TraceOptions{});
  REQUIRE(plain.isOk());
  REQUIRE(opt.isOk());
  CHECK(opt.value().segmentCount() < plain.value().segmentCount() / 2);
  CHECK(opt.value().segmentCount() >= 4);
  // Both stay faithful (self-check with our rasteriser).
  for (const Tracing* t : {&plain.value(), &opt.value()}) {
    auto r = rasterizeTracing(*t, 1, FillRule::NonZero);
    REQUIRE(r.isOk());
    int64_t diff = 0;
    for (size_t i = 0; i < b.size(); ++i) diff += r.value().bits[i] != b.bits[i];
    CHECK(diff < 100);  // pixel centres within a fraction of a pixel of the curve
  }
}

TEST_CASE("synthetic shapes keep their exact topology", "[trace][fidelity]") {
  WT_REQUIRE_RSVG();
  int shapes = 0, holes = 0;
  Bitmap b = shapeSheet(shapes, holes);
  CHECK(shapes == 9);
  CHECK(holes == 6);
  auto tr = traceBitmap(b, TraceOptions{});
  REQUIRE(tr.isOk());
  int outers = 0, holePaths = 0;
  for (const auto& p : tr.value().paths) (p.hole ? holePaths : outers)++;
  CHECK(outers == shapes);
  CHECK(holePaths == holes);
  for (int rule = 0; rule < 2; ++rule)
    for (int compound = 0; compound < 2; ++compound) {
      SvgOptions so;
      so.fillRule = rule ? FillRule::NonZero : FillRule::EvenOdd;
      so.compound = compound != 0;
      auto svg = writeSvg(tr.value(), so);
      REQUIRE(svg.isOk());
      auto grey = renderSvg(svg.value(), b.width, b.height);
      Bitmap rendered = thresholdGrey(b.width, b.height, grey);
      INFO("fill rule " << rule << " compound " << compound);
      CHECK(countComponents(rendered, 1, true) == shapes);
      CHECK(countComponents(rendered, 1, false) == shapes);
      CHECK(countComponents(rendered, 0, true) == holes + 1);
      CHECK(countComponents(rendered, 0, false) == holes + 1);
      CHECK(disagreement(b, grey) < int64_t(b.size() / 500));
    }
}

TEST_CASE("photos thresholded at 50%: no worse than potrace", "[trace][fidelity]") {
  WT_REQUIRE_SHARED_DATA(dir);
  WT_REQUIRE_RSVG();
  // Potrace 1.16 (Debian, default parameters) on the same bitmaps: its paths,
  // polygon vertices (alphamax 0, no curve optimisation) and Bezier segments,
  // and the pixels its SVG gets wrong, rendered by rsvg-convert and scored
  // the same way (scripts/bench/stages/trace.mjs measures it too):
  // bsds_3096 658 pixels (0.4262%), bsds_42049 320 pixels (0.2073%).
  struct Case {
    const char* name;
    size_t paths;
    int64_t vertices, segments, disagreeing;
  };
  for (const Case& c :
       {Case{"bsds_3096.jpg", 114, 1677, 1442, 658}, Case{"bsds_42049.jpg", 69, 831, 656, 320}}) {
    auto img = loadImageFile(dir + "/" + c.name);
    REQUIRE(img.isOk());
    Bitmap b = thresholdHalf(img.value().width, img.value().height, img.value().pixels);
    TraceOptions polygonOnly;
    polygonOnly.alphaMax = 0, polygonOnly.optTolerance = 0;
    auto poly = traceBitmap(b, polygonOnly);
    REQUIRE(poly.isOk());
    CHECK(poly.value().paths.size() == c.paths);
    CHECK(poly.value().segmentCount() == c.vertices);
    auto tr = traceBitmap(b, TraceOptions{});
    REQUIRE(tr.isOk());
    CHECK(tr.value().segmentCount() == c.segments);
    auto svg = writeSvg(tr.value(), SvgOptions{});
    REQUIRE(svg.isOk());
    auto grey = renderSvg(svg.value(), b.width, b.height);
    const int64_t bad = disagreement(b, grey);
    INFO(c.name << ": " << bad << " pixels (" << 100.0 * double(bad) / double(b.size())
                << "%) disagree; potrace " << c.disagreeing);
    CHECK(bad <= c.disagreeing);
  }
}

TEST_CASE("region-wise thresholded photos trace within 1%", "[trace][fidelity]") {
  WT_REQUIRE_SHARED_DATA(dir);
  WT_REQUIRE_RSVG();
  // The colour-only artistic thresholding of Figure 5 (each segment black
  // when its mean lightness is below 50), then OPEN/CLOSE on the graph: the
  // kind of bitmap the tracer gets from `wholetone threshold --svg`.
  for (const char* name : {"bsds_3096.jpg", "bsds_108005.jpg"}) {
    auto img = loadImageFile(dir + "/" + name);
    REQUIRE(img.isOk());
    ParamSet ps;
    REQUIRE(ps.setFromString("method", "slic").isOk());
    auto labels = segment(img.value(), ps);
    REQUIRE(labels.isOk());
    auto g = buildRegionGraph(labels.value(), img.value());
    REQUIRE(g.isOk());
    std::vector<uint8_t> black(size_t(g.value().numRegions));
    for (size_t i = 0; i < black.size(); ++i) black[i] = g.value().lab[i].L < 50;
    MorphologyOptions mo;
    mo.open = 1, mo.close = 1, mo.edgeThreshold = 0.3;
    auto post = applyGraphMorphology(g.value(), black, {}, mo);
    REQUIRE(post.isOk());
    auto bm = renderRegions(labels.value(), post.value());
    REQUIRE(bm.isOk());
    auto tr = traceBitmap(bm.value(), TraceOptions{});
    REQUIRE(tr.isOk());
    auto svg = writeSvg(tr.value(), SvgOptions{});
    REQUIRE(svg.isOk());
    auto grey = renderSvg(svg.value(), bm.value().width, bm.value().height);
    double pct = 100.0 * double(disagreement(bm.value(), grey)) / double(bm.value().size());
    INFO(name << ": " << pct << "% of pixels disagree");
    CHECK(pct < 1.0);
  }
}
