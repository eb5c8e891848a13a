// polish.h - the default algorithm's zero-temperature polish (ours, not in
// Xu & Kaplan 2008): after the annealing, from the run's best, rounds of
// improving moves (moves.h) until nothing improves, then other trade-offs
// between local energy and black area, then kicks. This class is the
// polish's plan and bookkeeping: which stage, round and pass comes next, the
// regions the next local round visits, the kick clusters. The annealer
// (anneal.h) visits the vertices it names with the moves of the stage,
// makes the improving ones, tracks the best, and hands over the events
// (PolishEvent) that need it.
//
// A round visits vertices in stages (PolishStage): Subgraphs (kPolishTries
// random subgraphs per vertex), Components (the complement at the start of
// a full round, then per vertex the flip of its single-coloured component
// and the ball inversion), and with w_area > 0, outside a quench, Swaps
// (area-preserving pairs). A full round visits every vertex; after a round
// that improved something, local rounds visit only the regions changed in
// the previous round and their neighbours (at zero temperature nothing else
// can have gained a move; noteFlip() collects them), at most kMaxLocalRounds
// in a row, until one improves nothing; then a full round confirms
// convergence (at most kMaxFullRounds full rounds per pass). So a round
// costs in proportion to what changes, not N.
//
// Passes (PolishPass), each of rounds until convergence:
//  - Exact: from the run's best with the exact energy;
//  - with w_area > 0, for each of nine multipliers mu (0, -0.25, 0.25, ...,
//    -1, 1): Quench - from the run's best, C_area linearised at slope mu
//    (Energy::setAreaSlope) - then Repair with the exact energy. Subgraph
//    moves alone cannot make the exchanges the exact optimum sometimes
//    needs: many small local gains paid for by one costly area-restoring
//    cluster; the best over all mu is kept (by the annealer);
//  - Kick, one per cluster and kind: the run's best with one cluster
//    painted white, painted black or inverted, repaired by local rounds of
//    the exact polish starting from the kicked regions (outside the cluster
//    the assignment is the converged run best). Exchanges such as "many
//    small regions turn white, one object turns black" need one large
//    uphill step that no subgraph move makes; painting the object and
//    repairing finds it. Clusters, built when the kicks begin: connected
//    groups of free regions joined by boundaries of colour distance below
//    0.05, 0.1 and 0.2 (coarser and coarser objects) of at least two regions
//    and 0.5% of the image, the kMaxClusters largest by area (distinct);
//    then balls of kBallKick free regions (Moves::growBall) around the
//    kBallSeeds largest free regions (objects that are not colour-coherent).
// When the kicks are done the polish is Finished (the run ends). The polish
// keeps no state from one begin() to the next: a polish that a live change
// interrupts is simply begun again later (the annealer resumes annealing).
// The work bound (schedule.h) is the annealer's to check.
//
// Complexity: advance() O(1), except at the end of a round: a full round
// begins with Energy::refreshLocal, O(N + E), a pass or kick with the run's
// best as the assignment, O(N + E), the kicks with building the clusters,
// O(N + E) per threshold plus O(N) per candidate (at most 200 per threshold,
// each has 0.5% of the image); noteFlip() O(degree). Memory: O(N)
// (marks, lists, union-find, cluster members), allocated at init(). The
// Polish keeps pointers to the graph, the energy, the fix mask and the
// moves given to init() or bind(): all must outlive it (the Annealer owns
// the last three, and binds a copy of itself to the copy's own).
// Bad input: none is checked (the annealer calls it as documented).
#pragma once

#include <cstdint>
#include <vector>

#include "wholetone/threshold/energy.h"
#include "wholetone/threshold/moves.h"
#include "wholetone/threshold/region_graph.h"

