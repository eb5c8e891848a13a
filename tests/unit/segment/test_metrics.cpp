// Segmentation metrics (metrics.h) on small hand-made label images whose
// answers are worked out by hand in the comments.
#include <cmath>
#include <vector>

#include "test_support.h"
#include "wholetone/core/detmath.h"
#include "wholetone/segment/metrics.h"

using namespace wt;

namespace {

LabelImage seg(int w, int h, std::vector<int32_t> ids) {
  return test::labelImage(w, h, std::move(ids));
}
IntImage gt(int w, int h, std::vector<int32_t> v) { return test::intImage(w, h, std::move(v)); }
ImageRGBA8 greys(int w, int h, const std::vector<int>& v) {
  ImageRGBA8 img;
  img.width = w;
  img.height = h;
  for (int g : v) img.pixels.insert(img.pixels.end(), {uint8_t(g), uint8_t(g), uint8_t(g), 255});
  return img;
}

// 6x6: seg splits columns 0-2 | 3-5, ground truth splits rows 0-2 | 3-5.
LabelImage sixCols() {
  std::vector<int32_t> v(36);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 6; ++x) v[size_t(y * 6 + x)] = x < 3 ? 0 : 1;
  return seg(6, 6, v);
}
IntImage sixRows() {
  std::vector<int32_t> v(36);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 6; ++x) v[size_t(y * 6 + x)] = y < 3 ? 7 : 9;
  return gt(6, 6, v);
}

}  // namespace

TEST_CASE("boundary map marks pixels whose right or bottom neighbour differs", "[metrics]") {
  // 0 0 1      boundary: 0 1 0
  // 0 2 1                1 1 0   ((0,1): right is 2; (1,1): right is 1)
  const std::vector<int32_t> l = {0, 0, 1, 0, 2, 1};
  // (0,0): bottom 0 same, right 0 same -> 0; (1,0): right 1 -> 1, also bottom 2;
  // (2,0): bottom 1 same -> 0; (2,1): last column and row -> 0.
  CHECK(boundaryMap(l.data(), 3, 2) == std::vector<uint8_t>{0, 1, 0, 1, 1, 0});
}

TEST_CASE("boundary recall counts GT boundary pixels within distance r", "[metrics]") {
  // Seg boundary pixels: column 2 (every row). GT boundary pixels: row 2,
  // x = 0..5, at distances |x - 2| = 2,1,0,1,2,3 from column 2.
  const LabelImage s = sixCols();
  const IntImage g = sixRows();
  CHECK(boundaryRecall(s, g, 2.0).value() == Approx(5.0 / 6.0));
  CHECK(boundaryRecall(s, g, 1.5).value() == Approx(3.0 / 6.0));
  CHECK(boundaryRecall(s, g, 1.0).value() == Approx(3.0 / 6.0));
  CHECK(boundaryRecall(s, g, 0.0).value() == Approx(1.0 / 6.0));
  CHECK(boundaryRecall(s, g, 3.0).value() == Approx(1.0));
  // Diagonal distances: seg label 1 only at (4,4) of 7x7 gives the seg
  // boundary pixels (3,4) [right differs], (4,3) [bottom differs] and (4,4).
  // GT: x < 2 | x >= 2, so its boundary is column 1, rows 0..6 (7 pixels).
  // From (1,y) the nearest is (3,4) at sqrt(4 + (y-4)^2): y = 4 -> 2,
  // y = 3,5 -> sqrt 5, y = 2,6 -> sqrt 8, y = 1 -> sqrt 13, y = 0 -> sqrt 20.
  std::vector<int32_t> sv(49, 0), gv(49);
  sv[4 * 7 + 4] = 1;
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 7; ++x) gv[size_t(y * 7 + x)] = x < 2 ? 1 : 2;
  const LabelImage s2 = seg(7, 7, sv);
  const IntImage g2 = gt(7, 7, gv);
  CHECK(boundaryRecall(s2, g2, 2.0).value() == Approx(1.0 / 7.0));
  CHECK(boundaryRecall(s2, g2, std::sqrt(5.0)).value() == Approx(3.0 / 7.0));
  CHECK(boundaryRecall(s2, g2, 3.0).value() == Approx(5.0 / 7.0));
  CHECK(boundaryRecall(s2, g2, 4.0).value() == Approx(6.0 / 7.0));
  // A ground truth without boundaries is recalled completely.
  CHECK(boundaryRecall(s2, gt(7, 7, std::vector<int32_t>(49, 3)), 2.0).value() == 1.0);
  // A segmentation without boundaries recalls nothing.
  CHECK(boundaryRecall(seg(6, 6, std::vector<int32_t>(36, 0)), g, 2.0).value() == 0.0);
}

