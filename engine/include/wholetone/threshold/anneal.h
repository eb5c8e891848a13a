// anneal.h - the subgraph simulated annealer with live control (Xu & Kaplan
// 2008, sections 4 and 6).
//
// Paper algorithm ("algorithm" = paper): random initial assignment from the
// seed; each temperature step visits every vertex once; for a vertex, a
// random connected subgraph of up to k free regions containing it is grown
// (random free neighbours of random members), all 2^k colourings are
// enumerated in Gray-code order (one region flips per step; a member's delta
// is split into its outside part - its running single-flip delta
// Energy::localDelta, O(1), minus its boundaries to other members, which are
// found without scanning high-degree "hub" regions - and its few boundaries
// to other members, so a step costs O(k)) and the lowest-energy
// colouring other than the current one is proposed (with probability
// "random-proposal" a uniformly random other colouring instead); Metropolis
// acceptance at temperature T. T starts at "initial-temperature" (100), is
// multiplied by "cooling" (0.99) after each sweep, and the run stops when the
// best assignment has survived "patience" (200) temperature changes.
//
// Temperature unit ("temperature-unit"): our energies are normalised to
// [0, 1], so T must be measured against something.
//   typical (default): T = 100 means one "typical delta" D, the mean over
//       regions of the summed absolute contributions of every term to a
//       single flip (Energy::typicalDelta, assignment-independent); a move
//       of cost x is accepted with probability exp(-100 x / (T D)). At T0 =
//       100 typical uphill moves pass with probability 1/e; on BSDS graphs
//       the best keeps improving down to T ~ 0.2 and the system freezes
//       there (see `threshold --trace`): hot start, steady improvement,
//       convergence after ~600-900 sweeps. (Measured: unit D/10 starts
//       hotter but ends worse at the same cooling; D/1000 starts frozen.)
//   regions: energy x number of regions (T0 = 100 is 100 x a 1/N flip).
//   energy: the raw normalised energy.
// Default algorithm ("algorithm" = default), ours on top of the paper's:
//  - the survival count restarts while more than 5% of a sweep's visits
//    still accept an uphill move (the paper's rule can stop while hot);
//  - with w_area > 0, C_area may be linearised while annealing (slope =
//    a Lagrange multiplier for S = T_area, updated by dual ascent after
//    every sweep), which lets local moves see past the |S - T| kink;
//  - polish from the run's best at zero temperature: rounds with several
//    random subgraphs per vertex, flips of whole connected single-coloured
//    components and of the complement, ball inversions (the best
//    breadth-first prefix of up to 48 regions around each vertex inverted:
//    internal boundaries keep their state), and with w_area > 0
//    area-preserving swaps (one region turns black, another white), until a
//    full round over every region improves nothing (at most 60 full rounds);
//    between full rounds, "local" rounds visit only the regions changed in
//    the previous round and their neighbours (at most 60 in a row), so the
//    polish costs in proportion to what changes, not N per round; then,
//    with w_area > 0, nine multipliers mu:
//    quench with C_area linearised at slope mu, repair with the exact
//    energy; then kicks: colour-coherent clusters (boundaries d < 0.05, 0.1,
//    0.2; the 12 largest) painted black, white or inverted, and balls of 32
//    regions around the 8 largest regions inverted, each followed by up to
//    local rounds of the exact polish starting from the kicked regions
//    (exchanges like "many small regions turn white, one object turns
//    black" need one large uphill step that no subgraph move makes);
//  - with w_area > 0, "restarts" (default 3) extra runs from derived
//    seeds, cycling through linearised-then-exact (until T < 30), exact,
//    and linearised area, each with the full polish; the best run wins.
//  - the work bound "max-visits" (default 10,000,000 region visits per
//    run; 0 = none): the schedule's nominal length is S = ceil(ln 10^-4 /
//    ln cooling) + patience sweeps (T0 down to T0 / 10^4, then the patience;
//    1,117 for 0.99 and 200). When N x S exceeds the annealing share B =
//    3/4 x max-visits, the schedule is compressed by f = B / (N S): cooling
//    becomes cooling^(1/f) and patience round(patience x f) (>= 1), so the
//    run still goes hot to cold within B; annealing also ends when the run
//    has made B visits, and the polish ends when the run has made
//    max-visits (plus at most one visit's cost). Graphs up to ~6,700 regions
//    (typical photos) are unaffected; e.g. 70,000 one-pixel regions anneal
//    at most 107 sweeps at cooling 0.900 with patience 19. The bound counts visits,
//    never time, so results do not depend on machine speed. A live change
//    (reheat) starts a fresh bound; restarts each get their own.
// The best assignment is always judged by the exact energy.
//
// Live control: step(budget) performs at most `budget` region visits (one
// visit = one subgraph enumeration or one swap search; a deterministic unit,
// so results never depend on wall time) and returns a Progress value; it
// allocates nothing. setWeights / setTargetArea / setLiveOptions take effect
// immediately, re-evaluate the best, raise T by "reheat" and resume the
// annealing if it had finished. The live options are the ones the registry
// marks "live" in group "anneal": subgraph size, cooling, patience, random
// proposals, reheat, temperature unit, restarts and the work bound (the
// current run's schedule is planned again from them); the others (seed,
// algorithm, initial temperature) need a new run (init or restart). fix(region, Black|White|Free)
// pins a region (in the current and the best assignment); fixed regions never flip. restart(seed)
// starts over with a new random assignment.
//
// Determinism: only wt::Pcg32 and det::exp; same graph, parameters and seed
// give the identical assignment natively and in wasm.
// Complexity: one visit O(2^k k + k (small degree) + k^2 log(hub degree));
// one sweep O(N 2^k k + E) (the running deltas are refreshed from scratch
// once per sweep); an accepted move O(sum of its members' degrees). The
// default algorithm is bounded by (1 + restarts) x max-visits visits.
// Memory: O(N + E). The Annealer keeps a pointer to the graph: the graph
// must outlive it. Bad input: InvalidArgument (ids out of range, weights,
// sizes outside 1..8, options out of range).
#pragma once

