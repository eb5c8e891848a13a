// lanes.cpp - GI 2020 sections 3.2 + 3.3 in independent lanes (threads
// natively, one after another in wasm). See abstract/lanes.h.
#include "wholetone/abstract/lanes.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <new>
#if WT_HAVE_THREADS
#include <atomic>
#include <system_error>
#include <thread>
#endif

namespace wt {

// ============================================================================
// 3.2 + 3.3 in lanes (see growOwnedRegions in the header)
// ============================================================================

namespace {

// Regions grown so far over all lanes; reports to `fn` from the calling
// thread only, at every further 1 % and at the end.
class ProgressCounter {
 public:
  ProgressCounter(const GrowthProgress& fn, int total)
      : fn_(fn), total_(total), step_(std::max(1, (total + 99) / 100)) {
#if WT_HAVE_THREADS
    caller_ = std::this_thread::get_id();
#endif
  }
  void regionDone() {
    if (!fn_) return;
#if WT_HAVE_THREADS
    const int done = done_.fetch_add(1) + 1;
    if (std::this_thread::get_id() != caller_) return;
#else
    const int done = ++done_;
#endif
    if (done >= next_ && done < total_) {
      next_ = done + step_;
      fn_(done, total_);
    }
  }
  void finish() {
    if (fn_) fn_(total_, total_);
  }

 private:
  const GrowthProgress& fn_;
  int total_, step_;
  int next_ = 1;  // touched by the calling thread only
#if WT_HAVE_THREADS
  std::atomic<int> done_{0};
  std::thread::id caller_;
#else
  int done_ = 0;
#endif
};

// One lane: its regions' global ids are lane, lane + lanes, ...; the lane's
// Ownership and the optional extra sink see global ids.
class LaneSink : public RegionSink {
 public:
  LaneSink(int lane, int lanes, int width, int height, RegionSink* extra, ProgressCounter* progress)
      : own(width, height), lane_(lane), lanes_(lanes), extra_(extra), progress_(progress) {}
  void onRegion(int local, const int32_t* m, size_t n, bool capped) override {
    const int id = lane_ + lanes_ * local;
    own.onRegion(id, m, n, capped);
    if (extra_) extra_->onRegion(id, m, n, capped);
    progress_->regionDone();
  }
  Ownership own;

