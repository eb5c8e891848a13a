// growth_queue.h - the monotone priority queues of the GI 2020 section 3.2
// growth (Algorithm 1's "pop the cheapest pixel", lines 6-8), used by
// abstract/growth.cpp and checked against each other by
// tests/unit/abstract/test_growth_queue.cpp.
//
// Both hold items (key << 32 | value) with 32-bit keys that only grow: a push
// is never below the key last popped (Dijkstra with non-negative weights; the
// keys are the bit patterns of non-negative float costs, which order like the
// values). Both pop in the same total order, which decides the output bytes
// (ties between equal costs are frequent on flat areas):
//   increasing key; among equal keys the item pushed last comes out first.
// RadixHeap is the queue the growth has always used (kept for the reference
// mode); RunRadixHeap (issue 16 item 2) pops in exactly the same order and is
// about 3x cheaper on photos. Proof of the order, for both: an item's bucket
// is a function of its key and `last`, and `last` only changes to the minimum
// of the lowest non-empty bucket, which leaves every higher bucket's items in
// place; so items of equal key always share one bucket, in push order
// (appends, and redistributions keep relative order), and leave it for the
// stack of the current key (popped from its back) in that order.
//
// Complexity: RadixHeap O(log C) amortised per item for 32-bit keys (each
// item moves to a lower bucket at most 32 times; on the tiger photo about 6
// times, with one redistribution of about 6 items per pop). RunRadixHeap:
// buckets by 4-bit digits (an item moves at most 7 times), and a lowest
// bucket of at most kSortMax items is rank-sorted into the run (the next
// items to pop, in pop order) instead of being redistributed: O(kSortMax)
// per item so sorted, O(1) per other push and per pop; a push at or below the
// run's largest key (rare) is inserted into the run, O(run length).
// Memory: 8 bytes per queued item (plus std::vector slack).
// Failure: none (a push below the last popped key breaks the order; the
// growth never does it, and the queues do not check it).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace wt {

// The classic radix heap (Ahuja et al. 1990) over 32-bit keys. A key lives in
// the bucket given by the highest bit in which it differs from the last
// popped key; a pop refills bucket 0 by redistributing the first non-empty
// bucket around its minimum.
class RadixHeap {
 public:
  // An item is (key << 32 | value), built in a register (two 32-bit stores
  // read back as one 64-bit load would stall store forwarding).
  void clear() {
    for (auto& b : b_) b.clear();
    last_ = 0;
    size_ = 0;
    nonEmpty_ = 0;
  }
  bool empty() const { return size_ == 0; }
  size_t size() const { return size_; }
  void push(uint32_t key, int32_t value) {
    const int b = bucket(key);
    b_[b].push_back((uint64_t(key) << 32) | uint32_t(value));
    nonEmpty_ |= uint64_t(1) << b;
    ++size_;
  }
  uint64_t pop() {
    if (b_[0].empty()) {
      // First non-empty bucket from the occupancy mask (bit 0 is clear).
      const int i = __builtin_ctzll(nonEmpty_);
      std::vector<uint64_t>& src = b_[i];
      uint64_t m = src[0];
      for (uint64_t it : src) m = std::min(m, it);
      last_ = uint32_t(m >> 32);
      for (uint64_t it : src) {
        const int b = bucket(uint32_t(it >> 32));
        b_[b].push_back(it);
        nonEmpty_ |= uint64_t(1) << b;
      }
      src.clear();
      nonEmpty_ &= ~(uint64_t(1) << i);
    }
    std::vector<uint64_t>& b0 = b_[0];
    uint64_t it = b0.back();
    b0.pop_back();
    if (b0.empty()) nonEmpty_ &= ~uint64_t(1);
    --size_;
    return it;
  }

 private:
  int bucket(uint32_t key) const { return key == last_ ? 0 : 32 - __builtin_clz(key ^ last_); }
  std::vector<uint64_t> b_[33];
  uint32_t last_ = 0;
  size_t size_ = 0;
  uint64_t nonEmpty_ = 0;  // bit b set when bucket b holds items
};

