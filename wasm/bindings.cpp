// bindings.cpp - the only file that includes Emscripten headers: a thin
// embind layer over the engine. Conventions (see docs/toolchain.md):
//  - bytes in: `const val&` + convertJSArrayToNumberVector (one bulk copy);
//  - bytes out: a typed_memory_view copied with .slice() before returning,
//    so JS never holds a view into wasm memory across calls;
//  - every failure becomes a JS Error carrying the engine's message: Status
//    values are turned into throws here, and C++ exceptions (bad_alloc) are
//    caught at this boundary too. Nothing else may reach JS.
#include <emscripten/bind.h>
#include <emscripten/emscripten.h>
#include <emscripten/val.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "wholetone/abstract/report.h"
#include "wholetone/abstract/session.h"
#include "wholetone/core/image_io.h"
#include "wholetone/core/json.h"
#include "wholetone/core/params.h"
#include "wholetone/core/version.h"
#include "wholetone/imgproc/resize.h"
#include "wholetone/threshold/report.h"
#include "wholetone/threshold/session.h"

using emscripten::val;

namespace {

[[noreturn]] void throwJsError(const std::string& message) {
  val::global("Error").new_(message).throw_();
  __builtin_unreachable();
}

void throwIfError(const wt::Status& s) {
  if (!s) throwJsError(s.message());
}

// Runs call(ctx), converting C++ exceptions into JS Errors with a message.
// One function for every entry point (guarded below only adapts its
// callable to it): a try/catch per entry point was about 10 KB of the
// .wasm (issue 18: the npm package's size).
void runGuarded(void (*call)(void*), void* ctx) {
  try {
    call(ctx);
  } catch (const std::bad_alloc&) {
    throwJsError("out of memory (the image or its segmentation is too large for the browser)");
  } catch (const std::exception& e) {
    throwJsError(std::string("internal error: ") + e.what());
  }
}

// Run f, converting C++ exceptions into JS Errors with a message.
template <typename F>
auto guarded(F&& f) -> decltype(f()) {
  using R = decltype(f());
  std::optional<R> result;
  auto run = [&] { result.emplace(f()); };
  runGuarded([](void* p) { (*static_cast<decltype(run)*>(p))(); }, &run);
  return std::move(*result);
}

std::vector<uint8_t> bytesFromJs(const val& data) {
  if (!data.instanceof (val::global("Uint8Array")) && !data.instanceof
      (val::global("Uint8ClampedArray")) && !data.instanceof (val::global("Array")))
    throwJsError("expected a Uint8Array of bytes");
  return emscripten::convertJSArrayToNumberVector<uint8_t>(data);
}

val copyOut(const std::vector<uint8_t>& v) {
  return val(emscripten::typed_memory_view(v.size(), v.data())).call<val>("slice");
}

val imageToJs(const wt::ImageRGBA8& img) {
  val o = val::object();
  o.set("width", img.width);
  o.set("height", img.height);
  o.set("pixels", copyOut(img.pixels));
  return o;
}

val featuresToJs(const wt::IntImage& f) {
  val o = val::object();
  o.set("width", f.width);
  o.set("height", f.height);
  o.set("values",
        val(emscripten::typed_memory_view(f.values.size(), f.values.data())).call<val>("slice"));
  return o;
}

// decodeImage's options: maxPixels (a number, or undefined/null for the
// default) and orientation ('apply' | 'ignore', or undefined/null: apply).
wt::DecodeOptions decodeOptionsFromJs(const val& maxPixels, const val& orientation) {
  wt::ParamSet p;
  if (!maxPixels.isUndefined() && !maxPixels.isNull()) {
    if (!maxPixels.isNumber()) throwJsError("maxPixels must be a number");
    throwIfError(p.set("max-pixels", maxPixels.as<double>()));
  }
  if (!orientation.isUndefined() && !orientation.isNull()) {
    if (!orientation.isString()) throwJsError("orientation must be 'apply' or 'ignore'");
    throwIfError(p.setFromString("orientation", orientation.as<std::string>()));
  }
  return wt::decodeOptionsFrom(p);
}

// A decode's notes on a JS object: orientation (the file's EXIF tag, 0 for
// none), oriented (the pixels were turned) and warning (one line, or null).
void setNotes(val& o, const wt::DecodeNotes& n) {
  o.set("orientation", n.orientation);
  o.set("oriented", n.oriented);
  if (n.warning.empty())
    o.set("warning", val::null());
  else
    o.set("warning", n.warning);
}

val paramSpecs() {
  return guarded([] { return val::global("JSON").call<val>("parse", wt::paramSpecsJson()); });
}

val probeImage(const val& data) {
  return guarded([&] {
    std::vector<uint8_t> bytes = bytesFromJs(data);
    auto info = wt::probeImage(bytes.data(), bytes.size());
    throwIfError(info.status());
    val o = val::object();
    o.set("format", info.value().format);
    o.set("width", info.value().width);
    o.set("height", info.value().height);
    o.set("channels", info.value().channels);
    o.set("bitsPerChannel", info.value().is16Bit ? 16 : 8);
    o.set("orientation", info.value().orientation);
    o.set("displayWidth", info.value().displayWidth);
    o.set("displayHeight", info.value().displayHeight);
    if (info.value().exifWarning.empty())
      o.set("exifWarning", val::null());
    else
      o.set("exifWarning", info.value().exifWarning);
    return o;
  });
}

// {width, height, pixels, orientation, oriented, warning}.
val decodeImage(const val& data, const val& maxPixels, const val& orientation) {
  return guarded([&] {
    std::vector<uint8_t> bytes = bytesFromJs(data);
    wt::DecodeNotes notes;
    auto img = wt::decodeImage(bytes.data(), bytes.size(),
                               decodeOptionsFromJs(maxPixels, orientation), &notes);
    throwIfError(img.status());
    val o = imageToJs(img.value());
    setNotes(o, notes);
    return o;
  });
}

std::string version() { return wt::kVersion; }

// Diagnostics: executes a wasm trap (what a crash inside the engine looks
// like to JS), so the page's recovery path (respawn + restore) can be tested.
void selfTestTrap() { __builtin_trap(); }

val progressToJs(const wt::Progress& p) {
  auto breakdown = [](const wt::EnergyBreakdown& e) {
    val o = val::object();
    o.set("total", e.total);
    o.set("col", e.col);
    o.set("area", e.area);
    o.set("alike", e.alike);
    o.set("opp", e.opp);
    o.set("group", e.group);
    return o;
  };
  val o = val::object();
  o.set("temperature", p.temperature);
  o.set("energy", breakdown(p.current));
  o.set("best", breakdown(p.best));
  o.set("steps", double(p.steps));
  o.set("visits", double(p.visits));
  o.set("sinceBest", double(p.sinceBest));
  o.set("run", p.run);
  o.set("phase", std::string(wt::annealPhaseName(p.phase)));
  o.set("done", p.done);
  return o;
}

wt::FixValue fixFromInt(int v) {
  if (v == -1) return wt::FixValue::Free;
  if (v == 0) return wt::FixValue::White;
  if (v == 1) return wt::FixValue::Black;
  throwJsError("fix value must be -1 (free), 0 (white) or 1 (black), not " + std::to_string(v));
}

double finiteNumber(const val& v, const char* what) {
  if (!v.isNumber()) throwJsError(std::string(what) + " must be a number");
  double d = v.as<double>();
  if (!std::isfinite(d)) throwJsError(std::string(what) + " must be a finite number");
  return d;
}

int intArg(const val& v, const char* what) {
  double d = finiteNumber(v, what);
  if (d != std::floor(d) || d < -2147483648.0 || d > 2147483647.0)
    throwJsError(std::string(what) + " must be a whole number");
  return int(d);
}

// {name: number | string | boolean, ...} as (name, value) pairs, each
// validated on its own (strings parsed as the CLI parses them: enum names,
// true/false); the session then validates them together. undefined/null:
// none. Throws a JS Error naming the parameter.
std::vector<std::pair<std::string, double>> paramListFromJs(const val& values, const char* what) {
  std::vector<std::pair<std::string, double>> list;
  if (values.isUndefined() || values.isNull()) return list;
  if (values.typeOf().as<std::string>() != "object" ||
      val::global("Array").call<bool>("isArray", values))
    throwJsError(std::string(what) + " must be an object of {name: value}");
  val keys = val::global("Object").call<val>("keys", values);
  const int n = keys["length"].as<int>();
  for (int i = 0; i < n; ++i) {
    std::string name = keys[i].as<std::string>();
    val v = values[name];
    wt::ParamSet probe;
    if (v.isString())
      throwIfError(probe.setFromString(name, v.as<std::string>()));
    else if (v.isNumber())
      throwIfError(probe.set(name, v.as<double>()));
    else if (v.isTrue() || v.isFalse())
      throwIfError(probe.set(name, v.isTrue() ? 1 : 0));
    else
      throwJsError("parameter '" + name + "' needs a number or a string");
    list.emplace_back(name, probe.get(name));
  }
  return list;
}

// ---- region-growth abstraction (GI 2020; abstract/session.h) --------------
// abstract(photo, style, values, reference, onProgress) -> {width, height,
// pixels, png, svg, report}: an AbstractSession with the registry's
// defaults plus `values`, the photo (encoded bytes or {pixels, width,
// height}), style (a name, or null for values.style) and, for the palette
// style, the reference image (bytes or {pixels, width, height}). svg is the
// shapes' SVG for rdp/fourier, else null; report is abstract/report.h's.

// Encoded bytes (Uint8Array / ArrayBuffer) or {pixels, width, height}.
bool isBytes(const val& img) {
  return img.instanceof (val::global("Uint8Array")) || img.instanceof (val::global("ArrayBuffer"));
}
std::vector<uint8_t> bytesOf(const val& img) {
  return bytesFromJs(img.instanceof
                     (val::global("ArrayBuffer")) ? val::global("Uint8Array").new_(img) : img);
}
wt::ImageRGBA8 rgbaFromJs(const val& img, const std::string& what) {
  if (img.typeOf().as<std::string>() != "object" || img.isNull())
    throwJsError(what + " must be image bytes (Uint8Array) or {pixels, width, height}");
  wt::ImageRGBA8 out;
  out.width = intArg(img["width"], (what + " width").c_str());
  out.height = intArg(img["height"], (what + " height").c_str());
  out.pixels = bytesFromJs(img["pixels"]);
  return out;
}

// The session for one abstraction call: parameters, style, photo, reference.
void setUpAbstraction(wt::AbstractSession& a, const val& photo, const val& styleArg,
                      const val& values, const val& reference) {
  throwIfError(a.setParams(paramListFromJs(values, "parameters")));
  if (!styleArg.isUndefined() && !styleArg.isNull()) {
    if (!styleArg.isString()) throwJsError("style must be a string (modal|rdp|fourier|bw|palette)");
    auto st = wt::parseAbstractStyle(styleArg.as<std::string>());
    throwIfError(st.status());
    throwIfError(a.setStyle(st.value()));
  }
  if (!photo.isUndefined()) {
    if (isBytes(photo)) {
      std::vector<uint8_t> b = bytesOf(photo);
      throwIfError(a.loadImage(b.data(), b.size()));
    } else {
      throwIfError(a.setImage(rgbaFromJs(photo, "photo")));
    }
  }
  if (a.style() == wt::AbstractStyle::Palette && !reference.isUndefined() && !reference.isNull()) {
    if (isBytes(reference)) {
      std::vector<uint8_t> b = bytesOf(reference);
      throwIfError(a.loadReference(b.data(), b.size()));
    } else {
      throwIfError(a.setReference(rgbaFromJs(reference, "reference image")));
    }
  }
}

// ---- lanes grown in separate workers (abstract/abstraction.h growAbstractionLane) --
// A lane result in JS: {lane, lanes, owner: Int32Array (per pixel, region id
// or -1), ownerSize: Int32Array (per pixel, 0 where unowned), sizes: Int32Array,
// baseline: Float32Array, capped, hidden: Uint8Array (the lane's regions in
// lane order), visited, touched, numHidden, numCapped}. Sizes fit 32 bits:
// at most the pixel limit + 1.
template <typename T>
val typedOut(const std::vector<T>& v) {
  return val(emscripten::typed_memory_view(v.size(), v.data())).call<val>("slice");
}
template <typename T>
std::vector<T> typedIn(const val& o, const char* key, const char* type) {
  val a = o[key];
  if (!a.instanceof (val::global(type)))
    throwJsError(std::string("lane result: '") + key + "' must be a " + type);
  return emscripten::convertJSArrayToNumberVector<T>(a);
}
double numberIn(const val& o, const char* key) {
  val v = o[key];
  if (!v.isNumber() || !std::isfinite(v.as<double>()) || v.as<double>() < 0)
    throwJsError(std::string("lane result: '") + key + "' must be a number >= 0");
  return v.as<double>();
}

// A lane's traced shapes (rdp/fourier) as flat typed arrays: per shape its
// region, area, colour (3 bytes) and contour count; per contour its hole
// flag and point count; the points as x, y pairs (pixel corners, exact).
val shapesToJs(const std::vector<wt::RegionShape>& shapes) {
  std::vector<int32_t> region, contours, points;
  std::vector<double> area, xy;
  std::vector<uint8_t> colour, hole;
  for (const wt::RegionShape& sh : shapes) {
    region.push_back(sh.region);
    area.push_back(double(sh.area));
    colour.insert(colour.end(), {sh.colour.r, sh.colour.g, sh.colour.b});
    contours.push_back(int32_t(sh.contours.size()));
    for (const wt::Contour& c : sh.contours) {
      hole.push_back(c.hole ? 1 : 0);
      points.push_back(int32_t(c.points.size()));
      for (const wt::PointF& p : c.points) xy.insert(xy.end(), {p.x, p.y});
    }
  }
  val o = val::object();
  o.set("region", typedOut(region));
  o.set("area", typedOut(area));
  o.set("colour", typedOut(colour));
  o.set("contours", typedOut(contours));
  o.set("hole", typedOut(hole));
  o.set("points", typedOut(points));
  o.set("xy", typedOut(xy));
  return o;
}

std::vector<wt::RegionShape> shapesFromJs(const val& o) {
  if (o.typeOf().as<std::string>() != "object" || o.isNull())
    throwJsError("lane result: 'shapes' must be an object");
  const auto region = typedIn<int32_t>(o, "region", "Int32Array");
  const auto area = typedIn<double>(o, "area", "Float64Array");
  const auto colour = typedIn<uint8_t>(o, "colour", "Uint8Array");
  const auto contours = typedIn<int32_t>(o, "contours", "Int32Array");
  const auto hole = typedIn<uint8_t>(o, "hole", "Uint8Array");
  const auto points = typedIn<int32_t>(o, "points", "Int32Array");
  const auto xy = typedIn<double>(o, "xy", "Float64Array");
  const size_t n = region.size();
  if (area.size() != n || colour.size() != 3 * n || contours.size() != n)
    throwJsError("lane result: the shapes' arrays differ in length");
  std::vector<wt::RegionShape> out(n);
  size_t c = 0, k = 0;
  for (size_t i = 0; i < n; ++i) {
    wt::RegionShape& sh = out[i];
    sh.region = region[i];
    sh.area = int64_t(area[i]);
    sh.colour = wt::Rgb8{colour[3 * i], colour[3 * i + 1], colour[3 * i + 2]};
    if (contours[i] < 0 || size_t(contours[i]) > hole.size() - c)
      throwJsError("lane result: the shapes' contour counts do not fit");
    sh.contours.resize(size_t(contours[i]));
    for (wt::Contour& ct : sh.contours) {
      if (points[c] < 0 || size_t(points[c]) > (xy.size() - k) / 2)
        throwJsError("lane result: the shapes' point counts do not fit");
      ct.hole = hole[c] != 0;
      ct.points.resize(size_t(points[c]));
      for (wt::PointF& p : ct.points) {
        p.x = xy[k++];
        p.y = xy[k++];
      }
      ++c;
    }
  }
  if (c != hole.size() || c != points.size() || k != xy.size())
    throwJsError("lane result: the shapes' arrays differ in length");
  return out;
}

val laneToJs(const wt::GrownLane& g) {
  val o = val::object();
  o.set("lane", g.lane);
  o.set("lanes", g.lanes);
  o.set("owner", typedOut(g.owner));
  std::vector<int32_t> ownerSize(g.owner.size(), 0);
  for (size_t p = 0; p < g.owner.size(); ++p)
    if (g.owner[p] >= 0) ownerSize[p] = int32_t(g.ownerSize[p]);
  o.set("ownerSize", typedOut(ownerSize));
  const wt::OverlappingRegions& R = g.regions;
  o.set("sizes", typedOut(std::vector<int32_t>(R.sizes.begin(), R.sizes.end())));
  o.set("baseline", typedOut(R.baseline));
  o.set("capped", typedOut(R.capped));
  o.set("hidden", typedOut(R.hidden));
  o.set("visited", double(R.visited));
  o.set("touched", double(R.touched));
  o.set("numHidden", R.numHidden);
  o.set("numCapped", R.numCapped);
  o.set("traced", g.traced);
  if (g.traced) o.set("shapes", shapesToJs(g.shapes));
  return o;
}

wt::GrownLane laneFromJs(const val& o) {
  if (o.typeOf().as<std::string>() != "object" || o.isNull())
    throwJsError("a lane result must be an object (from abstractLane)");
  wt::GrownLane g;
  g.lane = int(numberIn(o, "lane"));
  g.lanes = int(numberIn(o, "lanes"));
  g.owner = typedIn<int32_t>(o, "owner", "Int32Array");
  std::vector<int32_t> ownerSize = typedIn<int32_t>(o, "ownerSize", "Int32Array");
  if (ownerSize.size() != g.owner.size())
    throwJsError("lane result: owner and ownerSize differ in length");
  g.ownerSize.assign(ownerSize.size(), std::numeric_limits<int64_t>::max());
  for (size_t p = 0; p < ownerSize.size(); ++p)
    if (g.owner[p] >= 0) g.ownerSize[p] = ownerSize[p];
  wt::OverlappingRegions& R = g.regions;
  std::vector<int32_t> sizes = typedIn<int32_t>(o, "sizes", "Int32Array");
  for (int32_t v : sizes)
    if (v < 0) throwJsError("lane result: a region size is negative");
  R.sizes.assign(sizes.begin(), sizes.end());
  R.baseline = typedIn<float>(o, "baseline", "Float32Array");
  R.capped = typedIn<uint8_t>(o, "capped", "Uint8Array");
  R.hidden = typedIn<uint8_t>(o, "hidden", "Uint8Array");
  R.visited = int64_t(numberIn(o, "visited"));
  R.touched = int64_t(numberIn(o, "touched"));
  R.numHidden = int(numberIn(o, "numHidden"));
  R.numCapped = int(numberIn(o, "numCapped"));
  g.traced = o["traced"].isTrue();
  if (g.traced) g.shapes = shapesFromJs(o["shapes"]);
  return g;
}

// A JS progress callback (or undefined/null: none) as the engine's hook.
wt::GrowthProgress progressFromJs(const val& fn, const std::string& what) {
  if (fn.typeOf().as<std::string>() == "function")
    return [&fn](int done, int total) { fn(done, total); };
  if (!fn.isUndefined() && !fn.isNull())
    throwJsError(what + ": the progress callback must be a function");
  return nullptr;
}

// A stage picture to JS (progressive abstraction, abstraction.h): {stage
// (1-based), of, exact, budget, workWidth, workHeight, seeds, pixelsVisited,
// ms, width, height, pixels}.
val stageToJs(const wt::StagePicture& p, const wt::ImageRGBA8& img) {
  val o = imageToJs(img);
  o.set("stage", p.stage + 1);
  o.set("of", p.stages);
  o.set("exact", p.exact);
  o.set("budget", double(p.budget));
  o.set("workWidth", p.workWidth);
  o.set("workHeight", p.workHeight);
  o.set("seeds", p.seeds);
  o.set("pixelsVisited", double(p.pixelsVisited));
  o.set("ms", p.ms);
  return o;
}

wt::PictureCallback pictureFromJs(const val& fn, const std::string& what) {
  if (fn.typeOf().as<std::string>() == "function")
    return [&fn](const wt::StagePicture& p) { fn(stageToJs(p, *p.image)); };
  if (!fn.isUndefined() && !fn.isNull())
    throwJsError(what + ": the picture callback must be a function");
  return nullptr;
}

val abstractLaneFree(const val& photo, const val& style, const val& values, const val& lane,
                     const val& lanes, const val& onProgress) {
  return guarded([&] {
    wt::AbstractSession a;
    setUpAbstraction(a, photo, style, values, val::undefined());
    auto g = a.growLane(intArg(lane, "lane"), intArg(lanes, "lanes"),
                        progressFromJs(onProgress, "abstractLane"));
    throwIfError(g.status());
    return laneToJs(g.value());
  });
}

// Runs the abstraction (here, or from lanes grown elsewhere) and returns
// {width, height, pixels, png, svg, report}.
val runAbstraction(wt::AbstractSession& a, const val& onProgress,
                   const val& laneResults = val::undefined(),
                   const val& onPicture = val::undefined()) {
  if (!a.hasImage()) throwJsError("no photo loaded");
  if (a.style() == wt::AbstractStyle::Palette && !a.hasReference())
    throwJsError("the palette style needs a reference image");
  if (laneResults.isUndefined()) {
    // Growth progress to JS (regions grown, of all), from inside the one
    // call: the worker posts it to the page while the call goes on.
    // Pictures of the progressive stages, from inside the same call.
    throwIfError(
        a.run(progressFromJs(onProgress, "abstract"), pictureFromJs(onPicture, "abstract")));
  } else {
    if (!val::global("Array").call<bool>("isArray", laneResults))
      throwJsError("abstractFromLanes: lanes must be an array of lane results");
    std::vector<wt::GrownLane> lanes;
    const int n = laneResults["length"].as<int>();
    for (int i = 0; i < n; ++i) lanes.push_back(laneFromJs(laneResults[i]));
    throwIfError(a.runFromLanes(lanes));
  }
  val o = imageToJs(a.result().image);
  o.set("png", copyOut(a.png()));
  auto svg = a.svg();
  if (svg)
    o.set("svg", svg.value());
  else
    o.set("svg", val::null());
  auto report = wt::abstractionReportJson(a);
  throwIfError(report.status());
  o.set("report", val::global("JSON").call<val>("parse", report.value()));
  // Decoding warnings of the photo and the reference (malformed EXIF), or null.
  std::string warning;
  for (const auto& [what, notes] :
       {std::pair<const char*, const wt::DecodeNotes*>{"photo", &a.photoNotes()},
        {"reference image", &a.referenceNotes()}})
    if (!notes->warning.empty())
      warning += (warning.empty() ? "" : "; ") + std::string(what) + ": " + notes->warning;
  if (warning.empty())
    o.set("warning", val::null());
  else
    o.set("warning", warning);
  return o;
}

val abstractFree(const val& photo, const val& style, const val& values, const val& reference,
                 const val& onProgress, const val& onPicture) {
  return guarded([&] {
    wt::AbstractSession a;
    setUpAbstraction(a, photo, style, values, reference);
    return runAbstraction(a, onProgress, val::undefined(), onPicture);
  });
}

// The binding of wt::Session (session.h). JS arguments arrive as `val` so
// that wrong types are errors with a message rather than silent zeros.
class SessionJs {
 public:
  // The interactive surfaces' defaults (params.h interactiveDefaults: a
  // working copy of about a megapixel).
  SessionJs() {
    for (const auto& kv : wt::interactiveDefaults()) s_.setParam(kv.first, kv.second);
  }
  // Decodes the photo (limit and orientation from the session's parameters);
  // returns {width, height, orientation, oriented, warning}.
  val loadImage(const val& bytes) {
    return guarded([&] {
      std::vector<uint8_t> b = bytesFromJs(bytes);
      throwIfError(s_.loadImage(b.data(), b.size()));
      lastAbstraction_ = wt::AbstractSession();
      val o = val::object();
      o.set("width", s_.photo().width);
      o.set("height", s_.photo().height);
      setNotes(o, s_.loadNotes());
      return o;
    });
  }
  void setImage(const val& rgba, const val& w, const val& h) {
    guarded([&] {
      std::vector<uint8_t> b = bytesFromJs(rgba);
      throwIfError(s_.setImage(b.data(), b.size(), intArg(w, "width"), intArg(h, "height")));
      lastAbstraction_ = wt::AbstractSession();
      return 0;
    });
  }
  void setParam(const std::string& name, const val& value) {
    guarded([&] {
      if (value.isString()) {
        throwIfError(s_.setParamText(name, value.as<std::string>()));
      } else if (value.isNumber()) {
        throwIfError(s_.setParam(name, value.as<double>()));
      } else if (value.isTrue() || value.isFalse()) {
        throwIfError(s_.setParam(name, value.isTrue() ? 1 : 0));
      } else {
        throwJsError("parameter '" + name + "' needs a number or a string");
      }
      return 0;
    });
  }
  // {name: number | string | boolean, ...}, all or nothing.
  void setParams(const val& values) {
    guarded([&] {
      if (values.isUndefined() || values.isNull())
        throwJsError("setParams needs an object of {name: value}");
      throwIfError(s_.setParams(paramListFromJs(values, "setParams")));
      return 0;
    });
  }
  void setParamText(const std::string& name, const std::string& text) {
    guarded([&] {
      throwIfError(s_.setParamText(name, text));
      return 0;
    });
  }
  double getParam(const std::string& name) {
    return guarded([&] {
      if (!wt::findParam(name)) throwJsError("unknown parameter '" + name + "'");
      return s_.params().get(name);
    });
  }
  void applyPreset(const std::string& name) {
    guarded([&] {
      throwIfError(s_.applyPreset(name));
      return 0;
    });
  }
  val segment() { return segmentWithProgress(val::undefined()); }
  // segment() calling onProgress(done in [0, 1]) from inside the call
  // (segment.h SegmentProgress; the worker posts it to the page).
  val segmentWithProgress(const val& onProgress) {
    return guarded([&] {
      wt::SegmentProgress hook;
      if (onProgress.typeOf().as<std::string>() == "function")
        hook = [&onProgress](double done) { onProgress(done); };
      else if (!onProgress.isUndefined() && !onProgress.isNull())
        throwJsError("segmentWithProgress: the progress callback must be a function");
      throwIfError(s_.segment(hook));
      val o = val::object();
      o.set("regions", s_.graph().numRegions);
      o.set("edges", int(s_.graph().edges.size()));
      o.set("ms", s_.segmentMs());
      return o;
    });
  }
  // {seconds, cause}: how long segment() would take now (segment/cost.h;
  // seconds on one native core of the reference machine).
  // values (optional): an object of {name: value} changed first, on a copy.
  val estimateSegmentation(const val& values) const {
    const wt::SegmentEstimate e = guarded([&]() -> wt::SegmentEstimate {
      if (values.isUndefined() || values.isNull()) return s_.estimateSegmentation();
      auto r = s_.estimateSegmentation(paramListFromJs(values, "estimateSegmentation"));
      throwIfError(r.status());
      return r.value();
    });
    val o = val::object();
    o.set("seconds", e.seconds);
    o.set("cause", e.cause);
    return o;
  }
  // The regiongrowth segmenter with its region growth done in the page's
  // lane workers (Module.abstractLane of the working copy, style modal, with
  // the session's regiongrowth values): Session::segmentFromLanes, the same
  // segmentation as segment(). canSegmentFromLanes: the method is
  // regiongrowth, no label map is given and the working copy is current.
  val segmentFromLanes(const val& laneResults) {
    return guarded([&] {
      if (!val::global("Array").call<bool>("isArray", laneResults))
        throwJsError("segmentFromLanes: lanes must be an array of lane results");
      std::vector<wt::GrownLane> lanes;
      const int n = laneResults["length"].as<int>();
      for (int i = 0; i < n; ++i) lanes.push_back(laneFromJs(laneResults[i]));
      throwIfError(s_.segmentFromLanes(lanes));
      val o = val::object();
      o.set("regions", s_.graph().numRegions);
      o.set("edges", int(s_.graph().edges.size()));
      o.set("ms", s_.segmentMs());
      return o;
    });
  }
  bool canSegmentFromLanes() const {
    if (!s_.hasImage() || s_.params().getChoice("method") != "regiongrowth" || s_.hasGivenLabels())
      return false;
    int w = 0, h = 0;
    wt::workingSize(s_.photo().width, s_.photo().height, int64_t(s_.params().get("working-pixels")),
                    w, h);
    return w == s_.working().width && h == s_.working().height;
  }
  bool isSegmented() const { return s_.isSegmented(); }
  // The photo's size (every coordinate is the photo's) and the working
  // copy's (the size of frames, labels and views).
  int width() const { return s_.photo().width; }
  int height() const { return s_.photo().height; }
  int workingWidth() const { return s_.working().width; }
  int workingHeight() const { return s_.working().height; }
  int numRegions() const { return s_.graph().numRegions; }
  int regionAt(const val& x, const val& y) {
    return guarded([&] {
      auto r = s_.regionAt(intArg(x, "x"), intArg(y, "y"));
      throwIfError(r.status());
      return r.value();
    });
  }
  int fixAt(const val& x, const val& y, const val& v) {
    return guarded([&] {
      auto r = s_.fixAt(intArg(x, "x"), intArg(y, "y"), fixFromInt(intArg(v, "fix value")));
      throwIfError(r.status());
      return r.value();
    });
  }
  void fixRegion(const val& region, const val& v) {
    guarded([&] {
      throwIfError(s_.fixRegion(intArg(region, "region"), fixFromInt(intArg(v, "fix value"))));
      return 0;
    });
  }
  int fixedValue(const val& region) {
    return guarded([&] {
      int r = intArg(region, "region");
      if (!s_.isSegmented() || r < 0 || r >= s_.graph().numRegions)
        throwJsError("region id " + std::to_string(r) + " is out of range");
      return int(s_.fixedValue(r));
    });
  }
  val fixes() const {
    val a = val::array();
    for (const auto& f : s_.fixes()) {
      val o = val::object();
      o.set("x", f.x);
      o.set("y", f.y);
      o.set("value", std::string(wt::fixValueName(f.value)));
      a.call<void>("push", o);
    }
    return a;
  }
  void clearFixes() { s_.clearFixes(); }
  // Fixing by feature (issue 17): every region of feature `id` pinned.
  void fixFeature(const val& id, const val& v) {
    guarded([&] {
      throwIfError(s_.fixFeature(intArg(id, "feature id"), fixFromInt(intArg(v, "fix value"))));
      return 0;
    });
  }
  // [{feature, value, regions}]
  val featureFixes() const {
    val a = val::array();
    for (const auto& f : s_.featureFixes()) {
      val o = val::object();
      o.set("feature", int(f.feature));
      o.set("value", std::string(wt::fixValueName(f.value)));
      o.set("regions", s_.featureRegionCount(f.feature));
      a.call<void>("push", o);
    }
    return a;
  }
  // The feature map's ids (values >= 0), ascending.
  val featureIds() const {
    val a = val::array();
    for (int32_t id : s_.featureIds()) a.call<void>("push", int(id));
    return a;
  }
  val step(const val& budget) {
    return guarded([&] {
      double b = finiteNumber(budget, "budget");
      if (b < 1) throwJsError("budget must be at least 1 region visit");
      return progressToJs(s_.step(int64_t(std::min(b, 1e15))));
    });
  }
  val progress() const { return progressToJs(s_.progress()); }
  void restart(const val& seed) {
    guarded([&] {
      int s = intArg(seed, "seed");
      if (s < 0) throwJsError("seed must be non-negative");
      throwIfError(s_.restart(uint64_t(s)));
      return 0;
    });
  }
  val render(const std::string& view) {
    return guarded([&] {
      if (!s_.hasImage()) throwJsError("no photo loaded");
      if (view == "original") return copyOut(s_.working().pixels);
      if (!s_.isSegmented()) throwJsError("the photo is not segmented yet");
      if (view == "result")
        s_.renderResult(frame_);
      else if (view == "segments")
        s_.renderSegments(frame_);
      else if (view == "mean")
        s_.renderMeanColours(frame_);
      else if (view == "islands")
        s_.renderIslands(frame_);
      else
        throwJsError("unknown view '" + view + "'");
      return copyOut(frame_.pixels);
    });
  }
  val exportPng() {
    return guarded([&] {
      if (!s_.isSegmented()) throwJsError("nothing to export: the photo is not segmented yet");
      auto png = s_.exportPng();
      throwIfError(png.status());
      return copyOut(png.value());
    });
  }
  std::string exportSvg() {
    return guarded([&] {
      if (!s_.isSegmented()) throwJsError("nothing to export: the photo is not segmented yet");
      auto svg = s_.exportSvg();
      throwIfError(svg.status());
      return svg.value();
    });
  }
  std::string reportJson() const { return s_.reportJson(); }
  // "connect" of the last picture rendered or exported (report.h's
  // "connect" object), "null" when connect is none.
  std::string connectJson() const {
    const wt::ConnectResult& c = s_.lastConnect();
    if (c.colour == wt::ConnectColour::None) return "null";
    wt::JsonWriter w;
    wt::writeConnectJson(w, c);
    return w.str();
  }
  // The last abstraction of this photo at the photo's full size
  // (AbstractSession::exportPng / exportSvg): "png" gives bytes, "svg" text.
  val exportAbstraction(const std::string& format) {
    return guarded([&] {
      if (!lastAbstraction_.hasResult()) throwJsError("nothing to export: no abstraction yet");
      if (format == "png") {
        auto png = lastAbstraction_.exportPng();
        throwIfError(png.status());
        return copyOut(png.value());
      }
      if (format != "svg") throwJsError("export format must be png or svg, not '" + format + "'");
      auto svg = lastAbstraction_.exportSvg();
      throwIfError(svg.status());
      return val(svg.value());
    });
  }
  // The region-growth abstraction of the current photo (see abstractFree);
  // the session itself is not changed. abstractFromLanes: the same from
  // lanes grown elsewhere (Module.abstractLane on this photo with the same
  // values). abstractWithProgress: calling onProgress(done, total) as
  // regions finish growing.
  val abstract(const val& style, const val& values, const val& reference) {
    return abstractOfPhoto(style, values, reference, val::undefined(), val::undefined());
  }
  val abstractFromLanes(const val& style, const val& values, const val& reference,
                        const val& lanes) {
    return abstractOfPhoto(style, values, reference, val::undefined(), lanes);
  }
  val abstractWithProgress(const val& style, const val& values, const val& reference,
                           const val& onProgress) {
    return abstractOfPhoto(style, values, reference, onProgress, val::undefined());
  }
  // Preview stage `stage` (0-based) of the progressive abstraction of the
  // current photo (AbstractSession::preview: the budget is the engine's own)
  // as {stage, of, exact, budget, ..., width, height, pixels}: only the
  // picture (no PNG, no report), so the first one comes soonest.
  val abstractPreview(const val& style, const val& values, const val& reference, int stage) {
    return guarded([&] {
      if (!s_.hasImage()) throwJsError("no photo loaded");
      wt::AbstractSession a;
      setUpAbstraction(a, val::undefined(), style, values, reference);
      if (a.style() == wt::AbstractStyle::Palette && !a.hasReference())
        throwJsError("the palette style needs a reference image");
      throwIfError(a.setWorkingCopy(s_.working(), s_.photo().width, s_.photo().height));
      wt::StagePicture rec;
      auto img = a.preview(stage, &rec);
      throwIfError(img.status());
      return stageToJs(rec, img.value());
    });
  }
  // The growth budget of preview stage `stage` (0-based) of the progressive
  // abstraction of the current photo with these values (abstraction.h
  // previewBudget; the first stage's depends on the seeds, placed here).
  // The worker grows each stage as an abstraction with that budget (in its
  // lane workers), which gives previewAbstraction's picture.
  double abstractStageBudget(const val& values, int stage) {
    return guarded([&] {
      if (!s_.hasImage()) throwJsError("no photo loaded");
      wt::AbstractSession a;
      setUpAbstraction(a, val::undefined(), val::undefined(), values, val::undefined());
      const int n = wt::previewStageCount(a.params());
      if (stage < 0 || stage >= n)
        throwJsError("preview stage " + std::to_string(stage + 1) + " is not in [1, " +
                     std::to_string(n) + "] (preview-stages " + std::to_string(n) + ")");
      const wt::ImageRGBA8& w = s_.working();
      auto seeds = wt::placeSeeds(wt::toLab(w), wt::seedParamsFrom(a.params()));
      throwIfError(seeds.status());
      return double(
          wt::previewBudget(a.params(), stage, w.width, w.height, int(seeds.value().seeds.size())));
    });
  }

