// abstraction.h - image abstraction through overlapping region growth
// ("Image Abstraction through Overlapping Region Growth", Graphics Interface
// 2020), end to end, and as a segmenter: the pipeline that drives the stages
// of seeds.h, growth.h, ownership.h, lanes.h and styles.h.
//
// Pipeline, one function per paper section, each in its own header:
//   seeds.h        3.1  placeSeeds: the detail layer blur(L*) - L*, one seed
//                       per large enough component of each sign.
//   growth.h       3.2  growRegions: Algorithm 1 per seed, best-first on the
//                       8-connected grid with the h-hop halting rule.
//   ownership.h    3.3  Ownership (each pixel to its smallest region),
//                       flattenRegions (4-connected components), modal colours.
//   lanes.h        3.2+3.3  growOwnedRegions: growth and ownership in
//                       independent lanes (threads natively; growLane /
//                       mergeLanes for the page's lane workers), the same
//                       ownership map for any lane count.
//   styles.h       4    contours of the original regions simplified by RDP
//                       or smoothed by Fourier descriptors, drawn largest
//                       first; per-region black and white; k-means palette.
//   this header         abstractImage: all of the above driven by a ParamSet
//                       (registry group "regiongrowth"), with per-stage
//                       timings and optional progress (regions grown);
//                       segmentRegionGrowth: the flattened regions as a
//                       LabelImage, for `--method regiongrowth`.
//   session.h           AbstractSession: photo, parameters, reference
//                       palette, lanes, report and SVG for the CLI and wasm.
//
// Bad input: empty images, parameters out of range (sigma < 0, threshold
// outside [0, 100], minSize < 1, hops outside [1, 255], k <= 0, epsilon < 0,
// fewer than 1 Fourier coefficient, palette k <= 0, seeds outside the image)
// give InvalidArgument naming the parameter. A flat image yields no seeds and
// therefore one flattened region covering the whole image (documented, not an
// error). A palette reference image with fewer distinct colours than k gives
// a palette of exactly its distinct colours (PaletteResult::requestedK keeps
// what was asked). Everything is deterministic: integer and float arithmetic
// only (det:: maths for the Fourier twiddles), fixed tie-breaks, Pcg32 with a
// fixed seed for k-means++.
#pragma once

#include <functional>
#include <vector>

#include "wholetone/abstract/lanes.h"
#include "wholetone/abstract/ownership.h"
#include "wholetone/abstract/seeds.h"
#include "wholetone/abstract/styles.h"
#include "wholetone/core/image.h"
#include "wholetone/core/params.h"
#include "wholetone/core/status.h"

