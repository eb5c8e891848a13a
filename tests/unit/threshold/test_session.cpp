// Session: the facade the page drives through wasm.
#include <cmath>

#include "test_support.h"
#include "wholetone/core/image_io.h"
#include "wholetone/threshold/session.h"

using namespace wt;

namespace {
Session loaded(const char* method = "slic") { return test::smallSession(method, 6); }
using test::runToEnd;
}  // namespace

TEST_CASE("session: load, segment, optimise, render", "[session]") {
  Session s = loaded();
  CHECK_FALSE(s.isSegmented());
  CHECK_FALSE(s.regionAt(0, 0).isOk());
  REQUIRE(s.segment().isOk());
  CHECK(s.graph().numRegions > 20);
  Progress p = runToEnd(s);
  CHECK(p.best.total >= 0);
  ImageRGBA8 out;
  s.renderResult(out);
  REQUIRE(out.width == 64);
  int black = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    REQUIRE((out.pixels[4 * i] == 0 || out.pixels[4 * i] == 255));
    black += out.pixels[4 * i] == 0;
  }
  CHECK(black > 0);
  CHECK(black < int(out.size()));
  ImageRGBA8 seg;
  s.renderSegments(seg);
  CHECK(seg.width == 64);
}

TEST_CASE("session: same calls give the same result however the work is sliced", "[session]") {
  Session a = loaded(), b = loaded();
  REQUIRE(a.segment().isOk());
  REQUIRE(b.segment().isOk());
  Progress pa;
  while (!pa.done) pa = a.step(1000000);
  Progress pb;
  while (!pb.done) pb = b.step(37);
  CHECK(a.best() == b.best());
  CHECK(pa.best.total == pb.best.total);
}

TEST_CASE("session: fixes pin regions and survive re-segmentation", "[session]") {
  Session s = loaded();
  REQUIRE(s.segment().isOk());
  // A bright pixel: pinning it black contradicts its colour.
  int bx = -1, by = -1, best = -1;
  for (int y = 0; y < 43; ++y)
    for (int x = 0; x < 64; ++x) {
      const uint8_t* p = &s.photo().pixels[size_t(y * 64 + x) * 4];
      if (p[0] + p[1] + p[2] > best) {
        best = p[0] + p[1] + p[2];
        bx = x;
        by = y;
      }
    }
  auto r = s.fixAt(bx, by, FixValue::Black);
  REQUIRE(r.isOk());
  runToEnd(s);
  CHECK(s.best()[size_t(r.value())] == 1);
  CHECK(s.fixedValue(r.value()) == FixValue::Black);
  REQUIRE(s.restart(7).isOk());
  runToEnd(s);
  CHECK(s.best()[size_t(r.value())] == 1);
  // A new segmentation re-applies the fix to the region under the same pixel.
  REQUIRE(s.setParam("slic-region-size", 8).isOk());
  REQUIRE(s.segment().isOk());
  auto r2 = s.regionAt(bx, by);
  REQUIRE(r2.isOk());
  CHECK(s.fixedValue(r2.value()) == FixValue::Black);
  runToEnd(s);
  CHECK(s.best()[size_t(r2.value())] == 1);
  s.clearFixes();
  CHECK(s.fixes().empty());
  CHECK(s.fixedValue(r2.value()) == FixValue::Free);
}

TEST_CASE("session: a re-segmentation keeps one fix point per region, the later one", "[session]") {
  Session s = loaded();  // SLIC, region size 6
  REQUIRE(s.segment().isOk());
  auto a = s.fixAt(2, 2, FixValue::Black);
  auto b = s.fixAt(20, 20, FixValue::White);
  REQUIRE(a.isOk());
  REQUIRE(b.isOk());
  REQUIRE(a.value() != b.value());
  REQUIRE(s.fixes().size() == 2);
  // Regions as large as the photo: both points fall in one region.
  REQUIRE(s.setParam("slic-region-size", 200).isOk());
  REQUIRE(s.segment().isOk());
  REQUIRE(s.regionAt(2, 2).value() == s.regionAt(20, 20).value());
  REQUIRE(s.fixes().size() == 1);  // as fixAt would keep them
  CHECK(s.fixes()[0].x == 20);
  CHECK(s.fixedValue(s.regionAt(2, 2).value()) == FixValue::White);  // the later pin won before too
}

