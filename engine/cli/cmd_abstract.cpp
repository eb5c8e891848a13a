// cmd_abstract.cpp - `wholetone abstract IMAGE -o out.png [--style S]
// [--palette-from REF --k N] [--svg out.svg] [--regions-overlay o.png] [--json]`:
// the GI 2020 overlapping-region-growth abstraction (abstract/abstraction.h).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "cli.h"
#include "wholetone/abstract/abstraction.h"
#include "wholetone/core/image_io.h"
#include "wholetone/core/json.h"

namespace wt::cli {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Peak memory: resident set natively; the (only growing) linear memory in wasm.
int64_t peakMemoryBytes() {
#if defined(__wasm__)
  return int64_t(__builtin_wasm_memory_size(0)) * 65536;
#else
  struct rusage ru;
  if (getrusage(RUSAGE_SELF, &ru) != 0) return 0;
  return int64_t(ru.ru_maxrss) * 1024;
#endif
}

// Photo with the flattened region boundaries in white (a pixel whose right or
// bottom neighbour has another label) and the seeds as red 3x3 dots.
ImageRGBA8 regionsOverlay(const ImageRGBA8& photo, const Abstraction& a) {
  ImageRGBA8 img = photo;
  const int W = img.width, H = img.height;
  const auto& L = a.flat.labels.labels;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      size_t i = size_t(y) * W + x;
      bool edge = (x + 1 < W && L[i + 1] != L[i]) || (y + 1 < H && L[i + W] != L[i]);
      if (edge) {
        img.pixels[4 * i] = img.pixels[4 * i + 1] = img.pixels[4 * i + 2] = 255;
        img.pixels[4 * i + 3] = 255;
      }
    }
  for (const auto& s : a.seeds.seeds)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        int x = s.x + dx, y = s.y + dy;
        if (x < 0 || y < 0 || x >= W || y >= H) continue;
        uint8_t* p = &img.pixels[(size_t(y) * W + x) * 4];
        p[0] = 255;
        p[1] = 0;
        p[2] = 0;
        p[3] = 255;
      }
  return img;
}

