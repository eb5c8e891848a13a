// Session: the facade the page drives through wasm.
#include <cmath>

#include "test_support.h"
#include "wholetone/core/image_io.h"
#include "wholetone/threshold/session.h"

using namespace wt;

namespace {
Session loaded(const char* method = "slic") { return test::smallSession(method, 6); }
using test::runToEnd;
}  // namespace

TEST_CASE("session: load, segment, optimise, render", "[session]") {
  Session s = loaded();
  CHECK_FALSE(s.isSegmented());
  CHECK_FALSE(s.regionAt(0, 0).isOk());
  REQUIRE(s.segment().isOk());
  CHECK(s.graph().numRegions > 20);
  Progress p = runToEnd(s);
  CHECK(p.best.total >= 0);
  ImageRGBA8 out;
  s.renderResult(out);
  REQUIRE(out.width == 64);
  int black = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    REQUIRE((out.pixels[4 * i] == 0 || out.pixels[4 * i] == 255));
    black += out.pixels[4 * i] == 0;
  }
  CHECK(black > 0);
  CHECK(black < int(out.size()));
  ImageRGBA8 seg;
  s.renderSegments(seg);
  CHECK(seg.width == 64);
}

TEST_CASE("session: same calls give the same result however the work is sliced", "[session]") {
  Session a = loaded(), b = loaded();
  REQUIRE(a.segment().isOk());
  REQUIRE(b.segment().isOk());
  Progress pa;
  while (!pa.done) pa = a.step(1000000);
  Progress pb;
  while (!pb.done) pb = b.step(37);
  CHECK(a.best() == b.best());
  CHECK(pa.best.total == pb.best.total);
}

TEST_CASE("session: fixes pin regions and survive re-segmentation", "[session]") {
  Session s = loaded();
  REQUIRE(s.segment().isOk());
  // A bright pixel: pinning it black contradicts its colour.
  int bx = -1, by = -1, best = -1;
  for (int y = 0; y < 43; ++y)
    for (int x = 0; x < 64; ++x) {
      const uint8_t* p = &s.photo().pixels[size_t(y * 64 + x) * 4];
      if (p[0] + p[1] + p[2] > best) {
        best = p[0] + p[1] + p[2];
        bx = x;
        by = y;
      }
    }
  auto r = s.fixAt(bx, by, FixValue::Black);
  REQUIRE(r.isOk());
  runToEnd(s);
  CHECK(s.best()[size_t(r.value())] == 1);
  CHECK(s.fixedValue(r.value()) == FixValue::Black);
  REQUIRE(s.restart(7).isOk());
  runToEnd(s);
  CHECK(s.best()[size_t(r.value())] == 1);
  // A new segmentation re-applies the fix to the region under the same pixel.
  REQUIRE(s.setParam("slic-region-size", 8).isOk());
  REQUIRE(s.segment().isOk());
  auto r2 = s.regionAt(bx, by);
  REQUIRE(r2.isOk());
  CHECK(s.fixedValue(r2.value()) == FixValue::Black);
  runToEnd(s);
  CHECK(s.best()[size_t(r2.value())] == 1);
  s.clearFixes();
  CHECK(s.fixes().empty());
  CHECK(s.fixedValue(r2.value()) == FixValue::Free);
}

TEST_CASE("session: bad input is refused and changes nothing", "[session][bad]") {
  Session s = loaded();
  REQUIRE(s.segment().isOk());
  const int regions = s.graph().numRegions;
  CHECK_FALSE(s.setParam("w-col", std::nan("")).isOk());
  CHECK_FALSE(s.setParam("w-col", -1).isOk());
  CHECK(s.params().get("w-col") == 1);
  // All weights zero is refused as a whole.
  REQUIRE(s.setParam("w-alike", 0).isOk());
  REQUIRE(s.setParam("w-opp", 0).isOk());
  Status zero = s.setParam("w-col", 0);
  CHECK_FALSE(zero.isOk());
  CHECK(zero.message().find("weight") != std::string::npos);
  CHECK(s.params().get("w-col") == 1);
  CHECK_FALSE(s.fixRegion(regions, FixValue::Black).isOk());
  CHECK_FALSE(s.fixRegion(-1, FixValue::Black).isOk());
  CHECK_FALSE(s.fixAt(64, 0, FixValue::Black).isOk());
  CHECK_FALSE(s.setParamText("method", "nope").isOk());
  const uint8_t junk[] = {1, 2, 3};
  CHECK_FALSE(s.loadImage(junk, sizeof junk).isOk());
  CHECK(s.photo().width == 64);  // the previous photo stays
  CHECK(s.graph().numRegions == regions);
  IntImage wrong;
  wrong.width = 10;
  wrong.height = 10;
  wrong.values.assign(100, 0);
  Status f = s.setFeatures(wrong);
  CHECK_FALSE(f.isOk());
  CHECK(f.message().find("10x10") != std::string::npos);
  std::vector<uint8_t> px(10);
  CHECK_FALSE(s.setImage(px.data(), px.size(), 2, 2).isOk());
  CHECK_FALSE(s.applyPreset("No such preset").isOk());
}

TEST_CASE("session: live weight changes take effect mid-run", "[session]") {
  Session s = loaded();
  REQUIRE(s.applyPreset("Colour only").isOk());
  REQUIRE(s.segment().isOk());
  runToEnd(s);
  Assignment colourOnly = s.best();
  // Only C_opp: the optimum is a uniform image.
  REQUIRE(s.setParam("w-opp", 1).isOk());
  REQUIRE(s.setParam("w-col", 0).isOk());
  runToEnd(s);
  int black = 0;
  for (uint8_t v : s.best()) black += v;
  CHECK((black == 0 || black == int(s.best().size())));
  CHECK(s.best() != colourOnly);
}