TEST_CASE("undersegmentation error and ASA on hand-made overlaps", "[metrics]") {
  // seg 0 0 1 1, gt 5 5 5 7: S0 = {0,1} inside G5: min(2,0) = 0, best 2;
  // S1 = {2,3}: G5 1 and G7 1: min(1,1) + min(1,1) = 2, best 1.
  // UE = 2/4, ASA = 3/4.
  const LabelImage s = seg(4, 1, {0, 0, 1, 1});
  const IntImage g = gt(4, 1, {5, 5, 5, 7});
  CHECK(undersegmentationError(s, g).value() == Approx(0.5));
  CHECK(achievableSegmentationAccuracy(s, g).value() == Approx(0.75));
  // seg 0 0 1 / 2 2 1, gt 1 1 1 / 1 2 2: S0 in G1 (0, best 2); S1 = G1 1,
  // G2 1 (2, best 1); S2 = G1 1, G2 1 (2, best 1): UE = 4/6, ASA = 4/6.
  const LabelImage s2 = seg(3, 2, {0, 0, 1, 2, 2, 1});
  const IntImage g2 = gt(3, 2, {1, 1, 1, 1, 2, 2});
  CHECK(undersegmentationError(s2, g2).value() == Approx(4.0 / 6.0));
  CHECK(achievableSegmentationAccuracy(s2, g2).value() == Approx(4.0 / 6.0));
  // Identical partitions: UE 0, ASA 1, BR 1.
  CHECK(undersegmentationError(s, gt(4, 1, {3, 3, 8, 8})).value() == 0.0);
  CHECK(achievableSegmentationAccuracy(s, gt(4, 1, {3, 3, 8, 8})).value() == 1.0);
  CHECK(boundaryRecall(s, gt(4, 1, {3, 3, 8, 8})).value() == 1.0);
  // One region over two GT halves of 6x6 (18 + 18): UE = (18 + 18) / 36 = 1,
  // ASA = 1/2.
  const LabelImage one = seg(6, 6, std::vector<int32_t>(36, 0));
  CHECK(undersegmentationError(one, sixRows()).value() == Approx(1.0));
  CHECK(achievableSegmentationAccuracy(one, sixRows()).value() == Approx(0.5));
  // sixCols vs sixRows: each S (18 px) meets each G in 9: 4 * min(9, 9) / 36 = 1.
  CHECK(undersegmentationError(sixCols(), sixRows()).value() == Approx(1.0));
  CHECK(achievableSegmentationAccuracy(sixCols(), sixRows()).value() == Approx(0.5));
}

