// image_io.cpp - decoding (stb_image), with the size check before any pixel
// allocation and the EXIF orientation (exif.h) applied on the way out; file
// bytes in and out. PNG encoding is png_encode.cpp's (a file of its own so
// the wasm build can compile the two differently: engine/CMakeLists.txt).
// See image_io.h.
#include "wholetone/core/image_io.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "wholetone/core/exif.h"
#include "wholetone/core/hugepages.h"

#define STB_IMAGE_IMPLEMENTATION
// stb's buffers of a big photo (the decoded pixels, a JPEG's component
// planes) in huge pages where available (hugepages.h): the same bytes, a
// bit over half the CPU to decode a 12 MP JPEG natively.
#define STBI_MALLOC(sz) wt::mallocHuge(sz)
#define STBI_REALLOC(p, newsz) wt::reallocHuge(p, newsz)
#define STBI_FREE(p) std::free(p)
#define STBI_NO_STDIO
#define STBI_NO_HDR  // no float images: photos only
#define STBI_NO_PIC  // not in the README's formats (Softimage PIC): refused like any other
#define STBI_NO_LINEAR
#define STBI_FAILURE_USERMSG
#include <stb_image.h>

namespace wt {

Result<std::vector<uint8_t>> readFileBytes(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return Status(StatusCode::NotFound, path + ": no such file");
  if (S_ISDIR(st.st_mode)) return Status(StatusCode::IoError, path + ": is a directory");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f)
    return Status(StatusCode::IoError, path + ": cannot be read (" + std::strerror(errno) + ")");
  std::vector<uint8_t> bytes;
  uint8_t buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.insert(bytes.end(), buf, buf + n);
  bool bad = std::ferror(f) != 0;
  std::fclose(f);
  if (bad) return Status(StatusCode::IoError, path + ": read error");
  return bytes;
}

Status writeFileBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f)
    return Status(StatusCode::IoError, path + ": cannot be written (" + std::strerror(errno) + ")");
  size_t n = bytes.empty() ? 0 : std::fwrite(bytes.data(), 1, bytes.size(), f);
  bool bad = n != bytes.size();
  if (std::fclose(f) != 0) bad = true;
  if (bad) return Status(StatusCode::IoError, path + ": write failed");
  return Status::ok();
}

