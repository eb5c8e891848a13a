// test_energy.cpp - the energy terms of Xu & Kaplan 2008 section 3: incremental
// deltas against from-scratch differences (property tests), the check mode
// after 10^5 flips, weight validation and the C_col threshold property.
#include <catch2/catch.hpp>
#include <cmath>

#include "threshold/graph_fixtures.h"
#include "wholetone/core/color.h"
#include "wholetone/core/detmath.h"
#include "wholetone/threshold/energy.h"

using namespace wt;

namespace {

Assignment randomAssignment(size_t n, Pcg32& rng) {
  Assignment b(n);
  for (auto& v : b) v = uint8_t(rng.coin());
  return b;
}

EnergyParams randomParams(Pcg32& rng) {
  EnergyParams p;
  p.weights.col = rng.uniform() * 2;
  p.weights.area = rng.uniform() < 0.3 ? 0 : rng.uniform() * 2;
  p.weights.alike = rng.uniform() * 2;
  p.weights.opp = rng.uniform() * 2;
  p.weights.group = rng.uniform() < 0.3 ? 0 : rng.uniform() * 2;
  p.weights.col += 0.01;
  p.targetArea = rng.uniform();
  p.exponent = 0.05 + 0.95 * rng.uniform();
  p.p = 1 + 4 * rng.uniform();
  return p;
}

// Independent reference implementation of the paper's formulas.
EnergyBreakdown reference(const RegionGraph& g, const EnergyParams& p, const Assignment& b) {
  EnergyBreakdown e;
  const double wh = double(g.totalArea());
  int64_t black = 0;
  for (int i = 0; i < g.numRegions; ++i) {
    Lab target = b[size_t(i)] ? Lab{0, 0, 0} : Lab{100, 0, 0};
    e.col += double(g.area[size_t(i)]) * colourDistance(g.lab[size_t(i)], target) / wh;
    if (b[size_t(i)]) black += g.area[size_t(i)];
  }
  e.area = std::fabs(double(black) / wh - p.targetArea);
  double sumLp = 0, sumL = 0;
  for (const auto& ed : g.edges) {
    double pij = ed.crossesFeature ? p.p : 1.0;
    double de = ed.d > 0 ? std::pow(ed.d, p.exponent) : 0.0;
    sumLp += double(ed.length) * pij;
    sumL += double(ed.length);
    if (b[size_t(ed.a)] == b[size_t(ed.b)])
      e.alike += double(ed.length) * de * pij;
    else
      e.opp += double(ed.length) * (1 - de);
  }
  if (sumLp > 0) e.alike /= sumLp;
  if (sumL > 0) e.opp /= sumL;
  if (g.numFeatures > 0) {
    std::vector<double> u(size_t(g.numFeatures), 0), v(size_t(g.numFeatures), 0);
    for (int i = 0; i < g.numRegions; ++i)
      (b[size_t(i)] ? u : v)[size_t(g.feature[size_t(i)])] += 1;
    for (int k = 0; k < g.numFeatures; ++k)
      e.group += 1 - std::fabs(u[size_t(k)] - v[size_t(k)]) / (u[size_t(k)] + v[size_t(k)]);
    e.group /= g.numFeatures;
  }
  const Weights& w = p.weights;
  e.total =
      (w.col * e.col + w.area * e.area + w.alike * e.alike + w.opp * e.opp + w.group * e.group) /
      (w.col + w.area + w.alike + w.opp + w.group);
  return e;
}

}  // namespace

TEST_CASE("energy: from-scratch terms match an independent implementation", "[energy]") {
  Pcg32 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    RegionGraph g = trial % 2 ? test::randomFeatureGraph(20, 16, 12, 3, 100 + trial)
                              : test::randomGraph(20, 16, 14, 100 + trial);
    EnergyParams p = randomParams(rng);
    Energy e;
    REQUIRE(e.init(g, p).isOk());
    Assignment b = randomAssignment(size_t(g.numRegions), rng);
    REQUIRE(e.setAssignment(b).isOk());
    EnergyBreakdown ref = reference(g, p, b), got = e.breakdown();
    CHECK(got.col == Approx(ref.col).margin(1e-9));
    CHECK(got.area == Approx(ref.area).margin(1e-12));
    CHECK(got.alike == Approx(ref.alike).margin(1e-9));
    CHECK(got.opp == Approx(ref.opp).margin(1e-9));
    CHECK(got.group == Approx(ref.group).margin(1e-12));
    CHECK(got.total == Approx(ref.total).margin(1e-9));
    for (double v : {got.col, got.area, got.alike, got.opp, got.group, got.total}) {
      CHECK(v >= -1e-12);
      CHECK(v <= 1 + 1e-12);
    }
  }
}

