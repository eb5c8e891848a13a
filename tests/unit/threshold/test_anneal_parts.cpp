// test_anneal_parts.cpp - the annealer's parts on their own: the schedule
// and the area multiplier (schedule.h; Xu & Kaplan 2008, section 6), the
// moves (moves.h; section 4 and ours), the polish's stages and passes
// (polish.h; ours). test_anneal.cpp tests them together through the
// Annealer.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "threshold/graph_fixtures.h"
#include "wholetone/threshold/anneal.h"

using namespace wt;

namespace {

// The annealer's state for driving Moves and Polish directly.
struct Parts {
  RegionGraph g;
  Energy e;
  std::vector<int8_t> fixed;
  Pcg32 rng{7};
  Moves moves;
  Polish polish;

  Parts(RegionGraph graph, const EnergyParams& p) : g(std::move(graph)) {
    REQUIRE(e.init(g, p).isOk());
    fixed.assign(size_t(g.numRegions), -1);
    moves.init(g, e, fixed.data(), rng);
    polish.init(g, e, fixed.data(), moves);
    Assignment b(size_t(g.numRegions));
    for (auto& x : b) x = uint8_t(rng.coin() ? 1 : 0);
    REQUIRE(e.setAssignment(b).isOk());
  }
};

}  // namespace

TEST_CASE("schedule: the paper's cooling, survival count and stop", "[anneal][schedule]") {
  AnnealOptions o;
  o.algorithm = AnnealAlgorithm::Paper;
  o.patience = 3;
  AnnealSchedule s;
  s.start(o, 10, 0);
  CHECK(s.temperature() == 100);
  CHECK(s.cooling() == 0.99);
  CHECK(s.patience() == 3);
  // A sweep visits every vertex once.
  int visits = 0;
  do {
    CHECK(s.vertex() == visits);
    ++visits;
  } while (!s.advance());
  CHECK(visits == 10);
  CHECK(s.vertex() == 0);
  // The paper's rule ignores uphill moves: the best survives three changes.
  for (int i = 0; i < 10; ++i) s.countUphill();
  CHECK_FALSE(s.afterSweep(10));
  CHECK(s.temperature() == Approx(99));
  CHECK_FALSE(s.afterSweep(20));
  s.bestChanged();
  CHECK(s.sinceBest() == 0);
  CHECK_FALSE(s.afterSweep(30));
  CHECK_FALSE(s.afterSweep(40));
  CHECK(s.afterSweep(50));
  CHECK(s.sinceBest() == 3);
  CHECK(s.temperature() == Approx(100 * std::pow(0.99, 5)).epsilon(1e-12));
  // Section 6: a live change raises T and restarts the count.
  const double t = s.temperature();
  s.reheat(5, 60, true);
  CHECK(s.temperature() == t + 5);
  CHECK(s.sinceBest() == 0);
}

TEST_CASE("schedule: the default algorithm's uphill rule and work bound", "[anneal][schedule]") {
  AnnealOptions o;
  o.patience = 2;
  o.maxVisits = 0;
  AnnealSchedule s;
  s.start(o, 100, 0);
  // More than 5% of a sweep's visits uphill: hot, the count restarts.
  for (int i = 0; i < 6; ++i) s.countUphill();
  CHECK_FALSE(s.afterSweep(100));
  CHECK(s.sinceBest() == 0);
  for (int i = 0; i < 5; ++i) s.countUphill();  // exactly 5%: cold
  CHECK_FALSE(s.afterSweep(200));
  CHECK(s.sinceBest() == 1);
  CHECK(s.afterSweep(300));  // the uphill count is per sweep
  // The bound: unaffected below it, compressed above it, annealing ends
  // after its share, the polish after all of it - counted from start().
  o.maxVisits = 4000;
  o.patience = 200;
  s.start(o, 1, 1000);
  CHECK(s.cooling() == 0.99);  // 1 x 1,117 sweeps <= 3,000
  s.start(o, 100, 1000);
  const double f = 3000.0 / (100 * nominalSweeps(o));
  CHECK(s.cooling() == Approx(std::pow(0.99, 1 / f)).epsilon(1e-12));
  CHECK(s.patience() == int(200 * f + 0.5));
  CHECK_FALSE(s.afterSweep(3999));
  CHECK(s.afterSweep(4000));
  CHECK_FALSE(s.polishBudgetSpent(4999));
  CHECK(s.polishBudgetSpent(5000));
  s.reheat(5, 5000, false);  // a fresh bound
  CHECK_FALSE(s.polishBudgetSpent(5000));
  CHECK(s.polishBudgetSpent(9000));
  // Live options replan the run; T and the count stay.
  const double t = s.temperature();
  o.maxVisits = 0;
  o.cooling = 0.9;
  s.plan(o);
  CHECK(s.cooling() == 0.9);
  CHECK(s.temperature() == t);
  CHECK_FALSE(s.polishBudgetSpent(1 << 30));
}

