// image_io.h - image decoding and encoding, and whole-file I/O.
//
// Decoding uses stb_image (PNG 8/16-bit, palette, alpha; JPEG baseline and
// progressive; BMP; GIF first frame; TGA; PNM). The header is inspected with
// stbi_info_from_memory *before* decoding, so an image whose header claims
// more than DecodeOptions::maxPixels is refused without a large allocation.
// Alpha is kept in the RGBA buffer; stages that need a colour composite it
// over white.
//
// EXIF orientation (exif.h): the JPEG APP1 Exif segment or PNG eXIf chunk is
// read by probeImage, and every decode (photos and integer maps alike) turns
// the pixels the way the Orientation tag says, so an image is used as a
// viewer shows it; DecodeOptions::applyOrientation = false (the registry's
// `orientation ignore`) keeps them as stored. A photo's turn is written
// straight from the decoder's buffer into the result (no extra copy; integer
// maps are turned after their conversion, one more copy).
// The pixel limit counts the same pixels either way.
//
// Failure contract: every function returns a Status/Result with a one-line
// message naming the file (when there is one) and the reason. Malformed EXIF
// is not a failure: the pixels are used as stored and DecodeNotes::warning
// says why in one line (not prefixed with the file name).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "wholetone/core/image.h"
#include "wholetone/core/params.h"
#include "wholetone/core/status.h"

namespace wt {

struct DecodeOptions {
  // Default 40 megapixels; see README "Limits". Checked before decoding.
  int64_t maxPixels = 40'000'000;
  // Turn the pixels as the EXIF Orientation tag says; false: as stored.
  bool applyOrientation = true;
};
// The options the registry gives: "max-pixels" and "orientation" (apply|ignore).
DecodeOptions decodeOptionsFrom(const ParamSet& params);

// What a decode noticed beside the pixels.
struct DecodeNotes {
  int orientation = 0;    // the file's EXIF Orientation, 1..8; 0: none or malformed
  bool oriented = false;  // the pixels were turned (a tag of 2..8 and applyOrientation)
  std::string warning;    // one line (malformed EXIF, ignored) or ""; none when ignoring
};

struct ImageInfo {
  std::string format;  // "png", "jpeg", "bmp", "gif", "tga", "pnm", "psd", "hdr", "pic"
  int width = 0;       // as stored in the file
  int height = 0;
  int channels = 0;  // channels stored in the file (1..4)
  bool is16Bit = false;
  int orientation = 0;   // EXIF Orientation tag (exif.h): 1..8; 0: none or malformed
  int displayWidth = 0;  // the size a viewer shows: width and height swapped for 5..8
  int displayHeight = 0;
  std::string exifWarning;  // malformed EXIF, ignored (one line), or ""
};

// Reads a whole file into memory. NotFound / IoError (directory, unreadable).
Result<std::vector<uint8_t>> readFileBytes(const std::string& path);
Status writeFileBytes(const std::string& path, const std::vector<uint8_t>& bytes);

// Header inspection only: never decodes pixels (reads the EXIF orientation).
Result<ImageInfo> probeImage(const uint8_t* data, size_t size);

// Full decode to RGBA8 (16-bit PNGs are reduced to 8 bits by stb), turned as
// the EXIF orientation says unless options.applyOrientation is false. notes
// (optional) receives the orientation and the warning.
Result<ImageRGBA8> decodeImage(const uint8_t* data, size_t size, const DecodeOptions& options = {},
                               DecodeNotes* notes = nullptr);
// Decode a file: error messages are prefixed with the path (warnings are not).
Result<ImageRGBA8> loadImageFile(const std::string& path, const DecodeOptions& options = {},
                                 DecodeNotes* notes = nullptr);

// Grey or label maps: decode to one integer per pixel (16-bit PNGs keep
// their 16 bits; colour images are reduced to a packed 0xRRGGBB key, so a
// painted colour map also works as a label map). Oriented as decodeImage.
Result<IntImage> decodeIntImage(const uint8_t* data, size_t size, const DecodeOptions& options = {},
                                DecodeNotes* notes = nullptr);
// Decode a label or feature map file: messages are prefixed with the path.
Result<IntImage> loadIntImageFile(const std::string& path, const DecodeOptions& options = {},
                                  DecodeNotes* notes = nullptr);

// PNG encoding (deterministic bytes for the same pixels).
std::vector<uint8_t> encodePngRGBA(const ImageRGBA8& img);
// Grey pictures; one of only 0 and 255 (a black-and-white result) is written
// with 1 bit per pixel, anything else with 8.
std::vector<uint8_t> encodePngGray8(int width, int height, const std::vector<uint8_t>& grey);
// 16-bit greyscale PNG; used for label images (ids up to 65535).
std::vector<uint8_t> encodePngGray16(int width, int height, const std::vector<uint16_t>& values);

}  // namespace wt
