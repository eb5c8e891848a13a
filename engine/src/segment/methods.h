// methods.h - internal: the individual segmenters behind segment()
// (segment.h). Not a public header: callers go through segment(), which
// validates the photo, dispatches on "method", times the run and enforces the
// common contract (dense ids, 4-connected regions) with relabelConnected().
//
// Each function may return labels that are not yet dense or 4-connected;
// segment() relabels. Each must accept any photo of at least one pixel.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "wholetone/core/image_io.h"
#include "wholetone/core/params.h"
#include "wholetone/core/status.h"

namespace wt::detail {

// Felzenszwalb & Huttenlocher 2004 graph segmentation (fh.cpp).
Result<LabelImage> segmentFh(const ImageRGBA8& photo, const ParamSet& params);
// SLIC / SLICO, Achanta et al. 2012 (slic.cpp).
Result<LabelImage> segmentSlic(const ImageRGBA8& photo, const ParamSet& params, bool slico);

// The photo composited over white as 3 interleaved floats per pixel in
// [0, 255] (alpha handling shared by the segmenters that work in sRGB).
void compositeRgbFloat(const ImageRGBA8& photo, std::vector<float>& rgb3);

// CIELAB planes of the photo (alpha over white as color.h does), fast: the
// cube root of CIELAB's f() comes from an 8192-step table with linear
// interpolation (values within 1e-3 of color.h's toLab; deterministic, only
// + - * / on floats). About 8x faster than toLab on photos.
void labPlanes(const ImageRGBA8& photo, std::vector<float>& L, std::vector<float>& A,
               std::vector<float>& B);

// The progress hook of the segment() call running on this thread (segment.h
// SegmentProgress; set by segment() for its duration, so the segmenters keep
// their (photo, params) signature). The long loops (mean shift's filtering,
// QuickShift's density and links) report how far they are, in [0, 1]; it
// never changes a result. Cheap when no hook is set.
void reportSegmentProgress(double done);
class SegmentProgressScope {
 public:
  explicit SegmentProgressScope(const std::function<void(double)>* hook);
  ~SegmentProgressScope();
  SegmentProgressScope(const SegmentProgressScope&) = delete;
  SegmentProgressScope& operator=(const SegmentProgressScope&) = delete;

 private:
  const std::function<void(double)>* previous_;
};

}  // namespace wt::detail
