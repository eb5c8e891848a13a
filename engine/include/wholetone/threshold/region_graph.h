// region_graph.h - the region adjacency graph (Xu & Kaplan 2008, section 2).
//
// Built from a dense label image and the photo: per region the area A_i
// (pixels), the mean colour c_i (CIELAB, and sRGB for display), the bounding
// box and the high-level feature id; per adjacent pair (a < b) the shared
// boundary length l_ab counted as 4-neighbour pixel adjacencies, and the
// colour distance d(c_a, c_b) of color.h. Adjacency is stored CSR so
// neighbours(i) is one contiguous span. Immutable after build.
//
// High-level features (section 2): an optional feature map (one integer per
// pixel, same size as the photo, e.g. a BSDS ground-truth PNG or painted
// strokes). When given, every region that crosses a feature boundary is split
// first ("we simply divide any segmentation regions that cross feature
// boundaries"), so each region lies in exactly one feature; edges record
// whether they join two different features (where C_alike applies p_ij).
// A negative value means "no feature" (unpainted pixels of a brush map):
// such pixels still split regions from painted ones, their regions get
// feature -1 (outside C_group) and numFeatures counts only values >= 0.
//
// Complexity: O(W*H + N + E) time and O(N + E) memory beyond the labels.
// Bad input: labels/photo/feature map of different sizes, ids out of range:
// InvalidArgument with a message saying what does not match.
#pragma once

#include <cstdint>
#include <vector>

#include "wholetone/core/color.h"
#include "wholetone/core/image.h"
#include "wholetone/core/status.h"

namespace wt {

struct BBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // inclusive-exclusive: [x0, x1) x [y0, y1)
};

struct RegionEdge {
  int a = 0, b = 0;             // a < b
  int64_t length = 0;           // l_ab: 4-neighbour pixel adjacencies
  double d = 0;                 // colourDistance(lab[a], lab[b]) in [0, 1]
  bool crossesFeature = false;  // feature[a] != feature[b]
};

struct RegionGraph {
  int width = 0, height = 0;
  int numRegions = 0;
  int numFeatures = 0;        // 0 without a feature map
  std::vector<int64_t> area;  // A_i
  std::vector<Lab> lab;       // c_i, mean CIELAB
  std::vector<Rgb8> rgb;      // mean sRGB, for display
  std::vector<BBox> bbox;
  std::vector<int> feature;       // dense feature id 0..numFeatures-1, or -1
  std::vector<RegionEdge> edges;  // sorted by (a, b)
  // CSR adjacency: the neighbours of i are adjNeighbour[adjOffset[i] ..
  // adjOffset[i+1]), with adjEdge giving the index into edges.
  std::vector<int> adjOffset;
  std::vector<int> adjNeighbour;
  std::vector<int> adjEdge;

  int degree(int i) const { return adjOffset[size_t(i) + 1] - adjOffset[size_t(i)]; }
  int64_t totalArea() const { return int64_t(width) * height; }
};

// Splits regions along feature boundaries (relabelling to dense, 4-connected
// ids); a no-op without features. `features` values are arbitrary integers
// (relabelled densely in order of first appearance).
Result<LabelImage> splitByFeatures(const LabelImage& labels, const IntImage& features);

// Builds the graph. `features` may be null. When non-null, `labels` must
// already be split (splitByFeatures) - every region inside one feature - or
// InvalidArgument is returned.
Result<RegionGraph> buildRegionGraph(const LabelImage& labels, const ImageRGBA8& photo,
                                     const IntImage* features = nullptr);

}  // namespace wt
