// report.cpp - the JSON reports of artistic thresholding (threshold/report.h).
#include "wholetone/threshold/report.h"

#include "wholetone/core/color.h"

namespace wt {

void writeEnergyJson(JsonWriter& w, const EnergyBreakdown& e) {
  w.beginObject();
  w.key("total").value(e.total).key("col").value(e.col).key("area").value(e.area);
  w.key("alike").value(e.alike).key("opp").value(e.opp).key("group").value(e.group);
  w.endObject();
}

void writeConnectJson(JsonWriter& w, const ConnectResult& c) {
  w.beginObject();
  w.key("colour").value(connectColourName(c.colour)).key("frame").value(c.frame);
  w.key("bridgeWidth").value(c.bridgeWidth).key("islands").value(c.islands);
  w.key("islandPixels").value(c.islandPixels).key("bridges").value(int64_t(c.bridges.size()));
  w.key("bridgeLength").value(c.bridgeLength).key("paintedPixels").value(c.paintedPixels);
  w.key("regionFlips").value(int64_t(c.regionFlips.size()));
  w.key("flippedPixels").value(c.flippedPixels);
  w.key("thinPixels").value(c.thinPixels).key("pieces").value(c.pieces);
  w.key("links").beginArray();
  for (const ConnectBridge& b : c.bridges)
    w.beginObject()
        .key("from")
        .value(b.from)
        .key("to")
        .value(b.to)
        .key("length")
        .value(b.length)
        .endObject();
  w.endArray();
  w.key("flips").beginArray();
  for (const ConnectBridge& b : c.regionFlips)
    w.beginObject()
        .key("region")
        .value(b.region)
        .key("from")
        .value(b.from)
        .key("to")
        .value(b.to)
        .endObject();
  w.endArray();
  w.endObject();
}

std::string thresholdReportJson(const Session& s, const ThresholdReportOptions& opt) {
  const RegionGraph& g = s.graph();
  JsonWriter w;
  w.beginObject();
  w.key("width").value(s.photo().width).key("height").value(s.photo().height);
  w.key("workingWidth").value(s.working().width).key("workingHeight").value(s.working().height);
  w.key("segmenter").value(s.segmenterName());
  w.key("regions").value(g.numRegions).key("edges").value(int64_t(g.edges.size()));
  w.key("features").value(g.numFeatures);
  w.key("seed").value(int64_t(s.params().get("seed")));
  w.key("algorithm").value(s.params().getChoice("algorithm"));
  if (s.isSegmented()) {
    const Progress p = s.progress();
    if (opt.assignment) {
      w.key("assignment").beginArray();
      for (uint8_t b : s.best()) w.value(int(b));
      w.endArray();
    }
    w.key("energy");
    writeEnergyJson(w, s.annealer().energy().fromScratch(s.best()));
    w.key("temperature").value(p.temperature).key("temperatureSteps").value(p.steps);
    w.key("visits").value(p.visits).key("runs").value(p.run + 1);
    w.key("phase").value(annealPhaseName(p.phase)).key("done").value(p.done);
    if (opt.annealMs > 0) {
      const double seconds = opt.annealMs / 1000.0;
      w.key("sweepsPerSec").value(double(p.steps) / seconds);
      w.key("visitsPerSec").value(double(p.visits) / seconds);
    }
  }
  w.key("fixes").beginArray();
  for (const auto& f : s.fixes())
    w.beginObject()
        .key("x")
        .value(f.x)
        .key("y")
        .value(f.y)
        .key("value")
        .value(fixValueName(f.value))
        .endObject();
  w.endArray();
  w.key("featureFixes").beginArray();
  for (const auto& f : s.featureFixes())
    w.beginObject()
        .key("feature")
        .value(int(f.feature))
        .key("value")
        .value(fixValueName(f.value))
        .key("regions")
        .value(s.featureRegionCount(f.feature))
        .endObject();
  w.endArray();
  if (s.isSegmented() && s.params().getChoice("connect") != "none") {
    if (opt.connect) {
      w.key("connect");
      writeConnectJson(w, *opt.connect);
    } else if (auto pic = s.picture()) {
      w.key("connect");
      writeConnectJson(w, pic.value().connect);
    }
  }
  if (!opt.timings.empty()) {
    w.key("timings").beginObject();
    for (const auto& t : opt.timings) w.key(t.first).value(t.second);
    w.endObject();
  }
  if (!opt.cpuTimings.empty()) {
    w.key("cpuTimings").beginObject();
    for (const auto& t : opt.cpuTimings) w.key(t.first).value(t.second);
    w.endObject();
  }
  w.endObject();
  return w.str();
}

std::string regionGraphJson(const Session& s) {
  const RegionGraph& g = s.graph();
  const EnergyParams& p = s.annealer().energy().params();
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
    FixValue f = s.fixedValue(i);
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

}  // namespace wt
