// threshold/connect.h: with "connect" on, the chosen colour (with the frame)
// is exactly one 4-connected piece, in the bitmap, in the PNG drawn from the
// vectors and in the SVG as rsvg-convert renders it, on synthetic bitmaps
// and on every dev photo with every segmenter.
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "test_support.h"
#include "wholetone/core/image_io.h"
#include "wholetone/threshold/connect.h"
#include "wholetone/threshold/postprocess.h"

using namespace wt;
using namespace wt::test;

namespace {

Bitmap blank(int w, int h) {
  Bitmap b;
  b.width = w, b.height = h;
  b.bits.assign(b.size(), 0);
  return b;
}

void box(Bitmap& b, int x0, int y0, int x1, int y1, uint8_t v = 1) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) b.bits[size_t(y) * size_t(b.width) + size_t(x)] = v;
}

ConnectOptions opts(ConnectColour c, int frame = 0, int width = 1) {
  ConnectOptions o;
  o.colour = c, o.frame = frame, o.bridgeWidth = width;
  return o;
}

// A grey or RGBA PNG's pixels, thresholded at mid-grey: 1 where dark.
Bitmap darkPixels(const std::vector<uint8_t>& png) {
  auto img = decodeImage(png.data(), png.size());
  REQUIRE(img.isOk());
  Bitmap b = blank(img.value().width, img.value().height);
  for (size_t i = 0; i < b.size(); ++i) b.bits[i] = img.value().pixels[4 * i] < 128 ? 1 : 0;
  return b;
}

bool haveRsvg() { return std::system("which rsvg-convert >/dev/null 2>&1") == 0; }

// The SVG rendered by rsvg-convert on white at w x h, thresholded.
Bitmap rsvgRender(const std::string& svg, int w, int h, const std::string& name) {
  const std::string dir = sourceDir() + "/build/native/tests";
  const std::string in = dir + "/connect-" + name + ".svg", out = dir + "/connect-" + name + ".png";
  std::FILE* f = std::fopen(in.c_str(), "wb");
  REQUIRE(f);
  std::fwrite(svg.data(), 1, svg.size(), f);
  std::fclose(f);
  const std::string cmd = "rsvg-convert -b white -w " + std::to_string(w) + " -h " +
                          std::to_string(h) + " -o '" + out + "' '" + in + "'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  auto bytes = readFileBytes(out);
  REQUIRE(bytes.isOk());
  std::remove(in.c_str());
  std::remove(out.c_str());
  return darkPixels(bytes.value());
}

}  // namespace

TEST_CASE("connect joins black islands into one piece with bridges", "[connect]") {
  Bitmap b = blank(60, 40);
  box(b, 2, 2, 10, 10);
  box(b, 30, 5, 40, 12);
  box(b, 5, 25, 15, 35);
  box(b, 45, 28, 55, 38);
  REQUIRE(countComponents(b, true) == 4);
  std::vector<float> tone(b.size(), 0.5f);
  auto r = connectBitmap(b, tone, opts(ConnectColour::Black, 0, 2));
  REQUIRE(r.isOk());
  CHECK(r.value().islands == 3);
  CHECK(r.value().bridges.size() == 3);
  CHECK(r.value().bridgeLength > 0);
  CHECK(r.value().pieces == 1);
  CHECK(countComponents(b, true) == 1);
  // Islands marked 1, bridges 2.
  CHECK(r.value().marks[size_t(30) * 60 + 50] ==
        1);  // an island (the main piece is the first 10x10 box)
}