  // ---- fix lists and given labels (threshold/fixes.h, session.h) ----
  // A fix list (JSON text, or the same as a JS value: an array or {fixes})
  // replaces every fix and starts a fresh run with them pinned.
  void setFixes(const val& list) {
    guarded([&] {
      const std::string text = list.isString()
                                   ? list.as<std::string>()
                                   : val::global("JSON").call<std::string>("stringify", list);
      auto fixes = wt::parseFixList(text, "fixes");
      throwIfError(fixes.status());
      throwIfError(s_.setFixes(fixes.value(), "fixes"));
      return 0;
    });
  }
  // A label image (e.g. a 16-bit label PNG from `segment -o`) used instead
  // of the segmenter from the next segment() on.
  void useLabels(const val& bytes) {
    guarded([&] {
      std::vector<uint8_t> b = bytesFromJs(bytes);
      auto l = wt::decodeIntImage(b.data(), b.size(), wt::decodeOptionsFrom(s_.params()));
      throwIfError(l.status());
      throwIfError(s_.useLabels(l.value()));
      return 0;
    });
  }
  void clearLabels() { s_.clearLabels(); }

  // ---- high-level features (session.h; negative values = no feature) ----
  void setFeatures(const val& values, const val& w, const val& h) {
    guarded([&] {
      if (!values.instanceof (val::global("Int32Array")))
        throwJsError("setFeatures needs an Int32Array of feature ids");
      wt::IntImage f;
      f.width = intArg(w, "width");
      f.height = intArg(h, "height");
      f.values = emscripten::convertJSArrayToNumberVector<int32_t>(values);
      if (f.width <= 0 || f.height <= 0 || f.values.size() != size_t(f.width) * size_t(f.height))
        throwJsError("feature map has " + std::to_string(f.values.size()) + " values, expected " +
                     std::to_string(f.width) + "x" + std::to_string(f.height));
      throwIfError(s_.setFeatures(f));
      return 0;
    });
  }
  // Decodes a label image (PNG/JPEG...; 16-bit grey keeps its ids, colours
  // become 0xRRGGBB keys; oriented as the photo is) and makes it the feature
  // map. {width, height, values, orientation, oriented, warning}.
  val loadFeatures(const val& bytes) {
    return guarded([&] {
      std::vector<uint8_t> b = bytesFromJs(bytes);
      wt::DecodeNotes notes;
      auto f = wt::decodeIntImage(b.data(), b.size(), wt::decodeOptionsFrom(s_.params()), &notes);
      throwIfError(f.status());
      throwIfError(s_.setFeatures(f.value()));
      val o = featuresToJs(f.value());
      setNotes(o, notes);
      return o;
    });
  }
  void clearFeatures() { s_.clearFeatures(); }
  bool hasFeatures() const { return s_.hasFeatures(); }
  // ---- undo: the best assignment out and back in (session.h restoreBest) ----
  val bestAssignment() {
    return guarded([&] {
      if (!s_.isSegmented()) throwJsError("the photo is not segmented yet");
      return copyOut(s_.best());
    });
  }
  void restoreBest(const val& a) {
    guarded([&] {
      std::vector<uint8_t> b = bytesFromJs(a);
      throwIfError(s_.restoreBest(b));
      return 0;
    });
  }

