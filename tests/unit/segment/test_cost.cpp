// The segmentation time estimate (segment/cost.h) and segment()'s progress
// hook (segment.h SegmentProgress): what the studio uses to ask before a
// long segmentation and to show how far it is (issue 21).
#include <string>
#include <vector>

#include "test_support.h"
#include "wholetone/segment/cost.h"
#include "wholetone/segment/segment.h"

using namespace wt;
using namespace wt::test;

namespace {

ParamSet withValues(std::vector<std::pair<const char*, const char*>> values) {
  ParamSet p;
  for (auto& [name, text] : values) REQUIRE(p.setFromString(name, text).isOk());
  return p;
}
double seconds(std::vector<std::pair<const char*, const char*>> values, int w, int h) {
  return estimateSegmentation(withValues(std::move(values)), w, h).seconds;
}

// A 96x64 photo with structure everywhere (a colour ramp and stripes).
ImageRGBA8 busyPhoto() {
  ImageRGBA8 img;
  img.width = 96;
  img.height = 64;
  img.pixels.resize(size_t(img.width) * size_t(img.height) * 4);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      uint8_t* p = &img.pixels[(size_t(y) * size_t(img.width) + size_t(x)) * 4];
      p[0] = uint8_t(x * 2);
      p[1] = uint8_t((x / 8 + y / 8) % 2 ? 200 : 40);
      p[2] = uint8_t(y * 3);
      p[3] = 255;
    }
  return img;
}

}  // namespace

TEST_CASE("cost: the estimate follows each segmenter's complexity", "[segment][cost]") {
  const int w = 481, h = 321;
  // Mean shift: wider windows cost more, and the speed-ups cost less.
  double prev = 0;
  for (const char* hs : {"2", "7", "16", "32", "96"}) {
    const double s = seconds({{"hs", hs}, {"ms-speedup", "none"}}, w, h);
    CHECK(s > prev);
    prev = s;
  }
  for (const char* hs : {"7", "32"}) {
    const double none = seconds({{"hs", hs}, {"ms-speedup", "none"}}, w, h);
    const double medium = seconds({{"hs", hs}, {"ms-speedup", "medium"}}, w, h);
    const double high = seconds({{"hs", hs}, {"ms-speedup", "high"}}, w, h);
    CHECK(none > medium);
    CHECK(medium > high);
  }
  // The case (speed-up none, hs 96 at 481x321: 154 s measured in the
  // page) is long; the defaults at the studio's megapixel are not.
  CHECK(seconds({{"hs", "96"}, {"ms-speedup", "none"}}, w, h) > 60);
  CHECK(seconds({}, 1155, 866) < 2);
  // Linear in the pixels.
  CHECK(seconds({}, 2 * w, h) == Approx(2 * seconds({}, w, h)));
  // QuickShift grows with its kernel; SLIC with its iterations.
  CHECK(seconds({{"method", "quickshift"}, {"qs-kernel-size", "20"}}, w, h) >
        seconds({{"method", "quickshift"}, {"qs-kernel-size", "5"}}, w, h));
  CHECK(seconds({{"method", "slic"}, {"slic-iterations", "50"}}, w, h) >
        seconds({{"method", "slic"}, {"slic-iterations", "10"}}, w, h));
  CHECK(seconds({{"method", "fh"}}, w, h) < 0.5);
  // The exact region growth is long at a megapixel; a budget makes it short.
  CHECK(seconds({{"method", "regiongrowth"}}, 1155, 866) > 30);
  CHECK(seconds({{"method", "regiongrowth"}, {"growth-budget", "2000"}}, 1155, 866) < 2);
  // No pixels: nothing to do.
  CHECK(seconds({}, 0, 100) == 0);
}

TEST_CASE("cost: the cause names the settings in the registry's words", "[segment][cost]") {
  auto e = estimateSegmentation(withValues({{"hs", "96"}, {"ms-speedup", "none"}}), 481, 321);
  CHECK(e.cause == "Spatial bandwidth 96 with Mean shift speed-up none at 481x321 pixels");
  e = estimateSegmentation(withValues({{"method", "quickshift"}, {"qs-kernel-size", "30"}}), 10,
                           20);
  CHECK(e.cause == "Kernel size 30 at 10x20 pixels");
  e = estimateSegmentation(withValues({{"method", "regiongrowth"}}), 10, 20);
  CHECK(e.cause.find("exact growth") != std::string::npos);
}

TEST_CASE("cost: the session estimates at the working size segment() would use",
          "[segment][cost]") {
  Session s;
  CHECK(s.estimateSegmentation().seconds == 0);  // no photo
  auto bytes = readFileBytes(sourceDir() + "/tests/data/small.png");
  REQUIRE(bytes.isOk());
  REQUIRE(s.loadImage(bytes.value().data(), bytes.value().size()).isOk());
  REQUIRE(s.setParamText("ms-speedup", "none").isOk());
  const double full = s.estimateSegmentation().seconds;
  CHECK(full == Approx(estimateSegmentation(s.params(), 64, 43).seconds));
  REQUIRE(s.setParam("working-pixels", 64 * 43 / 4).isOk());
  CHECK(s.estimateSegmentation().seconds < full / 3);  // about a quarter of the pixels

  // With values changed on a copy: the same as setting them, and the session
  // keeps its own.
  const double before = s.estimateSegmentation().seconds;
  auto with = s.estimateSegmentation({{"hs", 40}, {"working-pixels", 64 * 43}});
  REQUIRE(with.isOk());
  CHECK(s.params().get("hs") != 40);
  CHECK(s.estimateSegmentation().seconds == before);
  REQUIRE(s.setParams({{"hs", 40}, {"working-pixels", 64 * 43}}).isOk());
  CHECK(with.value().seconds == Approx(s.estimateSegmentation().seconds));
  CHECK(with.value().seconds > full);
  CHECK_FALSE(s.estimateSegmentation({{"hs", -3}}).isOk());  // refused by the registry
  CHECK_FALSE(s.estimateSegmentation({{"no-such-parameter", 1}}).isOk());
}

TEST_CASE("segment: the progress hook rises to 1 and never changes the result", "[segment][cost]") {
  const ImageRGBA8 photo = busyPhoto();
  for (const char* method : {"meanshift", "quickshift", "slic", "fh"}) {
    INFO(method);
    ParamSet p = withValues({{"method", method}, {"ms-speedup", "none"}});
    std::vector<double> seen;
    auto with = segment(photo, p, nullptr, [&](double done) { seen.push_back(done); });
    auto without = segment(photo, p);
    REQUIRE(with.isOk());
    REQUIRE(without.isOk());
    CHECK(with.value().labels == without.value().labels);
    REQUIRE(!seen.empty());
    CHECK(seen.back() == 1.0);
    for (size_t i = 0; i < seen.size(); ++i) {
      CHECK(seen[i] >= 0);
      CHECK(seen[i] <= 1);
      if (i) CHECK(seen[i] >= seen[i - 1]);
    }
    // The long segmenters report as they go, not only at the end.
    if (std::string(method) == "meanshift" || std::string(method) == "quickshift")
      CHECK(seen.size() >= 20);
  }
}
