// exif.h - the EXIF Orientation tag: read it from a file's bytes, and turn
// an image the way it says, so a photo is used as a viewer shows it.
//
// What it does: phones and cameras store the sensor's pixels as they came and
// record in a tag how to turn them for display (a portrait photo is usually a
// landscape pixel grid with orientation 6). readExifOrientation finds the
// tag; orientPixels32 / applyOrientation give the displayed image. The decoder
// (image_io.h) does both, unless DecodeOptions::applyOrientation is false
// (the registry's `orientation ignore`).
//
// Format facts (EXIF 2.32 / CIPA DC-008, TIFF 6.0):
//  - JPEG: an APP1 segment (FF E1, 2-byte big-endian length including
//    itself) whose data starts with "Exif\0\0"; the rest of the segment is a
//    TIFF block. Only segments before the first SOS are searched (metadata
//    precedes the image data), and only the first Exif APP1 is read (an APP1
//    can also hold XMP, "http://ns.adobe.com/xap/1.0/\0", skipped).
//  - PNG: an `eXIf` chunk (PNG 3rd edition; before the first IDAT, as
//    browsers read it) whose data is the TIFF block itself, with no "Exif"
//    prefix. Its CRC is checked; a chunk with a bad CRC is ignored.
//  - The TIFF block: "II" (little-endian) or "MM" (big-endian), the number
//    42, the 32-bit offset of IFD0 (offsets count from the block's start).
//    An IFD is a 16-bit entry count, 12-byte entries (tag, type, count,
//    value or offset) and the 32-bit offset of the next IFD (0: none).
//    Orientation is IFD0's tag 0x0112, type SHORT (3), count 1, the value in
//    the entry's first two value bytes.
//  - The 8 values, as (stored pixel -> what the viewer shows):
//      1 as stored            2 mirrored left-right   3 turned 180 degrees
//      4 mirrored top-bottom  5 transposed (mirror about the main diagonal)
//      6 turned 90 degrees clockwise  7 transverse (mirror about the anti-diagonal)
//      8 turned 90 degrees counter-clockwise
//    5 to 8 swap width and height.
//  Other formats (BMP, GIF, TGA, PNM, PSD) carry no orientation: 0.
//
// Only what is needed is parsed: the JPEG marker chain up to SOS or the PNG
// chunk chain up to IDAT (each step advances by the segment's length), and
// IFD0's entries. The next-IFD links are followed only to notice a chain that
// loops (at most 16 IFDs, 6 bytes read each); sub-IFDs and values stored
// elsewhere are never read. Complexity: O(segments before the image data +
// IFD0 entries); nothing is allocated but a warning's text. Turning: one
// pass, O(width * height), into the displayed image (the decoder writes it
// straight from its own buffer, so no extra copy); at 4000 x 3000 about 15 ms
// of CPU for 5..8 and 5 ms for 2..4, against 125 ms to decode the JPEG.
//
// Failure contract: malformed EXIF never fails a decode. A truncated segment
// or chunk, an IFD offset past the end of the block, an entry count the block
// cannot hold, an IFD chain that loops, an Orientation tag of the wrong type
// or count, or a value of 0 or 9 and above gives orientation 0 (the pixels are
// used as stored) and one line in `warning` ("EXIF orientation ignored, pixels
// used as stored: ..."). No crash, no unbounded loop, no large allocation. This is
// stricter than Chromium in two cases (tests/e2e/exif.test.mjs checks that
// it agrees on the well-formed fixtures): Chromium still applies an
// Orientation found in an IFD0 whose entry count runs past the block, or whose
// next-IFD chain loops; a block whose structure lies is not trusted here.
//
// Orientation of label and feature maps: the decoder applies the tag to every
// image it reads, photos and integer maps alike (decodeIntImage), so a map
// made over the displayed photo lines up with it, and `ignore` takes every
// file as stored. (A map without EXIF, e.g. a PNG painted in the studio over
// the displayed photo, is used as it is.)
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "wholetone/core/image.h"

namespace wt {

struct ExifOrientation {
  int value = 0;        // 1..8; 0: no tag, or malformed (see warning)
  std::string warning;  // one line when malformed EXIF was ignored, else ""
};

// The Orientation tag of an encoded image (JPEG or PNG; other formats: 0).
ExifOrientation readExifOrientation(const uint8_t* data, size_t size);
// The same from a TIFF block ("II*\0" / "MM\0*" ...): what follows "Exif\0\0"
// in a JPEG APP1 segment, or a PNG eXIf chunk's data.
ExifOrientation readTiffOrientation(const uint8_t* tiff, size_t size);

// A short description of a value ("turned 90 degrees clockwise", ...);
// "none" for 0.
const char* orientationName(int orientation);
// True for 5..8, whose displayed image has width and height swapped.
inline bool orientationSwapsAxes(int orientation) { return orientation >= 5 && orientation <= 8; }
// The displayed size of a stored width x height image.
void orientedSize(int orientation, int width, int height, int& outWidth, int& outHeight);

// Writes the displayed image of a stored width x height image of 4-byte
// pixels (RGBA8, or int32 values) from src to dst, which holds width*height
// pixels and does not overlap src. Orientation 0 or 1 copies. One pass over
// the pixels; 5..8 go tile by tile (a blocked transpose, cache-friendly).
void orientPixels32(const void* src, int width, int height, int orientation, void* dst);

// The displayed image (a copy turned as orientation says; 0 or 1: as is).
ImageRGBA8 applyOrientation(const ImageRGBA8& img, int orientation);
IntImage applyOrientation(const IntImage& img, int orientation);

// The CRC-32 of PNG chunks (ISO 3309 / ITU-T V.42), over type and data.
uint32_t pngCrc32(const uint8_t* data, size_t size, uint32_t crc = 0);

}  // namespace wt
