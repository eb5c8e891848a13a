// anneal_options.cpp - the annealer's options: validation and the registry
// (see threshold/anneal_options.h).
#include "wholetone/threshold/anneal_options.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace wt {

Status validateAnnealOptions(const AnnealOptions& o) {
  if (o.subgraph < 1 || o.subgraph > 8)
    return invalidArgument("subgraph = " + std::to_string(o.subgraph) + " is outside 1..8");
  if (!std::isfinite(o.initialTemperature) || o.initialTemperature <= 0)
    return invalidArgument("initial-temperature must be a finite number > 0, not " +
                           formatNumber(o.initialTemperature));
  if (!std::isfinite(o.cooling) || o.cooling <= 0 || o.cooling >= 1)
    return invalidArgument("cooling = " + formatNumber(o.cooling) + " is outside (0, 1)");
  if (o.patience < 1) return invalidArgument("patience must be >= 1");
  if (!std::isfinite(o.randomProposal) || o.randomProposal < 0 || o.randomProposal > 1)
    return invalidArgument("random-proposal = " + formatNumber(o.randomProposal) +
                           " is outside [0, 1]");
  if (!std::isfinite(o.reheat) || o.reheat < 0)
    return invalidArgument("reheat = " + formatNumber(o.reheat) + " must be finite and >= 0");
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

}  // namespace wt
