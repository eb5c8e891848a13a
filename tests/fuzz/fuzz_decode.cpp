// fuzz_decode.cpp - libFuzzer target: image decoding from arbitrary bytes
// (probeImage, decodeImage, decodeIntImage) under a small pixel limit so a
// header that lies about its size is refused rather than allocated. Checks
// the contract: a successful decode has width*height pixels of the right
// size and stays within the limit.
#include <cstdint>
#include <cstdlib>

#include "wholetone/core/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  wt::DecodeLimits limits;
  limits.maxPixels = 1 << 20;
  auto info = wt::probeImage(data, size);
  auto img = wt::decodeImage(data, size, limits);
  if (img) {
    const wt::ImageRGBA8& im = img.value();
    if (im.width <= 0 || im.height <= 0 || int64_t(im.width) * im.height > limits.maxPixels ||
        im.pixels.size() != im.size() * 4)
      abort();
    if (!info) abort();  // decodable implies probeable
  }
  auto ints = wt::decodeIntImage(data, size, limits);
  if (ints) {
    const wt::IntImage& m = ints.value();
    if (m.width <= 0 || m.height <= 0 || int64_t(m.width) * m.height > limits.maxPixels ||
        m.values.size() != size_t(m.width) * size_t(m.height))
      abort();
  }
  return 0;
}
