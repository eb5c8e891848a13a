// core/exif.h and the decoder's use of it (image_io.h): every orientation
// of the fixtures (tests/data/exif/, scripts/make-exif-fixtures.mjs) against
// the original turned by the test's own per-orientation formula, PNG eXIf,
// malformed EXIF (decoded as stored, one warning), `orientation ignore`, the
// probe's displayed size, label maps, both sessions, and the parser on
// truncated, looping and lying TIFF blocks.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "test_support.h"
#include "wholetone/abstract/session.h"
#include "wholetone/core/exif.h"
#include "wholetone/core/image_io.h"
#include "wholetone/threshold/session.h"

using namespace wt;

namespace {

std::string fixture(const std::string& name) { return test::sourceDir() + "/tests/data/" + name; }

std::vector<uint8_t> bytesOf(const std::string& name) {
  auto r = readFileBytes(fixture(name));
  REQUIRE(r.isOk());
  return r.take();
}

ImageRGBA8 load(const std::string& name, const DecodeOptions& options = {},
                DecodeNotes* notes = nullptr) {
  auto r = loadImageFile(fixture(name), options, notes);
  REQUIRE(r.isOk());
  return r.take();
}

// Where a stored pixel (sx, sy) of a w x h image appears in the displayed
// image, written from the EXIF definitions of the 0th row and column (the
// forward direction; exif.cpp computes the inverse).
void displayedAt(int v, int w, int h, int sx, int sy, int& dx, int& dy) {
  switch (v) {
    case 1:  // 0th row at the top, 0th column at the left
      dx = sx, dy = sy;
      break;
    case 2:  // 0th row top, 0th column right
      dx = w - 1 - sx, dy = sy;
      break;
    case 3:  // 0th row bottom, 0th column right
      dx = w - 1 - sx, dy = h - 1 - sy;
      break;
    case 4:  // 0th row bottom, 0th column left
      dx = sx, dy = h - 1 - sy;
      break;
    case 5:  // 0th row left, 0th column top
      dx = sy, dy = sx;
      break;
    case 6:  // 0th row right, 0th column top
      dx = h - 1 - sy, dy = sx;
      break;
    case 7:  // 0th row right, 0th column bottom
      dx = h - 1 - sy, dy = w - 1 - sx;
      break;
    case 8:  // 0th row left, 0th column bottom
      dx = sy, dy = w - 1 - sx;
      break;
    default: FAIL("orientation " << v);
  }
}

// `shown` is `stored` turned by orientation v (each pixel where the formula puts it).
void checkTurned(const ImageRGBA8& stored, const ImageRGBA8& shown, int v) {
  const int w = stored.width, h = stored.height;
  const bool swap = v >= 5;
  REQUIRE(shown.width == (swap ? h : w));
  REQUIRE(shown.height == (swap ? w : h));
  REQUIRE(shown.pixels.size() == stored.pixels.size());
  int bad = 0;
  for (int sy = 0; sy < h; ++sy)
    for (int sx = 0; sx < w; ++sx) {
      int dx = 0, dy = 0;
      displayedAt(v, w, h, sx, sy, dx, dy);
      const uint8_t* a = &stored.pixels[(size_t(sy) * w + sx) * 4];
      const uint8_t* b = &shown.pixels[(size_t(dy) * shown.width + dx) * 4];
      if (std::memcmp(a, b, 4) != 0) ++bad;
    }
  CHECK(bad == 0);
}

// A w x h test image whose every pixel is distinct.
ImageRGBA8 numbered(int w, int h) {
  ImageRGBA8 img;
  img.width = w;
  img.height = h;
  for (int i = 0; i < w * h; ++i)
    img.pixels.insert(img.pixels.end(), {uint8_t(i), uint8_t(i >> 8), 7, 255});
  return img;
}

// A TIFF block, II or MM, with IFD0 at 8 holding `entries` (tag, type,
// count, value), then `next`.
struct Entry {
  uint16_t tag, type;
  uint32_t count, value;
};
std::vector<uint8_t> tiffBlock(bool little, const std::vector<Entry>& entries, uint32_t next = 0,
                               uint32_t ifd0 = 8, int countOverride = -1) {
  std::vector<uint8_t> b;
  auto u16 = [&](uint32_t v) {
    if (little)
      b.insert(b.end(), {uint8_t(v), uint8_t(v >> 8)});
    else
      b.insert(b.end(), {uint8_t(v >> 8), uint8_t(v)});
  };
  auto u32 = [&](uint32_t v) {
    if (little) {
      u16(v & 0xFFFF);
      u16(v >> 16);
    } else {
      u16(v >> 16);
      u16(v & 0xFFFF);
    }
  };
  b.insert(b.end(), little ? std::initializer_list<uint8_t>{'I', 'I'}
                           : std::initializer_list<uint8_t>{'M', 'M'});
  u16(42);
  u32(ifd0);
  u16(countOverride >= 0 ? uint32_t(countOverride) : uint32_t(entries.size()));
  for (const Entry& e : entries) {
    u16(e.tag);
    u16(e.type);
    u32(e.count);
    if (e.type == 3) {
      u16(e.value);
      u16(0);
    } else {
      u32(e.value);
    }
  }
  u32(next);
  return b;
}
const Entry kOrientation6{0x0112, 3, 1, 6};

ExifOrientation tiffOrientation(const std::vector<uint8_t>& b) {
  return readTiffOrientation(b.data(), b.size());
}

// Byte by byte (vector::insert into a short vector trips GCC 12's
// -Warray-bounds false positive).
void append(std::vector<uint8_t>& out, const std::vector<uint8_t>& in, size_t from = 0,
            size_t to = SIZE_MAX) {
  for (size_t i = from; i < std::min(to, in.size()); ++i) out.push_back(in[i]);
}

bool oneLine(const std::string& s) { return !s.empty() && s.find('\n') == std::string::npos; }

}  // namespace