namespace wt {

// The moves of one polish round, in order.
enum class PolishStage { Subgraphs, Components, Swaps };
// A sequence of rounds until convergence (see above).
enum class PolishPass { Exact, Quench, Repair, Kick };
// What the annealer must do after advance() / endRound(): nothing; judge the
// best (a kick changed the assignment); end the run (the polish is over).
enum class PolishEvent { None, Kicked, Finished };

class Polish {
 public:
  static constexpr int kPolishTries = 3;      // random subgraphs per vertex in the Subgraphs stage
  static constexpr int kMaxFullRounds = 60;   // full rounds per pass
  static constexpr int kMaxLocalRounds = 60;  // local rounds in a row
  static constexpr int kMaxClusters = 24;     // colour-coherent kick clusters
  static constexpr int kBallSeeds = 16;       // ball kicks around the largest regions
  static constexpr int kBallKick = 32;        // regions per ball kick

  // fixed[i]: -1 free, 0 white, 1 black (the Annealer's fix mask, N entries).
  // init() binds and allocates for the graph; bind() only points the polish
  // at (another annealer's) graph, energy, fix mask and moves.
  void init(const RegionGraph& g, Energy& e, const int8_t* fixed, Moves& moves);
  void bind(const RegionGraph& g, Energy& e, const int8_t* fixed, Moves& moves);

  // Starts the polish from `runBest` (made the current assignment) with the
  // exact energy: the Exact pass, a full round.
  void begin(const Assignment& runBest);

  PolishStage stage() const { return stage_; }
  PolishPass pass() const { return pass_; }
  bool localRound() const { return local_; }
  // No vertex to visit in this round (a local round after no change).
  bool roundEmpty() const { return roundSize() == 0; }
  // The vertex to visit (not in an empty round), and whether it is the
  // stage's first.
  int vertex() const { return local_ ? active_[size_t(cursor_)] : cursor_; }
  bool atStageStart() const { return cursor_ == 0; }
  // After the visit of vertex(): `improved` if it made a move. Moves to the
  // next vertex, stage, round or pass; kicks and quenches restart from
  // `runBest`.
  PolishEvent advance(bool improved, const Assignment& runBest);
  // Ends the round now (an empty one) and decides what follows.
  PolishEvent endRound(const Assignment& runBest);
  // Every flip of the polish goes through here (the annealer's, and the
  // kicks'): r and its free neighbours join the next local round.
  void noteFlip(int r);

 private:
  int roundSize() const { return local_ ? int(active_.size()) : g_->numRegions; }
  void beginRound(bool local);
  void clearChanges();
  PolishEvent nextPass(const Assignment& runBest);
  void beginQuench(int lambda, const Assignment& runBest);
  PolishEvent nextKick(const Assignment& runBest);
  void buildClusters();

  const RegionGraph* g_ = nullptr;
  Energy* energy_ = nullptr;
  const int8_t* fixed_ = nullptr;
  Moves* moves_ = nullptr;

  PolishPass pass_ = PolishPass::Exact;
  int lambda_ = 0;  // Quench, Repair: the multiplier's index
  int kick_ = 0;    // Kick: the next kick (3 per cluster: white, black, invert)
  // Rounds: full or over active_ (the regions changed in the previous round
  // and their neighbours); nextActive_ collects this round's (marked with
  // activeStamp_ in activeMark_).
  PolishStage stage_ = PolishStage::Subgraphs;
  bool local_ = false, improvedThisRound_ = false;
  int cursor_ = 0, fullRounds_ = 0, localRounds_ = 0;
  std::vector<int> active_, nextActive_;
  std::vector<uint32_t> activeMark_;
  uint32_t activeStamp_ = 0;

  // Kick clusters: candidates (per threshold, members in clusterMembers_),
  // then the chosen clusters' members (CSR: clusterOffset_, clusterSize_).
  struct Cluster {
    double area;
    int threshold, root, offset = 0, end = 0;
  };
  std::vector<Cluster> candidates_;
  std::vector<int> parent_, rootSize_;  // union-find; per root its size
  std::vector<double> rootArea_;        // per root its area
  std::vector<int> clusterMembers_, kickMembers_, clusterOffset_, clusterSize_;
  int numClusters_ = 0;
};

}  // namespace wt