TEST_CASE("schedule: the temperature unit", "[anneal][schedule]") {
  RegionGraph g = test::randomGraph(30, 20, 20, 3);
  Energy e;
  REQUIRE(e.init(g, EnergyParams()).isOk());
  CHECK(temperatureScale(TemperatureUnit::Typical, e) == e.typicalDelta() / 100);
  CHECK(temperatureScale(TemperatureUnit::Regions, e) == 1.0 / g.numRegions);
  CHECK(temperatureScale(TemperatureUnit::Energy, e) == 1.0);
}

TEST_CASE("area multiplier: three strategies, dual ascent, exact polish", "[anneal][schedule]") {
  RegionGraph g = test::randomGraph(30, 20, 20, 4);
  EnergyParams p;
  p.weights = {1, 1, 1, 1, 0};
  p.targetArea = 0.8;
  Energy e;
  REQUIRE(e.init(g, p).isOk());
  REQUIRE(e.setAssignment(Assignment(size_t(g.numRegions), 1)).isOk());  // all black: S > T
  const int i = 0;
  const double exact = e.decisionAreaDelta(i);
  AreaMultiplier m;
  // Strategy 0: linearised until T < 30.
  m.start(0);
  m.update(e, true, 100);
  CHECK(m.linear());
  CHECK(m.slope() == 0);
  m.afterSweep(e, 50);
  CHECK(m.slope() == Approx(0.4));  // too much black (S = 1): the slope rises by 2 x 0.2
  CHECK(e.decisionAreaDelta(i) != exact);
  m.afterSweep(e, 50);
  CHECK(m.slope() == Approx(0.8));
  m.afterSweep(e, 50);
  CHECK(m.slope() == 1);  // clamped
  m.afterSweep(e, 29);
  CHECK_FALSE(m.linear());
  CHECK(e.decisionAreaDelta(i) == exact);
  // Strategy 1: exact throughout; strategy 2: linearised at any T.
  m.start(1);
  m.update(e, true, 100);
  CHECK_FALSE(m.linear());
  m.start(5);
  m.update(e, true, 1);
  CHECK(m.linear());
  m.afterSweep(e, 1);
  const double slope = m.slope();
  // The polish is exact; a reheat resumes with the multiplier.
  m.stop(e);
  CHECK_FALSE(m.linear());
  CHECK(e.decisionAreaDelta(i) == exact);
  m.update(e, true, 6);
  CHECK(m.linear());
  CHECK(m.slope() == slope);
  // Not annealing (paper algorithm, polish) or no C_area: exact.
  m.update(e, false, 100);
  CHECK_FALSE(m.linear());
  CHECK(m.slope() == 0);
  REQUIRE(e.setWeights({1, 0, 1, 1, 0}).isOk());
  m.update(e, true, 100);
  CHECK_FALSE(m.linear());
}

