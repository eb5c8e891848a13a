// Region growth (GI 2020): the fast growth kernel and the early stop of
// hidden regions give exactly the straightforward implementation's result
// (GrowthMode::Reference, kept as the check, like a brute-force mode):
//  - GrowthMode::Full: every region's member list (in pop order), size,
//    baseline T and touched count byte-identical to the reference;
//  - GrowthMode::Fast with hideAgainst: the ownership map and the flattened
//    labels byte-identical; every hidden region owns no pixel in the
//    reference result, and its reported size is a lower bound;
//  - the same with the opt-in growth budget, and through the whole pipeline
//    (abstractImage, segmentRegionGrowth).
// On synthetic images (flat areas with many exactly equal costs, steps, noise,
// gradients) and small real photos (../shared/data, box-downscaled to 1/4).
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "seg_eval_support.h"
#include "test_support.h"
#include "wholetone/params.h"
#include "wholetone/region_growth.h"

using namespace wt;

namespace {

ImageRGBA8 synthetic(int w, int h, int kind) {
  ImageRGBA8 img;
  img.width = w;
  img.height = h;
  img.pixels.assign(img.size() * 4, 255);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint32_t v = uint32_t(x) * 73856093u ^ uint32_t(y) * 19349663u;
      v ^= v >> 13;
      v *= 0x5bd1e995u;
      v ^= v >> 15;
      int r = 0, g = 0, b = 0;
      switch (kind) {
        case 0:  // flat squares on a flat background: ties everywhere, T = 0
          r = ((x / 9 + y / 7) % 3) * 90;
          g = 60;
          b = (x > w / 2) ? 200 : 40;
          break;
        case 1:  // noisy step
          r = (x < w / 3 ? 80 : 170) + int(v % 17) - 8;
          g = r;
          b = 100 + int(v % 5);
          break;
        case 2:  // gradient with sparse speckles
          r = x * 255 / w;
          g = y * 255 / h;
          b = (v % 29 == 0) ? 255 : 128;
          break;
        default:  // coarse noise blobs
          r = int((uint32_t(x / 3) * 2654435761u ^ uint32_t(y / 3) * 40503u) % 256u);
          g = (r * 3) % 256;
          b = int(v % 64);
          break;
      }
      uint8_t* p = &img.pixels[(size_t(y) * w + x) * 4];
      p[0] = uint8_t(std::min(255, std::max(0, r)));
      p[1] = uint8_t(std::min(255, std::max(0, g)));
      p[2] = uint8_t(std::min(255, std::max(0, b)));
    }
  return img;
}

struct Grown {
  OverlappingRegions regions;
  RegionCollector members;
  std::vector<int32_t> owner;
};

Grown grow(const LabImage& lab, const std::vector<Seed>& seeds, GrowthParams gp, GrowthMode mode,
           bool hide) {
  gp.mode = mode;
  Grown g;
  Ownership own(lab.width, lab.height);
  SinkList sinks({&own, &g.members});
  auto r = growRegions(lab, seeds, gp, &sinks, hide ? &own : nullptr);
  REQUIRE(r.isOk());
  g.regions = r.take();
  g.owner = own.owner();
  return g;
}

// Checks every equivalence on one image and set of seeds; returns the number
// of hidden regions (to show the early stop is exercised).
int checkEquivalent(const LabImage& lab, const std::vector<Seed>& seeds, const GrowthParams& gp) {
  const int W = lab.width, H = lab.height;
  Grown ref = grow(lab, seeds, gp, GrowthMode::Reference, false);
  Grown full = grow(lab, seeds, gp, GrowthMode::Full, true);  // hideAgainst ignored
  Grown fast = grow(lab, seeds, gp, GrowthMode::Fast, true);
  // Full: byte-identical regions.
  CHECK(full.regions.numHidden == 0);
  CHECK(full.members.offset == ref.members.offset);
  CHECK(full.members.pixels == ref.members.pixels);
  CHECK(full.members.capped == ref.members.capped);
  CHECK(full.regions.sizes == ref.regions.sizes);
  CHECK(full.regions.baseline == ref.regions.baseline);
  CHECK(full.regions.capped == ref.regions.capped);
  CHECK(full.regions.visited == ref.regions.visited);
  CHECK(full.regions.touched == ref.regions.touched);
  CHECK(full.owner == ref.owner);
  // Fast with the early stop: identical ownership and flattening.
  CHECK(fast.owner == ref.owner);
  FlatRegions fr = flattenRegions(ref.owner, W, H), ff = flattenRegions(fast.owner, W, H);
  CHECK(ff.labels.labels == fr.labels.labels);
  CHECK(ff.sourceRegion == fr.sourceRegion);
  std::vector<uint8_t> owns(seeds.size(), 0);
  for (int32_t o : ref.owner)
    if (o >= 0) owns[size_t(o)] = 1;
  int hidden = 0;
  for (size_t r = 0; r < seeds.size(); ++r) {
    if (fast.regions.hidden[r]) {
      ++hidden;
      CHECK(owns[r] == 0);  // the claim the early stop rests on
      CHECK(fast.regions.sizes[r] < ref.regions.sizes[r]);
      // What was grown is the reference's first members, in order.
      CHECK(std::equal(fast.members.begin(int(r)), fast.members.end(int(r)),
                       ref.members.begin(int(r))));
    } else {
      CHECK(fast.regions.sizes[r] == ref.regions.sizes[r]);
      CHECK(fast.regions.capped[r] == ref.regions.capped[r]);
    }
  }
  CHECK(fast.regions.numHidden == hidden);
  CHECK(fast.regions.visited <= ref.regions.visited);
  return hidden;
}

