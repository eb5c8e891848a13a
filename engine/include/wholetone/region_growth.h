// region_growth.h - image abstraction through overlapping region growth
// ("Image Abstraction through Overlapping Region Growth", Graphics Interface
// 2020; ../shared/papers/overlapping-region-growth-gi2020.txt), end to end,
// and as a segmenter.
//
// Pipeline, one function per paper section:
//   placeSeeds        3.1  detail layer = blur(L*) - L*, split by sign and
//                          thresholded; 8-connected components of each sign;
//                          components under minSize pixels dropped; one seed
//                          per component at its median pixel; seeds ordered
//                          by |residual| ascending (region id = seed index).
//   growRegions       3.2  Algorithm 1 per seed: best-first (Dijkstra) on the
//                          8-connected pixel grid, edge weight into p =
//                          |Lab(p) - Lab(seed)|^2, with the h-hop halting rule
//                          (see GrowthParams). Regions overlap.
//   Ownership         3.3  every pixel takes the id of its smallest region
//                          (a RegionSink fed while the regions grow).
//   flattenRegions    3.3  4-connected components of that id map (pixels no
//                          region reached form their own components).
//   renderModal       3.3  each flattened region painted with the mode of its
//                          colour histogram (quantisation: see modalColours).
//   section 4 styles       traceRegionContours + simplifyRdp / smoothFourier
//                          of the ORIGINAL (unflattened) regions, drawn largest
//                          first over a Gaussian-smoothed copy (renderShapes,
//                          shapesToSvg); renderBlackWhite (each flattened
//                          region thresholded on its own); paletteFromImage
//                          (k-means) + renderPalette (nearest palette colour
//                          to each region's average colour).
//   growOwnedRegions  3.2+3.3 growth and ownership in independent lanes
//                          (threads natively; growLane / mergeLanes for hosts
//                          that grow lanes elsewhere, such as the page's lane
//                          workers): the same ownership map for any lane count.
//   abstractImage          all of the above driven by a ParamSet (registry
//                          group "regiongrowth"), with per-stage timings and
//                          optional progress (regions grown).
//   segmentRegionGrowth    the flattened regions as a LabelImage (dense ids,
//                          4-connected), for `--method regiongrowth`.
//
// Complexity: seeds O(W*H*sigma); growth O(V log V) where V = total pixels
// visited by all regions = W*H * average overlap (each visited pixel is
// popped once and its 8 neighbours examined once; the h-hop window is a copy
// of h-1 ancestor costs per pushed pixel); ownership/flattening/modal colours
// O(W*H + V). On photos V is large: most regions flood most of the image
// (e.g. 181 M visits for 1,237 seeds at 481x321), and the paper's rule is
// followed exactly, so that is the cost. The default growth mode stops every
// region that provably owns no pixel as soon as that is certain (exact, see
// GrowthParams); on photos it saves a fraction of V (the few tens of regions
// that own pixels include some of 60-90% of the image, and every other
// region must be grown past that size to know it owns nothing). The opt-in
// growth budget (an approximation) bounds V by seeds * budget.
// Contours are O(perimeter) per region, the raster fill O(crossings).
// Memory: growth keeps a 16-byte colour + stamp record per pixel of a grid
// padded by one pixel (stamps instead of clearing), a pool of frontier
// slots (h-1 ancestor costs each) as large as the largest frontier, the heap
// and one member list as long as the largest region; ownership 16 bytes per
// pixel. Regions are handed to RegionSinks (ownership, contour tracing) as
// they complete, so nothing grows with the total overlap. No per-region
// full-image arrays anywhere. (GrowthMode::Reference, the check, uses a
// 32-byte record plus h-1 floats per pixel.)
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

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "wholetone/color.h"
#include "wholetone/image.h"
#include "wholetone/json.h"
#include "wholetone/params.h"
#include "wholetone/status.h"

