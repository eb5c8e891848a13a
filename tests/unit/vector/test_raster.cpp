// vector/raster.h and vector/pbm.h: the bitmap directly and from the
// vector, at a scale; PBM round trips.
#include <string>

#include "vector/trace_test_support.h"
#include "wholetone/vector/pbm.h"
#include "wholetone/vector/raster.h"
#include "wholetone/vector/trace.h"

using namespace wt;
using namespace wt::test;

TEST_CASE("raster export: direct and from the vector, at a scale", "[trace][render]") {
  Bitmap b = blankBitmap(64, 48);
  disc(b, 30, 24, 16);
  rect(b, 40, 5, 60, 15);
  auto tr = traceBitmap(b, TraceOptions{});
  REQUIRE(tr.isOk());
  auto direct = scaleBitmap(b, 3);
  REQUIRE(direct.isOk());
  CHECK(direct.value().width == 192);
  CHECK(direct.value().height == 144);
  CHECK(direct.value().bits[size_t(24 * 3) * 192 + 30 * 3] == 1);
  auto vec = rasterizeTracing(tr.value(), 3, FillRule::EvenOdd);
  REQUIRE(vec.isOk());
  REQUIRE(vec.value().width == 192);
  int64_t diff = 0;
  for (size_t i = 0; i < vec.value().size(); ++i)
    diff += vec.value().bits[i] != direct.value().bits[i];
  CHECK(diff < int64_t(vec.value().size() / 100));  // differs along edges only
  CHECK_FALSE(scaleBitmap(b, 0).isOk());
  CHECK_FALSE(rasterizeTracing(tr.value(), -2, FillRule::EvenOdd).isOk());
  // PBM round trip
  auto pbm = encodePbm(b);
  auto back = decodePbm(pbm, 1 << 20);
  REQUIRE(back.isOk());
  CHECK(back.value().bits == b.bits);
  CHECK_FALSE(decodePbm(std::vector<uint8_t>(pbm.begin(), pbm.begin() + 20), 1 << 20).isOk());
  CHECK(decodePbm(pbm, 100).status().code() == StatusCode::TooLarge);
}
