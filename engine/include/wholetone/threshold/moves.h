// moves.h - the annealer's moves (Xu & Kaplan 2008, section 4) and our
// zero-temperature moves for the polish: each finds a change of the
// assignment and says whether to make it; the annealer (anneal.h) makes it
// (flips the regions in the order given here, tracks the best) and the
// polish (polish.h) says which moves to try when. A move leaves the
// assignment as it found it (probe flips are undone) and allocates nothing.
//
// Paper, section 4: "Given a vertex in the region adjacency graph, we
// generate a connected subgraph containing that vertex" - growSubgraph():
// up to k free regions, grown by adding random free neighbours of random
// members (at most 8 k attempts). "We construct new assignments for all
// possible combinations of binary values within this subgraph, and emit the
// lowest-energy combination as the chosen perturbation. (We also sometimes
// choose one of the other combinations ...)" and "We iterate over the
// combinations in an order given by a Gray Code [...], so that the
// combinations can be tested by flipping a single b_i at a time" -
// enumerateGray(): all 2^k colourings in Gray-code order, one member flips
// per step. A member's delta splits into its outside part (its running
// single-flip delta Energy::localDelta, O(1), minus its boundaries to other
// members; only its sign changes when the member has flipped) and its few
// boundaries to other members, so a step costs O(k). The boundaries between
// members are found by scanning the adjacency of members of small degree
// (recording both directions) and, between two "hub" members (degree >
// 24), by binary search in the sorted CSR list, so a visit never scans a
// hub's whole adjacency. The enumeration tracks the members' colours in a
// bit mask and never touches the assignment. sweepVisit() is one visit of a
// temperature step: the best colouring other than the current one is
// proposed (with probability "random-proposal" a uniformly random other
// one instead) and accepted by Metropolis at temperature T (schedule.h).
//
// Ours, at zero temperature (the polish), each applied only if it lowers the
// exact energy by more than kImprove (float noise):
//  - improveSubgraph(): the best colouring of one random subgraph;
//  - improveComponent(): the connected single-coloured component of free
//    regions containing v changes colour as a whole (removes domain walls
//    that subgraph moves cannot shrink); each component is examined once
//    per scan (beginComponentScan(): once per polish round);
//  - improveComplement(): every free region changes colour (C_alike and
//    C_opp are invariant without fixes; C_col and C_area decide);
//  - improveBall(): the free regions around v in breadth-first order
//    (growBall()) are inverted one by one (boundaries inside the ball keep
//    their state) and the best prefix of up to kBallSize regions is taken:
//    improving inversions of textured objects (internal contrast kept,
//    border changed) that no subgraph move reaches;
//  - improveSwap(): with C_area, an area-preserving swap: v changes colour
//    together with the free region of the opposite colour (among up to
//    kSwapScan from a random start) that minimises the separable estimate
//    (delta without C_area of each, plus the C_area shift); the pair is then
//    evaluated exactly.
// Random numbers: growSubgraph, sweepVisit and improveSwap draw from the
// annealer's Pcg32, in a fixed order (the results depend on it).
//
// Complexity: growSubgraph O(k); enumerateGray O(2^k k + k (small degree) +
// k^2 log(hub degree)); sweepVisit and improveSubgraph their sum;
// improveComponent and improveComplement O(size + boundary) and O(N + E);
// improveBall O(kBallSize x degree); improveSwap O(kSwapScan + degree).
// Memory: O(N) (visit marks and queues) plus O(2^8). The Moves keep
// pointers to the graph, the energy, the fix mask and the random stream
// given to init() or bind(): all must outlive them (the Annealer owns the
// last three, and binds a copy of itself to the copy's own).
// Bad input: none is checked; v must be a region id, 1 <= k <= 8.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "wholetone/core/rng.h"
#include "wholetone/threshold/energy.h"
#include "wholetone/threshold/region_graph.h"

