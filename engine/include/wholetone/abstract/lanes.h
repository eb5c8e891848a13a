// lanes.h - GI 2020 sections 3.2 + 3.3 in independent lanes: growth and
// ownership on several threads (natively), or in separate workers (the web
// page; growLane / mergeLanes), with the same ownership map for any lane
// count.
#pragma once

#include <functional>
#include <vector>

#include "wholetone/abstract/growth.h"
#include "wholetone/abstract/ownership.h"
#include "wholetone/abstract/styles.h"
#include "wholetone/core/status.h"

namespace wt {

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

}  // namespace wt