TEST_CASE("connect prefers paths through pixels close to its colour", "[connect]") {
  // Two blocks; a straight gap of bright pixels and a longer dark detour.
  Bitmap b = blank(40, 30);
  box(b, 0, 10, 10, 20);
  box(b, 30, 10, 40, 20);
  std::vector<float> tone(b.size(), 1.f);
  for (int x = 0; x < 40; ++x) tone[size_t(25) * 40 + size_t(x)] = 0.f;  // dark row 25
  for (int y = 19; y < 26; ++y) tone[size_t(y) * 40 + 5] = tone[size_t(y) * 40 + 35] = 0.f;
  auto r = connectBitmap(b, tone, opts(ConnectColour::Black));
  REQUIRE(r.isOk());
  CHECK(r.value().pieces == 1);
  CHECK(b.bits[size_t(25) * 40 + 20] == 1);  // the bridge follows the dark row
  CHECK(b.bits[size_t(15) * 40 + 20] == 0);  // not the bright straight line
}

TEST_CASE("connect flips a small region whole where that is cheaper than a strip", "[connect]") {
  // Two black blocks apart by a white column 3 pixels wide; the column's
  // rows 4-5 are one small dark region (6 pixels), the rest bright.
  const int W = 23, H = 10;
  Bitmap b = blank(W, H);
  box(b, 0, 0, 10, H);
  box(b, 13, 0, W, H);
  std::vector<int32_t> ids(size_t(W * H), 0);
  std::vector<float> tone(b.size(), 1.f);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = size_t(y * W + x);
      if (x < 10)
        ids[i] = 0;
      else if (x >= 13)
        ids[i] = 1;
      else if (y == 4 || y == 5)
        ids[i] = 2, tone[i] = 0.f;
      else
        ids[i] = 3;
    }
  const LabelImage labels = labelImage(W, H, ids);
  auto r = connectBitmap(b, tone, opts(ConnectColour::Black, 0, 3), &labels);
  REQUIRE(r.isOk());
  CHECK(r.value().islands == 1);
  REQUIRE(r.value().regionFlips.size() == 1);
  CHECK(r.value().regionFlips[0].region == 2);
  CHECK(r.value().bridges.empty());
  CHECK(r.value().flippedPixels == 6);
  CHECK(r.value().pieces == 1);
  for (int x = 10; x < 13; ++x) {
    CHECK(b.bits[size_t(4 * W + x)] == 1);
    CHECK(b.bits[size_t(2 * W + x)] == 0);
  }
  // The whole column one region: a strip is cheaper than painting it.
  for (int y = 0; y < H; ++y)
    for (int x = 10; x < 13; ++x) ids[size_t(y * W + x)] = 2;
  const LabelImage column = labelImage(W, H, ids);
  Bitmap b2 = blank(W, H);
  box(b2, 0, 0, 10, H);
  box(b2, 13, 0, W, H);
  std::vector<float> bright(b2.size(), 1.f);
  auto r2 = connectBitmap(b2, bright, opts(ConnectColour::Black, 0, 3), &column);
  REQUIRE(r2.isOk());
  CHECK(r2.value().regionFlips.empty());
  CHECK(r2.value().bridges.size() == 1);
  CHECK(r2.value().pieces == 1);
}

TEST_CASE("connect white with a frame; frame and widths", "[connect]") {
  Bitmap b = blank(50, 50);
  box(b, 0, 0, 50, 50);       // all black
  box(b, 10, 10, 20, 20, 0);  // white holes
  box(b, 30, 30, 40, 40, 0);
  std::vector<float> tone(b.size(), 0.f);
  auto r = connectBitmap(b, tone, opts(ConnectColour::White, 2, 3));
  REQUIRE(r.isOk());
  CHECK(r.value().islands == 2);  // both holes are islands of the white frame
  CHECK(r.value().bridges.size() == 2);
  CHECK(countComponents(b, false, 2) == 1);
  CHECK(countComponents(b, false) == 1);  // the frame is painted in
  // Nothing of the colour and no frame: nothing to hold.
  Bitmap w = blank(10, 10);
  auto none = connectBitmap(w, std::vector<float>(100, 0.f), opts(ConnectColour::Black));
  REQUIRE(none.isOk());
  CHECK(none.value().pieces == 0);
}

