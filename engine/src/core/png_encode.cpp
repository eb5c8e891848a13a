// png_encode.cpp - PNG encoding for image_io.h: RGBA and 8-bit grey through
// stb_image_write, black-and-white pictures as 1-bit and label maps as
// 16-bit greyscale PNGs deflated by stb's zlib. Kept apart from the decoder
// (image_io.cpp) because the wasm build compiles the decoder for size and
// this file for speed (engine/CMakeLists.txt has the measurements).
#include <cstdint>
#include <vector>

#include "wholetone/core/exif.h"
#include "wholetone/core/image_io.h"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#include <stb_image_write.h>

namespace wt {

namespace {

void appendBytes(std::vector<uint8_t>* out, const void* data, int size) {
  const uint8_t* p = static_cast<const uint8_t*>(data);
  out->insert(out->end(), p, p + size);
}
void writeFunc(void* ctx, void* data, int size) {
  appendBytes(static_cast<std::vector<uint8_t>*>(ctx), data, size);
}

void putBE32(std::vector<uint8_t>& o, uint32_t v) {
  o.push_back(uint8_t(v >> 24));
  o.push_back(uint8_t(v >> 16));
  o.push_back(uint8_t(v >> 8));
  o.push_back(uint8_t(v));
}

void pngChunk(std::vector<uint8_t>& o, const char* type, const uint8_t* data, size_t n) {
  putBE32(o, uint32_t(n));
  size_t start = o.size();
  o.insert(o.end(), type, type + 4);
  if (n) o.insert(o.end(), data, data + n);
  putBE32(o, pngCrc32(o.data() + start, n + 4));
}

}  // namespace

std::vector<uint8_t> encodePngRGBA(const ImageRGBA8& img) {
  std::vector<uint8_t> out;
  stbi_write_png_to_func(writeFunc, &out, img.width, img.height, 4, img.pixels.data(),
                         img.width * 4);
  return out;
}

namespace {

// A greyscale PNG of the given bit depth from its filtered rows (each row's
// filter byte, then its bytes), deflated by stb.
std::vector<uint8_t> greyPng(int width, int height, uint8_t depth,
                             const std::vector<uint8_t>& raw) {
  int zlen = 0;
  unsigned char* z =
      stbi_zlib_compress(const_cast<unsigned char*>(raw.data()), int(raw.size()), &zlen, 8);
  std::vector<uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<uint8_t> ihdr;
  putBE32(ihdr, uint32_t(width));
  putBE32(ihdr, uint32_t(height));
  ihdr.push_back(depth);
  ihdr.push_back(0);  // greyscale
  ihdr.push_back(0);  // deflate
  ihdr.push_back(0);  // adaptive filtering
  ihdr.push_back(0);  // not interlaced
  pngChunk(out, "IHDR", ihdr.data(), ihdr.size());
  pngChunk(out, "IDAT", z, size_t(zlen));
  pngChunk(out, "IEND", nullptr, 0);
  STBIW_FREE(z);
  return out;
}

// A picture of only black (0) and white (255) as a 1-bit greyscale PNG: an
// eighth of the data to deflate (a 12 MP black-and-white result took a
// quarter of a second through stb's 8-bit writer, which also tries five
// row filters) and files several times smaller; every PNG reader takes it.
std::vector<uint8_t> encodePngBilevel(int width, int height, const std::vector<uint8_t>& grey) {
  const size_t rowBytes = (size_t(width) + 7) / 8;
  std::vector<uint8_t> raw(size_t(height) * (rowBytes + 1), 0);
  for (int y = 0; y < height; ++y) {
    uint8_t* row = &raw[size_t(y) * (rowBytes + 1)];
    row[0] = 0;  // filter None: the bits are already mostly long runs
    const uint8_t* g = grey.data() + size_t(y) * size_t(width);
    for (int x = 0; x < width; ++x)
      if (g[x]) row[1 + size_t(x >> 3)] |= uint8_t(0x80u >> (x & 7));
  }
  return greyPng(width, height, 1, raw);
}

}  // namespace

std::vector<uint8_t> encodePngGray8(int width, int height, const std::vector<uint8_t>& grey) {
  bool bilevel = width > 0 && height > 0;
  for (uint8_t v : grey)
    if (v != 0 && v != 255) {
      bilevel = false;
      break;
    }
  if (bilevel) return encodePngBilevel(width, height, grey);
  std::vector<uint8_t> out;
  stbi_write_png_to_func(writeFunc, &out, width, height, 1, grey.data(), width);
  return out;
}

std::vector<uint8_t> encodePngGray16(int width, int height, const std::vector<uint16_t>& values) {
  // Filter type 1 (Sub) on every row: labels are piecewise constant, so the
  // differences are mostly zero and compress well.
  const size_t rowBytes = size_t(width) * 2;
  std::vector<uint8_t> raw(size_t(height) * (rowBytes + 1));
  for (int y = 0; y < height; ++y) {
    uint8_t* row = &raw[size_t(y) * (rowBytes + 1)];
    row[0] = 1;
    uint16_t prev = 0;
    for (int x = 0; x < width; ++x) {
      uint16_t v = values[size_t(y) * size_t(width) + size_t(x)];
      // Sub filter works per byte with bpp = 2.
      uint8_t hi = uint8_t(v >> 8), lo = uint8_t(v & 0xFF);
      uint8_t phi = uint8_t(prev >> 8), plo = uint8_t(prev & 0xFF);
      row[1 + 2 * x] = uint8_t(hi - phi);
      row[2 + 2 * x] = uint8_t(lo - plo);
      prev = v;
    }
  }
  return greyPng(width, height, 16, raw);
}

}  // namespace wt
