// session.h - artistic thresholding (Xu & Kaplan 2008) as one pipeline:
// photo -> segmentation (or given labels) -> feature split -> region graph
// -> annealer -> post-processing -> picture. The CLI's `threshold`, the wasm
// binding (the web page and the embedding API) and the tests all drive this
// class, so every surface runs the same steps in the same order.
//
// Parameters are the registry's (params.h); each says how a change takes
// effect (ParamSpec::apply): "live" ones change the running optimisation at
// once with the paper's temperature bump (section 6; weights, target area,
// subgraph size, cooling, patience, ...), "restart" ones (seed, algorithm,
// initial temperature, and the exponent and p, which change every edge's
// cost) start a new run on the same segmentation, "segment" ones take effect
// at the next segment(), "picture" ones only change the finished picture,
// "export" ones only the traced SVG.
//
// Working copy (issue 15): the pipeline runs on a copy of the photo of at
// most "working-pixels" pixels (0: the photo itself), made by area
// averaging (imgproc/resize.h) with the photo's aspect. Every coordinate in
// this interface is a *photo* coordinate: fixes, regionAt, fix lists and
// their pixels are kept in the photo's pixels, so they survive a change of
// the working size; exports come at the photo's size (or its print size).
// The photo <-> working maps are exact integer maps (see toWorking):
// a working pixel's centre maps to a photo pixel that maps back to it.
// Feature and label maps may come at the photo's size or the working size.
//
// Fixes (section 6) are stored as pixel positions, so they survive a new
// segmentation (each fix pins the region under its pixel). Fixes by feature
// (the paper's fixed foreground, Figure 9 and section 6) are stored by
// feature id and pin every region of that feature, whatever the
// segmentation; a point fix in one of those regions wins over its feature's. Fixes that are
// part of the problem from the start - those in place at segment(), or a
// whole list given with setFixes - begin a fresh run with the regions already
// pinned (no reheat); a fix made while the optimiser runs (fixAt) reheats.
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
#include "wholetone/core/image_io.h"
#include "wholetone/core/params.h"
#include "wholetone/core/status.h"
#include "wholetone/core/stopwatch.h"
#include "wholetone/segment/cost.h"
#include "wholetone/segment/segment.h"
#include "wholetone/threshold/anneal.h"
#include "wholetone/threshold/fixes.h"
#include "wholetone/threshold/postprocess.h"
#include "wholetone/threshold/region_graph.h"

namespace wt {

struct GrownLane;  // abstract/lanes.h

struct FixPoint {
  int x = 0, y = 0;
  FixValue value = FixValue::Free;
};

// Every region of one high-level feature pinned (issue 17, item 2).
struct FeatureFix {
  int32_t feature = 0;  // a value >= 0 of the feature map
  FixValue value = FixValue::Free;
};

// Milliseconds of the last segment(): the segmenter (or the given labels'
// relabelling), then the feature split, region graph and optimiser start.
struct SegmentTimings {
  double segment = 0, graph = 0;
  double segmentCpu = 0, graphCpu = 0;  // process CPU ms of the same stages
};

class Session {
 public:
  // ---- photo ----------------------------------------------------------------
  // Decodes with decodeOptionsFrom(params()): the "max-pixels" limit and
  // the EXIF orientation ("orientation"). On failure the previous photo
  // stays. A new photo drops the features, the given labels, the
  // segmentation and the fixes of the previous one.
  Status loadImage(const uint8_t* bytes, size_t size);
  Status setImage(const uint8_t* rgba, size_t size, int width, int height);
  bool hasImage() const { return photo_.width > 0; }
  // The photo as decoded (EXIF orientation applied), full size.
  const ImageRGBA8& photo() const { return photo_; }
  // The copy the pipeline works on (the photo itself when it is within
  // "working-pixels"); labels, graph and renders are at its size. Rebuilt
  // from the photo at segment() when "working-pixels" changed.
  const ImageRGBA8& working() const { return work_.width > 0 ? work_ : photo_; }
  bool isWorkingCopy() const { return work_.width > 0; }
  // Photo <-> working coordinates (integer, exact round trip working ->
  // photo -> working). toWorking of a point outside the photo is outside
  // the working copy.
  void toWorking(int x, int y, int& wx, int& wy) const;
  void toPhoto(int wx, int wy, int& x, int& y) const;
  // What the last loadImage noticed: the EXIF orientation and its warning
  // (malformed EXIF, ignored); empty after setImage.
  const DecodeNotes& loadNotes() const { return loadNotes_; }

