// threshold/postprocess.h exports at an output size: the PNG and SVG of a
// working-size picture at a larger (or any) size, from the vectors.
#include <cmath>
#include <string>
#include <vector>

#include "test_support.h"
#include "vector/trace_test_support.h"
#include "wholetone/core/image_io.h"
#include "wholetone/threshold/postprocess.h"
#include "wholetone/vector/raster.h"

using namespace wt;
using namespace wt::test;

namespace {

// A 120x75 picture: a ring, two rectangles (one in the bottom-right corner),
// a black edge line over white and a white one over black.
Picture handPicture() {
  Picture p;
  p.bitmap = blankBitmap(120, 75);
  disc(p.bitmap, 40, 37, 25);
  disc(p.bitmap, 40, 37, 8, 0);
  rect(p.bitmap, 80, 10, 110, 30);
  rect(p.bitmap, 100, 60, 120, 75);
  p.lineWidth = 2;
  StrokedOutline black;
  black.outline.closed = false;
  black.outline.start = {70, 45};
  Segment s;
  s.kind = SegmentKind::Curve;
  s.c[0] = {80, 38}, s.c[1] = {90, 52}, s.c[2] = {95, 44};
  black.outline.segments.push_back(s);
  StrokedOutline white;
  white.white = true;
  white.outline.closed = false;
  white.outline.start = {30, 24};
  s.kind = SegmentKind::Line;
  s.c[2] = {50, 24};
  white.outline.segments.push_back(s);
  p.lines = {black, white};
  return p;
}

// Near a line of handPicture (within r source pixels of its bounding box).
bool nearLine(double x, double y, double r) {
  return (x > 70 - r && x < 95 + r && y > 38 - r && y < 52 + r) ||
         (x > 30 - r && x < 50 + r && y > 24 - r && y < 24 + r);
}

std::vector<uint8_t> decodeGrey(const std::vector<uint8_t>& png, int& w, int& h) {
  auto img = decodeImage(png.data(), png.size());
  REQUIRE(img.isOk());
  w = img.value().width, h = img.value().height;
  std::vector<uint8_t> g(img.value().size());
  for (size_t i = 0; i < g.size(); ++i) g[i] = img.value().pixels[4 * i];
  return g;
}

// Source pixels 2 or more pixels from a colour change.
bool interior(const Bitmap& b, int x, int y) {
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const int xx = std::min(b.width - 1, std::max(0, x + dx)),
                yy = std::min(b.height - 1, std::max(0, y + dy));
      if (b.black(xx, yy) != b.black(x, y)) return false;
    }
  return true;
}

// Share of interior source pixels (away from lines) whose out-size pixel at
// the same place agrees with the bitmap.
double agreement(const Bitmap& b, const std::vector<uint8_t>& g, int w, int h) {
  int64_t total = 0, agree = 0;
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x) {
      if (!interior(b, x, y) || nearLine(x + 0.5, y + 0.5, 3)) continue;
      const int ox = int((x + 0.5) * w / b.width), oy = int((y + 0.5) * h / b.height);
      ++total;
      agree += (g[size_t(oy) * w + ox] < 128) == b.black(x, y);
    }
  REQUIRE(total > int64_t(b.size()) / 2);
  return double(agree) / double(total);
}

}  // namespace

TEST_CASE("export: the PNG comes at the out size and covers it", "[threshold][export]") {
  const Picture pic = handPicture();
  ParamSet params;
  for (bool aa : {true, false}) {
    REQUIRE(params.set("antialias", aa ? 1 : 0).isOk());
    auto png = picturePngAt(pic, params, 301, 187);  // x 2.508, y 2.493
    REQUIRE(png.isOk());
    int w = 0, h = 0;
    std::vector<uint8_t> g = decodeGrey(png.value(), w, h);
    REQUIRE(w == 301);
    REQUIRE(h == 187);
    CHECK(agreement(pic.bitmap, g, w, h) >= 0.99);
    CHECK(g[size_t(h - 1) * w + w - 1] == 0);  // the corner rectangle reaches the corner
    CHECK(g[0] == 255);
    CHECK(g[size_t(h - 1) * w] == 255);
    // The edge lines are drawn: black over white, white over black.
    CHECK(g[size_t(std::lround(24.0 * h / 75)) * w + size_t(std::lround(40.0 * w / 120))] > 200);
    int greys = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const uint8_t v = g[size_t(y) * w + x];
        if (v == 0 || v == 255) continue;
        ++greys;
        // Grey only on an edge of the bitmap or a line.
        const double sx = (x + 0.5) * 120 / w, sy = (y + 0.5) * 75 / h;
        CHECK((!interior(pic.bitmap, int(sx), int(sy)) || nearLine(sx, sy, 2)));
      }
    if (aa)
      CHECK(greys > 500);
    else
      CHECK(greys == 0);
  }
  // Shrinking works too (an export at a print size may be smaller).
  auto small = picturePngAt(pic, params, 60, 37);
  REQUIRE(small.isOk());
  int w = 0, h = 0;
  decodeGrey(small.value(), w, h);
  CHECK(w == 60);
  CHECK(h == 37);
}

