// schedule.h - the annealing schedule (Xu & Kaplan 2008, section 6, with the
// acceptance rule of section 4) and what the default algorithm adds to it:
// the temperature and its unit, the cooling after every sweep, the stopping
// rule, the reheat of a live change, the uphill rule, the work bound, and
// the linearised C_area (AreaMultiplier). The annealer (anneal.h) drives it;
// the moves (moves.h) read the temperature; nothing here touches the
// assignment.
//
// Paper ("algorithm" = paper), section 6: "we set the initial annealing
// temperature to 100. Every time the temperature changes, we iterate over
// the vertices in the region adjacency graph. ... After visiting all
// vertices, we set the temperature to 99% of its current value. When the
// current best assignment has survived 200 temperature changes, we stop the
// optimization process." So T starts at "initial-temperature" (100), a sweep
// visits every vertex once (vertex(), advance()), afterSweep() multiplies T
// by "cooling" (0.99) and counts the change, and the annealing ends when the
// best has survived "patience" (200) changes. "each adjustment causes a
// small increase in annealing temperature": reheat() adds "reheat" (5).
// Section 4: a move that lowers the energy is accepted, one of cost x > 0
// with probability exp(-x / (T s)) (Metropolis; moves.h), where s is the
// temperature unit below.
//
// Temperature unit ("temperature-unit", temperatureScale()): our energies
// are normalised to [0, 1], so T must be measured against something.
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
//
// Default algorithm ("algorithm" = default), ours on top of the paper's:
//  - the uphill rule: the survival count restarts while more than 5% of a
//    sweep's visits still accept an uphill move (countUphill()): with T0 =
//    100 the paper's rule can stop while the system is hot;
//  - the work bound "max-visits" (default 3,000,000 region visits per run;
//    0 = none): the schedule's nominal length is S = ceil(ln 10^-4 / ln
//    cooling) + patience sweeps (nominalSweeps(): T0 down to T0 / 10^4, then
//    the patience; 1,117 for 0.99 and 200). When N x S exceeds the annealing
//    share B = 3/4 x max-visits, plan() compresses the schedule by f = B /
//    (N S): cooling becomes cooling^(1/f) and patience round(patience x f)
//    (>= 1), so the run still goes hot to cold within B; the annealing also
//    ends when the run has made B visits (afterSweep()), and the polish when
//    it has made max-visits (polishBudgetSpent(); plus at most one visit's
//    cost). Graphs up to ~2,000 regions (a 1 MP working copy) are
//    unaffected; e.g. 70,000 one-pixel regions anneal at most 32 sweeps.
//    Why 3,000,000 (measured on 12 MP photos of 6,900 and 17,000 regions,
//    3 seeds): 10,000,000 visits lower the final energy by 0.02%, less than
//    the spread between seeds (0.06-0.08%), for 3x the annealing time. The bound counts visits,
//    never time, so results do not depend on machine speed. A reheat starts a fresh bound; restarts
//    each get their own (start());
//  - with w_area > 0, C_area may be linearised while annealing
//    (AreaMultiplier, below).
//
// Complexity: every call O(1) (temperatureScale O(N + E) for the typical
// unit). Memory O(1). Bad input: none is checked here; the options come
// validated (validateAnnealOptions), numRegions >= 1.
#pragma once

#include <cstdint>

#include "wholetone/threshold/anneal_options.h"
#include "wholetone/threshold/energy.h"

namespace wt {

// The schedule's nominal length in sweeps: T0 to T0 x 10^-4 at `cooling`,
// plus `patience` (1,117 for the paper's 0.99 and 200).
double nominalSweeps(const AnnealOptions& o);

// Physical energy per unit of temperature for `unit` (see above), > 0.
double temperatureScale(TemperatureUnit unit, const Energy& e);

class AnnealSchedule {
 public:
  // A new run on a graph of numRegions (>= 1) regions, starting when the
  // annealer has made `visits` visits: T = T0, nothing survived yet, the
  // sweep at vertex 0, the run's schedule planned (plan()).
  void start(const AnnealOptions& o, int numRegions, int64_t visits);
  // The run's cooling, patience and work bound from `o`: the paper's values,
  // or their compression by the work bound (see above). At start() and when
  // live options change; the temperature and the counts are kept.
  void plan(const AnnealOptions& o);

