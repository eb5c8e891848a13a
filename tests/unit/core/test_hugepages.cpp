// test_hugepages.cpp - mallocHuge / reallocHuge (hugepages.h): memory of the
// asked size, small and big (advised huge pages), contents kept by realloc.
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "test_support.h"
#include "wholetone/core/hugepages.h"

TEST_CASE("mallocHuge gives writable memory below and above the huge-page size", "[hugepages]") {
  for (size_t bytes : {size_t(1), size_t(4096), wt::kHugePageMinBytes - 1, wt::kHugePageMinBytes,
                       wt::kHugePageMinBytes * 3 + 123}) {
    auto* p = static_cast<uint8_t*>(wt::mallocHuge(bytes));
    REQUIRE(p != nullptr);
    std::memset(p, 0xab, bytes);
    CHECK(p[0] == 0xab);
    CHECK(p[bytes - 1] == 0xab);
    std::free(p);
  }
}

TEST_CASE("reallocHuge keeps the contents while growing past the huge-page size", "[hugepages]") {
  const size_t small = 1000, big = wt::kHugePageMinBytes * 2 + 7;
  auto* p = static_cast<uint8_t*>(wt::mallocHuge(small));
  REQUIRE(p != nullptr);
  for (size_t i = 0; i < small; ++i) p[i] = uint8_t(i * 7);
  auto* q = static_cast<uint8_t*>(wt::reallocHuge(p, big));
  REQUIRE(q != nullptr);
  for (size_t i = 0; i < small; ++i) REQUIRE(q[i] == uint8_t(i * 7));
  q[big - 1] = 1;
  CHECK(q[big - 1] == 1);
  std::free(q);
}
