// vector/svg.h: the traced SVG is self-contained, compact and sized.
#include <string>

#include "vector/trace_test_support.h"
#include "wholetone/vector/svg.h"
#include "wholetone/vector/trace.h"

using namespace wt;
using namespace wt::test;

TEST_CASE("SVG is self-contained, compact and sized", "[trace][svg]") {
  Bitmap b = blankBitmap(50, 40);
  disc(b, 25, 20, 12);
  disc(b, 25, 20, 5, 0);
  auto tr = traceBitmap(b, TraceOptions{});
  REQUIRE(tr.isOk());
  SvgOptions so;
  auto svg = writeSvg(tr.value(), so);
  REQUIRE(svg.isOk());
  const std::string& s = svg.value();
  CHECK(s.rfind("<?xml", 0) == 0);
  CHECK(s.find("viewBox=\"0 0 50 40\"") != std::string::npos);
  CHECK(s.find("width=\"50\" height=\"40\"") != std::string::npos);
  CHECK(s.find("fill-rule=\"evenodd\"") != std::string::npos);
  CHECK(s.find("<script") == std::string::npos);
  CHECK(s.find("href") == std::string::npos);
  CHECK(s.find("url(") == std::string::npos);
  CHECK(s.find("</svg>") != std::string::npos);
  // One shape (with its hole) = one path element
  size_t paths = 0;
  for (size_t p = s.find("<path"); p != std::string::npos; p = s.find("<path", p + 1)) ++paths;
  CHECK(paths == 1);
  // Physical size
  so.physicalWidthMm = 100;
  auto mm = writeSvg(tr.value(), so);
  REQUIRE(mm.isOk());
  CHECK(mm.value().find("width=\"100mm\" height=\"80mm\"") != std::string::npos);
  so.physicalWidthMm = -1;
  CHECK_FALSE(writeSvg(tr.value(), so).isOk());
  // Broken parent index
  Tracing broken = tr.value();
  for (auto& p : broken.paths)
    if (p.hole) p.parent = 99;
  CHECK_FALSE(writeSvg(broken, SvgOptions{}).isOk());
}