TEST_CASE("energy: every term's delta equals the from-scratch difference", "[energy]") {
  Pcg32 rng(7);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    RegionGraph g = trial % 3 == 0
                        ? test::randomGraph(18, 14, 2 + trial % 20, 500 + trial)
                        : test::randomFeatureGraph(22, 15, 16, 2 + trial % 4, 500 + trial);
    EnergyParams p = randomParams(rng);
    ColourTerm col;
    AreaTerm area;
    AlikeTerm alike;
    OppTerm opp;
    GroupTerm group;
    col.init(g);
    area.init(g, p.targetArea);
    alike.init(g, p.exponent, p.p);
    opp.init(g, p.exponent);
    group.init(g);
    Energy e;
    REQUIRE(e.init(g, p).isOk());
    for (int rep = 0; rep < 5; ++rep) {
      Assignment b = randomAssignment(size_t(g.numRegions), rng);
      area.reset(g, b);
      group.reset(g, b);
      REQUIRE(e.setAssignment(b).isOk());
      for (int i = 0; i < g.numRegions; ++i) {
        Assignment f = b;
        f[size_t(i)] ^= 1;
        CHECK(col.delta(b, i) == Approx(col.total(g, f) - col.total(g, b)).margin(1e-12));
        CHECK(area.delta(g, b, i) == Approx(area.total(g, f) - area.total(g, b)).margin(1e-12));
        CHECK(alike.delta(g, b, i) == Approx(alike.total(g, f) - alike.total(g, b)).margin(1e-12));
        CHECK(opp.delta(g, b, i) == Approx(opp.total(g, f) - opp.total(g, b)).margin(1e-12));
        CHECK(group.delta(g, b, i) == Approx(group.total(g, f) - group.total(g, b)).margin(1e-12));
        CHECK(e.delta(i) == Approx(e.fromScratch(f).total - e.fromScratch(b).total).margin(1e-12));
        ++checked;
      }
    }
  }
  CHECK(checked > 1000);
}

TEST_CASE("energy: check mode after 10^5 random flips", "[energy]") {
  RegionGraph g = test::randomFeatureGraph(40, 30, 60, 5, 4242);
  Pcg32 rng(99);
  EnergyParams p;
  p.weights = {1, 0.7, 1.3, 0.9, 0.5};
  p.targetArea = 0.35;
  Energy e;
  REQUIRE(e.init(g, p).isOk());
  REQUIRE(e.setAssignment(randomAssignment(size_t(g.numRegions), rng)).isOk());
  double running = e.value();
  for (int t = 0; t < 100000; ++t) {
    int i = int(rng.below(uint32_t(g.numRegions)));
    double d = e.delta(i);
    if (t % 3 == 0) {
      // probe flips in pairs return to the same state
      e.probeFlip(i);
      e.probeFlip(i);
    }
    e.flip(i);
    running += d;
  }
  EnergyBreakdown fresh = e.fromScratch(e.assignment());
  EnergyBreakdown kept = e.breakdown();
  CHECK(e.drift() < 1e-10);
  CHECK(std::fabs(running - fresh.total) < 1e-9);
  CHECK(kept.col == Approx(fresh.col).margin(1e-10));
  CHECK(kept.area == Approx(fresh.area).margin(1e-12));
  CHECK(kept.alike == Approx(fresh.alike).margin(1e-10));
  CHECK(kept.opp == Approx(fresh.opp).margin(1e-10));
  CHECK(kept.group == Approx(fresh.group).margin(1e-10));
}