namespace wt {

// ---- 3.1 Seed placement ------------------------------------------------------

struct SeedParams {
  double sigma = 2.0;      // Gaussian sigma of the smoothed copy (pixels)
  double threshold = 3.0;  // |blur(L*) - L*| above this is "high" (L* units)
  int minSize = 10;        // components smaller than this are dropped (paper: 10)
};

struct Seed {
  int x = 0, y = 0;
  float residual = 0;     // |detail| at the seed pixel (ordering key)
  int sign = 0;           // +1: blur > original (darker detail), -1: brighter
  int componentSize = 0;  // pixels in the detail component that made the seed
};

struct SeedPlacement {
  std::vector<Seed> seeds;  // ordered by residual ascending, ties by raster index
  int positiveComponents = 0, negativeComponents = 0;  // before the size filter
  int droppedComponents = 0;                           // smaller than minSize
};

// Seeds from the detail layer of the L* channel. The seed is the component's
// median pixel: the coordinate-wise median (lower median) when that pixel
// belongs to the component, else the component pixel nearest to it (squared
// Euclidean distance, ties by raster order) - so a seed always lies on its
// residual (the median of a ring-shaped component is its empty middle).
// `detail` (optional) receives blur - original, W*H floats.
Result<SeedPlacement> placeSeeds(const LabImage& lab, const SeedParams& params,
                                 std::vector<float>* detail = nullptr);

// ---- 3.2 Growth mechanism (Algorithm 1) -----------------------------------------

// Halting rule, exactly as section 3.2 / Algorithm 1: the first time a node
// is reached h hops from the seed, its accumulated cost becomes the region's
// baseline T. From then on a newly reached node v is pushed (added later) only
// if W_h < T * k, where W_h = cost(v) - cost(A) is the total weight of the most
// recent h edges of v's path (A = the node h hops back along that path, or the
// seed while the path is shorter). Before T exists every node is pushed. A node
// that fails the test keeps its cost and is never reconsidered (Algorithm 1
// only re-tests a node whose cost decreases, and with node weights and
// best-first order a node's first cost is already minimal).
// Note: the paper's prose says "its most recent h edges" and its pseudo-code
// "the h'th ancestor of u" (u = v's parent, which would be h+1 edges); we
// follow the prose (and the issue).
// T = 0 (the first h hops were exactly the seed colour, as in flat synthetic
// areas or clipped highlights): W < 0 * k can never hold, which would freeze
// the region at whatever had already been queued. We read "any increase beyond
// a factor of k of the baseline halts growth" literally for a zero baseline:
// paths that stay at zero cost (W_h = 0, no increase) continue, any positive
// W_h halts. A flat area is therefore flooded exactly up to its first colour
// change.
//
// Cost: on photos most regions flood most of the image (the rule halts only
// where colours differ from the seed's about sqrt(k) = 10 times more than
// around the seed), so the work is W*H * average overlap, typically several
// hundred to a few thousand region-pixels per image pixel.
//
// Exact early stop of hidden regions (GrowthMode::Fast with `hideAgainst`):
// region r may stop once it has popped c pixels with c >= M, where M is the
// largest owner size over all pixels of the regions before r (W*H + 1 while a
// pixel has no owner; Ownership::largestOwnerSize). Its final size is then
// > c >= M >= the size of every pixel's current owner, so it owns no pixel
// now, and owner sizes only decrease, so never. The ownership map, and so
// everything computed from it (flattening, modal/bw/palette styles, the
// segmenter), is identical to full growth. What is lost is that region's
// full member list and size: it is reported as hidden, its size is the
// lower bound c, and sinks see it with capped = true (count + 1 <= its size).
// Styles that draw every original region (rdp, fourier) must not use it.
// On photos the owners are few (tens) but large (the largest owner is often
// 60-90% of the image), so this saves a fraction, not an order of magnitude.
//
// `budget` > 0 is an opt-in approximation that is NOT in the paper: a region
// stops after `budget` pixels (its cheapest ones) and is marked capped;
// ownership then treats a capped region as larger than every complete region
// (it is: > budget), and capped regions among themselves by id. budget = 0
// (default) is the paper.
enum class GrowthMode {
  Fast,       // fast kernel; hidden regions stop early when growRegions gets hideAgainst
  Full,       // fast kernel, every region grown to completion (exact sizes)
  Reference,  // the straightforward implementation (check mode), full growth
};
struct GrowthParams {
  int hops = 10;       // h (paper: 10), 1..255
  double k = 100.0;    // termination factor (paper: 100), > 0
  int64_t budget = 0;  // 0: unlimited (paper); else max pixels per region
  GrowthMode mode = GrowthMode::Fast;
};

// Receives every region as soon as it has been grown, in id order. The member
// list (pixel indices y*W+x in the order they were added) is only valid during
// the call: storing all members of all regions would cost 4 bytes per visited
// pixel, and on photos regions overlap hundreds of times.
class RegionSink {
 public:
  virtual ~RegionSink() = default;
  // capped: growth stopped at GrowthParams::budget members (the region is
  // larger than `count`; see GrowthParams).
  virtual void onRegion(int id, const int32_t* members, size_t count, bool capped) = 0;
};

// Summary of the overlapping regions: region i grew from seeds[i].
struct OverlappingRegions {
  int width = 0, height = 0;
  std::vector<Seed> seeds;
  std::vector<int64_t> sizes;   // |R_i|
  std::vector<float> baseline;  // T per region (-1 when no node reached h hops)
  std::vector<uint8_t> capped;  // 1 when the budget stopped the region
  std::vector<uint8_t> hidden;  // 1 when stopped early: provably owns no pixel
  int numCapped = 0;
  int numHidden = 0;    // sizes[i] of a hidden region is a lower bound
  int64_t visited = 0;  // sum of region sizes: every pixel popped by every region
  int64_t touched = 0;  // visited + rejected frontier nodes
  int numRegions() const { return int(seeds.size()); }
  int64_t size(int i) const { return sizes[size_t(i)]; }
};

class Ownership;
// Algorithm 1 for every seed in order; `sink` (optional) sees each region.
// `hideAgainst` (optional; GrowthMode::Fast only, ignored otherwise) must be
// an Ownership that `sink` feeds: regions that provably own no pixel stop
// early (see above). Without it every region is grown to completion.
Result<OverlappingRegions> growRegions(const LabImage& lab, const std::vector<Seed>& seeds,
                                       const GrowthParams& params, RegionSink* sink = nullptr,
                                       const Ownership* hideAgainst = nullptr);

// Keeps every member list (CSR). For tests and small images only.
class RegionCollector : public RegionSink {
 public:
  std::vector<int64_t> offset{0};
  std::vector<int32_t> pixels;
  std::vector<uint8_t> capped;
  void onRegion(int, const int32_t* m, size_t n, bool cap) override {
    pixels.insert(pixels.end(), m, m + n);
    offset.push_back(int64_t(pixels.size()));
    capped.push_back(cap ? 1 : 0);
  }
  int numRegions() const { return int(offset.size()) - 1; }
  const int32_t* begin(int i) const { return pixels.data() + offset[size_t(i)]; }
  const int32_t* end(int i) const { return pixels.data() + offset[size_t(i) + 1]; }
  int64_t size(int i) const { return offset[size_t(i) + 1] - offset[size_t(i)]; }
};

// Forwards each region to several sinks.
class SinkList : public RegionSink {
 public:
  explicit SinkList(std::vector<RegionSink*> sinks) : sinks_(std::move(sinks)) {}
  void onRegion(int id, const int32_t* m, size_t n, bool capped) override {
    for (RegionSink* s : sinks_) s->onRegion(id, m, n, capped);
  }