namespace wt {

// A subgraph move: the colouring `code` (bit q: member q flips) of the
// subgraph of `size` members (Moves::member), and its energy change.
struct SubgraphMove {
  int size = 0;
  uint32_t code = 0;
  double delta = 0;
};

class Moves {
 public:
  static constexpr double kImprove = 1e-13;  // an improvement must beat float noise
  static constexpr int kBallSize = 64;       // regions in a ball inversion
  static constexpr int kSwapScan = 1024;     // partners examined per swap search

  // fixed[i]: -1 free, 0 white, 1 black (the Annealer's fix mask, N entries).
  // init() binds and allocates for the graph; bind() only points the moves
  // at (another annealer's) graph, energy, fix mask and random stream.
  void init(const RegionGraph& g, Energy& e, const int8_t* fixed, Pcg32& rng);
  void bind(const RegionGraph& g, Energy& e, const int8_t* fixed, Pcg32& rng);

  // ---- section 4 ----------------------------------------------------------
  // Grows a random connected subgraph of up to k free regions around v (v
  // itself must be free); returns its size m. Members: member(0..m-1).
  int growSubgraph(int v, int k);
  // Enumerates the 2^m colourings of the grown subgraph (codeDelta(code) for
  // each); returns the best non-identity code, its delta in bestDelta.
  uint32_t enumerateGray(int m, double& bestDelta);
  int member(int q) const { return members_[size_t(q)]; }
  double codeDelta(uint32_t code) const { return codeDelta_[code]; }
  // One visit of a temperature step at T (in the unit of `scale`, physical
  // energy per unit): grows a subgraph of up to k regions around free v,
  // proposes a colouring, and returns true if Metropolis accepts it (`move`).
  bool sweepVisit(int v, int k, double randomProposal, double temperature, double scale,
                  SubgraphMove& move);

  // ---- ours, zero temperature ---------------------------------------------
  // One random subgraph around free v: true if its best colouring improves.
  bool improveSubgraph(int v, int k, SubgraphMove& move);
  // A fresh component scan: every component may be examined again.
  void beginComponentScan() { ++stamp_; }
  // The component of v: its size if flipping it improves (the regions:
  // found()), else 0. cost: the visits it was worth (its size, >= 1).
  int improveComponent(int v, int64_t& cost);
  // True if flipping every free region improves.
  bool improveComplement();
  // The ball around v: the length of the improving prefix (the regions:
  // ball()), else 0. cost: the visits it was worth (its size / 8).
  int improveBall(int v, int64_t& cost);
  // True if v and `partner` changing colour together improves (C_area).
  bool improveSwap(int v, int& partner);
  // The visits one swap search is worth.
  int64_t swapCost() const;
  const int* found() const { return queue_.data(); }
  const int* ball() const { return ball_.data(); }
  // The free regions within breadth-first distance of v, v first, at most
  // `limit` (<= kBallSize) of them (in ball()); returns their number.
  int growBall(int v, int limit);

  // Check mode (tests): grows a subgraph around free v, enumerates it and
  // returns the largest |enumerated delta - from-scratch difference| over
  // all its colourings (with the energy's current decision C_area).
  // Allocates; O(2^k (N + E)).
  double checkEnumeration(int v, int k);

 private:
  const RegionGraph* g_ = nullptr;
  Energy* energy_ = nullptr;
  const int8_t* fixed_ = nullptr;
  Pcg32* rng_ = nullptr;
  // Subgraph moves: the members (up to 8), the delta per Gray code; in
  // enumerateGray per member the outside part of its delta, its starting
  // colour, its boundaries to other members (bit masks, 8 x 8 gains).
  std::array<int, 8> members_{};
  std::array<double, 256> codeDelta_{};
  std::array<double, 8> external_{};
  std::array<double, 64> pairGain_{};
  std::array<uint8_t, 8> original_{}, adjMask_{};
  std::vector<uint8_t> inSub_;  // growSubgraph: 1; enumerateGray: member index + 1
  // Component moves: visited stamps per region, the component.
  std::vector<uint32_t> seen_;
  std::vector<int> queue_;
  uint32_t stamp_ = 0;
  // Balls: visited stamps per region, the ball.
  std::vector<uint32_t> ballSeen_;
  std::array<int, kBallSize> ball_{};
  uint32_t ballStamp_ = 0;
};

}  // namespace wt
