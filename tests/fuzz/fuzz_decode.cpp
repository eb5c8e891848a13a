// fuzz_decode.cpp - libFuzzer target: image decoding from arbitrary bytes
// (probeImage, decodeImage, decodeIntImage) under a small pixel limit so a
// header that lies about its size is refused rather than allocated, and the
// EXIF orientation parser (exif.h) on the same bytes as a whole file and as
// a bare TIFF block. Checks the contract: a successful decode has
// width*height pixels of the right size, stays within the limit and has the
// displayed size the probe reported; an orientation is 0..8, and 0 whenever
// there is a warning; a warning is one line.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "wholetone/core/exif.h"
#include "wholetone/core/image_io.h"

namespace {
void checkOrientation(const wt::ExifOrientation& o) {
  if (o.value < 0 || o.value > 8) abort();
  if (!o.warning.empty() && o.value != 0) abort();
  if (o.warning.find('\n') != std::string::npos) abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  checkOrientation(wt::readExifOrientation(data, size));
  checkOrientation(wt::readTiffOrientation(data, size));
  wt::DecodeOptions options;
  options.maxPixels = 1 << 20;
  auto info = wt::probeImage(data, size);
  if (info) checkOrientation({info.value().orientation, info.value().exifWarning});
  wt::DecodeNotes notes;
  auto img = wt::decodeImage(data, size, options, &notes);
  if (img) {
    const wt::ImageRGBA8& im = img.value();
    if (im.width <= 0 || im.height <= 0 || int64_t(im.width) * im.height > options.maxPixels ||
        im.pixels.size() != im.size() * 4)
      abort();
    if (!info) abort();  // decodable implies probeable
    if (im.width != info.value().displayWidth || im.height != info.value().displayHeight) abort();
    // The other orientations of the same pixels (small images: keeps the
    // target fast), and back where an orientation is its own inverse.
    for (int o = 2; o <= 8 && im.size() <= 65536; ++o) {
      wt::ImageRGBA8 t = wt::applyOrientation(im, o);
      if (t.pixels.size() != im.pixels.size()) abort();
      if (o != 6 && o != 8 && wt::applyOrientation(t, o).pixels != im.pixels) abort();
    }
  }
  options.applyOrientation = false;
  auto ints = wt::decodeIntImage(data, size, options, &notes);
  if (ints) {
    const wt::IntImage& m = ints.value();
    if (m.width <= 0 || m.height <= 0 || int64_t(m.width) * m.height > options.maxPixels ||
        m.values.size() != size_t(m.width) * size_t(m.height))
      abort();
    if (notes.oriented || !notes.warning.empty()) abort();  // ignore: as stored, no warning
  }
  return 0;
}
