// cmd_threshold.cpp - `wholetone threshold IMAGE [segmenter options]
// [--features F.png] [--labels L.png] [--w-col .. --w-area .. --target-area ..
// --w-alike .. --w-opp .. --w-group .. --p .. --subgraph k --seed s]
// -o out.png [--svg out.svg] [--export-size WxH] [--report report.json]
// [--dump-graph graph.json] [--fix fixes.json] [--fix-feature ID=white,...]
// [--trace t.csv] [--json]`
//
// Artistic thresholding (Xu & Kaplan 2008) as a short driver over Session
// (threshold/session.h), the pipeline the web page runs too: load the photo,
// the features (section 2) and the fixes (section 6), segment (or take
// --labels), anneal to convergence (sections 4 and 6), post-process and
// vectorise (section 5), write the outputs. The reports are
// threshold/report.h's, the fix list format threshold/fixes.h's.
// --trace FILE: one CSV line per temperature change (step, temperature,
// current and best energy, phase): the schedule's behaviour.
#include <cstdio>
#include <string>
#include <vector>

#include "cli.h"
#include "wholetone/core/image_io.h"
#include "wholetone/core/stopwatch.h"
#include "wholetone/threshold/report.h"
#include "wholetone/threshold/session.h"

namespace wt::cli {
namespace {

const std::vector<std::string> kGroups = {kSegmenterGroups, "limits", "working",
                                          "energy",         "anneal", "post",
                                          "connect",        "trace",  "threads"};

// Prefixes a failed status with the file it came from.
Status inFile(const std::string& path, const Status& s) {
  return s ? s : Status(s.code(), path + ": " + s.message());
}

Status runThreshold(const Args& a) {
  if (a.positional.size() != 1) return invalidArgument("threshold needs exactly one IMAGE");
  Stopwatch total, clock;
  CpuStopwatch totalCpu, cpu;
  const std::string& path = a.positional[0];
  Session s;

  // Preset first, explicit flags override it.
  if (a.has("preset")) WT_RETURN_IF_ERROR(s.applyPreset(a.get("preset")));
  std::vector<std::pair<std::string, double>> flags(a.params.explicitValues().begin(),
                                                    a.params.explicitValues().end());
  WT_RETURN_IF_ERROR(s.setParams(flags));
  WT_RETURN_IF_ERROR(checkFrameHasConnect(s.params()));

  const DecodeOptions options = decodeOptionsFrom(s.params());
  auto bytes = readFileBytes(path);
  if (!bytes) return bytes.status();
  WT_RETURN_IF_ERROR(inFile(path, s.loadImage(bytes.value().data(), bytes.value().size())));
  printDecodeWarning(path, s.loadNotes());
  DecodeNotes notes;
  if (a.has("features")) {
    auto f = loadIntImageFile(a.get("features"), options, &notes);
    if (!f) return f.status();
    printDecodeWarning(a.get("features"), notes);
    WT_RETURN_IF_ERROR(inFile(a.get("features"), s.setFeatures(f.value())));
  }
  if (a.has("labels")) {
    auto l = loadIntImageFile(a.get("labels"), options, &notes);
    if (!l) return l.status();
    printDecodeWarning(a.get("labels"), notes);
    WT_RETURN_IF_ERROR(inFile(a.get("labels"), s.useLabels(l.value())));
  }
  std::vector<FixRequest> fixes;
  const bool haveFixes = a.has("fix");
  if (haveFixes) {
    auto text = readFileBytes(a.get("fix"));
    if (!text) return text.status();
    auto list = parseFixList(std::string(text.value().begin(), text.value().end()), a.get("fix"));
    if (!list) return list.status();
    fixes = list.take();
  }
  // --fix-feature 1=white,2=black (after the file's fixes: a later entry wins).
  const bool haveFeatureFixes = a.has("fix-feature");
  if (haveFeatureFixes) {
    if (!a.has("features"))
      return invalidArgument("--fix-feature needs --features (the feature map it refers to)");
    auto list = parseFeatureFixes(a.get("fix-feature"), "--fix-feature");
    if (!list) return list.status();
    fixes.insert(fixes.end(), list.value().begin(), list.value().end());
  }
  // --export-size (checked before the run; "W" keeps the photo's aspect).
  auto exportSize = exportSizeOption(a, s.photo().width, s.photo().height);
  if (!exportSize) return exportSize.status();
  const int exportW = exportSize.value().first, exportH = exportSize.value().second;
  const double decodeMs = clock.lap(), decodeCpuMs = cpu.lap();

  // Sections 2, 4 and 6: segment, build the graph, pin the fixes, anneal.
  WT_RETURN_IF_ERROR(s.segment());
  if (haveFixes || haveFeatureFixes)
    WT_RETURN_IF_ERROR(s.setFixes(fixes, haveFixes ? a.get("fix") : "--fix-feature"));
  clock.restart();
  cpu.restart();
  Progress pr;
  std::string trace;
  if (a.has("trace")) {
    trace = "step,temperature,current,best,phase\n";
    do {
      pr = s.step(s.graph().numRegions);  // one sweep per line
      char line[160];
      std::snprintf(line, sizeof line, "%lld,%.6g,%.9g,%.9g,%d\n", static_cast<long long>(pr.steps),
                    pr.temperature, pr.current.total, pr.best.total, int(pr.phase));
      trace += line;
    } while (!pr.done);
  } else {
    pr = s.step(INT64_MAX);
  }
  const double annealMs = clock.lap(), annealCpuMs = cpu.lap();

  // Section 5: graph morphology, edge lines, vectorisation.
  auto picture = s.picture();
  if (!picture) return picture.status();
  const double postMs = clock.lap(), postCpuMs = cpu.lap();
  // --export-size: both outputs drawn from the vectors at that size.
  const Picture& pic = picture.value();
  if (a.has("svg")) {
    auto svg = s.exportSvg(pic, exportW, exportH);  // at the photo's size unless --export-size
    if (!svg) return svg.status();
    WT_RETURN_IF_ERROR(writeText(a.get("svg"), svg.value()));
  }
  const double vectorMs = clock.lap(), vectorCpuMs = cpu.lap();

  // Output: every pixel of region i drawn in b_i (after post-processing),
  // at the photo's size (drawn from the traced paths with --working-pixels
  // or --export-size).
  if (a.has("o")) {
    auto png = s.exportPng(pic, exportW, exportH);
    if (!png) return png.status();
    WT_RETURN_IF_ERROR(writeFileBytes(a.get("o"), png.value()));
  }
  if (a.has("trace")) WT_RETURN_IF_ERROR(writeText(a.get("trace"), trace));
  if (a.has("dump-graph")) WT_RETURN_IF_ERROR(writeText(a.get("dump-graph"), regionGraphJson(s)));
  const double writeMs = clock.lap(), writeCpuMs = cpu.lap();

  ThresholdReportOptions report;
  const SegmentTimings& st = s.segmentTimings();
  report.timings = {{"decode", decodeMs}, {"segment", st.segment}, {"graph", st.graph},
                    {"anneal", annealMs}, {"post", postMs},        {"vector", vectorMs},
                    {"write", writeMs},   {"total", total.ms()}};
  report.cpuTimings = {{"decode", decodeCpuMs}, {"segment", st.segmentCpu}, {"graph", st.graphCpu},
                       {"anneal", annealCpuMs}, {"post", postCpuMs},        {"vector", vectorCpuMs},
                       {"write", writeCpuMs},   {"total", totalCpu.ms()}};
  report.connect = &pic.connect;
  if (a.has("report"))
    WT_RETURN_IF_ERROR(writeText(a.get("report"), thresholdReportJson(s, report)));
  if (a.has("json")) {
    report.assignment = false;
    report.annealMs = annealMs;
    std::printf("%s\n", thresholdReportJson(s, report).c_str());
  } else {
    const EnergyBreakdown e = s.annealer().energy().fromScratch(s.best());
    std::printf(
        "%s: %s, %d regions, %zu edges, energy %.6f (col %.4f area %.4f alike %.4f opp "
        "%.4f group %.4f), %lld steps, %.1f ms annealing\n",
        path.c_str(), s.segmenterName().c_str(), s.graph().numRegions, s.graph().edges.size(),
        e.total, e.col, e.area, e.alike, e.opp, e.group, static_cast<long long>(pr.steps),
        annealMs);
    if (pic.connect.colour != ConnectColour::None)
      std::printf(
          "connect %s: %d islands, %zu bridges, %lld pixels long, %zu regions flipped, %d "
          "piece(s)\n",
          connectColourName(pic.connect.colour), pic.connect.islands, pic.connect.bridges.size(),
          static_cast<long long>(pic.connect.bridgeLength), pic.connect.regionFlips.size(),
          pic.connect.pieces);
  }
  return Status::ok();
}

CommandRegistration thresholdCmd(
    {"threshold",
     "threshold IMAGE [segmenter options] [--features F.png] [--w-col W ... --seed S] "
     "-o out.png [--svg out.svg] [--export-size WxH] [--open N --close N --edge-lines T ...] "
     "[--report report.json] "
     "[--dump-graph graph.json] [--fix fixes.json] [--fix-feature ID=white] [--json]",
     "Artistic thresholding (Xu & Kaplan 2008): black and white per region by annealing.",
     {{"o", true, "write the black-and-white result (PNG)"},
      {"svg", true, "write the traced vector result (SVG, Selinger 2003 tracer)"},
      {"export-size", true,
       "WxH or W: write -o and --svg at this size, drawn from the vectors (--antialias, "
       "--physical-width)"},
      {"features", true, "high-level feature label map (PNG, same size as IMAGE)"},
      {"labels", true, "use this label PNG (e.g. from `segment -o`) instead of segmenting"},
      {"preset", true, "start from a named preset (see `wholetone params`)"},
      {"report", true, "write a JSON report (assignment, energy, timings)"},
      {"dump-graph", true, "write the region graph and weights as JSON"},
      {"fix", true, "JSON list of fixes (regions, pixels or features)"},
      {"fix-feature", true,
       "ID=white|black|free[,ID=...]: pin every region of these features (needs --features)"},
      {"trace", true, "write temperature, current and best energy per sweep (CSV)"},
      {"json", false, "print a JSON summary on stdout"}},
     kGroups,
     runThreshold});

}  // namespace
}  // namespace wt::cli
