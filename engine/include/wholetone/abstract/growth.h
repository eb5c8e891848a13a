// growth.h - GI 2020 section 3.2, the growth mechanism (Algorithm 1)
// ("Image Abstraction through Overlapping Region Growth", Graphics Interface 2020): for every seed,
// best-first (Dijkstra) growth on the 8-connected pixel grid, edge weight into p = |Lab(p) -
// Lab(seed)|^2, with the h-hop halting rule (see GrowthParams). Regions overlap; each is handed to
// RegionSinks as it completes.
//
// Complexity: seeds O(W*H*sigma); growth O(V) queue work of at most 7 bucket
// moves per item plus a sort of short runs (growth_queue.h), where V = total pixels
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
// Memory: growth keeps 16 bytes per pixel of a grid padded by one pixel (the
// colour as three float planes, and the current region's node weights, -1
// once reached, filled row by row as the region first needs a row), a pool
// of frontier slots (h-1 ancestor costs each) as large as the largest
// frontier, the queue (abstract/growth_queue.h) and a member list of W*H
// entries; ownership 16 bytes per
// pixel. Regions are handed to RegionSinks (ownership, contour tracing) as
// they complete, so nothing grows with the total overlap. No per-region
// full-image arrays anywhere (the one weight grid is refilled by each region).
// (GrowthMode::Reference, the check, uses a 32-byte record plus h-1 floats per pixel.)
//
//
// Bad input: an empty image, hops outside [1, 255], k <= 0 or seeds outside
// the image give InvalidArgument naming the parameter.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "wholetone/abstract/seeds.h"
#include "wholetone/core/image.h"
#include "wholetone/core/status.h"

namespace wt {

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

// The input check every growth entry point makes (growRegions, growLane,
// growOwnedRegions): a non-empty image, hops in [1, 255], k > 0, budget >= 0,
// seeds inside the image. InvalidArgument / TooLarge naming what is wrong.
Status checkGrowthInput(const LabImage& lab, const std::vector<Seed>& seeds,
                        const GrowthParams& params);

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

}  // namespace wt
