// report.h - the JSON report of a region abstraction, one writer used by the
// CLI (`abstract --json`) and the wasm binding (the report the page and the
// embedding API get), so the two can never disagree.
//
// {"file" (when given),"width","height","style",
//  "seeds":{"count","positiveComponents","negativeComponents",
//           "droppedComponents","list":[[x,y,residual,sign] in growth order]},
//  "regions":{"beforeFlattening","afterFlattening","unreachedPixels",
//             "unreachedComponents","hiddenRegions","cappedRegions",
//             "sizesExact","meanSize","medianSize","maxSize"},
//  "pixelsVisited","pixelsTouched","averageOverlap",
//  "shapes" (rdp/fourier), "palette" (palette style: {"requestedK","size",
//  "distinctColours","colours":["#rrggbb"...]}),
//  "memory":{"scratchBytes", "peakBytes" (when given)},
//  "stages":[{"stage" (1-based),"of","exact","budget","workWidth","workHeight",
//             "seeds","pixelsVisited","equalPixels" (share of
//             pixels equal to the exact picture),"psnr" (dB against it;
//             null when equal)}, previews first, the exact run last],
//  "timings":{(given before), "palette" (palette style), "lab","seeds",
//             "growth","flatten","style","render","abstract",(given after),
//             "stages":[wall ms per stage],"stagesCpu":[process CPU ms per stage]}}
// Hidden regions (growth-mode fast) stopped early: their sizes are lower
// bounds, and so are the size statistics when hiddenRegions > 0
// (sizesExact false). Without a result: InvalidArgument.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "wholetone/abstract/session.h"

namespace wt {

struct AbstractionReportOptions {
  std::string file;                                                         // "" = no "file" key
  std::vector<std::pair<std::string, double>> timingsBefore, timingsAfter;  // ms
  int64_t peakBytes = -1;                                                   // < 0 = no "peakBytes"
};

Result<std::string> abstractionReportJson(const AbstractSession& s,
                                          const AbstractionReportOptions& options = {});

}  // namespace wt
