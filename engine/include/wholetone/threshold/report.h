// report.h - the JSON reports of artistic thresholding, one writer each, used
// by the CLI (`threshold --report`, `--json`, `--dump-graph`) and the wasm
// binding (Session.reportJson) alike, so the surfaces can never disagree.
//
// thresholdReportJson: {"width","height","segmenter","regions","edges",
//   "features","seed","algorithm","assignment":[1 = black, region order],
//   "energy":{"total","col","area","alike","opp","group"} (of the best
//   assignment, recomputed from scratch), "temperature","temperatureSteps",
//   "visits","runs","phase","done","fixes":[{"x","y","value"}],
//   "featureFixes":[{"feature","value","regions"}]}, with "connect" black
//   or white also "connect":{"colour","frame","bridgeWidth","islands",
//   "islandPixels","bridges","bridgeLength","paintedPixels","regionFlips","flippedPixels",
//   "thinPixels","pieces","links":[{"from","to","length"}],
//   "flips":[{"region","from","to"}]} (connect.h; pixels of the optimised
//   picture), and, when given, "timings":{stage: ms}. Without the assignment (options) it is the
//   CLI's --json summary, which adds the annealer's rates.
// regionGraphJson: {"format":"wholetone-graph/1","width","height",
//   "regions":[{"area","lab":[L,a,b],"dBlack","dWhite","feature","fixed"}],
//   "edges":[{"a","b","length","d","p"}],"weights":{col,area,alike,opp,
//   group},"targetArea","exponent","numFeatures"}; d before the exponent,
//   p = p_ij: enough to check the energy and the optimum independently.
// An unsegmented session gives the photo's size, zero regions and no
// assignment or energy.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "wholetone/core/json.h"
#include "wholetone/threshold/energy.h"
#include "wholetone/threshold/session.h"

namespace wt {

struct ThresholdReportOptions {
  bool assignment = true;
  // Stage timings in milliseconds, in this order; empty: no "timings".
  std::vector<std::pair<std::string, double>> timings;
  // The same stages in process CPU milliseconds; empty: no "cpuTimings".
  std::vector<std::pair<std::string, double>> cpuTimings;
  // > 0: also "sweepsPerSec" and "visitsPerSec" over this annealing time.
  double annealMs = 0;
  // The picture's connect result when the caller has it (else, with
  // "connect" on, the report computes the picture).
  const ConnectResult* connect = nullptr;
};

void writeConnectJson(JsonWriter& w, const ConnectResult& c);

void writeEnergyJson(JsonWriter& w, const EnergyBreakdown& e);
std::string thresholdReportJson(const Session& s, const ThresholdReportOptions& options = {});
std::string regionGraphJson(const Session& s);

}  // namespace wt