std::vector<Seed> seedsOf(const LabImage& lab) {
  auto s = placeSeeds(lab, SeedParams{});
  REQUIRE(s.isOk());
  return s.value().seeds;
}

// The photo's seeds plus extra ones on a lattice (rows y0, y0 + dy, ...,
// columns x0, x0 + dx, ...) so every image has many overlapping regions.
std::vector<Seed> seedsWithLattice(const LabImage& lab, int y0, int dy, int x0, int dx) {
  std::vector<Seed> seeds = seedsOf(lab);
  for (int y = y0; y < lab.height; y += dy)
    for (int x = x0; x < lab.width; x += dx) {
      Seed s;
      s.x = x;
      s.y = y;
      seeds.push_back(s);
    }
  return seeds;
}

}  // namespace

TEST_CASE("exact growth: fast and reference agree on synthetic images", "[regiongrowth][exact]") {
  for (int kind = 0; kind < 4; ++kind) {
    INFO("synthetic kind " << kind);
    LabImage lab = toLab(synthetic(61, 47, kind));
    std::vector<Seed> seeds = seedsWithLattice(lab, 3, 11, 2, 13);
    for (int hops : {1, 2, 10, 17}) {
      for (double k : {3.0, 100.0}) {
        INFO("hops " << hops << " k " << k);
        GrowthParams gp;
        gp.hops = hops;
        gp.k = k;
        checkEquivalent(lab, seeds, gp);
        gp.budget = 200;  // the approximation agrees too
        checkEquivalent(lab, seeds, gp);
      }
    }
  }
}

TEST_CASE("exact growth: more regions than 16 bits can number", "[regiongrowth][exact]") {
  // 66,000 regions on a tiny image (stamps past 0xFFFF, which the frame used
  // when stamps had 16 bits): every region must still match the reference.
  LabImage lab = toLab(synthetic(9, 7, 3));
  std::vector<Seed> seeds;
  for (int i = 0; i < 66000; ++i) {
    Seed s;
    s.x = (i * 7) % 9;
    s.y = (i * 5 / 9) % 7;
    seeds.push_back(s);
  }
  GrowthParams gp;
  gp.k = 2;
  checkEquivalent(lab, seeds, gp);
}

TEST_CASE("exact growth: fast and reference agree on small photos",
          "[regiongrowth][exact][photos]") {
  WT_REQUIRE_SHARED_DATA(dir);
  int hiddenTotal = 0;
  for (const char* name : {"bsds_108005.jpg", "bsds_253027.jpg", "bsds_42049.jpg", "bsds_3096.jpg",
                           "bsds_189080.jpg", "skimage_coffee.png"}) {
    INFO(name);
    auto img = loadImageFile(dir + "/" + name);
    REQUIRE(img.isOk());
    const ImageRGBA8 photo =
        wt::test::resized(img.value(), img.value().width / 4, img.value().height / 4);
    LabImage lab = toLab(photo);
    std::vector<Seed> seeds = seedsOf(lab);
    GrowthParams gp;
    const int hidden = checkEquivalent(lab, seeds, gp);
    WARN(name << " " << photo.width << "x" << photo.height << ": " << seeds.size() << " seeds, "
              << hidden << " regions stopped early (hidden)");
    hiddenTotal += hidden;
    gp.budget = 300;
    checkEquivalent(lab, seeds, gp);
  }
  CHECK(hiddenTotal > 0);  // the early stop is exercised, not vacuous
}

TEST_CASE("exact growth: the pipeline gives the reference result in every mode",
          "[regiongrowth][exact][photos]") {
  WT_REQUIRE_SHARED_DATA(dir);
  auto img = loadImageFile(dir + "/bsds_253027.jpg");  // many hidden regions at 1/4
  REQUIRE(img.isOk());
  const ImageRGBA8 photo =
      wt::test::resized(img.value(), img.value().width / 4, img.value().height / 4);
  ParamSet ref;
  REQUIRE(ref.setFromString("growth-mode", "reference").isOk());
  ParamSet modes[2];
  REQUIRE(modes[0].setFromString("growth-mode", "fast").isOk());
  REQUIRE(modes[1].setFromString("growth-mode", "full").isOk());
  for (AbstractStyle st : {AbstractStyle::Modal, AbstractStyle::Rdp}) {
    auto b = abstractImage(photo, ref, &st);
    REQUIRE(b.isOk());
    for (int m = 0; m < 2; ++m) {
      INFO(abstractStyleName(st) << (m == 0 ? " fast" : " full"));
      auto a = abstractImage(photo, modes[m], &st);
      REQUIRE(a.isOk());
      CHECK(a.value().image.pixels == b.value().image.pixels);
      CHECK(a.value().flat.labels.labels == b.value().flat.labels.labels);
      if (st == AbstractStyle::Rdp) {
        // The shape style draws every region, so it never stops one early.
        CHECK(a.value().regions.numHidden == 0);
        CHECK(a.value().regions.sizes == b.value().regions.sizes);
      } else if (m == 0) {
        CHECK(a.value().regions.numHidden > 0);
      }
    }
  }
  auto sb = segmentRegionGrowth(photo, ref);
  auto sa = segmentRegionGrowth(photo, modes[0]);
  REQUIRE(sa.isOk());
  REQUIRE(sb.isOk());
  CHECK(sa.value().labels == sb.value().labels);
}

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
