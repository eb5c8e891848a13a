// ownership.h - GI 2020 section 3.3 ("Image Abstraction through Overlapping Region Growth",
// Graphics Interface 2020): ownership (every pixel takes the id of its smallest region; a
// RegionSink fed while the regions grow), flattening (4-connected components of that id map; pixels
// no region reached form their own components) and the modal colour of each flattened region.
// Complexity: O(W*H + V) for V pixels visited by all regions; 16 bytes per
// pixel for the ownership map.
#pragma once

#include <cstdint>
#include <vector>

#include "wholetone/abstract/growth.h"
#include "wholetone/core/color.h"
#include "wholetone/core/image.h"
#include "wholetone/core/status.h"

namespace wt {

// owner[p] = the id of the smallest region containing p (ties: the lower id,
// i.e. the seed with the smaller residual), or -1 when no region reached p.
// Streaming: regions arrive in id order, a strictly smaller region takes the
// pixel, so this equals the minimum over all regions. A capped region counts
// as budget + 1 pixels. 16 bytes per pixel.
class Ownership : public RegionSink {
 public:
  Ownership(int width, int height);
  void onRegion(int id, const int32_t* members, size_t count, bool capped) override;
  const std::vector<int32_t>& owner() const { return owner_; }
  // The size of the largest region that owns a pixel so far (a capped region
  // counts as count + 1), or W*H + 1 while some pixel has no owner. Never
  // increases. Kept by a histogram of owner sizes: O(1) amortised.
  int64_t largestOwnerSize() const { return largest_; }
  // Takes every pixel that another map (owner ids, owner sizes; built from a
  // disjoint set of regions) owns with a smaller (size, id): the minimum of
  // the two, as if one map had seen both sets (see growOwnedRegions).
  // InvalidArgument if the sizes do not match this image.
  Status merge(const std::vector<int32_t>& owner, const std::vector<int64_t>& ownerSize);
  // Moves the two arrays out; the map is empty afterwards.
  void release(std::vector<int32_t>& owner, std::vector<int64_t>& ownerSize);

 private:
  std::vector<int32_t> owner_;
  std::vector<int64_t> ownerSize_;
  std::vector<int32_t> sizeCount_;  // pixels per owner size (W*H + 1: unowned)
  int64_t largest_ = 0;
};
std::vector<int32_t> assignOwnership(const RegionCollector& regions, int width, int height);

struct FlatRegions {
  LabelImage labels;                  // dense ids 0..N-1 in raster order, 4-connected
  std::vector<int32_t> sourceRegion;  // per flattened region: its owner, or -1 (unreached)
};

// Connected-component analysis (4-connectivity) of the owner map: fragments of
// one region separated by others get their own ids; unreached pixels form
// components of their own. A flat image (no seeds) gives one region.
FlatRegions flattenRegions(const std::vector<int32_t>& owner, int width, int height);

// ---- Modal colours ----------------------------------------------------------------

// Modal colour of each labelled region: histogram of the region's sRGB colours
// quantised to 4 bits per channel (16^3 = 4096 bins, bin = (r>>4, g>>4, b>>4));
// the mode is the fullest bin (ties: the bin that reached the winning count
// first in raster order), and the colour is the mean sRGB of the pixels in that
// bin (rounded), so quantisation picks the mode without posterising it.
// Labels < 0 are ignored. O(W*H).
std::vector<Rgb8> modalColours(const ImageRGBA8& photo, const std::vector<int32_t>& labels,
                               int numLabels);
// The same mode over an explicit pixel list (e.g. one region's members).
class ModalColour {
 public:
  ModalColour();
  Rgb8 of(const ImageRGBA8& photo, const int32_t* begin, const int32_t* end);

 private:
  std::vector<int32_t> count_;
  std::vector<int64_t> sum_;
  std::vector<int32_t> used_;
};
std::vector<Rgb8> meanColours(const ImageRGBA8& photo, const std::vector<int32_t>& labels,
                              int numLabels);

// Paints every flattened region with its colour (the regions partition the
// image, so the largest-first order of the paper only matters for the
// overlapping shapes of section 4).
ImageRGBA8 paintLabels(const LabelImage& labels, const std::vector<Rgb8>& colours);
ImageRGBA8 renderModal(const ImageRGBA8& photo, const FlatRegions& flat);

}  // namespace wt
