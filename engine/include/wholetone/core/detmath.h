// detmath.h - deterministic elementary functions.
//
// glibc (native) and musl (emscripten) give different last bits for exp,
// log, pow, cbrt, sin and cos, which would make native and wasm outputs
// differ. Everything whose result reaches an output uses these instead:
// they are built only from +, -, *, / and sqrt (all correctly rounded under
// IEEE 754 on both targets, and the build uses -ffp-contract=off), so they
// give bit-identical results everywhere. Accuracy: a few ulp (relative error
// below 1e-15 over the ranges the engine uses); tests compare with <cmath>.
#pragma once

namespace wt::det {

double exp(double x);
double log(double x);            // x > 0; log(0) = -inf, log(<0) = NaN
double pow(double x, double y);  // x >= 0
double cbrt(double x);
double sin(double x);
double cos(double x);
double atan2(double y, double x);
constexpr double kPi = 3.14159265358979323846;

}  // namespace wt::det
