// cmd_segment.cpp - `wholetone segment IMAGE --method M [params] [-o labels.png]
// [--overlay overlay.png] [--features F.png] [--eval GT.png[,GT2.png,...]] [--json]`.
//
// Runs one segmenter of segment.h, writes the labels as a 16-bit grey PNG
// (pixel value = region id), an overlay with region boundaries (metrics.h's
// boundary pixels) drawn in red over the photo. --features splits regions
// that cross the boundaries of a feature label map (region_graph.h's
// splitByFeatures, Xu & Kaplan section 2). --eval scores the result against
// ground-truth label maps (metrics.h, averaged over them).
// --json prints one JSON object: method, params, size, regions, edges
// (adjacent region pairs), timings in ms, peakRssKb, eval.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli.h"
#include "wholetone/core/image_io.h"
#include "wholetone/core/json.h"
#include "wholetone/core/stopwatch.h"
#include "wholetone/imgproc/overlay.h"
#include "wholetone/segment/metrics.h"
#include "wholetone/segment/segment.h"
#include "wholetone/threshold/region_graph.h"

namespace wt::cli {
namespace {

const std::vector<std::string> kGroups = {kSegmenterGroups, "limits", "threads"};

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= s.size()) {
    size_t c = s.find(',', start);
    if (c == std::string::npos) c = s.size();
    if (c > start) out.push_back(s.substr(start, c - start));
    start = c + 1;
  }
  return out;
}

// Number of distinct 4-adjacent region pairs.
int64_t countAdjacentPairs(const LabelImage& l) {
  std::vector<uint64_t> pairs;
  const int W = l.width, H = l.height;
  auto add = [&](int32_t a, int32_t b) {
    if (a == b) return;
    if (a > b) std::swap(a, b);
    pairs.push_back(uint64_t(uint32_t(a)) << 32 | uint32_t(b));
  };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = size_t(y) * size_t(W) + size_t(x);
      if (x + 1 < W) add(l.labels[i], l.labels[i + 1]);
      if (y + 1 < H) add(l.labels[i], l.labels[i + size_t(W)]);
    }
  std::sort(pairs.begin(), pairs.end());
  return int64_t(std::unique(pairs.begin(), pairs.end()) - pairs.begin());
}