  // The sweep: the vertex to visit; advance() after its visit moves on and
  // returns true when the sweep is complete (then call afterSweep()).
  int vertex() const { return cursor_; }
  bool advance() {
    if (++cursor_ < numRegions_) return false;
    cursor_ = 0;
    return true;
  }
  // A visit of this sweep accepted an uphill move (the uphill rule).
  void countUphill() { ++uphill_; }
  // After a sweep (the annealer has made `visits` visits): T *= cooling, one
  // more temperature change survived (restarted by the uphill rule). True
  // when the annealing ends: patience reached or the work bound spent.
  bool afterSweep(int64_t visits);
  // The best changed (improved, or was replaced): it has survived nothing.
  void bestChanged() { sinceBest_ = 0; }
  // Section 6: a live change. T += amount, the survival count restarts, a
  // fresh work bound from `visits`; `newSweep` (the annealing had ended):
  // the next sweep starts at vertex 0.
  void reheat(double amount, int64_t visits, bool newSweep);
  // The default algorithm's polish has spent the run's work bound.
  bool polishBudgetSpent(int64_t visits) const {
    return maxVisits_ > 0 && visits - runStartVisits_ >= maxVisits_;
  }

  double temperature() const { return temperature_; }  // in the chosen unit
  double cooling() const { return cooling_; }          // of this run (plan())
  int patience() const { return patience_; }           // of this run (plan())
  int64_t sinceBest() const { return sinceBest_; }

 private:
  AnnealAlgorithm algorithm_ = AnnealAlgorithm::Default;
  int numRegions_ = 1, cursor_ = 0;
  double temperature_ = 100, cooling_ = 0.99;
  int patience_ = 200;
  int64_t sinceBest_ = 0, uphill_ = 0;
  // The work bound: the run's first visit, the annealing share (0: none),
  // the whole bound (max-visits; 0: none).
  int64_t runStartVisits_ = 0, annealBudget_ = 0, maxVisits_ = 0;
};

// The linearised C_area of the default algorithm (ours). With w_area > 0 the
// runs cycle through three ways of treating the kinked |S - T_area| while
// annealing (strategy = run index mod 3): 0 linearised until T < 30, then
// exact; 1 exact throughout; 2 linearised throughout; the best run wins (no
// one way is best on every graph; see "restarts" in anneal.h). Linearised,
// decisions see C_area as slope x (black area change) / WH
// (Energy::setAreaSlope) with the slope a Lagrange multiplier for S =
// T_area, updated after every sweep by dual ascent (slope += 2 x (S -
// T_area), clamped to [-1, 1]); this lets local moves see past the kink.
// value(), breakdown() and the best stay exact. The polish always decides
// with the exact C_area (stop()); the multiplier is kept, so an annealing
// that a live change resumes continues with it.
class AreaMultiplier {
 public:
  // A run's strategy (from its index); the multiplier starts at 0.
  void start(int run);
  // Decides whether decisions use the linearised C_area now and sets the
  // energy's decision C_area accordingly. `annealing`: the default algorithm
  // is annealing (at a run's start and after a reheat).
  void update(Energy& e, bool annealing, double temperature);
  // After a sweep, at the cooled temperature: the linearisation ends below
  // its temperature, else the multiplier takes one dual ascent step.
  void afterSweep(Energy& e, double temperature);
  // The polish begins: exact decisions from here.
  void stop(Energy& e);
  bool linear() const { return linear_; }
  double slope() const { return slope_; }

 private:
  int strategy_ = 0;
  double until_ = 0, slope_ = 0;
  bool linear_ = false;
};

}  // namespace wt