// RadixHeap's order with fewer moves (issue 16 item 2). Two changes:
//  - buckets by 4-bit digits instead of bits (a multi-level bucket structure,
//    Cherkassky, Goldberg & Silverstein 1999): a key lives in bucket (d, v),
//    d = the digit of its highest bit differing from `last`, v = its own
//    value of that digit; the buckets in (d, v) order hold increasing key
//    ranges, and refilling bucket (d, v) moves its items to digits below d,
//    so an item moves at most 7 times (RadixHeap: 31);
//  - bucket 0 becomes the run: the next items to pop, sorted by key
//    descending (equal keys in push order), popped from the back. A lowest
//    bucket of at most kSortMax items is sorted into the run at once instead
//    of being redistributed, and a push at or below the run's largest key
//    (rare: the run holds the next few keys) is inserted into it.
// Invariant: every run key <= runTop, every bucket key > runTop, and every
// bucket item agrees with `last` on the digits above its bucket's d (last <=
// every key). The order argument of the file header holds digit by digit:
// refilling (d, v) sets last to a key of (d, v), which leaves the digits
// above d of last, and so every other bucket's items, in place.
class RunRadixHeap {
 public:
  static constexpr size_t kSortMax = 64;  // lowest buckets up to this size are sorted
  void clear() {
    if (size_ > 0)
      for (auto& b : b_) b.clear();
    run_.clear();
    last_ = 0;
    runTop_ = 0;
    size_ = 0;
    nonEmpty_[0] = nonEmpty_[1] = 0;
  }
  bool empty() const { return size_ == 0; }
  size_t size() const { return size_; }
  void push(uint32_t key, int32_t value) {
    const uint64_t it = (uint64_t(key) << 32) | uint32_t(value);
    ++size_;
    if (key > runTop_) {  // key > runTop >= last
      toBucket(it, key);
      return;
    }
    // Into the run, behind (popped before) every item of key >= its own.
    size_t at = run_.size();
    run_.push_back(it);
    uint64_t* r = run_.data();
    while (at > 0 && uint32_t(r[at - 1] >> 32) < key) {
      r[at] = r[at - 1];
      --at;
    }
    r[at] = it;
  }
  // The item the next pop returns when no push comes first, or nullptr when
  // that needs a refill (for prefetching).
  const uint64_t* peek() const { return run_.empty() ? nullptr : &run_.back(); }
  uint64_t pop() {
    if (run_.empty()) refill();
    const uint64_t it = run_.back();
    run_.pop_back();
    --size_;
    return it;
  }

 private:
  static constexpr int kBuckets = 128;  // 8 digits of 4 bits, 16 values each
  void toBucket(uint64_t it, uint32_t key) {
    const int d = (31 - __builtin_clz(key ^ last_)) >> 2;
    const int b = (d << 4) | int((key >> (d << 2)) & 15u);
    b_[b].push_back(it);
    nonEmpty_[b >> 6] |= uint64_t(1) << (b & 63);
  }
  void refill() {
    const int i = nonEmpty_[0] ? __builtin_ctzll(nonEmpty_[0]) : 64 + __builtin_ctzll(nonEmpty_[1]);
    nonEmpty_[i >> 6] &= ~(uint64_t(1) << (i & 63));
    // Swapped out first: the redistribution below sends its items to lower
    // digits only, so bucket i stays empty meanwhile.
    src_.swap(b_[i]);
    const size_t n = src_.size();
    const uint64_t* s = src_.data();
    uint32_t lo = uint32_t(s[0] >> 32), hi = lo;
    for (size_t j = 1; j < n; ++j) {
      const uint32_t k = uint32_t(s[j] >> 32);
      lo = std::min(lo, k);
      hi = std::max(hi, k);
    }
    last_ = lo;
    if (n <= kSortMax) {
      // Stable sort by key, descending (equal keys keep push order), by rank:
      // item j goes after every larger key and every earlier equal key.
      // Branch-free, so no mispredicted loop exits on these short lists.
      run_.resize(n);
      uint64_t* r = run_.data();
      uint32_t keys[kSortMax];
      for (size_t j = 0; j < n; ++j) keys[j] = uint32_t(s[j] >> 32);
      for (size_t j = 0; j < n; ++j) {
        const uint32_t k = keys[j];
        size_t at = 0;
        for (size_t i = 0; i < j; ++i) at += keys[i] >= k;
        for (size_t i = j + 1; i < n; ++i) at += keys[i] > k;
        r[at] = s[j];
      }
      runTop_ = hi;
    } else {
      // Redistribution around the new minimum, whose items form the run (in
      // bucket order, which is push order).
      for (size_t j = 0; j < n; ++j) {
        const uint64_t it = s[j];
        const uint32_t k = uint32_t(it >> 32);
        if (k == lo)
          run_.push_back(it);
        else
          toBucket(it, k);
      }
      runTop_ = lo;
    }
    src_.clear();
  }
  std::vector<uint64_t> b_[kBuckets];
  std::vector<uint64_t> src_;  // the bucket being refilled from
  std::vector<uint64_t> run_;
  uint32_t last_ = 0;
  uint32_t runTop_ = 0;
  size_t size_ = 0;
  uint64_t nonEmpty_[2] = {0, 0};  // bit b set when bucket b holds items
};

}  // namespace wt
