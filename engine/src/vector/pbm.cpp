// pbm.cpp - portable bitmap (PBM) I/O. See vector/pbm.h.
#include "wholetone/vector/pbm.h"

#include <cstring>
#include <string>

namespace wt {

std::vector<uint8_t> encodePbm(const Bitmap& bm) {
  std::string head = "P4\n" + std::to_string(bm.width) + " " + std::to_string(bm.height) + "\n";
  std::vector<uint8_t> out(head.begin(), head.end());
  const size_t rowBytes = (size_t(bm.width) + 7) / 8;
  size_t base = out.size();
  out.resize(base + rowBytes * size_t(bm.height), 0);
  for (int y = 0; y < bm.height; ++y) {
    uint8_t* row = &out[base + size_t(y) * rowBytes];
    const uint8_t* src = &bm.bits[size_t(y) * size_t(bm.width)];
    for (int x = 0; x < bm.width; ++x)
      if (src[x]) row[x >> 3] |= uint8_t(0x80 >> (x & 7));
  }
  return out;
}

bool looksLikePbm(const std::vector<uint8_t>& b) {
  return b.size() >= 2 && b[0] == 'P' && (b[1] == '4' || b[1] == '1');
}

Result<Bitmap> decodePbm(const std::vector<uint8_t>& b, int64_t maxPixels) {
  if (!looksLikePbm(b)) return badData("not a PBM file (P1/P4)");
  const bool plain = b[1] == '1';
  size_t pos = 2;
  auto skipSpace = [&]() {
    while (pos < b.size()) {
      if (b[pos] == '#') {
        while (pos < b.size() && b[pos] != '\n') ++pos;
      } else if (b[pos] == ' ' || b[pos] == '\t' || b[pos] == '\n' || b[pos] == '\r') {
        ++pos;
      } else {
        break;
      }
    }
  };
  auto readInt = [&](int64_t& v) {
    skipSpace();
    if (pos >= b.size() || b[pos] < '0' || b[pos] > '9') return false;
    v = 0;
    while (pos < b.size() && b[pos] >= '0' && b[pos] <= '9') {
      v = v * 10 + (b[pos] - '0');
      if (v > (int64_t(1) << 30)) return false;
      ++pos;
    }
    return true;
  };
  int64_t w = 0, h = 0;
  if (!readInt(w) || !readInt(h) || w <= 0 || h <= 0) return badData("PBM: bad header");
  if (w * h > maxPixels)
    return tooLarge("PBM: " + std::to_string(w) + "x" + std::to_string(h) + " exceeds max-pixels " +
                    std::to_string(maxPixels));
  Bitmap bm;
  bm.width = int(w), bm.height = int(h);
  bm.bits.assign(bm.size(), 0);
  if (plain) {
    for (size_t i = 0; i < bm.size(); ++i) {
      skipSpace();
      if (pos >= b.size() || (b[pos] != '0' && b[pos] != '1')) return badData("PBM: truncated");
      bm.bits[i] = b[pos++] == '1';
    }
    return bm;
  }
  ++pos;  // the single whitespace after the height
  const size_t rowBytes = (size_t(w) + 7) / 8;
  if (pos > b.size() || b.size() - pos < rowBytes * size_t(h)) return badData("PBM: truncated");
  // Unpack eight pixels per input byte through a table.
  uint64_t lut[256];
  for (int v = 0; v < 256; ++v) {
    uint8_t px[8];
    for (int k = 0; k < 8; ++k) px[k] = (v >> (7 - k)) & 1;
    std::memcpy(&lut[v], px, 8);
  }
  const size_t full = size_t(w) / 8;
  for (int y = 0; y < bm.height; ++y) {
    const uint8_t* row = &b[pos + size_t(y) * rowBytes];
    uint8_t* dst = &bm.bits[size_t(y) * size_t(w)];
    for (size_t k = 0; k < full; ++k) std::memcpy(dst + 8 * k, &lut[row[k]], 8);
    for (int x = int(8 * full); x < bm.width; ++x) dst[x] = (row[x >> 3] >> (7 - (x & 7))) & 1;
  }
  return bm;
}

}  // namespace wt
