// morphology.cpp - graph OPEN / CLOSE (Xu & Kaplan 2008, section 5); see morphology.h.
#include "wholetone/threshold/morphology.h"

#include <cmath>
#include <string>

namespace wt {

namespace {

Status validate(const RegionGraph& g, const std::vector<uint8_t>& black,
                const std::vector<int8_t>& fixed, const MorphologyOptions& o) {
  const size_t n = size_t(g.numRegions);
  if (black.size() != n)
    return invalidArgument("morphology: " + std::to_string(black.size()) + " black flags for " +
                           std::to_string(n) + " regions");
  if (!fixed.empty() && fixed.size() != n)
    return invalidArgument("morphology: " + std::to_string(fixed.size()) + " fixed flags for " +
                           std::to_string(n) + " regions");
  for (size_t i = 0; i < fixed.size(); ++i)
    if (fixed[i] < -1 || fixed[i] > 1)
      return invalidArgument("morphology: fixed flag of region " + std::to_string(i) + " is " +
                             std::to_string(int(fixed[i])) + " (want -1, 0 or 1)");
  if (g.area.size() != n || g.adjOffset.size() != n + 1)
    return invalidArgument("morphology: region graph arrays do not match numRegions");
  if (o.open < 0) return invalidArgument("open must be >= 0");
  if (o.close < 0) return invalidArgument("close must be >= 0");
  if (!(o.areaThreshold >= 0) || !std::isfinite(o.areaThreshold))
    return invalidArgument("area-threshold must be a finite number >= 0");
  if (!(o.edgeThreshold >= 0) || !std::isfinite(o.edgeThreshold))
    return invalidArgument("edge-threshold must be a finite number >= 0");
  return Status::ok();
}

// One step: dilate when `toBlack`, else erode. A region flips only when a
// participating neighbour has the opposite target colour.
void step(const RegionGraph& g, const std::vector<uint8_t>& in, const std::vector<int8_t>& fixed,
          const MorphologyOptions& o, bool toBlack, std::vector<uint8_t>& out) {
  out = in;
  const uint8_t target = toBlack ? 1 : 0;
  for (int i = 0; i < g.numRegions; ++i) {
    if (!fixed.empty() && fixed[size_t(i)] >= 0) {
      out[size_t(i)] = uint8_t(fixed[size_t(i)]);
      continue;
    }
    if (in[size_t(i)] == target) continue;
    for (int k = g.adjOffset[size_t(i)]; k < g.adjOffset[size_t(i) + 1]; ++k) {
      int j = g.adjNeighbour[size_t(k)];
      const RegionEdge& e = g.edges[size_t(g.adjEdge[size_t(k)])];
      if (double(g.area[size_t(j)]) < o.areaThreshold || e.d > o.edgeThreshold) continue;
      if (in[size_t(j)] == target) {
        out[size_t(i)] = target;
        break;
      }
    }
  }
}

}  // namespace

MorphologyOptions morphologyOptionsFromParams(const ParamSet& params) {
  MorphologyOptions o;
  o.open = params.getInt("open");
  o.close = params.getInt("close");
  o.areaThreshold = params.get("area-threshold");
  o.edgeThreshold = params.get("edge-threshold");
  return o;
}

Result<std::vector<uint8_t>> erodeGraph(const RegionGraph& g, const std::vector<uint8_t>& black,
                                        const std::vector<int8_t>& fixed,
                                        const MorphologyOptions& o) {
  WT_RETURN_IF_ERROR(validate(g, black, fixed, o));
  std::vector<uint8_t> out;
  step(g, black, fixed, o, false, out);
  return out;
}

Result<std::vector<uint8_t>> dilateGraph(const RegionGraph& g, const std::vector<uint8_t>& black,
                                         const std::vector<int8_t>& fixed,
                                         const MorphologyOptions& o) {
  WT_RETURN_IF_ERROR(validate(g, black, fixed, o));
  std::vector<uint8_t> out;
  step(g, black, fixed, o, true, out);
  return out;
}

Result<std::vector<uint8_t>> applyGraphMorphology(const RegionGraph& g,
                                                  const std::vector<uint8_t>& black,
                                                  const std::vector<int8_t>& fixed,
                                                  const MorphologyOptions& o) {
  WT_RETURN_IF_ERROR(validate(g, black, fixed, o));
  std::vector<uint8_t> cur(black.size()), tmp;
  for (size_t i = 0; i < black.size(); ++i) cur[i] = black[i] ? 1 : 0;
  if (!fixed.empty())
    for (size_t i = 0; i < fixed.size(); ++i)
      if (fixed[i] >= 0) cur[i] = uint8_t(fixed[i]);
  // OPEN: erode^n dilate^n, clipped to the black set it started from.
  if (o.open > 0) {
    const std::vector<uint8_t> before = cur;
    for (int k = 0; k < o.open; ++k) step(g, cur, fixed, o, false, tmp), cur.swap(tmp);
    for (int k = 0; k < o.open; ++k) step(g, cur, fixed, o, true, tmp), cur.swap(tmp);
    for (size_t i = 0; i < cur.size(); ++i) cur[i] &= before[i];
  }
  // CLOSE: dilate^n erode^n, clipped to contain the black set it started from.
  if (o.close > 0) {
    const std::vector<uint8_t> before = cur;
    for (int k = 0; k < o.close; ++k) step(g, cur, fixed, o, true, tmp), cur.swap(tmp);
    for (int k = 0; k < o.close; ++k) step(g, cur, fixed, o, false, tmp), cur.swap(tmp);
    for (size_t i = 0; i < cur.size(); ++i) cur[i] |= before[i];
  }
  return cur;
}

}  // namespace wt
