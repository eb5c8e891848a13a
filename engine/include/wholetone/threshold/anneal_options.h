// anneal_options.h - the options of the subgraph annealer (Xu & Kaplan 2008,
// sections 4 and 6, plus ours), as the registry's group "anneal" gives them.
//
// What each option does is told where it acts: the schedule (algorithm,
// initial-temperature, cooling, patience, temperature-unit, reheat,
// max-visits: threshold/schedule.h), the moves (subgraph, random-proposal:
// threshold/moves.h), the runs (seed, restarts: threshold/anneal.h).
// Which options a running optimisation takes live is anneal.h's
// Annealer::setLiveOptions.
// Complexity O(1). Memory: none. Bad input: validateAnnealOptions and
// annealOptionsFrom return InvalidArgument naming the option and its range.
#pragma once

#include <cstdint>

#include "wholetone/core/params.h"
#include "wholetone/core/status.h"

namespace wt {

enum class AnnealAlgorithm { Default = 0, Paper = 1 };
enum class TemperatureUnit { Typical = 0, Regions = 1, Energy = 2 };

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
  int64_t maxVisits = 3000000;   // default algorithm: work bound per run (0: none)
};
Status validateAnnealOptions(const AnnealOptions& o);
// From registry group "anneal"; validated.
Result<AnnealOptions> annealOptionsFrom(const ParamSet& params);

}  // namespace wt
