// session.cpp - the pipeline facade. See session.h.
#include "wholetone/threshold/session.h"

#include <cstring>

#include "wholetone/core/image_io.h"
#include "wholetone/core/stopwatch.h"
#include "wholetone/imgproc/overlay.h"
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
  features_ = IntImage();
  givenLabels_ = IntImage();
  labels_ = LabelImage();
  graph_ = RegionGraph();
  fixes_.clear();
}

// Applies changed parameters as the registry says (ParamSpec::apply): live
// ones to the running optimisation, once per kind (one reheat per kind,
// however many weights changed); restart ones (among them the exponent and
// p, which change every edge's cost) start a fresh run; the others wait for
// the next segment() or photo, or only change the picture or the export.
Status Session::applyChanges(const std::vector<std::string>& names) {
  if (!isSegmented()) return Status::ok();
  bool weights = false, target = false, options = false, fresh = false;
  for (const auto& name : names) {
    const ParamSpec* s = findParam(name);
    if (!s) continue;
    if (s->apply == ParamApply::Restart)
      fresh = true;
    else if (s->apply != ParamApply::Live)
      continue;
    else if (name == "target-area")
      target = true;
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

// A feature or label map must cover the photo pixel for pixel.
Status Session::checkMap(const IntImage& m, const std::string& what) const {
  if (!hasImage()) return invalidArgument("load a photo before its " + what);
  if (m.width != photo_.width || m.height != photo_.height)
    return invalidArgument(what + " is " + std::to_string(m.width) + "x" +
                           std::to_string(m.height) + " but the photo is " +
                           std::to_string(photo_.width) + "x" + std::to_string(photo_.height));
  if (m.values.size() != size_t(m.width) * size_t(m.height))
    return invalidArgument(what + " has the wrong number of values");
  return Status::ok();
}

Status Session::setFeatures(const IntImage& f) {
  WT_RETURN_IF_ERROR(checkMap(f, "feature map"));
  features_ = f;
  return Status::ok();
}

void Session::clearFeatures() { features_ = IntImage(); }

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

Status Session::segment() {
  if (!hasImage()) return invalidArgument("no photo loaded");
  SegmentTimings t;
  Stopwatch clock;
  LabelImage labels;
  if (hasGivenLabels()) {
    labels.width = givenLabels_.width;
    labels.height = givenLabels_.height;
    labels.labels = givenLabels_.values;
    int32_t mx = -1;
    for (int32_t v : labels.labels) mx = v > mx ? v : mx;
    labels.numRegions = mx + 1;
    relabelConnected(labels);
    WT_RETURN_IF_ERROR(checkRegionLimit(labels.numRegions, params_, "the label map"));
  } else {
    auto seg = wt::segment(photo_, params_);
    if (!seg) return seg.status();
    labels = seg.take();
  }
  t.segment = clock.lap();
  if (hasFeatures()) {
    auto split = splitByFeatures(labels, features_);
    if (!split) return split.status();
    labels = split.take();
    WT_RETURN_IF_ERROR(
        checkRegionLimit(labels.numRegions, params_, "the feature-split segmentation"));
  }
  auto graph = buildRegionGraph(labels, photo_, hasFeatures() ? &features_ : nullptr);
  if (!graph) return graph.status();
  WT_RETURN_IF_ERROR(energyParamsFrom(params_).status());
  WT_RETURN_IF_ERROR(annealOptionsFrom(params_).status());
  // Commit only when everything succeeded.
  labels_ = std::move(labels);
  graph_ = graph.take();
  WT_RETURN_IF_ERROR(startOptimisation());
  t.graph = clock.lap();
  timings_ = t;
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
  for (const auto& f : fixes_) {
    auto r = regionAt(f.x, f.y);
    if (!r) return r.status();
    WT_RETURN_IF_ERROR(annealer_.fix(r.value(), f.value));
  }
  if (!fixes_.empty()) WT_RETURN_IF_ERROR(annealer_.restart(o.value().seed));
  return Status::ok();
}

Status Session::requireSegmented() const {
  return isSegmented() ? Status::ok() : invalidArgument("the photo is not segmented yet");
}

Result<int> Session::regionAt(int x, int y) const {
  WT_RETURN_IF_ERROR(requireSegmented());
  if (x < 0 || y < 0 || x >= labels_.width || y >= labels_.height)
    return invalidArgument("point (" + std::to_string(x) + ", " + std::to_string(y) +
                           ") is outside the " + std::to_string(labels_.width) + "x" +
                           std::to_string(labels_.height) + " photo");
  return int(labels_.labels[size_t(y) * size_t(labels_.width) + size_t(x)]);
}

Result<int> Session::fixAt(int x, int y, FixValue v) {
  auto r = regionAt(x, y);
  if (!r) return r;
  WT_RETURN_IF_ERROR(annealer_.fix(r.value(), v));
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
  // Its first pixel in raster order stands for it.
  const BBox& bb = graph_.bbox[size_t(region)];
  for (int y = bb.y0; y < bb.y1; ++y)
    for (int x = bb.x0; x < bb.x1; ++x)
      if (labels_.labels[size_t(y) * size_t(labels_.width) + size_t(x)] == region) {
        auto r = fixAt(x, y, v);
        return r.status();
      }
  return Status(StatusCode::Internal, "region " + std::to_string(region) + " has no pixel");
}

Status Session::setFixes(const std::vector<FixRequest>& list, const std::string& source) {
  WT_RETURN_IF_ERROR(requireSegmented());
  std::vector<FixPoint> points;
  std::vector<int> regions;  // one fix point per region: a later entry replaces an earlier one
  for (size_t k = 0; k < list.size(); ++k) {
    const FixRequest& f = list[k];
    const std::string where = source + ": fix " + std::to_string(k);
    FixPoint p;
    p.value = f.value;
    int region = f.region;
    if (region >= 0) {
      if (region >= graph_.numRegions)
        return invalidArgument(where + ": region " + std::to_string(region) + " is outside 0.." +
                               std::to_string(graph_.numRegions - 1));
      const BBox& bb =
          graph_.bbox[size_t(region)];  // its first pixel in raster order stands for it
      bool found = false;
      for (int y = bb.y0; y < bb.y1 && !found; ++y)
        for (int x = bb.x0; x < bb.x1 && !found; ++x)
          if (labels_.labels[size_t(y) * size_t(labels_.width) + size_t(x)] == region) {
            p.x = x;
            p.y = y;
            found = true;
          }
    } else {
      if (f.x < 0 || f.y < 0 || f.x >= labels_.width || f.y >= labels_.height)
        return invalidArgument(where + ": pixel (" + std::to_string(f.x) + ", " +
                               std::to_string(f.y) + ") is outside the " +
                               std::to_string(labels_.width) + "x" +
                               std::to_string(labels_.height) + " image");
      p.x = f.x;
      p.y = f.y;
      region = labels_.labels[size_t(p.y) * size_t(labels_.width) + size_t(p.x)];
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
  return startOptimisation();
}

void Session::clearFixes() {
  if (isSegmented())
    for (const auto& f : fixes_) {
      auto r = regionAt(f.x, f.y);
      if (r) annealer_.fix(r.value(), FixValue::Free);
    }
  fixes_.clear();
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
  return postProcess(labels_, graph_, annealer_.best(), fixedMask, params_);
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

Result<std::vector<uint8_t>> Session::exportPng() const {
  auto pic = picture();
  if (!pic) return pic.status();
  return picturePng(pic.value());
}

Result<std::string> Session::exportSvg() const {
  auto pic = picture();
  if (!pic) return pic.status();
  return pictureSvg(pic.value(), params_);
}

void Session::renderSegments(ImageRGBA8& out) const {
  if (!isSegmented()) return;
  out = photo_;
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
