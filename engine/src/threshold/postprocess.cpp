// postprocess.cpp - section 5 of Xu & Kaplan 2008. See postprocess.h.
#include "wholetone/threshold/postprocess.h"

#include <algorithm>
#include <cmath>

#include "wholetone/core/image_io.h"
#include "wholetone/threshold/edge_lines.h"
#include "wholetone/threshold/morphology.h"
#include "wholetone/vector/raster.h"

namespace wt {

namespace {

// The tracer's options; with "connect" on, corners are kept (alphamax 0):
// the curve smoothing can cut sub-pixel slivers of the chosen colour off at
// the picture's edge and at corners, which would be loose pieces under a
// cutter (the rsvg-convert check of tests/unit/threshold/test_connect.cpp).
TraceOptions traceOptionsFor(const ParamSet& params) {
  TraceOptions o = traceOptionsFromParams(params);
  if (params.getChoice("connect") != "none") o.alphaMax = 0;
  return o;
}

}  // namespace

Result<Picture> postProcess(const LabelImage& labels, const RegionGraph& g,
                            const std::vector<uint8_t>& assignment,
                            const std::vector<int8_t>& fixedMask, const ParamSet& params) {
  Picture out;
  // Graph OPEN / CLOSE over participating neighbours (section 5, first paragraph).
  auto morph = applyGraphMorphology(g, assignment, fixedMask, morphologyOptionsFromParams(params));
  if (!morph) return morph.status();
  out.black = morph.take();
  // Lines for edges the optimiser left without contrast (section 5, second paragraph).
  const TraceOptions traceOpt = traceOptionsFromParams(params);
  WT_RETURN_IF_ERROR(validateTraceOptions(traceOpt));
  if (params.get("edge-lines") < 1) {
    auto chains = findEdgeChains(labels, g, out.black, params.get("edge-lines"));
    if (!chains) return chains.status();
    out.lines = fitEdgeLines(chains.value(), traceOpt);
  }
  out.lineWidth = params.get("line-width");
  auto bitmap = renderRegions(labels, out.black);
  if (!bitmap) return bitmap.status();
  out.bitmap = bitmap.take();
  // Material that holds together (issue 19): one piece of the chosen colour.
  auto connect = connectOptionsFromParams(params, labels.width, labels.height);
  if (!connect) return connect.status();
  if (connect.value().colour != ConnectColour::None) {
    if (!out.lines.empty()) {
      drawStrokes(out.bitmap, out.lines, out.lineWidth, 1.0);
      out.lines.clear();
    }
    std::vector<float> tone(labels.size());
    for (size_t i = 0; i < labels.size(); ++i)
      tone[i] = std::min(1.f, std::max(0.f, g.lab[size_t(labels.labels[i])].L / 100.f));
    auto joined = connectBitmap(out.bitmap, tone, connect.value(), &labels);
    if (!joined) return joined.status();
    out.connect = joined.take();
  }
  return out;
}

std::vector<uint8_t> picturePng(const Picture& p) {
  Bitmap raster = p.bitmap;
  drawStrokes(raster, p.lines, p.lineWidth, 1.0);
  return encodeBitmapPng(raster);
}

Result<std::string> pictureSvg(const Picture& p, const ParamSet& params) {
  // Vectorisation (section 5, last paragraph; Selinger 2003).
  auto tr = traceBitmap(p.bitmap, traceOptionsFor(params));
  if (!tr) return tr.status();
  return writeSvg(tr.value(), svgOptionsFromParams(params), p.lines);
}

namespace {

// Source pixels to the out size: every point of the outline times (sx, sy).
void scaleOutline(Outline& o, double sx, double sy) {
  o.start.x *= sx, o.start.y *= sy;
  for (Segment& s : o.segments)
    for (Point2& c : s.c) c.x *= sx, c.y *= sy;
}

Status checkPicture(const Picture& p) {
  if (p.bitmap.width <= 0 || p.bitmap.height <= 0 || p.bitmap.bits.size() != p.bitmap.size())
    return invalidArgument("picture: no bitmap to export");
  return Status::ok();
}

}  // namespace

Result<std::vector<uint8_t>> picturePngAt(const Picture& p, const ParamSet& params, int outW,
                                          int outH) {
  WT_RETURN_IF_ERROR(checkOutputSize(outW, outH));
  WT_RETURN_IF_ERROR(checkPicture(p));
  auto tr = traceBitmap(p.bitmap, traceOptionsFor(params));
  if (!tr) return tr.status();
  RenderOptions ro;
  ro.rule = svgOptionsFromParams(params).fillRule;
  ro.antialias = params.getBool("antialias");
  ro.lineWidth = p.lineWidth;
  auto grey = renderTracingGrey(tr.value(), p.lines, outW, outH, ro);
  if (!grey) return grey.status();
  return encodePngGray8(outW, outH, grey.value());
}

Result<std::string> pictureSvgAt(const Picture& p, const ParamSet& params, int outW, int outH) {
  WT_RETURN_IF_ERROR(checkOutputSize(outW, outH));
  WT_RETURN_IF_ERROR(checkPicture(p));
  auto traced = traceBitmap(p.bitmap, traceOptionsFor(params));
  if (!traced) return traced.status();
  Tracing tr = traced.take();
  const double sx = double(outW) / p.bitmap.width, sy = double(outH) / p.bitmap.height;
  SvgOptions so = svgOptionsFromParams(params);
  so.millimetreCoordinates = true;
  std::vector<StrokedOutline> lines = p.lines;
  // At the bitmap's own size the factors are exactly 1 and nothing moves.
  if (sx != 1 || sy != 1) {
    for (TracedPath& tp : tr.paths) scaleOutline(tp.outline, sx, sy);
    for (StrokedOutline& l : lines) scaleOutline(l.outline, sx, sy);
    so.lineWidth *= std::sqrt(sx * sy);
  }
  tr.width = outW, tr.height = outH;
  return writeSvg(tr, so, lines);
}

}  // namespace wt