TEST_CASE("each EXIF orientation turns the photo as its formula says", "[exif]") {
  const ImageRGBA8 stored = load("small.jpg");
  for (int v = 1; v <= 8; ++v) {
    INFO("orientation " << v);
    DecodeNotes notes;
    const ImageRGBA8 shown = load("exif/orientation-" + std::to_string(v) + ".jpg", {}, &notes);
    CHECK(notes.orientation == v);
    CHECK(notes.oriented == (v != 1));
    CHECK(notes.warning.empty());
    checkTurned(stored, shown, v);
  }
}

TEST_CASE("a PNG eXIf chunk turns the photo; a bad CRC is ignored", "[exif]") {
  const ImageRGBA8 stored = load("small.png");
  DecodeNotes notes;
  checkTurned(stored, load("exif/orientation-6.png", {}, &notes), 6);
  CHECK(notes.orientation == 6);
  CHECK(notes.warning.empty());
  const ImageRGBA8 bad = load("exif/bad-crc.png", {}, &notes);
  CHECK(bad.pixels == stored.pixels);
  CHECK(notes.orientation == 0);
  CHECK(notes.warning.find("CRC") != std::string::npos);
}

TEST_CASE("malformed EXIF decodes as stored with a one-line warning", "[exif]") {
  const ImageRGBA8 stored = load("small.jpg");
  const std::vector<std::pair<const char*, const char*>> cases = {
      {"bad-truncated.jpg", "does not fit"},
      {"bad-offset.jpg", "outside"},
      {"bad-loop.jpg", "loops"},
      {"bad-count.jpg", "65535"},
      {"bad-type.jpg", "not SHORT"},
      {"bad-value-0.jpg", "value 0 is not 1..8"},
      {"bad-value-9.jpg", "value 9 is not 1..8"},
  };
  for (const auto& [name, why] : cases) {
    INFO(name);
    DecodeNotes notes;
    const ImageRGBA8 img = load(std::string("exif/") + name, {}, &notes);
    CHECK(img.width == stored.width);
    CHECK(img.height == stored.height);
    CHECK(img.pixels == stored.pixels);
    CHECK(notes.orientation == 0);
    CHECK_FALSE(notes.oriented);
    CHECK(oneLine(notes.warning));
    CHECK(notes.warning.rfind("EXIF orientation ignored", 0) == 0);
    CHECK(notes.warning.find(why) != std::string::npos);
    const auto bytes = bytesOf(std::string("exif/") + name);
    auto info = probeImage(bytes.data(), bytes.size());
    REQUIRE(info.isOk());
    CHECK(info.value().exifWarning == notes.warning);
    CHECK(info.value().displayWidth == stored.width);
  }
}

