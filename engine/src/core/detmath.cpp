// detmath.cpp - see detmath.h. Range reduction plus fixed-degree polynomial
// or series evaluation; no calls into the platform's libm except ldexp /
// frexp (exact operations on the exponent) and sqrt (correctly rounded).
#include "wholetone/core/detmath.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace wt::det {

namespace {
constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kInvLn2 = 1.44269504088896338700e+00;
}  // namespace

double exp(double x) {
  if (x != x) return x;
  if (x > 709.78) return std::numeric_limits<double>::infinity();
  if (x < -745.2) return 0.0;
  // x = k ln2 + r, |r| <= ln2/2.
  double kd = x * kInvLn2;
  int k = int(kd < 0 ? kd - 0.5 : kd + 0.5);
  double r = (x - k * kLn2Hi) - k * kLn2Lo;
  // Taylor series to degree 13: |r|^14/14! < 2e-18 for |r| <= 0.347.
  double term = 1.0, sum = 1.0;
  for (int i = 1; i <= 13; ++i) {
    term *= r / i;
    sum += term;
  }
  return std::ldexp(sum, k);
}

double log(double x) {
  if (x != x || x < 0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0) return -std::numeric_limits<double>::infinity();
  if (x == std::numeric_limits<double>::infinity()) return x;
  int e;
  double m = std::frexp(x, &e);  // m in [0.5, 1)
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    --e;
  }
  // log(m) = 2 atanh(s), s = (m-1)/(m+1), |s| <= 0.1716.
  double s = (m - 1.0) / (m + 1.0);
  double s2 = s * s, term = s, sum = 0.0;
  for (int i = 1; i <= 41; i += 2) {
    sum += term / i;
    term *= s2;
  }
  return 2.0 * sum + e * kLn2Hi + e * kLn2Lo;
}

double pow(double x, double y) {
  if (y == 0) return 1.0;
  if (x == 0) return y > 0 ? 0.0 : std::numeric_limits<double>::infinity();
  if (x < 0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 1) return 1.0;
  return exp(y * log(x));
}

double cbrt(double x) {
  if (x == 0 || x != x) return x;
  double a = x < 0 ? -x : x;
  if (a == std::numeric_limits<double>::infinity()) return x;
  double y;
  if (a > 1e-300) {
    // Initial guess from the bit pattern (exponent divided by 3), exact
    // integer arithmetic, then Halley's iteration (cubic convergence, one
    // division per step): the relative error goes ~3% -> 1e-5 -> 1e-16.
    // (fdlibm's trick on the high word: a 32-bit division by a constant,
    // which both compilers turn into a multiply; a 64-bit one would be a
    // real i64.div_u in wasm.)
    uint64_t bits;
    std::memcpy(&bits, &a, sizeof bits);
    uint32_t hi = uint32_t(bits >> 32) / 3u + 0x2A9F7893u;
    bits = uint64_t(hi) << 32;
    std::memcpy(&y, &bits, sizeof y);
    for (int i = 0; i < 3; ++i) {
      double y3 = y * y * y;
      y = y * (y3 + 2.0 * a) / (2.0 * y3 + a);
    }
  } else {
    int e;
    double m = std::frexp(a, &e);  // a = m 2^e
    int r = ((e % 3) + 3) % 3;     // make the exponent a multiple of 3
    m = std::ldexp(m, r);          // m in [0.5, 4)
    e -= r;
    y = 0.7 + 0.3 * m;
    for (int i = 0; i < 7; ++i) y = (2.0 * y + m / (y * y)) / 3.0;
    y = std::ldexp(y, e / 3);
  }
  return x < 0 ? -y : y;
}

namespace {
// sin and cos on |r| <= pi/4 by Taylor series (degree 21 / 20).
double sinPoly(double r) {
  double r2 = r * r, term = r, sum = r;
  for (int i = 1; i <= 10; ++i) {
    term *= -r2 / ((2 * i) * (2 * i + 1));
    sum += term;
  }
  return sum;
}
double cosPoly(double r) {
  double r2 = r * r, term = 1.0, sum = 1.0;
  for (int i = 1; i <= 10; ++i) {
    term *= -r2 / ((2 * i - 1) * (2 * i));
    sum += term;
  }
  return sum;
}
// x = q pi/2 + r (Cody-Waite with a three-part pi/2).
double reduce(double x, long long& q) {
  constexpr double kPio2Hi = 1.57079632673412561417e+00;
  constexpr double kPio2Mid = 6.07710050650619224932e-11;
  constexpr double kPio2Lo = 2.02226624879595063154e-21;
  double qd = x * 0.63661977236758134308;
  q = (long long)(qd < 0 ? qd - 0.5 : qd + 0.5);
  double fq = double(q);
  return ((x - fq * kPio2Hi) - fq * kPio2Mid) - fq * kPio2Lo;
}
}  // namespace

double sin(double x) {
  long long q;
  double r = reduce(x, q);
  switch (int(q & 3)) {
    case 0: return sinPoly(r);
    case 1: return cosPoly(r);
    case 2: return -sinPoly(r);
    default: return -cosPoly(r);
  }
}

double cos(double x) {
  long long q;
  double r = reduce(x, q);
  switch (int(q & 3)) {
    case 0: return cosPoly(r);
    case 1: return -sinPoly(r);
    case 2: return -cosPoly(r);
    default: return sinPoly(r);
  }
}

namespace {
// atan on [0, 1]: reduce with atan(t) = pi/4 + atan((t-1)/(t+1)) for t > 0.414,
// then halve the argument twice (atan(t) = 2 atan(t / (1 + sqrt(1 + t^2)))).
double atanUnit(double t) {
  double offset = 0;
  if (t > 0.41421356237309504880) {
    offset = kPi / 4;
    t = (t - 1.0) / (t + 1.0);
  }
  t = t / (1.0 + std::sqrt(1.0 + t * t));
  t = t / (1.0 + std::sqrt(1.0 + t * t));
  double t2 = t * t, term = t, sum = 0.0;
  for (int i = 0; i < 14; ++i) {
    sum += (i % 2 ? -term : term) / (2 * i + 1);
    term *= t2;
  }
  return offset + 4.0 * sum;
}
}  // namespace

double atan2(double y, double x) {
  if (x != x || y != y) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0 && y == 0) return 0.0;
  double ax = x < 0 ? -x : x, ay = y < 0 ? -y : y;
  double a = ay <= ax ? atanUnit(ay / ax) : kPi / 2 - atanUnit(ax / ay);
  if (x < 0) a = kPi - a;
  return y < 0 ? -a : a;
}

}  // namespace wt::det
