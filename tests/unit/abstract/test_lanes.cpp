// abstract/lanes.h: regions dealt into interleaved lanes, each with its own
// Ownership and early stop, merged by (size, id), give the one-lane result
// for every lane count; lanes grown elsewhere (the page's lane workers).
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "abstract/exact_support.h"
#include "wholetone/core/params.h"

using namespace wt;
using namespace wt::test;

// Lanes (growOwnedRegions): regions dealt into interleaved lanes, each with
// its own Ownership and early stop, merged by (size, id). The merged map must
// equal the one-lane map for every lane count, in every mode, with and without
// the budget (where capped regions tie on size and the lower id must win).
namespace {

std::vector<int32_t> ownedByLanes(const LabImage& lab, const std::vector<Seed>& seeds,
                                  GrowthParams gp, int lanes, OverlappingRegions* out = nullptr) {
  Ownership own(lab.width, lab.height);
  auto r = growOwnedRegions(lab, seeds, gp, lanes, own);
  REQUIRE(r.isOk());
  if (out) *out = r.take();
  return own.owner();
}

}  // namespace

TEST_CASE("lanes: every lane count gives the one-lane ownership", "[regiongrowth][exact][lanes]") {
  for (int kind = 0; kind < 4; ++kind) {
    INFO("synthetic kind " << kind);
    LabImage lab = toLab(synthetic(61, 47, kind));
    std::vector<Seed> seeds = seedsWithLattice(lab, 3, 11, 2, 13);
    for (int64_t budget : {int64_t(0), int64_t(150)}) {
      for (GrowthMode mode : {GrowthMode::Fast, GrowthMode::Full}) {
        GrowthParams gp;
        gp.k = kind == 3 ? 3.0 : 100.0;
        gp.budget = budget;
        gp.mode = mode;
        INFO("budget " << budget << " mode " << int(mode));
        OverlappingRegions one;
        const std::vector<int32_t> ref = ownedByLanes(lab, seeds, gp, 1, &one);
        for (int lanes : {2, 3, 7, 64}) {
          INFO("lanes " << lanes);
          OverlappingRegions many;
          CHECK(ownedByLanes(lab, seeds, gp, lanes, &many) == ref);
          CHECK(many.numRegions() == one.numRegions());
          // Regions that are not hidden have the same exact size and T.
          for (int r = 0; r < one.numRegions(); ++r)
            if (!one.hidden[size_t(r)] && !many.hidden[size_t(r)]) {
              CHECK(many.sizes[size_t(r)] == one.sizes[size_t(r)]);
              CHECK(many.baseline[size_t(r)] == one.baseline[size_t(r)]);
            }
          if (mode == GrowthMode::Full) CHECK(many.visited == one.visited);
        }
      }
    }
  }
}

TEST_CASE("lanes: the pipeline's pictures do not depend on growth-threads",
          "[regiongrowth][exact][lanes][photos]") {
  WT_REQUIRE_SHARED_DATA(dir);
  auto img = loadImageFile(dir + "/bsds_253027.jpg");
  REQUIRE(img.isOk());
  const ImageRGBA8 photo =
      wt::test::resized(img.value(), img.value().width / 4, img.value().height / 4);
  ParamSet one, three;
  REQUIRE(three.set("growth-threads", 3).isOk());
  for (AbstractStyle st : {AbstractStyle::Modal, AbstractStyle::Rdp, AbstractStyle::Fourier}) {
    INFO(abstractStyleName(st));
    auto a = abstractImage(photo, one, &st);
    auto b = abstractImage(photo, three, &st);
    REQUIRE(a.isOk());
    REQUIRE(b.isOk());
    CHECK(b.value().image.pixels == a.value().image.pixels);
    CHECK(b.value().flat.labels.labels == a.value().flat.labels.labels);
    REQUIRE(b.value().shapes.size() == a.value().shapes.size());
    for (size_t i = 0; i < a.value().shapes.size(); ++i) {
      CHECK(b.value().shapes[i].region == a.value().shapes[i].region);
      CHECK(b.value().shapes[i].area == a.value().shapes[i].area);
      CHECK(b.value().shapes[i].colour.r == a.value().shapes[i].colour.r);
      CHECK(b.value().shapes[i].colour.g == a.value().shapes[i].colour.g);
      CHECK(b.value().shapes[i].colour.b == a.value().shapes[i].colour.b);
      CHECK(b.value().shapes[i].contours.size() == a.value().shapes[i].contours.size());
    }
  }
  auto sa = segmentRegionGrowth(photo, one);
  auto sb = segmentRegionGrowth(photo, three);
  REQUIRE(sa.isOk());
  REQUIRE(sb.isOk());
  CHECK(sb.value().labels == sa.value().labels);
}

TEST_CASE("lanes: a lane count out of range is refused", "[regiongrowth][lanes][bad]") {
  LabImage lab = toLab(synthetic(20, 20, 1));
  std::vector<Seed> seeds = seedsOf(lab);
  Ownership own(lab.width, lab.height);
  for (int lanes : {0, -1, 65}) {
    auto r = growOwnedRegions(lab, seeds, GrowthParams{}, lanes, own);
    REQUIRE(!r.isOk());
    CHECK(r.status().message().find("growth-threads") != std::string::npos);
  }
  ParamSet p;
  CHECK(!p.set("growth-threads", 0).isOk());
  CHECK(!p.set("growth-threads", 65).isOk());
}