TEST_CASE("energy: weights and parameters are validated", "[energy]") {
  CHECK(validateWeights({1, 0, 0, 0, 0}).isOk());
  auto bad = validateWeights({1, -0.5, 0, 0, 0});
  CHECK_FALSE(bad.isOk());
  CHECK(bad.message().find("w-area") != std::string::npos);
  CHECK(bad.message().find("negative") != std::string::npos);
  auto nan = validateWeights({1, 0, std::nan(""), 0, 0});
  CHECK_FALSE(nan.isOk());
  CHECK(nan.message().find("w-alike must be finite") != std::string::npos);
  CHECK_FALSE(validateWeights({1, 0, 0, INFINITY, 0}).isOk());
  auto zero = validateWeights({0, 0, 0, 0, 0});
  CHECK_FALSE(zero.isOk());
  CHECK(zero.message().find("all weights") != std::string::npos);
  EnergyParams p;
  p.targetArea = 1.5;
  CHECK_FALSE(validateEnergyParams(p).isOk());
  p.targetArea = 0.5;
  p.p = 0.5;
  CHECK_FALSE(validateEnergyParams(p).isOk());
  RegionGraph g = test::randomGraph(10, 10, 5, 1);
  Energy e;
  p.p = 2;
  REQUIRE(e.init(g, p).isOk());
  CHECK_FALSE(e.setWeights({0, 0, 0, 0, 0}).isOk());
  CHECK_FALSE(e.setAssignment(Assignment(size_t(g.numRegions) + 1, 0)).isOk());
  CHECK_FALSE(e.setAssignment(Assignment(size_t(g.numRegions), 2)).isOk());
  // From the registry.
  ParamSet ps;
  REQUIRE(ps.set("w-col", 0).isOk());
  REQUIRE(ps.set("w-alike", 0).isOk());
  REQUIRE(ps.set("w-opp", 0).isOk());
  auto r = energyParamsFrom(ps);
  CHECK_FALSE(r.isOk());
  REQUIRE(ps.set("w-area", 2).isOk());
  REQUIRE(ps.set("target-area", 0.3).isOk());
  auto r2 = energyParamsFrom(ps);
  REQUIRE(r2.isOk());
  CHECK(r2.value().weights.area == 2);
  CHECK(r2.value().targetArea == 0.3);
}

TEST_CASE("energy: C_col alone is optimised by thresholding L* at 50", "[energy]") {
  // Greys: d(c, black) < d(c, white) exactly when L* < 50.
  for (int v = 0; v < 256; ++v) {
    Lab c = rgb8ToLab(Rgb8{uint8_t(v), uint8_t(v), uint8_t(v)});
    double db = colourDistance(c, Lab{0, 0, 0}), dw = colourDistance(c, Lab{100, 0, 0});
    if (c.L < 49.999) CHECK(db < dw);
    if (c.L > 50.001) CHECK(db > dw);
  }
  RegionGraph g = test::randomGraph(30, 20, 25, 3, true);
  EnergyParams p;
  p.weights = {1, 0, 0, 0, 0};
  Energy e;
  REQUIRE(e.init(g, p).isOk());
  Assignment b(size_t(g.numRegions));
  for (int i = 0; i < g.numRegions; ++i) b[size_t(i)] = g.lab[size_t(i)].L < 50 ? 1 : 0;
  REQUIRE(e.setAssignment(b).isOk());
  for (int i = 0; i < g.numRegions; ++i) CHECK(e.delta(i) >= -1e-15);  // a local (= global) minimum
}

TEST_CASE("energy: running single-flip deltas equal from-scratch after random flips", "[energy]") {
  // A feature graph and a graph with two adjacent hubs (degree > 24).
  RegionGraph graphs[2] = {test::randomFeatureGraph(40, 30, 60, 5, 4243),
                           test::hubGraph(48, 40, 5)};
  for (const RegionGraph& g : graphs) {
    REQUIRE(g.numRegions > 20);
    Pcg32 rng(123);
    EnergyParams p;
    p.weights = {1, 0.7, 1.3, 0.9, 0.5};
    Energy e;
    REQUIRE(e.init(g, p).isOk());
    REQUIRE(e.setAssignment(randomAssignment(size_t(g.numRegions), rng)).isOk());
    CHECK(e.localDrift() == 0);
    double worst = 0;
    for (int t = 0; t < 100000; ++t) {
      int i = int(rng.below(uint32_t(g.numRegions)));
      if (t % 3 == 0) {  // probe flips in pairs leave the running values valid
        e.probeFlip(i);
        e.probeFlip(i);
      }
      // localDelta + the C_area and C_group parts = delta.
      if (t % 1000 == 0) {
        CHECK(e.localDelta(i) + e.areaDelta(i) + e.groupDelta(i) ==
              Approx(e.delta(i)).margin(1e-12));
        worst = std::max(worst, e.localDrift());
      }
      e.flip(i);
      if (t == 50000) REQUIRE(e.setWeights({0.5, 1, 2, 0.3, 1}).isOk());  // rebuilt
    }
    worst = std::max(worst, e.localDrift());
    CHECK(worst < 1e-12);
    e.refreshLocal();
    CHECK(e.localDrift() == 0);
  }
}
