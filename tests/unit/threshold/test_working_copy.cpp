// Session's working copy (issue 15): the pipeline on an area-averaged copy
// of at most "working-pixels" pixels, every coordinate in photo pixels,
// exports at the photo's size.
#include "test_support.h"
#include "wholetone/core/image_io.h"
#include "wholetone/threshold/session.h"

using namespace wt;

namespace {
// A 600x400 photo: dark background, a bright disc on the left, a mid-grey
// square on the right, and a gentle gradient so regions differ.
ImageRGBA8 shapesPhoto(int w = 600, int h = 400) {
  ImageRGBA8 img;
  img.width = w;
  img.height = h;
  img.pixels.resize(size_t(w) * size_t(h) * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = &img.pixels[(size_t(y) * size_t(w) + size_t(x)) * 4];
      int v = 30 + (x * 20) / w;
      const int dx = x - w / 4, dy = y - h / 2;
      if (dx * dx + dy * dy < (h / 4) * (h / 4)) v = 235;
      if (x > w * 6 / 10 && x < w * 9 / 10 && y > h / 4 && y < h * 3 / 4) v = 140;
      p[0] = p[1] = p[2] = uint8_t(v);
      p[3] = 255;
    }
  return img;
}

Session sessionOf(const ImageRGBA8& img, double workingPixels) {
  Session s;
  REQUIRE(s.setParam("working-pixels", workingPixels).isOk());
  REQUIRE(s.setParamText("method", "slic").isOk());
  REQUIRE(s.setParam("slic-region-size", 8).isOk());
  REQUIRE(s.setImage(img.pixels.data(), img.pixels.size(), img.width, img.height).isOk());
  return s;
}

struct PngSize {
  int width = 0, height = 0;
};
PngSize pngSize(const std::vector<uint8_t>& png) {
  auto info = probeImage(png.data(), png.size());
  REQUIRE(info.isOk());
  return {info.value().width, info.value().height};
}
}  // namespace

TEST_CASE("working copy: its size, and none when the photo fits", "[session][working]") {
  const ImageRGBA8 img = shapesPhoto();
  Session s = sessionOf(img, 60000);
  CHECK(s.isWorkingCopy());
  CHECK(s.working().width == 300);
  CHECK(s.working().height == 200);
  CHECK(s.photo().width == 600);

  Session full = sessionOf(img, 0);  // 0: the photo itself
  CHECK_FALSE(full.isWorkingCopy());
  CHECK(full.working().width == 600);
  Session larger = sessionOf(img, 5e6);  // a budget above the photo: no upscaling
  CHECK_FALSE(larger.isWorkingCopy());

  // A 1 x 4,000 strip under a 1,000 pixel budget: 1 x 1,000 (never 0 wide).
  Session strip = sessionOf(shapesPhoto(1, 4000), 1000);
  CHECK(strip.working().width == 1);
  CHECK(strip.working().height == 1000);
  // A budget too small for one row: at least a pixel a side.
  Session tiny = sessionOf(img, 1);
  CHECK(tiny.working().width == 1);
  CHECK(tiny.working().height == 1);
}

TEST_CASE("working copy: photo <-> working coordinates round-trip exactly", "[session][working]") {
  for (int w : {1, 7, 600, 997}) {
    for (double budget : {1.0, 5000.0, 60000.0, 123457.0}) {
      Session s = sessionOf(shapesPhoto(w, 333), budget);
      const ImageRGBA8& work = s.working();
      for (int wy = 0; wy < work.height; ++wy)
        for (int wx = 0; wx < work.width; ++wx) {
          int x = 0, y = 0, bx = 0, by = 0;
          s.toPhoto(wx, wy, x, y);
          REQUIRE(x >= 0);
          REQUIRE(x < s.photo().width);
          REQUIRE(y < s.photo().height);
          s.toWorking(x, y, bx, by);
          REQUIRE(bx == wx);
          REQUIRE(by == wy);
        }
      // Every photo pixel lands inside the working copy.
      int wx = 0, wy = 0;
      s.toWorking(s.photo().width - 1, s.photo().height - 1, wx, wy);
      CHECK(wx == work.width - 1);
      CHECK(wy == work.height - 1);
    }
  }
}

