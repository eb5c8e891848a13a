// svg.h - SVG output, the one writer: a tracing (Selinger 2003 outlines; Xu &
// Kaplan 2008 section 5 "we vectorize the binary image") with optional
// edge-line strokes (section 5, edge_lines.h), and coloured polygons over an
// embedded background (the region abstraction's shapes, GI 2020 section 4).
//
// The document is self-contained: no external references, no scripts, no
// styles; well-formed XML. viewBox is the bitmap size in pixels; width and
// height are pixels too, or millimetres when a physical width is given; the
// exports at a print size (millimetreCoordinates) write the viewBox and the
// coordinates in millimetres as well.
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

#include "wholetone/core/color.h"
#include "wholetone/core/image.h"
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
  // With physicalWidthMm > 0: false keeps the coordinates and the viewBox in
  // pixels (width and height in mm); true writes them in millimetres too,
  // in hundredths of a millimetre under scale(.01) (the exports at a print
  // size, threshold/postprocess.h pictureSvgAt).
  bool millimetreCoordinates = false;
};

// Reads fill-rule, compound-path, physical-width, svg-background (group "trace") and
// line-width (group "post").
SvgOptions svgOptionsFromParams(const ParamSet& params);

Result<std::string> writeSvg(const Tracing& tracing, const SvgOptions& options,
                             const std::vector<StrokedOutline>& strokes = {});

// Coloured polygons (the region abstraction's rdp and fourier shapes,
// abstract/styles.h) and coloured outlines (its flat-colour styles,
// vector/planar.h): each fill is a set of closed contours (outer boundaries
// and holes, even-odd; the last point is not repeated) and closed outlines
// (curves, as the tracer's) in one colour, drawn in the order given, over a
// rect of `fallback` colour and, when `background` has pixels, that image
// embedded as a PNG data URI at 1/scale resolution (box-downscaled; viewers
// interpolate it) stretched over the whole document. Path data as above:
// tenths of a pixel under scale(.1), relative commands; with
// physicalWidthMm > 0 the document, its viewBox and the coordinates are in
// millimetres (the width given, the height by the aspect; hundredths of a
// millimetre under scale(.01)). Contours of fewer than 2 points are skipped.
struct SvgFill {
  Rgb8 colour;
  std::vector<std::vector<Point2>> contours;
  std::vector<Outline> outlines;
};
std::string writeFillsSvg(int width, int height, const std::vector<SvgFill>& fills,
                          const ImageRGBA8& background, int backgroundScale, Rgb8 fallback,
                          double physicalWidthMm = 0);

}  // namespace wt
