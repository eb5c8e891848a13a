// postprocess.cpp - section 5 of Xu & Kaplan 2008. See postprocess.h.
#include "wholetone/threshold/postprocess.h"

#include "wholetone/threshold/edge_lines.h"
#include "wholetone/threshold/morphology.h"
#include "wholetone/vector/raster.h"

namespace wt {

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
  return out;
}

std::vector<uint8_t> picturePng(const Picture& p) {
  Bitmap raster = p.bitmap;
  drawStrokes(raster, p.lines, p.lineWidth, 1.0);
  return encodeBitmapPng(raster);
}

Result<std::string> pictureSvg(const Picture& p, const ParamSet& params) {
  // Vectorisation (section 5, last paragraph; Selinger 2003).
  auto tr = traceBitmap(p.bitmap, traceOptionsFromParams(params));
  if (!tr) return tr.status();
  return writeSvg(tr.value(), svgOptionsFromParams(params), p.lines);
}

}  // namespace wt
