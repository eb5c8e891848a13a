// cmd_info.cpp - `wholetone info IMAGE` and `wholetone params [--json]`.
#include <cstdio>

#include "cli.h"
#include "wholetone/core/exif.h"
#include "wholetone/core/image_io.h"
#include "wholetone/core/json.h"

namespace wt::cli {
namespace {

Status runInfo(const Args& a) {
  if (a.positional.size() != 1) return invalidArgument("info needs exactly one IMAGE");
  const std::string& path = a.positional[0];
  auto bytes = readFileBytes(path);
  if (!bytes) return bytes.status();
  auto info = probeImage(bytes.value().data(), bytes.value().size());
  if (!info) return Status(info.status().code(), path + ": " + info.status().message());
  // Decode too, so truncated files are reported here rather than later.
  const DecodeOptions options = decodeOptionsFrom(a.params);
  DecodeNotes notes;
  auto img = decodeImage(bytes.value().data(), bytes.value().size(), options, &notes);
  if (!img) return Status(img.status().code(), path + ": " + img.status().message());
  printDecodeWarning(path, notes);
  const ImageInfo& i = info.value();
  if (a.has("json")) {
    JsonWriter w;
    w.beginObject().key("file").value(path).key("format").value(i.format);
    w.key("width").value(i.width).key("height").value(i.height);
    w.key("channels").value(i.channels).key("bitsPerChannel").value(i.is16Bit ? 16 : 8);
    w.key("orientation").value(i.orientation).key("orientationApplied").value(notes.oriented);
    w.key("displayWidth").value(i.displayWidth).key("displayHeight").value(i.displayHeight);
    w.key("exifWarning").value(notes.warning);
    w.endObject();
    std::printf("%s\n", w.str().c_str());
  } else {
    std::string exif = "no EXIF orientation";
    if (!i.exifWarning.empty()) {
      exif = "malformed EXIF, orientation ignored";
    } else if (i.orientation != 0) {
      exif = "EXIF orientation " + std::to_string(i.orientation) + " (" +
             orientationName(i.orientation) + "), displayed " + std::to_string(i.displayWidth) +
             "x" + std::to_string(i.displayHeight);
      if (!options.applyOrientation) exif += "; --orientation ignore: used as stored";
    }
    std::printf("%s: %s %dx%d, %d channel%s, %d-bit, %s\n", path.c_str(), i.format.c_str(), i.width,
                i.height, i.channels, i.channels == 1 ? "" : "s", i.is16Bit ? 16 : 8, exif.c_str());
  }
  return Status::ok();
}

Status runParams(const Args& a) {
  if (!a.positional.empty()) return invalidArgument("params takes no arguments");
  if (a.has("json")) {
    std::printf("%s\n", paramSpecsJson().c_str());
    return Status::ok();
  }
  std::string group;
  for (const auto& s : paramSpecs()) {
    if (group != s.group) {
      group = s.group;
      std::printf("\n[%s]\n", s.group);
    }
    std::printf("  --%-20s %-6s default %-10g range [%g, %g]  %s\n", s.name, paramTypeName(s.type),
                s.def, s.min, s.max, s.label);
  }
  std::printf("\npresets:\n");
  for (const auto& p : presets()) std::printf("  \"%s\"\n", p.name);
  return Status::ok();
}

CommandRegistration infoCmd({"info",
                             "info IMAGE [--json]",
                             "Print an image's format, size, channels and EXIF orientation.",
                             {{"json", false, "print JSON"}},
                             {"limits"},
                             runInfo});
CommandRegistration paramsCmd({"params",
                               "params [--json]",
                               "Print the parameter registry (names, ranges, defaults).",
                               {{"json", false, "print the registry as JSON"}},
                               {},
                               runParams});

}  // namespace
}  // namespace wt::cli