TEST_CASE("connect on random bitmaps always gives one piece", "[connect]") {
  std::mt19937 rng(19);
  for (int t = 0; t < 40; ++t) {
    const int w = 8 + int(rng() % 60), h = 8 + int(rng() % 60);
    Bitmap b = blank(w, h);
    const int density = 20 + int(rng() % 60);
    for (auto& v : b.bits) v = int(rng() % 100) < density ? 1 : 0;
    std::vector<float> tone(b.size());
    for (auto& v : tone) v = float(rng() % 1000) / 1000.f;
    const bool black = t % 2 == 0;
    const int frame = t % 3 == 0 ? 1 + int(rng() % 3) : 0;
    const int width = 1 + int(rng() % 3);
    const int before = countComponents(b, black, frame);  // before the thin parts go
    auto r = connectBitmap(b, tone,
                           opts(black ? ConnectColour::Black : ConnectColour::White, frame, width));
    REQUIRE(r.isOk());
    INFO("case " << t << " " << w << "x" << h);
    if (before == 0 || r.value().pieces == 0) continue;
    CHECK(int(r.value().bridges.size()) == r.value().islands);
    CHECK(countComponents(b, black, frame) == 1);
    CHECK(r.value().pieces == 1);
  }
}

TEST_CASE("connect options: bad input gives one line", "[connect]") {
  ParamSet p;
  REQUIRE(p.setFromString("frame", "4").isOk());
  const Status noConnect = checkFrameHasConnect(p);
  REQUIRE(!noConnect.isOk());
  CHECK(noConnect.message().find("needs --connect black or white") != std::string::npos);
  auto ignored = connectOptionsFromParams(p, 100, 80);  // no frame without connect
  REQUIRE(ignored.isOk());
  CHECK(ignored.value().frame == 0);
  REQUIRE(p.setFromString("connect", "black").isOk());
  REQUIRE(connectOptionsFromParams(p, 100, 80).isOk());
  CHECK(checkFrameHasConnect(p).isOk());
  REQUIRE(p.setFromString("bridge-width", "80").isOk());
  auto wide = connectOptionsFromParams(p, 100, 80);
  REQUIRE(!wide.isOk());
  CHECK(wide.status().message() ==
        "bridge-width: 80 pixels is not narrower than the 100x80 picture");
  REQUIRE(p.setFromString("bridge-width", "3").isOk());
  REQUIRE(p.setFromString("frame", "40").isOk());
  CHECK(!connectOptionsFromParams(p, 100, 80).isOk());
  // Millimetres at the print size: 2 mm of 100 mm over 500 pixels = 10 pixels.
  REQUIRE(p.setFromString("frame", "0").isOk());
  REQUIRE(p.setFromString("bridge-mm", "2").isOk());
  REQUIRE(p.setFromString("physical-width", "100").isOk());
  auto mm = connectOptionsFromParams(p, 500, 300);
  REQUIRE(mm.isOk());
  CHECK(mm.value().bridgeWidth == 10);
  REQUIRE(p.setFromString("bridge-mm", "80").isOk());
  auto wideMm = connectOptionsFromParams(p, 500, 300);
  REQUIRE(!wideMm.isOk());
  CHECK(wideMm.status().message().find("bridge-mm: 80 mm is 400 pixels") == 0);
}

TEST_CASE("connect none leaves the picture as it was", "[connect]") {
  Session s = smallSession("slic", 6);
  REQUIRE(s.segment().isOk());
  runToEnd(s);
  auto before = s.picture();
  REQUIRE(before.isOk());
  CHECK(before.value().connect.colour == ConnectColour::None);
  CHECK(before.value().connect.marks.empty());
  REQUIRE(s.setParamText("connect", "black").isOk());
  auto after = s.picture();
  REQUIRE(after.isOk());
  CHECK(after.value().connect.pieces == 1);
  CHECK(countComponents(after.value().bitmap, true) == 1);
  // Every pixel that changed is a bridge pixel or a black sliver removed.
  int64_t thin = 0;
  for (size_t i = 0; i < after.value().bitmap.size(); ++i)
    if (after.value().bitmap.bits[i] != before.value().bitmap.bits[i]) {
      if (after.value().bitmap.bits[i])
        CHECK(after.value().connect.marks[i] == 2);
      else
        ++thin;
    }
  CHECK(thin <= after.value().connect.thinPixels);  // a bridge may repaint some
}