TEST_CASE("working copy: a click fixes the region under the same point of the photo",
          "[session][working]") {
  const ImageRGBA8 img = shapesPhoto();
  Session s = sessionOf(img, 60000);
  REQUIRE(s.segment().isOk());
  CHECK(s.labels().width == 300);
  // (150, 200) is inside the bright disc of the photo.
  auto r = s.fixAt(150, 200, FixValue::Black);
  REQUIRE(r.isOk());
  int wx = 0, wy = 0;
  s.toWorking(150, 200, wx, wy);
  CHECK(r.value() == s.labels().labels[size_t(wy) * 300 + size_t(wx)]);
  CHECK(s.regionAt(150, 200).value() == r.value());
  REQUIRE(s.fixes().size() == 1);
  CHECK(s.fixes()[0].x == 150);  // kept in photo coordinates
  CHECK(s.fixes()[0].y == 200);
  // Out of the photo (not just of the working copy): a clear error.
  auto out = s.regionAt(600, 10);
  REQUIRE_FALSE(out.isOk());
  CHECK(out.status().message().find("600x400 photo") != std::string::npos);
  // A region id's stand-in pixel is a photo pixel inside that region.
  REQUIRE(s.fixRegion(5, FixValue::White).isOk());
  bool found = false;
  for (const auto& f : s.fixes())
    if (f.value == FixValue::White) {
      found = true;
      CHECK(s.regionAt(f.x, f.y).value() == 5);
    }
  CHECK(found);
}

TEST_CASE("working copy: fixes survive a change of the working size", "[session][working]") {
  const ImageRGBA8 img = shapesPhoto();
  Session s = sessionOf(img, 60000);
  REQUIRE(s.segment().isOk());
  REQUIRE(s.fixAt(150, 200, FixValue::Black).isOk());  // the bright disc, pinned black
  test::runToEnd(s);
  REQUIRE(s.setParam("working-pixels", 15000).isOk());
  CHECK(s.working().width == 300);  // applies at the next segment
  REQUIRE(s.segment().isOk());
  CHECK(s.working().width == 150);
  CHECK(s.working().height == 100);
  REQUIRE(s.fixes().size() == 1);
  CHECK(s.fixes()[0].x == 150);
  const int region = s.regionAt(150, 200).value();
  CHECK(s.fixedValue(region) == FixValue::Black);
  test::runToEnd(s);
  CHECK(s.best()[size_t(region)] == 1);
  // And back to the photo itself.
  REQUIRE(s.setParam("working-pixels", 0).isOk());
  REQUIRE(s.segment().isOk());
  CHECK_FALSE(s.isWorkingCopy());
  CHECK(s.fixedValue(s.regionAt(150, 200).value()) == FixValue::Black);
}

TEST_CASE("working copy: feature maps at the photo's or the working size", "[session][working]") {
  const ImageRGBA8 img = shapesPhoto();
  Session s = sessionOf(img, 60000);
  // Photo-sized: the left half is feature 1, the right half feature 2.
  IntImage f;
  f.width = 600;
  f.height = 400;
  f.values.resize(600 * 400);
  for (int y = 0; y < 400; ++y)
    for (int x = 0; x < 600; ++x) f.values[size_t(y) * 600 + size_t(x)] = x < 300 ? 1 : 2;
  REQUIRE(s.setFeatures(f).isOk());
  REQUIRE(s.segment().isOk());
  CHECK(s.graph().numFeatures == 2);
  // No region straddles the feature border (working x 149 | 150).
  for (int y = 0; y < 200; ++y)
    CHECK(s.labels().labels[size_t(y) * 300 + 149] != s.labels().labels[size_t(y) * 300 + 150]);
  // Working-sized maps are taken as they are; other sizes are refused.
  IntImage small;
  small.width = 300;
  small.height = 200;
  small.values.assign(300 * 200, -1);
  CHECK(s.setFeatures(small).isOk());
  IntImage wrong = small;
  wrong.width = 299;
  wrong.values.resize(299 * 200);
  auto st = s.setFeatures(wrong);
  REQUIRE_FALSE(st.isOk());
  CHECK(st.message() == "feature map is 299x200 but the photo is 600x400 (working copy 300x200)");
}

TEST_CASE("working copy: exports come at the photo's size", "[session][working]") {
  const ImageRGBA8 img = shapesPhoto();
  Session s = sessionOf(img, 60000);
  REQUIRE(s.segment().isOk());
  test::runToEnd(s);
  auto png = s.exportPng();
  REQUIRE(png.isOk());
  const PngSize size = pngSize(png.value());
  CHECK(size.width == 600);
  CHECK(size.height == 400);
  auto svg = s.exportSvg();
  REQUIRE(svg.isOk());
  CHECK(svg.value().find("viewBox=\"0 0 600 400\"") != std::string::npos);
  ImageRGBA8 view;
  s.renderResult(view);  // the views stay at the working size
  CHECK(view.width == 300);
}
