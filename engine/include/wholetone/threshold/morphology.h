// morphology.h - OPEN and CLOSE on the region adjacency graph (Xu & Kaplan
// 2008, section 5: "the standard OPEN and CLOSE morphological operators,
// adapted here from the pixel grid to our region adjacency graph").
//
// The black set is a per-region flag. Erosion makes a black region white
// when any of its participating neighbours is white; dilation makes a white
// region black when any participating neighbour is black. A neighbour j of
// i participates when its area A_j >= the area threshold and the colour
// distance d(c_i, c_j) <= the edge threshold (the paper's two controls:
// small segments have no influence, strong image edges are preserved). A
// region without participating neighbours keeps its colour. OPEN with N
// iterations is N erosions then N dilations; CLOSE is N dilations then N
// erosions; both are applied as OPEN first, then CLOSE. Because the
// participation test is not symmetric (it looks at the neighbour's area),
// the results are clipped as on the pixel grid: OPEN only ever turns black
// regions white, CLOSE only white regions black. Fixed regions (fixed[i] 0
// = white, 1 = black) take their fixed colour and never change, but still
// act on their neighbours; -1 means free.
//
// Complexity: O((open + close) * (N + E)) time, O(N) memory.
// Bad input: black/fixed vectors of the wrong length, fixed values other
// than -1/0/1, negative iterations or thresholds: InvalidArgument.
#pragma once

#include <cstdint>
#include <vector>

#include "wholetone/core/params.h"
#include "wholetone/core/status.h"
#include "wholetone/threshold/region_graph.h"

namespace wt {

struct MorphologyOptions {
  int open = 0;              // OPEN iterations
  int close = 0;             // CLOSE iterations
  double areaThreshold = 0;  // pixels
  double edgeThreshold = 1;  // colour distance in [0, 1]
};

// Reads open, close, area-threshold, edge-threshold (group "post").
MorphologyOptions morphologyOptionsFromParams(const ParamSet& params);

// One erosion or dilation step (black: 1 per region).
Result<std::vector<uint8_t>> erodeGraph(const RegionGraph& g, const std::vector<uint8_t>& black,
                                        const std::vector<int8_t>& fixed,
                                        const MorphologyOptions& o);
Result<std::vector<uint8_t>> dilateGraph(const RegionGraph& g, const std::vector<uint8_t>& black,
                                         const std::vector<int8_t>& fixed,
                                         const MorphologyOptions& o);

// OPEN (o.open iterations) then CLOSE (o.close iterations). `fixed` may be
// empty (no fixed regions).
Result<std::vector<uint8_t>> applyGraphMorphology(const RegionGraph& g,
                                                  const std::vector<uint8_t>& black,
                                                  const std::vector<int8_t>& fixed,
                                                  const MorphologyOptions& o);

}  // namespace wt
