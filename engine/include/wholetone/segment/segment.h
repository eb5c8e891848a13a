// segment.h - the oversegmentation suite and its common contract.
//
// Every segmenter takes the photo and the parameter set (registry groups
// "segment" plus its own group) and returns a LabelImage with dense ids
// 0..N-1 in which every region is 4-connected (relabelConnected enforces
// it), deterministically for given parameters. segment() dispatches on the
// "method" parameter: meanshift | fh | slic | slico | quickshift |
// regiongrowth (the last from abstract/abstraction.h).
//
// Bad input: parameters out of range are already refused by the registry;
// images of 0 pixels give InvalidArgument. Flat images give one region.
#pragma once

#include <functional>
#include <string>

#include "wholetone/core/image.h"
#include "wholetone/core/params.h"
#include "wholetone/core/status.h"

namespace wt {

struct SegmentStats {
  double milliseconds = 0;  // wall time of the segmenter itself
};

// How far a segmentation is, done in [0, 1], called from inside segment()
// (the studio shows it for long ones; segment/cost.h says which are long).
// Mean shift's filtering and QuickShift's two passes report about every
// 1/256 of their pixels; the fast segmenters report only the end. Calls
// never change the result.
using SegmentProgress = std::function<void(double done)>;

Result<LabelImage> segment(const ImageRGBA8& photo, const ParamSet& params,
                           SegmentStats* stats = nullptr, const SegmentProgress& progress = {});

// Mean shift segmentation, EDISON-style (Comaniciu & Meer 2002, sections 4-5;
// engine/src/segment/meanshift.cpp). Joint spatial-range mean-shift filtering
// in L*u*v* with uniform kernels (spatial disc of radius hs pixels times range
// ball of radius hr), mode fusion of adjacent regions whose modes are closer
// than hr/2 (EDISON's transitive closure), then regions under min-region
// pixels merged into their closest neighbour in colour. Parameters: hs, hr,
// min-region, ms-speedup (none = exact filtering of every pixel; medium and
// high = EDISON's basin-of-attraction speed-ups), ms-colour (edison = EDISON's
// L*u*v* of the un-linearised sRGB code values, the scale hr 6.5 was tuned
// for; cieluv = color.h toLuv), ms-synergy (EDISON's synergistic
// segmentation: the edge weight map of edges.h weighs the filtering and
// blocks fusion across borders whose mean weight reaches ms-edge-threshold;
// ms-edge-mixture, ms-edge-radius; off by default).
// Complexity: O(W*H * iterations * hs^2) for filtering (iterations <= 100,
// typically < 10), O(W*H) per fusion/pruning pass. Memory: about 60 bytes per
// pixel. Bad input: hs <= 0 or hr <= 0, or an empty image: InvalidArgument;
// a flat image or one smaller than min-region gives one region.
Result<LabelImage> segmentMeanShift(const ImageRGBA8& photo, const ParamSet& params);

// QuickShift (Vedaldi & Soatto 2008, section 3; engine/src/segment/quickshift.cpp).
// Features (x, y, ratio*L, ratio*a, ratio*b) in CIELAB; a Parzen density with
// a Gaussian kernel of width qs-kernel-size over a (2*ceil(3 sigma)+1)^2
// window; every pixel links to its nearest neighbour (joint distance) of
// higher density within that window; links longer than qs-max-dist are cut
// and the trees of the resulting forest are the regions (then split into
// 4-connected pieces). Ties in density are broken by pixel index, so the
// result is deterministic. Complexity: O(W*H*(6 sigma+1)^2). Memory: about 40
// bytes per pixel. Bad input: an empty image: InvalidArgument.
Result<LabelImage> segmentQuickShift(const ImageRGBA8& photo, const ParamSet& params);

// segment() with the segmenter's raw result computed elsewhere (the
// regiongrowth labels grown in the page's lane workers, Session::
// segmentFromLanes): the same flat-image rule, 4-connected relabelling and
// region limit, so it equals segment() when `raw` is what the chosen
// segmenter returns for this photo and these parameters.
Result<LabelImage> segmentGiven(const ImageRGBA8& photo, const ParamSet& params, LabelImage raw);

// The region limit (parameter "max-regions", default 1,000,000; README
// "Limits"): TooLarge "WHAT has N regions, above the limit of M
// (--max-regions); ..." when numRegions exceeds it. segment() applies it to
// its result; callers that split further (features, --labels) apply it again.
// A limit is needed because the region graph and the annealer take about 150
// bytes per region and one region per pixel is possible (fh with k = 0,
// quickshift with a tiny kernel, slic with region size 2).
Status checkRegionLimit(int64_t numRegions, const ParamSet& params, const std::string& what);

// Relabels so that every 4-connected component of equal ids gets its own id,
// numbered densely 0..N-1 in raster order of first pixel.
void relabelConnected(LabelImage& labels);

}  // namespace wt