 private:
  std::vector<RegionSink*> sinks_;
};

// ---- 3.3 Ownership and flattening ---------------------------------------------------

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

// ---- 3.2 + 3.3 in lanes: growth and ownership on several threads -------------------
//
// Algorithm 1 grows each region from its own seed, independently of the
// others, and the ownership map is a per-pixel minimum over (size, id). So the
// regions can be dealt into `lanes` interleaved lanes (region r goes to lane
// r % lanes); each lane grows its regions in id order into an Ownership of its
// own (with GrowthMode::Fast, the exact early stop above, against that lane's
// map), and the lanes' maps merge by (size, id). The merged map, and so the
// flattened regions and every picture, is the same for every lanes value.
// Only the work counters change: a lane sees fewer regions, so its largest
// owner shrinks later and its hidden regions stop later (measured on the
// 481x321 tiger: +6% pixels visited with 2 lanes, +16% with 8).
//
// Lanes run on min(lanes, hardware threads) threads in builds with threads
// (the native CLI and library); the wasm module runs them one after another,
// with the same result and the same counters. `laneSink` (optional) gives each
// lane an extra sink, called from that lane's thread with global region ids in
// increasing order. `ownership` receives the merged map.
// `progress` (optional) is called as progress(done, total) with the number of
// regions grown so far (all lanes), whenever that passes another 1 % of the
// total and once at the end, and only from the calling thread (so a binding
// may call into its host from it; with threads, updates come while the
// calling thread is itself growing a lane).
// Errors: as growRegions; an allocation failure inside a lane is returned as
// a status, never thrown across a thread.
using LaneSinkFactory = std::function<RegionSink*(int lane)>;
using GrowthProgress = std::function<void(int done, int total)>;
Result<OverlappingRegions> growOwnedRegions(const LabImage& lab, const std::vector<Seed>& seeds,
                                            const GrowthParams& params, int lanes,
                                            Ownership& ownership,
                                            const LaneSinkFactory& laneSink = nullptr,
                                            const GrowthProgress& progress = nullptr);

// The two halves of growOwnedRegions, for hosts that grow lanes elsewhere
// (the web page grows them in separate workers, wasm/bindings.cpp):
// growLane grows lane `lane` of `lanes` (regions lane, lane + lanes, ... in
// that order, with the lane's early stop) and returns the lane's ownership
// map with global ids; mergeLanes takes lanes 0..L-1 (each once, any order)
// grown from the same seeds, checks they fit (region counts, ids of the
// lane's own regions, map sizes: InvalidArgument otherwise) and gives the
// regions summary in id order while `ownership` takes their maps. progress
// counts the lane's own regions; `extra` (optional) sees them with global
// ids (e.g. a ShapeTracer, whose shapes the caller keeps in `shapes`).
struct RegionShape;
struct GrownLane {
  int lane = 0, lanes = 1;
  OverlappingRegions regions;       // the lane's regions, in lane order
  std::vector<int32_t> owner;       // per pixel: a global region id, or -1
  std::vector<int64_t> ownerSize;   // per owned pixel: its owner's size (capped: budget + 1)
  bool traced = false;              // grown for rdp/fourier: shapes holds the lane's contours
  std::vector<RegionShape> shapes;  // in region id order
};
Result<GrownLane> growLane(const LabImage& lab, const std::vector<Seed>& seeds,
                           const GrowthParams& params, int lane, int lanes,
                           const GrowthProgress& progress = nullptr, RegionSink* extra = nullptr);
Result<OverlappingRegions> mergeLanes(const std::vector<Seed>& seeds, int width, int height,
                                      std::vector<GrownLane>& lanes, Ownership& ownership);

struct FlatRegions {
  LabelImage labels;                  // dense ids 0..N-1 in raster order, 4-connected
  std::vector<int32_t> sourceRegion;  // per flattened region: its owner, or -1 (unreached)
};

// Connected-component analysis (4-connectivity) of the owner map: fragments of
// one region separated by others get their own ids; unreached pixels form
// components of their own. A flat image (no seeds) gives one region.
FlatRegions flattenRegions(const std::vector<int32_t>& owner, int width, int height);

// ---- 3.3 Rendering ------------------------------------------------------------------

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

// ---- 4 Region manipulation ----------------------------------------------------------

struct PointF {
  double x = 0, y = 0;
};
// A closed polygon in pixel-corner coordinates (pixel (x,y) is the unit square
// [x,x+1]x[y,y+1]); the last point is not repeated.
struct Contour {
  std::vector<PointF> points;
  bool hole = false;
};
struct RegionShape {
  int region = 0;  // original region id
  int64_t area = 0;
  Rgb8 colour;
  std::vector<Contour> contours;  // outer boundaries and holes (even-odd fill)
};

// Exact boundaries of each original region along pixel edges (crack
// following; diagonal pixels stay in one contour, matching 8-connected
// growth), collinear runs merged, traced as each region completes. Shared
// stamped pixel and vertex tables (not per-region images): O(|R|) per region.
// Each shape's colour is the modal colour of the region's own pixels (the
// pipeline replaces it by the mode of its visible pixels when it has any).
class ShapeTracer : public RegionSink {
 public:
  explicit ShapeTracer(const ImageRGBA8& photo);
  void onRegion(int id, const int32_t* members, size_t count, bool capped) override;
  std::vector<RegionShape> shapes;  // in region id order