TEST_CASE("session: bad input is refused and changes nothing", "[session][bad]") {
  Session s = loaded();
  REQUIRE(s.segment().isOk());
  const int regions = s.graph().numRegions;
  CHECK_FALSE(s.setParam("w-col", std::nan("")).isOk());
  CHECK_FALSE(s.setParam("w-col", -1).isOk());
  CHECK(s.params().get("w-col") == 1);
  // All weights zero is refused as a whole.
  REQUIRE(s.setParam("w-alike", 0).isOk());
  REQUIRE(s.setParam("w-opp", 0).isOk());
  Status zero = s.setParam("w-col", 0);
  CHECK_FALSE(zero.isOk());
  CHECK(zero.message().find("weight") != std::string::npos);
  CHECK(s.params().get("w-col") == 1);
  CHECK_FALSE(s.fixRegion(regions, FixValue::Black).isOk());
  CHECK_FALSE(s.fixRegion(-1, FixValue::Black).isOk());
  CHECK_FALSE(s.fixAt(64, 0, FixValue::Black).isOk());
  CHECK_FALSE(s.setParamText("method", "nope").isOk());
  const uint8_t junk[] = {1, 2, 3};
  CHECK_FALSE(s.loadImage(junk, sizeof junk).isOk());
  CHECK(s.photo().width == 64);  // the previous photo stays
  CHECK(s.graph().numRegions == regions);
  IntImage wrong;
  wrong.width = 10;
  wrong.height = 10;
  wrong.values.assign(100, 0);
  Status f = s.setFeatures(wrong);
  CHECK_FALSE(f.isOk());
  CHECK(f.message().find("10x10") != std::string::npos);
  std::vector<uint8_t> px(10);
  CHECK_FALSE(s.setImage(px.data(), px.size(), 2, 2).isOk());
  CHECK_FALSE(s.applyPreset("No such preset").isOk());
}

TEST_CASE("session: live weight changes take effect mid-run", "[session]") {
  Session s = loaded();
  REQUIRE(s.applyPreset("Colour only").isOk());
  REQUIRE(s.segment().isOk());
  runToEnd(s);
  Assignment colourOnly = s.best();
  // Only C_opp: the optimum is a uniform image.
  REQUIRE(s.setParam("w-opp", 1).isOk());
  REQUIRE(s.setParam("w-col", 0).isOk());
  runToEnd(s);
  int black = 0;
  for (uint8_t v : s.best()) black += v;
  CHECK((black == 0 || black == int(s.best().size())));
  CHECK(s.best() != colourOnly);
}

namespace {
// A different valid value for a parameter (its default moved within range).
double otherValue(const ParamSpec& p) {
  if (p.type == ParamType::Enum || p.type == ParamType::Bool)
    return p.def + 1 <= p.max ? p.def + 1 : p.def - 1;
  const double step = p.type == ParamType::Int ? std::max(1.0, p.step) : p.step;
  return p.def + step <= p.max ? p.def + step : p.def - step;
}
// What the annealer runs with, read back from it, against what the
// registry's values say.
void checkAnnealerSees(const Session& s) {
  auto e = energyParamsFrom(s.params());
  auto o = annealOptionsFrom(s.params());
  REQUIRE(e.isOk());
  REQUIRE(o.isOk());
  const EnergyParams& ep = s.annealer().energy().params();
  CHECK(ep.weights.col == e.value().weights.col);
  CHECK(ep.weights.area == e.value().weights.area);
  CHECK(ep.weights.alike == e.value().weights.alike);
  CHECK(ep.weights.opp == e.value().weights.opp);
  CHECK(ep.weights.group == e.value().weights.group);
  CHECK(ep.targetArea == e.value().targetArea);
  CHECK(ep.exponent == e.value().exponent);
  CHECK(ep.p == e.value().p);
  const AnnealOptions& ao = s.annealer().options();
  CHECK(ao.subgraph == o.value().subgraph);
  CHECK(ao.cooling == o.value().cooling);
  CHECK(ao.patience == o.value().patience);
  CHECK(ao.randomProposal == o.value().randomProposal);
  CHECK(ao.reheat == o.value().reheat);
  CHECK(ao.unit == o.value().unit);
  CHECK(ao.restarts == o.value().restarts);
  CHECK(ao.maxVisits == o.value().maxVisits);
  CHECK(ao.seed == o.value().seed);
  CHECK(ao.algorithm == o.value().algorithm);
  CHECK(ao.initialTemperature == o.value().initialTemperature);
}
}  // namespace