TEST_CASE("moves: subgraphs, balls, and moves that leave the assignment", "[anneal][moves]") {
  EnergyParams p;
  p.weights = {1, 0.7, 1, 1, 0.5};
  p.targetArea = 0.3;
  Parts s(test::randomFeatureGraph(48, 36, 60, 3, 21), p);
  const int n = s.g.numRegions;
  s.fixed[3] = int8_t(s.e.assignment()[3]);
  // Grown subgraphs: connected, free, distinct, at most k.
  for (int v = 0; v < n; ++v) {
    if (s.fixed[size_t(v)] >= 0) continue;
    const int m = s.moves.growSubgraph(v, 5);
    REQUIRE(m >= 1);
    REQUIRE(m <= 5);
    CHECK(s.moves.member(0) == v);
    for (int q = 1; q < m; ++q) {
      const int r = s.moves.member(q);
      CHECK(s.fixed[size_t(r)] < 0);
      bool adjacent = false;
      for (int q2 = 0; q2 < q && !adjacent; ++q2) {
        CHECK(s.moves.member(q2) != r);
        for (int k = s.g.adjOffset[size_t(r)]; k < s.g.adjOffset[size_t(r) + 1]; ++k)
          adjacent = adjacent || s.g.adjNeighbour[size_t(k)] == s.moves.member(q2);
      }
      CHECK(adjacent);
    }
  }
  // Balls: breadth-first from v, free, distinct, at most the limit.
  const int size = s.moves.growBall(0, 12);
  CHECK(size <= 12);
  CHECK(s.moves.ball()[0] == 0);
  std::vector<int> seen(size_t(n), 0);
  for (int q = 0; q < size; ++q) {
    CHECK(s.fixed[size_t(s.moves.ball()[q])] < 0);
    CHECK(seen[size_t(s.moves.ball()[q])]++ == 0);
  }
  // The enumeration is exact, with C_area and C_group.
  double worst = 0;
  for (int v = 0; v < n; v += 2)
    if (s.fixed[size_t(v)] < 0) worst = std::max(worst, s.moves.checkEnumeration(v, 6));
  CHECK(worst < 1e-12);
  // Searching leaves the assignment and the energy as they were; the moves
  // found are improvements of the exact energy.
  s.moves.beginComponentScan();
  int found = 0;
  for (int v = 0; v < n; ++v) {
    const Assignment before = s.e.assignment();
    const double e0 = s.e.value();
    SubgraphMove move;
    int partner = 0;
    int64_t cost = 0;
    const bool sub = s.moves.improveSubgraph(v, 4, move);
    const int comp = s.moves.improveComponent(v, cost);
    CHECK(cost >= 1);
    const bool swap = s.moves.improveSwap(v, partner);
    const int ball = s.moves.improveBall(v, cost);
    s.moves.improveComplement();
    REQUIRE(s.e.assignment() == before);
    REQUIRE(s.e.value() == e0);
    if (swap) {
      Assignment after = before;
      after[size_t(v)] ^= 1;
      after[size_t(partner)] ^= 1;
      CHECK(s.e.fromScratch(after).total < e0);
      CHECK(s.fixed[size_t(partner)] < 0);
    }
    if (ball > 0) {
      Assignment after = before;
      for (int q = 0; q < ball; ++q) after[size_t(s.moves.ball()[q])] ^= 1;
      CHECK(s.e.fromScratch(after).total < e0);
    }
    if (comp > 0) {
      Assignment after = before;
      for (int q = 0; q < comp; ++q) {
        CHECK(before[size_t(s.moves.found()[q])] == before[size_t(v)]);
        after[size_t(s.moves.found()[q])] ^= 1;
      }
      CHECK(s.e.fromScratch(after).total < e0);
    }
    // Make the subgraph move (as the annealer does) and go on from there.
    if (sub) {
      CHECK(move.delta < 0);
      for (int q = 0; q < move.size; ++q)
        if (move.code & (1u << q)) s.e.flip(s.moves.member(q));
      CHECK(s.e.value() == Approx(e0 + move.delta).margin(1e-12));
      ++found;
    }
  }
  CHECK(found > 0);
  SubgraphMove none;
  CHECK_FALSE(s.moves.improveSubgraph(3, 4, none));  // region 3 is fixed
}

TEST_CASE("moves: the Metropolis visit accepts downhill always, uphill only when hot",
          "[anneal][moves]") {
  Parts s(test::randomGraph(40, 30, 40, 22), EnergyParams());
  int downhill = 0, cold = 0, hot = 0;
  for (int v = 0; v < s.g.numRegions; ++v) {
    SubgraphMove move;
    if (s.moves.sweepVisit(v, 4, 0, 0, 1, move)) {
      CHECK(move.delta <= 0);
      ++downhill;
    }
    if (s.moves.sweepVisit(v, 4, 1, 0, 1, move) && move.delta > 0) ++cold;
    if (s.moves.sweepVisit(v, 4, 1, 1e9, 1, move) && move.delta > 0) ++hot;
  }
  CHECK(downhill > 0);  // a random assignment has downhill moves
  CHECK(cold == 0);     // T = 0: never uphill
  CHECK(hot > 0);       // T huge: random proposals pass
}