namespace wt {

struct StageTimings {
  // milliseconds; growth includes the streamed ownership (and contour tracing
  // for the rdp/fourier styles)
  double lab = 0, seeds = 0, growth = 0, flatten = 0, render = 0, style = 0, total = 0;
};

struct Abstraction {
  ImageRGBA8 image;  // the rendered style
  SeedPlacement seeds;
  OverlappingRegions regions;       // before flattening
  FlatRegions flat;                 // after flattening
  std::vector<RegionShape> shapes;  // rdp / fourier styles: the drawn shapes
  ImageRGBA8 background;            // rdp / fourier: the smoothed copy
  PaletteResult palette;            // palette style
  StageTimings timings;
  int64_t scratchBytes = 0;  // bytes of the big working buffers
};

// Reads every "regiongrowth" parameter (detail-sigma, detail-threshold,
// seed-min-size, hops, growth-k, rdp-epsilon, fourier-coefficients,
// background-sigma, style; palette-k through the palette given here).
// `style` overrides the registry's "style" when non-null. The palette style
// needs `palette` (from paletteFromImage); without it InvalidArgument.
// `progress` (optional) reports the growth stage as growOwnedRegions does.
Result<Abstraction> abstractImage(const ImageRGBA8& photo, const ParamSet& params,
                                  const AbstractStyle* style = nullptr,
                                  const PaletteResult* palette = nullptr,
                                  const GrowthProgress& progress = nullptr);

// abstractImage in two steps, for hosts that grow the lanes in separate
// workers (the web page): growAbstractionLane places the seeds and grows lane
// `lane` of `lanes` with the parameters' growth settings (growth-threads is
// not read: `lanes` says how the regions are dealt), for `style` (default:
// the parameters'; rdp and fourier grow every region in full and trace its
// contours as it completes); abstractImageFromLanes takes all lanes (grown
// from the same photo and parameters), merges them (mergeLanes) and renders
// as abstractImage does, with the same result. The rdp and fourier styles
// need lanes grown for one of them (InvalidArgument otherwise). The timings'
// growth field is the merge only.
Result<GrownLane> growAbstractionLane(const ImageRGBA8& photo, const ParamSet& params, int lane,
                                      int lanes, const GrowthProgress& progress = nullptr,
                                      const AbstractStyle* style = nullptr);
Result<Abstraction> abstractImageFromLanes(const ImageRGBA8& photo, const ParamSet& params,
                                           const AbstractStyle* style, const PaletteResult* palette,
                                           std::vector<GrownLane>& lanes);

// ---- Progressive abstraction (issue 16) ----------------------------------------
// The exact result of section 3 floods (growth.h "Cost"): the work is pixels x
// average overlap, and on photos most regions cover most of the image, so an
// exact run takes seconds to minutes. A preview stage is the same pipeline
// (3.1 seeds, 3.2 growth, 3.3 ownership and flattening, the section 4 style)
// with a growth budget B (growth.h: every region stops after its B cheapest
// pixels; a stopped region counts as larger than every complete one), so it
// costs at most seeds x B visits. A region that completes under B is exact,
// and so is the ownership of the pixels whose smallest region it is; only
// the pixels covered by stopped regions alone are guesses (the lowest id).
// Stage budgets (previewBudget): stage 1 kFirstPreviewVisits / seeds (a
// fixed amount of work, so the first picture comes as fast for big photos),
// stage 2 W*H/32, stage 3 W*H/8, each at least 4x the stage before (about 3 % and 12 % of the exact
// run's work), never above a user's own growth-budget. Chosen from measurements on the dev photos
// (README "Progressive abstraction": time and closeness to the exact picture per stage); we
// measured the paper's growth on an area-averaged copy at 1/4 and 1/2 of the sides as well, and it
// was further from the exact picture than a budget of the same cost. The last stage is the exact
// run, byte-identical to abstractImage. "preview-stages" (0..3) says how many previews come first.
constexpr int kMaxPreviewStages = 3;
constexpr int64_t kFirstPreviewVisits = 300000;

struct StagePicture {
  int stage = 0;       // 0-based
  int stages = 1;      // previews + 1 (the exact run)
  bool exact = true;   // the last stage: the exact abstraction
  int64_t budget = 0;  // the stage's growth budget (0: the exact run's own)
  int workWidth = 0, workHeight = 0;
  int seeds = 0;
  int64_t pixelsVisited = 0;
  double ms = 0, cpuMs = 0;           // the stage's own wall and process CPU time
  const ImageRGBA8* image = nullptr;  // valid during the callback only
};
using PictureCallback = std::function<void(const StagePicture&)>;

// The preview stages for the parameters ("preview-stages", 0..3).
int previewStageCount(const ParamSet& params);
// The growth budget of preview stage `stage` (0-based; see above).
int64_t previewBudget(const ParamSet& params, int stage, int width, int height, int seeds);
// Preview stage `stage` (0-based, < previewStageCount(params)) of the photo:
// the picture at the photo's size and the stage's record (image unset).
Result<ImageRGBA8> previewAbstraction(const ImageRGBA8& photo, const ParamSet& params,
                                      const AbstractStyle* style, const PaletteResult* palette,
                                      int stage, StagePicture* record = nullptr);

SeedParams seedParamsFrom(const ParamSet& params);
GrowthParams growthParamsFrom(const ParamSet& params);

// Segmenter entry point for segment(): seeds, growth, ownership, flattening.
Result<LabelImage> segmentRegionGrowth(const ImageRGBA8& photo, const ParamSet& params);
// The same labels from lanes grown elsewhere (growAbstractionLane on this
// photo with these parameters, any style but rdp/fourier; the page's lane
// workers): seeds placed again, the lanes merged (mergeLanes), flattened.
Result<LabelImage> segmentRegionGrowthFromLanes(const ImageRGBA8& photo, const ParamSet& params,
                                                std::vector<GrownLane>& lanes);

}  // namespace wt
