// session.h - the facade the web page (through wasm), the node tests and the
// native tests drive: photo -> segmentation -> region graph -> annealer ->
// rendering. The browser runs exactly what the native tests cover.
//
// Parameters are the registry's (params.h). setParam applies live where the
// paper allows it (section 6): energy weights, the target area, the exponent
// and p, and the subgraph size change the running optimisation with a small
// temperature bump; segmentation parameters take effect at the next
// segment(). Fixes are stored as pixel positions, so they survive a new
// segmentation (each fix pins the region under its pixel).
//
// Work is measured in region visits (see anneal.h), never in wall time, so
// the same calls give the same result however the page slices them.
// Bad input: every call returns a Status naming the parameter, id or size at
// fault, and leaves the session as it was.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wholetone/core/image.h"
#include "wholetone/core/params.h"
#include "wholetone/core/status.h"
#include "wholetone/threshold/anneal.h"
#include "wholetone/threshold/postprocess.h"
#include "wholetone/threshold/region_graph.h"

namespace wt {

struct FixPoint {
  int x = 0, y = 0;
  FixValue value = FixValue::Free;
};

class Session {
 public:
  // ---- photo ----------------------------------------------------------------
  // Decodes (limit from "max-pixels"). On failure the previous photo stays.
  Status loadImage(const uint8_t* bytes, size_t size);
  Status setImage(const uint8_t* rgba, size_t size, int width, int height);
  bool hasImage() const { return photo_.width > 0; }
  const ImageRGBA8& photo() const { return photo_; }

  // ---- parameters -----------------------------------------------------------
  Status setParam(const std::string& name, double value);
  Status setParamText(const std::string& name, const std::string& text);
  // Several at once, all or nothing: validated together (so the weights may
  // pass through "all zero" on the way), then applied live.
  Status setParams(const std::vector<std::pair<std::string, double>>& values);
  const ParamSet& params() const { return params_; }
  Status applyPreset(const std::string& name);

  // ---- high-level features (paper section 2) ----------------------------------
  // A map the size of the photo (any integer per pixel; negative = no
  // feature, see region_graph.h). Takes effect at the next segment().
  // clearFeatures() drops it.
  Status setFeatures(const IntImage& features);
  void clearFeatures();
  bool hasFeatures() const { return !features_.values.empty(); }

  // ---- pipeline -------------------------------------------------------------
  // Segments with the current parameters, splits by features, builds the
  // graph and starts a fresh optimisation (fixes re-applied by position).
  Status segment();
  bool isSegmented() const { return graph_.numRegions > 0; }
  const LabelImage& labels() const { return labels_; }
  const RegionGraph& graph() const { return graph_; }
  double segmentMs() const { return segmentMs_; }

  Result<int> regionAt(int x, int y) const;
  // Pins the region under (x, y) (Free unpins). Returns the region id.
  Result<int> fixAt(int x, int y, FixValue v);
  Status fixRegion(int region, FixValue v);
  void clearFixes();
  const std::vector<FixPoint>& fixes() const { return fixes_; }
  FixValue fixedValue(int region) const;

  Progress step(int64_t budgetVisits);
  Progress progress() const;
  Status restart(uint64_t seed);
  const Assignment& best() const { return annealer_.best(); }
  // Shows an earlier best() again exactly (undo): the assignment of the
  // current segmentation becomes the best and the run ends; InvalidArgument
  // (nothing changes) for a wrong size, values other than 0/1 or a
  // contradicted fix. Snapshot with best().
  Status restoreBest(const Assignment& a);
  const IntImage& features() const { return features_; }

  // ---- rendering ------------------------------------------------------------
  // The finished picture of the current best assignment: section 5's
  // OPEN/CLOSE and edge lines applied (parameter groups "post", "trace").
  Result<Picture> picture() const;
  // That picture as RGBA (black and white, edge lines drawn).
  void renderResult(ImageRGBA8& out) const;
  Result<std::vector<uint8_t>> exportPng() const;
  Result<std::string> exportSvg() const;
  // The photo with region boundaries drawn in red (the "segments" view).
  void renderSegments(ImageRGBA8& out) const;
  // Each region in its mean colour (what the optimiser sees).
  void renderMeanColours(ImageRGBA8& out) const;

  // JSON: regions, assignment, energy breakdown, progress, fixes.
  std::string reportJson() const;

 private:
  Status requireSegmented() const;
  Status reapplyFixes();
  Status applyLive(const std::vector<std::string>& names);

  ImageRGBA8 photo_;
  ParamSet params_;
  IntImage features_;
  LabelImage labels_;
  RegionGraph graph_;
  Annealer annealer_;
  std::vector<FixPoint> fixes_;
  double segmentMs_ = 0;
};

}  // namespace wt
