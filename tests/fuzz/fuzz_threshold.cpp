// fuzz_threshold.cpp - libFuzzer target: the whole artistic-thresholding
// pipeline through wt::Session on a small image made from the fuzz bytes
// (up to 16x16, so every segmenter's window is clipped and one run stays
// fast), with fuzzed parameters (segmenter, weights, sizes; some invalid),
// fixes by pixel and by region id (some out of range), a bounded number of
// step() calls, live parameter changes, a restart, rendering and the report.
// Checks: invalid calls leave the session usable; labels are dense; the
// rendered result is black or white only.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "fuzz_input.h"
#include "wholetone/threshold/session.h"

namespace {

std::vector<std::pair<std::string, double>> fuzzParams(wt::fuzz::Input& in, int count) {
  const auto& specs = wt::paramSpecs();
  std::vector<std::pair<std::string, double>> out;
  for (int k = 0; k < count && in.left() > 0; ++k) {
    const wt::ParamSpec& s = specs[in.byte() % specs.size()];
    out.emplace_back(s.name, in.paramValue(s));
  }
  return out;
}

wt::FixValue fixValue(uint8_t b) {
  return b % 3 == 0 ? wt::FixValue::Black : b % 3 == 1 ? wt::FixValue::White : wt::FixValue::Free;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  wt::fuzz::Input in(data, size);
  const int w = in.range(1, 16), h = in.range(1, 16);
  wt::Session s;
  // Pixels: the fuzz bytes (cycled), so the photo is as varied as the input.
  const uint8_t* px = in.rest();
  const size_t avail = in.left() < 64 ? in.left() : 64;
  std::vector<uint8_t> rgba(size_t(w) * size_t(h) * 4, 0);
  for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = avail ? uint8_t(px[i % avail] * (i + 1)) : 0;
  in.take(avail);
  if (!s.setImage(rgba.data(), rgba.size(), w, h).isOk()) abort();

  // Parameters (all or nothing), then a few one at a time.
  (void)s.setParams(fuzzParams(in, in.range(0, 8)));
  for (auto& p : fuzzParams(in, in.range(0, 3))) (void)s.setParam(p.first, p.second);
  // "restarts" multiplies the work of a run; the step budget bounds it anyway.
  if (!s.segment().isOk()) return 0;

  // Labels and renders are at the working size ("working-pixels" may be
  // fuzzed below the photo's pixels): within the photo, at least 1x1.
  const int ww = s.working().width, wh = s.working().height;
  if (ww < 1 || wh < 1 || ww > w || wh > h) abort();
  const wt::LabelImage& lab = s.labels();
  if (lab.width != ww || lab.height != wh || lab.labels.size() != size_t(ww) * size_t(wh)) abort();
  for (int32_t l : lab.labels)
    if (l < 0 || l >= lab.numRegions) abort();

  const int nFix = in.range(0, 4);
  for (int k = 0; k < nFix; ++k) {
    const uint8_t kind = in.byte();
    if (kind & 1)
      (void)s.fixAt(int(int8_t(in.byte())), int(int8_t(in.byte())), fixValue(kind >> 1));
    else
      (void)s.fixRegion(int(int16_t(in.byte() << 8 | in.byte())), fixValue(kind >> 1));
  }
  const int nSteps = in.range(1, 6);
  for (int k = 0; k < nSteps; ++k) {
    s.step(1 + int64_t(in.byte()) * 8);
    if (in.byte() & 1) (void)s.setParams(fuzzParams(in, in.range(0, 2)));  // live changes
  }
  if (in.byte() & 1) (void)s.restart(in.u32());
  s.step(300);

  wt::ImageRGBA8 out;
  s.renderResult(out);
  if (out.width != ww || out.height != wh || out.pixels.size() != out.size() * 4) abort();
  for (size_t i = 0; i < out.pixels.size(); i += 4) {
    const uint8_t v = out.pixels[i];
    if ((v != 0 && v != 255) || out.pixels[i + 1] != v || out.pixels[i + 2] != v) abort();
  }
  s.renderSegments(out);
  s.renderMeanColours(out);
  if (s.reportJson().empty()) abort();
  return 0;
}
