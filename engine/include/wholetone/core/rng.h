// rng.h - the engine's only source of randomness: PCG32 (O'Neill 2014).
//
// Same seed -> same sequence on every platform and compiler, natively and in
// wasm. No std::*_distribution is used anywhere in the engine: their output
// is implementation-defined. Integer ranges use Lemire's multiply-shift with
// rejection (unbiased); doubles take 53 random bits.
#pragma once

#include <cstdint>

namespace wt {

class Pcg32 {
 public:
  explicit Pcg32(uint64_t seed = 0x853c49e6748fea9bULL, uint64_t stream = 0xda3e39cb94b95bdbULL) {
    reseed(seed, stream);
  }
  void reseed(uint64_t seed, uint64_t stream = 0xda3e39cb94b95bdbULL) {
    state_ = 0;
    inc_ = (stream << 1u) | 1u;
    next();
    state_ += seed;
    next();
  }
  uint32_t next() {
    uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + inc_;
    uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
    uint32_t rot = uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }
  // Uniform integer in [0, n), n >= 1 (unbiased).
  uint32_t below(uint32_t n) {
    uint64_t m = uint64_t(next()) * n;
    uint32_t low = uint32_t(m);
    if (low < n) {
      uint32_t threshold = uint32_t(-n) % n;
      while (low < threshold) {
        m = uint64_t(next()) * n;
        low = uint32_t(m);
      }
    }
    return uint32_t(m >> 32);
  }
  // Uniform double in [0, 1) with 53 random bits.
  double uniform() {
    uint64_t hi = next() >> 5;  // 27 bits
    uint64_t lo = next() >> 6;  // 26 bits
    return double((hi << 26) | lo) * (1.0 / 9007199254740992.0);
  }
  bool coin() { return (next() >> 31) != 0; }

 private:
  uint64_t state_ = 0;
  uint64_t inc_ = 0;
};

}  // namespace wt