TEST_CASE("export: the SVG is in out-size pixels or millimetres", "[threshold][export]") {
  WT_REQUIRE_RSVG();
  const Picture pic = handPicture();
  ParamSet params;
  REQUIRE(params.set("line-width", 2).isOk());  // the SVG's strokes take the parameter
  auto svg = pictureSvgAt(pic, params, 301, 187);
  REQUIRE(svg.isOk());
  const std::string& s = svg.value();
  CHECK(s.find("width=\"301\" height=\"187\" viewBox=\"0 0 301 187\"") != std::string::npos);
  CHECK(s.find("stroke-width=\"50.02\"") != std::string::npos);  // 2 px x sqrt(sx sy), tenths
  // Rendered by an independent renderer at the out size: the bitmap again,
  // and the paths reach the far corner.
  std::vector<uint8_t> g = renderSvg(s, 301, 187);
  CHECK(agreement(pic.bitmap, g, 301, 187) >= 0.99);
  CHECK(g[size_t(186) * 301 + 300] < 64);
  CHECK(g[0] > 192);
  // ... and our PNG of the same size agrees with it nearly everywhere.
  auto png = picturePngAt(pic, params, 301, 187);
  REQUIRE(png.isOk());
  int w = 0, h = 0;
  std::vector<uint8_t> ours = decodeGrey(png.value(), w, h);
  int64_t off = 0;
  for (size_t i = 0; i < ours.size(); ++i) off += std::abs(int(ours[i]) - int(g[i])) > 64;
  CHECK(off < int64_t(ours.size()) / 200);
  // A print size: millimetres everywhere, in hundredths.
  REQUIRE(params.set("physical-width", 200).isOk());
  auto mm = pictureSvgAt(pic, params, 301, 187);
  REQUIRE(mm.isOk());
  CHECK(mm.value().find("width=\"200mm\" height=\"124.25mm\" viewBox=\"0 0 200 124.25\"") !=
        std::string::npos);
  CHECK(mm.value().find("<g transform=\"scale(.01)\"") != std::string::npos);
  std::vector<uint8_t> gm = renderSvg(mm.value(), 301, 187);
  CHECK(agreement(pic.bitmap, gm, 301, 187) >= 0.99);
}

TEST_CASE("export: at the bitmap's size the old outputs are unchanged", "[threshold][export]") {
  const Picture pic = handPicture();
  ParamSet params;
  // picturePng is still the bitmap with its lines drawn in.
  Bitmap drawn = pic.bitmap;
  drawStrokes(drawn, pic.lines, pic.lineWidth, 1.0);
  CHECK(picturePng(pic) == encodeBitmapPng(drawn));
  // The SVG at the bitmap's own size is pictureSvg's, byte for byte.
  auto at = pictureSvgAt(pic, params, 120, 75);
  auto old = pictureSvg(pic, params);
  REQUIRE(at.isOk());
  REQUIRE(old.isOk());
  CHECK(at.value() == old.value());
  // The PNG export always comes from the vectors; hard, it is the old
  // rasteriser of the traced outlines.
  REQUIRE(params.set("antialias", 0).isOk());
  Picture noLines = pic;
  noLines.lines.clear();
  auto hard = picturePngAt(noLines, params, 120, 75);
  REQUIRE(hard.isOk());
  auto tr = traceBitmap(pic.bitmap, traceOptionsFromParams(params));
  REQUIRE(tr.isOk());
  auto ras = rasterizeTracing(tr.value(), 1, FillRule::EvenOdd);
  REQUIRE(ras.isOk());
  CHECK(hard.value() == encodeBitmapPng(ras.value()));
}

TEST_CASE("export: bad sizes are refused, never a fallback", "[threshold][export]") {
  const Picture pic = handPicture();
  ParamSet params;
  for (auto size : {std::pair<int, int>{0, 75}, {120, 0}, {-5, 75}, {120, -1}}) {
    auto png = picturePngAt(pic, params, size.first, size.second);
    auto svg = pictureSvgAt(pic, params, size.first, size.second);
    CHECK(png.status().code() == StatusCode::InvalidArgument);
    CHECK(svg.status().code() == StatusCode::InvalidArgument);
    CHECK(png.status().message().find("output size") != std::string::npos);
  }
  CHECK(picturePngAt(pic, params, 20001, 20001).status().code() == StatusCode::TooLarge);
  CHECK(pictureSvgAt(pic, params, 40000, 10001).status().code() == StatusCode::TooLarge);
  CHECK(checkOutputSize(std::nan(""), 75).code() == StatusCode::InvalidArgument);
  Picture empty;
  CHECK(picturePngAt(empty, params, 10, 10).status().code() == StatusCode::InvalidArgument);
  CHECK(pictureSvgAt(empty, params, 10, 10).status().code() == StatusCode::InvalidArgument);
}

TEST_CASE("export: a session's picture at 2.5 times its size", "[threshold][export]") {
  Session s = smallSession("slic", 6);
  REQUIRE(s.segment().isOk());
  runToEnd(s);
  auto pic = s.picture();
  REQUIRE(pic.isOk());
  const int W = pic.value().bitmap.width, H = pic.value().bitmap.height;
  const int w = int(std::lround(W * 2.5)), h = int(std::lround(H * 2.5));
  auto png = picturePngAt(pic.value(), s.params(), w, h);
  REQUIRE(png.isOk());
  int ow = 0, oh = 0;
  std::vector<uint8_t> g = decodeGrey(png.value(), ow, oh);
  CHECK(ow == w);
  CHECK(oh == h);
  int64_t total = 0, agree = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (!interior(pic.value().bitmap, x, y)) continue;
      ++total;
      const int ox = int((x + 0.5) * w / W), oy = int((y + 0.5) * h / H);
      agree += (g[size_t(oy) * w + ox] < 128) == pic.value().bitmap.black(x, y);
    }
  CHECK(total > 0);
  CHECK(agree >= total * 99 / 100);
  auto svg = pictureSvgAt(pic.value(), s.params(), w, h);
  REQUIRE(svg.isOk());
  CHECK(svg.value().find("viewBox=\"0 0 " + std::to_string(w) + " " + std::to_string(h) + "\"") !=
        std::string::npos);
}
