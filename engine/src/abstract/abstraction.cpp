// abstraction.cpp - the GI 2020 region-growth pipeline driven by the
// parameter registry (group "regiongrowth"): sections 3.1 -> 3.2 -> 3.3 ->
// one style of section 4, with wall-clock timings per stage; and the
// segmenter entry point used by segment(). See abstract/abstraction.h.
#include "wholetone/abstract/abstraction.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "wholetone/core/sort.h"
#include "wholetone/core/stopwatch.h"
#include "wholetone/imgproc/blur.h"

namespace wt {

namespace {

// Gaussian-smoothed copy of the photo (alpha composited over white).
ImageRGBA8 smoothedCopy(const ImageRGBA8& photo, double sigma) {
  const size_t N = photo.size();
  std::vector<float> src(N * 3), dst(N * 3);
  for (size_t i = 0; i < N; ++i) {
    const uint8_t* p = &photo.pixels[4 * i];
    for (int c = 0; c < 3; ++c)
      src[3 * i + c] =
          p[3] == 255 ? p[c] : float((int(p[c]) * p[3] + 255 * (255 - p[3]) + 127) / 255);
  }
  gaussianBlur(src.data(), dst.data(), photo.width, photo.height, 3, sigma);
  ImageRGBA8 out;
  out.width = photo.width;
  out.height = photo.height;
  out.pixels.assign(N * 4, 255);
  for (size_t i = 0; i < N; ++i)
    for (int c = 0; c < 3; ++c) {
      float v = std::floor(dst[3 * i + c] + 0.5f);
      out.pixels[4 * i + c] = uint8_t(std::min(255.0f, std::max(0.0f, v)));
    }
  return out;
}

}  // namespace

Result<AbstractStyle> parseAbstractStyle(const std::string& name) {
  if (name == "modal") return AbstractStyle::Modal;
  if (name == "rdp") return AbstractStyle::Rdp;
  if (name == "fourier") return AbstractStyle::Fourier;
  if (name == "bw") return AbstractStyle::BlackWhite;
  if (name == "palette") return AbstractStyle::Palette;
  return invalidArgument("style must be one of modal|rdp|fourier|bw|palette, not '" + name + "'");
}

const char* abstractStyleName(AbstractStyle s) {
  switch (s) {
    case AbstractStyle::Modal: return "modal";
    case AbstractStyle::Rdp: return "rdp";
    case AbstractStyle::Fourier: return "fourier";
    case AbstractStyle::BlackWhite: return "bw";
    case AbstractStyle::Palette: return "palette";
  }
  return "?";
}

SeedParams seedParamsFrom(const ParamSet& params) {
  SeedParams p;
  p.sigma = params.get("detail-sigma");
  p.threshold = params.get("detail-threshold");
  p.minSize = params.getInt("seed-min-size");
  return p;
}

GrowthParams growthParamsFrom(const ParamSet& params) {
  GrowthParams g;
  g.hops = params.getInt("hops");
  g.k = params.get("growth-k");
  g.budget = int64_t(params.get("growth-budget"));
  const std::string mode = params.getChoice("growth-mode");
  g.mode = mode == "reference" ? GrowthMode::Reference
                               : (mode == "full" ? GrowthMode::Full : GrowthMode::Fast);
  return g;
}

namespace {

AbstractStyle styleFrom(const ParamSet& params, const AbstractStyle* styleOverride, Status* error) {
  if (styleOverride) return *styleOverride;
  auto s = parseAbstractStyle(params.getChoice("style"));
  if (!s) {
    *error = s.status();
    return AbstractStyle::Modal;
  }
  return s.value();
}

bool isShapesStyle(AbstractStyle s) {
  return s == AbstractStyle::Rdp || s == AbstractStyle::Fourier;
}

// abstractImage, with the growth either done here (lanes == nullptr) or
// handed in as lanes grown elsewhere (abstractImageFromLanes).
// `stageBudget` (optional): a preview stage's growth budget from the seed
// count (previewAbstraction), applied once the seeds are placed.
Result<Abstraction> abstractWith(const ImageRGBA8& photo, const ParamSet& params,
                                 const AbstractStyle* styleOverride, const PaletteResult* palette,
                                 const GrowthProgress& progress, std::vector<GrownLane>* grown,
                                 const std::function<int64_t(int)>* stageBudget = nullptr) {
  if (photo.width <= 0 || photo.height <= 0 || photo.pixels.size() != photo.size() * 4)
    return invalidArgument("abstract: image has no pixels");
  Status styleError = Status::ok();
  const AbstractStyle style = styleFrom(params, styleOverride, &styleError);
  WT_RETURN_IF_ERROR(styleError);
  if (style == AbstractStyle::Palette && (!palette || palette->colours.empty()))
    return invalidArgument("the palette style needs a reference image (--palette-from REF)");
  const bool shapesStyle = isShapesStyle(style);
  if (grown && shapesStyle)
    for (const GrownLane& g : *grown)
      if (!g.traced)
        return invalidArgument(
            "the rdp and fourier styles need lanes grown for one of them (with their contours)");

  Abstraction a;
  Stopwatch all, t;
  LabImage lab = toLab(photo);
  a.timings.lab = t.ms();

  // 3.1 Seed placement.
  t.restart();
  auto seeds = placeSeeds(lab, seedParamsFrom(params));
  if (!seeds) return seeds.status();
  a.seeds = seeds.take();
  a.timings.seeds = t.ms();

  // 3.2 Growth, with 3.3 ownership (and, for the shape styles, the section 4
  // contour tracing) streamed region by region.
  t.restart();
  Ownership ownership(photo.width, photo.height);
  // One contour tracer per lane (growOwnedRegions); their shapes are merged
  // back into region id order below.
  std::vector<std::unique_ptr<ShapeTracer>> tracers;
  const int lanes = params.getInt("growth-threads");
  LaneSinkFactory laneSink = nullptr;
  if (shapesStyle && !grown) {  // lanes grown elsewhere bring their shapes
    for (int l = 0; l < lanes; ++l) tracers.push_back(std::make_unique<ShapeTracer>(photo));
    laneSink = [&](int l) -> RegionSink* { return tracers[size_t(l)].get(); };
  }
  // The shape styles draw every original region, so they need every region
  // in full; the others only need the ownership map, and regions that
  // provably own no pixel may stop early (exact, see growRegions).
  GrowthParams gp = growthParamsFrom(params);
  if (stageBudget) gp.budget = (*stageBudget)(int(a.seeds.seeds.size()));
  if (shapesStyle && gp.mode == GrowthMode::Fast) gp.mode = GrowthMode::Full;
  auto regions =
      grown ? mergeLanes(a.seeds.seeds, photo.width, photo.height, *grown, ownership)
            : growOwnedRegions(lab, a.seeds.seeds, gp, lanes, ownership, laneSink, progress);
  if (!regions) return regions.status();
  a.regions = regions.take();
  std::vector<RegionShape> shapes;
  for (auto& tr : tracers) {
    shapes.insert(shapes.end(), std::make_move_iterator(tr->shapes.begin()),
                  std::make_move_iterator(tr->shapes.end()));
    tr.reset();
  }
  if (grown && shapesStyle)
    for (GrownLane& g : *grown) {
      shapes.insert(shapes.end(), std::make_move_iterator(g.shapes.begin()),
                    std::make_move_iterator(g.shapes.end()));
      g.shapes = {};
    }
  // Each lane's shapes are in id order; a stable sort by region restores the
  // one-lane order (a region's own shapes keep their order).
  stableSort(shapes.begin(), shapes.end(),
             [](const RegionShape& x, const RegionShape& y) { return x.region < y.region; });
  a.timings.growth = t.ms();

  // 3.3 Flattening.
  t.restart();
  const std::vector<int32_t>& owner = ownership.owner();
  a.flat = flattenRegions(owner, photo.width, photo.height);
  a.timings.flatten = t.ms();

  const size_t N = photo.size();
  // Growth: a 16-byte colour + stamp record per (padded) pixel, plus the
  // frontier slot pool (small), per lane; ownership 16 bytes (one map per
  // lane plus the merged one when there are lanes), contour tracing 12 per
  // lane, flattening 4 + 4.
  const int64_t Np = int64_t(photo.width + 2) * int64_t(photo.height + 2);
  const int64_t used = std::max<int64_t>(
      1, std::min<int64_t>(lanes, int64_t(std::max<size_t>(a.seeds.seeds.size(), 1))));
  a.scratchBytes =
      used * (gp.mode == GrowthMode::Reference ? int64_t(N) * (32 + 4 * (gp.hops - 1)) : Np * 16) +
      (used > 1 ? used + 1 : 1) * int64_t(N) * 16 + int64_t(N) * 8 +
      (shapesStyle ? used * int64_t(N) * 12 : 0);

  // 3.3 Rendering / section 4 styles.
  switch (style) {
    case AbstractStyle::Modal:
      t.restart();
      a.image = renderModal(photo, a.flat);
      a.timings.render = t.ms();
      break;
    case AbstractStyle::BlackWhite:
      t.restart();
      a.image = renderBlackWhite(photo, a.flat, params.get("bw-level"));
      a.timings.render = t.ms();
      break;
    case AbstractStyle::Palette:
      t.restart();
      a.palette = *palette;
      a.image = renderPalette(photo, a.flat, palette->colours);
      a.timings.render = t.ms();
      break;
    case AbstractStyle::Rdp:
    case AbstractStyle::Fourier: {
      t.restart();
      // Colour of each original region: the mode of its visible (owned)
      // pixels; regions hidden entirely keep the mode of their own pixels.
      std::vector<Rgb8> visible = modalColours(photo, owner, a.regions.numRegions());
      std::vector<uint8_t> seen(size_t(a.regions.numRegions()), 0);
      for (int32_t o : owner)
        if (o >= 0) seen[size_t(o)] = 1;
      a.shapes = std::move(shapes);
      for (auto& s : a.shapes)
        if (seen[size_t(s.region)]) s.colour = visible[size_t(s.region)];
      if (style == AbstractStyle::Rdp)
        simplifyShapesRdp(a.shapes, params.get("rdp-epsilon"));
      else
        smoothShapesFourier(a.shapes, params.getInt("fourier-coefficients"));
      a.timings.style = t.ms();
      t.restart();
      a.background = smoothedCopy(photo, params.get("background-sigma"));
      a.image = renderShapes(a.background, a.shapes);
      a.timings.render = t.ms();
      break;
    }
  }
  a.timings.total = all.ms();
  return a;
}

}  // namespace

Result<Abstraction> abstractImage(const ImageRGBA8& photo, const ParamSet& params,
                                  const AbstractStyle* style, const PaletteResult* palette,
                                  const GrowthProgress& progress) {
  return abstractWith(photo, params, style, palette, progress, nullptr);
}

int previewStageCount(const ParamSet& params) {
  return std::max(0, std::min(kMaxPreviewStages, params.getInt("preview-stages")));
}

int64_t previewBudget(const ParamSet& params, int stage, int width, int height, int seeds) {
  // Stage 1 aims at a fixed amount of work (kFirstPreviewVisits pixels
  // visited over all regions, a few tens of ms natively), so the first picture
  // comes as fast at 1024x680 as at 481x321; the next stages at 1/32 and
  // 1/8 of the pixels per region, i.e. about 3 % and 12 % of the work of the
  // exact run, which on photos grows most regions over most of the image.
  const int64_t N = int64_t(width) * int64_t(height);
  const int64_t first = std::max<int64_t>(64, kFirstPreviewVisits / std::max(1, seeds));
  int64_t b = first;
  // Each stage at least 4x the one before (few seeds give a large first budget).
  if (stage >= 1) b = std::max(4 * b, N / 32);
  if (stage >= 2) b = std::max(4 * b, N / 8);
  const int64_t user = int64_t(params.get("growth-budget"));
  return user > 0 ? std::min(b, user) : b;
}

Result<ImageRGBA8> previewAbstraction(const ImageRGBA8& photo, const ParamSet& params,
                                      const AbstractStyle* styleOverride,
                                      const PaletteResult* palette, int stage,
                                      StagePicture* record) {
  if (photo.width <= 0 || photo.height <= 0 || photo.pixels.size() != photo.size() * 4)
    return invalidArgument("abstract: image has no pixels");
  const int n = previewStageCount(params);
  if (stage < 0 || stage >= n)
    return invalidArgument("preview stage " + std::to_string(stage + 1) + " is not in [1, " +
                           std::to_string(n) + "] (preview-stages " + std::to_string(n) + ")");
  Stopwatch wall;
  CpuStopwatch cpu;
  // The seeds decide the stage's budget (the run places them once).
  int64_t budget = 0;
  const std::function<int64_t(int)> budgetOf = [&](int seeds) {
    budget = previewBudget(params, stage, photo.width, photo.height, seeds);
    return budget;
  };
  auto a = abstractWith(photo, params, styleOverride, palette, nullptr, nullptr, &budgetOf);
  if (!a) return a.status();
  if (record) {
    record->stage = stage;
    record->stages = n + 1;
    record->exact = false;
    record->budget = budget;
    record->workWidth = photo.width;
    record->workHeight = photo.height;
    record->seeds = int(a.value().seeds.seeds.size());
    record->pixelsVisited = a.value().regions.visited;
    record->ms = wall.ms();
    record->cpuMs = cpu.ms();
  }
  return std::move(a.value().image);
}

Result<GrownLane> growAbstractionLane(const ImageRGBA8& photo, const ParamSet& params, int lane,
                                      int lanes, const GrowthProgress& progress,
                                      const AbstractStyle* styleOverride) {
  if (photo.width <= 0 || photo.height <= 0 || photo.pixels.size() != photo.size() * 4)
    return invalidArgument("abstract: image has no pixels");
  Status styleError = Status::ok();
  const bool traced = isShapesStyle(styleFrom(params, styleOverride, &styleError));
  WT_RETURN_IF_ERROR(styleError);
  LabImage lab = toLab(photo);
  auto seeds = placeSeeds(lab, seedParamsFrom(params));
  if (!seeds) return seeds.status();
  // As abstractImage: the shape styles grow every region in full and trace it.
  GrowthParams gp = growthParamsFrom(params);
  std::unique_ptr<ShapeTracer> tracer;
  if (traced) {
    if (gp.mode == GrowthMode::Fast) gp.mode = GrowthMode::Full;
    tracer = std::make_unique<ShapeTracer>(photo);
  }
  auto g = growLane(lab, seeds.value().seeds, gp, lane, lanes, progress, tracer.get());
  if (!g) return g.status();
  GrownLane out = g.take();
  out.traced = traced;
  if (tracer) out.shapes = std::move(tracer->shapes);
  return out;
}

Result<Abstraction> abstractImageFromLanes(const ImageRGBA8& photo, const ParamSet& params,
                                           const AbstractStyle* style, const PaletteResult* palette,
                                           std::vector<GrownLane>& lanes) {
  return abstractWith(photo, params, style, palette, nullptr, &lanes);
}

namespace {

// The regiongrowth segmenter's pipeline: seeds, ownership by `own` (grown
// here, or merged from lanes grown elsewhere), flattening into labels.
template <typename Own>
Result<LabelImage> regionGrowthLabels(const ImageRGBA8& photo, const ParamSet& params, Own fill) {
  if (photo.width <= 0 || photo.height <= 0 || photo.pixels.size() != photo.size() * 4)
    return invalidArgument("regiongrowth: image has no pixels");
  LabImage lab = toLab(photo);
  auto seeds = placeSeeds(lab, seedParamsFrom(params));
  if (!seeds) return seeds.status();
  Ownership own(photo.width, photo.height);
  WT_RETURN_IF_ERROR(fill(lab, seeds.value().seeds, own));
  FlatRegions flat = flattenRegions(own.owner(), photo.width, photo.height);
  return std::move(flat.labels);
}

}  // namespace

Result<LabelImage> segmentRegionGrowth(const ImageRGBA8& photo, const ParamSet& params) {
  return regionGrowthLabels(photo, params,
                            [&](const LabImage& lab, const auto& seeds, Ownership& own) {
                              return growOwnedRegions(lab, seeds, growthParamsFrom(params),
                                                      params.getInt("growth-threads"), own)
                                  .status();
                            });
}

Result<LabelImage> segmentRegionGrowthFromLanes(const ImageRGBA8& photo, const ParamSet& params,
                                                std::vector<GrownLane>& lanes) {
  return regionGrowthLabels(photo, params, [&](const LabImage&, const auto& seeds, Ownership& own) {
    return mergeLanes(seeds, photo.width, photo.height, lanes, own).status();
  });
}

}  // namespace wt