TEST_CASE("orientation ignore keeps the stored pixels and warns of nothing", "[exif]") {
  ParamSet p;
  REQUIRE(p.setFromString("orientation", "ignore").isOk());
  const DecodeOptions ignore = decodeOptionsFrom(p);
  CHECK_FALSE(ignore.applyOrientation);
  CHECK(decodeOptionsFrom(ParamSet()).applyOrientation);
  const ImageRGBA8 stored = load("small.jpg");
  DecodeNotes notes;
  for (const char* name : {"exif/orientation-6.jpg", "exif/orientation-3.jpg"}) {
    const ImageRGBA8 img = load(name, ignore, &notes);
    CHECK(img.pixels == stored.pixels);
    CHECK(img.width == 64);
    CHECK_FALSE(notes.oriented);
    CHECK(notes.orientation != 0);  // the tag is still reported
  }
  load("exif/bad-loop.jpg", ignore, &notes);
  CHECK(notes.warning.empty());
  CHECK(load("exif/orientation-6.png", ignore).pixels == load("small.png").pixels);
}

TEST_CASE("probeImage reports the tag and the displayed size", "[exif]") {
  auto b = bytesOf("exif/orientation-6.jpg");
  auto info = probeImage(b.data(), b.size());
  REQUIRE(info.isOk());
  CHECK(info.value().width == 64);
  CHECK(info.value().height == 43);
  CHECK(info.value().orientation == 6);
  CHECK(info.value().displayWidth == 43);
  CHECK(info.value().displayHeight == 64);
  CHECK(info.value().exifWarning.empty());
  for (const char* name : {"small.jpg", "small.png", "exif/orientation-3.jpg"}) {
    auto c = bytesOf(name);
    auto i = probeImage(c.data(), c.size());
    REQUIRE(i.isOk());
    CHECK(i.value().displayWidth == 64);
    CHECK(i.value().displayHeight == 43);
  }
  // The pixel limit counts the same pixels whatever the orientation.
  DecodeOptions small;
  small.maxPixels = 64 * 43 - 1;
  CHECK(decodeImage(b.data(), b.size(), small).status().code() == StatusCode::TooLarge);
}

TEST_CASE("label and feature maps are oriented like the photo", "[exif]") {
  auto plain = bytesOf("small.png");
  auto turned = bytesOf("exif/orientation-6.png");
  auto stored = decodeIntImage(plain.data(), plain.size());
  REQUIRE(stored.isOk());
  DecodeNotes notes;
  auto shown = decodeIntImage(turned.data(), turned.size(), {}, &notes);
  REQUIRE(shown.isOk());
  CHECK(notes.oriented);
  const IntImage expect = applyOrientation(stored.value(), 6);
  CHECK(shown.value().width == 43);
  CHECK(shown.value().height == 64);
  CHECK(shown.value().values == expect.values);
  ParamSet p;
  REQUIRE(p.setFromString("orientation", "ignore").isOk());
  auto asStored = decodeIntImage(turned.data(), turned.size(), decodeOptionsFrom(p));
  REQUIRE(asStored.isOk());
  CHECK(asStored.value().values == stored.value().values);
}

TEST_CASE("both sessions load photos oriented, unless told to ignore", "[exif]") {
  auto b = bytesOf("exif/orientation-8.jpg");
  Session s;
  REQUIRE(s.loadImage(b.data(), b.size()).isOk());
  CHECK(s.photo().width == 43);
  CHECK(s.photo().height == 64);
  CHECK(s.loadNotes().orientation == 8);
  CHECK(s.loadNotes().oriented);
  REQUIRE(s.setParamText("orientation", "ignore").isOk());
  REQUIRE(s.loadImage(b.data(), b.size()).isOk());
  CHECK(s.photo().width == 64);
  CHECK_FALSE(s.loadNotes().oriented);
  auto bad = bytesOf("exif/bad-value-9.jpg");
  REQUIRE(s.setParamText("orientation", "apply").isOk());
  REQUIRE(s.loadImage(bad.data(), bad.size()).isOk());
  CHECK(oneLine(s.loadNotes().warning));
  const std::vector<uint8_t> rgba(4, 255);
  REQUIRE(s.setImage(rgba.data(), rgba.size(), 1, 1).isOk());
  CHECK(s.loadNotes().warning.empty());

  AbstractSession a;
  REQUIRE(a.loadImage(b.data(), b.size()).isOk());
  CHECK(a.photo().width == 43);
  CHECK(a.photoNotes().orientation == 8);
  REQUIRE(a.loadReference(bad.data(), bad.size()).isOk());
  CHECK(oneLine(a.referenceNotes().warning));
  REQUIRE(a.setParamText("orientation", "ignore").isOk());
  REQUIRE(a.loadImage(b.data(), b.size()).isOk());
  CHECK(a.photo().width == 64);
}

