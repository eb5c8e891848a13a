// color.h - colour spaces and the colour distance d() of the papers.
//
// Conversions: sRGB (8-bit, IEC 61966-2-1 transfer curve) <-> linear RGB <->
// CIE XYZ <-> CIELAB and CIELUV, all with the D65 reference white
// (Xn, Yn, Zn) = (0.95047, 1, 1.08883). Tested against published values,
// e.g. sRGB (255,0,0) -> Lab (53.24, 80.09, 67.20).
//
// Colour distance (Xu & Kaplan 2008, section 3.1, leaves d() open; it must
// lie in [0,1]): d(c1,c2) = min(1, |c1 - c2|_Lab / kLabDistanceScale), the
// CIELAB Euclidean distance (CIE76 Delta E) divided by the distance from
// black to white (100) and clamped. With this choice the C_col optimum is the
// L* = 50 threshold for neutral colours: d(c, black) < d(c, white) exactly
// when L < 50 for a grey c. (For saturated colours the chroma adds equally to
// both distances only approximately; tests pin the behaviour.)
#pragma once

#include <cstdint>
#include <vector>

#include "wholetone/core/image.h"

namespace wt {

struct Rgb8 {
  uint8_t r = 0, g = 0, b = 0;
};
struct Xyz {
  double X = 0, Y = 0, Z = 0;
};
struct Luv {
  double L = 0, u = 0, v = 0;
};

constexpr double kD65X = 0.95047, kD65Y = 1.0, kD65Z = 1.08883;
// The L* distance from black to white: d() is the Lab distance over this.
constexpr double kLabDistanceScale = 100.0;

double srgbToLinear(double c01);  // c in [0,1]
double linearToSrgb(double c01);
Xyz linearRgbToXyz(double r, double g, double b);
void xyzToLinearRgb(const Xyz& xyz, double& r, double& g, double& b);
Lab xyzToLab(const Xyz& xyz);
Xyz labToXyz(const Lab& lab);
Luv xyzToLuv(const Xyz& xyz);
Lab rgb8ToLab(Rgb8 c);
Rgb8 labToRgb8(const Lab& lab);  // clamps to the sRGB gamut
Luv rgb8ToLuv(Rgb8 c);

// One RGBA pixel composited over white (alpha in 0..255), rounded to
// nearest: how every stage that needs a colour treats transparency.
inline Rgb8 overWhite(const uint8_t* p) {
  if (p[3] == 255) return {p[0], p[1], p[2]};
  auto mix = [&](uint8_t c) { return uint8_t((int(c) * p[3] + 255 * (255 - p[3]) + 127) / 255); };
  return {mix(p[0]), mix(p[1]), mix(p[2])};
}

// rgb8ToLab(overWhite(px)) with the last colour and a direct-mapped cache
// of 65536 recent colours (a pure function memoised: the same floats; photos
// repeat colours, and a 12 MP photo otherwise spends ~0.5 s in cube roots).
class LabCache {
 public:
  LabCache() : keys_(kSize, kEmpty), values_(kSize) {}
  Lab operator()(const uint8_t* px) {
    const Rgb8 c = overWhite(px);
    const uint32_t key = uint32_t(c.r) << 16 | uint32_t(c.g) << 8 | c.b;
    if (key == lastKey_) return last_;
    const uint32_t slot = (key * 2654435761u) >> (32 - kBits);
    if (keys_[slot] != key) {
      keys_[slot] = key;
      values_[slot] = rgb8ToLab(c);
    }
    lastKey_ = key;
    return last_ = values_[slot];
  }

 private:
  static constexpr uint32_t kBits = 16, kSize = 1u << kBits, kEmpty = 0xffffffffu;
  std::vector<uint32_t> keys_;
  std::vector<Lab> values_;
  uint32_t lastKey_ = kEmpty;
  Lab last_{};
};

// Whole images. Alpha is composited over white before conversion.
// rgb8ToLab uses a 256-entry table for the transfer curve, so it is fast and
// gives identical floats natively and in wasm.
LabImage toLab(const ImageRGBA8& img);
void toLuv(const ImageRGBA8& img, std::vector<float>& luv3);  // 3 floats/pixel

// The papers' colour distance d(c1, c2) in [0, 1] (see above).
double labDistance(const Lab& a, const Lab& b);  // Delta E 76
double colourDistance(const Lab& a, const Lab& b);

}  // namespace wt
