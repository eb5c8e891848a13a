// core/rng.h: PCG32 known answers and unbiased ranges.
#include <vector>

#include "test_support.h"
#include "wholetone/core/rng.h"

using namespace wt;

TEST_CASE("PCG32 known answers and ranges", "[rng]") {
  // pcg32-demo: initstate 42, initseq 54.
  Pcg32 r(42, 54);
  const uint32_t expect[] = {0xa15c02b7, 0x7b47f409, 0xba1d3330,
                             0x83d2f293, 0xbfa4784b, 0xcbed606e};
  for (uint32_t e : expect) CHECK(r.next() == e);
  Pcg32 a(7), b(7);
  for (int i = 0; i < 1000; ++i) REQUIRE(a.next() == b.next());
  Pcg32 c(123);
  int counts[5] = {0};
  for (int i = 0; i < 50000; ++i) {
    uint32_t v = c.below(5);
    REQUIRE(v < 5);
    counts[v]++;
    double u = c.uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
  }
  for (int k : counts) CHECK(std::abs(k - 10000) < 500);
}
