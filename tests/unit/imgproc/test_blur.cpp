// imgproc/blur.h: the separable Gaussian equals a direct 2-D convolution.
#include <cmath>
#include <vector>

#include "test_support.h"
#include "wholetone/imgproc/blur.h"

using namespace wt;

TEST_CASE("separable Gaussian blur equals direct 2-D convolution", "[blur]") {
  const int W = 23, H = 17;
  Pcg32 rng(5);
  std::vector<float> src(W * H), dst(W * H);
  for (auto& v : src) v = float(rng.uniform() * 100);
  for (double sigma : {0.6, 1.0, 2.5}) {
    gaussianBlur(src.data(), dst.data(), W, H, 1, sigma);
    auto k = gaussianKernel(sigma);
    int r = int(k.size() / 2);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        double acc = 0;
        for (int j = -r; j <= r; ++j)
          for (int i = -r; i <= r; ++i) {
            int xx = std::min(W - 1, std::max(0, x + i)), yy = std::min(H - 1, std::max(0, y + j));
            acc += double(k[i + r]) * k[j + r] * src[yy * W + xx];
          }
        REQUIRE(dst[y * W + x] == Approx(acc).epsilon(1e-5));
      }
  }
  gaussianBlur(src.data(), dst.data(), W, H, 1, 0.0);
  CHECK(src == dst);
}
