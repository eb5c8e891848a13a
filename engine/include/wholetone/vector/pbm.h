// pbm.h - portable bitmap (PBM) I/O, the format potrace reads, so `wholetone
// trace` takes the same input as potrace and benchmarks can feed both.
// encodePbm writes binary P4; decodePbm reads P4 and plain P1 (BadData on
// anything else or truncation; TooLarge above maxPixels). O(W*H).
#pragma once

#include <cstdint>
#include <vector>

#include "wholetone/core/status.h"
#include "wholetone/vector/trace.h"

namespace wt {

std::vector<uint8_t> encodePbm(const Bitmap& bm);
bool looksLikePbm(const std::vector<uint8_t>& bytes);
Result<Bitmap> decodePbm(const std::vector<uint8_t>& bytes, int64_t maxPixels);

}  // namespace wt
