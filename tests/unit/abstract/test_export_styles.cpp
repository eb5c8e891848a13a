// abstract/session.h pngAt / svgAt: every style at an output size, drawn
// from vectors (styles.h "Exports at an output size", vector/planar.h).
#include <cmath>
#include <string>
#include <vector>

#include "test_support.h"
#include "vector/trace_test_support.h"
#include "wholetone/abstract/session.h"
#include "wholetone/core/image_io.h"

using namespace wt;
using namespace wt::test;

namespace {

AbstractSession smallAbstraction(const char* style) {
  AbstractSession s;
  auto bytes = readFileBytes(sourceDir() + "/tests/data/small.png");
  REQUIRE(bytes.isOk());
  REQUIRE(s.loadImage(bytes.value().data(), bytes.value().size()).isOk());
  REQUIRE(s.setParamText("style", style).isOk());
  if (std::string(style) == "palette")
    REQUIRE(s.loadReference(bytes.value().data(), bytes.value().size()).isOk());
  REQUIRE(s.run().isOk());
  return s;
}

const uint8_t* px(const ImageRGBA8& img, int x, int y) {
  return &img.pixels[(size_t(y) * img.width + x) * 4];
}

bool uniformAround(const ImageRGBA8& img, int x, int y, int r) {
  const uint8_t* c = px(img, x, y);
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int xx = std::min(img.width - 1, std::max(0, x + dx)),
                yy = std::min(img.height - 1, std::max(0, y + dy));
      const uint8_t* q = px(img, xx, yy);
      if (q[0] != c[0] || q[1] != c[1] || q[2] != c[2]) return false;
    }
  return true;
}

// Of the result's pixels away from colour changes, the share whose
// out-size pixel at the same place is within `tol` in every channel.
double agreement(const ImageRGBA8& res, const ImageRGBA8& out, int tol) {
  int64_t total = 0, agree = 0;
  for (int y = 0; y < res.height; ++y)
    for (int x = 0; x < res.width; ++x) {
      if (!uniformAround(res, x, y, 2)) continue;
      const int ox = int((x + 0.5) * out.width / res.width),
                oy = int((y + 0.5) * out.height / res.height);
      const uint8_t *p = px(res, x, y), *q = px(out, ox, oy);
      ++total;
      agree += std::abs(p[0] - q[0]) <= tol && std::abs(p[1] - q[1]) <= tol &&
               std::abs(p[2] - q[2]) <= tol;
    }
  REQUIRE(total > 100);
  return double(agree) / double(total);
}

}  // namespace

TEST_CASE("abstraction exports: every style at the out size", "[regiongrowth][export]") {
  for (const char* style : {"modal", "rdp", "fourier", "bw", "palette"}) {
    INFO(style);
    AbstractSession s = smallAbstraction(style);
    const ImageRGBA8& res = s.result().image;
    const bool shapes = std::string(style) == "rdp" || std::string(style) == "fourier";
    for (bool aa : {true, false}) {
      REQUIRE(s.setParams({{"antialias", aa ? 1.0 : 0.0}}).isOk());
      auto png = s.pngAt(157, 101);  // x 2.45, y 2.35
      REQUIRE(png.isOk());
      auto out = decodeImage(png.value().data(), png.value().size());
      REQUIRE(out.isOk());
      REQUIRE(out.value().width == 157);
      REQUIRE(out.value().height == 101);
      // Flat styles: inside each region exactly its colour (no gaps);
      // shapes: their colours over the resampled smooth background.
      if (shapes)
        CHECK(agreement(res, out.value(), 12) >= 0.97);
      else
        CHECK(agreement(res, out.value(), 0) == 1.0);
      // Both far corners are drawn.
      CHECK(px(out.value(), 156, 100)[3] == 255);
    }
    auto svg = s.svgAt(157, 101);
    REQUIRE(svg.isOk());
    CHECK(svg.value().find("width=\"157\" height=\"101\" viewBox=\"0 0 157 101\"") !=
          std::string::npos);
    CHECK(svg.value().find("<script") == std::string::npos);
    if (shapes) {
      // At the result's own size: svg()'s bytes.
      auto same = s.svgAt(res.width, res.height);
      auto old = s.svg();
      REQUIRE(same.isOk());
      REQUIRE(old.isOk());
      CHECK(same.value() == old.value());
    }
    REQUIRE(s.setParams({{"physical-width", 150}}).isOk());
    auto mm = s.svgAt(157, 101);
    REQUIRE(mm.isOk());
    CHECK(mm.value().find("width=\"150mm\" height=\"96.5mm\" viewBox=\"0 0 150 96.5\"") !=
          std::string::npos);
  }
}

TEST_CASE("abstraction exports: the flat styles' SVG agrees with their PNG",
          "[regiongrowth][export]") {
  WT_REQUIRE_RSVG();
  AbstractSession s = smallAbstraction("modal");
  auto svg = s.svgAt(157, 101);
  auto png = s.pngAt(157, 101);
  REQUIRE(svg.isOk());
  REQUIRE(png.isOk());
  const std::string in = tempPath("modal.svg"), outPng = tempPath("modal.png");
  FILE* f = std::fopen(in.c_str(), "wb");
  REQUIRE(f != nullptr);
  std::fwrite(svg.value().data(), 1, svg.value().size(), f);
  std::fclose(f);
  REQUIRE(std::system(("rsvg-convert -o " + outPng + " " + in).c_str()) == 0);
  auto theirs = loadImageFile(outPng);
  std::remove(in.c_str());
  std::remove(outPng.c_str());
  REQUIRE(theirs.isOk());
  auto ours = decodeImage(png.value().data(), png.value().size());
  REQUIRE(ours.isOk());
  CHECK(agreement(s.result().image, theirs.value(), 3) >= 0.99);
  int64_t far = 0;
  for (size_t i = 0; i < ours.value().pixels.size(); ++i)
    far += std::abs(int(ours.value().pixels[i]) - int(theirs.value().pixels[i])) > 48;
  CHECK(far < int64_t(ours.value().pixels.size()) / 100);
}

TEST_CASE("abstraction exports: no result or a bad size is an error", "[regiongrowth][export]") {
  AbstractSession none;
  CHECK(none.pngAt(10, 10).status().code() == StatusCode::InvalidArgument);
  CHECK(none.svgAt(10, 10).status().code() == StatusCode::InvalidArgument);
  AbstractSession s = smallAbstraction("bw");
  for (auto size : {std::pair<int, int>{0, 10}, {10, -2}}) {
    CHECK(s.pngAt(size.first, size.second).status().code() == StatusCode::InvalidArgument);
    CHECK(s.svgAt(size.first, size.second).status().code() == StatusCode::InvalidArgument);
  }
  CHECK(s.pngAt(20001, 20001).status().code() == StatusCode::TooLarge);
  CHECK(s.svgAt(20001, 20001).status().code() == StatusCode::TooLarge);
}
