// edge_lines.h - lines along missed edges (Xu & Kaplan 2008, section 5:
// "When two segments are given the same binary assignment but have a
// colour difference beyond a user-selected threshold, we draw the boundary
// between them as an edge").
//
// For every adjacent pair (a, b) of the region graph with black[a] ==
// black[b] and d(c_a, c_b) > threshold, the pixel cracks between a and b
// are chained into lattice paths (closed loops, or open chains that end
// where a third region meets them) and smoothed with the tracer's own
// stages (trace.h fitLatticePath: optimal polygon, vertex adjustment,
// corners/Beziers, curve optimisation). A line is drawn in the colour
// opposite to its regions (white inside black, black inside white) so it is
// visible; svg.h writes them as strokes, raster.h draws them into rasters.
//
// Complexity: O(W*H) scan plus O(c log c) for the c selected cracks, then
// the tracer's cost per chain. Memory O(c) (no per-region images).
// Bad input: labels and graph of different sizes, a black vector of the
// wrong length, a label out of range: InvalidArgument.
#pragma once

#include <vector>

#include "wholetone/core/image.h"
#include "wholetone/core/status.h"
#include "wholetone/threshold/region_graph.h"
#include "wholetone/vector/svg.h"
#include "wholetone/vector/trace.h"

namespace wt {

struct EdgeChain {
  std::vector<IPoint> points;  // lattice points, unit steps
  bool closed = false;         // closed: the step back to points[0] is implied
  bool white = false;          // drawn white (the two regions are black)
  int a = 0, b = 0;            // the region pair (a < b)
};

// Crack chains of the selected pairs, in the graph's edge order.
Result<std::vector<EdgeChain>> findEdgeChains(const LabelImage& labels, const RegionGraph& g,
                                              const std::vector<uint8_t>& black, double threshold);

// Smooths each chain into a stroked outline (turd size is not applied).
std::vector<StrokedOutline> fitEdgeLines(const std::vector<EdgeChain>& chains,
                                         const TraceOptions& o);

}  // namespace wt
