// core/image_io.h: PNG round trips, bad bytes refused with clear messages
// and no large allocation, and every photo of ../shared/data decodes.
#include <algorithm>
#include <cstring>
#include <vector>

#include "test_support.h"
#include "wholetone/core/image_io.h"

using namespace wt;

namespace {
std::vector<uint8_t> readFixture(const std::string& name) {
  auto r = readFileBytes(test::sourceDir() + "/tests/data/" + name);
  REQUIRE(r.isOk());
  return r.take();
}
}  // namespace

TEST_CASE("PNG encode/decode round trip, 8-bit RGBA and 16-bit grey", "[image]") {
  ImageRGBA8 img;
  img.width = 5;
  img.height = 3;
  for (int i = 0; i < 15; ++i) {
    uint8_t px[4] = {uint8_t(i * 10), uint8_t(255 - i), uint8_t(i * i), uint8_t(200 + i)};
    img.pixels.insert(img.pixels.end(), px, px + 4);
  }
  auto png = encodePngRGBA(img);
  auto back = decodeImage(png.data(), png.size());
  REQUIRE(back.isOk());
  CHECK(back.value().pixels == img.pixels);
  CHECK(encodePngRGBA(img) == png);  // deterministic bytes

  std::vector<uint16_t> labels = {0, 1, 2, 300, 65535, 7, 7, 7, 40000, 0, 1, 2};
  auto png16 = encodePngGray16(4, 3, labels);
  auto ints = decodeIntImage(png16.data(), png16.size());
  REQUIRE(ints.isOk());
  REQUIRE(ints.value().values.size() == labels.size());
  for (size_t i = 0; i < labels.size(); ++i) CHECK(ints.value().values[i] == labels[i]);
  auto info = probeImage(png16.data(), png16.size());
  REQUIRE(info.isOk());
  CHECK(info.value().is16Bit);
}

TEST_CASE("grey PNGs: black and white only is written with 1 bit per pixel", "[image]") {
  // Widths around the byte boundary, one row and several.
  for (int w : {1, 7, 8, 9, 17, 64})
    for (int h : {1, 5}) {
      std::vector<uint8_t> bw(size_t(w) * size_t(h));
      for (size_t i = 0; i < bw.size(); ++i) bw[i] = (i * 7 + i / 3) % 5 < 2 ? 0 : 255;
      auto png = encodePngGray8(w, h, bw);
      REQUIRE(png.size() > 29);
      INFO(w << "x" << h);
      CHECK(png[24] == 1);  // IHDR bit depth
      CHECK(png[25] == 0);  // greyscale
      auto back = decodeImage(png.data(), png.size());
      REQUIRE(back.isOk());
      REQUIRE(back.value().width == w);
      REQUIRE(back.value().height == h);
      bool same = true;
      for (size_t i = 0; i < bw.size(); ++i)
        same &= back.value().pixels[4 * i] == bw[i] && back.value().pixels[4 * i + 3] == 255;
      CHECK(same);
      CHECK(encodePngGray8(w, h, bw) == png);  // deterministic bytes
    }
  // Any other grey level (anti-aliased edges): 8 bits, exact.
  std::vector<uint8_t> grey = {0, 255, 128, 0, 255, 1};
  auto png = encodePngGray8(3, 2, grey);
  CHECK(png[24] == 8);
  auto back = decodeImage(png.data(), png.size());
  REQUIRE(back.isOk());
  for (size_t i = 0; i < grey.size(); ++i) CHECK(back.value().pixels[4 * i] == grey[i]);
}

TEST_CASE("bad image bytes give clear errors and no large allocation", "[image][bad]") {
  auto zero = decodeImage(nullptr, 0);
  CHECK(zero.status().code() == StatusCode::BadData);
  CHECK(zero.status().message().find("empty") != std::string::npos);

  const char text[] = "hello, this is not an image\n";
  auto t = decodeImage(reinterpret_cast<const uint8_t*>(text), sizeof text - 1);
  CHECK(t.status().code() == StatusCode::BadData);

  auto trPng = readFixture("bad/truncated.png");
  auto a = decodeImage(trPng.data(), trPng.size());
  CHECK_FALSE(a.isOk());
  CHECK(a.status().message().find("truncated or corrupt png") != std::string::npos);

  auto trJpg = readFixture("bad/truncated.jpg");
  auto b = decodeImage(trJpg.data(), trJpg.size());
  CHECK_FALSE(b.isOk());

  auto huge = readFixture("bad/huge-header.png");
  auto h = decodeImage(huge.data(), huge.size());
  CHECK(h.status().code() == StatusCode::TooLarge);
  CHECK(h.status().message().find("100000x100000") != std::string::npos);

  DecodeOptions small;
  small.maxPixels = 100;
  auto ok = readFixture("small.png");
  CHECK(decodeImage(ok.data(), ok.size(), small).status().code() == StatusCode::TooLarge);
  CHECK(decodeImage(ok.data(), ok.size()).isOk());

  CHECK(loadImageFile("/no/such/file.png").status().code() == StatusCode::NotFound);
  CHECK(loadImageFile(test::sourceDir() + "/tests").status().code() == StatusCode::IoError);
}

TEST_CASE("formats outside the README's list are refused: Softimage PIC", "[image][bad]") {
  // A PIC header stb_image would size (magic, "PICT", 4x4, one 8-bit RGB
  // packet); the decoder is compiled without PIC (STBI_NO_PIC, image_io.cpp).
  std::vector<uint8_t> pic(128, 0);
  const uint8_t magic[] = {0x53, 0x80, 0xF6, 0x34};
  std::copy(magic, magic + 4, pic.begin());
  std::copy_n("PICT", 4, pic.begin() + 88);
  pic[93] = 4;   // width
  pic[95] = 4;   // height
  pic[105] = 8;  // packet: not chained, 8 bits, uncompressed, R|G|B
  pic[107] = 0xE0;
  auto r = probeImage(pic.data(), pic.size());
  CHECK(r.status().code() == StatusCode::BadData);
  CHECK(r.status().message().find("not a recognised image") != std::string::npos);
  CHECK_FALSE(decodeImage(pic.data(), pic.size()).isOk());
}

TEST_CASE("every photo in ../shared/data decodes with the size it claims", "[image][data]") {
  WT_REQUIRE_SHARED_DATA(dir);
  struct Photo {
    const char* name;
    int w, h;
  };
  const Photo photos[] = {{"bsds_3096.jpg", 481, 321},
                          {"bsds_189080.jpg", 321, 481},
                          {"skimage_chelsea.png", 451, 300},
                          {"mate_FreshFlower.jpg", 1600, 1203},
                          {"imagemagick_rose.png", 70, 46}};
  for (const auto& p : photos) {
    auto img = loadImageFile(dir + "/" + p.name);
    REQUIRE(img.isOk());
    CHECK(img.value().width == p.w);
    CHECK(img.value().height == p.h);
  }
  auto gt = readFileBytes(dir + "/bsds_3096_gt1.png");
  REQUIRE(gt.isOk());
  auto labels = decodeIntImage(gt.value().data(), gt.value().size());
  REQUIRE(labels.isOk());
  int maxLabel = 0;
  for (int v : labels.value().values) maxLabel = std::max(maxLabel, v);
  CHECK(maxLabel == 3);  // README: 3 regions, labels 1..K
}
