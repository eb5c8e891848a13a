// simd4.h - internal: 4-lane float vectors (GCC/clang vector extensions:
// SSE2 natively, simd128 in wasm). Only lane-wise +, -, *, / and compares
// are used, so results are bit-identical on both targets. Shared by the
// mode-seeking segmenters (meanshift.cpp, quickshift.cpp).
#pragma once

#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#elif defined(__wasm_simd128__)
#include <wasm_simd128.h>
#endif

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
// Lane k of a comparison result (all ones or all zeros) as bit k: one
// movmskps natively, one i32x4.bitmask in wasm (integer only, so the same
// bits on every target).
inline unsigned bitmask4(V4i c) {
#if defined(__SSE2__)
  return unsigned(_mm_movemask_ps(_mm_castsi128_ps(__m128i(c))));
#elif defined(__wasm_simd128__)
  return unsigned(wasm_i32x4_bitmask(v128_t(c)));
#else
  return unsigned(c[0] & 1) | unsigned(c[1] & 2) | unsigned(c[2] & 4) | unsigned(c[3] & 8);
#endif
}

}  // namespace wt::detail
