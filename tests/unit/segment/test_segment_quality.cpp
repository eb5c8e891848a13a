// Quality of our FH and SLIC on the five BSDS development photos, scored
// with metrics.h (REFERENCE.md's definition) against all annotators.
//
// The floors are the figures these implementations reach (mean over the
// five photos, measured when the test was written) minus a small margin, so
// a regression fails. For comparison, OpenCV 4.6 ximgproc at matched region
// counts (measured by scripts/bench/stages/segment-*.mjs, not here):
//   SLIC region 18 / 11 (481 / 1272 regions): BR 0.847 / 0.928
//   graph segmentation k 120 / 28 (489 / 1172 regions): BR 0.915 / 0.956
// Skips loudly when ../shared/data is absent.
#include <string>
#include <vector>

#include "test_support.h"
#include "wholetone/core/image_io.h"
#include "wholetone/segment/metrics.h"
#include "wholetone/segment/segment.h"

using namespace wt;

namespace {

struct Photo {
  std::string name;
  int annotators;
};
const Photo kPhotos[] = {{"bsds_3096", 5},
                         {"bsds_42049", 5},
                         {"bsds_189080", 6},
                         {"bsds_253027", 5},
                         {"bsds_108005", 5}};

struct Loaded {
  ImageRGBA8 photo;
  std::vector<IntImage> gts;
};

const std::vector<Loaded>& loadAll(const std::string& dir) {
  static std::vector<Loaded> all;
  if (!all.empty()) return all;
  for (const Photo& p : kPhotos) {
    Loaded l;
    auto img = loadImageFile(dir + "/" + p.name + ".jpg");
    REQUIRE(img.isOk());
    l.photo = img.take();
    for (int a = 1; a <= p.annotators; ++a) {
      auto bytes = readFileBytes(dir + "/" + p.name + "_gt" + std::to_string(a) + ".png");
      REQUIRE(bytes.isOk());
      auto gt = decodeIntImage(bytes.value().data(), bytes.value().size());
      REQUIRE(gt.isOk());
      l.gts.push_back(gt.take());
    }
    all.push_back(std::move(l));
  }
  return all;
}

struct Mean {
  double regions = 0, br = 0, ue = 0, asa = 0;
};

Mean run(const std::vector<Loaded>& photos,
         const std::vector<std::pair<std::string, std::string>>& settings) {
  ParamSet p;
  for (const auto& s : settings) REQUIRE(p.setFromString(s.first, s.second).isOk());
  Mean m;
  for (const Loaded& l : photos) {
    auto seg = segment(l.photo, p);
    REQUIRE(seg.isOk());
    auto e = evaluateSegmentation(seg.value(), nullptr, l.gts);
    REQUIRE(e.isOk());
    m.regions += e.value().numRegions;
    m.br += e.value().boundaryRecall;
    m.ue += e.value().undersegmentationError;
    m.asa += e.value().achievableSegmentationAccuracy;
  }
  const double n = double(photos.size());
  m.regions /= n;
  m.br /= n;
  m.ue /= n;
  m.asa /= n;
  return m;
}

}  // namespace

TEST_CASE("SLIC boundary recall on BSDS at about 500 and 1200 regions", "[segment][quality]") {
  WT_REQUIRE_SHARED_DATA(dir);
  const auto& photos = loadAll(dir);
  // Measured: 481 regions BR 0.8483 UE 0.0849 ASA 0.9574.
  Mean a = run(photos, {{"method", "slic"}, {"slic-region-size", "18"}});
  CHECK(a.regions == Approx(481).margin(25));
  CHECK(a.br >= 0.845);
  CHECK(a.ue <= 0.088);
  CHECK(a.asa >= 0.955);
  // Measured: 1273 regions BR 0.9232 UE 0.0580 ASA 0.9708.
  Mean b = run(photos, {{"method", "slic"}, {"slic-region-size", "11"}});
  CHECK(b.regions == Approx(1273).margin(60));
  CHECK(b.br >= 0.920);
  CHECK(b.ue <= 0.061);
  CHECK(b.asa >= 0.968);
  // Defaults (region 10, ruler 10; REFERENCE.md's OpenCV row): measured
  // 1542 regions BR 0.9400.
  Mean d = run(photos, {{"method", "slic"}});
  CHECK(d.regions == Approx(1542).margin(70));
  CHECK(d.br >= 0.937);
  // Merging fragments into the most similar neighbour: measured 504
  // regions BR 0.8732.
  Mean s = run(photos, {{"method", "slic"}, {"slic-region-size", "18"}, {"slic-merge", "similar"}});
  CHECK(s.regions == Approx(504).margin(25));
  CHECK(s.br >= 0.870);
  // SLICO: measured 1434 regions BR 0.8869 at the defaults.
  Mean o = run(photos, {{"method", "slico"}});
  CHECK(o.regions == Approx(1434).margin(70));
  CHECK(o.br >= 0.884);
}

TEST_CASE("FH boundary recall on BSDS at about 500 and 1200 regions", "[segment][quality]") {
  WT_REQUIRE_SHARED_DATA(dir);
  const auto& photos = loadAll(dir);
  // 8-connected (the paper's graph). Measured: k 100 -> 492 regions BR
  // 0.9048 UE 0.0863 ASA 0.9566; k 20 -> 1199 regions BR 0.9538.
  Mean a = run(photos, {{"method", "fh"}, {"fh-graph", "8-connected"}, {"fh-k", "100"}});
  CHECK(a.regions == Approx(492).margin(25));
  CHECK(a.br >= 0.902);
  CHECK(a.ue <= 0.089);
  CHECK(a.asa >= 0.954);
  Mean b = run(photos, {{"method", "fh"}, {"fh-graph", "8-connected"}, {"fh-k", "20"}});
  CHECK(b.regions == Approx(1199).margin(60));
  CHECK(b.br >= 0.951);
  // Defaults (sigma 0.5, k 300, min 20; REFERENCE.md's OpenCV row):
  // measured 241 regions BR 0.8521.
  Mean d = run(photos, {{"method", "fh"}, {"fh-graph", "8-connected"}});
  CHECK(d.regions == Approx(241).margin(15));
  CHECK(d.br >= 0.849);
  // 4-connected (OpenCV's graph). Measured: k 120 -> 492 regions BR 0.9172;
  // k 28 -> 1173 regions BR 0.9579; defaults -> 272 regions BR 0.8662
  // (OpenCV: 269 regions, BR 0.860).
  Mean c = run(photos, {{"method", "fh"}, {"fh-graph", "4-connected"}, {"fh-k", "120"}});
  CHECK(c.regions == Approx(492).margin(25));
  CHECK(c.br >= 0.914);
  Mean e = run(photos, {{"method", "fh"}, {"fh-graph", "4-connected"}, {"fh-k", "28"}});
  CHECK(e.regions == Approx(1173).margin(60));
  CHECK(e.br >= 0.955);
  Mean f = run(photos, {{"method", "fh"}});  // the default graph: 4-connected
  CHECK(f.regions == Approx(272).margin(15));
  CHECK(f.br >= 0.863);
}
