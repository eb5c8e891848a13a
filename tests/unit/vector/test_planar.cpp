// vector/planar.h: a flat-colour picture as shared smooth boundaries, drawn
// at any size without gaps, and as SVG.
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "vector/trace_test_support.h"
#include "wholetone/vector/planar.h"
#include "wholetone/vector/raster.h"

using namespace wt;
using namespace wt::test;

namespace {

struct Colour3 {
  uint8_t r, g, b;
};

// A picture of flat colours: a disc, a rectangle touching two borders, a
// one-pixel line, a diagonal pair, an island in the disc, a checkerboard
// corner.
ImageRGBA8 flatPicture(int W, int H) {
  const Colour3 bg{240, 230, 200}, a{200, 30, 40}, b{20, 90, 200}, c{30, 160, 60}, d{0, 0, 0};
  ImageRGBA8 img;
  img.width = W, img.height = H;
  img.pixels.assign(img.size() * 4, 255);
  auto put = [&](int x, int y, Colour3 k) {
    uint8_t* p = &img.pixels[(size_t(y) * W + x) * 4];
    p[0] = k.r, p[1] = k.g, p[2] = k.b;
  };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const double dx = x + 0.5 - 22, dy = y + 0.5 - 20;
      Colour3 k = bg;
      if (dx * dx + dy * dy < 14 * 14) k = a;
      if (dx * dx + dy * dy < 4 * 4) k = c;    // island inside the disc
      if (x >= W - 15 && y >= H - 12) k = b;   // touches the right and bottom borders
      if (y == 40 && x >= 3 && x < 30) k = d;  // one pixel thin
      put(x, y, k);
    }
  put(50, 5, a), put(51, 6, a);                                    // diagonal neighbours
  put(55, 10, c), put(56, 11, c), put(56, 10, b), put(55, 11, b);  // checkerboard corner
  return img;
}

Colour3 at(const ImageRGBA8& img, int x, int y) {
  const uint8_t* p = &img.pixels[(size_t(y) * img.width + x) * 4];
  return {p[0], p[1], p[2]};
}
bool same(Colour3 p, Colour3 q) { return p.r == q.r && p.g == q.g && p.b == q.b; }

// Source pixels whose (2r+1)^2 neighbourhood has one colour.
bool uniformAround(const ImageRGBA8& img, int x, int y, int r) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int xx = x + dx, yy = y + dy;
      if (xx < 0 || yy < 0 || xx >= img.width || yy >= img.height) continue;
      if (!same(at(img, xx, yy), at(img, x, y))) return false;
    }
  return true;
}

}  // namespace

