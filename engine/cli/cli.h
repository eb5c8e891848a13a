// cli.h - the `wholetone` command line: subcommand registration and the
// argument parser that derives its flags from the parameter registry.
//
// Each subcommand lives in its own file (engine/cli/cmd_*.cpp) and registers
// itself with a static CommandRegistration. Errors: the command returns
// Status; main() prints "wholetone: <message>" as one line on stderr and
// exits 2.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "wholetone/core/image_io.h"
#include "wholetone/core/params.h"
#include "wholetone/core/status.h"

namespace wt::cli {

// A command-specific option (not a registry parameter), e.g. "-o FILE".
struct OptionSpec {
  std::string name;  // "o", "report", "json" (written -o / --report / --json)
  bool takesValue;
  std::string help;
};

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;  // option name -> value ("" for flags)
  ParamSet params;
  bool has(const std::string& opt) const { return options.count(opt) != 0; }
  std::string get(const std::string& opt, const std::string& def = "") const {
    auto it = options.find(opt);
    return it == options.end() ? def : it->second;
  }
};

struct Command {
  std::string name;
  std::string synopsis;  // "segment IMAGE [options]"
  std::string summary;   // one line
  std::vector<OptionSpec> options;
  // Registry groups this command accepts; kSegmenterGroups stands for
  // "segment" and every segmenter's own group (the groups of the parameters
  // with a non-empty `methods` column), so a new segmenter needs no CLI edit.
  std::vector<std::string> paramGroups;
  std::function<Status(const Args&)> run;
};

constexpr const char* kSegmenterGroups = "segmenters";
// Groups with kSegmenterGroups expanded (in registry order).
std::vector<std::string> expandGroups(const std::vector<std::string>& groups);

std::vector<Command>& commands();
struct CommandRegistration {
  explicit CommandRegistration(Command c) { commands().push_back(std::move(c)); }
};

// Parses argv for a command: registry flags of its groups (--NAME VALUE or
// --NAME=VALUE), its own options, and positional arguments.
Status parseArgs(const Command& cmd, const std::vector<std::string>& argv, Args& out);
std::string commandHelp(const Command& cmd);

// A command's own numeric option (not a registry flag): the whole text must
// be a finite number in [min, max], else InvalidArgument "--NAME needs a
// number in [min, max], not 'TEXT'". Returns def when the option is absent.
Result<double> numberOption(const Args& a, const std::string& name, double def, double min,
                            double max);

// --export-size (the exports at an output size, issue 15): "WxH" pixels,
// or "W" with the height from the picture's aspect (round(W * height /
// width), at least 1). Sizes as vector/raster.h checkOutputSize; text that
// is neither gives InvalidArgument "--export-size needs WxH or W ...".
// Returns {0, 0} when the option is absent.
Result<std::pair<int, int>> exportSizeOption(const Args& a, int width, int height);

// Writes text to a file, or to stdout when path is "-".
Status writeText(const std::string& path, const std::string& text);

// A label, feature or ground-truth map file for `photo`: decoded with the
// options (oriented as the photo is), and refused unless it has the photo's
// size ("PATH: WHAT is WxH but the image is WxH"). Warnings are printed.
Result<IntImage> loadMapFor(const std::string& path, const char* what, const ImageRGBA8& photo,
                            const DecodeOptions& options);

// A decode's warning (malformed EXIF, ignored) as one line on stderr:
// "warning: PATH: MESSAGE". Nothing when there is none.
void printDecodeWarning(const std::string& path, const DecodeNotes& notes);

// For the reports: peak memory in bytes (the resident set natively; the
// linear memory in wasm, which only grows) and the process's CPU time in ms.
int64_t peakMemoryBytes();
double cpuMs();

}  // namespace wt::cli