namespace {

std::string sniffFormat(const uint8_t* d, size_t n) {
  auto starts = [&](const char* magic, size_t len) {
    return n >= len && std::memcmp(d, magic, len) == 0;
  };
  if (starts("\x89PNG", 4)) return "png";
  if (starts("\xFF\xD8", 2)) return "jpeg";
  if (starts("BM", 2)) return "bmp";
  if (starts("GIF8", 4)) return "gif";
  if (starts("8BPS", 4)) return "psd";
  if (n >= 2 && d[0] == 'P' && d[1] >= '1' && d[1] <= '6') return "pnm";
  if (starts("\x53\x80\xF6\x34", 4)) return "pic";
  return "tga";  // TGA has no magic number; stb accepts it by its header
}

// stb_image 2.27 (Debian's) writes past its Huffman tables when a JPEG DHT
// table declares more than 256 codes (found by tests/fuzz/fuzz_decode; fixed
// upstream in 2.28). Walk the JPEG's marker segments, including those between
// the scans of a progressive file, and refuse such a table before stb sees it.
// Returns false for a DHT table with more than 256 codes; anything else
// (truncation, unknown markers) is left to stb to report.
bool jpegHuffmanTablesSane(const uint8_t* d, size_t n) {
  size_t p = 2;  // after SOI
  while (p + 1 < n) {
    if (d[p] != 0xFF) {  // entropy-coded data: skip to the next marker
      ++p;
      continue;
    }
    const uint8_t m = d[p + 1];
    if (m == 0xFF) {  // fill byte
      ++p;
      continue;
    }
    if (m == 0x00 || m == 0x01 || (m >= 0xD0 && m <= 0xD8)) {  // stuffed byte, TEM, RSTn, SOI
      p += 2;
      continue;
    }
    if (m == 0xD9) return true;  // EOI
    if (p + 3 >= n) return true;
    const size_t len = size_t(d[p + 2]) << 8 | d[p + 3];
    if (m == 0xC4) {
      // As stb reads it: tables while the segment has bytes left (the last
      // one may run past the segment; bytes past the file read as 0).
      auto at = [&](size_t i) -> size_t { return i < n ? d[i] : 0; };
      for (size_t q = p + 4; q < p + 2 + len;) {
        size_t codes = 0;
        for (size_t i = 1; i <= 16; ++i) codes += at(q + i);
        if (codes > 256) return false;
        q += 17 + codes;
      }
    }
    if (len < 2) return true;  // stb reports the bad length
    p += 2 + len;
  }
  return true;
}

// Width and height straight from the header of PNG, GIF, BMP and JPEG files.
// stb refuses to even report the size of very large images, but a user must
// be told "too large" rather than "not an image".
bool headerDimensions(const uint8_t* d, size_t n, int& w, int& h) {
  auto be32 = [&](size_t o) {
    return int64_t(d[o]) << 24 | int64_t(d[o + 1]) << 16 | int64_t(d[o + 2]) << 8 | d[o + 3];
  };
  auto le16 = [&](size_t o) { return int(d[o]) | int(d[o + 1]) << 8; };
  int64_t W = 0, H = 0;
  if (n >= 24 && std::memcmp(d, "\x89PNG", 4) == 0 && std::memcmp(d + 12, "IHDR", 4) == 0) {
    W = be32(16);
    H = be32(20);
  } else if (n >= 10 && std::memcmp(d, "GIF8", 4) == 0) {
    W = le16(6);
    H = le16(8);
  } else if (n >= 26 && d[0] == 'B' && d[1] == 'M') {
    W = int32_t(uint32_t(le16(18)) | uint32_t(le16(20)) << 16);
    H = int32_t(uint32_t(le16(22)) | uint32_t(le16(24)) << 16);
    if (H < 0) H = -H;
  } else if (n >= 4 && d[0] == 0xFF && d[1] == 0xD8) {
    size_t o = 2;
    while (o + 9 < n && d[o] == 0xFF) {
      uint8_t m = d[o + 1];
      size_t len = size_t(d[o + 2]) << 8 | d[o + 3];
      if ((m >= 0xC0 && m <= 0xCF) && m != 0xC4 && m != 0xC8 && m != 0xCC) {
        H = int(d[o + 5]) << 8 | d[o + 6];
        W = int(d[o + 7]) << 8 | d[o + 8];
        break;
      }
      o += 2 + len;
    }
  }
  if (W <= 0 || H <= 0 || W > 0x7fffffff || H > 0x7fffffff) return false;
  w = int(W);
  h = int(H);
  return true;
}

std::string reasonText() {
  const char* r = stbi_failure_reason();
  return r ? r : "unknown decoder error";
}

// A failed stb decode: "out of memory" when stb could not allocate (wasm
// near its maximum memory), else a corrupt file.
Status decodeFailure(const ImageInfo& info) {
  const std::string reason = reasonText();
  if (reason == "outofmem" || reason == "Out of memory")
    return tooLarge("out of memory decoding the " + std::to_string(info.width) + "x" +
                    std::to_string(info.height) + " " + info.format + " image");
  return badData("truncated or corrupt " + info.format + " image (" + reason + ")");
}

}  // namespace

Result<ImageInfo> probeImage(const uint8_t* data, size_t size) {
  if (size == 0) return badData("empty file (0 bytes), not an image");
  if (size > size_t(0x7fffffff)) return tooLarge("file larger than 2 GiB");
  // Before any stb call: stb parses Huffman tables even to report the size,
  // and it accepts any number of 0xFF fill bytes before the SOI marker.
  if (data[0] == 0xFF) {
    size_t s = 0;
    while (s < size && data[s] == 0xFF) ++s;
    if (s < size && data[s] == 0xD8 && !jpegHuffmanTablesSane(data + s - 1, size - s + 1))
      return badData("truncated or corrupt jpeg (a Huffman table has more than 256 codes)");
  }
  int w = 0, h = 0, comp = 0;
  if (!stbi_info_from_memory(data, int(size), &w, &h, &comp)) {
    std::string reason = reasonText();
    // stb declines to size huge images; report them by their header size.
    if (!headerDimensions(data, size, w, h) || int64_t(w) * h < (int64_t(1) << 24))
      return badData("not a recognised image (" + reason + ")");
    comp = 0;
  }
  ImageInfo info;
  info.format = sniffFormat(data, size);
  info.width = w;
  info.height = h;
  info.channels = comp;
  info.is16Bit = stbi_is_16_bit_from_memory(data, int(size)) != 0;
  if (w <= 0 || h <= 0) return badData("image has no pixels");
  ExifOrientation o = readExifOrientation(data, size);
  info.orientation = o.value;
  info.exifWarning = std::move(o.warning);
  orientedSize(info.orientation, w, h, info.displayWidth, info.displayHeight);
  return info;
}

DecodeOptions decodeOptionsFrom(const ParamSet& params) {
  DecodeOptions o;
  o.maxPixels = int64_t(params.get("max-pixels"));
  o.applyOrientation = params.getChoice("orientation") != "ignore";
  return o;
}

