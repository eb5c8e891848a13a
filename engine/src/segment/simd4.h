// simd4.h - internal: 4-lane float vectors (GCC/clang vector extensions:
// SSE2 natively, simd128 in wasm). Only lane-wise +, -, *, / and compares
// are used, so results are bit-identical on both targets. Shared by the
// mode-seeking segmenters (meanshift.cpp, quickshift.cpp).
#pragma once

#include <cstdint>
#include <cstring>

namespace wt::detail {

typedef float V4 __attribute__((vector_size(16)));
typedef int32_t V4i __attribute__((vector_size(16)));
inline V4 splat(float f) { return V4{f, f, f, f}; }
inline V4 load4(const float* p) {
  V4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store4(float* p, V4 v) { std::memcpy(p, &v, sizeof v); }
// Lanes where cond is true get value's bits, the others +0.
inline V4 mask(V4i cond, V4 value) { return V4(cond & V4i(value)); }
inline bool anyTrue(V4i c) { return (c[0] | c[1] | c[2] | c[3]) != 0; }

}  // namespace wt::detail
