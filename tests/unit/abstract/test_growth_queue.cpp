// abstract/growth_queue.h: the growth's priority queues (GI 2020 section 3.2,
// Algorithm 1 lines 6-8). The fast kernel's RunRadixHeap must pop in exactly
// RadixHeap's order, (key ascending, among equal keys the last pushed first),
// since ties decide which pixel a region takes next and so the output bytes.
// Random monotone push/pop sequences with many equal keys, key spreads from
// one bucket to all 32 bits, and bursts that overflow the sorted run.
#include <cstdint>
#include <vector>

#include "test_support.h"
#include "wholetone/abstract/growth_queue.h"
#include "wholetone/core/rng.h"

using namespace wt;

namespace {

// The order both queues must follow, by brute force: the smallest key, and
// among equal keys the highest push sequence number.
struct Naive {
  struct Item {
    uint32_t key;
    int32_t value;
    uint64_t seq;
  };
  std::vector<Item> items;
  uint64_t seq = 0;
  void push(uint32_t key, int32_t value) { items.push_back({key, value, seq++}); }
  uint64_t pop() {
    size_t best = 0;
    for (size_t i = 1; i < items.size(); ++i)
      if (items[i].key < items[best].key ||
          (items[i].key == items[best].key && items[i].seq > items[best].seq))
        best = i;
    const Item it = items[best];
    items.erase(items.begin() + long(best));
    return (uint64_t(it.key) << 32) | uint32_t(it.value);
  }
};

}  // namespace

TEST_CASE("3.2 queues: RunRadixHeap pops in RadixHeap's order, ties last-in first-out",
          "[regiongrowth][queue]") {
  Pcg32 rng(20261223);
  RadixHeap a;
  RunRadixHeap b;
  Naive n;
  for (int trial = 0; trial < 400; ++trial) {
    INFO("trial " << trial);
    a.clear();
    b.clear();
    n.items.clear();
    // Key increments: 0 (ties), small (one digit), or up to 2^spread.
    const int spread = 1 + int(rng.next() % 31);
    const int zeroShare = int(rng.next() % 4);  // of 4: how often an increment is 0
    const int steps = 200 + int(rng.next() % 1500);
    uint32_t last = uint32_t(rng.next() % 1000);
    int32_t value = 0;
    for (int i = 0; i < 4; ++i) {
      a.push(last, value);
      b.push(last, value);
      n.push(last, value);
      ++value;
    }
    for (int s = 0; s < steps && !n.items.empty(); ++s) {
      const uint64_t x = a.pop(), y = b.pop(), z = n.pop();
      REQUIRE(x == z);
      REQUIRE(y == z);
      last = uint32_t(z >> 32);
      // A burst now and then: many pushes at one pop (overflows the run).
      const int pushes = (rng.next() % 200 == 0) ? 40 + int(rng.next() % 80) : int(rng.next() % 4);
      for (int p = 0; p < pushes; ++p) {
        uint32_t inc = 0;
        if (int(rng.next() % 4) >= zeroShare) {
          const uint32_t span = spread >= 31 ? 0x7FFFFFFFu : (1u << spread);
          inc = rng.next() % span;
          if (rng.next() % 3 == 0) inc %= 4;  // near-ties
        }
        const uint32_t key = (0xFFFFFFFFu - last < inc) ? 0xFFFFFFFFu : last + inc;
        a.push(key, value);
        b.push(key, value);
        n.push(key, value);
        ++value;
      }
      REQUIRE(a.size() == n.items.size());
      REQUIRE(b.size() == n.items.size());
    }
    while (!n.items.empty()) {
      const uint64_t z = n.pop();
      REQUIRE(a.pop() == z);
      REQUIRE(b.pop() == z);
    }
    CHECK(a.empty());
    CHECK(b.empty());
  }
}