TEST_CASE("orientPixels32 on odd sizes and across tiles; compositions", "[exif]") {
  for (auto [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {1, 7}, {9, 1}, {33, 70}, {70, 33}}) {
    const ImageRGBA8 img = numbered(w, h);
    for (int v = 1; v <= 8; ++v) {
      INFO(w << "x" << h << " orientation " << v);
      checkTurned(img, applyOrientation(img, v), v);
    }
    // 6 then 8 is as stored; 6 twice is 3; 2, 3, 4, 5 and 7 undo themselves.
    CHECK(applyOrientation(applyOrientation(img, 6), 8).pixels == img.pixels);
    CHECK(applyOrientation(applyOrientation(img, 6), 6).pixels == applyOrientation(img, 3).pixels);
    for (int v : {2, 3, 4, 5, 7})
      CHECK(applyOrientation(applyOrientation(img, v), v).pixels == img.pixels);
    CHECK(applyOrientation(img, 0).pixels == img.pixels);
  }
  IntImage m = test::intImage(3, 2, {0, 1, 2, 3, 4, 5});
  const IntImage r = applyOrientation(m, 6);  // turned clockwise: 3 0 / 4 1 / 5 2
  CHECK(r.width == 2);
  CHECK(r.height == 3);
  CHECK(r.values == std::vector<int32_t>{3, 0, 4, 1, 5, 2});
}

TEST_CASE("the TIFF parser: byte orders, absent tag, and every malformation", "[exif]") {
  CHECK(tiffOrientation(tiffBlock(true, {kOrientation6})).value == 6);
  CHECK(tiffOrientation(tiffBlock(false, {kOrientation6})).value == 6);
  // Among other tags, found wherever it is.
  const Entry width{0x0100, 4, 1, 4000}, make{0x010F, 2, 6, 100};
  CHECK(tiffOrientation(tiffBlock(false, {width, make, {0x0112, 3, 1, 8}})).value == 8);
  auto none = tiffOrientation(tiffBlock(true, {width}));
  CHECK(none.value == 0);
  CHECK(none.warning.empty());
  CHECK(tiffOrientation(tiffBlock(true, {})).warning.empty());

  auto warns = [](const std::vector<uint8_t>& b, const char* why) {
    INFO(why);
    auto r = tiffOrientation(b);
    CHECK(r.value == 0);
    CHECK(oneLine(r.warning));
    CHECK(r.warning.find(why) != std::string::npos);
  };
  std::vector<uint8_t> b = tiffBlock(true, {kOrientation6});
  b[0] = b[1] = 'X';
  warns(b, "byte order");
  b = tiffBlock(true, {kOrientation6});
  b[2] = 43;
  warns(b, "magic");
  warns(tiffBlock(true, {kOrientation6}, 0, 4), "outside");            // IFD0 inside the header
  warns(tiffBlock(true, {kOrientation6}, 0, 0xFFFFFFF0u), "outside");  // near 2^32
  warns(tiffBlock(true, {kOrientation6}, 0, 8, 0xFFFF), "does not fit");
  warns(tiffBlock(true, {{0x0112, 3, 0xFFFFFFFFu, 6}}), "count 4294967295");
  warns(tiffBlock(true, {{0x0112, 7, 1, 6}}), "type 7");
  warns(tiffBlock(false, {{0x0112, 3, 1, 0xFFFF}}), "65535 is not 1..8");
  warns(tiffBlock(true, {kOrientation6}, 8), "loops back to offset 8");  // IFD0 -> IFD0

  // Every truncation of a valid block: no crash; a warning until the entry is whole.
  const std::vector<uint8_t> full = tiffBlock(false, {kOrientation6});
  for (size_t n = 0; n < full.size(); ++n) {
    INFO("first " << n << " bytes");
    auto r = readTiffOrientation(full.data(), n);
    if (n < 8 + 2 + 12) {
      CHECK(r.value == 0);
      CHECK(oneLine(r.warning));
    } else {
      CHECK(r.value == 6);  // only the next-IFD link is missing
    }
  }
  // A long chain that does not loop is fine (at most 16 IFDs are visited).
  std::vector<uint8_t> chain = tiffBlock(true, {kOrientation6}, 26);
  for (int i = 0; i < 40; ++i) {
    const uint32_t next = i < 39 ? uint32_t(chain.size() + 6) : 0;
    chain.insert(chain.end(), {0, 0, uint8_t(next), uint8_t(next >> 8), uint8_t(next >> 16), 0});
  }
  CHECK(tiffOrientation(chain).value == 6);
  CHECK(readTiffOrientation(nullptr, 0).value == 0);
}

