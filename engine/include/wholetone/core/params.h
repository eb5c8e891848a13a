// params.h - the parameter registry: the one source of truth for every
// user-facing parameter (name, type, default, range, step, label, help,
// group, and how a change takes effect). The CLI derives its flags
// (--NAME VALUE) and --help from it, `wholetone params --json` prints it, the
// wasm module hands it to the page (paramSpecs()), which builds its sliders
// and decides from `apply`, `methods` and `styles` what a change does, and
// presets are named value sets over it. Add a parameter by adding one row to
// kParams in engine/src/core/params.cpp (see CONTRIBUTING.md).
//
// Validation: ParamSet::set rejects unknown names, non-finite values,
// values outside [min, max], non-integers for Int/Bool/Enum parameters, with
// a message naming the parameter and its range.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "wholetone/core/status.h"

namespace wt {

enum class ParamType { Int, Float, Bool, Enum };

// How a change of the parameter takes effect in a session (Session for
// artistic thresholding, AbstractSession for the region abstraction).
enum class ParamApply {
  Load,         // at the next photo (decoding limits)
  Segment,      // at the next segmentation (segmenters, region limits)
  Restart,      // starts a new optimisation run on the same segmentation
  Live,         // the running optimisation at once, with the temperature bump of section 6
  Picture,      // the finished picture only (post-processing: OPEN/CLOSE, edge lines)
  Export,       // the traced SVG only (the tracer's options)
  Abstraction,  // the region abstraction only (its styles); a new abstraction run
};

struct ParamSpec {
  const char* name;  // kebab-case; the CLI flag is "--" + name
  ParamType type;
  double def;  // for Enum: index into choices
  double min;
  double max;
  double step;          // slider step
  const char* label;    // short UI label
  const char* help;     // one sentence
  const char* group;    // "limits", "segment", "meanshift", "fh", ...
  const char* choices;  // Enum only: comma-separated names; else ""
  ParamApply apply;     // how a change takes effect in a session
  const char* methods;  // segmenters ("method" values) it belongs to, comma-separated; "": none
  const char* styles;   // abstraction styles that read it, comma-separated; "": none
};

const std::vector<ParamSpec>& paramSpecs();
const ParamSpec* findParam(const std::string& name);
std::vector<std::string> enumChoices(const ParamSpec& spec);
std::vector<std::string> paramMethods(const ParamSpec& spec);
std::vector<std::string> paramStyles(const ParamSpec& spec);
const char* paramTypeName(ParamType t);
const char* paramApplyName(
    ParamApply a);  // "load", "segment", "restart", "live", "picture", "abstraction"

// A set of parameter values over the registry (defaults when unset).
class ParamSet {
 public:
  Status set(const std::string& name, double value);
  // Parses text as the parameter's type: numbers, "true"/"false" for Bool,
  // a choice name (or index) for Enum.
  Status setFromString(const std::string& name, const std::string& text);
  double get(const std::string& name) const;  // default if unset; asserts name
  int getInt(const std::string& name) const { return int(get(name)); }
  bool getBool(const std::string& name) const { return get(name) != 0.0; }
  std::string getChoice(const std::string& name) const;
  bool isSet(const std::string& name) const { return values_.count(name) != 0; }
  const std::map<std::string, double>& explicitValues() const { return values_; }

 private:
  std::map<std::string, double> values_;
};

struct Preset {
  const char* name;
  const char* description;
  std::vector<std::pair<const char*, double>> values;  // unnamed -> default
};
const std::vector<Preset>& presets();
const Preset* findPreset(const std::string& name);
// Every value a preset sets, in registry order: its own values, and the
// defaults of the rest of the "energy" and "post" groups (so a preset always
// means the same picture). applyPreset sets them all; the JSON lists them.
std::vector<std::pair<std::string, double>> presetValues(const Preset& preset);
Status applyPreset(const std::string& name, ParamSet& params);

// Defaults of the interactive surfaces - the studio, the element and the JS
// API, all of which drive the wasm Session - where they differ from the
// registry's (the CLI's): those surfaces optimise a working copy of about a
// megapixel so a slider answers within a frame, while the CLI keeps every
// pixel unless told otherwise. The wasm Session starts from these values,
// and the JSON gives them as "interactiveDefault" on their rows.
const std::vector<std::pair<const char*, double>>& interactiveDefaults();
// The value interactive surfaces start from (interactiveDefaults, else def).
double interactiveDefault(const ParamSpec& spec);

// The registry and presets as JSON (for `params --json` and paramSpecs()).
std::string paramSpecsJson();

}  // namespace wt
