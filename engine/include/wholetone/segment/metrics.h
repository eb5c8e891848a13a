// metrics.h - superpixel / oversegmentation quality metrics, defined exactly
// as in the development data's reference table (REFERENCE.md, beside the
// photos the tests read) so our figures compare number for number
// with the reference table (EDISON, OpenCV SLIC and Felzenszwalb).
//
// Boundary pixel: a pixel whose right or bottom 4-neighbour has a different
// label (pixels of the last column/row only look at the neighbour that
// exists).
// - boundaryRecall BR(r): fraction of ground-truth boundary pixels that lie
//   within Euclidean distance <= r of a segmentation boundary pixel (r = 2 by
//   default). 1 when the ground truth has no boundary pixel.
// - undersegmentationError (Neubert & Protzel 2012):
//   UE = (1/N) sum_S sum_{G : S∩G != ∅} min(|S∩G|, |S \ G|).
// - achievableSegmentationAccuracy (Liu et al. 2011):
//   ASA = (1/N) sum_S max_G |S∩G|.
// - explainedVariation (Moore et al. 2008): sum_S |S| |mu_S - mu|^2 /
//   sum_p |x_p - mu|^2 with x_p the pixel's sRGB triple (0..255, alpha
//   composited over white) and mu the image mean; 1 for a flat image.
// - compactness (Schick et al. 2012): CO = sum_S (|S|/N) * 4 pi A_S / P_S^2,
//   P_S = perimeter counted as 4-neighbour pixel edges between S and other
//   regions or the image border (so a lone pixel has P = 4, Q = pi/4).
// - numRegions: number of distinct ids.
// evaluateSegmentation averages BR, UE and ASA over all ground truths given.
//
// Complexity: BR O(N r^2); UE/ASA O(N + regions x GT regions) with a dense
// overlap table, O(N log N) (sorted pairs) when that table would be large;
// EV and CO O(N).
// Memory: O(N) scratch. Bad input: sizes that differ from the segmentation,
// labels outside 0..numRegions-1, empty images: InvalidArgument naming what
// does not match.
#pragma once

#include <vector>

#include "wholetone/core/image.h"
#include "wholetone/core/status.h"

namespace wt {

// Boundary map of integer labels (1 = boundary pixel), as defined above.
std::vector<uint8_t> boundaryMap(const int32_t* labels, int width, int height);

Result<double> boundaryRecall(const LabelImage& seg, const IntImage& gt, double r = 2.0);
Result<double> undersegmentationError(const LabelImage& seg, const IntImage& gt);
Result<double> achievableSegmentationAccuracy(const LabelImage& seg, const IntImage& gt);
Result<double> explainedVariation(const LabelImage& seg, const ImageRGBA8& photo);
Result<double> compactness(const LabelImage& seg);

struct SegmentationMetrics {
  int numRegions = 0;
  int numGroundTruths = 0;
  double boundaryRecall = 0;  // mean over ground truths (0 without any)
  double undersegmentationError = 0;
  double achievableSegmentationAccuracy = 0;
  double explainedVariation = 0;  // needs the photo; 0 when photo is null
  double compactness = 0;
};

Result<SegmentationMetrics> evaluateSegmentation(const LabelImage& seg, const ImageRGBA8* photo,
                                                 const std::vector<IntImage>& gts, double r = 2.0);

}  // namespace wt
