// exif.cpp - the EXIF Orientation tag and the 8 orientations. See exif.h.
// Every offset is checked before it is read, in 64-bit arithmetic (size_t
// is 32 bits in wasm, and a PNG chunk length alone can be 2^32 - 1).
#include "wholetone/core/exif.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstring>

namespace wt {

namespace {

ExifOrientation malformed(const std::string& reason) {
  ExifOrientation r;
  r.warning = "EXIF orientation ignored, pixels used as stored: " + reason;
  return r;
}

std::string num(uint64_t v) { return std::to_string(v); }

// Reads 16/32-bit values of a TIFF block in its byte order. Callers check
// that [offset, offset + 4) lies inside the block.
struct TiffReader {
  const uint8_t* d;
  uint64_t n;
  bool little;
  uint32_t u16(uint64_t o) const {
    return little ? uint32_t(d[o]) | uint32_t(d[o + 1]) << 8 : uint32_t(d[o]) << 8 | d[o + 1];
  }
  uint32_t u32(uint64_t o) const {
    return little ? u16(o) | u16(o + 2) << 16 : u16(o) << 16 | u16(o + 2);
  }
};

uint32_t be16(const uint8_t* p) { return uint32_t(p[0]) << 8 | p[1]; }
uint32_t be32(const uint8_t* p) { return be16(p) << 16 | be16(p + 2); }

// At most this many IFDs are visited looking for a loop (a real file has 2:
// the photo's and the thumbnail's).
constexpr int kMaxIfds = 16;

ExifOrientation fromJpeg(const uint8_t* d, uint64_t n) {
  uint64_t p = 2;  // after SOI
  while (p + 2 <= n) {
    if (d[p] != 0xFF) return {};  // not a marker: left to the decoder
    const uint8_t m = d[p + 1];
    if (m == 0xFF) {  // fill byte
      ++p;
      continue;
    }
    if (m == 0xDA || m == 0xD9) return {};        // SOS / EOI: no metadata after this
    if (m == 0x01 || (m >= 0xD0 && m <= 0xD8)) {  // markers without a length
      p += 2;
      continue;
    }
    if (p + 4 > n) return {};
    const uint64_t len = be16(d + p + 2);
    if (len < 2) return {};  // the decoder reports the bad length
    const uint64_t data = p + 4, end = p + 2 + len;
    if (m == 0xE1 && std::min(end, n) >= data + 6 && std::memcmp(d + data, "Exif\0\0", 6) == 0) {
      if (end > n)
        return malformed("the Exif APP1 segment (" + num(len) +
                         " bytes) runs past the end of the file");
      return readTiffOrientation(d + data + 6, size_t(end - data - 6));
    }
    p = end;
  }
  return {};
}

ExifOrientation fromPng(const uint8_t* d, uint64_t n) {
  uint64_t p = 8;  // after the signature
  while (p + 8 <= n) {
    const uint64_t len = be32(d + p);
    const uint8_t* type = d + p + 4;
    const bool exif = std::memcmp(type, "eXIf", 4) == 0;
    if (std::memcmp(type, "IDAT", 4) == 0 || std::memcmp(type, "IEND", 4) == 0) return {};
    if (len + 12 > n - p) {
      if (!exif) return {};  // a truncated file: the decoder reports it
      return malformed("the eXIf chunk (" + num(len) +
                       " bytes and its CRC) runs past the end of the file");
    }
    if (exif) {
      if (pngCrc32(d + p + 4, size_t(len + 4)) != be32(d + p + 8 + len))
        return malformed("the eXIf chunk's CRC does not match its bytes");
      return readTiffOrientation(d + p + 8, size_t(len));
    }
    p += 12 + len;
  }
  return {};
}

}  // namespace

ExifOrientation readTiffOrientation(const uint8_t* tiff, size_t size) {
  const uint64_t n = size;
  if (n < 8) return malformed("the TIFF header is truncated (" + num(n) + " bytes)");
  TiffReader t{tiff, n, tiff[0] == 'I'};
  if (!((tiff[0] == 'I' && tiff[1] == 'I') || (tiff[0] == 'M' && tiff[1] == 'M')))
    return malformed("the TIFF byte order is neither II nor MM");
  if (t.u16(2) != 42) return malformed("the TIFF header's magic number is not 42");
  const uint64_t ifd0 = t.u32(4);
  if (ifd0 < 8 || ifd0 + 2 > n)
    return malformed("IFD0's offset " + num(ifd0) + " is outside the " + num(n) +
                     "-byte EXIF block");
  const uint64_t count = t.u16(ifd0);
  if (ifd0 + 2 + 12 * count > n)
    return malformed("IFD0's entry count " + num(count) + " does not fit in the " + num(n) +
                     "-byte EXIF block (IFD0 at offset " + num(ifd0) + ")");
  int value = 0;
  for (uint64_t i = 0; i < count; ++i) {
    const uint64_t e = ifd0 + 2 + 12 * i;
    if (t.u16(e) != 0x0112) continue;
    const uint32_t type = t.u16(e + 2), cnt = t.u32(e + 4);
    if (type != 3)
      return malformed("the Orientation tag has type " + num(type) + ", not SHORT (3)");
    if (cnt != 1) return malformed("the Orientation tag has count " + num(cnt) + ", not 1");
    const uint32_t v = t.u16(e + 8);
    if (v < 1 || v > 8) return malformed("the Orientation value " + num(v) + " is not 1..8");
    value = int(v);
    break;
  }
  if (value == 0) return {};
  // The IFD chain must end: follow the next-IFD links (reading only each
  // IFD's entry count and link) and refuse one that comes back.
  std::array<uint64_t, kMaxIfds> seen{};
  int visited = 0;
  seen[visited++] = ifd0;
  uint64_t link = ifd0 + 2 + 12 * count;
  while (link + 4 <= n && visited < kMaxIfds) {
    const uint64_t next = t.u32(link);
    if (next == 0) break;
    if (std::find(seen.begin(), seen.begin() + visited, next) != seen.begin() + visited)
      return malformed("the IFD chain loops back to offset " + num(next));
    if (next + 2 > n) break;  // an IFD we do not need, outside the block
    const uint64_t c = t.u16(next);
    seen[visited++] = next;
    link = next + 2 + 12 * c;
  }
  ExifOrientation r;
  r.value = value;
  return r;
}

ExifOrientation readExifOrientation(const uint8_t* data, size_t size) {
  if (!data) return {};
  if (size >= 4 && data[0] == 0xFF && data[1] == 0xD8) return fromJpeg(data, size);
  if (size >= 8 && std::memcmp(data, "\x89PNG\r\n\x1a\n", 8) == 0) return fromPng(data, size);
  return {};
}

const char* orientationName(int orientation) {
  switch (orientation) {
    case 1: return "as stored";
    case 2: return "mirrored left-right";
    case 3: return "turned 180 degrees";
    case 4: return "mirrored top-bottom";
    case 5: return "transposed";
    case 6: return "turned 90 degrees clockwise";
    case 7: return "transverse";
    case 8: return "turned 90 degrees counter-clockwise";
    default: return "none";
  }
}

void orientedSize(int orientation, int width, int height, int& outWidth, int& outHeight) {
  const bool swap = orientationSwapsAxes(orientation);
  outWidth = swap ? height : width;
  outHeight = swap ? width : height;
}

void orientPixels32(const void* srcv, int width, int height, int orientation, void* dstv) {
  const uint8_t* src = static_cast<const uint8_t*>(srcv);
  uint8_t* dst = static_cast<uint8_t*>(dstv);
  if (width <= 0 || height <= 0) return;
  // Displayed pixel (x, y) comes from stored element origin + x*sx + y*sy.
  const ptrdiff_t w = width, h = height;
  ptrdiff_t origin = 0, sx = 1, sy = w;
  switch (orientation) {
    case 2:  // (w-1-x, y)
      origin = w - 1, sx = -1, sy = w;
      break;
    case 3:  // (w-1-x, h-1-y)
      origin = (h - 1) * w + w - 1, sx = -1, sy = -w;
      break;
    case 4:  // (x, h-1-y)
      origin = (h - 1) * w, sx = 1, sy = -w;
      break;
    case 5:  // (y, x)
      origin = 0, sx = w, sy = 1;
      break;
    case 6:  // (y, h-1-x)
      origin = (h - 1) * w, sx = -w, sy = 1;
      break;
    case 7:  // (w-1-y, h-1-x)
      origin = (h - 1) * w + w - 1, sx = -w, sy = -1;
      break;
    case 8:  // (w-1-y, x)
      origin = w - 1, sx = w, sy = -1;
      break;
    default:  // 0, 1: as stored
      break;
  }
  int W = 0, H = 0;
  orientedSize(orientation, width, height, W, H);
  if (!orientationSwapsAxes(orientation)) {
    // Row by row: each displayed row is one stored row, forwards or backwards.
    for (ptrdiff_t y = 0; y < H; ++y) {
      const ptrdiff_t s = origin + y * sy;
      uint8_t* d = dst + 4 * y * W;
      if (sx == 1) {
        std::memcpy(d, src + 4 * s, size_t(4 * W));
      } else {
        for (ptrdiff_t x = 0; x < W; ++x) std::memcpy(d + 4 * x, src + 4 * (s - x), 4);
      }
    }
    return;
  }
  // A blocked transpose: a tile of displayed rows reads a tile of stored
  // columns, so each stored cache line is used by consecutive rows while it
  // is still cached (64 x 64 pixels = 16 KiB per side). Measured at 4000 x
  // 3000 on this machine: tiles of 64 take 14 ms, of 8 to 32 about 26 ms,
  // no tiles 92 ms (a plain copy: 6 ms).
  constexpr ptrdiff_t T = 64;
  for (ptrdiff_t ty = 0; ty < H; ty += T) {
    const ptrdiff_t yEnd = std::min<ptrdiff_t>(ty + T, H);
    for (ptrdiff_t tx = 0; tx < W; tx += T) {
      const ptrdiff_t xEnd = std::min<ptrdiff_t>(tx + T, W);
      for (ptrdiff_t y = ty; y < yEnd; ++y) {
        const ptrdiff_t s = origin + y * sy;
        uint8_t* d = dst + 4 * y * W;
        for (ptrdiff_t x = tx; x < xEnd; ++x) std::memcpy(d + 4 * x, src + 4 * (s + x * sx), 4);
      }
    }
  }
}

ImageRGBA8 applyOrientation(const ImageRGBA8& img, int orientation) {
  ImageRGBA8 out;
  orientedSize(orientation, img.width, img.height, out.width, out.height);
  out.pixels.resize(img.pixels.size());
  if (img.pixels.size() == img.size() * 4)
    orientPixels32(img.pixels.data(), img.width, img.height, orientation, out.pixels.data());
  return out;
}

IntImage applyOrientation(const IntImage& img, int orientation) {
  IntImage out;
  orientedSize(orientation, img.width, img.height, out.width, out.height);
  out.values.resize(img.values.size());
  if (img.width > 0 && img.values.size() == size_t(img.width) * size_t(img.height))
    orientPixels32(img.values.data(), img.width, img.height, orientation, out.values.data());
  return out;
}

uint32_t pngCrc32(const uint8_t* data, size_t size, uint32_t crc) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

}  // namespace wt