 private:
  int lane_, lanes_;
  RegionSink* extra_;
  ProgressCounter* progress_;
};

// Grows lane `lane` of `lanes` (inputs already checked).
Result<GrownLane> growLaneChecked(const LabImage& lab, const std::vector<Seed>& seeds,
                                  const GrowthParams& gp, int lane, int lanes, RegionSink* extra,
                                  ProgressCounter* progress) {
  try {
    std::vector<Seed> mine;
    for (size_t r = size_t(lane); r < seeds.size(); r += size_t(lanes)) mine.push_back(seeds[r]);
    LaneSink sink(lane, lanes, lab.width, lab.height, extra, progress);
    auto grown = growRegions(lab, mine, gp, &sink, &sink.own);
    if (!grown) return grown.status();
    GrownLane out;
    out.lane = lane;
    out.lanes = lanes;
    out.regions = grown.take();
    sink.own.release(out.owner, out.ownerSize);
    return out;
  } catch (const std::bad_alloc&) {  // never thrown across a thread
    return tooLarge("region growth ran out of memory (try fewer growth threads)");
  } catch (const std::exception& e) {
    return Status(StatusCode::Internal, std::string("region growth failed: ") + e.what());
  }
}

Status checkLanes(int lanes) {
  if (lanes < 1 || lanes > 64) return invalidArgument("growth-threads must be in [1, 64]");
  return Status::ok();
}

}  // namespace

Result<GrownLane> growLane(const LabImage& lab, const std::vector<Seed>& seeds,
                           const GrowthParams& gp, int lane, int lanes,
                           const GrowthProgress& progress, RegionSink* extra) {
  WT_RETURN_IF_ERROR(checkGrowthInput(lab, seeds, gp));
  WT_RETURN_IF_ERROR(checkLanes(lanes));
  if (lane < 0 || lane >= lanes)
    return invalidArgument("lane " + std::to_string(lane) + " is not in [0, " +
                           std::to_string(lanes - 1) + "]");
  const int total = int((seeds.size() + size_t(lanes) - 1 - size_t(lane)) / size_t(lanes));
  ProgressCounter counter(progress, total);
  auto r = growLaneChecked(lab, seeds, gp, lane, lanes, extra, &counter);
  if (r) counter.finish();
  return r;
}

Result<OverlappingRegions> mergeLanes(const std::vector<Seed>& seeds, int width, int height,
                                      std::vector<GrownLane>& lanes, Ownership& ownership) {
  const int L = int(lanes.size());
  WT_RETURN_IF_ERROR(checkLanes(L));
  std::vector<uint8_t> seen(size_t(L), 0);
  const size_t n = seeds.size();
  for (const GrownLane& g : lanes) {
    if (g.lanes != L || g.lane < 0 || g.lane >= L || seen[size_t(g.lane)])
      return invalidArgument("lane results must be lanes 0.." + std::to_string(L - 1) + " of " +
                             std::to_string(L) + ", each once");
    seen[size_t(g.lane)] = 1;
    const size_t mine = (n + size_t(L) - 1 - size_t(g.lane)) / size_t(L);
    const OverlappingRegions& o = g.regions;
    if (o.sizes.size() != mine || o.baseline.size() != mine || o.capped.size() != mine ||
        o.hidden.size() != mine)
      return invalidArgument("lane " + std::to_string(g.lane) + " has " +
                             std::to_string(o.sizes.size()) + " regions, expected " +
                             std::to_string(mine) + " (grown from other seeds?)");
    for (int32_t id : g.owner)
      if (id >= 0 && (size_t(id) >= n || id % L != g.lane))
        return invalidArgument("lane " + std::to_string(g.lane) + " names region " +
                               std::to_string(id) + ", which is not one of its regions");
  }
  OverlappingRegions out;
  out.width = width;
  out.height = height;
  out.seeds = seeds;
  out.sizes.assign(n, 0);
  out.baseline.assign(n, -1.0f);
  out.capped.assign(n, 0);
  out.hidden.assign(n, 0);
  for (GrownLane& g : lanes) {
    const OverlappingRegions& o = g.regions;
    for (size_t i = 0; i < o.sizes.size(); ++i) {
      const size_t r = size_t(g.lane) + size_t(L) * i;
      out.sizes[r] = o.sizes[i];
      out.baseline[r] = o.baseline[i];
      out.capped[r] = o.capped[i];
      out.hidden[r] = o.hidden[i];
    }
    out.numCapped += o.numCapped;
    out.numHidden += o.numHidden;
    out.visited += o.visited;
    out.touched += o.touched;
    WT_RETURN_IF_ERROR(ownership.merge(g.owner, g.ownerSize));
    g.owner = {};  // the lane's map is no longer needed
    g.ownerSize = {};
  }
  return out;
}

Result<OverlappingRegions> growOwnedRegions(const LabImage& lab, const std::vector<Seed>& seeds,
                                            const GrowthParams& gp, int lanes, Ownership& ownership,
                                            const LaneSinkFactory& laneSink,
                                            const GrowthProgress& progress) {
  WT_RETURN_IF_ERROR(checkGrowthInput(lab, seeds, gp));
  WT_RETURN_IF_ERROR(checkLanes(lanes));
  lanes = int(std::min<size_t>(size_t(lanes), std::max<size_t>(seeds.size(), 1)));
  ProgressCounter counter(progress, int(seeds.size()));
  if (lanes == 1) {
    RegionSink* extra = laneSink ? laneSink(0) : nullptr;
    struct Counting : RegionSink {
      ProgressCounter* c = nullptr;
      void onRegion(int, const int32_t*, size_t, bool) override { c->regionDone(); }
    } counting;
    counting.c = &counter;
    std::vector<RegionSink*> sinks = {&ownership};
    if (extra) sinks.push_back(extra);
    if (progress) sinks.push_back(&counting);
    SinkList sink(sinks);
    auto r = growRegions(lab, seeds, gp, &sink, &ownership);
    if (r) counter.finish();
    return r;
  }

  std::vector<RegionSink*> extra(size_t(lanes), nullptr);
  if (laneSink)
    for (int l = 0; l < lanes; ++l) extra[size_t(l)] = laneSink(l);
  std::vector<Result<GrownLane>> grown(size_t(lanes), Result<GrownLane>(GrownLane{}));
  auto runLane = [&](int l) {
    grown[size_t(l)] = growLaneChecked(lab, seeds, gp, l, lanes, extra[size_t(l)], &counter);
  };
#if WT_HAVE_THREADS
  {
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    const int nThreads = int(std::min<unsigned>(unsigned(lanes), hw));
    std::atomic<int> next{0};
    auto work = [&]() {
      for (int l; (l = next.fetch_add(1)) < lanes;) runLane(l);
    };
    std::vector<std::thread> pool;
    try {
      for (int t = 1; t < nThreads; ++t) pool.emplace_back(work);
    } catch (const std::system_error&) {
      // No more threads available: the ones started (and this one) take
      // every lane; the result does not depend on how many ran.
    }
    work();
    for (auto& th : pool) th.join();
  }
#else
  for (int l = 0; l < lanes; ++l) runLane(l);
#endif
  std::vector<GrownLane> done;
  for (auto& g : grown) {
    if (!g) return g.status();
    done.push_back(g.take());
  }
  auto merged = mergeLanes(seeds, lab.width, lab.height, done, ownership);
  if (merged) counter.finish();
  return merged;
}

}  // namespace wt