#include <cstdint>
#include <vector>

#include "wholetone/core/params.h"
#include "wholetone/core/rng.h"
#include "wholetone/core/status.h"
#include "wholetone/threshold/energy.h"
#include "wholetone/threshold/region_graph.h"

namespace wt {

enum class AnnealAlgorithm { Default = 0, Paper = 1 };
enum class TemperatureUnit { Typical = 0, Regions = 1, Energy = 2 };
enum class FixValue { Free = -1, White = 0, Black = 1 };

struct AnnealOptions {
  AnnealAlgorithm algorithm = AnnealAlgorithm::Default;
  TemperatureUnit unit = TemperatureUnit::Typical;
  int subgraph = 4;  // k, 1..8
  uint64_t seed = 1;
  double initialTemperature = 100;
  double cooling = 0.99;
  int patience = 200;            // stop when the best survived this many T changes
  double randomProposal = 0.05;  // probability of proposing a random other colouring
  double reheat = 5;             // temperature added by a live change
  int restarts = 0;              // default algorithm: extra runs from derived seeds
  int64_t maxVisits = 10000000;  // default algorithm: work bound per run (0: none)
};
Status validateAnnealOptions(const AnnealOptions& o);
// The schedule's nominal length in sweeps: T0 to T0 x 10^-4 at `cooling`,
// plus `patience` (1,117 for the paper's 0.99 and 200).
double nominalSweeps(const AnnealOptions& o);
// From registry group "anneal"; validated.
Result<AnnealOptions> annealOptionsFrom(const ParamSet& params);

enum class AnnealPhase { Anneal = 0, Polish = 1, Done = 2 };
const char* annealPhaseName(AnnealPhase p);  // "anneal", "polish", "done"

struct Progress {
  double temperature = 0;  // in the chosen unit
  EnergyBreakdown current, best;
  int64_t steps = 0;      // temperature changes (sweeps) so far, all runs
  int64_t visits = 0;     // region visits so far
  int64_t sinceBest = 0;  // temperature changes the best has survived
  int run = 0;            // 0-based index of the current run (restarts)
  AnnealPhase phase = AnnealPhase::Anneal;
  bool done = false;
};

class Annealer {
 public:
  Status init(const RegionGraph& g, const EnergyParams& energy, const AnnealOptions& options);

  Progress step(int64_t budget);
  Progress run() { return step(INT64_MAX); }  // to completion
  Progress progress() const;

  Status setWeights(const Weights& w);
  Status setTargetArea(double t);
  // Applies the live fields of `o` (see above) to the running optimisation
  // with one reheat; the other fields are ignored. InvalidArgument (nothing
  // changes) when `o` is out of range.
  Status setLiveOptions(const AnnealOptions& o);
  Status fix(int region, FixValue v);
  Status restart(uint64_t seed);
  // Makes `a` the current and best assignment and ends the run (phase Done),
  // so an earlier best() can be shown again exactly (the page's undo); a
  // later live change resumes from it. InvalidArgument (nothing changes) if
  // the size differs from the graph, a value is not 0/1, or a fixed region
  // has the other colour.
  Status restoreBest(const Assignment& a);

