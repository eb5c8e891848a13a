// image_io.h - image decoding and encoding, and whole-file I/O.
//
// Decoding uses stb_image (PNG 8/16-bit, palette, alpha; JPEG baseline and
// progressive; BMP; GIF first frame; TGA; PNM). The header is inspected with
// stbi_info_from_memory *before* decoding, so an image whose header claims
// more than DecodeLimits::maxPixels is refused without a large allocation.
// EXIF orientation is ignored (pixels are used as stored). Alpha is kept in
// the RGBA buffer; stages that need a colour composite it over white.
//
// Failure contract: every function returns a Status/Result with a one-line
// message naming the file (when there is one) and the reason.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "wholetone/core/image.h"
#include "wholetone/core/status.h"

namespace wt {

struct DecodeLimits {
  // Default 40 megapixels; see README "Limits". Checked before decoding.
  int64_t maxPixels = 40'000'000;
};

struct ImageInfo {
  std::string format;  // "png", "jpeg", "bmp", "gif", "tga", "pnm", "psd", "hdr", "pic"
  int width = 0;
  int height = 0;
  int channels = 0;  // channels stored in the file (1..4)
  bool is16Bit = false;
};

// Reads a whole file into memory. NotFound / IoError (directory, unreadable).
Result<std::vector<uint8_t>> readFileBytes(const std::string& path);
Status writeFileBytes(const std::string& path, const std::vector<uint8_t>& bytes);

// Header inspection only: never decodes pixels.
Result<ImageInfo> probeImage(const uint8_t* data, size_t size);

// Full decode to RGBA8 (16-bit PNGs are reduced to 8 bits by stb).
Result<ImageRGBA8> decodeImage(const uint8_t* data, size_t size, const DecodeLimits& limits = {});
// Decode a file: messages are prefixed with the path.
Result<ImageRGBA8> loadImageFile(const std::string& path, const DecodeLimits& limits = {});

// Grey or label maps: decode to one integer per pixel (16-bit PNGs keep
// their 16 bits; colour images are reduced to a packed 0xRRGGBB key, so a
// painted colour map also works as a label map).
Result<IntImage> decodeIntImage(const uint8_t* data, size_t size, const DecodeLimits& limits = {});
// Decode a label or feature map file: messages are prefixed with the path.
Result<IntImage> loadIntImageFile(const std::string& path, const DecodeLimits& limits = {});

// PNG encoding (deterministic bytes for the same pixels).
std::vector<uint8_t> encodePngRGBA(const ImageRGBA8& img);
std::vector<uint8_t> encodePngGray8(int width, int height, const std::vector<uint8_t>& grey);
// 16-bit greyscale PNG; used for label images (ids up to 65535).
std::vector<uint8_t> encodePngGray16(int width, int height, const std::vector<uint16_t>& values);

}  // namespace wt
