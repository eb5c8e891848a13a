// image.h - the image types every stage passes along.
//
// ImageRGBA8 is what decoding gives (8-bit sRGB, 4 channels, row-major, no
// padding). LabImage holds CIELAB (D65) floats, one Lab triple per pixel.
// LabelImage is the output of every segmenter: dense ids 0..numRegions-1.
// IntImage is a grey or label map (one integer per pixel): feature maps,
// label PNGs. Decoding and encoding are in image_io.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace wt {

struct ImageRGBA8 {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  // width*height*4, RGBA
  size_t size() const { return size_t(width) * size_t(height); }
};

struct Lab {
  float L = 0, a = 0, b = 0;
};

struct LabImage {
  int width = 0;
  int height = 0;
  std::vector<Lab> pixels;  // width*height
  size_t size() const { return size_t(width) * size_t(height); }
};

struct LabelImage {
  int width = 0;
  int height = 0;
  int numRegions = 0;
  std::vector<int32_t> labels;  // width*height, ids 0..numRegions-1
  size_t size() const { return size_t(width) * size_t(height); }
};

// Grey or label maps: one integer per pixel (decodeIntImage in image_io.h).
struct IntImage {
  int width = 0;
  int height = 0;
  std::vector<int32_t> values;
};

}  // namespace wt