TEST_CASE("planar map: shared boundaries tile the picture at any size", "[planar][export]") {
  const ImageRGBA8 pic = flatPicture(64, 52);
  auto map = vectorizeColourMap(pic, TraceOptions{});
  REQUIRE(map.isOk());
  const ColourMapVector& m = map.value();
  CHECK(m.colours.size() == 5);
  int64_t pixels = 0;
  for (int64_t a : m.area) pixels += a;
  CHECK(pixels == 64 * 52);
  // Every chain has two different sides; junction chains end on lattice points.
  for (const ColourChain& ch : m.chains) {
    CHECK(ch.left != ch.right);
    if (!ch.outline.closed) {
      const Point2 e = ch.outline.segments.back().c[2];
      CHECK(ch.outline.start.x == std::floor(ch.outline.start.x));
      CHECK(e.y == std::floor(e.y));
    }
  }
  struct Size {
    int w, h;
  };
  for (Size out : {Size{64, 52}, Size{277, 191}, Size{160, 208}}) {
    for (bool aa : {true, false}) {
      auto img = rasterizeColourMap(m, out.w, out.h, aa);
      REQUIRE(img.isOk());
      REQUIRE(img.value().width == out.w);
      REQUIRE(img.value().height == out.h);
      const ImageRGBA8& o = img.value();
      // Away from boundaries every output pixel has exactly its region's
      // colour (no gap shows anything else), and every colour reaches out.
      int64_t total = 0, agree = 0;
      for (int y = 0; y < out.h; ++y)
        for (int x = 0; x < out.w; ++x) {
          const int sx = int((x + 0.5) * 64 / out.w), sy = int((y + 0.5) * 52 / out.h);
          if (!uniformAround(pic, sx, sy, 2)) continue;
          ++total;
          agree += same(at(o, x, y), at(pic, sx, sy));
        }
      CHECK(total > int64_t(out.w) * out.h / 2);
      CHECK(agree == total);
      // The bottom-right corner (the rectangle) and the top-left (background).
      CHECK(same(at(o, out.w - 1, out.h - 1), at(pic, 63, 51)));
      CHECK(same(at(o, 0, 0), at(pic, 0, 0)));
      // Without anti-aliasing only the picture's colours appear.
      if (!aa) {
        std::set<uint32_t> cols;
        for (const Rgb8& k : m.colours) cols.insert((uint32_t(k.r) << 16) | (k.g << 8) | k.b);
        for (size_t i = 0; i < o.size(); ++i) {
          const uint8_t* p = &o.pixels[4 * i];
          CHECK(cols.count((uint32_t(p[0]) << 16) | (p[1] << 8) | p[2]) == 1);
        }
      }
      // Each colour's share of the picture is kept (coverage sums to one).
      if (aa && out.w > 64) {
        std::vector<double> share(m.colours.size(), 0);
        for (size_t i = 0; i < o.size(); ++i) {
          // the nearest colour (exact inside, a mix on edges: split by distance)
          const uint8_t* p = &o.pixels[4 * i];
          size_t best = 0;
          int bd = 1 << 30;
          for (size_t k = 0; k < m.colours.size(); ++k) {
            const int d = std::abs(p[0] - m.colours[k].r) + std::abs(p[1] - m.colours[k].g) +
                          std::abs(p[2] - m.colours[k].b);
            if (d < bd) bd = d, best = k;
          }
          share[best] += 1;
        }
        for (size_t k = 0; k < m.colours.size(); ++k)
          if (m.area[k] > 100)
            CHECK(share[k] / o.size() == Approx(double(m.area[k]) / (64 * 52)).epsilon(0.08));
      }
    }
  }
  // At the picture's own size without anti-aliasing, almost every pixel is
  // the picture's (the smoothing moves corners by under a pixel).
  auto same1 = rasterizeColourMap(m, 64, 52, false);
  REQUIRE(same1.isOk());
  int64_t differ = 0;
  for (int y = 0; y < 52; ++y)
    for (int x = 0; x < 64; ++x) differ += !same(at(same1.value(), x, y), at(pic, x, y));
  CHECK(differ < 64 * 52 / 20);
}