  struct CrackEdge {
    int32_t from, to;
    uint8_t dir;  // 0 = +x, 1 = +y, 2 = -x, 3 = -y
  };

 private:
  const ImageRGBA8& photo_;
  int W_, H_;
  std::vector<int32_t> mark_, vStamp_, vOut_;
  std::vector<CrackEdge> edges_;  // scratch, reused by every region
  std::vector<uint8_t> used_;
  std::vector<int32_t> loop_;
  ModalColour modal_;
};
std::vector<RegionShape> traceRegionContours(const ImageRGBA8& photo,
                                             const RegionCollector& regions);

// Ramer-Douglas-Peucker on a closed polygon (Douglas & Peucker 1973): keeps
// the vertices needed so no removed vertex is farther than epsilon from the
// simplified boundary. Anchors: the first vertex and the vertex farthest from
// it. epsilon = 0 keeps every non-collinear vertex. Polygons that collapse
// below 3 vertices are returned empty.
std::vector<PointF> simplifyRdp(const std::vector<PointF>& closed, double epsilon);

// Fourier shape descriptor smoothing (Burger & Burge, ch. 6): the boundary,
// resampled at unit arc length, as complex samples z_j = x_j + i y_j; its DFT
// truncated to the n lowest frequencies in the order 0, +1, -1, +2, -2, ...
// (n = 7 keeps frequencies -3..3, the paper's "first 7 coefficients"); the
// result is reconstructed at `samples` points (0: min(perimeter, 128), at least
// 8). n >= 1; n = 1 collapses to the centroid (returned empty).
std::vector<PointF> smoothFourier(const std::vector<PointF>& closed, int coefficients,
                                  int samples = 0);

// Applies simplifyRdp / smoothFourier to every contour (Fourier: outer
// boundaries only; holes are dropped because a smoothed hole can cross its
// smoothed outline). Shapes whose contours all vanish are removed.
void simplifyShapesRdp(std::vector<RegionShape>& shapes, double epsilon);
void smoothShapesFourier(std::vector<RegionShape>& shapes, int coefficients);

// Fills shapes over `background`, largest area first (ties by region id), so
// smaller regions lie on top. Even-odd rule, pixel centres sampled; the exact
// (unsimplified) contours reproduce each region's pixels exactly.
ImageRGBA8 renderShapes(const ImageRGBA8& background, std::vector<RegionShape> shapes);

// A minimal standalone SVG 1.1: a background image (a PNG of the smoothed copy,
// embedded as a data: URI at 1/scale resolution; viewers interpolate it) and one
// <path fill-rule="evenodd"> per shape, largest first. No scripts, no external
// references. A rect of `fallback` colour lies under everything; background
// may be empty. backgroundScale >= 1 is the downscale factor of the embedded
// copy (it is smooth, so a factor about its blur sigma loses little).
std::string shapesToSvg(int width, int height, std::vector<RegionShape> shapes,
                        const ImageRGBA8& background, Rgb8 fallback, int backgroundScale = 1);

// Black and white: each flattened region is black when the L* of its modal
// colour is below `level` (default 50, the L* midpoint), else white.
ImageRGBA8 renderBlackWhite(const ImageRGBA8& photo, const FlatRegions& flat, double level = 50.0);

struct PaletteResult {
  std::vector<Rgb8> colours;  // sorted by L* ascending (ties by r, g, b)
  int requestedK = 0;
  int distinctColours = 0;  // exact 24-bit colours in the reference
  int iterations = 0;
};
// k-means (Lloyd) in CIELAB over the reference image's distinct colours
// weighted by their pixel counts; k-means++ initialisation with Pcg32(seed).
// k > distinct colours: the palette is exactly the distinct colours (fewer
// than k entries; documented, not an error). k <= 0 or an empty image:
// InvalidArgument.
Result<PaletteResult> paletteFromImage(const ImageRGBA8& reference, int k, uint64_t seed = 1);
// Each flattened region takes the palette colour nearest (CIELAB) to its
// average colour.
ImageRGBA8 renderPalette(const ImageRGBA8& photo, const FlatRegions& flat,
                         const std::vector<Rgb8>& palette);

// ---- The whole pipeline -----------------------------------------------------------

enum class AbstractStyle { Modal, Rdp, Fourier, BlackWhite, Palette };
Result<AbstractStyle> parseAbstractStyle(const std::string& name);
const char* abstractStyleName(AbstractStyle s);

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

// Report pieces shared by `abstract --json` and the wasm report, so the two
// can never disagree: the palette object {"requestedK","size",
// "distinctColours","colours":["#rrggbb"...]} (written as the value of the
// current key), and the per-stage timing fields lab..abstract (written into
// the currently open object).
void writePaletteJson(JsonWriter& w, const PaletteResult& palette);
void writeStageTimingFields(JsonWriter& w, const StageTimings& t);

// Segmenter entry point for segment(): seeds, growth, ownership, flattening.
Result<LabelImage> segmentRegionGrowth(const ImageRGBA8& photo, const ParamSet& params);

}  // namespace wt