  // ---- parameters -----------------------------------------------------------
  Status setParam(const std::string& name, double value);
  Status setParamText(const std::string& name, const std::string& text);
  // Several at once, all or nothing: validated together (so the weights may
  // pass through "all zero" on the way), then applied as the registry says.
  Status setParams(const std::vector<std::pair<std::string, double>>& values);
  const ParamSet& params() const { return params_; }
  Status applyPreset(const std::string& name);

  // ---- high-level features (paper section 2) ----------------------------------
  // A map the size of the photo or of the working copy (any integer per
  // pixel; negative = no feature, see region_graph.h); a photo-sized map is
  // sampled at each working pixel's photo pixel. Takes effect at the next
  // segment(). Fixes by feature whose id is not in the new map are dropped.
  // clearFeatures() drops the map and every fix by feature.
  Status setFeatures(const IntImage& features);
  void clearFeatures();
  bool hasFeatures() const { return !features_.values.empty(); }
  const IntImage& features() const { return features_; }

  // ---- given labels (instead of a segmenter) ------------------------------------
  // A label map the size of the photo or the working copy (non-negative ids, e.g. a label PNG
  // written by `segment -o`): segment() uses it, relabelled into 4-connected
  // regions, instead of running the segmenter. clearLabels() goes back to
  // the segmenter.
  Status useLabels(const IntImage& labels);
  void clearLabels();
  bool hasGivenLabels() const { return !givenLabels_.values.empty(); }
  // "labels" when given labels are used, else the "method" parameter.
  std::string segmenterName() const;

  // ---- pipeline -------------------------------------------------------------
  // Segments with the current parameters (or takes the given labels), splits
  // by features, builds the graph and starts a fresh optimisation with the
  // fixes re-applied by position (one point per region: where two fall in
  // one region of the new segmentation, the later stays, as fixAt keeps
  // them). progress: segment.h's hook (how far the
  // segmenter is, called from inside this call).
  Status segment(const SegmentProgress& progress = {});
  // How long segment() would take with the current parameters at the
  // working size it would use (segment/cost.h; 0 seconds with no photo or
  // with given labels), so a caller can ask before a long one.
  SegmentEstimate estimateSegmentation() const;
  // The same with `values` changed first (a copy of the parameters; the
  // session is untouched): what an undo or a preset would cost before it is
  // asked for. A value the registry refuses is the error.
  Result<SegmentEstimate> estimateSegmentation(
      const std::vector<std::pair<std::string, double>>& values) const;
  // segment() with "method" regiongrowth, its region growth done elsewhere:
  // `lanes` grown (abstract/abstraction.h growAbstractionLane, style modal)
  // from the working copy (working()) with these parameters, e.g. by the
  // page's lane workers. The same segmentation, graph and run as segment().
  // InvalidArgument when the method is another one, or when the working
  // size changed since working() was taken (segment() makes the new copy).
  Status segmentFromLanes(std::vector<GrownLane>& lanes);
  bool isSegmented() const { return graph_.numRegions > 0; }
  const LabelImage& labels() const { return labels_; }
  const RegionGraph& graph() const { return graph_; }
  const Annealer& annealer() const { return annealer_; }
  const SegmentTimings& segmentTimings() const { return timings_; }
  double segmentMs() const { return timings_.segment + timings_.graph; }

  Result<int> regionAt(int x, int y) const;
  // Pins the region under (x, y) (Free unpins) in the running optimisation
  // (a reheat). Returns the region id.
  Result<int> fixAt(int x, int y, FixValue v);
  Status fixRegion(int region, FixValue v);
  // Replaces every fix, by point and by feature, with `fixes` (ids, pixels
  // and feature ids checked; `source` prefixes messages, e.g. the file name)
  // and starts a fresh run with them pinned. All or nothing.
  Status setFixes(const std::vector<FixRequest>& fixes, const std::string& source = "fixes");
  // Drops every fix (by point and by feature).
  void clearFixes();
  const std::vector<FixPoint>& fixes() const { return fixes_; }
  FixValue fixedValue(int region) const;

