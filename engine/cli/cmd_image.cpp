// cmd_image.cpp - image utilities: `wholetone resize` (area-averaging
// downscale, e.g. for photos above the pixel limit) and `wholetone blur`
// (decode -> CIELAB -> Gaussian blur -> sRGB PNG; also the benchmark's
// foundation stage).
#include <cstdio>
#include <cstdlib>

#include "cli.h"
#include "wholetone/core/color.h"
#include "wholetone/core/image_io.h"
#include "wholetone/core/json.h"
#include "wholetone/core/stopwatch.h"
#include "wholetone/imgproc/blur.h"
#include "wholetone/imgproc/resize.h"

namespace wt::cli {
namespace {

Result<ImageRGBA8> loadInput(const Args& a) {
  if (a.positional.empty()) return invalidArgument("missing IMAGE argument");
  DecodeNotes notes;
  auto img = loadImageFile(a.positional[0], decodeOptionsFrom(a.params), &notes);
  if (img) printDecodeWarning(a.positional[0], notes);
  return img;
}

Status runResize(const Args& a) {
  if (a.positional.size() != 2)
    return invalidArgument("usage: wholetone resize IMAGE WxH -o out.png");
  if (!a.has("o")) return invalidArgument("resize needs -o out.png");
  int w = 0, h = 0;
  char extra = 0;
  if (std::sscanf(a.positional[1].c_str(), "%dx%d%c", &w, &h, &extra) != 2)
    return invalidArgument("size '" + a.positional[1] + "' must look like 1024x680");
  auto img = loadInput(a);
  if (!img) return img.status();
  auto out = resizeArea(img.value(), w, h);
  if (!out) return out.status();
  return writeFileBytes(a.get("o"), encodePngRGBA(out.value()));
}

Status runBlur(const Args& a) {
  if (a.positional.size() != 1) return invalidArgument("usage: wholetone blur IMAGE -o out.png");
  const std::string sigmaText = a.get("sigma", "2");
  char* end = nullptr;
  double sigma = std::strtod(sigmaText.c_str(), &end);
  if (sigmaText.empty() || *end != '\0' || !(sigma >= 0 && sigma <= 100))
    return invalidArgument("--sigma must be a number in [0, 100], not '" + sigmaText + "'");
  Stopwatch clock;
  auto img = loadInput(a);
  if (!img) return img.status();
  const double tDecode = clock.lap();
  LabImage lab = toLab(img.value());
  const double tLab = clock.lap();
  LabImage blurred = gaussianBlur(lab, sigma);
  const double tBlur = clock.lap();
  if (a.has("o")) {
    ImageRGBA8 out = img.value();
    for (size_t i = 0; i < out.size(); ++i) {
      Rgb8 c = labToRgb8(blurred.pixels[i]);
      out.pixels[4 * i] = c.r;
      out.pixels[4 * i + 1] = c.g;
      out.pixels[4 * i + 2] = c.b;
    }
    WT_RETURN_IF_ERROR(writeFileBytes(a.get("o"), encodePngRGBA(out)));
  }
  if (a.has("json")) {
    JsonWriter w;
    w.beginObject().key("width").value(img.value().width).key("height").value(img.value().height);
    w.key("sigma").value(sigma).key("timings").beginObject();
    w.key("decode").value(tDecode).key("lab").value(tLab).key("blur").value(tBlur);
    w.key("total").value(tDecode + tLab + tBlur).endObject().endObject();
    std::printf("%s\n", w.str().c_str());
  }
  return Status::ok();
}

CommandRegistration resizeCmd({"resize",
                               "resize IMAGE WxH -o out.png",
                               "Resample a photo (area averaging), e.g. to fit the pixel limit.",
                               {{"o", true, "output PNG"}},
                               {"limits"},
                               runResize});
CommandRegistration blurCmd({"blur",
                             "blur IMAGE [--sigma S] [-o out.png] [--json]",
                             "Gaussian blur in CIELAB (the smoothing used by the pipelines).",
                             {{"o", true, "output PNG"},
                              {"sigma", true, "blur sigma in pixels (default 2)"},
                              {"json", false, "print timings as JSON"}},
                             {"limits"},
                             runBlur});

}  // namespace
}  // namespace wt::cli
