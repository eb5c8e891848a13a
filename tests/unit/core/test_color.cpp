// core/color.h: sRGB, CIELAB and CIELUV against published values, and the
// papers' colour distance d().
#include <cmath>

#include "test_support.h"
#include "wholetone/core/color.h"

using namespace wt;

TEST_CASE("sRGB to CIELAB matches published reference values", "[color]") {
  struct Ref {
    Rgb8 c;
    double L, a, b;
  };
  // Reference values (D65, 2 degree observer), e.g. from Lindbloom's calculator.
  const Ref refs[] = {
      {{255, 0, 0}, 53.24, 80.09, 67.20},   {{0, 255, 0}, 87.73, -86.18, 83.18},
      {{0, 0, 255}, 32.30, 79.19, -107.86}, {{255, 255, 255}, 100.0, 0.0, 0.0},
      {{0, 0, 0}, 0.0, 0.0, 0.0},           {{128, 128, 128}, 53.59, 0.0, 0.0},
  };
  for (const auto& r : refs) {
    Lab lab = rgb8ToLab(r.c);
    CHECK(lab.L == Approx(r.L).margin(0.02));
    CHECK(lab.a == Approx(r.a).margin(0.03));
    CHECK(lab.b == Approx(r.b).margin(0.03));
  }
}

TEST_CASE("CIELUV reference values and round trips", "[color]") {
  Luv red = rgb8ToLuv({255, 0, 0});
  CHECK(red.L == Approx(53.24).margin(0.02));
  CHECK(red.u == Approx(175.01).margin(0.05));
  CHECK(red.v == Approx(37.76).margin(0.05));
  Luv white = rgb8ToLuv({255, 255, 255});
  CHECK(white.u == Approx(0).margin(1e-4));
  CHECK(white.v == Approx(0).margin(1e-4));
  for (int r = 0; r < 256; r += 51)
    for (int g = 0; g < 256; g += 51)
      for (int b = 0; b < 256; b += 51) {
        Rgb8 c{uint8_t(r), uint8_t(g), uint8_t(b)};
        Rgb8 back = labToRgb8(rgb8ToLab(c));
        CHECK(int(back.r) == r);
        CHECK(int(back.g) == g);
        CHECK(int(back.b) == b);
      }
}

TEST_CASE("colour distance is in [0,1] and splits greys at L* = 50", "[color]") {
  Lab black{0, 0, 0}, white{100, 0, 0};
  CHECK(colourDistance(black, white) == Approx(1.0));
  CHECK(colourDistance(rgb8ToLab({255, 0, 0}), rgb8ToLab({0, 0, 255})) == 1.0);  // clamped
  for (int v = 0; v < 256; ++v) {
    Lab g = rgb8ToLab({uint8_t(v), uint8_t(v), uint8_t(v)});
    bool nearerBlack = colourDistance(g, black) < colourDistance(g, white);
    CHECK(nearerBlack == (g.L < 50));
  }
}