TEST_CASE("explained variation on grey ramps", "[metrics]") {
  // Pixels 0, 10, 100, 110 (mean 55), regions {0,10} {100,110} with means 5
  // and 105: total = 55^2 + 45^2 + 45^2 + 55^2 = 10100 per channel, between =
  // 4 * 50^2 = 10000 -> EV = 10000 / 10100.
  const ImageRGBA8 img = greys(4, 1, {0, 10, 100, 110});
  CHECK(explainedVariation(seg(4, 1, {0, 0, 1, 1}), img).value() == Approx(10000.0 / 10100.0));
  CHECK(explainedVariation(seg(4, 1, {0, 1, 2, 3}), img).value() == Approx(1.0));
  CHECK(explainedVariation(seg(4, 1, {0, 0, 0, 0}), img).value() == Approx(0.0));
  // Flat photo: nothing to explain -> 1.
  CHECK(explainedVariation(seg(4, 1, {0, 0, 1, 1}), greys(4, 1, {7, 7, 7, 7})).value() == 1.0);
  // Alpha is composited over white: a transparent black pixel counts as 255.
  ImageRGBA8 a = greys(2, 1, {255, 0});
  a.pixels[7] = 0;                                                 // second pixel fully transparent
  CHECK(explainedVariation(seg(2, 1, {0, 0}), a).value() == 1.0);  // flat after compositing
}

TEST_CASE("Schick compactness on hand-made shapes", "[metrics]") {
  const double pi = det::kPi;
  // A lone pixel: A = 1, P = 4 -> Q = 4 pi / 16 = pi / 4.
  CHECK(compactness(seg(1, 1, {0})).value() == Approx(pi / 4));
  // 2x2 square: A = 4, P = 8 -> Q = 16 pi / 64 = pi / 4.
  CHECK(compactness(seg(2, 2, {0, 0, 0, 0})).value() == Approx(pi / 4));
  // 4x1 bar: A = 4, P = 10 -> 16 pi / 100.
  CHECK(compactness(seg(4, 1, {0, 0, 0, 0})).value() == Approx(0.16 * pi));
  // 3x1 = {0 0 | 1}: S0 A 2, P 6, Q = 8 pi / 36, weight 2/3; S1 Q = pi / 4,
  // weight 1/3: CO = 4 pi / 27 + pi / 12 = 25 pi / 108.
  CHECK(compactness(seg(3, 1, {0, 0, 1})).value() == Approx(25 * pi / 108));
}

TEST_CASE("evaluateSegmentation averages over annotators", "[metrics]") {
  const LabelImage s = sixCols();
  // GT a: rows (BR 5/6, UE 1, ASA 1/2); GT b: identical to seg (1, 0, 1).
  IntImage same = gt(6, 6, std::vector<int32_t>(s.labels.begin(), s.labels.end()));
  auto m = evaluateSegmentation(s, nullptr, {sixRows(), same});
  REQUIRE(m.isOk());
  CHECK(m.value().numGroundTruths == 2);
  CHECK(m.value().numRegions == 2);
  CHECK(m.value().boundaryRecall == Approx((5.0 / 6.0 + 1.0) / 2));
  CHECK(m.value().undersegmentationError == Approx(0.5));
  CHECK(m.value().achievableSegmentationAccuracy == Approx(0.75));
  // Two 3x6 rectangles: A 18, P 18 -> Q = 72 pi / 324 = 2 pi / 9.
  CHECK(m.value().compactness == Approx(2 * det::kPi / 9));
}

TEST_CASE("metrics reject mismatched sizes and bad labels", "[metrics][bad]") {
  const LabelImage s = sixCols();
  auto r = boundaryRecall(s, gt(5, 6, std::vector<int32_t>(30, 0)));
  REQUIRE_FALSE(r.isOk());
  CHECK(r.status().code() == StatusCode::InvalidArgument);
  CHECK(r.status().message().find("5x6") != std::string::npos);
  CHECK_FALSE(undersegmentationError(s, gt(6, 5, std::vector<int32_t>(30, 0))).isOk());
  CHECK_FALSE(explainedVariation(s, greys(2, 1, {0, 0})).isOk());
  LabelImage bad = s;
  bad.labels[3] = 5;  // numRegions is 2
  auto c = compactness(bad);
  REQUIRE_FALSE(c.isOk());
  CHECK(c.status().message().find("label 5") != std::string::npos);
  CHECK_FALSE(evaluateSegmentation(LabelImage{}, nullptr, {}).isOk());
  CHECK_FALSE(boundaryRecall(s, sixRows(), -1.0).isOk());
}
