// core/params.h: the registry validates names, ranges and types; presets.
#include <cmath>
#include <cstring>

#include "test_support.h"
#include "wholetone/core/json.h"
#include "wholetone/core/params.h"

using namespace wt;

TEST_CASE("parameter registry validates names, ranges and types", "[params]") {
  ParamSet p;
  CHECK(p.get("hs") == 7);
  CHECK(p.set("hs", 10).isOk());
  CHECK(p.getInt("hs") == 10);
  Status s = p.set("hs", -1);
  CHECK_FALSE(s.isOk());
  CHECK(s.message().find("hs") != std::string::npos);
  CHECK(s.message().find("[1, 100]") != std::string::npos);
  CHECK_FALSE(p.set("hs", 2.5).isOk());
  CHECK_FALSE(p.set("w-col", std::nan("")).isOk());
  CHECK_FALSE(p.set("w-col", INFINITY).isOk());
  CHECK_FALSE(p.set("nope", 1).isOk());
  CHECK_FALSE(p.setFromString("w-col", "abc").isOk());
  CHECK_FALSE(p.setFromString("w-col", "").isOk());
  CHECK_FALSE(p.setFromString("w-col", "1x").isOk());
  CHECK(p.setFromString("method", "slic").isOk());
  CHECK(p.getChoice("method") == "slic");
  CHECK_FALSE(p.setFromString("method", "kmeans").isOk());
  // Every default lies in its range and every enum default names a choice.
  for (const auto& spec : paramSpecs()) {
    CHECK(spec.def >= spec.min);
    CHECK(spec.def <= spec.max);
    if (spec.type == ParamType::Enum) CHECK(size_t(spec.def) < enumChoices(spec).size());
    CHECK(std::strlen(spec.label) > 0);
    CHECK(std::strlen(spec.help) > 0);
  }
  auto json = parseJson(paramSpecsJson());
  REQUIRE(json.isOk());
  CHECK(json.value().find("params")->array.size() == paramSpecs().size());
}

TEST_CASE("presets set their weights and reset the rest", "[params]") {
  ParamSet p;
  REQUIRE(p.set("w-area", 3).isOk());
  REQUIRE(applyPreset("Colour only", p).isOk());
  CHECK(p.get("w-col") == 1);
  CHECK(p.get("w-alike") == 0);
  CHECK(p.get("w-area") == 0);
  REQUIRE(applyPreset("Colour, boundary, 86% black", p).isOk());
  CHECK(p.get("target-area") == Approx(0.86));
  CHECK_FALSE(applyPreset("No such preset", p).isOk());
  for (const auto& preset : presets()) {
    ParamSet q;
    CHECK(applyPreset(preset.name, q).isOk());
  }
}
