// cost.cpp - the segmentation time estimate of cost.h. The constants were
// measured with `wholetone segment web/samples/chelsea.png` (451x300) on the
// reference machine, CPU time, one core; see cost.h for the model.
#include "wholetone/segment/cost.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace wt {

namespace {

std::string labelOf(const char* name) {
  const ParamSpec* s = findParam(name);
  return s ? s->label : name;
}
std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

SegmentEstimate estimateSegmentation(const ParamSet& params, int width, int height) {
  SegmentEstimate e;
  if (width <= 0 || height <= 0) return e;
  const double n = double(width) * double(height);
  const std::string method = params.getChoice("method");
  const std::string size = number(width) + "x" + number(height) + " pixels";
  if (method == "meanshift") {
    const double hs = params.get("hs");
    const double window = (2 * hs + 1) * (2 * hs + 1);
    const std::string speed = params.getChoice("ms-speedup");
    const double perWindowPixel = speed == "none" ? 16e-9 : speed == "medium" ? 2e-9 : 0.45e-9;
    const double synergy = params.getBool("ms-synergy") ? 0.3e-6 : 0;
    e.seconds = n * (0.37e-6 + synergy + perWindowPixel * window);
    e.cause = labelOf("hs") + " " + number(hs) + " with " + labelOf("ms-speedup") + " " + speed +
              " at " + size;
  } else if (method == "quickshift") {
    const double sigma = params.get("qs-kernel-size");
    const double side = 2 * std::ceil(3 * sigma) + 1;
    e.seconds = n * (0.3e-6 + 1e-9 * side * side);
    e.cause = labelOf("qs-kernel-size") + " " + number(sigma) + " at " + size;
  } else if (method == "slic" || method == "slico") {
    e.seconds = n * (0.1e-6 + 15e-9 * params.get("slic-iterations"));
    e.cause =
        labelOf("slic-iterations") + " " + number(params.get("slic-iterations")) + " at " + size;
  } else if (method == "fh") {
    e.seconds = n * 0.15e-6;
    e.cause = size;
  } else {  // regiongrowth: the exact growth's visits per pixel grow with the photo
    const double exact = 118000 * std::pow(n / 135000, 0.58);
    const double budget = params.get("growth-budget");
    const double visits = budget > 0 ? std::min(budget, exact) : exact;
    e.seconds = n * 0.3e-9 * visits;
    e.cause = (budget > 0 ? labelOf("growth-budget") + " " + number(budget)
                          : labelOf("growth-budget") + " 0 (exact growth)") +
              " at " + size;
  }
  return e;
}

}  // namespace wt
