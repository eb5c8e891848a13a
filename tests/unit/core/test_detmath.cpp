// core/detmath.h: the deterministic elementary functions agree with <cmath>.
#include <cmath>

#include "test_support.h"
#include "wholetone/core/detmath.h"

using namespace wt;

TEST_CASE("deterministic maths agrees with <cmath>", "[detmath]") {
  for (double x = -30; x <= 30; x += 0.173)
    CHECK(det::exp(x) == Approx(std::exp(x)).epsilon(1e-14));
  for (double x = 1e-6; x < 1e6; x *= 1.37) {
    CHECK(det::log(x) == Approx(std::log(x)).epsilon(1e-14).margin(1e-15));
    CHECK(det::cbrt(x) == Approx(std::cbrt(x)).epsilon(1e-15));
    CHECK(det::pow(x, 2.4) == Approx(std::pow(x, 2.4)).epsilon(1e-13));
  }
  CHECK(det::cbrt(-27.0) == Approx(-3.0));
  for (double x = -20; x <= 20; x += 0.0917) {
    CHECK(det::sin(x) == Approx(std::sin(x)).margin(1e-14));
    CHECK(det::cos(x) == Approx(std::cos(x)).margin(1e-14));
  }
  for (double y = -3; y <= 3; y += 0.37)
    for (double x = -3; x <= 3; x += 0.41)
      CHECK(det::atan2(y, x) == Approx(std::atan2(y, x)).margin(1e-14));
}
