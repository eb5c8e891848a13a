// Progressive abstraction (issue 16; abstract/abstraction.h previewAbstraction,
// abstract/session.h run with a picture callback): the stages come in order,
// each picture is well formed, and the last one is the exact abstraction byte
// for byte, for 1, 2 and 5 lanes, on the development photos (../shared/data;
// skipped loudly when absent) at 1/3 size.
#include <string>
#include <vector>

#include "segment/seg_eval_support.h"
#include "test_support.h"
#include "wholetone/abstract/report.h"
#include "wholetone/abstract/session.h"
#include "wholetone/core/image_io.h"
#include "wholetone/core/json.h"
#include "wholetone/threshold/session.h"

using namespace wt;

namespace {

ImageRGBA8 smallPhoto(const std::string& dir, const char* name) {
  auto img = loadImageFile(dir + "/" + name);
  REQUIRE(img.isOk());
  const ImageRGBA8& p = img.value();
  return wt::test::resized(p, p.width / 3, p.height / 3);
}

struct Seen {
  int stage, stages;
  bool exact;
  int64_t budget;
  ImageRGBA8 image;
};

}  // namespace

TEST_CASE("progressive: previews in order, then the exact picture byte for byte",
          "[regiongrowth][progressive][photos]") {
  WT_REQUIRE_SHARED_DATA(dir);
  for (const char* name : {"bsds_108005.jpg", "bsds_42049.jpg"}) {
    ImageRGBA8 photo = smallPhoto(dir, name);
    for (const char* style : {"modal", "rdp"}) {
      AbstractSession exact;
      REQUIRE(exact.setImage(photo).isOk());
      REQUIRE(exact.setParamText("style", style).isOk());
      REQUIRE(exact.run().isOk());
      const std::vector<uint8_t> exactPng = exact.png();
      for (int lanes : {1, 2, 5}) {
        INFO(name << " " << style << " lanes " << lanes);
        AbstractSession s;
        REQUIRE(s.setImage(photo).isOk());
        REQUIRE(s.setParamText("style", style).isOk());
        REQUIRE(s.setParams({{"preview-stages", 3}, {"growth-threads", double(lanes)}}).isOk());
        std::vector<Seen> seen;
        REQUIRE(s.run(nullptr, [&](const StagePicture& p) {
                   REQUIRE(p.image != nullptr);
                   seen.push_back({p.stage, p.stages, p.exact, p.budget, *p.image});
                 }).isOk());
        REQUIRE(seen.size() == 4);
        int64_t lastBudget = 0;
        for (size_t i = 0; i < seen.size(); ++i) {
          CHECK(seen[i].stage == int(i));
          CHECK(seen[i].stages == 4);
          CHECK(seen[i].exact == (i == 3));
          // Well formed: the photo's size, opaque.
          REQUIRE(seen[i].image.width == photo.width);
          REQUIRE(seen[i].image.height == photo.height);
          REQUIRE(seen[i].image.pixels.size() == photo.size() * 4);
          bool opaque = true;
          for (size_t p = 0; p < photo.size(); ++p)
            opaque = opaque && seen[i].image.pixels[4 * p + 3] == 255;
          CHECK(opaque);
          if (i < 3) {
            CHECK(seen[i].budget > lastBudget);  // each stage does more work
            lastBudget = seen[i].budget;
          }
        }
        CHECK(encodePngRGBA(seen[3].image) == exactPng);
        CHECK(s.png() == exactPng);
        // The report has one record per stage, the exact last and equal to itself.
        REQUIRE(s.stages().size() == 4);
        CHECK(s.stages()[3].equalShare == 1.0);
        for (int i = 0; i < 3; ++i) {
          CHECK(s.stages()[size_t(i)].equalShare >= 0.0);
          CHECK(s.stages()[size_t(i)].equalShare <= 1.0);
          CHECK(s.stages()[size_t(i)].psnr > 0);
        }
        auto report = abstractionReportJson(s);
        REQUIRE(report.isOk());
        auto j = parseJson(report.value());
        REQUIRE(j.isOk());
        CHECK(report.value().find("\"stages\":[{\"stage\":1,\"of\":4") != std::string::npos);
      }
    }
  }
}