 private:
  val abstractOfPhoto(const val& style, const val& values, const val& reference,
                      const val& onProgress, const val& lanes) {
    return guarded([&] {
      if (!s_.hasImage()) throwJsError("no photo loaded");
      wt::AbstractSession a;
      setUpAbstraction(a, val::undefined(), style, values, reference);
      throwIfError(a.setWorkingCopy(s_.working(), s_.photo().width, s_.photo().height));
      val r = runAbstraction(a, onProgress, lanes);
      lastAbstraction_ = std::move(a);  // for exportAbstraction
      return r;
    });
  }

  wt::Session s_;
  wt::AbstractSession lastAbstraction_;  // the last abstraction of this photo (no result: none)
  wt::ImageRGBA8 frame_;                 // reused render buffer
};

}  // namespace

EMSCRIPTEN_BINDINGS(wholetone) {
  emscripten::function("version", &version);
  emscripten::function("selfTestTrap", &selfTestTrap);
  emscripten::function("paramSpecs", &paramSpecs);
  emscripten::function("probeImage", &probeImage);
  emscripten::function("decodeImageRaw", &decodeImage);
  emscripten::class_<SessionJs>("Session")
      .constructor<>()
      .function("loadImage", &SessionJs::loadImage)
      .function("setImage", &SessionJs::setImage)
      .function("setParam", &SessionJs::setParam)
      .function("setParamText", &SessionJs::setParamText)
      .function("setParams", &SessionJs::setParams)
      .function("getParam", &SessionJs::getParam)
      .function("applyPreset", &SessionJs::applyPreset)
      .function("segment", &SessionJs::segment)
      .function("segmentWithProgress", &SessionJs::segmentWithProgress)
      .function("estimateSegmentation", &SessionJs::estimateSegmentation)
      .function("isSegmented", &SessionJs::isSegmented)
      .function("segmentFromLanes", &SessionJs::segmentFromLanes)
      .function("canSegmentFromLanes", &SessionJs::canSegmentFromLanes)
      .function("width", &SessionJs::width)
      .function("height", &SessionJs::height)
      .function("workingWidth", &SessionJs::workingWidth)
      .function("workingHeight", &SessionJs::workingHeight)
      .function("numRegions", &SessionJs::numRegions)
      .function("regionAt", &SessionJs::regionAt)
      .function("fixAt", &SessionJs::fixAt)
      .function("fixRegion", &SessionJs::fixRegion)
      .function("fixedValue", &SessionJs::fixedValue)
      .function("fixes", &SessionJs::fixes)
      .function("clearFixes", &SessionJs::clearFixes)
      .function("fixFeature", &SessionJs::fixFeature)
      .function("featureFixes", &SessionJs::featureFixes)
      .function("featureIds", &SessionJs::featureIds)
      .function("step", &SessionJs::step)
      .function("progress", &SessionJs::progress)
      .function("restart", &SessionJs::restart)
      .function("render", &SessionJs::render)
      .function("exportPng", &SessionJs::exportPng)
      .function("exportSvg", &SessionJs::exportSvg)
      .function("reportJson", &SessionJs::reportJson)
      .function("connectJson", &SessionJs::connectJson)
      .function("exportAbstraction", &SessionJs::exportAbstraction)
      .function("abstract", &SessionJs::abstract)
      .function("abstractWithProgress", &SessionJs::abstractWithProgress)
      .function("abstractStageBudget", &SessionJs::abstractStageBudget)
      .function("abstractPreview", &SessionJs::abstractPreview)
      .function("abstractFromLanes", &SessionJs::abstractFromLanes)
      .function("setFixes", &SessionJs::setFixes)
      .function("useLabels", &SessionJs::useLabels)
      .function("clearLabels", &SessionJs::clearLabels)
      .function("setFeatures", &SessionJs::setFeatures)
      .function("loadFeatures", &SessionJs::loadFeatures)
      .function("clearFeatures", &SessionJs::clearFeatures)
      .function("hasFeatures", &SessionJs::hasFeatures)
      .function("bestAssignment", &SessionJs::bestAssignment)
      .function("restoreBest", &SessionJs::restoreBest);
  emscripten::function("abstractRaw", &abstractFree);
  emscripten::function("abstractLaneRaw", &abstractLaneFree);
}
