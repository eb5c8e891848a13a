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

SeedParams seedParamsFrom(const ParamSet& params);
GrowthParams growthParamsFrom(const ParamSet& params);

// Segmenter entry point for segment(): seeds, growth, ownership, flattening.
Result<LabelImage> segmentRegionGrowth(const ImageRGBA8& photo, const ParamSet& params);

}  // namespace wt
