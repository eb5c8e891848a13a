// report.cpp - the JSON report of a region abstraction (abstract/report.h).
#include "wholetone/abstract/report.h"

#include <algorithm>
#include <cstdio>

#include "wholetone/core/json.h"
#include "wholetone/core/sort.h"

namespace wt {

namespace {

void writePalette(JsonWriter& w, const PaletteResult& palette) {
  w.beginObject();
  w.key("requestedK").value(palette.requestedK);
  w.key("size").value(int(palette.colours.size()));
  w.key("distinctColours").value(palette.distinctColours);
  w.key("colours").beginArray();
  for (const auto& c : palette.colours) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "#%02x%02x%02x", c.r, c.g, c.b);
    w.value(std::string(hex));
  }
  w.endArray().endObject();
}

}  // namespace

Result<std::string> abstractionReportJson(const AbstractSession& s,
                                          const AbstractionReportOptions& opt) {
  if (!s.hasResult()) return invalidArgument("no abstraction to report yet");
  const Abstraction& a = s.result();
  const OverlappingRegions& R = a.regions;
  const AbstractStyle style = s.resultStyle();
  const bool shapes = style == AbstractStyle::Rdp || style == AbstractStyle::Fourier;
  const int64_t N = int64_t(s.photo().size());
  std::vector<int64_t> sizes = R.sizes;
  stableSort(sizes.begin(), sizes.end());
  int64_t unreached = 0;
  int unreachedComponents = 0;
  for (int32_t src : a.flat.sourceRegion) unreachedComponents += src < 0;
  for (size_t i = 0; i < a.flat.labels.labels.size(); ++i)
    unreached += a.flat.sourceRegion[size_t(a.flat.labels.labels[i])] < 0;

  JsonWriter w;
  w.beginObject();
  if (!opt.file.empty()) w.key("file").value(opt.file);
  w.key("width").value(s.photoWidth()).key("height").value(s.photoHeight());
  w.key("workingWidth").value(s.photo().width).key("workingHeight").value(s.photo().height);
  w.key("style").value(abstractStyleName(style));
  w.key("seeds").beginObject();
  w.key("count").value(int(a.seeds.seeds.size()));
  w.key("positiveComponents").value(a.seeds.positiveComponents);
  w.key("negativeComponents").value(a.seeds.negativeComponents);
  w.key("droppedComponents").value(a.seeds.droppedComponents);
  w.key("list").beginArray();  // [x, y, residual, sign] in growth order
  for (const auto& sd : a.seeds.seeds)
    w.beginArray().value(sd.x).value(sd.y).value(double(sd.residual)).value(sd.sign).endArray();
  w.endArray().endObject();
  w.key("regions").beginObject();
  w.key("beforeFlattening").value(R.numRegions());
  w.key("afterFlattening").value(a.flat.labels.numRegions);
  w.key("unreachedPixels").value(unreached);
  w.key("unreachedComponents").value(unreachedComponents);
  w.key("hiddenRegions").value(R.numHidden);
  w.key("cappedRegions").value(R.numCapped);
  w.key("sizesExact").value(R.numHidden == 0);
  w.key("meanSize").value(R.numRegions() ? double(R.visited) / R.numRegions() : 0.0);
  w.key("medianSize").value(sizes.empty() ? int64_t(0) : sizes[(sizes.size() - 1) / 2]);
  w.key("maxSize").value(sizes.empty() ? int64_t(0) : sizes.back());
  w.endObject();
  w.key("pixelsVisited").value(R.visited);
  w.key("pixelsTouched").value(R.touched);
  w.key("averageOverlap").value(N ? double(R.visited) / double(N) : 0.0);
  if (shapes) w.key("shapes").value(int(a.shapes.size()));
  if (style == AbstractStyle::Palette) {
    w.key("palette");
    writePalette(w, a.palette);
  }
  w.key("memory").beginObject();
  w.key("scratchBytes").value(a.scratchBytes);
  if (opt.peakBytes >= 0) w.key("peakBytes").value(opt.peakBytes);
  w.endObject();
  // Progressive abstraction (issue 16): every stage of the run, previews
  // first, with its time and closeness to the exact picture.
  w.key("stages").beginArray();
  for (const auto& r : s.stages()) {
    const StagePicture& st = r.stage;
    w.beginObject();
    w.key("stage").value(st.stage + 1).key("of").value(st.stages);
    w.key("exact").value(st.exact).key("budget").value(st.budget);
    w.key("workWidth").value(st.workWidth).key("workHeight").value(st.workHeight);
    w.key("seeds").value(st.seeds).key("pixelsVisited").value(st.pixelsVisited);
    w.key("equalPixels").value(r.equalShare).key("psnr").value(r.psnr);
    w.endObject();
  }
  w.endArray();
  w.key("timings").beginObject();
  for (const auto& t : opt.timingsBefore) w.key(t.first).value(t.second);
  if (style == AbstractStyle::Palette) w.key("palette").value(s.paletteMs());
  const StageTimings& t = a.timings;
  w.key("lab").value(t.lab).key("seeds").value(t.seeds).key("growth").value(t.growth);
  w.key("flatten").value(t.flatten).key("style").value(t.style).key("render").value(t.render);
  w.key("abstract").value(t.total);
  // Each stage's own wall and process CPU ms, in the order of "stages".
  w.key("stages").beginArray();
  for (const auto& r : s.stages()) w.value(r.stage.ms);
  w.endArray();
  w.key("stagesCpu").beginArray();
  for (const auto& r : s.stages()) w.value(r.stage.cpuMs);
  w.endArray();
  for (const auto& x : opt.timingsAfter) w.key(x.first).value(x.second);
  w.endObject();
  w.endObject();
  return w.str();
}

}  // namespace wt