TEST_CASE("session: every live parameter reaches the running optimiser, restart ones start a run",
          "[session][params]") {
  int live = 0, restart = 0;
  for (const ParamSpec& p : paramSpecs()) {
    if (p.apply != ParamApply::Live && p.apply != ParamApply::Restart) continue;
    INFO("parameter " << p.name);
    Session s = loaded();
    REQUIRE(s.setParam("w-area", 0.5).isOk());  // so w-area = its default 0 is a change too
    REQUIRE(s.segment().isOk());
    runToEnd(s);
    REQUIRE(s.progress().done);
    const int64_t steps = s.progress().steps;
    const double v = std::string(p.name) == "w-area" ? 0.25 : otherValue(p);
    REQUIRE(s.setParam(p.name, v).isOk());
    CHECK(s.params().get(p.name) == v);
    CHECK_FALSE(s.progress().done);  // the optimisation runs again
    checkAnnealerSees(s);
    if (p.apply == ParamApply::Live) {
      CHECK(s.progress().steps == steps);  // the same run goes on, reheated
      ++live;
    } else {
      CHECK(s.progress().steps == 0);  // a new run
      ++restart;
    }
    runToEnd(s);
  }
  CHECK(live >= 14);    // with the exponent and p (issue 17: they keep the picture)
  CHECK(restart >= 3);  // seed, algorithm, initial temperature
}

TEST_CASE("session: segment, picture and load parameters leave the optimiser alone",
          "[session][params]") {
  Session s = loaded();
  REQUIRE(s.segment().isOk());
  runToEnd(s);
  const Assignment best = s.best();
  for (const ParamSpec& p : paramSpecs()) {
    if (p.apply == ParamApply::Live || p.apply == ParamApply::Restart) continue;
    if (p.type == ParamType::Enum && std::string(p.name) == "method") continue;
    INFO("parameter " << p.name);
    REQUIRE(s.setParam(p.name, otherValue(p)).isOk());
    CHECK(s.progress().done);
    CHECK(s.best() == best);
  }
}

TEST_CASE("session: a fix list starts a fresh run with the regions pinned; bad entries are refused",
          "[session][fixes]") {
  Session s = loaded();
  REQUIRE(s.segment().isOk());
  auto list = parseFixList(R"({"fixes":[{"region":0,"value":"black"},{"x":63,"y":42,"value":0},
                                        {"region":1,"value":"free"}]})",
                           "f.json");
  REQUIRE(list.isOk());
  REQUIRE(s.setFixes(list.value(), "f.json").isOk());
  CHECK(s.progress().steps == 0);
  CHECK(s.fixes().size() == 2);
  CHECK(s.fixedValue(0) == FixValue::Black);
  const int corner = s.regionAt(63, 42).value();
  CHECK(s.fixedValue(corner) == FixValue::White);
  runToEnd(s);
  CHECK(s.best()[0] == 1);
  CHECK(s.best()[size_t(corner)] == 0);
  // The same as fixing before the run: a second session pinned the same way.
  Session t = loaded();
  REQUIRE(t.segment().isOk());
  REQUIRE(t.setFixes(list.value()).isOk());
  runToEnd(t);
  CHECK(t.best() == s.best());
  // Bad lists: the session keeps its fixes.
  auto far = parseFixList(R"([{"region":100000,"value":1}])", "g.json");
  REQUIRE(far.isOk());
  Status bad = s.setFixes(far.value(), "g.json");
  CHECK(bad.message() ==
        "g.json: fix 0: region 100000 is outside 0.." + std::to_string(s.graph().numRegions - 1));
  CHECK(s.fixes().size() == 2);
  auto off = parseFixList(R"([{"x":64,"y":0,"value":1}])", "h.json");
  REQUIRE(off.isOk());
  CHECK(s.setFixes(off.value(), "h.json").message() ==
        "h.json: fix 0: pixel (64, 0) is outside the 64x43 image");
  for (const char* text : {"[1]", R"([{"region":0}])", R"([{"region":0.5,"value":1}])",
                           R"([{"value":"grey","region":0}])", R"({"nofixes":[]})", "[{"}) {
    INFO(text);
    CHECK_FALSE(parseFixList(text, "x.json").isOk());
    CHECK(parseFixList(text, "x.json").status().message().rfind("x.json: ", 0) == 0);
  }
}

