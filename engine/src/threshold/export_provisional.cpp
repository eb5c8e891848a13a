// PROVISIONAL: nearest-neighbour stand-ins, replaced by the export branch.
#include "wholetone/core/image_io.h"
#include "wholetone/threshold/postprocess.h"

namespace wt {
Result<std::vector<uint8_t>> picturePngAt(const Picture& p, const ParamSet&, int outW, int outH) {
  std::vector<uint8_t> g(size_t(outW) * size_t(outH));
  for (int y = 0; y < outH; ++y)
    for (int x = 0; x < outW; ++x) {
      int sx = int(int64_t(x) * p.bitmap.width / outW),
          sy = int(int64_t(y) * p.bitmap.height / outH);
      g[size_t(y) * size_t(outW) + size_t(x)] =
          p.bitmap.bits[size_t(sy) * size_t(p.bitmap.width) + size_t(sx)] ? 0 : 255;
    }
  return encodePngGray8(outW, outH, g);
}
Result<std::string> pictureSvgAt(const Picture& p, const ParamSet& params, int, int) {
  return pictureSvg(p, params);
}
}  // namespace wt
