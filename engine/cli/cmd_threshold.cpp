// cmd_threshold.cpp - `wholetone threshold IMAGE [segmenter options]
// [--features F.png] [--w-col .. --w-area .. --target-area .. --w-alike ..
// --w-opp .. --w-group .. --p .. --subgraph k --seed s] -o out.png
// [--report report.json] [--dump-graph graph.json] [--fix fixes.json] [--json]`
//
// Artistic thresholding (Xu & Kaplan 2008): segment (section 2, segment.h,
// or --labels to reuse a 16-bit label PNG), optionally split by high-level
// features, build the region adjacency graph, anneal (sections 4 and 6) and
// draw every pixel of region i in b_i.
//
// --fix FILE: JSON, either an array or {"fixes": [...]}, of entries
//   {"region": i, "value": "black"|"white"|"free"|1|0} or
//   {"x": X, "y": Y, "value": ...} (the region under that pixel).
// --report FILE: {"assignment":[1 = black, region order], "energy":{total,
//   col,area,alike,opp,group}, "regions", "edges", "temperatureSteps",
//   "visits", "seed", "algorithm", "timings":{ms per stage}}.
// --dump-graph FILE: {"format":"wholetone-graph/1", "width", "height",
//   "regions":[{"area","lab":[L,a,b],"dBlack","dWhite","feature","fixed"}],
//   "edges":[{"a","b","length","d","p"}], "weights":{col,area,alike,opp,
//   group}, "targetArea", "exponent"}; d before the exponent, p = p_ij.
// --json: one JSON object on stdout with timings, energy, regions, steps,
//   sweeps/s and region-visits/s.
// Section 5 post-processing (groups "post" and "trace"): --open N --close N
//   (graph morphology, morphology.h) change the picture written by -o and
//   --svg (the report keeps the annealed assignment); --edge-lines T draws
//   lines (--line-width W) between same-coloured regions with d > T;
//   --svg FILE writes the traced vector (trace.h, svg.h).
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "cli.h"
#include "wholetone/core/image_io.h"
#include "wholetone/core/json.h"
#include "wholetone/segment/segment.h"
#include "wholetone/threshold/anneal.h"
#include "wholetone/threshold/edge_lines.h"
#include "wholetone/threshold/energy.h"
#include "wholetone/threshold/morphology.h"
#include "wholetone/threshold/postprocess.h"
#include "wholetone/threshold/region_graph.h"
#include "wholetone/vector/raster.h"
#include "wholetone/vector/svg.h"
#include "wholetone/vector/trace.h"

