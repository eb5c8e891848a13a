// cmd_trace.cpp - `wholetone trace BITMAP -o out.svg`: trace any black and
// white image (PNG/JPEG/... thresholded at 50% grey, or a PBM) with the
// Selinger 2003 tracer and write SVG, optionally a PNG and the PBM.
#include <cmath>
#include <cstdio>

#include "cli.h"
#include "wholetone/core/image_io.h"
#include "wholetone/core/json.h"
#include "wholetone/core/stopwatch.h"
#include "wholetone/vector/pbm.h"
#include "wholetone/vector/raster.h"
#include "wholetone/vector/svg.h"
#include "wholetone/vector/trace.h"

namespace wt::cli {
namespace {

Status runTrace(const Args& a) {
  if (a.positional.size() != 1) return invalidArgument("trace needs exactly one BITMAP");
  if (!a.has("o") && !a.has("png") && !a.has("pbm"))
    return invalidArgument("trace: give -o out.svg (and/or --png FILE, --pbm FILE)");
  const std::string& path = a.positional[0];
  Stopwatch total, clock;
  auto bytes = readFileBytes(path);
  if (!bytes) return bytes.status();
  const int64_t maxPixels = int64_t(a.params.get("max-pixels"));
  Bitmap bm;
  clock.restart();
  if (looksLikePbm(bytes.value())) {
    auto r = decodePbm(bytes.value(), maxPixels);
    if (!r) return Status(r.status().code(), path + ": " + r.status().message());
    bm = r.take();
  } else {
    DecodeNotes notes;
    auto img = decodeImage(bytes.value().data(), bytes.value().size(), decodeOptionsFrom(a.params),
                           &notes);
    if (!img) return Status(img.status().code(), path + ": " + img.status().message());
    printDecodeWarning(path, notes);
    bm = thresholdHalf(img.value().width, img.value().height, img.value().pixels);
  }
  const double loadMs = clock.ms();
  if (a.has("pbm")) WT_RETURN_IF_ERROR(writeFileBytes(a.get("pbm"), encodePbm(bm)));

  TraceOptions topt = traceOptionsFromParams(a.params);
  clock.restart();
  const double c0 = cpuMs();  // process CPU time: robust to machine load (the benchmark)
  auto tr = traceBitmap(bm, topt);
  if (!tr) return tr.status();
  const double traceMs = clock.ms(), traceCpuMs = cpuMs() - c0;
  SvgOptions sopt = svgOptionsFromParams(a.params);
  double svgMs = 0;
  size_t svgBytes = 0;
  if (a.has("o")) {
    clock.restart();
    auto svg = writeSvg(tr.value(), sopt);
    if (!svg) return svg.status();
    svgMs = clock.ms();
    svgBytes = svg.value().size();
    WT_RETURN_IF_ERROR(writeText(a.get("o"), svg.value()));
  }
  double pngMs = 0;
  if (a.has("png")) {
    clock.restart();
    // The 400-megapixel output cap is checked by the rasteriser.
    auto scaleR = numberOption(a, "scale", 1, 1e-3, 1e4);
    if (!scaleR) return scaleR.status();
    const double scale = scaleR.value();
    if (a.params.explicitValues().count("antialias") && !a.has("png-direct")) {
      // The exports' renderer (raster.h renderTracingGrey): grey edges or hard.
      const double w = std::floor(bm.width * scale + 0.5), h = std::floor(bm.height * scale + 0.5);
      WT_RETURN_IF_ERROR(checkOutputSize(w, h));
      RenderOptions ro;
      ro.rule = sopt.fillRule;
      ro.antialias = a.params.getBool("antialias");
      auto grey = renderTracingGrey(tr.value(), {}, int(w), int(h), ro);
      if (!grey) return grey.status();
      WT_RETURN_IF_ERROR(
          writeFileBytes(a.get("png"), encodePngGray8(int(w), int(h), grey.value())));
    } else {
      Result<Bitmap> out = a.has("png-direct") ? scaleBitmap(bm, scale)
                                               : rasterizeTracing(tr.value(), scale, sopt.fillRule);
      if (!out) return out.status();
      WT_RETURN_IF_ERROR(writeFileBytes(a.get("png"), encodeBitmapPng(out.value())));
    }
    pngMs = clock.ms();
  }
  if (a.has("json")) {
    const Tracing& t = tr.value();
    int64_t holes = 0;
    for (const auto& p : t.paths) holes += p.hole ? 1 : 0;
    JsonWriter w;
    w.beginObject().key("file").value(path);
    w.key("width").value(bm.width).key("height").value(bm.height);
    w.key("paths").value(int64_t(t.paths.size())).key("holes").value(holes);
    w.key("segments").value(t.segmentCount());
    w.key("svgBytes").value(int64_t(svgBytes));
    w.key("timings").beginObject();
    w.key("load").value(loadMs).key("trace").value(traceMs).key("traceCpu").value(traceCpuMs);
    w.key("decompose").value(t.timings.decomposeMs).key("polygon").value(t.timings.polygonMs);
    w.key("smooth").value(t.timings.smoothMs).key("svg").value(svgMs).key("png").value(pngMs);
    w.key("total").value(total.ms());
    w.endObject();
    w.endObject();
    std::printf("%s\n", w.str().c_str());
  }
  return Status::ok();
}

CommandRegistration traceCmd(
    {"trace",
     "trace BITMAP -o out.svg [--png out.png --scale S] [trace options]",
     "Trace a black-and-white image (50% grey threshold, or PBM) to SVG (Selinger 2003).",
     {{"o", true, "SVG output file (- for stdout)"},
      {"png", true,
       "also write a PNG of the result (hard black and white; with an explicit --antialias, "
       "the exports' renderer)"},
      {"scale", true, "PNG scale factor (default 1)"},
      {"png-direct", false, "PNG from the bitmap itself instead of from the vector"},
      {"pbm", true, "also write the thresholded bitmap as PBM"},
      {"json", false, "print sizes and timings as JSON"}},
     {"trace", "limits"},
     runTrace});

}  // namespace
}  // namespace wt::cli
