// anneal.cpp - subgraph simulated annealing (Xu & Kaplan 2008, section 4),
// the schedule and live control of section 6, and our polish (see anneal.h).
#include "wholetone/threshold/anneal.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "wholetone/core/detmath.h"

namespace wt {

namespace {

constexpr double kImprove = 1e-13;    // an improvement must beat float noise
constexpr int kPolishTries = 3;       // random subgraphs per vertex in a polish round
constexpr int kMaxPolishRounds = 60;  // full rounds per polish
constexpr int kMaxLocalRounds = 60;   // local rounds in a row
constexpr int kNumLambdas = 9;
constexpr int kMaxClusters = 24;
constexpr int kBallSize = 64;   // regions in a ball inversion
constexpr int kBallSeeds = 16;  // ball kicks around the largest regions
constexpr int kBallKick = 32;   // regions per ball kick
constexpr double kLambdas[kNumLambdas] = {0, -0.25, 0.25, -0.5, 0.5, -0.75, 0.75, -1, 1};
constexpr int kSwapScan = 1024;  // partners examined per swap search
constexpr uint64_t kStream = 0xda3e39cb94b95bdbULL;
constexpr double kSlopeStep = 2.0;   // multiplier change per sweep per unit of area error
constexpr int kScanDegree = 24;      // enumerateGray: members above this degree are hubs
constexpr double kColdRatio = 1e-4;  // work bound: the nominal schedule ends at T0 x this

std::string num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

const char* annealPhaseName(AnnealPhase p) {
  switch (p) {
    case AnnealPhase::Anneal: return "anneal";
    case AnnealPhase::Polish: return "polish";
    case AnnealPhase::Done: return "done";
  }
  return "done";
}

Status validateAnnealOptions(const AnnealOptions& o) {
  if (o.subgraph < 1 || o.subgraph > 8)
    return invalidArgument("subgraph = " + std::to_string(o.subgraph) + " is outside 1..8");
  if (!std::isfinite(o.initialTemperature) || o.initialTemperature <= 0)
    return invalidArgument("initial-temperature must be a finite number > 0, not " +
                           num(o.initialTemperature));
  if (!std::isfinite(o.cooling) || o.cooling <= 0 || o.cooling >= 1)
    return invalidArgument("cooling = " + num(o.cooling) + " is outside (0, 1)");
  if (o.patience < 1) return invalidArgument("patience must be >= 1");
  if (!std::isfinite(o.randomProposal) || o.randomProposal < 0 || o.randomProposal > 1)
    return invalidArgument("random-proposal = " + num(o.randomProposal) + " is outside [0, 1]");
  if (!std::isfinite(o.reheat) || o.reheat < 0)
    return invalidArgument("reheat = " + num(o.reheat) + " must be finite and >= 0");
  if (o.maxVisits < 0) return invalidArgument("max-visits must be >= 0 (0: no bound)");
  if (o.restarts < 0 || o.restarts > 1000)
    return invalidArgument("restarts = " + std::to_string(o.restarts) + " is outside 0..1000");
  return Status::ok();
}

Result<AnnealOptions> annealOptionsFrom(const ParamSet& p) {
  AnnealOptions o;
  o.algorithm =
      p.getChoice("algorithm") == "paper" ? AnnealAlgorithm::Paper : AnnealAlgorithm::Default;
  std::string unit = p.getChoice("temperature-unit");
  o.unit = unit == "regions"  ? TemperatureUnit::Regions
           : unit == "energy" ? TemperatureUnit::Energy
                              : TemperatureUnit::Typical;
  o.subgraph = p.getInt("subgraph");
  o.seed = uint64_t(p.get("seed"));
  o.initialTemperature = p.get("initial-temperature");
  o.cooling = p.get("cooling");
  o.patience = p.getInt("patience");
  o.randomProposal = p.get("random-proposal");
  o.reheat = p.get("reheat");
  o.restarts = p.getInt("restarts");
  o.maxVisits = int64_t(p.get("max-visits"));
  Status s = validateAnnealOptions(o);
  if (!s) return s;
  return o;
}

Status Annealer::init(const RegionGraph& g, const EnergyParams& energy,
                      const AnnealOptions& options) {
  WT_RETURN_IF_ERROR(validateAnnealOptions(options));
  WT_RETURN_IF_ERROR(energy_.init(g, energy));
  g_ = &g;
  opt_ = options;
  const size_t n = size_t(g.numRegions);
  fixed_.assign(n, -1);
  members_.assign(8, 0);
  codeDelta_.assign(256, 0.0);
  local_.assign(n, 0.0);
  inSub_.assign(n, 0);
  seen_.assign(n, 0);
  activeMark_.assign(n, 0);
  activeStamp_ = 0;
  active_.clear();
  nextActive_.clear();
  active_.reserve(n);
  nextActive_.reserve(n);
  external_.assign(8, 0.0);
  original_.assign(8, 0);
  adjMask_.assign(8, 0);
  pairGain_.assign(64, 0.0);
  queue_.assign(n, 0);
  parent_.assign(n, 0);
  ballSeen_.assign(n, 0);
  ballQueue_.assign(size_t(kBallSize), 0);
  ballStamp_ = 0;
  clusterMembers_.reserve(4 * n + kBallSeeds * kBallKick);
  kickMembers_.reserve(4 * n + kBallSeeds * kBallKick);
  clusterOffset_.reserve(kMaxClusters + kBallSeeds + 1);
  clusterSize_.assign(kMaxClusters + kBallSeeds, 0);
  candidates_.reserve(3 * n);
  stamp_ = 0;
  best_.assign(n, 0);
  runBest_.assign(n, 0);
  baseSeed_ = options.seed;
  steps_ = visits_ = 0;
  run_ = 0;
  haveBest_ = false;
  startRun();
  return Status::ok();
}

// Section 4: "We initialize the b_i randomly to black or white".
void Annealer::startRun() {
  rng_.reseed(baseSeed_, kStream + 2 * uint64_t(run_));
  Assignment& b = scratch_;
  b.resize(size_t(g_->numRegions));
  for (size_t i = 0; i < b.size(); ++i)
    b[i] = fixed_[i] >= 0 ? uint8_t(fixed_[i]) : uint8_t(rng_.coin() ? 1 : 0);
  energy_.setAssignment(b);
  runBest_ = energy_.assignment();
  runBestE_ = energy_.breakdown();
  if (!haveBest_ || runBestE_.total < bestE_.total) {
    best_ = runBest_;
    bestE_ = runBestE_;
    haveBest_ = true;
  }
  temperature_ = opt_.initialTemperature;
  sinceBest_ = 0;
  cooling_ = opt_.cooling;
  patience_ = opt_.patience;
  uphill_ = 0;
  areaSlope_ = 0;
  cursor_ = 0;
  roundLocal_ = false;
  fullRounds_ = localRounds_ = 0;
  runStartVisits_ = visits_;
  planSchedule();
  polishStage_ = 0;
  polishLinear_ = false;
  lambdaIdx_ = -1;
  kickIdx_ = -2;
  improvedThisRound_ = false;
  phase_ = AnnealPhase::Anneal;
  computeScale();
  setLinearArea();
}

// Default algorithm with C_area (ours): runs cycle through three ways of
// treating the kinked |S - T| while annealing - linearised with a multiplier
// until T < 30 then exact; exact throughout; linearised throughout - and the
// best run wins (no one way is best on every graph).
void Annealer::setLinearArea() {
  const int strategy = run_ % 3;
  linearUntil_ = strategy == 0 ? 30.0 : 0.0;
  linearArea_ = opt_.algorithm == AnnealAlgorithm::Default && energy_.areaWeight() > 0 &&
                phase_ == AnnealPhase::Anneal && strategy != 1 && temperature_ >= linearUntil_;
  if (!linearArea_) areaSlope_ = 0;
  energy_.setAreaSlope(linearArea_, areaSlope_);
}

// The work bound of the default algorithm (ours, see anneal.h): when N x
// the schedule's nominal length would exceed the annealing share of
// max-visits, the schedule is compressed by f = share / (N x nominal):
// cooling^(1/f) per sweep and patience x f, so the run still goes from T0
// to T0 / 10^4 (hot to cold) within the bound.
void Annealer::planSchedule() {
  cooling_ = opt_.cooling;
  patience_ = opt_.patience;
  annealBudget_ = 0;
  if (opt_.algorithm != AnnealAlgorithm::Default || opt_.maxVisits <= 0) return;
  annealBudget_ = opt_.maxVisits - opt_.maxVisits / 4;
  const double nominal = nominalSweeps(opt_);
  const double work = nominal * double(g_->numRegions);
  if (work <= double(annealBudget_)) return;
  const double f = double(annealBudget_) / work;
  cooling_ = det::pow(opt_.cooling, 1.0 / f);
  patience_ = std::max(1, int(double(opt_.patience) * f + 0.5));
}

double nominalSweeps(const AnnealOptions& o) {
  return std::ceil(det::log(kColdRatio) / det::log(o.cooling)) + double(o.patience);
}

void Annealer::computeScale() {
  switch (opt_.unit) {
    case TemperatureUnit::Typical: scale_ = energy_.typicalDelta() / 100.0; break;
    case TemperatureUnit::Regions: scale_ = 1.0 / double(g_->numRegions); break;
    case TemperatureUnit::Energy: scale_ = 1.0; break;
  }
  if (!(scale_ > 0)) scale_ = 1e-12;
}

// Section 4: "Given a vertex ..., we generate a connected subgraph containing
// that vertex" - grown by adding random free neighbours of random members.
int Annealer::growSubgraph(int v, int k) {
  int m = 0;
  members_[size_t(m++)] = v;
  inSub_[size_t(v)] = 1;
  for (int attempts = 0; m < k && attempts < 8 * k; ++attempts) {
    int u = members_[rng_.below(uint32_t(m))];
    int deg = g_->degree(u);
    if (deg == 0) continue;
    int w = g_->adjNeighbour[size_t(g_->adjOffset[size_t(u)]) + rng_.below(uint32_t(deg))];
    if (inSub_[size_t(w)] || fixed_[size_t(w)] >= 0) continue;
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
uint32_t Annealer::enumerateGray(int m, double& bestDelta) {
  const Assignment& b = energy_.assignment();
  for (int q = 0; q < m; ++q) {
    inSub_[size_t(members_[size_t(q)])] = uint8_t(q + 1);
    adjMask_[size_t(q)] = 0;
    for (int q2 = 0; q2 < m; ++q2) pairGain_[size_t(q * 8 + q2)] = 0.0;
  }
  uint32_t hubs = 0;
  for (int q = 0; q < m; ++q) {
    const int r = members_[size_t(q)];
    const int k0 = g_->adjOffset[size_t(r)], k1 = g_->adjOffset[size_t(r) + 1];
    if (k1 - k0 > kScanDegree) {
      hubs |= 1u << q;
      continue;
    }
    for (int k = k0; k < k1; ++k) {
      const int s = inSub_[size_t(g_->adjNeighbour[size_t(k)])];
      if (!s) continue;
      const int q2 = s - 1;
      const double gk = energy_.adjGain(k);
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
    const int* lo = g_->adjNeighbour.data() + g_->adjOffset[size_t(r)];
    const int* hi = g_->adjNeighbour.data() + g_->adjOffset[size_t(r) + 1];
    for (uint32_t h2 = h & (h - 1); h2; h2 &= h2 - 1) {
      const int q2 = __builtin_ctz(h2);
      const int* it = std::lower_bound(lo, hi, members_[size_t(q2)]);
      if (it == hi || *it != members_[size_t(q2)]) continue;
      const double gk = energy_.adjGain(int(it - g_->adjNeighbour.data()));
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
    double e = energy_.localDelta(r);
    for (uint32_t mask = adjMask_[size_t(q)]; mask; mask &= mask - 1) {
      const int q2 = __builtin_ctz(mask);
      double& gk = pairGain_[size_t(q * 8 + q2)];
      if (original_[size_t(q2)] != br) gk = -gk;
      e -= gk;
    }
    external_[size_t(q)] = e;
  }

  const bool withArea = energy_.areaWeight() > 0, withGroup = energy_.hasGroup();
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
        d += energy_.decisionAreaDeltaAs(r, cq, shift);
        shift += cq ? -g_->area[size_t(r)] : g_->area[size_t(r)];
      }
      if (withGroup) {
        d += energy_.groupDeltaAs(r, cq);
        energy_.groupProbe(r, cq);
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
    energy_.groupProbe(members_[size_t(q)], uint8_t(original_[size_t(q)] ^ 1u));
  }
  return bestCode;
}

double Annealer::checkEnumeration(int v) {
  if (!g_ || v < 0 || v >= g_->numRegions || fixed_[size_t(v)] >= 0) return 0.0;
  const bool linear = linearArea_;
  energy_.setAreaSlope(false, 0);
  const int m = growSubgraph(v, opt_.subgraph);
  double bestDelta = 0;
  enumerateGray(m, bestDelta);
  const Assignment start = energy_.assignment();
  const double e0 = energy_.fromScratch(start).total;
  double worst = 0;
  for (uint32_t code = 1; code < (1u << m); ++code) {
    Assignment f = start;
    for (int q = 0; q < m; ++q)
      if (code & (1u << q)) f[size_t(members_[size_t(q)])] ^= 1;
    worst = std::max(worst, std::fabs(codeDelta_[code] - (energy_.fromScratch(f).total - e0)));
  }
  energy_.setAreaSlope(linear, areaSlope_);
  return worst;
}

void Annealer::applyCode(int m, uint32_t code) {
  for (int bit = 0; bit < m; ++bit)
    if (code & (1u << bit)) flipRegion(members_[size_t(bit)]);
  updateBest();
}

void Annealer::sweepVisit(int v, double temperature) {
  if (fixed_[size_t(v)] >= 0) return;
  int m = growSubgraph(v, opt_.subgraph);
  double d;
  uint32_t code = enumerateGray(m, d);
  const uint32_t ncodes = 1u << m;
  // "We also sometimes choose one of the other combinations".
  if (ncodes > 2 && opt_.randomProposal > 0 && rng_.uniform() < opt_.randomProposal) {
    uint32_t c = 1 + rng_.below(ncodes - 2);
    if (c >= code) ++c;
    code = c;
    d = codeDelta_[c];
  }
  // Metropolis at temperature T (in the chosen unit).
  bool accept = d <= 0;
  if (!accept && temperature > 0) {
    double x = -d / (temperature * scale_);
    accept = x > -700 && rng_.uniform() < det::exp(x);
  }
  if (accept) {
    if (d > 0) ++uphill_;
    applyCode(m, code);
  }
}

bool Annealer::polishVisit(int v) {
  if (fixed_[size_t(v)] >= 0) return false;
  bool improved = false;
  for (int t = 0; t < kPolishTries; ++t) {
    int m = growSubgraph(v, opt_.subgraph);
    double d;
    uint32_t code = enumerateGray(m, d);
    if (d < -kImprove) {
      applyCode(m, code);
      improved = true;
    }
  }
  return improved;
}

// The delta of flipping i without its C_area part, O(1).
double Annealer::localPart(int i) const { return energy_.localDelta(i) + energy_.groupDelta(i); }

// Area-preserving swap (ours): v changes colour together with the free
// region of the opposite colour that minimises the separable estimate
// local_v + local_j + C_area shift; the pair is then evaluated exactly.
bool Annealer::swapVisit(int v) {
  if (fixed_[size_t(v)] >= 0) return false;
  const Assignment& b = energy_.assignment();
  const int n = g_->numRegions;
  const int64_t av = b[size_t(v)] ? -g_->area[size_t(v)] : g_->area[size_t(v)];
  int scan = n < kSwapScan ? n : kSwapScan;
  int start = n <= kSwapScan ? 0 : int(rng_.below(uint32_t(n)));
  double bestScore = INFINITY;
  int bestJ = -1;
  for (int s = 0; s < scan; ++s) {
    int j = start + s;
    if (j >= n) j -= n;
    if (j == v || fixed_[size_t(j)] >= 0 || b[size_t(j)] == b[size_t(v)]) continue;
    int64_t aj = b[size_t(j)] ? -g_->area[size_t(j)] : g_->area[size_t(j)];
    double score = localPart(j) + energy_.areaShiftDelta(av + aj);
    if (score < bestScore) {
      bestScore = score;
      bestJ = j;
    }
  }
  if (bestJ < 0 || localPart(v) + bestScore >= -kImprove) return false;
  double d1 = energy_.delta(v);
  energy_.probeFlip(v);
  double d2 = energy_.delta(bestJ);
  energy_.probeFlip(v);
  if (d1 + d2 >= -kImprove) return false;
  flipRegion(v);
  flipRegion(bestJ);
  updateBest();
  return true;
}

// Component flip (ours): the connected single-coloured component of free
// regions containing v changes colour as a whole (removes domain walls that
// subgraph moves cannot shrink). Each component is examined once per round.
bool Annealer::componentVisit(int v, int64_t& cost) {
  cost = 1;
  if (fixed_[size_t(v)] >= 0 || seen_[size_t(v)] == stamp_) return false;
  const Assignment& b = energy_.assignment();
  const uint8_t colour = b[size_t(v)];
  int head = 0, tail = 0;
  queue_[size_t(tail++)] = v;
  seen_[size_t(v)] = stamp_;
  while (head < tail) {
    int u = queue_[size_t(head++)];
    for (int k = g_->adjOffset[size_t(u)]; k < g_->adjOffset[size_t(u) + 1]; ++k) {
      int w = g_->adjNeighbour[size_t(k)];
      if (seen_[size_t(w)] == stamp_ || fixed_[size_t(w)] >= 0 || b[size_t(w)] != colour) continue;
      seen_[size_t(w)] = stamp_;
      queue_[size_t(tail++)] = w;
    }
  }
  cost = tail;
  double d = 0;
  for (int q = 0; q < tail; ++q) {
    d += energy_.decisionDelta(queue_[size_t(q)]);
    energy_.probeFlip(queue_[size_t(q)]);
  }
  for (int q = 0; q < tail; ++q) energy_.probeFlip(queue_[size_t(q)]);
  if (d >= -kImprove) return false;
  for (int q = 0; q < tail; ++q) flipRegion(queue_[size_t(q)]);
  updateBest();
  return true;
}

// Complement (ours): every free region changes colour. C_alike and C_opp
// are invariant without fixes; C_col and C_area decide. O(N + E).
bool Annealer::complementVisit() {
  const int n = g_->numRegions;
  double d = 0;
  for (int i = 0; i < n; ++i)
    if (fixed_[size_t(i)] < 0) {
      d += energy_.decisionDelta(i);
      energy_.probeFlip(i);
    }
  for (int i = 0; i < n; ++i)
    if (fixed_[size_t(i)] < 0) energy_.probeFlip(i);
  if (d >= -kImprove) return false;
  for (int i = 0; i < n; ++i)
    if (fixed_[size_t(i)] < 0) flipRegion(i);
  updateBest();
  return true;
}

// Ball inversion (ours): the free regions around v in breadth-first order
// are inverted one by one (boundaries inside the ball keep their state) and
// the best prefix of up to kBallSize regions is applied if it lowers the
// exact energy. Finds improving inversions of textured objects (internal
// contrast kept, border changed) that no subgraph move reaches.
bool Annealer::ballVisit(int v, int64_t& cost) {
  cost = 0;
  if (fixed_[size_t(v)] >= 0) return false;
  if (++ballStamp_ == 0) {
    std::fill(ballSeen_.begin(), ballSeen_.end(), 0u);
    ballStamp_ = 1;
  }
  int head = 0, tail = 0;
  ballQueue_[size_t(tail++)] = v;
  ballSeen_[size_t(v)] = ballStamp_;
  double acc = 0, best = -kImprove;
  int bestLen = 0;
  while (head < tail && head < kBallSize) {
    int u = ballQueue_[size_t(head++)];
    acc += energy_.decisionDelta(u);
    energy_.probeFlip(u);
    if (acc < best) {
      best = acc;
      bestLen = head;
    }
    for (int k = g_->adjOffset[size_t(u)]; k < g_->adjOffset[size_t(u) + 1] && tail < kBallSize;
         ++k) {
      int w = g_->adjNeighbour[size_t(k)];
      if (ballSeen_[size_t(w)] == ballStamp_ || fixed_[size_t(w)] >= 0) continue;
      ballSeen_[size_t(w)] = ballStamp_;
      ballQueue_[size_t(tail++)] = w;
    }
  }
  for (int q = 0; q < head; ++q) energy_.probeFlip(ballQueue_[size_t(q)]);
  cost = head / 8;
  if (bestLen == 0) return false;
  for (int q = 0; q < bestLen; ++q) flipRegion(ballQueue_[size_t(q)]);
  updateBest();
  return true;
}

void Annealer::updateBest() {
  double v = energy_.value();
  if (v < runBestE_.total - kImprove) {
    runBest_ = energy_.assignment();
    runBestE_ = energy_.breakdown();
    sinceBest_ = 0;
    if (v < bestE_.total) {
      best_ = runBest_;
      bestE_ = runBestE_;
    }
  }
}

void Annealer::refreshBest() {
  // Energies changed (weights, target, fixes): re-evaluate the bests.
  scratchE_ = energy_.fromScratch(runBest_);
  runBestE_ = scratchE_;
  bestE_ = energy_.fromScratch(best_);
  double v = energy_.value();
  if (v < runBestE_.total) {
    runBest_ = energy_.assignment();
    runBestE_ = energy_.breakdown();
  }
  if (runBestE_.total < bestE_.total) {
    best_ = runBest_;
    bestE_ = runBestE_;
  }
}

void Annealer::endRun() {
  if (runBestE_.total < bestE_.total) {
    best_ = runBest_;
    bestE_ = runBestE_;
  }
  // Restarts pay off with C_area (the portfolio of area treatments); without
  // it one run plus the polish is as good on our test graphs.
  const int extraRuns = energy_.areaWeight() > 0 ? opt_.restarts : 0;
  if (opt_.algorithm == AnnealAlgorithm::Default && run_ < extraRuns) {
    ++run_;
    startRun();
    return;
  }
  phase_ = AnnealPhase::Done;
}

Progress Annealer::step(int64_t budget) {
  const int n = g_ ? g_->numRegions : 0;
  while (budget > 0 && phase_ != AnnealPhase::Done && n > 0) {
    if (phase_ == AnnealPhase::Anneal) {
      // Section 6: every temperature change visits all vertices.
      sweepVisit(cursor_, temperature_);
      ++visits_;
      --budget;
      if (++cursor_ < n) continue;
      cursor_ = 0;
      energy_.refreshLocal();  // bounds the running deltas' drift, O(N + E)
      temperature_ *= cooling_;
      if (linearArea_ && temperature_ < linearUntil_) {
        linearArea_ = false;
        energy_.setAreaSlope(false, 0);
      }
      if (linearArea_) {
        // Dual ascent on the multiplier of S = T_area (ours, see anneal.h).
        double err = double(energy_.blackArea()) / double(g_->totalArea()) - energy_.targetArea();
        areaSlope_ = std::min(1.0, std::max(-1.0, areaSlope_ + kSlopeStep * err));
        energy_.setAreaSlope(true, areaSlope_);
      }
      ++steps_;
      ++sinceBest_;
      // Default algorithm: the best must survive `patience` *cold* steps;
      // while more than 5% of the visits of a sweep still accept an uphill
      // move the system is hot and the count restarts (ours: with T0 = 100
      // the paper's rule can stop while the best survives hot steps).
      if (opt_.algorithm == AnnealAlgorithm::Default && uphill_ * 20 > int64_t(n)) sinceBest_ = 0;
      uphill_ = 0;
      // Default algorithm: the work bound ends the annealing (see anneal.h).
      const bool bound = annealBudget_ > 0 && visits_ - runStartVisits_ >= annealBudget_;
      if (sinceBest_ >= patience_ || bound) {
        if (opt_.algorithm == AnnealAlgorithm::Paper) {
          endRun();
        } else {
          // Polish from the run's best, with the exact energy.
          linearArea_ = false;
          energy_.setAreaSlope(false, 0);
          energy_.setAssignment(runBest_);
          phase_ = AnnealPhase::Polish;
          lambdaIdx_ = -1;
          fullRounds_ = localRounds_ = 0;
          beginRound(false);
        }
      }
    } else {  // Polish: zero temperature; stages 0 subgraphs, 1 components, 2 swaps.
      if (opt_.maxVisits > 0 && visits_ - runStartVisits_ >= opt_.maxVisits) {
        endRun();  // the work bound (see anneal.h)
        continue;
      }
      const int size = roundLocal_ ? int(active_.size()) : n;
      if (size == 0) {
        endPolishRound();
        continue;
      }
      const int v = roundLocal_ ? active_[size_t(cursor_)] : cursor_;
      int64_t cost = 1;
      bool improved = false;
      if (polishStage_ == 0) {
        improved = polishVisit(v);
      } else if (polishStage_ == 1) {
        if (cursor_ == 0 && !roundLocal_) improved = complementVisit();
        improved = componentVisit(v, cost) || improved;
        int64_t ballCost = 0;
        improved = ballVisit(v, ballCost) || improved;
        cost += ballCost;
      } else {
        improved = swapVisit(v);
        cost = 1 + (n < kSwapScan ? n : kSwapScan) / 256;
      }
      if (improved) improvedThisRound_ = true;
      visits_ += cost;
      budget -= cost;
      if (++cursor_ < size) continue;
      cursor_ = 0;
      if (polishStage_ == 0) {
        polishStage_ = 1;
        ++stamp_;
        continue;
      }
      if (polishStage_ == 1 && energy_.areaWeight() > 0 && !polishLinear_) {
        polishStage_ = 2;
        continue;
      }
      endPolishRound();
    }
  }
  return progress();
}

// Polish rounds (ours): a full round visits every vertex; after a round
// that improved something, local rounds visit only the regions changed in
// the previous round and their neighbours (at zero temperature nothing else
// can have gained a move) until a local round improves nothing; then a full
// round confirms convergence. A kick's repair is local only (outside the
// kicked cluster the assignment is the converged run best). So a round's
// cost is proportional to what changed, not to N.
void Annealer::resetChanges() {
  nextActive_.clear();
  if (++activeStamp_ == 0) {
    std::fill(activeMark_.begin(), activeMark_.end(), 0u);
    activeStamp_ = 1;
  }
}

void Annealer::beginRound(bool local) {
  roundLocal_ = local;
  if (local) active_.swap(nextActive_);
  resetChanges();
  cursor_ = 0;
  polishStage_ = 0;
  improvedThisRound_ = false;
  if (!local) energy_.refreshLocal();
}

void Annealer::endPolishRound() {
  const bool improved = improvedThisRound_ && !nextActive_.empty();
  if (roundLocal_) {
    if (improved && ++localRounds_ < kMaxLocalRounds) {
      beginRound(true);
    } else if (kickIdx_ >= 0) {
      nextPolish();
    } else {
      localRounds_ = 0;
      beginRound(false);
    }
    return;
  }
  if (!improved || ++fullRounds_ >= kMaxPolishRounds) {
    nextPolish();
    return;
  }
  localRounds_ = 0;
  beginRound(true);
}

// Every flip of the optimiser: in the polish, the region and its
// neighbours join the next local round.
void Annealer::flipRegion(int r) {
  energy_.flip(r);
  if (phase_ != AnnealPhase::Polish) return;
  auto mark = [&](int x) {
    if (activeMark_[size_t(x)] == activeStamp_ || fixed_[size_t(x)] >= 0) return;
    activeMark_[size_t(x)] = activeStamp_;
    nextActive_.push_back(x);
  };
  mark(r);
  for (int k = g_->adjOffset[size_t(r)]; k < g_->adjOffset[size_t(r) + 1]; ++k)
    mark(g_->adjNeighbour[size_t(k)]);
}

// After an exact polish has converged: with C_area, explore other trade-offs
// between local energy and black area (ours): from the run's best, quench
// with C_area linearised at slope mu (one of kLambdas), then repair with the
// exact energy (subgraphs, components, swaps); the best over all mu is kept
// (updateBest). Subgraph moves alone cannot make the exchanges the exact
// optimum sometimes needs: many small local gains paid for by one costly
// area-restoring cluster.
void Annealer::nextPolish() {
  fullRounds_ = localRounds_ = 0;
  if (polishLinear_) {  // linear quench done: repair with the exact energy
    polishLinear_ = false;
    energy_.setAreaSlope(false, 0);
    beginRound(false);
    return;
  }
  if (energy_.areaWeight() > 0 && lambdaIdx_ + 1 < kNumLambdas) {
    ++lambdaIdx_;
    energy_.setAssignment(runBest_);
    polishLinear_ = true;
    energy_.setAreaSlope(true, kLambdas[lambdaIdx_]);
    beginRound(false);
    return;
  }
  if (kickIdx_ == -2) buildClusters();
  while (kickIdx_ + 1 < 3 * numClusters_) {
    ++kickIdx_;
    // Kick: paint one cluster black or white, or invert it, then repair with
    // the exact polish.
    energy_.setAssignment(runBest_);
    resetChanges();  // the kick's flips fill the change list
    const int c = kickIdx_ / 3, kind = kickIdx_ % 3;
    bool changed = false;
    for (int q = clusterOffset_[size_t(c)]; q < clusterOffset_[size_t(c) + 1]; ++q) {
      int r = clusterMembers_[size_t(q)];
      if (kind == 2 || energy_.assignment()[size_t(r)] != uint8_t(kind)) {
        flipRegion(r);
        changed = true;
      }
    }
    if (changed) {
      updateBest();
      beginRound(true);
      return;
    }
  }
  endRun();
}

// Clusters for the kicks (ours): connected groups of free regions joined by
// boundaries of colour distance below 0.05, 0.1 and 0.2 (coarser and coarser
// objects), keeping the kMaxClusters largest by area among those of at least
// two regions and 0.5% of the image. An exchange such as "many small regions
// turn white and one object turns black" is out of reach of subgraph moves
// (it needs one large uphill step); painting the object and repairing finds
// it.
void Annealer::buildClusters() {
  const int n = g_->numRegions;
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
    for (const auto& e : g_->edges) {
      if (e.d >= thresholds[t] || fixed_[size_t(e.a)] >= 0 || fixed_[size_t(e.b)] >= 0) continue;
      int a = find(e.a), b = find(e.b);
      if (a != b) parent_[size_t(a < b ? b : a)] = a < b ? a : b;
    }
    // Root -> size and area, accumulated in queue_ (size) and local_ (area).
    for (int i = 0; i < n; ++i) {
      queue_[size_t(i)] = 0;
      local_[size_t(i)] = 0;
    }
    for (int i = 0; i < n; ++i) {
      if (fixed_[size_t(i)] >= 0) continue;
      int r = find(i);
      queue_[size_t(r)]++;
      local_[size_t(r)] += double(g_->area[size_t(i)]);
    }
    for (int i = 0; i < n; ++i)
      if (queue_[size_t(i)] >= 2 && local_[size_t(i)] >= 0.005 * double(g_->totalArea()) &&
          queue_[size_t(i)] < n)
        candidates_.push_back({local_[size_t(i)], t, i});
    // Members of this threshold's candidates, stored now (parent_ changes).
    for (auto& cand : candidates_) {
      if (cand.threshold != t) continue;
      cand.offset = int(clusterMembers_.size());
      for (int i = 0; i < n; ++i)
        if (fixed_[size_t(i)] < 0 && find(i) == cand.root) clusterMembers_.push_back(i);
      cand.end = int(clusterMembers_.size());
    }
  }
  std::sort(candidates_.begin(), candidates_.end(), [](const Cluster& a, const Cluster& b) {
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
    if (g_->area[size_t(a)] != g_->area[size_t(b)])
      return g_->area[size_t(a)] > g_->area[size_t(b)];
    return a < b;
  });
  if (++ballStamp_ == 0) {
    std::fill(ballSeen_.begin(), ballSeen_.end(), 0u);
    ballStamp_ = 1;
  }
  for (int sidx = 0; sidx < seeds; ++sidx) {
    const int v = parent_[size_t(sidx)];
    if (fixed_[size_t(v)] >= 0) continue;
    ++ballStamp_;
    int head = 0, tail = 0;
    ballQueue_[size_t(tail++)] = v;
    ballSeen_[size_t(v)] = ballStamp_;
    while (head < tail) {
      int u = ballQueue_[size_t(head++)];
      for (int k = g_->adjOffset[size_t(u)]; k < g_->adjOffset[size_t(u) + 1] && tail < kBallKick;
           ++k) {
        int w = g_->adjNeighbour[size_t(k)];
        if (ballSeen_[size_t(w)] == ballStamp_ || fixed_[size_t(w)] >= 0) continue;
        ballSeen_[size_t(w)] = ballStamp_;
        ballQueue_[size_t(tail++)] = w;
      }
    }
    if (tail < 2) continue;
    for (int q = 0; q < tail; ++q) clusterMembers_.push_back(ballQueue_[size_t(q)]);
    clusterSize_[size_t(numClusters_)] = tail;
    ++numClusters_;
    clusterOffset_.push_back(int(clusterMembers_.size()));
  }
  kickIdx_ = -1;
}

Progress Annealer::progress() const {
  Progress p;
  p.temperature = temperature_;
  p.current = energy_.breakdown();
  p.best = bestE_;
  p.steps = steps_;
  p.visits = visits_;
  p.sinceBest = sinceBest_;
  p.run = run_;
  p.phase = phase_;
  p.done = phase_ == AnnealPhase::Done;
  return p;
}

// Section 6: "each adjustment causes a small increase in annealing temperature".
void Annealer::reheat() {
  temperature_ += opt_.reheat;
  sinceBest_ = 0;
  runStartVisits_ = visits_;  // a live change gets a fresh work bound
  if (phase_ != AnnealPhase::Anneal) {
    if (phase_ == AnnealPhase::Polish) energy_.setAssignment(runBest_);
    phase_ = AnnealPhase::Anneal;
    cursor_ = 0;
  }
  polishStage_ = 0;
  polishLinear_ = false;
  lambdaIdx_ = -1;
  kickIdx_ = -2;
  setLinearArea();
}

Status Annealer::setWeights(const Weights& w) {
  if (!g_) return invalidArgument("annealer: not initialised");
  WT_RETURN_IF_ERROR(energy_.setWeights(w));
  energy_.setAssignment(energy_.assignment());
  computeScale();
  refreshBest();
  reheat();
  return Status::ok();
}

Status Annealer::setTargetArea(double t) {
  if (!g_) return invalidArgument("annealer: not initialised");
  WT_RETURN_IF_ERROR(energy_.setTargetArea(t));
  refreshBest();
  reheat();
  return Status::ok();
}

Status Annealer::setLiveOptions(const AnnealOptions& o) {
  if (!g_) return invalidArgument("annealer: not initialised");
  WT_RETURN_IF_ERROR(validateAnnealOptions(o));
  opt_.subgraph = o.subgraph;
  opt_.cooling = o.cooling;
  opt_.patience = o.patience;
  opt_.randomProposal = o.randomProposal;
  opt_.reheat = o.reheat;
  opt_.unit = o.unit;
  opt_.restarts = o.restarts;
  opt_.maxVisits = o.maxVisits;
  computeScale();
  planSchedule();  // the current run's cooling, patience and work bound
  reheat();
  return Status::ok();
}

Status Annealer::fix(int region, FixValue v) {
  if (!g_) return invalidArgument("annealer: not initialised");
  if (region < 0 || region >= g_->numRegions)
    return invalidArgument("fix: region " + std::to_string(region) + " is outside 0.." +
                           std::to_string(g_->numRegions - 1));
  if (v != FixValue::Free && v != FixValue::White && v != FixValue::Black)
    return invalidArgument("fix: value must be black, white or free");
  fixed_[size_t(region)] = int8_t(v);
  if (v != FixValue::Free) {
    uint8_t want = uint8_t(v);
    if (energy_.assignment()[size_t(region)] != want) energy_.flip(region);
    best_[size_t(region)] = want;
    runBest_[size_t(region)] = want;
  }
  refreshBest();
  reheat();
  return Status::ok();
}

Status Annealer::restoreBest(const Assignment& a) {
  if (!g_) return invalidArgument("annealer: not initialised");
  if (a.size() != size_t(g_->numRegions))
    return invalidArgument("assignment has " + std::to_string(a.size()) +
                           " values but the graph has " + std::to_string(g_->numRegions) +
                           " regions");
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] > 1)
      return invalidArgument("assignment value " + std::to_string(int(a[i])) + " of region " +
                             std::to_string(i) + " is not 0 (white) or 1 (black)");
    if (fixed_[i] >= 0 && a[i] != uint8_t(fixed_[i]))
      return invalidArgument("assignment gives fixed region " + std::to_string(i) +
                             " the other colour");
  }
  energy_.setAssignment(a);
  best_ = a;
  runBest_ = a;
  bestE_ = runBestE_ = energy_.breakdown();
  haveBest_ = true;
  sinceBest_ = 0;
  phase_ = AnnealPhase::Done;
  return Status::ok();
}

FixValue Annealer::fixed(int region) const {
  if (region < 0 || size_t(region) >= fixed_.size()) return FixValue::Free;
  return FixValue(fixed_[size_t(region)]);
}

Status Annealer::restart(uint64_t seed) {
  if (!g_) return invalidArgument("annealer: not initialised");
  baseSeed_ = seed;
  opt_.seed = seed;
  steps_ = visits_ = 0;
  run_ = 0;
  haveBest_ = false;
  startRun();
  return Status::ok();
}

}  // namespace wt