Status runSegment(const Args& a) {
  if (a.positional.size() != 1) return invalidArgument("segment needs exactly one IMAGE");
  const std::string& path = a.positional[0];
  Stopwatch total, clock;
  const DecodeOptions options = decodeOptionsFrom(a.params);
  DecodeNotes notes;
  auto photoR = loadImageFile(path, options, &notes);
  if (!photoR) return photoR.status();
  printDecodeWarning(path, notes);
  const ImageRGBA8& photo = photoR.value();
  const double decodeMs = clock.lap();

  // Ground truths are read before the (possibly long) segmentation, so a
  // bad file fails fast.
  std::vector<IntImage> gts;
  std::vector<std::string> gtPaths;
  if (a.has("eval")) {
    gtPaths = splitList(a.get("eval"));
    if (gtPaths.empty()) return invalidArgument("--eval needs at least one ground-truth PNG");
    for (const auto& g : gtPaths) {
      auto gi = loadMapFor(g, "ground truth", photo, options);
      if (!gi) return gi.status();
      gts.push_back(gi.take());
    }
  }

  double r = 2.0;
  if (a.has("br-radius")) {
    const std::string t = a.get("br-radius");
    char* end = nullptr;
    r = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || !(r >= 0 && r <= 1000))
      return invalidArgument("--br-radius '" + t + "' must be a number in [0, 1000]");
  }
  IntImage features;
  if (a.has("features")) {
    auto fi = loadMapFor(a.get("features"), "feature map", photo, options);
    if (!fi) return fi.status();
    features = fi.take();
  }

  SegmentStats stats;
  const double cpu0 = cpuMs();
  auto labR = segment(photo, a.params, &stats);
  const double segmentCpuMs = cpuMs() - cpu0;
  if (!labR) return labR.status();
  // High-level features (Xu & Kaplan section 2): split regions that cross a
  // feature boundary.
  double featuresMs = 0;
  int regionsBeforeSplit = labR.value().numRegions;
  if (a.has("features")) {
    clock.restart();
    auto split = splitByFeatures(labR.value(), features);
    if (!split) return split.status();
    labR = split.take();
    WT_RETURN_IF_ERROR(
        checkRegionLimit(labR.value().numRegions, a.params, "the feature-split segmentation"));
    featuresMs = clock.ms();
  }
  const LabelImage& labels = labR.value();

  clock.restart();
  const int64_t edges = countAdjacentPairs(labels);
  const double edgesMs = clock.ms();

  double writeMs = 0;
  if (a.has("o")) {
    clock.restart();
    if (labels.numRegions > 65536)
      return invalidArgument("-o: " + std::to_string(labels.numRegions) +
                             " regions do not fit a 16-bit label PNG (at most 65536)");
    std::vector<uint16_t> v(labels.size());
    for (size_t i = 0; i < v.size(); ++i) v[i] = uint16_t(labels.labels[i]);
    WT_RETURN_IF_ERROR(writeFileBytes(a.get("o"), encodePngGray16(labels.width, labels.height, v)));
    writeMs += clock.ms();
  }
  if (a.has("overlay")) {
    clock.restart();
    ImageRGBA8 ov = photo;
    WT_RETURN_IF_ERROR(drawBoundaries(ov, labels.labels, Rgb8{255, 0, 0}, true));
    WT_RETURN_IF_ERROR(writeFileBytes(a.get("overlay"), encodePngRGBA(ov)));
    writeMs += clock.ms();
  }

  SegmentationMetrics m;
  double evalMs = 0;
  if (!gts.empty()) {
    clock.restart();
    auto mr = evaluateSegmentation(labels, &photo, gts, r);
    if (!mr) return mr.status();
    m = mr.value();
    evalMs = clock.ms();
  }

  const std::string method = a.params.getChoice("method");
  if (a.has("json")) {
    JsonWriter w;
    w.beginObject().key("method").value(method);
    w.key("params").beginObject();
    const std::vector<std::string> groups = expandGroups(kGroups);
    for (const auto& s : paramSpecs()) {
      if (std::find(groups.begin(), groups.end(), std::string(s.group)) == groups.end()) continue;
      w.key(s.name);
      if (s.type == ParamType::Enum)
        w.value(a.params.getChoice(s.name));
      else if (s.type == ParamType::Bool)
        w.value(a.params.getBool(s.name));
      else if (s.type == ParamType::Int)
        w.value(int64_t(a.params.get(s.name)));
      else
        w.value(a.params.get(s.name));
    }
    w.endObject();
    w.key("width").value(labels.width).key("height").value(labels.height);
    w.key("regions").value(labels.numRegions).key("edges").value(edges);
    if (a.has("features")) w.key("regionsBeforeFeatureSplit").value(regionsBeforeSplit);
    w.key("timings").beginObject();
    w.key("decode").value(decodeMs).key("segment").value(stats.milliseconds);
    if (a.has("features")) w.key("features").value(featuresMs);
    w.key("edges").value(edgesMs).key("write").value(writeMs);
    if (!gts.empty()) w.key("eval").value(evalMs);
    w.key("total").value(total.ms());
    w.endObject();
#ifndef __EMSCRIPTEN__
    // Process CPU time of the segmenter (robust when the machine is busy).
    w.key("cpuTimings").beginObject().key("segment").value(segmentCpuMs).endObject();
#else
    (void)segmentCpuMs;
#endif
    w.key("peakRssKb").value(peakMemoryBytes() / 1024);
    if (!gts.empty()) {
      w.key("eval").beginObject();
      w.key("groundTruths").value(m.numGroundTruths).key("radius").value(r);
      w.key("boundaryRecall").value(m.boundaryRecall);
      w.key("undersegmentationError").value(m.undersegmentationError);
      w.key("achievableSegmentationAccuracy").value(m.achievableSegmentationAccuracy);
      w.key("explainedVariation").value(m.explainedVariation);
      w.key("compactness").value(m.compactness);
      w.key("regions").value(m.numRegions);
      w.endObject();
    }
    w.endObject();
    std::printf("%s\n", w.str().c_str());
  } else {
    std::printf("%s: %s, %dx%d, %d regions, %lld adjacent pairs, %.1f ms\n", path.c_str(),
                method.c_str(), labels.width, labels.height, labels.numRegions,
                static_cast<long long>(edges), stats.milliseconds);
    if (!gts.empty())
      std::printf("eval (%d ground truths): BR(%g) %.4f  UE %.4f  ASA %.4f  EV %.4f  CO %.4f\n",
                  m.numGroundTruths, r, m.boundaryRecall, m.undersegmentationError,
                  m.achievableSegmentationAccuracy, m.explainedVariation, m.compactness);
  }
  return Status::ok();
}

CommandRegistration segmentCmd(
    {"segment",
     "segment IMAGE --method meanshift|fh|slic|slico|quickshift [params] [-o labels.png] "
     "[--overlay overlay.png] [--features F.png] [--eval GT.png[,GT2.png,...]] [--json]",
     "Oversegment a photo; write labels (16-bit PNG), a boundary overlay, metrics.",
     {{"o", true, "write the region ids as a 16-bit grey PNG"},
      {"overlay", true, "write the photo with region boundaries drawn in red"},
      {"features", true,
       "feature label map (PNG, same size): split regions crossing its boundaries"},
      {"eval", true, "comma-separated ground-truth label PNGs to score against"},
      {"br-radius", true, "boundary recall tolerance in pixels (default 2)"},
      {"json", false, "print a JSON summary on stdout"}},
     kGroups,
     runSegment});

}  // namespace
}  // namespace wt::cli
