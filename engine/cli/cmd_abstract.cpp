// cmd_abstract.cpp - `wholetone abstract IMAGE -o out.png [--style S]
// [--palette-from REF --k N] [--svg out.svg] [--export-size WxH]
// [--regions-overlay o.png] [--json]`:
// the GI 2020 overlapping-region-growth abstraction, a short driver over
// AbstractSession (abstract/session.h), the object the page's worker drives
// too; the report is abstract/report.h's.
#include <cstdio>

#include "cli.h"
#include "wholetone/abstract/report.h"
#include "wholetone/abstract/session.h"
#include "wholetone/core/image_io.h"
#include "wholetone/core/stopwatch.h"

namespace wt::cli {
namespace {

Status runAbstract(const Args& args) {
  if (args.positional.size() != 1) return invalidArgument("abstract needs exactly one IMAGE");
  if (!args.has("o") || args.get("o").empty()) return invalidArgument("abstract needs -o OUT.png");
  AbstractSession s;
  std::vector<std::pair<std::string, double>> flags(args.params.explicitValues().begin(),
                                                    args.params.explicitValues().end());
  WT_RETURN_IF_ERROR(s.setParams(flags));
  if (args.has("k")) WT_RETURN_IF_ERROR(s.setParamText("palette-k", args.get("k")));
  const AbstractStyle style = s.style();
  const bool vectorStyle = style == AbstractStyle::Rdp || style == AbstractStyle::Fourier;
  // --export-size, or a working copy (--working-pixels): the outputs are
  // drawn from vectors at the export size or the photo's size.
  const bool exporting = args.has("export-size") || s.params().get("working-pixels") > 0;
  if (args.has("svg") && !vectorStyle && !exporting)
    return invalidArgument(
        "--svg needs --style rdp or --style fourier (the shapes are polygons), --export-size or "
        "--working-pixels");
  // Of the "trace" group only the exports' options apply here.
  for (const char* name : {"turdsize", "turn-policy", "fill-rule", "compound-path"})
    if (args.params.explicitValues().count(name))
      return invalidArgument(std::string("--") + name + " does not apply to abstract");
  for (const char* name : {"antialias", "alphamax", "opttolerance", "physical-width"})
    if (args.params.explicitValues().count(name) && !exporting)
      return invalidArgument(std::string("--") + name +
                             " applies to --export-size or --working-pixels only");
  if (style == AbstractStyle::Palette && !args.has("palette-from"))
    return invalidArgument("--style palette needs --palette-from REF.png");
  if (args.has("palette-from") && style != AbstractStyle::Palette)
    return invalidArgument("--palette-from is only used by --style palette");

  const DecodeOptions options = decodeOptionsFrom(s.params());
  DecodeNotes notes;
  Stopwatch clock;
  auto photo = loadImageFile(args.positional[0], options, &notes);
  if (!photo) return photo.status();
  printDecodeWarning(args.positional[0], notes);
  WT_RETURN_IF_ERROR(s.setImage(photo.take()));
  const double decodeMs = clock.lap();
  if (args.has("palette-from")) {
    auto ref = loadImageFile(args.get("palette-from"), options, &notes);
    if (!ref) return Status(ref.status().code(), "--palette-from: " + ref.status().message());
    printDecodeWarning(args.get("palette-from"), notes);
    WT_RETURN_IF_ERROR(s.setReference(ref.take()));
  }

  auto exportSize = exportSizeOption(args, s.photoWidth(), s.photoHeight());
  if (!exportSize) return exportSize.status();
  int exportW = exportSize.value().first, exportH = exportSize.value().second;
  if (!exportW) {  // no --export-size: the photo's own size
    exportW = s.photoWidth();
    exportH = s.photoHeight();
  }

  // --preview FILE: progressive abstraction (issue 16), the first picture
  // written as soon as it exists (with the page's 3 preview stages unless
  // --preview-stages says otherwise); the exact result is unchanged.
  PictureCallback onPicture = nullptr;
  Status previewError = Status::ok();
  if (args.has("preview")) {
    if (args.get("preview").empty()) return invalidArgument("--preview needs a FILE.png");
    if (!args.params.explicitValues().count("preview-stages"))
      WT_RETURN_IF_ERROR(s.setParams({{"preview-stages", 3}}));
    onPicture = [&](const StagePicture& p) {
      if (p.stage == 0 && previewError.ok())
        previewError = writeFileBytes(args.get("preview"), encodePngRGBA(*p.image));
    };
  }
  WT_RETURN_IF_ERROR(s.run(nullptr, onPicture));
  WT_RETURN_IF_ERROR(previewError);

  clock.restart();
  if (exporting) {
    auto png = s.pngAt(exportW, exportH);
    if (!png) return png.status();
    WT_RETURN_IF_ERROR(writeFileBytes(args.get("o"), png.value()));
  } else {
    WT_RETURN_IF_ERROR(writeFileBytes(args.get("o"), s.png()));
  }
  if (args.has("svg")) {
    auto svg = exporting ? s.svgAt(exportW, exportH) : s.svg();
    if (!svg) return svg.status();
    WT_RETURN_IF_ERROR(writeText(args.get("svg"), svg.value()));
  }
  if (args.has("regions-overlay"))
    WT_RETURN_IF_ERROR(
        writeFileBytes(args.get("regions-overlay"), encodePngRGBA(s.regionsOverlay())));
  const double encodeMs = clock.ms();

  if (args.has("json")) {
    AbstractionReportOptions opt;
    opt.file = args.positional[0];
    opt.timingsBefore = {{"decode", decodeMs}};
    opt.timingsAfter = {{"encode", encodeMs}};
    opt.peakBytes = peakMemoryBytes();
    auto report = abstractionReportJson(s, opt);
    if (!report) return report.status();
    std::printf("%s\n", report.value().c_str());
  }
  return Status::ok();
}

CommandRegistration abstractCmd(
    {"abstract",
     "abstract IMAGE -o OUT.png [--style modal|rdp|fourier|bw|palette] [--palette-from REF "
     "--k N] [--svg OUT.svg] [--export-size WxH] [--regions-overlay O.png] [--preview P.png] "
     "[--json]",
     "Abstract a photo with overlapping region growth (GI 2020).",
     {{"o", true, "output PNG"},
      {"palette-from", true, "reference image whose k-means palette recolours the regions"},
      {"k", true, "palette size (same as --palette-k)"},
      {"svg", true, "also write the rdp/fourier shapes as SVG (every style with --export-size)"},
      {"export-size", true,
       "WxH or W: write -o and --svg at this size, drawn from vectors (--antialias, --alphamax, "
       "--opttolerance, --physical-width)"},
      {"regions-overlay", true, "write the photo with region boundaries (white) and seeds (red)"},
      {"preview", true,
       "progressive: write the first (cheapest) picture to this PNG as soon as it exists "
       "(--preview-stages, default 3 with this flag)"},
      {"json", false, "print seeds, region counts, pixels visited, timings and stages as JSON"}},
     {"limits", "working", "regiongrowth", "threads", "trace"},
     runAbstract});

}  // namespace
}  // namespace wt::cli
