// session.cpp - the pipeline facade. See session.h.
#include "wholetone/threshold/session.h"

#include <algorithm>
#include <cstring>

#include "wholetone/abstract/abstraction.h"
#include "wholetone/core/image_io.h"
#include "wholetone/core/sort.h"
#include "wholetone/core/stopwatch.h"
#include "wholetone/imgproc/overlay.h"
#include "wholetone/imgproc/resize.h"
#include "wholetone/segment/segment.h"
#include "wholetone/threshold/energy.h"
#include "wholetone/threshold/report.h"
#include "wholetone/vector/raster.h"

namespace wt {

Status Session::loadImage(const uint8_t* bytes, size_t size) {
  DecodeNotes notes;
  auto img = decodeImage(bytes, size, decodeOptionsFrom(params_), &notes);
  if (!img) return img.status();
  photo_ = img.take();
  loadNotes_ = std::move(notes);
  dropSegmentation();
  return Status::ok();
}

namespace {
// A working copy by area averaging, or an empty image when the photo is
// its own working copy.
Result<ImageRGBA8> workingCopyFor(const ImageRGBA8& photo, const ParamSet& params) {
  int w = 0, h = 0;
  workingSize(photo.width, photo.height, int64_t(params.get("working-pixels")), w, h);
  if (w == photo.width && h == photo.height) return ImageRGBA8();
  return resizeArea(photo, w, h);
}

// Exact integer maps between a size `big` and a smaller size `small` on one
// axis: the centre of small pixel i lies in big pixel floor((2i+1)*big /
// (2*small)); big pixel j's centre lies in small pixel floor((2j+1)*small /
// (2*big)). For small <= big the round trip small -> big -> small is the
// identity (the centre's image lies within half a small pixel of i + 0.5).
int toSmall(int j, int big, int small) {
  return int((2 * int64_t(j) + 1) * small / (2 * int64_t(big)));
}
int toBig(int i, int big, int small) {
  return int((2 * int64_t(i) + 1) * big / (2 * int64_t(small)));
}
}  // namespace

void Session::toWorking(int x, int y, int& wx, int& wy) const {
  const ImageRGBA8& w = working();
  wx = x < 0 || x >= photo_.width ? -1 : toSmall(x, photo_.width, w.width);
  wy = y < 0 || y >= photo_.height ? -1 : toSmall(y, photo_.height, w.height);
}

void Session::toPhoto(int wx, int wy, int& x, int& y) const {
  const ImageRGBA8& w = working();
  x = toBig(wx, photo_.width, w.width);
  y = toBig(wy, photo_.height, w.height);
}

Status Session::setImage(const uint8_t* rgba, size_t size, int width, int height) {
  if (width <= 0 || height <= 0)
    return invalidArgument("image size " + std::to_string(width) + "x" + std::to_string(height) +
                           " must be positive");
  int64_t px = int64_t(width) * height;
  if (px > int64_t(params_.get("max-pixels")))
    return tooLarge("image is " + std::to_string(width) + "x" + std::to_string(height) +
                    ", above the limit of " + std::to_string(int64_t(params_.get("max-pixels"))) +
                    " pixels");
  if (size != size_t(px) * 4)
    return invalidArgument("pixel buffer has " + std::to_string(size) + " bytes, expected " +
                           std::to_string(size_t(px) * 4) + " (RGBA)");
  ImageRGBA8 img;
  img.width = width;
  img.height = height;
  img.pixels.assign(rgba, rgba + size);
  photo_ = std::move(img);
  loadNotes_ = DecodeNotes();
  dropSegmentation();
  return Status::ok();
}

// Everything that belongs to the previous photo.
void Session::dropSegmentation() {
  auto work = workingCopyFor(photo_, params_);  // fails only for sizes fitToPixels never gives
  work_ = work ? work.take() : ImageRGBA8();
  features_ = IntImage();
  featureIds_.clear();
  featureFixes_.clear();
  regionFeature_.clear();
  givenLabels_ = IntImage();
  labels_ = LabelImage();
  graph_ = RegionGraph();
  fixes_.clear();
}

// Applies changed parameters as the registry says (ParamSpec::apply): live
// ones to the running optimisation, once per kind (one reheat per kind,
// however many weights changed; the exponent and p rebuild the edge costs
// but keep the assignment, like a weight); restart ones start a fresh run;
// the others wait for the next segment() or photo, or only change the
// picture or the export.
Status Session::applyChanges(const std::vector<std::string>& names) {
  if (!isSegmented()) return Status::ok();
  bool weights = false, target = false, contrast = false, options = false, fresh = false;
  for (const auto& name : names) {
    const ParamSpec* s = findParam(name);
    if (!s) continue;
    if (s->apply == ParamApply::Restart)
      fresh = true;
    else if (s->apply != ParamApply::Live)
      continue;
    else if (name == "target-area")
      target = true;
    else if (name == "exponent" || name == "p")
      contrast = true;
    else if (std::strcmp(s->group, "energy") == 0)
      weights = true;
    else
      options = true;
  }
  if (fresh) return startOptimisation();
  auto e = energyParamsFrom(params_);
  if (!e) return e.status();
  if (weights) WT_RETURN_IF_ERROR(annealer_.setWeights(e.value().weights));
  if (target) WT_RETURN_IF_ERROR(annealer_.setTargetArea(e.value().targetArea));
  if (contrast) WT_RETURN_IF_ERROR(annealer_.setContrast(e.value().exponent, e.value().p));
  if (options) {
    auto o = annealOptionsFrom(params_);
    if (!o) return o.status();
    WT_RETURN_IF_ERROR(annealer_.setLiveOptions(o.value()));
  }
  return Status::ok();
}

Status Session::setParam(const std::string& name, double value) {
  return setParams({{name, value}});
}

Status Session::setParams(const std::vector<std::pair<std::string, double>>& values) {
  ParamSet next = params_;
  for (const auto& kv : values) WT_RETURN_IF_ERROR(next.set(kv.first, kv.second));
  auto e = energyParamsFrom(next);  // e.g. all weights zero
  if (!e) return e.status();
  auto o = annealOptionsFrom(next);
  if (!o) return o.status();
  ParamSet prev = params_;
  params_ = next;
  std::vector<std::string> names;
  for (const auto& kv : values) names.push_back(kv.first);
  Status s = applyChanges(names);
  if (!s) params_ = prev;
  return s;
}

Status Session::setParamText(const std::string& name, const std::string& text) {
  ParamSet probe = params_;
  WT_RETURN_IF_ERROR(probe.setFromString(name, text));
  return setParam(name, probe.get(name));
}

Status Session::applyPreset(const std::string& name) {
  ParamSet next = params_;
  WT_RETURN_IF_ERROR(wt::applyPreset(name, next));
  std::vector<std::pair<std::string, double>> values;
  for (const auto& spec : paramSpecs())  // only what the preset changes
    if (next.get(spec.name) != params_.get(spec.name))
      values.emplace_back(spec.name, next.get(spec.name));
  return setParams(values);
}

// A feature or label map must cover the photo or the working copy pixel for
// pixel.
Status Session::checkMap(const IntImage& m, const std::string& what) const {
  if (!hasImage()) return invalidArgument("load a photo before its " + what);
  const ImageRGBA8& w = working();
  if ((m.width != photo_.width || m.height != photo_.height) &&
      (m.width != w.width || m.height != w.height))
    return invalidArgument(
        what + " is " + std::to_string(m.width) + "x" + std::to_string(m.height) +
        " but the photo is " + std::to_string(photo_.width) + "x" + std::to_string(photo_.height) +
        (isWorkingCopy()
             ? " (working copy " + std::to_string(w.width) + "x" + std::to_string(w.height) + ")"
             : std::string()));
  if (m.values.size() != size_t(m.width) * size_t(m.height))
    return invalidArgument(what + " has the wrong number of values");
  return Status::ok();
}

Status Session::setFeatures(const IntImage& f) {
  WT_RETURN_IF_ERROR(checkMap(f, "feature map"));
  features_ = f;
  // The distinct ids, in one pass (runs of one value are the common case).
  std::vector<int32_t> ids;
  int32_t last = -1;
  for (int32_t v : f.values)
    if (v >= 0 && v != last) {
      ids.push_back(v);
      last = v;
    }
  stableSort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  featureIds_ = std::move(ids);
  std::vector<FeatureFix> kept;
  for (const auto& ff : featureFixes_)
    if (std::binary_search(featureIds_.begin(), featureIds_.end(), ff.feature)) kept.push_back(ff);
  featureFixes_ = std::move(kept);
  return Status::ok();
}

void Session::clearFeatures() {
  features_ = IntImage();
  featureIds_.clear();
  featureFixes_.clear();
}

Status Session::useLabels(const IntImage& l) {
  WT_RETURN_IF_ERROR(checkMap(l, "label map"));
  for (int32_t v : l.values)
    if (v < 0) return invalidArgument("negative label id");
  givenLabels_ = l;
  return Status::ok();
}

void Session::clearLabels() { givenLabels_ = IntImage(); }

std::string Session::segmenterName() const {
  return hasGivenLabels() ? "labels" : params_.getChoice("method");
}

// A photo-sized map sampled at the working copy's pixels (each working
// pixel takes the value of the photo pixel under its centre); a map already
// at the working size is returned as it is.
IntImage Session::toWorkingMap(const IntImage& m) const {
  const ImageRGBA8& w = working();
  if (m.width == w.width && m.height == w.height) return m;
  IntImage out;
  out.width = w.width;
  out.height = w.height;
  out.values.resize(size_t(w.width) * size_t(w.height));
  std::vector<int> col(size_t(w.width));
  for (int x = 0; x < w.width; ++x) col[size_t(x)] = toBig(x, m.width, w.width);
  for (int y = 0; y < w.height; ++y) {
    const int32_t* row = &m.values[size_t(toBig(y, m.height, w.height)) * size_t(m.width)];
    int32_t* o = &out.values[size_t(y) * size_t(w.width)];
    for (int x = 0; x < w.width; ++x) o[x] = row[col[size_t(x)]];
  }
  return out;
}

Status Session::segment(const SegmentProgress& progress) {
  if (!hasImage()) return invalidArgument("no photo loaded");
  SegmentTimings t;
  Stopwatch clock;
  CpuStopwatch cpu;
  // A new working size ("working-pixels" changed): a new working copy,
  // committed with the segmentation (on failure the old pair stays; the
  // old copy is only kept aside, never copied, when the size changes).
  int w = 0, h = 0;
  workingSize(photo_.width, photo_.height, int64_t(params_.get("working-pixels")), w, h);
  const bool resized = w != working().width || h != working().height;
  ImageRGBA8 prevWork;
  if (resized) {
    auto work = workingCopyFor(photo_, params_);
    if (!work) return work.status();
    prevWork = std::move(work_);
    work_ = work.take();
  }
  Status s = segmentWorkingCopy(t, clock, cpu, nullptr, progress);
  if (!s) {
    if (resized) work_ = std::move(prevWork);
    return s;
  }
  timings_ = t;
  return Status::ok();
}

// segment() on the current working copy. Given labels and features are
// checked against the photo or working size when set; a working size
// changed since then is caught here.
Status Session::segmentFromLanes(std::vector<GrownLane>& lanes) {
  if (!hasImage()) return invalidArgument("no photo loaded");
  if (params_.getChoice("method") != "regiongrowth")
    return invalidArgument("segmentFromLanes needs the regiongrowth segmenter, not '" +
                           params_.getChoice("method") + "'");
  if (hasGivenLabels()) return invalidArgument("segmentFromLanes: given labels are in use");
  int w = 0, h = 0;
  workingSize(photo_.width, photo_.height, int64_t(params_.get("working-pixels")), w, h);
  if (w != working().width || h != working().height)
    return invalidArgument("segmentFromLanes: the working size changed; segment() makes the copy");
  SegmentTimings t;
  Stopwatch clock;
  CpuStopwatch cpu;
  WT_RETURN_IF_ERROR(segmentWorkingCopy(t, clock, cpu, &lanes));
  timings_ = t;
  return Status::ok();
}

SegmentEstimate Session::estimateSegmentation() const {
  if (!hasImage() || hasGivenLabels()) return {};
  int w = 0, h = 0;
  workingSize(photo_.width, photo_.height, int64_t(params_.get("working-pixels")), w, h);
  return wt::estimateSegmentation(params_, w, h);
}

Result<SegmentEstimate> Session::estimateSegmentation(
    const std::vector<std::pair<std::string, double>>& values) const {
  ParamSet next = params_;
  for (const auto& kv : values) WT_RETURN_IF_ERROR(next.set(kv.first, kv.second));
  if (!hasImage() || hasGivenLabels()) return SegmentEstimate{};
  int w = 0, h = 0;
  workingSize(photo_.width, photo_.height, int64_t(next.get("working-pixels")), w, h);
  return wt::estimateSegmentation(next, w, h);
}

Status Session::segmentWorkingCopy(SegmentTimings& t, Stopwatch& clock, CpuStopwatch& cpu,
                                   std::vector<GrownLane>* lanes, const SegmentProgress& progress) {
  const ImageRGBA8& work = working();
  auto fits = [&](const IntImage& m) {
    return (m.width == work.width && m.height == work.height) ||
           (m.width == photo_.width && m.height == photo_.height);
  };
  if (hasGivenLabels() && !fits(givenLabels_))
    return invalidArgument("the label map no longer fits the working copy");
  if (hasFeatures() && !fits(features_))
    return invalidArgument("the feature map no longer fits the working copy");
  IntImage features = hasFeatures() ? toWorkingMap(features_) : IntImage();
  LabelImage labels;
  if (hasGivenLabels()) {
    IntImage given = toWorkingMap(givenLabels_);
    labels.width = given.width;
    labels.height = given.height;
    labels.labels = std::move(given.values);
    int32_t mx = -1;
    for (int32_t v : labels.labels) mx = v > mx ? v : mx;
    labels.numRegions = mx + 1;
    relabelConnected(labels);
    WT_RETURN_IF_ERROR(checkRegionLimit(labels.numRegions, params_, "the label map"));
  } else if (lanes) {
    auto raw = segmentRegionGrowthFromLanes(work, params_, *lanes);
    if (!raw) return raw.status();
    auto seg = segmentGiven(work, params_, raw.take());
    if (!seg) return seg.status();
    labels = seg.take();
  } else {
    auto seg = wt::segment(work, params_, nullptr, progress);
    if (!seg) return seg.status();
    labels = seg.take();
  }
  t.segment = clock.lap();
  t.segmentCpu = cpu.lap();
  if (hasFeatures()) {
    auto split = splitByFeatures(labels, features);
    if (!split) return split.status();
    labels = split.take();
    WT_RETURN_IF_ERROR(
        checkRegionLimit(labels.numRegions, params_, "the feature-split segmentation"));
  }
  auto graph = buildRegionGraph(labels, work, hasFeatures() ? &features : nullptr);
  if (!graph) return graph.status();
  WT_RETURN_IF_ERROR(energyParamsFrom(params_).status());
  WT_RETURN_IF_ERROR(annealOptionsFrom(params_).status());
  // Each region's feature (after the split, one per region).
  std::vector<int32_t> regionFeature;
  if (hasFeatures()) {
    regionFeature.assign(size_t(labels.numRegions), -1);
    for (size_t i = 0; i < labels.labels.size(); ++i)
      regionFeature[size_t(labels.labels[i])] = features.values[i];
  }
  // Commit only when everything succeeded.
  labels_ = std::move(labels);
  graph_ = graph.take();
  regionFeature_ = std::move(regionFeature);
  WT_RETURN_IF_ERROR(startOptimisation());
  t.graph = clock.lap();
  t.graphCpu = cpu.lap();
  return Status::ok();
}

// A fresh run on the current graph with the current parameters; the fixes
// are part of the problem from the start: pinned first, then the run begins
// anew (so pinning leaves no reheat behind).
Status Session::startOptimisation() {
  auto e = energyParamsFrom(params_);
  if (!e) return e.status();
  auto o = annealOptionsFrom(params_);
  if (!o) return o.status();
  WT_RETURN_IF_ERROR(annealer_.init(graph_, e.value(), o.value()));
  // One fix point per region, as fixAt keeps them: after a re-segmentation
  // two points can fall in one region, and the later one stays (its pin is
  // the one that wins below, so the picture is the same; only the list
  // shrinks, and a reload that re-applies the points by fixAt agrees).
  {
    std::vector<FixPoint> kept;
    std::vector<char> seen(size_t(graph_.numRegions), 0);
    for (size_t i = fixes_.size(); i-- > 0;) {
      auto r = regionAt(fixes_[i].x, fixes_[i].y);
      if (!r) return r.status();
      if (seen[size_t(r.value())]) continue;
      seen[size_t(r.value())] = 1;
      kept.push_back(fixes_[i]);
    }
    std::reverse(kept.begin(), kept.end());
    fixes_ = std::move(kept);
  }
  // Features first, then the points (a later pin of a region wins).
  std::vector<std::pair<int, FixValue>> pins;
  const std::vector<char> pointFixed = pointFixedRegions();
  for (const auto& ff : featureFixes_) featurePins(ff, pointFixed, pins);
  for (const auto& f : fixes_) {
    auto r = regionAt(f.x, f.y);
    if (!r) return r.status();
    pins.emplace_back(r.value(), f.value);
  }
  if (!pins.empty()) {
    WT_RETURN_IF_ERROR(annealer_.fix(pins));
    WT_RETURN_IF_ERROR(annealer_.restart(o.value().seed));
  }
  return Status::ok();
}

// ---- fixes by feature --------------------------------------------------------

FixValue Session::featureFixOf(int region) const {
  if (regionFeature_.empty()) return FixValue::Free;
  const int32_t id = regionFeature_[size_t(region)];
  for (const auto& ff : featureFixes_)
    if (ff.feature == id) return ff.value;
  return FixValue::Free;
}

std::vector<char> Session::pointFixedRegions() const {
  std::vector<char> fixed(size_t(graph_.numRegions), 0);
  for (const auto& p : fixes_) {
    auto r = regionAt(p.x, p.y);
    if (r) fixed[size_t(r.value())] = 1;
  }
  return fixed;
}

void Session::featurePins(const FeatureFix& f, const std::vector<char>& pointFixed,
                          std::vector<std::pair<int, FixValue>>& pins) const {
  if (regionFeature_.empty()) return;
  for (int i = 0; i < graph_.numRegions; ++i)
    if (regionFeature_[size_t(i)] == f.feature && !pointFixed[size_t(i)])
      pins.emplace_back(i, f.value);
}

Status Session::checkFeatureId(int32_t id, const std::string& where) const {
  if (!hasFeatures())
    return invalidArgument(where + "feature " + std::to_string(id) +
                           " does not exist: no features are painted or loaded");
  if (std::binary_search(featureIds_.begin(), featureIds_.end(), id)) return Status::ok();
  std::string list;
  for (size_t k = 0; k < featureIds_.size() && k < 12; ++k)
    list += (k ? ", " : "") + std::to_string(featureIds_[k]);
  if (featureIds_.size() > 12) list += ", ...";
  return invalidArgument(where + "feature " + std::to_string(id) + " does not exist" +
                         (featureIds_.empty() ? std::string(": the feature map is empty")
                                              : " (the features are " + list + ")"));
}

Status Session::fixFeature(int32_t id, FixValue v) {
  WT_RETURN_IF_ERROR(checkFeatureId(id, ""));
  std::vector<FeatureFix> next;
  for (const auto& ff : featureFixes_)
    if (ff.feature != id) next.push_back(ff);
  if (v != FixValue::Free) next.push_back({id, v});
  if (isSegmented()) {
    std::vector<std::pair<int, FixValue>> pins;
    featurePins({id, v}, pointFixedRegions(), pins);
    if (!pins.empty()) WT_RETURN_IF_ERROR(annealer_.fix(pins));
  }
  featureFixes_ = std::move(next);
  return Status::ok();
}

int Session::featureRegionCount(int32_t id) const {
  int n = 0;
  for (int32_t f : regionFeature_) n += f == id;
  return n;
}

Status Session::requireSegmented() const {
  return isSegmented() ? Status::ok() : invalidArgument("the photo is not segmented yet");
}

Result<int> Session::regionAt(int x, int y) const {
  WT_RETURN_IF_ERROR(requireSegmented());
  if (x < 0 || y < 0 || x >= photo_.width || y >= photo_.height)
    return invalidArgument("point (" + std::to_string(x) + ", " + std::to_string(y) +
                           ") is outside the " + std::to_string(photo_.width) + "x" +
                           std::to_string(photo_.height) + " photo");
  int wx = 0, wy = 0;
  toWorking(x, y, wx, wy);
  return int(labels_.labels[size_t(wy) * size_t(labels_.width) + size_t(wx)]);
}

// The photo pixel that stands for a region: its first working pixel in
// raster order, mapped to the photo (which maps back to that pixel).
bool Session::regionPixel(int region, int& x, int& y) const {
  const BBox& bb = graph_.bbox[size_t(region)];
  for (int wy = bb.y0; wy < bb.y1; ++wy)
    for (int wx = bb.x0; wx < bb.x1; ++wx)
      if (labels_.labels[size_t(wy) * size_t(labels_.width) + size_t(wx)] == region) {
        toPhoto(wx, wy, x, y);
        return true;
      }
  return false;
}

Result<int> Session::fixAt(int x, int y, FixValue v) {
  auto r = regionAt(x, y);
  if (!r) return r;
  // Unpinning a point gives the region back to its feature's fix, if any.
  WT_RETURN_IF_ERROR(annealer_.fix(r.value(), v == FixValue::Free ? featureFixOf(r.value()) : v));
  // One fix point per region: replace any earlier point in the same region.
  std::vector<FixPoint> kept;
  for (const auto& f : fixes_) {
    auto fr = regionAt(f.x, f.y);
    if (fr && fr.value() != r.value()) kept.push_back(f);
  }
  if (v != FixValue::Free) kept.push_back({x, y, v});
  fixes_ = std::move(kept);
  return r;
}

Status Session::fixRegion(int region, FixValue v) {
  WT_RETURN_IF_ERROR(requireSegmented());
  if (region < 0 || region >= graph_.numRegions)
    return invalidArgument("region id " + std::to_string(region) + " is out of range [0, " +
                           std::to_string(graph_.numRegions - 1) + "]");
  int x = 0, y = 0;
  if (!regionPixel(region, x, y))
    return Status(StatusCode::Internal, "region " + std::to_string(region) + " has no pixel");
  return fixAt(x, y, v).status();
}

Status Session::setFixes(const std::vector<FixRequest>& list, const std::string& source) {
  WT_RETURN_IF_ERROR(requireSegmented());
  std::vector<FixPoint> points;
  std::vector<int> regions;  // one fix point per region: a later entry replaces an earlier one
  std::vector<FeatureFix> features;  // one per feature, likewise
  for (size_t k = 0; k < list.size(); ++k) {
    const FixRequest& f = list[k];
    const std::string where = source + ": fix " + std::to_string(k);
    if (f.region < 0 && f.feature >= 0) {
      WT_RETURN_IF_ERROR(checkFeatureId(f.feature, where + ": "));
      for (size_t i = 0; i < features.size(); ++i)
        if (features[i].feature == f.feature) {
          features.erase(features.begin() + long(i));
          break;
        }
      if (f.value != FixValue::Free) features.push_back({f.feature, f.value});
      continue;
    }
    FixPoint p;
    p.value = f.value;
    int region = f.region;
    if (region >= 0) {
      if (region >= graph_.numRegions)
        return invalidArgument(where + ": region " + std::to_string(region) + " is outside 0.." +
                               std::to_string(graph_.numRegions - 1));
      regionPixel(region, p.x, p.y);
    } else {
      if (f.x < 0 || f.y < 0 || f.x >= photo_.width || f.y >= photo_.height)
        return invalidArgument(where + ": pixel (" + std::to_string(f.x) + ", " +
                               std::to_string(f.y) + ") is outside the " +
                               std::to_string(photo_.width) + "x" + std::to_string(photo_.height) +
                               " image");
      p.x = f.x;
      p.y = f.y;
      region = regionAt(p.x, p.y).value();
    }
    for (size_t i = 0; i < regions.size(); ++i)
      if (regions[i] == region) {
        regions.erase(regions.begin() + long(i));
        points.erase(points.begin() + long(i));
        break;
      }
    if (p.value == FixValue::Free) continue;
    regions.push_back(region);
    points.push_back(p);
  }
  fixes_ = std::move(points);  // checked above: the fresh run cannot refuse them
  featureFixes_ = std::move(features);
  return startOptimisation();
}

void Session::clearFixes() {
  if (isSegmented()) {
    std::vector<std::pair<int, FixValue>> pins;
    const std::vector<char> pointFixed = pointFixedRegions();
    for (const auto& ff : featureFixes_)
      featurePins({ff.feature, FixValue::Free}, pointFixed, pins);
    for (const auto& f : fixes_) {
      auto r = regionAt(f.x, f.y);
      if (r) pins.emplace_back(r.value(), FixValue::Free);
    }
    if (!pins.empty()) annealer_.fix(pins);
  }
  fixes_.clear();
  featureFixes_.clear();
}

FixValue Session::fixedValue(int region) const {
  return isSegmented() ? annealer_.fixed(region) : FixValue::Free;
}

Progress Session::step(int64_t budgetVisits) {
  if (!isSegmented()) return Progress();
  return annealer_.step(budgetVisits);
}

Progress Session::progress() const { return isSegmented() ? annealer_.progress() : Progress(); }

Status Session::restart(uint64_t seed) {
  WT_RETURN_IF_ERROR(requireSegmented());
  WT_RETURN_IF_ERROR(params_.set("seed", double(seed)));
  return annealer_.restart(seed);
}

Status Session::restoreBest(const Assignment& a) {
  WT_RETURN_IF_ERROR(requireSegmented());
  return annealer_.restoreBest(a);
}

namespace {
void prepare(ImageRGBA8& out, int w, int h) {
  out.width = w;
  out.height = h;
  out.pixels.resize(size_t(w) * size_t(h) * 4);
}
}  // namespace

Result<Picture> Session::picture() const {
  WT_RETURN_IF_ERROR(requireSegmented());
  std::vector<int8_t> fixedMask(size_t(graph_.numRegions));
  for (int i = 0; i < graph_.numRegions; ++i) fixedMask[size_t(i)] = int8_t(annealer_.fixed(i));
  auto pic = postProcess(labels_, graph_, annealer_.best(), fixedMask, params_);
  lastConnect_ = pic ? pic.value().connect : ConnectResult();
  return pic;
}

void Session::renderIslands(ImageRGBA8& out) const {
  renderResult(out);
  if (!isSegmented() || lastConnect_.marks.size() != labels_.size()) return;
  for (size_t i = 0; i < labels_.size(); ++i) {
    const uint8_t m = lastConnect_.marks[i];
    if (m == 0) continue;
    uint8_t* p = &out.pixels[4 * i];
    if (m == 1)  // an island, before bridging
      p[0] = 230, p[1] = 30, p[2] = 30;
    else  // a bridge or the frame
      p[0] = 20, p[1] = 110, p[2] = 240;
  }
}

void Session::renderResult(ImageRGBA8& out) const {
  if (!isSegmented()) return;
  prepare(out, labels_.width, labels_.height);
  auto pic = picture();
  Bitmap raster;
  if (pic) {
    raster = pic.value().bitmap;
    drawStrokes(raster, pic.value().lines, pic.value().lineWidth, 1.0);
  } else {  // post-processing options out of range: show the plain assignment
    raster.width = labels_.width;
    raster.height = labels_.height;
    raster.bits.resize(labels_.size());
    for (size_t i = 0; i < labels_.size(); ++i)
      raster.bits[i] = annealer_.best()[size_t(labels_.labels[i])];
  }
  for (size_t i = 0; i < labels_.size(); ++i) {
    uint8_t v = raster.bits[i] ? 0 : 255;
    uint8_t* p = &out.pixels[4 * i];
    p[0] = p[1] = p[2] = v;
    p[3] = 255;
  }
}

// At the photo's size: without a working copy the picture is the photo's
// size already (and the PNG is its bitmap, exactly as before working
// copies existed); with one, both are drawn from the traced paths at the
// photo's size.
Result<std::vector<uint8_t>> Session::exportPng() const {
  auto pic = picture();
  if (!pic) return pic.status();
  return exportPng(pic.value());
}

Result<std::string> Session::exportSvg() const {
  auto pic = picture();
  if (!pic) return pic.status();
  return exportSvg(pic.value());
}

Result<std::vector<uint8_t>> Session::exportPng(const Picture& pic, int outW, int outH) const {
  if (outW <= 0 || outH <= 0) {
    if (!isWorkingCopy()) return picturePng(pic);
    outW = photo_.width;
    outH = photo_.height;
  }
  return picturePngAt(pic, params_, outW, outH);
}

Result<std::string> Session::exportSvg(const Picture& pic, int outW, int outH) const {
  if (outW <= 0 || outH <= 0) {
    if (!isWorkingCopy()) return pictureSvg(pic, params_);
    outW = photo_.width;
    outH = photo_.height;
  }
  return pictureSvgAt(pic, params_, outW, outH);
}

void Session::renderSegments(ImageRGBA8& out) const {
  if (!isSegmented()) return;
  out = working();
  drawBoundaries(out, labels_.labels, Rgb8{230, 20, 20}, true);
}

void Session::renderMeanColours(ImageRGBA8& out) const {
  if (!isSegmented()) return;
  prepare(out, labels_.width, labels_.height);
  for (size_t i = 0; i < labels_.size(); ++i) {
    const Rgb8& c = graph_.rgb[size_t(labels_.labels[i])];
    uint8_t* p = &out.pixels[4 * i];
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
    p[3] = 255;
  }
}

std::string Session::reportJson() const { return thresholdReportJson(*this); }

}  // namespace wt
