// cli.cpp - argument parsing and help text derived from the registry.
#include "cli.h"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

#include "wholetone/core/image_io.h"
#include "wholetone/vector/raster.h"

namespace wt::cli {

std::vector<Command>& commands() {
  static std::vector<Command> all;
  return all;
}

namespace {

bool inGroups(const ParamSpec& s, const std::vector<std::string>& groups) {
  return std::find(groups.begin(), groups.end(), std::string(s.group)) != groups.end();
}

}  // namespace

std::vector<std::string> expandGroups(const std::vector<std::string>& groups) {
  std::vector<std::string> out;
  auto add = [&](const std::string& g) {
    if (std::find(out.begin(), out.end(), g) == out.end()) out.push_back(g);
  };
  for (const auto& g : groups) {
    if (g != kSegmenterGroups) {
      add(g);
      continue;
    }
    add("segment");
    for (const auto& spec : paramSpecs())
      if (*spec.methods) add(spec.group);
  }
  return out;
}

Status parseArgs(const Command& cmd, const std::vector<std::string>& argv, Args& out) {
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.size() < 2 || a[0] != '-' || a == "-") {
      out.positional.push_back(a);
      continue;
    }
    std::string name = a.substr(a[1] == '-' ? 2 : 1);
    std::string value;
    bool inlineValue = false;
    size_t eq = name.find('=');
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inlineValue = true;
    }
    auto opt = std::find_if(cmd.options.begin(), cmd.options.end(),
                            [&](const OptionSpec& o) { return o.name == name; });
    const ParamSpec* spec = findParam(name);
    bool isParam = spec && inGroups(*spec, expandGroups(cmd.paramGroups));
    if (opt == cmd.options.end() && !isParam)
      return invalidArgument("unknown option '" + a + "' for '" + cmd.name + "' (see wholetone " +
                             cmd.name + " --help)");
    bool needsValue = isParam || opt->takesValue;
    if (needsValue && !inlineValue) {
      if (i + 1 >= argv.size()) return invalidArgument("option '" + a + "' needs a value");
      value = argv[++i];
    }
    if (isParam) {
      WT_RETURN_IF_ERROR(out.params.setFromString(name, value));
    } else {
      out.options[name] = value;
    }
  }
  return Status::ok();
}

std::string commandHelp(const Command& cmd) {
  std::string h = "usage: wholetone " + cmd.synopsis + "\n\n" + cmd.summary + "\n";
  if (!cmd.options.empty()) {
    h += "\noptions:\n";
    for (const auto& o : cmd.options) {
      std::string flag = (o.name.size() == 1 ? "-" : "--") + o.name + (o.takesValue ? " V" : "");
      char buf[512];
      std::snprintf(buf, sizeof buf, "  %-26s %s\n", flag.c_str(), o.help.c_str());
      h += buf;
    }
  }
  for (const auto& g : expandGroups(cmd.paramGroups)) {
    std::string section;
    for (const auto& s : paramSpecs()) {
      if (g != s.group) continue;
      std::string range;
      char buf[1024];
      if (s.type == ParamType::Enum) {
        std::string all;
        for (auto& c : enumChoices(s)) all += (all.empty() ? "" : "|") + c;
        std::snprintf(buf, sizeof buf, "  --%-24s %s: %s (default %s)\n", s.name, s.label,
                      all.c_str(), enumChoices(s)[size_t(s.def)].c_str());
      } else {
        std::snprintf(buf, sizeof buf, "  --%-24s %s. %s [%g..%g, default %g]\n", s.name, s.label,
                      s.help, s.min, s.max, s.def);
      }
      section += buf;
    }
    if (!section.empty()) h += "\n" + g + " parameters:\n" + section;
  }
  return h;
}

Result<double> numberOption(const Args& a, const std::string& name, double def, double min,
                            double max) {
  if (!a.has(name)) return def;
  const std::string text = a.get(name);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v) || v < min ||
      v > max) {
    char range[64];
    std::snprintf(range, sizeof range, "[%g, %g]", min, max);
    return invalidArgument("--" + name + " needs a number in " + range + ", not '" + text + "'");
  }
  return v;
}

Result<std::pair<int, int>> exportSizeOption(const Args& a, int width, int height) {
  if (!a.has("export-size")) return std::pair<int, int>(0, 0);
  const std::string text = a.get("export-size");
  auto number = [](const std::string& t, double& v) {
    char* end = nullptr;
    v = std::strtod(t.c_str(), &end);
    return !t.empty() && end == t.c_str() + t.size();
  };
  const size_t x = text.find('x');
  double w = 0, h = 0;
  bool ok = x == std::string::npos ? number(text, w)
                                   : number(text.substr(0, x), w) && number(text.substr(x + 1), h);
  if (!ok) return invalidArgument("--export-size needs WxH or W (pixels), not '" + text + "'");
  if (x == std::string::npos) {
    if (!checkOutputSize(w, 1))
      return invalidArgument(
          "--export-size: the width must be a whole number of pixels >= 1, not '" + text + "'");
    h = width > 0 ? std::max(1.0, std::floor(w * height / width + 0.5)) : 0;
  }
  Status s = checkOutputSize(w, h);
  if (!s) return Status(s.code(), "--export-size: " + s.message());
  return std::pair<int, int>(int(w), int(h));
}

Status writeText(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return Status::ok();
  }
  return writeFileBytes(path, std::vector<uint8_t>(text.begin(), text.end()));
}

Result<IntImage> loadMapFor(const std::string& path, const char* what, const ImageRGBA8& photo,
                            const DecodeOptions& options) {
  DecodeNotes notes;
  auto m = loadIntImageFile(path, options, &notes);
  if (!m) return m.status();
  printDecodeWarning(path, notes);
  if (m.value().width != photo.width || m.value().height != photo.height)
    return invalidArgument(path + ": " + what + " is " + std::to_string(m.value().width) + "x" +
                           std::to_string(m.value().height) + " but the image is " +
                           std::to_string(photo.width) + "x" + std::to_string(photo.height));
  return m;
}

void printDecodeWarning(const std::string& path, const DecodeNotes& notes) {
  if (!notes.warning.empty())
    std::fprintf(stderr, "warning: %s: %s\n", path.c_str(), notes.warning.c_str());
}

int64_t peakMemoryBytes() {
#if defined(__wasm__)
  return int64_t(__builtin_wasm_memory_size(0)) * 65536;
#else
  struct rusage ru;
  if (getrusage(RUSAGE_SELF, &ru) != 0) return 0;
  return int64_t(ru.ru_maxrss) * 1024;
#endif
}

double cpuMs() { return 1000.0 * double(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace wt::cli