  const Assignment& best() const { return best_; }
  const Assignment& current() const { return energy_.assignment(); }
  const Energy& energy() const { return energy_; }
  const AnnealOptions& options() const { return opt_; }
  FixValue fixed(int region) const;
  double temperatureScale() const { return scale_; }  // physical energy per T unit
  // The schedule of the current run: the paper's cooling and patience, or
  // their compression by the work bound (see max-visits above).
  double runCooling() const { return cooling_; }
  int runPatience() const { return patience_; }
  // Check mode (tests): grows a random subgraph around free region v (this
  // consumes the optimiser's random numbers), enumerates its colourings and
  // returns the largest |enumerated delta - from-scratch energy difference|
  // over all of them, with the exact C_area. Allocates; O(2^k (N + E)).
  double checkEnumeration(int v);

 private:
  void startRun();
  void sweepVisit(int v, double temperature);  // one subgraph move
  bool polishVisit(int v);                     // zero-temperature subgraph moves
  bool swapVisit(int v);                       // zero-temperature area swap
  bool componentVisit(int v, int64_t& cost);   // zero-temperature component flip
  bool complementVisit();                      // zero-temperature global flip
  int growSubgraph(int v, int k);
  uint32_t enumerateGray(int m, double& bestDelta);
  void applyCode(int m, uint32_t code);
  void updateBest();
  void refreshBest();  // after energy changes: best breakdowns from scratch
  void computeScale();
  void endRun();
  void reheat();
  void setLinearArea();
  void nextPolish();
  void buildClusters();
  bool ballVisit(int v, int64_t& cost);
  double localPart(int i) const;
  void planSchedule();
  void resetChanges();
  void beginRound(bool local);
  void endPolishRound();
  void flipRegion(int r);

  const RegionGraph* g_ = nullptr;
  Energy energy_;
  AnnealOptions opt_;
  Pcg32 rng_;
  Assignment best_, runBest_, scratch_;  // best over all runs, best of this run
  EnergyBreakdown bestE_, runBestE_, scratchE_;
  bool haveBest_ = false;
  std::vector<int8_t> fixed_;      // -1 free, 0 white, 1 black
  std::vector<int> members_;       // current subgraph (up to 8)
  std::vector<double> codeDelta_;  // delta per Gray code, 2^8 entries
  std::vector<double> local_;      // swap moves: per-region delta without C_area
  std::vector<uint8_t> inSub_;
  // enumerateGray: per member the outside part of its delta, its starting
  // value, and its boundaries to other members (bit masks, 8 x 8 gains).
  std::vector<double> external_, pairGain_;
  std::vector<uint8_t> original_, adjMask_;
  double temperature_ = 100, scale_ = 1, areaSlope_ = 0, linearUntil_ = 0;
  bool linearArea_ = false;
  int64_t steps_ = 0, visits_ = 0, sinceBest_ = 0, uphill_ = 0;
  int run_ = 0, cursor_ = 0;
  // Schedule of this run (compressed by the work bound), the run's first
  // visit, and the annealing share of the bound (0: none).
  double cooling_ = 0.99;
  int patience_ = 200;
  int64_t runStartVisits_ = 0, annealBudget_ = 0;
  // Polish rounds: full or over active_ (the regions changed in the
  // previous round and their neighbours); nextActive_ collects this round's.
  bool roundLocal_ = false;
  int fullRounds_ = 0, localRounds_ = 0;
  std::vector<int> active_, nextActive_;
  std::vector<uint32_t> activeMark_;
  uint32_t activeStamp_ = 0;
  bool improvedThisRound_ = false;
  int polishStage_ = 0, lambdaIdx_ = -1;
  bool polishLinear_ = false;
  // Cluster kicks: candidates, then the chosen clusters' members (CSR).
  struct Cluster {
    double area;
    int threshold, root, offset = 0, end = 0;
  };
  std::vector<Cluster> candidates_;
  std::vector<int> parent_, clusterMembers_, kickMembers_, clusterOffset_, clusterSize_;
  int numClusters_ = 0, kickIdx_ = -2;
  std::vector<uint32_t> ballSeen_;
  std::vector<int> ballQueue_;
  uint32_t ballStamp_ = 0;

  std::vector<uint32_t> seen_;  // component stage: visited stamps
  std::vector<int> queue_;
  uint32_t stamp_ = 0;
  AnnealPhase phase_ = AnnealPhase::Anneal;
  uint64_t baseSeed_ = 1;
};

}  // namespace wt
