// fuzz_input.h - a small cursor over libFuzzer's bytes shared by the fuzz
// targets: pulls integers and parameter values, returns 0 when exhausted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "wholetone/core/params.h"

namespace wt::fuzz {

class Input {
 public:
  Input(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  size_t left() const { return size_ - pos_; }
  const uint8_t* rest() const { return data_ + pos_; }
  uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  uint32_t u32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = (v << 8) | byte();
    return v;
  }
  int range(int lo, int hi) { return lo + int(byte() % uint8_t(hi - lo + 1)); }  // hi-lo < 256
  void take(size_t n) { pos_ += n < left() ? n : left(); }

  // A value for a registry parameter: mostly inside [min, max] (so the
  // pipeline runs), sometimes a boundary, sometimes invalid (NaN, Inf,
  // outside the range, a fraction for an integer) to test validation.
  double paramValue(const ParamSpec& s) {
    const uint8_t mode = byte();
    const double t = byte() / 255.0;
    switch (mode % 16) {
      case 0: return s.min;
      case 1: return s.max;
      case 2: return std::numeric_limits<double>::quiet_NaN();
      case 3: return std::numeric_limits<double>::infinity();
      case 4: return s.min - 1 - t;
      case 5: return s.max + 1 + t;
      case 6: return s.min + (s.max - s.min) * t + 0.5;
      default: {
        double v = s.min + (s.max - s.min) * t * t * t;  // biased towards small values
        return s.type == ParamType::Float ? v : double(int64_t(v));
      }
    }
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

}  // namespace wt::fuzz