TEST_CASE("session: given labels replace the segmenter and are relabelled 4-connected",
          "[session][labels]") {
  Session s = loaded();
  IntImage l;
  l.width = 64;
  l.height = 43;
  l.values.assign(64 * 43, 0);
  for (int y = 0; y < 43; ++y)
    for (int x = 0; x < 64; ++x)
      l.values[size_t(y * 64 + x)] = (x / 16 + y / 11) % 2;  // a chequerboard of 2 ids
  REQUIRE(s.useLabels(l).isOk());
  CHECK(s.segmenterName() == "labels");
  REQUIRE(s.segment().isOk());
  CHECK(s.graph().numRegions == 16);  // 4 x 4 blocks, each its own 4-connected region
  IntImage small = l;
  small.width = 10;
  CHECK(s.useLabels(small).message() == "label map is 10x43 but the photo is 64x43");
  l.values[5] = -1;
  CHECK(s.useLabels(l).message() == "negative label id");
  s.clearLabels();
  CHECK(s.segmenterName() == "slic");
}

// Issue 17, item 3: fixes reapplied after a segmentation are part of the
// problem from the start, so they add no reheat: the run starts at T0 however
// many fixes there are (a live fix during a run does reheat, section 6).
TEST_CASE("session: fixes reapplied after a re-segmentation add no heat", "[session][fixes]") {
  for (int count : {0, 1, 6}) {
    INFO(count << " fixes");
    Session s = loaded();
    REQUIRE(s.segment().isOk());
    const double t0 = s.params().get("initial-temperature");
    CHECK(s.progress().temperature == Approx(t0));
    for (int k = 0; k < count; ++k)
      REQUIRE(s.fixAt(5 + 9 * k, 7 + 5 * k, k % 2 ? FixValue::White : FixValue::Black).isOk());
    REQUIRE(s.fixes().size() == size_t(count));
    runToEnd(s);
    // A segmenter change re-segments: the fixes come back and the run starts at T0.
    REQUIRE(s.setParam("slic-region-size", 12).isOk());
    REQUIRE(s.segment().isOk());
    CHECK(s.fixes().size() == size_t(count));
    CHECK(s.progress().steps == 0);
    CHECK(s.progress().temperature == Approx(t0));
    // A fix made while it runs reheats by the registry's amount, once.
    const double before = s.progress().temperature;
    REQUIRE(s.fixAt(40, 30, FixValue::White).isOk());
    CHECK(s.progress().temperature == Approx(before + s.params().get("reheat")));
  }
}

// Issue 17, item 4: with only C_col, every region of a picture of sRGB
// primaries and their mixes is black exactly when its mean L* < 50 (with the
// old clamped d, pure blue, red and magenta were as far from black as from
// white, and C_col left them to chance).
TEST_CASE("session: C_col alone thresholds primaries and their mixes at L* = 50",
          "[session][color]") {
  const int levels[5] = {0, 64, 128, 192, 255}, patch = 6, cols = 25, rows = 5;  // 125 colours
  const int w = cols * patch, h = rows * patch;
  std::vector<uint8_t> rgba(size_t(w) * h * 4);
  std::vector<int32_t> ids(size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int k = (y / patch) * cols + x / patch;  // colour k = (r, g, b) digits in base 5
      uint8_t* p = &rgba[(size_t(y) * w + x) * 4];
      p[0] = uint8_t(levels[k / 25]);
      p[1] = uint8_t(levels[(k / 5) % 5]);
      p[2] = uint8_t(levels[k % 5]);
      p[3] = 255;
      ids[size_t(y) * w + x] = k;
    }
  Session s;
  REQUIRE(s.setImage(rgba.data(), rgba.size(), w, h).isOk());
  REQUIRE(s.useLabels(test::intImage(w, h, ids)).isOk());
  REQUIRE(s.applyPreset("Colour only").isOk());
  REQUIRE(s.segment().isOk());
  REQUIRE(s.graph().numRegions == 125);
  runToEnd(s);
  int saturated = 0;
  for (int i = 0; i < s.graph().numRegions; ++i) {
    const Lab& c = s.graph().lab[size_t(i)];
    INFO("region " << i << " L* " << c.L << " a* " << c.a << " b* " << c.b);
    CHECK(s.best()[size_t(i)] == (c.L < 50 ? 1 : 0));
    saturated += labDistance(c, Lab{0, 0, 0}) > 100 && labDistance(c, Lab{100, 0, 0}) > 100;
  }
  CHECK(saturated >= 3);  // pure blue, magenta and their kin: the old ties are in the picture
}