// The acceptance check of issue 19 item 1: on every dev photo, every
// segmenter, black and white (with a frame on every other case), exactly one
// component of the chosen colour in the bitmap (the CLI's -o), in the PNG
// drawn from the vectors at twice the size (anti-aliased, at mid-grey), and in the SVG rendered by
// rsvg-convert.
TEST_CASE("connect: one piece on every dev photo and segmenter, PNG and SVG", "[connect][photos]") {
  WT_REQUIRE_SHARED_DATA(dir);
  const std::vector<std::string> photos = {
      "bsds_108005.jpg", "bsds_189080.jpg",      "bsds_253027.jpg",   "bsds_3096.jpg",
      "bsds_42049.jpg",  "mate_FreshFlower.jpg", "mate_LadyBird.jpg", "mate_RainDrops.jpg"};
  const std::vector<std::string> methods = {"meanshift", "fh",         "slic",
                                            "slico",     "quickshift", "regiongrowth"};
  const bool rsvg = haveRsvg();
  if (!rsvg) WARN("SKIPPED the SVG part: rsvg-convert not found (Debian package librsvg2-bin)");
  int n = 0;
  for (const std::string& photo : photos) {
    auto bytes = readFileBytes(dir + "/" + photo);
    REQUIRE(bytes.isOk());
    for (const std::string& method : methods) {
      const bool black = n % 2 == 0;
      const int frame = (n / 2) % 2 == 0 ? 0 : 3;
      ++n;
      Session s;
      REQUIRE(s.loadImage(bytes.value().data(), bytes.value().size()).isOk());
      REQUIRE(s.setParam("working-pixels", 40000).isOk());
      REQUIRE(s.setParamText("method", method).isOk());
      REQUIRE(s.setParam("restarts", 0).isOk());
      REQUIRE(s.setParam("max-visits", 200000).isOk());
      REQUIRE(s.setParamText("connect", black ? "black" : "white").isOk());
      REQUIRE(s.setParam("frame", frame).isOk());
      REQUIRE(s.setParam("bridge-width", 2).isOk());
      REQUIRE(s.segment().isOk());
      runToEnd(s);
      auto pic = s.picture();
      REQUIRE(pic.isOk());
      const Picture& p = pic.value();
      INFO(photo << " " << method << (black ? " black" : " white") << " frame " << frame << ": "
                 << p.connect.islands << " islands, " << p.connect.bridges.size() << " bridges");
      CHECK(p.connect.pieces == 1);
      CHECK(countComponents(p.bitmap, black, frame) == 1);
      CHECK(countComponents(darkPixels(picturePng(p)), black, frame) == 1);
      const int w = 2 * p.bitmap.width, h = 2 * p.bitmap.height;
      auto png = picturePngAt(p, s.params(), w, h);  // anti-aliased, thresholded at mid-grey
      REQUIRE(png.isOk());
      CHECK(countComponents(darkPixels(png.value()), black, 2 * frame) == 1);
      if (std::getenv("WT_CONNECT_DUMP") &&
          countComponents(darkPixels(png.value()), black, 2 * frame) != 1) {
        (void)writeFileBytes("/tmp/dump-" + std::to_string(n) + "-bitmap.png", picturePng(p));
        (void)writeFileBytes("/tmp/dump-" + std::to_string(n) + "-vector.png", png.value());
      }
      if (rsvg) {
        auto svg = pictureSvgAt(p, s.params(), w, h);
        REQUIRE(svg.isOk());
        CHECK(countComponents(rsvgRender(svg.value(), w, h, method), black, 2 * frame) == 1);
      }
    }
  }
}