namespace {

Status checkLimits(const ImageInfo& info, const DecodeOptions& options) {
  int64_t px = int64_t(info.width) * int64_t(info.height);
  if (px > options.maxPixels)
    return tooLarge("image is " + std::to_string(info.width) + "x" + std::to_string(info.height) +
                    " (" + std::to_string(px) + " pixels), above the limit of " +
                    std::to_string(options.maxPixels) + " pixels");
  return Status::ok();
}

// The orientation a decode applies (0: none) and what it tells the caller.
int orientationFor(const ImageInfo& info, const DecodeOptions& options, DecodeNotes* notes) {
  const int o = options.applyOrientation && info.orientation > 1 ? info.orientation : 0;
  if (notes) {
    notes->orientation = info.orientation;
    notes->oriented = o != 0;
    notes->warning = options.applyOrientation ? info.exifWarning : std::string();
  }
  return o;
}

}  // namespace

Result<ImageRGBA8> decodeImage(const uint8_t* data, size_t size, const DecodeOptions& options,
                               DecodeNotes* notes) {
  if (notes) *notes = DecodeNotes();  // nothing stale if the decode fails
  auto info = probeImage(data, size);
  if (!info) return info.status();
  WT_RETURN_IF_ERROR(checkLimits(info.value(), options));
  int w = 0, h = 0, comp = 0;
  stbi_uc* px = stbi_load_from_memory(data, int(size), &w, &h, &comp, 4);
  if (!px) return decodeFailure(info.value());
  const int orientation = orientationFor(info.value(), options, notes);
  ImageRGBA8 img;
  const size_t bytes = size_t(w) * size_t(h) * 4;
  if (orientation == 0) {
    img.width = w;
    img.height = h;
    img.pixels.assign(px, px + bytes);
  } else {  // turned while copying out of stb's buffer
    orientedSize(orientation, w, h, img.width, img.height);
    img.pixels.resize(bytes);
    orientPixels32(px, w, h, orientation, img.pixels.data());
  }
  stbi_image_free(px);
  return img;
}

namespace {
// Reads a file and decodes it with `decode`; decoding messages name the file.
template <typename T, typename Decode>
Result<T> loadFile(const std::string& path, const DecodeOptions& options, DecodeNotes* notes,
                   Decode decode) {
  auto bytes = readFileBytes(path);
  if (!bytes) return bytes.status();
  auto img = decode(bytes.value().data(), bytes.value().size(), options, notes);
  if (!img) return Status(img.status().code(), path + ": " + img.status().message());
  return img;
}
}  // namespace

Result<ImageRGBA8> loadImageFile(const std::string& path, const DecodeOptions& options,
                                 DecodeNotes* notes) {
  return loadFile<ImageRGBA8>(path, options, notes, decodeImage);
}

Result<IntImage> loadIntImageFile(const std::string& path, const DecodeOptions& options,
                                  DecodeNotes* notes) {
  return loadFile<IntImage>(path, options, notes, decodeIntImage);
}

Result<IntImage> decodeIntImage(const uint8_t* data, size_t size, const DecodeOptions& options,
                                DecodeNotes* notes) {
  if (notes) *notes = DecodeNotes();  // nothing stale if the decode fails
  auto info = probeImage(data, size);
  if (!info) return info.status();
  WT_RETURN_IF_ERROR(checkLimits(info.value(), options));
  IntImage out;
  int w = 0, h = 0, comp = 0;
  const int ch = info.value().channels;
  if (info.value().is16Bit && ch <= 2) {
    stbi_us* px = stbi_load_16_from_memory(data, int(size), &w, &h, &comp, 1);
    if (!px) return decodeFailure(info.value());
    out.values.assign(px, px + size_t(w) * size_t(h));
    stbi_image_free(px);
  } else {
    const int want = ch <= 2 ? 1 : 3;
    stbi_uc* px = stbi_load_from_memory(data, int(size), &w, &h, &comp, want);
    if (!px) return decodeFailure(info.value());
    const size_t n = size_t(w) * size_t(h);
    out.values.resize(n);
    for (size_t i = 0; i < n; ++i)
      out.values[i] =
          want == 1 ? px[i]
                    : (int32_t(px[3 * i]) << 16) | (int32_t(px[3 * i + 1]) << 8) | px[3 * i + 2];
    stbi_image_free(px);
  }
  out.width = w;
  out.height = h;
  const int orientation = orientationFor(info.value(), options, notes);
  if (orientation != 0) return applyOrientation(out, orientation);
  return out;
}

}  // namespace wt
