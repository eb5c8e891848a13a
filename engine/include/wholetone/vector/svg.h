// svg.h - SVG output of a tracing (Selinger 2003 outlines; Xu & Kaplan 2008
// section 5 "we vectorize the binary image"), with optional edge-line
// strokes (section 5, edge_lines.h).
//
// The document is self-contained: no external references, no scripts, no
// styles; well-formed XML. viewBox is the bitmap size in pixels; width and
// height are pixels too, or millimetres when a physical width is given.
// Fills: black paths, one <path> per connected shape (its outline and its
// holes) or all in one compound path; fill-rule evenodd or nonzero (the
// tracer orients holes opposite to outlines, so both render alike).
// Numbers are compact: coordinates in tenths of a pixel as integers under a
// scale(.1) transform, relative commands, repeated command letters omitted,
// no separator before a minus sign (potrace's own size tricks).
//
// Complexity: O(total segments) time and output size.
// Bad input: a tracing with a parent index out of range, or a negative or
// non-finite physical width, gives InvalidArgument.
#pragma once

#include <string>
#include <vector>

#include "wholetone/core/status.h"
#include "wholetone/vector/trace.h"

namespace wt {

enum class FillRule { EvenOdd, NonZero };

// A stroked line (an edge line of edge_lines.h), drawn black or white.
struct StrokedOutline {
  Outline outline;
  bool white = false;  // true: white line (drawn inside black areas)
};

struct SvgOptions {
  FillRule fillRule = FillRule::EvenOdd;
  bool compound = false;         // one <path> for every fill
  double physicalWidthMm = 0;    // 0: width/height in pixels
  double lineWidth = 1.5;        // stroke width (pixels) of the strokes
  bool whiteBackground = false;  // a white rectangle under the fills
};

// Reads fill-rule, compound-path, physical-width (group "trace") and
// line-width (group "post").
SvgOptions svgOptionsFromParams(const ParamSet& params);

Result<std::string> writeSvg(const Tracing& tracing, const SvgOptions& options,
                             const std::vector<StrokedOutline>& strokes = {});

}  // namespace wt