TEST_CASE("progressive: each preview equals the abstraction with its budget",
          "[regiongrowth][progressive][photos]") {
  WT_REQUIRE_SHARED_DATA(dir);
  ImageRGBA8 photo = smallPhoto(dir, "bsds_108005.jpg");
  AbstractSession s;
  REQUIRE(s.setImage(photo).isOk());
  REQUIRE(s.setParams({{"preview-stages", 2}}).isOk());
  for (int stage = 0; stage < 2; ++stage) {
    StagePicture rec;
    auto img = s.preview(stage, &rec);
    REQUIRE(img.isOk());
    AbstractSession b;
    REQUIRE(b.setImage(photo).isOk());
    REQUIRE(b.setParams({{"growth-budget", double(rec.budget)}}).isOk());
    REQUIRE(b.run().isOk());
    CHECK(encodePngRGBA(img.value()) == b.png());
    CHECK(rec.stage == stage);
    CHECK_FALSE(rec.exact);
  }
}

TEST_CASE("progressive: bad stage settings get one-line errors", "[regiongrowth][progressive]") {
  AbstractSession s;
  auto e = s.setParams({{"preview-stages", 4}});
  REQUIRE_FALSE(e.isOk());
  CHECK(e.message().find("preview-stages") != std::string::npos);
  CHECK(e.message().find('\n') == std::string::npos);
  CHECK_FALSE(s.setParams({{"preview-stages", -1}}).isOk());
  CHECK_FALSE(s.setParamText("preview-stages", "2.5x").isOk());
  ImageRGBA8 img;
  img.width = 24;
  img.height = 16;
  img.pixels.assign(size_t(24 * 16 * 4), 200);
  REQUIRE(s.setImage(img).isOk());
  // No previews asked: stage 0 is out of range, named in the message.
  auto p = s.preview(0);
  REQUIRE_FALSE(p.isOk());
  CHECK(p.status().message().find("preview stage 1") != std::string::npos);
  // A flat image: no seeds, the previews and the exact picture are well formed.
  REQUIRE(s.setParams({{"preview-stages", 3}}).isOk());
  int calls = 0;
  REQUIRE(s.run(nullptr, [&](const StagePicture& pic) {
             ++calls;
             CHECK(pic.image->width == 24);
           }).isOk());
  CHECK(calls == 4);
}

TEST_CASE("lanes: the regiongrowth segmenter from lanes grown elsewhere equals segment()",
          "[regiongrowth][lanes][photos]") {
  WT_REQUIRE_SHARED_DATA(dir);
  ImageRGBA8 photo = smallPhoto(dir, "bsds_42049.jpg");
  Session one;
  REQUIRE(one.setImage(photo.pixels.data(), photo.pixels.size(), photo.width, photo.height).isOk());
  REQUIRE(one.setParamText("method", "regiongrowth").isOk());
  REQUIRE(one.segment().isOk());
  for (int L : {1, 2, 5}) {
    INFO("lanes " << L);
    Session s;
    REQUIRE(s.setImage(photo.pixels.data(), photo.pixels.size(), photo.width, photo.height).isOk());
    REQUIRE(s.setParamText("method", "regiongrowth").isOk());
    std::vector<GrownLane> lanes;
    const AbstractStyle modal = AbstractStyle::Modal;
    for (int l = 0; l < L; ++l) {
      auto g = growAbstractionLane(s.working(), s.params(), l, L, nullptr, &modal);
      REQUIRE(g.isOk());
      lanes.push_back(g.take());
    }
    REQUIRE(s.segmentFromLanes(lanes).isOk());
    CHECK(s.labels().labels == one.labels().labels);
    CHECK(s.graph().numRegions == one.graph().numRegions);
  }
  // Another segmenter: refused, naming it.
  Session other;
  REQUIRE(
      other.setImage(photo.pixels.data(), photo.pixels.size(), photo.width, photo.height).isOk());
  std::vector<GrownLane> none;
  auto e = other.segmentFromLanes(none);
  REQUIRE_FALSE(e.isOk());
  CHECK(e.message().find("regiongrowth") != std::string::npos);
}