  // Pins every region of feature `id` (Free unpins them) in the running
  // optimisation with one reheat, and again after every segment(). The id
  // must occur in the feature map (InvalidArgument naming the ids that do).
  // A feature painted since the last segment() gets its regions there.
  Status fixFeature(int32_t id, FixValue v);
  const std::vector<FeatureFix>& featureFixes() const { return featureFixes_; }
  // The feature ids (values >= 0) of the feature map, ascending.
  const std::vector<int32_t>& featureIds() const { return featureIds_; }
  // Regions of the current segmentation in feature `id` (0 without features).
  int featureRegionCount(int32_t id) const;

  Progress step(int64_t budgetVisits);
  Progress progress() const;
  Status restart(uint64_t seed);
  const Assignment& best() const { return annealer_.best(); }
  // Shows an earlier best() again exactly (undo): the assignment of the
  // current segmentation becomes the best and the run ends; InvalidArgument
  // (nothing changes) for a wrong size, values other than 0/1 or a
  // contradicted fix. Snapshot with best().
  Status restoreBest(const Assignment& a);

  // ---- rendering ------------------------------------------------------------
  // The finished picture of the current best assignment: section 5's
  // OPEN/CLOSE and edge lines applied (parameter groups "post", "trace").
  Result<Picture> picture() const;
  // That picture as RGBA (black and white, edge lines drawn).
  void renderResult(ImageRGBA8& out) const;
  // The "islands" view: that picture with, under "connect" (connect.h), the
  // islands of the chosen colour as they were before bridging in red and
  // the bridges and frame in blue; without connect, the result.
  void renderIslands(ImageRGBA8& out) const;
  // The connect result of the last picture made by picture() (a default,
  // colour None, before the first or when connect is none).
  const ConnectResult& lastConnect() const { return lastConnect_; }
  // Exports at the photo's full size: the working-size picture when there
  // is no working copy (the bitmap itself, exactly), else rendered from its
  // traced paths at the photo's size (postprocess.h picturePngAt); the SVG's
  // coordinates are the photo's pixels (or millimetres, "physical-width").
  Result<std::vector<uint8_t>> exportPng() const;
  Result<std::string> exportSvg() const;
  // The same for a picture() already made (the CLI times the stages), at
  // outW x outH when given (the CLI's --export-size; 0: the photo's size).
  Result<std::vector<uint8_t>> exportPng(const Picture& pic, int outW = 0, int outH = 0) const;
  Result<std::string> exportSvg(const Picture& pic, int outW = 0, int outH = 0) const;
  // The views below are at the working size.
  // The photo with region boundaries drawn in red (the "segments" view).
  void renderSegments(ImageRGBA8& out) const;
  // Each region in its mean colour (what the optimiser sees).
  void renderMeanColours(ImageRGBA8& out) const;

  // The report of threshold/report.h (no timings).
  std::string reportJson() const;

 private:
  Status requireSegmented() const;
  Status checkMap(const IntImage& m, const std::string& what) const;
  IntImage toWorkingMap(const IntImage& m) const;
  // `lanes`: the regiongrowth segmenter's growth done elsewhere (segmentFromLanes).
  Status segmentWorkingCopy(SegmentTimings& t, Stopwatch& clock, CpuStopwatch& cpu,
                            std::vector<GrownLane>* lanes = nullptr,
                            const SegmentProgress& progress = {});
  bool regionPixel(int region, int& x, int& y) const;
  Status startOptimisation();
  Status applyChanges(const std::vector<std::string>& names);
  void dropSegmentation();
  // The pins of feature fix `f` for the current segmentation (regions with a
  // point fix, pointFixedRegions(), are left to it), and the feature value of
  // a region (Free if none).
  std::vector<char> pointFixedRegions() const;
  void featurePins(const FeatureFix& f, const std::vector<char>& pointFixed,
                   std::vector<std::pair<int, FixValue>>& pins) const;
  FixValue featureFixOf(int region) const;
  Status checkFeatureId(int32_t id, const std::string& where) const;

  ImageRGBA8 photo_;
  ImageRGBA8 work_;  // empty: the photo is its own working copy
  DecodeNotes loadNotes_;
  ParamSet params_;
  IntImage features_, givenLabels_;
  LabelImage labels_;
  RegionGraph graph_;
  Annealer annealer_;
  std::vector<FixPoint> fixes_;
  std::vector<FeatureFix> featureFixes_;
  std::vector<int32_t> featureIds_;     // distinct values >= 0 of features_
  std::vector<int32_t> regionFeature_;  // per region: its feature map value (empty: none)
  SegmentTimings timings_;
  mutable ConnectResult lastConnect_;  // of the last picture(), see lastConnect()
};

}  // namespace wt