TEST_CASE("the container walk: JPEG segments and PNG chunks", "[exif]") {
  auto app1 = [](const std::vector<uint8_t>& payload) {
    const size_t len = payload.size() + 2;
    std::vector<uint8_t> s = {0xFF, 0xE1, uint8_t(len >> 8), uint8_t(len)};
    append(s, payload);
    return s;
  };
  auto exifPayload = [](const std::vector<uint8_t>& tiff) {
    std::vector<uint8_t> p = {'E', 'x', 'i', 'f', 0, 0};
    append(p, tiff);
    return p;
  };
  const std::vector<uint8_t> soi = {0xFF, 0xD8};
  const std::vector<uint8_t> sos = {0xFF, 0xDA, 0x00, 0x02, 0x12, 0x34};
  auto jpeg = [&](std::initializer_list<std::vector<uint8_t>> parts) {
    std::vector<uint8_t> out;
    for (const auto& p : parts) append(out, p);
    return out;
  };
  auto orient = [](const std::vector<uint8_t>& b) {
    return readExifOrientation(b.data(), b.size());
  };
  const auto exif6 = app1(exifPayload(tiffBlock(true, {kOrientation6})));
  std::string xmpId = "http://ns.adobe.com/xap/1.0/";
  std::vector<uint8_t> xmp(xmpId.begin(), xmpId.end());
  xmp.push_back(0);
  CHECK(orient(jpeg({soi, exif6, sos})).value == 6);
  CHECK(orient(jpeg({soi, {0xFF, 0xFF}, app1(xmp), exif6, sos})).value == 6);  // fill, XMP first
  CHECK(orient(jpeg({soi, sos, exif6})).value == 0);  // after SOS: image data, not read
  // The first Exif APP1 counts.
  CHECK(orient(jpeg({soi, app1(exifPayload(tiffBlock(true, {{0x0112, 3, 1, 3}}))), exif6, sos}))
            .value == 3);
  // Cut inside the Exif segment.
  const auto whole = jpeg({soi, exif6, sos});
  for (size_t n = 0; n < whole.size(); ++n) {
    auto r = readExifOrientation(whole.data(), n);
    CHECK(r.value == (n < 2 + exif6.size() ? 0 : 6));
    if (n >= 2 + 4 + 6 && n < 2 + exif6.size())
      CHECK(r.warning.find("runs past") != std::string::npos);
  }

  // PNG: an eXIf chunk before IDAT counts, after it does not; one that runs
  // past the end of the file (a 2^32 - 1 byte length) warns.
  ImageRGBA8 px;
  px.width = px.height = 2;
  px.pixels.assign(16, 128);
  const std::vector<uint8_t> png = encodePngRGBA(px);
  auto chunk = [](const char* type, const std::vector<uint8_t>& data) {
    std::vector<uint8_t> c = {uint8_t(data.size() >> 24), uint8_t(data.size() >> 16),
                              uint8_t(data.size() >> 8), uint8_t(data.size())};
    append(c, std::vector<uint8_t>(type, type + 4));
    append(c, data);
    const uint32_t crc = pngCrc32(c.data() + 4, c.size() - 4);
    append(c, {uint8_t(crc >> 24), uint8_t(crc >> 16), uint8_t(crc >> 8), uint8_t(crc)});
    return c;
  };
  const size_t afterIhdr = 8 + 8 + 13 + 4;
  const auto exifChunk = chunk("eXIf", tiffBlock(false, {kOrientation6}));
  auto insertAt = [&](size_t at, const std::vector<uint8_t>& c) {
    std::vector<uint8_t> out;
    append(out, png, 0, at);
    append(out, c);
    append(out, png, at);
    return out;
  };
  const auto before = insertAt(afterIhdr, exifChunk);
  CHECK(orient(before).value == 6);
  auto decoded = decodeImage(before.data(), before.size());
  REQUIRE(decoded.isOk());
  const auto after = insertAt(png.size() - 12, exifChunk);  // before IEND, after IDAT
  CHECK(orient(after).value == 0);
  CHECK(orient(after).warning.empty());
  std::vector<uint8_t> huge = {0xFF, 0xFF, 0xFF, 0xFF, 'e', 'X', 'I', 'f', 'M', 'M'};
  const auto lying = insertAt(afterIhdr, huge);
  CHECK(orient(lying).warning.find("runs past") != std::string::npos);
  // Other formats have no orientation.
  const std::vector<uint8_t> bmp = {'B', 'M', 0, 0, 0, 0, 0, 0, 0, 0};
  CHECK(orient(bmp).value == 0);
  CHECK(orient(bmp).warning.empty());
}