Status runAbstract(const Args& args) {
  if (args.positional.size() != 1) return invalidArgument("abstract needs exactly one IMAGE");
  if (!args.has("o") || args.get("o").empty()) return invalidArgument("abstract needs -o OUT.png");
  DecodeLimits limits;
  limits.maxPixels = int64_t(args.params.get("max-pixels"));
  ParamSet params = args.params;
  if (args.has("k")) WT_RETURN_IF_ERROR(params.setFromString("palette-k", args.get("k")));
  auto style = parseAbstractStyle(params.getChoice("style"));
  if (!style) return style.status();
  const bool vectorStyle =
      style.value() == AbstractStyle::Rdp || style.value() == AbstractStyle::Fourier;
  if (args.has("svg") && !vectorStyle)
    return invalidArgument("--svg needs --style rdp or --style fourier (the shapes are polygons)");
  if (style.value() == AbstractStyle::Palette && !args.has("palette-from"))
    return invalidArgument("--style palette needs --palette-from REF.png");
  if (args.has("palette-from") && style.value() != AbstractStyle::Palette)
    return invalidArgument("--palette-from is only used by --style palette");

  auto t = Clock::now();
  auto photo = loadImageFile(args.positional[0], limits);
  if (!photo) return photo.status();
  double decodeMs = msSince(t);

  PaletteResult palette;
  double paletteMs = 0;
  if (style.value() == AbstractStyle::Palette) {
    t = Clock::now();
    auto ref = loadImageFile(args.get("palette-from"), limits);
    if (!ref) return Status(ref.status().code(), "--palette-from: " + ref.status().message());
    auto pal = paletteFromImage(ref.value(), params.getInt("palette-k"));
    if (!pal) return pal.status();
    palette = pal.take();
    paletteMs = msSince(t);
  }

  auto result = abstractImage(photo.value(), params, &style.value(), &palette);
  if (!result) return result.status();
  const Abstraction& a = result.value();

  t = Clock::now();
  WT_RETURN_IF_ERROR(writeFileBytes(args.get("o"), encodePngRGBA(a.image)));
  if (args.has("svg")) {
    Rgb8 fallback{255, 255, 255};
    int scale = std::max(1, std::min(8, int(params.get("background-sigma"))));
    WT_RETURN_IF_ERROR(writeText(
        args.get("svg"),
        shapesToSvg(a.image.width, a.image.height, a.shapes, a.background, fallback, scale)));
  }
  if (args.has("regions-overlay"))
    WT_RETURN_IF_ERROR(writeFileBytes(args.get("regions-overlay"),
                                      encodePngRGBA(regionsOverlay(photo.value(), a))));
  double encodeMs = msSince(t);

  const OverlappingRegions& R = a.regions;
  const int64_t N = int64_t(photo.value().size());
  if (args.has("json")) {
    std::vector<int64_t> sizes = R.sizes;
    std::sort(sizes.begin(), sizes.end());
    int64_t unreached = 0;
    int unreachedComponents = 0;
    for (int32_t s : a.flat.sourceRegion) unreachedComponents += s < 0;
    for (size_t i = 0; i < a.flat.labels.labels.size(); ++i)
      unreached += a.flat.sourceRegion[size_t(a.flat.labels.labels[i])] < 0;
    JsonWriter w;
    w.beginObject();
    w.key("file").value(args.positional[0]);
    w.key("width").value(photo.value().width).key("height").value(photo.value().height);
    w.key("style").value(abstractStyleName(style.value()));
    w.key("seeds").beginObject();
    w.key("count").value(int(a.seeds.seeds.size()));
    w.key("positiveComponents").value(a.seeds.positiveComponents);
    w.key("negativeComponents").value(a.seeds.negativeComponents);
    w.key("droppedComponents").value(a.seeds.droppedComponents);
    w.key("list").beginArray();  // [x, y, residual, sign] in growth order
    for (const auto& s : a.seeds.seeds)
      w.beginArray().value(s.x).value(s.y).value(double(s.residual)).value(s.sign).endArray();
    w.endArray().endObject();
    w.key("regions").beginObject();
    w.key("beforeFlattening").value(R.numRegions());
    w.key("afterFlattening").value(a.flat.labels.numRegions);
    w.key("unreachedPixels").value(unreached);
    w.key("unreachedComponents").value(unreachedComponents);
    // Hidden regions (growth-mode fast) stopped early: their sizes are lower
    // bounds, and so are these statistics when hiddenRegions > 0.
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
    if (vectorStyle) w.key("shapes").value(int(a.shapes.size()));
    if (style.value() == AbstractStyle::Palette) {
      w.key("palette");
      writePaletteJson(w, palette);
    }
    w.key("memory").beginObject();
    w.key("scratchBytes").value(a.scratchBytes);
    w.key("peakBytes").value(peakMemoryBytes());
    w.endObject();
    w.key("timings").beginObject();
    w.key("decode").value(decodeMs);
    if (style.value() == AbstractStyle::Palette) w.key("palette").value(paletteMs);
    writeStageTimingFields(w, a.timings);
    w.key("encode").value(encodeMs);
    w.endObject();
    w.endObject();
    std::printf("%s\n", w.str().c_str());
  }
  return Status::ok();
}

CommandRegistration abstractCmd(
    {"abstract",
     "abstract IMAGE -o OUT.png [--style modal|rdp|fourier|bw|palette] [--palette-from REF "
     "--k N] [--svg OUT.svg] [--regions-overlay O.png] [--json]",
     "Abstract a photo with overlapping region growth (GI 2020).",
     {{"o", true, "output PNG"},
      {"palette-from", true, "reference image whose k-means palette recolours the regions"},
      {"k", true, "palette size (same as --palette-k)"},
      {"svg", true, "also write the rdp/fourier shapes as SVG"},
      {"regions-overlay", true, "write the photo with region boundaries (white) and seeds (red)"},
      {"json", false, "print seeds, region counts, pixels visited and timings as JSON"}},
     {"limits", "regiongrowth", "threads"},
     runAbstract});

}  // namespace
}  // namespace wt::cli
