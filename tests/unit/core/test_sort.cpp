// core/sort.h: stableSort gives exactly std::stable_sort's order (ties kept
// in input order) for every length around the run and merge boundaries.
#include <algorithm>
#include <string>
#include <vector>

#include "test_support.h"
#include "wholetone/core/rng.h"
#include "wholetone/core/sort.h"

using namespace wt;

namespace {
struct Item {
  int key = 0;
  int index = 0;        // input position: tells tie orders apart
  std::string payload;  // a non-trivial, move-only-in-practice member
};
}  // namespace

TEST_CASE("stableSort matches std::stable_sort, ties included", "[sort]") {
  Pcg32 rng(20261223);
  for (int n : {0, 1, 2, 3, 15, 16, 17, 31, 32, 33, 63, 64, 65, 100, 257, 1000, 4099}) {
    for (int range : {1, 3, 50, 1 << 30}) {
      std::vector<Item> a(static_cast<size_t>(n));
      for (int i = 0; i < n; ++i)
        a[size_t(i)] = {int(rng.below(uint32_t(range))), i, std::to_string(i)};
      std::vector<Item> b = a;
      auto less = [](const Item& p, const Item& q) { return p.key < q.key; };
      std::stable_sort(b.begin(), b.end(), less);
      stableSort(a.begin(), a.end(), less);
      for (int i = 0; i < n; ++i) {
        REQUIRE(a[size_t(i)].key == b[size_t(i)].key);
        REQUIRE(a[size_t(i)].index == b[size_t(i)].index);
        REQUIRE(a[size_t(i)].payload == b[size_t(i)].payload);
      }
    }
  }
}

TEST_CASE("stableSort with operator< sorts plain values", "[sort]") {
  Pcg32 rng(7);
  std::vector<uint32_t> v(5000);
  for (auto& x : v) x = rng.next();
  std::vector<uint32_t> w = v;
  std::sort(w.begin(), w.end());
  stableSort(v.begin(), v.end());
  CHECK(v == w);
  int raw[] = {3, 1, 2};
  stableSort(raw, raw + 3);
  CHECK(raw[0] == 1);
  CHECK(raw[2] == 3);
}