namespace wt::cli {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

const std::vector<std::string> kGroups = {"segment",    "meanshift",    "fh",     "slic",
                                          "quickshift", "regiongrowth", "limits", "energy",
                                          "anneal",     "post",         "trace",  "threads"};

Result<IntImage> loadIntMap(const std::string& path, const DecodeLimits& limits) {
  auto bytes = readFileBytes(path);
  if (!bytes) return bytes.status();
  auto img = decodeIntImage(bytes.value().data(), bytes.value().size(), limits);
  if (!img) return Status(img.status().code(), path + ": " + img.status().message());
  return img.take();
}

Result<FixValue> fixValueFrom(const JsonValue& v, const std::string& where) {
  if (v.isString()) {
    if (v.string == "black") return FixValue::Black;
    if (v.string == "white") return FixValue::White;
    if (v.string == "free") return FixValue::Free;
  } else if (v.isNumber()) {
    if (v.number == 1) return FixValue::Black;
    if (v.number == 0) return FixValue::White;
    if (v.number == -1) return FixValue::Free;
  } else if (v.isNull()) {
    return FixValue::Free;
  }
  return invalidArgument(where + ": \"value\" must be \"black\", \"white\", \"free\", 1, 0 or -1");
}

// Parses the fix list into (region, value) pairs.
Status readFixes(const std::string& path, const LabelImage& labels,
                 std::vector<std::pair<int, FixValue>>& out) {
  auto bytes = readFileBytes(path);
  if (!bytes) return bytes.status();
  std::string text(bytes.value().begin(), bytes.value().end());
  auto parsed = parseJson(text);
  if (!parsed) return Status(parsed.status().code(), path + ": " + parsed.status().message());
  const JsonValue* list = &parsed.value();
  if (list->isObject()) list = list->find("fixes");
  if (!list || !list->isArray())
    return badData(path + ": expected an array of fixes or {\"fixes\": [...]}");
  for (size_t k = 0; k < list->array.size(); ++k) {
    const JsonValue& e = list->array[k];
    const std::string where = path + ": fix " + std::to_string(k);
    if (!e.isObject()) return badData(where + " is not an object");
    const JsonValue* value = e.find("value");
    if (!value) return badData(where + " has no \"value\"");
    auto fv = fixValueFrom(*value, where);
    if (!fv) return fv.status();
    int region = -1;
    if (const JsonValue* r = e.find("region")) {
      if (!r->isNumber() || r->number != double(int64_t(r->number)))
        return badData(where + ": \"region\" must be an integer");
      if (r->number < 0 || r->number >= labels.numRegions)
        return invalidArgument(where + ": region " + std::to_string(int64_t(r->number)) +
                               " is outside 0.." + std::to_string(labels.numRegions - 1));
      region = int(r->number);
    } else {
      const JsonValue* x = e.find("x");
      const JsonValue* y = e.find("y");
      if (!x || !y || !x->isNumber() || !y->isNumber())
        return badData(where + " needs \"region\" or \"x\" and \"y\"");
      if (x->number < 0 || y->number < 0 || x->number >= labels.width || y->number >= labels.height)
        return invalidArgument(where + ": pixel (" + std::to_string(int64_t(x->number)) + ", " +
                               std::to_string(int64_t(y->number)) + ") is outside the " +
                               std::to_string(labels.width) + "x" + std::to_string(labels.height) +
                               " image");
      region =
          labels.labels[size_t(int(y->number)) * size_t(labels.width) + size_t(int(x->number))];
    }
    out.emplace_back(region, fv.value());
  }
  return Status::ok();
}

void writeEnergy(JsonWriter& w, const EnergyBreakdown& e) {
  w.beginObject();
  w.key("total").value(e.total).key("col").value(e.col).key("area").value(e.area);
  w.key("alike").value(e.alike).key("opp").value(e.opp).key("group").value(e.group);
  w.endObject();
}

std::string dumpGraph(const RegionGraph& g, const Energy& energy, const Annealer& annealer) {
  const EnergyParams& p = energy.params();
  JsonWriter w;
  w.beginObject().key("format").value("wholetone-graph/1");
  w.key("width").value(g.width).key("height").value(g.height);
  w.key("regions").beginArray();
  const Lab black{0, 0, 0}, white{100, 0, 0};
  for (int i = 0; i < g.numRegions; ++i) {
    const Lab& c = g.lab[size_t(i)];
    w.beginObject().key("area").value(g.area[size_t(i)]);
    w.key("lab").beginArray().value(double(c.L)).value(double(c.a)).value(double(c.b)).endArray();
    w.key("dBlack").value(colourDistance(c, black)).key("dWhite").value(colourDistance(c, white));
    w.key("feature").value(g.feature[size_t(i)]);
    w.key("fixed");
    FixValue f = annealer.fixed(i);
    if (f == FixValue::Free)
      w.null();
    else
      w.value(int(f));
    w.endObject();
  }
  w.endArray().key("edges").beginArray();
  for (const auto& e : g.edges) {
    w.beginObject().key("a").value(e.a).key("b").value(e.b).key("length").value(e.length);
    w.key("d").value(e.d).key("p").value(e.crossesFeature ? p.p : 1.0).endObject();
  }
  w.endArray().key("weights").beginObject();
  w.key("col").value(p.weights.col).key("area").value(p.weights.area);
  w.key("alike").value(p.weights.alike).key("opp").value(p.weights.opp);
  w.key("group").value(p.weights.group).endObject();
  w.key("targetArea").value(p.targetArea).key("exponent").value(p.exponent);
  w.key("numFeatures").value(g.numFeatures);
  w.endObject();
  return w.str();
}

Status runThreshold(const Args& a) {
  if (a.positional.size() != 1) return invalidArgument("threshold needs exactly one IMAGE");
  const auto tStart = Clock::now();
  const std::string& path = a.positional[0];

  // Preset first, explicit flags override it.
  ParamSet params;
  if (a.has("preset")) WT_RETURN_IF_ERROR(applyPreset(a.get("preset"), params));
  for (const auto& kv : a.params.explicitValues())
    WT_RETURN_IF_ERROR(params.set(kv.first, kv.second));
  auto energyR = energyParamsFrom(params);
  if (!energyR) return energyR.status();
  auto optR = annealOptionsFrom(params);
  if (!optR) return optR.status();

  DecodeLimits limits;
  limits.maxPixels = int64_t(params.get("max-pixels"));
  auto t0 = Clock::now();
  auto photoR = loadImageFile(path, limits);
  if (!photoR) return photoR.status();
  const ImageRGBA8& photo = photoR.value();
  IntImage features;
  const bool haveFeatures = a.has("features");
  if (haveFeatures) {
    auto f = loadIntMap(a.get("features"), limits);
    if (!f) return f.status();
    features = f.take();
    if (features.width != photo.width || features.height != photo.height)
      return invalidArgument(a.get("features") + ": feature map is " +
                             std::to_string(features.width) + "x" +
                             std::to_string(features.height) + " but the image is " +
                             std::to_string(photo.width) + "x" + std::to_string(photo.height));
  }
  const double decodeMs = msSince(t0);

  // Section 2: segmentation (or given labels), feature split, graph.
  t0 = Clock::now();
  LabelImage labels;
  std::string segmenter;
  if (a.has("labels")) {
    auto l = loadIntMap(a.get("labels"), limits);
    if (!l) return l.status();
    if (l.value().width != photo.width || l.value().height != photo.height)
      return invalidArgument(a.get("labels") + ": label map is " + std::to_string(l.value().width) +
                             "x" + std::to_string(l.value().height) + " but the image is " +
                             std::to_string(photo.width) + "x" + std::to_string(photo.height));
    labels.width = photo.width;
    labels.height = photo.height;
    labels.labels = l.value().values;
    int mx = -1;
    for (int32_t v : labels.labels) {
      if (v < 0) return invalidArgument(a.get("labels") + ": negative label id");
      mx = v > mx ? v : mx;
    }
    labels.numRegions = mx + 1;
    relabelConnected(labels);
    WT_RETURN_IF_ERROR(checkRegionLimit(labels.numRegions, params, a.get("labels")));
    segmenter = "labels";
  } else {
    auto labR = segment(photo, params);
    if (!labR) return labR.status();
    labels = labR.take();
    segmenter = params.getChoice("method");
  }
  const double segmentMs = msSince(t0);
  t0 = Clock::now();
  if (haveFeatures) {
    auto s = splitByFeatures(labels, features);
    if (!s) return s.status();
    labels = s.take();
    WT_RETURN_IF_ERROR(
        checkRegionLimit(labels.numRegions, params, "the feature-split segmentation"));
  }
  auto graphR = buildRegionGraph(labels, photo, haveFeatures ? &features : nullptr);
  if (!graphR) return graphR.status();
  const RegionGraph& g = graphR.value();
  const double graphMs = msSince(t0);

  std::vector<std::pair<int, FixValue>> fixes;
  if (a.has("fix")) WT_RETURN_IF_ERROR(readFixes(a.get("fix"), labels, fixes));

  // Sections 4 and 6: anneal to convergence.
  t0 = Clock::now();
  Annealer annealer;
  WT_RETURN_IF_ERROR(annealer.init(g, energyR.value(), optR.value()));
  for (const auto& f : fixes) WT_RETURN_IF_ERROR(annealer.fix(f.first, f.second));
  if (!fixes.empty()) WT_RETURN_IF_ERROR(annealer.restart(optR.value().seed));
  Progress pr;
  std::string trace;
  if (a.has("trace")) {
    // One line per temperature change: the schedule's behaviour.
    trace = "step,temperature,current,best,phase\n";
    const int64_t sweep = g.numRegions;
    do {
      pr = annealer.step(sweep);
      char line[160];
      std::snprintf(line, sizeof line, "%lld,%.6g,%.9g,%.9g,%d\n", static_cast<long long>(pr.steps),
                    pr.temperature, pr.current.total, pr.best.total, int(pr.phase));
      trace += line;
    } while (!pr.done);
  } else {
    pr = annealer.run();
  }
  const double annealMs = msSince(t0);
  const Assignment& best = annealer.best();
  const EnergyBreakdown check = annealer.energy().fromScratch(best);

  // Section 5: graph morphology, edge lines, vectorisation.
  t0 = Clock::now();
  std::vector<int8_t> fixedMask(size_t(g.numRegions), -1);
  for (const auto& f : fixes) fixedMask[size_t(f.first)] = int8_t(f.second);
  auto picture = postProcess(labels, g, best, fixedMask, params);
  if (!picture) return picture.status();
  const double postMs = msSince(t0);
  t0 = Clock::now();
  if (a.has("svg")) {
    auto svg = pictureSvg(picture.value(), params);
    if (!svg) return svg.status();
    WT_RETURN_IF_ERROR(writeText(a.get("svg"), svg.value()));
  }
  const double vectorMs = msSince(t0);

  // Output: every pixel of region i drawn in b_i (after post-processing).
  t0 = Clock::now();
  double writeMs = 0;
  if (a.has("o")) WT_RETURN_IF_ERROR(writeFileBytes(a.get("o"), picturePng(picture.value())));
  if (a.has("trace")) WT_RETURN_IF_ERROR(writeText(a.get("trace"), trace));
  if (a.has("dump-graph"))
    WT_RETURN_IF_ERROR(writeText(a.get("dump-graph"), dumpGraph(g, annealer.energy(), annealer)));
  writeMs = msSince(t0);

  const double seconds = annealMs / 1000.0;
  auto timings = [&](JsonWriter& w) {
    w.key("timings").beginObject();
    w.key("decode").value(decodeMs).key("segment").value(segmentMs).key("graph").value(graphMs);
    w.key("anneal").value(annealMs).key("post").value(postMs).key("vector").value(vectorMs);
    w.key("write").value(writeMs).key("total").value(msSince(tStart));
    w.endObject();
  };
  if (a.has("report")) {
    JsonWriter w;
    w.beginObject().key("assignment").beginArray();
    for (uint8_t b : best) w.value(int(b));
    w.endArray().key("energy");
    writeEnergy(w, check);
    w.key("regions").value(g.numRegions).key("edges").value(int64_t(g.edges.size()));
    w.key("features").value(g.numFeatures);
    w.key("temperatureSteps").value(pr.steps).key("visits").value(pr.visits);
    w.key("finalTemperature").value(pr.temperature).key("runs").value(pr.run + 1);
    w.key("seed").value(int64_t(optR.value().seed)).key("segmenter").value(segmenter);
    w.key("algorithm").value(params.getChoice("algorithm"));
    timings(w);
    w.endObject();
    WT_RETURN_IF_ERROR(writeText(a.get("report"), w.str()));
  }
  if (a.has("json")) {
    JsonWriter w;
    w.beginObject();
    timings(w);
    w.key("energy");
    writeEnergy(w, check);
    w.key("regions").value(g.numRegions).key("edges").value(int64_t(g.edges.size()));
    w.key("segmenter").value(segmenter).key("algorithm").value(params.getChoice("algorithm"));
    w.key("temperatureSteps").value(pr.steps).key("visits").value(pr.visits);
    w.key("sweepsPerSec").value(seconds > 0 ? double(pr.steps) / seconds : 0.0);
    w.key("visitsPerSec").value(seconds > 0 ? double(pr.visits) / seconds : 0.0);
    w.key("seed").value(int64_t(optR.value().seed));
    w.endObject();
    std::printf("%s\n", w.str().c_str());
  } else {
    std::printf(
        "%s: %s, %d regions, %zu edges, energy %.6f (col %.4f area %.4f alike %.4f opp "
        "%.4f group %.4f), %lld steps, %.1f ms annealing\n",
        path.c_str(), segmenter.c_str(), g.numRegions, g.edges.size(), check.total, check.col,
        check.area, check.alike, check.opp, check.group, static_cast<long long>(pr.steps),
        annealMs);
  }
  return Status::ok();
}

CommandRegistration thresholdCmd(
    {"threshold",
     "threshold IMAGE [segmenter options] [--features F.png] [--w-col W ... --seed S] "
     "-o out.png [--svg out.svg] [--open N --close N --edge-lines T ...] [--report report.json] "
     "[--dump-graph graph.json] [--fix fixes.json] [--json]",
     "Artistic thresholding (Xu & Kaplan 2008): black and white per region by annealing.",
     {{"o", true, "write the black-and-white result (PNG)"},
      {"svg", true, "write the traced vector result (SVG, Selinger 2003 tracer)"},
      {"features", true, "high-level feature label map (PNG, same size as IMAGE)"},
      {"labels", true, "use this label PNG (e.g. from `segment -o`) instead of segmenting"},
      {"preset", true, "start from a named preset (see `wholetone params`)"},
      {"report", true, "write a JSON report (assignment, energy, timings)"},
      {"dump-graph", true, "write the region graph and weights as JSON"},
      {"fix", true, "JSON list of fixed regions"},
      {"trace", true, "write temperature, current and best energy per sweep (CSV)"},
      {"json", false, "print a JSON summary on stdout"}},
     kGroups,
     runThreshold});

}  // namespace
}  // namespace wt::cli
