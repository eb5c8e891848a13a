// polish.cpp - the default algorithm's zero-temperature polish: stages,
// rounds, passes, kicks (ours; see threshold/polish.h).
#include "wholetone/threshold/polish.h"

#include <algorithm>

#include "wholetone/core/sort.h"

namespace wt {

namespace {

constexpr int kNumLambdas = 9;
constexpr double kLambdas[kNumLambdas] = {0, -0.25, 0.25, -0.5, 0.5, -0.75, 0.75, -1, 1};

}  // namespace

void Polish::bind(const RegionGraph& g, Energy& e, const int8_t* fixed, Moves& moves) {
  g_ = &g;
  energy_ = &e;
  fixed_ = fixed;
  moves_ = &moves;
}

void Polish::init(const RegionGraph& g, Energy& e, const int8_t* fixed, Moves& moves) {
  bind(g, e, fixed, moves);
  const size_t n = size_t(g.numRegions);
  pass_ = PolishPass::Exact;
  lambda_ = kick_ = 0;
  stage_ = PolishStage::Subgraphs;
  local_ = improvedThisRound_ = false;
  cursor_ = fullRounds_ = localRounds_ = 0;
  activeMark_.assign(n, 0);
  activeStamp_ = 0;
  active_.clear();
  nextActive_.clear();
  active_.reserve(n);
  nextActive_.reserve(n);
  parent_.assign(n, 0);
  rootSize_.assign(n, 0);
  rootArea_.assign(n, 0.0);
  clusterMembers_.reserve(4 * n + kBallSeeds * kBallKick);
  kickMembers_.reserve(4 * n + kBallSeeds * kBallKick);
  clusterOffset_.reserve(kMaxClusters + kBallSeeds + 1);
  clusterSize_.assign(kMaxClusters + kBallSeeds, 0);
  candidates_.reserve(3 * n);
  numClusters_ = 0;
}

void Polish::begin(const Assignment& runBest) {
  energy_->setAssignment(runBest);
  pass_ = PolishPass::Exact;
  lambda_ = kick_ = 0;
  fullRounds_ = localRounds_ = 0;
  beginRound(false);
}

PolishEvent Polish::advance(bool improved, const Assignment& runBest) {
  if (improved) improvedThisRound_ = true;
  if (++cursor_ < roundSize()) return PolishEvent::None;
  cursor_ = 0;
  if (stage_ == PolishStage::Subgraphs) {
    stage_ = PolishStage::Components;
    return PolishEvent::None;
  }
  if (stage_ == PolishStage::Components && energy_->areaWeight() > 0 &&
      pass_ != PolishPass::Quench) {
    stage_ = PolishStage::Swaps;
    return PolishEvent::None;
  }
  return endRound(runBest);
}

// The regions changed in this round (and their neighbours) start empty.
void Polish::clearChanges() {
  nextActive_.clear();
  if (++activeStamp_ == 0) {
    std::fill(activeMark_.begin(), activeMark_.end(), 0u);
    activeStamp_ = 1;
  }
}

void Polish::beginRound(bool local) {
  local_ = local;
  if (local) active_.swap(nextActive_);
  clearChanges();
  cursor_ = 0;
  stage_ = PolishStage::Subgraphs;
  improvedThisRound_ = false;
  if (!local) energy_->refreshLocal();
}

void Polish::noteFlip(int r) {
  auto mark = [&](int x) {
    if (activeMark_[size_t(x)] == activeStamp_ || fixed_[size_t(x)] >= 0) return;
    activeMark_[size_t(x)] = activeStamp_;
    nextActive_.push_back(x);
  };
  mark(r);
  for (int k = g_->adjOffset[size_t(r)]; k < g_->adjOffset[size_t(r) + 1]; ++k)
    mark(g_->adjNeighbour[size_t(k)]);
}

// Local rounds follow a round that improved something; a local round that
// improves nothing (or the 60th in a row) is followed by a full round, except
// in a kick (its repair is local only); a full round that improves nothing
// (or the 60th) ends the pass.
PolishEvent Polish::endRound(const Assignment& runBest) {
  const bool improved = improvedThisRound_ && !nextActive_.empty();
  if (local_) {
    if (improved && ++localRounds_ < kMaxLocalRounds) {
      beginRound(true);
    } else if (pass_ == PolishPass::Kick) {
      return nextPass(runBest);
    } else {
      localRounds_ = 0;
      beginRound(false);
    }
    return PolishEvent::None;
  }
  if (!improved || ++fullRounds_ >= kMaxFullRounds) return nextPass(runBest);
  localRounds_ = 0;
  beginRound(true);
  return PolishEvent::None;
}

PolishEvent Polish::nextPass(const Assignment& runBest) {
  fullRounds_ = localRounds_ = 0;
  switch (pass_) {
    case PolishPass::Quench:  // linear quench done: repair with the exact energy
      pass_ = PolishPass::Repair;
      energy_->setAreaSlope(false, 0);
      beginRound(false);
      return PolishEvent::None;
    case PolishPass::Exact:
      if (energy_->areaWeight() > 0) {
        beginQuench(0, runBest);
        return PolishEvent::None;
      }
      break;
    case PolishPass::Repair:
      if (lambda_ + 1 < kNumLambdas) {
        beginQuench(lambda_ + 1, runBest);
        return PolishEvent::None;
      }
      break;
    case PolishPass::Kick: return nextKick(runBest);
  }
  buildClusters();
  pass_ = PolishPass::Kick;
  kick_ = 0;
  return nextKick(runBest);
}

void Polish::beginQuench(int lambda, const Assignment& runBest) {
  pass_ = PolishPass::Quench;
  lambda_ = lambda;
  energy_->setAssignment(runBest);
  energy_->setAreaSlope(true, kLambdas[lambda]);
  beginRound(false);
}

// Kick: paint one cluster white (kind 0) or black (1), or invert it (2),
// then repair with local rounds of the exact polish.
PolishEvent Polish::nextKick(const Assignment& runBest) {
  while (kick_ < 3 * numClusters_) {
    const int c = kick_ / 3, kind = kick_ % 3;
    ++kick_;
    energy_->setAssignment(runBest);
    clearChanges();  // the kick's flips fill the change list
    bool changed = false;
    for (int q = clusterOffset_[size_t(c)]; q < clusterOffset_[size_t(c) + 1]; ++q) {
      const int r = clusterMembers_[size_t(q)];
      if (kind == 2 || energy_->assignment()[size_t(r)] != uint8_t(kind)) {
        energy_->flip(r);
        noteFlip(r);
        changed = true;
      }
    }
    if (changed) {
      beginRound(true);
      return PolishEvent::Kicked;
    }
  }
  return PolishEvent::Finished;
}

// Clusters for the kicks (see polish.h): per threshold, union-find over the
// boundaries below it between free regions; the candidates' members are
// stored as they are found (parent_ changes with the threshold); the largest
// distinct candidates are kept; then the balls.
void Polish::buildClusters() {
  const RegionGraph& g = *g_;
  const int n = g.numRegions;
  numClusters_ = 0;
  clusterMembers_.clear();
  clusterOffset_.clear();
  clusterOffset_.push_back(0);
  candidates_.clear();
  const double thresholds[3] = {0.05, 0.1, 0.2};
  for (int t = 0; t < 3; ++t) {
    for (int i = 0; i < n; ++i) parent_[size_t(i)] = i;
    auto find = [&](int x) {
      while (parent_[size_t(x)] != x) {
        parent_[size_t(x)] = parent_[size_t(parent_[size_t(x)])];
        x = parent_[size_t(x)];
      }
      return x;
    };
    for (const auto& e : g.edges) {
      if (e.d >= thresholds[t] || fixed_[size_t(e.a)] >= 0 || fixed_[size_t(e.b)] >= 0) continue;
      int a = find(e.a), b = find(e.b);
      if (a != b) parent_[size_t(a < b ? b : a)] = a < b ? a : b;
    }
    for (int i = 0; i < n; ++i) {
      rootSize_[size_t(i)] = 0;
      rootArea_[size_t(i)] = 0;
    }
    for (int i = 0; i < n; ++i) {
      if (fixed_[size_t(i)] >= 0) continue;
      int r = find(i);
      rootSize_[size_t(r)]++;
      rootArea_[size_t(r)] += double(g.area[size_t(i)]);
    }
    for (int i = 0; i < n; ++i)
      if (rootSize_[size_t(i)] >= 2 && rootArea_[size_t(i)] >= 0.005 * double(g.totalArea()) &&
          rootSize_[size_t(i)] < n)
        candidates_.push_back({rootArea_[size_t(i)], t, i});
    for (auto& cand : candidates_) {
      if (cand.threshold != t) continue;
      cand.offset = int(clusterMembers_.size());
      for (int i = 0; i < n; ++i)
        if (fixed_[size_t(i)] < 0 && find(i) == cand.root) clusterMembers_.push_back(i);
      cand.end = int(clusterMembers_.size());
    }
  }
  // A total order: one candidate per (threshold, root).
  stableSort(candidates_.begin(), candidates_.end(), [](const Cluster& a, const Cluster& b) {
    if (a.area != b.area) return a.area > b.area;
    if (a.threshold != b.threshold) return a.threshold < b.threshold;
    return a.root < b.root;
  });
  // Keep the largest distinct clusters; members are copied to the front.
  kickMembers_.clear();
  for (const auto& cand : candidates_) {
    if (numClusters_ >= kMaxClusters) break;
    bool dup = false;
    for (int c = 0; c < numClusters_ && !dup; ++c)
      dup = clusterSize_[size_t(c)] == cand.end - cand.offset &&
            kickMembers_[size_t(clusterOffset_[size_t(c)])] == clusterMembers_[size_t(cand.offset)];
    if (dup) continue;
    for (int q = cand.offset; q < cand.end; ++q) kickMembers_.push_back(clusterMembers_[size_t(q)]);
    clusterSize_[size_t(numClusters_)] = cand.end - cand.offset;
    ++numClusters_;
    clusterOffset_.push_back(int(kickMembers_.size()));
  }
  clusterMembers_.swap(kickMembers_);
  // Balls of kBallKick regions (breadth-first, free regions) around the
  // kBallSeeds largest free regions: objects that are not colour-coherent.
  for (int i = 0; i < n; ++i) parent_[size_t(i)] = i;
  const int seeds = std::min(kBallSeeds, n);
  std::partial_sort(parent_.begin(), parent_.begin() + seeds, parent_.end(), [&](int a, int b) {
    if (g.area[size_t(a)] != g.area[size_t(b)]) return g.area[size_t(a)] > g.area[size_t(b)];
    return a < b;
  });
  for (int sidx = 0; sidx < seeds; ++sidx) {
    const int v = parent_[size_t(sidx)];
    if (fixed_[size_t(v)] >= 0) continue;
    const int size = moves_->growBall(v, kBallKick);
    if (size < 2) continue;
    const int* ball = moves_->ball();
    for (int q = 0; q < size; ++q) clusterMembers_.push_back(ball[q]);
    clusterSize_[size_t(numClusters_)] = size;
    ++numClusters_;
    clusterOffset_.push_back(int(clusterMembers_.size()));
  }
}

}  // namespace wt