TEST_CASE("lanes: progress counts regions, on the calling thread, ending at the total",
          "[regiongrowth][lanes]") {
  LabImage lab = toLab(synthetic(61, 47, 3));
  std::vector<Seed> seeds = seedsWithLattice(lab, 1, 2, 1, 3);
  REQUIRE(seeds.size() > 300);
  const int total = int(seeds.size());
  for (int lanes : {1, 3}) {
    INFO("lanes " << lanes);
    std::vector<std::pair<int, int>> calls;
    const auto caller = std::this_thread::get_id();
    bool otherThread = false;
    Ownership own(lab.width, lab.height);
    GrowthParams gp;
    gp.k = 3;
    auto r = growOwnedRegions(lab, seeds, gp, lanes, own, nullptr, [&](int done, int all) {
      if (std::this_thread::get_id() != caller) otherThread = true;
      calls.emplace_back(done, all);
    });
    REQUIRE(r.isOk());
    CHECK(!otherThread);
    REQUIRE(calls.size() >= 2);
    CHECK(calls.size() <= 102);
    CHECK(calls.back() == std::make_pair(total, total));
    for (size_t i = 1; i < calls.size(); ++i) {
      CHECK(calls[i].first > calls[i - 1].first);
      CHECK(calls[i].second == total);
    }
    if (lanes == 1) CHECK(calls.size() >= 90);  // every 1 %
  }
}

TEST_CASE("lanes grown elsewhere: abstractImageFromLanes equals abstractImage",
          "[regiongrowth][exact][lanes][photos]") {
  WT_REQUIRE_SHARED_DATA(dir);
  auto img = loadImageFile(dir + "/bsds_42049.jpg");
  REQUIRE(img.isOk());
  const ImageRGBA8 photo =
      wt::test::resized(img.value(), img.value().width / 4, img.value().height / 4);
  ParamSet params;
  for (AbstractStyle st : {AbstractStyle::Modal, AbstractStyle::BlackWhite, AbstractStyle::Rdp,
                           AbstractStyle::Fourier}) {
    INFO(abstractStyleName(st));
    auto whole = abstractImage(photo, params, &st);
    REQUIRE(whole.isOk());
    for (int L : {1, 2, 5}) {
      INFO("lanes " << L);
      std::vector<GrownLane> lanes;
      for (int l = L - 1; l >= 0; --l) {  // any order
        auto g = growAbstractionLane(photo, params, l, L, nullptr, &st);
        REQUIRE(g.isOk());
        lanes.push_back(g.take());
      }
      auto a = abstractImageFromLanes(photo, params, &st, nullptr, lanes);
      REQUIRE(a.isOk());
      CHECK(a.value().image.pixels == whole.value().image.pixels);
      CHECK(a.value().flat.labels.labels == whole.value().flat.labels.labels);
      CHECK(a.value().regions.numRegions() == whole.value().regions.numRegions());
      REQUIRE(a.value().shapes.size() == whole.value().shapes.size());
      for (size_t i = 0; i < a.value().shapes.size(); ++i) {
        const RegionShape &x = a.value().shapes[i], &y = whole.value().shapes[i];
        CHECK(x.region == y.region);
        CHECK(x.area == y.area);
        REQUIRE(x.contours.size() == y.contours.size());
        for (size_t c = 0; c < x.contours.size(); ++c) {
          CHECK(x.contours[c].hole == y.contours[c].hole);
          REQUIRE(x.contours[c].points.size() == y.contours[c].points.size());
          for (size_t k = 0; k < x.contours[c].points.size(); ++k) {
            CHECK(x.contours[c].points[k].x == y.contours[c].points[k].x);
            CHECK(x.contours[c].points[k].y == y.contours[c].points[k].y);
          }
        }
      }
    }
  }
}

TEST_CASE("lanes grown elsewhere: lane sets that do not fit are refused",
          "[regiongrowth][lanes][bad]") {
  const ImageRGBA8 photo = synthetic(40, 30, 3);
  const ImageRGBA8 other = synthetic(30, 40, 3);
  ParamSet params;
  auto lanesOf = [&](const ImageRGBA8& im, int L) {
    std::vector<GrownLane> v;
    for (int l = 0; l < L; ++l) {
      auto g = growAbstractionLane(im, params, l, L);
      REQUIRE(g.isOk());
      v.push_back(g.take());
    }
    return v;
  };
  const AbstractStyle modal = AbstractStyle::Modal, rdp = AbstractStyle::Rdp;
  auto refused = [&](std::vector<GrownLane> v, const AbstractStyle& st, const char* what) {
    auto a = abstractImageFromLanes(photo, params, &st, nullptr, v);
    REQUIRE(!a.isOk());
    INFO(a.status().message());
    CHECK(a.status().message().find(what) != std::string::npos);
  };
  {
    auto v = lanesOf(photo, 3);
    v.pop_back();  // lane 2 missing: the others say 3 lanes
    refused(v, modal, "lanes 0..1 of 2");
  }
  {
    auto v = lanesOf(photo, 2);
    v[1] = v[0];  // lane 0 twice
    refused(v, modal, "each once");
  }
  refused(lanesOf(other, 2), modal, "grown from other seeds");  // another photo's lanes
  {
    auto v = lanesOf(photo, 2);
    v[1].owner.pop_back();  // a map of the wrong size
    v[1].ownerSize.pop_back();
    refused(v, modal, "pixels, expected");
  }
  {
    auto v = lanesOf(photo, 2);
    for (int32_t& id : v[0].owner)
      if (id >= 0) {
        id = 1;  // a region of lane 1
        break;
      }
    refused(v, modal, "not one of its regions");
  }
  refused(lanesOf(photo, 2), rdp, "rdp and fourier styles need lanes grown");
  {
    std::vector<GrownLane> none;
    refused(none, modal, "growth-threads");
  }
  CHECK(!growAbstractionLane(photo, params, 2, 2).isOk());
  CHECK(!growAbstractionLane(photo, params, -1, 2).isOk());
  CHECK(!growAbstractionLane(photo, params, 0, 65).isOk());
}
