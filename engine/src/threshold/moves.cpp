// moves.cpp - the subgraph moves of Xu & Kaplan 2008, section 4, and our
// zero-temperature moves (see threshold/moves.h).
#include "wholetone/threshold/moves.h"

#include <algorithm>
#include <cmath>

#include "wholetone/core/detmath.h"

namespace wt {

namespace {

constexpr int kScanDegree = 24;  // enumerateGray: members above this degree are hubs

// The delta of flipping i without its C_area part, O(1).
double localPart(const Energy& e, int i) { return e.localDelta(i) + e.groupDelta(i); }

}  // namespace

void Moves::bind(const RegionGraph& g, Energy& e, const int8_t* fixed, Pcg32& rng) {
  g_ = &g;
  energy_ = &e;
  fixed_ = fixed;
  rng_ = &rng;
}

void Moves::init(const RegionGraph& g, Energy& e, const int8_t* fixed, Pcg32& rng) {
  bind(g, e, fixed, rng);
  const size_t n = size_t(g.numRegions);
  members_.fill(0);
  codeDelta_.fill(0.0);
  external_.fill(0.0);
  pairGain_.fill(0.0);
  original_.fill(0);
  adjMask_.fill(0);
  inSub_.assign(n, 0);
  seen_.assign(n, 0);
  queue_.assign(n, 0);
  stamp_ = 0;
  ballSeen_.assign(n, 0);
  ball_.fill(0);
  ballStamp_ = 0;
}

// Section 4: "Given a vertex ..., we generate a connected subgraph containing
// that vertex" - grown by adding random free neighbours of random members.
int Moves::growSubgraph(int v, int k) {
  const RegionGraph& g = *g_;
  const int8_t* fixed = fixed_;
  Pcg32& rng = *rng_;
  int m = 0;
  members_[size_t(m++)] = v;
  inSub_[size_t(v)] = 1;
  for (int attempts = 0; m < k && attempts < 8 * k; ++attempts) {
    int u = members_[rng.below(uint32_t(m))];
    int deg = g.degree(u);
    if (deg == 0) continue;
    int w = g.adjNeighbour[size_t(g.adjOffset[size_t(u)]) + rng.below(uint32_t(deg))];
    if (inSub_[size_t(w)] || fixed[size_t(w)] >= 0) continue;
    inSub_[size_t(w)] = 1;
    members_[size_t(m++)] = w;
  }
  for (int i = 0; i < m; ++i) inSub_[size_t(members_[size_t(i)])] = 0;
  return m;
}

// Section 4: "We iterate over the combinations in an order given by a Gray
// Code, so that the combinations can be tested by flipping a single b_i at a
// time." Each member's delta splits into a part from outside the subgraph
// (C_col and boundaries to non-members: it only changes sign when the member
// has flipped) and the few boundaries between members, so a step costs O(k).
// The outside part is the member's running single-flip delta
// (Energy::localDelta, O(1)) minus its boundaries to other members; those
// are found by scanning the adjacency of members of small degree (recording
// both directions) and, between two high-degree members, by binary search
// in the sorted CSR list, so a visit never scans a hub's whole adjacency.
// The enumeration tracks the members' colours in a bit mask and never
// touches the assignment. Returns the best non-identity code (its delta in
// bestDelta).
uint32_t Moves::enumerateGray(int m, double& bestDelta) {
  const RegionGraph& g = *g_;
  Energy& energy = *energy_;
  const Assignment& b = energy.assignment();
  for (int q = 0; q < m; ++q) {
    inSub_[size_t(members_[size_t(q)])] = uint8_t(q + 1);
    adjMask_[size_t(q)] = 0;
    for (int q2 = 0; q2 < m; ++q2) pairGain_[size_t(q * 8 + q2)] = 0.0;
  }
  uint32_t hubs = 0;
  for (int q = 0; q < m; ++q) {
    const int r = members_[size_t(q)];
    const int k0 = g.adjOffset[size_t(r)], k1 = g.adjOffset[size_t(r) + 1];
    if (k1 - k0 > kScanDegree) {
      hubs |= 1u << q;
      continue;
    }
    for (int k = k0; k < k1; ++k) {
      const int s = inSub_[size_t(g.adjNeighbour[size_t(k)])];
      if (!s) continue;
      const int q2 = s - 1;
      const double gk = energy.adjGain(k);
      pairGain_[size_t(q * 8 + q2)] = gk;
      pairGain_[size_t(q2 * 8 + q)] = gk;
      adjMask_[size_t(q)] |= uint8_t(1u << q2);
      adjMask_[size_t(q2)] |= uint8_t(1u << q);
    }
  }
  for (int q = 0; q < m; ++q) inSub_[size_t(members_[size_t(q)])] = 0;
  // Pairs of hubs: binary search (lists are sorted by neighbour id).
  for (uint32_t h = hubs; h; h &= h - 1) {
    const int q = __builtin_ctz(h);
    const int r = members_[size_t(q)];
    const int* lo = g.adjNeighbour.data() + g.adjOffset[size_t(r)];
    const int* hi = g.adjNeighbour.data() + g.adjOffset[size_t(r) + 1];
    for (uint32_t h2 = h & (h - 1); h2; h2 &= h2 - 1) {
      const int q2 = __builtin_ctz(h2);
      const int* it = std::lower_bound(lo, hi, members_[size_t(q2)]);
      if (it == hi || *it != members_[size_t(q2)]) continue;
      const double gk = energy.adjGain(int(it - g.adjNeighbour.data()));
      pairGain_[size_t(q * 8 + q2)] = gk;
      pairGain_[size_t(q2 * 8 + q)] = gk;
      adjMask_[size_t(q)] |= uint8_t(1u << q2);
      adjMask_[size_t(q2)] |= uint8_t(1u << q);
    }
  }
  // Rows of signed gains: pairGain(q, q2) = +g if the two started with the
  // same colour, else -g (0 when not adjacent); flipping q then changes
  // C_total by pairGain(q, q2), negated when exactly one of the two has
  // flipped since.
  for (int q = 0; q < m; ++q) original_[size_t(q)] = b[size_t(members_[size_t(q)])];
  for (int q = 0; q < m; ++q) {
    const int r = members_[size_t(q)];
    const uint8_t br = original_[size_t(q)];
    double e = energy.localDelta(r);
    for (uint32_t mask = adjMask_[size_t(q)]; mask; mask &= mask - 1) {
      const int q2 = __builtin_ctz(mask);
      double& gk = pairGain_[size_t(q * 8 + q2)];
      if (original_[size_t(q2)] != br) gk = -gk;
      e -= gk;
    }
    external_[size_t(q)] = e;
  }

  const bool withArea = energy.areaWeight() > 0, withGroup = energy.hasGroup();
  const uint32_t ncodes = 1u << m;
  uint32_t state = 0;  // bit q: member q has flipped
  int64_t shift = 0;   // black area change so far
  double acc = 0;
  bestDelta = INFINITY;
  uint32_t bestCode = 0;
  for (uint32_t t = 1; t < ncodes; ++t) {
    const int q = __builtin_ctz(t);
    const uint32_t flipped = (state >> q) & 1u;
    double d = flipped ? -external_[size_t(q)] : external_[size_t(q)];
    const double* row = &pairGain_[size_t(q * 8)];
    for (int q2 = 0; q2 < m; ++q2) {  // fixed trip count: no data-dependent branch
      const double x = row[q2];
      d += ((state >> q2) ^ flipped) & 1u ? -x : x;
    }
    if (withArea || withGroup) {
      const int r = members_[size_t(q)];
      const uint8_t cq = uint8_t(original_[size_t(q)] ^ flipped);
      if (withArea) {
        d += energy.decisionAreaDeltaAs(r, cq, shift);
        shift += cq ? -g.area[size_t(r)] : g.area[size_t(r)];
      }
      if (withGroup) {
        d += energy.groupDeltaAs(r, cq);
        energy.groupProbe(r, cq);
      }
    }
    state ^= 1u << q;
    acc += d;
    const uint32_t gray = t ^ (t >> 1);
    codeDelta_[gray] = acc;
    if (acc < bestDelta) {
      bestDelta = acc;
      bestCode = gray;
    }
  }
  // gray(2^m - 1) = the top bit only: undo that member's feature count.
  if (withGroup) {
    const int q = m - 1;
    energy.groupProbe(members_[size_t(q)], uint8_t(original_[size_t(q)] ^ 1u));
  }
  return bestCode;
}

bool Moves::sweepVisit(int v, int k, double randomProposal, double temperature, double scale,
                       SubgraphMove& move) {
  if (fixed_[size_t(v)] >= 0) return false;
  const int m = growSubgraph(v, k);
  double d;
  uint32_t code = enumerateGray(m, d);
  const uint32_t ncodes = 1u << m;
  // "We also sometimes choose one of the other combinations".
  Pcg32& rng = *rng_;
  if (ncodes > 2 && randomProposal > 0 && rng.uniform() < randomProposal) {
    uint32_t c = 1 + rng.below(ncodes - 2);
    if (c >= code) ++c;
    code = c;
    d = codeDelta_[c];
  }
  // Metropolis at temperature T (in the chosen unit).
  bool accept = d <= 0;
  if (!accept && temperature > 0) {
    double x = -d / (temperature * scale);
    accept = x > -700 && rng.uniform() < det::exp(x);
  }
  if (!accept) return false;
  move.size = m;
  move.code = code;
  move.delta = d;
  return true;
}

double Moves::checkEnumeration(int v, int k) {
  const int m = growSubgraph(v, k);
  double bestDelta = 0;
  enumerateGray(m, bestDelta);
  const Assignment start = energy_->assignment();
  const double e0 = energy_->fromScratch(start).total;
  double worst = 0;
  for (uint32_t code = 1; code < (1u << m); ++code) {
    Assignment f = start;
    for (int q = 0; q < m; ++q)
      if (code & (1u << q)) f[size_t(members_[size_t(q)])] ^= 1;
    worst = std::max(worst, std::fabs(codeDelta_[code] - (energy_->fromScratch(f).total - e0)));
  }
  return worst;
}

bool Moves::improveSubgraph(int v, int k, SubgraphMove& move) {
  if (fixed_[size_t(v)] >= 0) return false;
  const int m = growSubgraph(v, k);
  double d;
  const uint32_t code = enumerateGray(m, d);
  if (!(d < -kImprove)) return false;
  move.size = m;
  move.code = code;
  move.delta = d;
  return true;
}

// Area-preserving swap (ours): v changes colour together with the free
// region of the opposite colour that minimises the separable estimate
// local_v + local_j + C_area shift; the pair is then evaluated exactly.
bool Moves::improveSwap(int v, int& partner) {
  const int8_t* fixed = fixed_;
  if (fixed[size_t(v)] >= 0) return false;
  const RegionGraph& g = *g_;
  Energy& energy = *energy_;
  const Assignment& b = energy.assignment();
  const int n = g.numRegions;
  const int64_t av = b[size_t(v)] ? -g.area[size_t(v)] : g.area[size_t(v)];
  int scan = n < kSwapScan ? n : kSwapScan;
  int start = n <= kSwapScan ? 0 : int(rng_->below(uint32_t(n)));
  double bestScore = INFINITY;
  int bestJ = -1;
  for (int s = 0; s < scan; ++s) {
    int j = start + s;
    if (j >= n) j -= n;
    if (j == v || fixed[size_t(j)] >= 0 || b[size_t(j)] == b[size_t(v)]) continue;
    int64_t aj = b[size_t(j)] ? -g.area[size_t(j)] : g.area[size_t(j)];
    double score = localPart(energy, j) + energy.areaShiftDelta(av + aj);
    if (score < bestScore) {
      bestScore = score;
      bestJ = j;
    }
  }
  if (bestJ < 0 || localPart(energy, v) + bestScore >= -kImprove) return false;
  double d1 = energy.delta(v);
  energy.probeFlip(v);
  double d2 = energy.delta(bestJ);
  energy.probeFlip(v);
  if (d1 + d2 >= -kImprove) return false;
  partner = bestJ;
  return true;
}

int64_t Moves::swapCost() const {
  const int n = g_->numRegions;
  return 1 + (n < kSwapScan ? n : kSwapScan) / 256;
}

// Component flip (ours): the connected single-coloured component of free
// regions containing v changes colour as a whole. Each component is
// examined once per scan.
int Moves::improveComponent(int v, int64_t& cost) {
  cost = 1;
  const int8_t* fixed = fixed_;
  if (fixed[size_t(v)] >= 0 || seen_[size_t(v)] == stamp_) return 0;
  const RegionGraph& g = *g_;
  Energy& energy = *energy_;
  const Assignment& b = energy.assignment();
  const uint8_t colour = b[size_t(v)];
  int head = 0, tail = 0;
  queue_[size_t(tail++)] = v;
  seen_[size_t(v)] = stamp_;
  while (head < tail) {
    int u = queue_[size_t(head++)];
    for (int k = g.adjOffset[size_t(u)]; k < g.adjOffset[size_t(u) + 1]; ++k) {
      int w = g.adjNeighbour[size_t(k)];
      if (seen_[size_t(w)] == stamp_ || fixed[size_t(w)] >= 0 || b[size_t(w)] != colour) continue;
      seen_[size_t(w)] = stamp_;
      queue_[size_t(tail++)] = w;
    }
  }
  cost = tail;
  double d = 0;
  for (int q = 0; q < tail; ++q) {
    d += energy.decisionDelta(queue_[size_t(q)]);
    energy.probeFlip(queue_[size_t(q)]);
  }
  for (int q = 0; q < tail; ++q) energy.probeFlip(queue_[size_t(q)]);
  if (d >= -kImprove) return 0;
  return tail;
}

// Complement (ours): every free region changes colour. O(N + E).
bool Moves::improveComplement() {
  Energy& energy = *energy_;
  const int8_t* fixed = fixed_;
  const int n = g_->numRegions;
  double d = 0;
  for (int i = 0; i < n; ++i)
    if (fixed[size_t(i)] < 0) {
      d += energy.decisionDelta(i);
      energy.probeFlip(i);
    }
  for (int i = 0; i < n; ++i)
    if (fixed[size_t(i)] < 0) energy.probeFlip(i);
  return d < -kImprove;
}

int Moves::growBall(int v, int limit) {
  const RegionGraph& g = *g_;
  const int8_t* fixed = fixed_;
  if (++ballStamp_ == 0) {
    std::fill(ballSeen_.begin(), ballSeen_.end(), 0u);
    ballStamp_ = 1;
  }
  int head = 0, tail = 0;
  ball_[size_t(tail++)] = v;
  ballSeen_[size_t(v)] = ballStamp_;
  while (head < tail) {
    const int u = ball_[size_t(head++)];
    for (int k = g.adjOffset[size_t(u)]; k < g.adjOffset[size_t(u) + 1] && tail < limit; ++k) {
      const int w = g.adjNeighbour[size_t(k)];
      if (ballSeen_[size_t(w)] == ballStamp_ || fixed[size_t(w)] >= 0) continue;
      ballSeen_[size_t(w)] = ballStamp_;
      ball_[size_t(tail++)] = w;
    }
  }
  return tail;
}

// Ball inversion (ours): the best prefix of the breadth-first ball around v,
// inverted (boundaries inside the ball keep their state).
int Moves::improveBall(int v, int64_t& cost) {
  cost = 0;
  if (fixed_[size_t(v)] >= 0) return 0;
  Energy& energy = *energy_;
  const int size = growBall(v, kBallSize);
  double acc = 0, best = -kImprove;
  int bestLen = 0;
  for (int q = 0; q < size; ++q) {
    acc += energy.decisionDelta(ball_[size_t(q)]);
    energy.probeFlip(ball_[size_t(q)]);
    if (acc < best) {
      best = acc;
      bestLen = q + 1;
    }
  }
  for (int q = 0; q < size; ++q) energy.probeFlip(ball_[size_t(q)]);
  cost = size / 8;
  return bestLen;
}

}  // namespace wt