TEST_CASE("polish: stages and passes in order, kicks, then finished", "[anneal][polish]") {
  for (bool area : {false, true}) {
    EnergyParams p;
    p.weights = {1, area ? 1.0 : 0.0, 1, 1, 0};
    Parts s(test::randomGraph(48, 36, 40, 23), p);
    const int n = s.g.numRegions;
    const Assignment runBest = s.e.assignment();
    s.polish.begin(runBest);
    // Nothing ever improves: every pass is one full round, every kick one
    // local round.
    std::vector<PolishPass> passes{s.polish.pass()};
    std::vector<PolishStage> stages;
    int kicks = 0, fullVisits = 0;
    PolishEvent ev = PolishEvent::None;
    for (int guard = 0; guard < 1000000 && ev != PolishEvent::Finished; ++guard) {
      if (s.polish.pass() == PolishPass::Exact && !s.polish.localRound()) {
        if (stages.empty() || stages.back() != s.polish.stage()) stages.push_back(s.polish.stage());
        ++fullVisits;
      }
      if (s.polish.roundEmpty()) {
        ev = s.polish.endRound(runBest);
      } else {
        const int v = s.polish.vertex();
        REQUIRE(v >= 0);
        REQUIRE(v < n);
        ev = s.polish.advance(false, runBest);
      }
      if (ev == PolishEvent::Kicked) {
        ++kicks;
        CHECK(s.polish.pass() == PolishPass::Kick);
        CHECK(s.polish.localRound());
        CHECK(s.e.assignment() != runBest);
      }
      if (s.polish.pass() != passes.back()) passes.push_back(s.polish.pass());
    }
    REQUIRE(ev == PolishEvent::Finished);
    // The Exact pass's full round: every vertex in each stage.
    if (area) {
      CHECK(stages == std::vector<PolishStage>{PolishStage::Subgraphs, PolishStage::Components,
                                               PolishStage::Swaps});
      CHECK(fullVisits == 3 * n);
      std::vector<PolishPass> expected{PolishPass::Exact};
      for (int l = 0; l < 9; ++l) {
        expected.push_back(PolishPass::Quench);
        expected.push_back(PolishPass::Repair);
      }
      expected.push_back(PolishPass::Kick);
      CHECK(passes == expected);
    } else {
      CHECK(stages == std::vector<PolishStage>{PolishStage::Subgraphs, PolishStage::Components});
      CHECK(fullVisits == 2 * n);
      CHECK(passes == std::vector<PolishPass>{PolishPass::Exact, PolishPass::Kick});
    }
    CHECK(kicks > 0);
    CHECK(kicks <= 3 * (Polish::kMaxClusters + Polish::kBallSeeds));
    // A new begin() starts over from the run's best.
    s.polish.begin(runBest);
    CHECK(s.polish.pass() == PolishPass::Exact);
    CHECK(s.polish.stage() == PolishStage::Subgraphs);
    CHECK_FALSE(s.polish.localRound());
    CHECK(s.e.assignment() == runBest);
  }
}

TEST_CASE("polish: local rounds visit what changed and its free neighbours", "[anneal][polish]") {
  Parts s(test::randomGraph(48, 36, 40, 24), EnergyParams());
  const Assignment runBest = s.e.assignment();
  const int r = 5;
  s.fixed[size_t(s.g.adjNeighbour[size_t(s.g.adjOffset[size_t(r)])])] = 0;  // one fixed neighbour
  s.polish.begin(runBest);
  // A full round (Subgraphs, Components) in which region r flips.
  s.e.flip(r);
  s.polish.noteFlip(r);
  s.polish.noteFlip(r);  // each region once
  for (int i = 0; i < 2 * s.g.numRegions - 1; ++i) s.polish.advance(i == 0, runBest);
  CHECK_FALSE(s.polish.localRound());
  CHECK(s.polish.advance(false, runBest) == PolishEvent::None);
  REQUIRE(s.polish.localRound());
  std::vector<int> visited;
  while (s.polish.localRound() && s.polish.stage() == PolishStage::Subgraphs) {
    visited.push_back(s.polish.vertex());
    s.polish.advance(false, runBest);
  }
  std::vector<int> expected{r};
  for (int k = s.g.adjOffset[size_t(r)]; k < s.g.adjOffset[size_t(r) + 1]; ++k)
    if (s.fixed[size_t(s.g.adjNeighbour[size_t(k)])] < 0)
      expected.push_back(s.g.adjNeighbour[size_t(k)]);
  CHECK(visited == expected);
}

TEST_CASE("annealer: a copy continues on its own, annealing or polishing", "[anneal]") {
  RegionGraph g = test::randomGraph(60, 40, 90, 25);
  EnergyParams p;
  p.weights = {1, 1, 1, 1, 0};
  p.targetArea = 0.3;
  AnnealOptions o;
  o.restarts = 1;
  Annealer whole;
  REQUIRE(whole.init(g, p, o).isOk());
  const Progress end = whole.run();
  for (AnnealPhase at : {AnnealPhase::Anneal, AnnealPhase::Polish}) {
    Annealer a;
    REQUIRE(a.init(g, p, o).isOk());
    Progress pr = a.step(g.numRegions * 30);
    while (pr.phase != at) pr = a.step(97);
    Annealer b = a;
    Annealer c;
    c = a;
    const Progress pb = b.run();
    CHECK(a.progress().visits == pr.visits);  // running the copy left the original alone
    CHECK(pb.visits == end.visits);
    CHECK(b.best() == whole.best());
    CHECK(a.run().visits == end.visits);
    CHECK(a.best() == whole.best());
    CHECK(c.run().visits == end.visits);
    CHECK(c.best() == whole.best());
  }
}