TEST_CASE("planar map: the SVG has one path per colour at the out size", "[planar][export]") {
  WT_REQUIRE_RSVG();
  const ImageRGBA8 pic = flatPicture(64, 52);
  auto map = vectorizeColourMap(pic, TraceOptions{});
  REQUIRE(map.isOk());
  auto svg = colourMapSvg(map.value(), 277, 191, pic);
  REQUIRE(svg.isOk());
  const std::string& s = svg.value();
  CHECK(s.find("viewBox=\"0 0 277 191\"") != std::string::npos);
  CHECK(s.find("width=\"277\" height=\"191\"") != std::string::npos);
  size_t paths = 0;
  for (size_t p = s.find("<path"); p != std::string::npos; p = s.find("<path", p + 1)) ++paths;
  CHECK(paths == 5);
  CHECK(s.find("<script") == std::string::npos);
  // An independent renderer agrees with ours away from edges.
  auto ours = rasterizeColourMap(map.value(), 277, 191, true);
  REQUIRE(ours.isOk());
  const std::string in = tempPath("planar.svg"), outPng = tempPath("planar.png");
  FILE* f = std::fopen(in.c_str(), "wb");
  REQUIRE(f != nullptr);
  std::fwrite(s.data(), 1, s.size(), f);
  std::fclose(f);
  REQUIRE(std::system(("rsvg-convert -o " + outPng + " " + in).c_str()) == 0);
  auto theirs = loadImageFile(outPng);
  std::remove(in.c_str());
  std::remove(outPng.c_str());
  REQUIRE(theirs.isOk());
  REQUIRE(theirs.value().width == 277);
  REQUIRE(theirs.value().height == 191);
  int64_t total = 0, close = 0;
  for (int y = 0; y < 191; ++y)
    for (int x = 0; x < 277; ++x) {
      const int sx = int((x + 0.5) * 64 / 277), sy = int((y + 0.5) * 52 / 191);
      if (!uniformAround(pic, sx, sy, 1)) continue;
      ++total;
      const Colour3 p = at(ours.value(), x, y), q = at(theirs.value(), x, y);
      close += std::abs(p.r - q.r) + std::abs(p.g - q.g) + std::abs(p.b - q.b) <= 6;
    }
  CHECK(close >= total * 995 / 1000);
  // Millimetres: viewBox and size in mm, hundredths of a millimetre.
  auto mm = colourMapSvg(map.value(), 277, 191, pic, 100);
  REQUIRE(mm.isOk());
  CHECK(mm.value().find("width=\"100mm\" height=\"68.95mm\" viewBox=\"0 0 100 68.95\"") !=
        std::string::npos);
  CHECK(mm.value().find("scale(.01)") != std::string::npos);
}

TEST_CASE("planar map: bad input and small cases", "[planar][export]") {
  ImageRGBA8 empty;
  CHECK(vectorizeColourMap(empty, TraceOptions{}).status().code() == StatusCode::InvalidArgument);
  ImageRGBA8 broken;
  broken.width = 4, broken.height = 4;
  broken.pixels.assign(10, 0);
  CHECK_FALSE(vectorizeColourMap(broken, TraceOptions{}).isOk());
  TraceOptions bad;
  bad.alphaMax = -1;
  CHECK_FALSE(vectorizeColourMap(flatPicture(64, 52), bad).isOk());
  // One pixel, one colour: four straight border chains.
  ImageRGBA8 one;
  one.width = 1, one.height = 1;
  one.pixels = {9, 8, 7, 255};
  auto m = vectorizeColourMap(one, TraceOptions{});
  REQUIRE(m.isOk());
  CHECK(m.value().chains.size() == 4);
  auto big = rasterizeColourMap(m.value(), 5, 3, true);
  REQUIRE(big.isOk());
  for (size_t i = 0; i < big.value().size(); ++i) CHECK(big.value().pixels[4 * i] == 9);
  CHECK(rasterizeColourMap(m.value(), 0, 3, true).status().code() == StatusCode::InvalidArgument);
  CHECK(rasterizeColourMap(m.value(), 30000, 30000, true).status().code() == StatusCode::TooLarge);
  CHECK(colourMapSvg(m.value(), -1, 3, one).status().code() == StatusCode::InvalidArgument);
  CHECK_FALSE(colourMapSvg(m.value(), 5, 3, one, std::nan("")).isOk());
  // Reversing twice gives the outline back.
  auto full = vectorizeColourMap(flatPicture(64, 52), TraceOptions{});
  REQUIRE(full.isOk());
  for (const ColourChain& ch : full.value().chains) {
    const Outline r = reverseOutline(reverseOutline(ch.outline));
    REQUIRE(r.segments.size() == ch.outline.segments.size());
    CHECK(r.start.x == ch.outline.start.x);
    for (size_t k = 0; k < r.segments.size(); ++k)
      for (int c = 0; c < 3; ++c) {
        if (r.segments[k].kind == SegmentKind::Line && c < 2) continue;
        CHECK(r.segments[k].c[c].x == ch.outline.segments[k].c[c].x);
        CHECK(r.segments[k].c[c].y == ch.outline.segments[k].c[c].y);
      }
  }
}
