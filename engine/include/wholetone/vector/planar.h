// planar.h - a flat-colour picture (the region abstraction's modal, bw and
// palette styles, GI 2020 sections 3.3 and 4, abstract/styles.h) as a planar
// map of smooth shared boundaries, so that it can be exported at any size
// (issue 15: a working-size result at the photo's full size) with smooth
// rather than blocky region boundaries.
//
// Boundaries: the pixel cracks between pixels of different colours and
// along the image border form a graph; its junctions are the lattice
// vertices where three or more cracks meet, and the image's four corners.
// Each chain of cracks from junction to junction (or closed loop without
// one) is smoothed once with the tracer's stages 2.2-2.4 (trace.h
// fitLatticePath: optimal polygon, vertex adjustment, corners and Beziers,
// curve optimisation; the "trace" options alphamax and opttolerance), with
// its two ends fixed on their junctions; chains along the border stay
// straight. The colours on the two sides of a chain share that one curve,
// so the smoothed regions tile the picture without gaps or overlaps. (Two
// curves can still cross where a region is about one pixel thin: there a
// few output pixels take a clamped mix of the colours around.) Colours are
// the picture's own (exact 24-bit values; alpha is ignored); regions of one
// colour that touch merge, as they do in the picture.
//
// Raster (rasterizeColourMap): each chain carries the difference between
// the colours on its two sides, and the scanline accumulator of raster.h
// sums them along each row, so a pixel gets sum(coverage_i * colour_i) over
// the colours, each coverage the exact area of the pixel square (antialias)
// or 0/1 at the pixel centre. The colours of a partition sum to the pixel,
// so no drawing order is needed and nothing of a background shows through.
// Values are clamped to [0, 255] and rounded; alpha is 255.
// SVG (colourMapSvg): one path per colour whose loops are assembled from the
// chains (each chain forward for the colour on its right and reversed for
// the colour on its left: the same control points, so the paths abut
// exactly), drawn largest area first, over the picture itself embedded at
// half resolution: a viewer anti-aliases each path on its own, and where two
// abutting paths leave a faint seam, what shows through is the picture's
// own colour there, not white.
//
// Coordinates: pixel (x, y) covers [x, x+1] x [y, y+1]; outputs map (x, y)
// to (x * outW / W, y * outH / H).
// Complexity: vectorising O(W*H) plus the tracer's cost per chain; raster
// O(output pixels + flattened edges * rows they span); SVG O(segments).
// Memory: 4 bytes per source pixel (colour index) and a byte per crack while
// vectorising; the raster's RGBA output plus 3 doubles per output column
// and the flattened chains (no supersampled or per-region buffer).
// Bad input: a picture without pixels or whose buffer does not match its
// size, trace options out of range: InvalidArgument; output sizes as
// raster.h checkOutputSize.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wholetone/core/color.h"
#include "wholetone/core/image.h"
#include "wholetone/core/status.h"
#include "wholetone/vector/trace.h"

namespace wt {

struct ColourChain {
  Outline outline;  // source pixel coordinates; open chains end on junctions
  // Colour indices on the left and the right of the chain as drawn on
  // screen (y down), walking from its start; -1 outside the image.
  int left = -1, right = -1;
};

struct ColourMapVector {
  int width = 0, height = 0;
  std::vector<Rgb8> colours;  // distinct colours, by 24-bit value
  std::vector<int64_t> area;  // pixels of each colour
  std::vector<ColourChain> chains;
};

Result<ColourMapVector> vectorizeColourMap(const ImageRGBA8& picture, const TraceOptions& o);

// The map at outW x outH, RGBA.
Result<ImageRGBA8> rasterizeColourMap(const ColourMapVector& map, int outW, int outH,
                                      bool antialias);

// The map at outW x outH as a standalone SVG (vector/svg.h writeFillsSvg):
// pixels of the out size, or millimetres when physicalWidthMm > 0; the
// underlay (normally the picture that was vectorised; may be empty) at half
// resolution.
Result<std::string> colourMapSvg(const ColourMapVector& map, int outW, int outH,
                                 const ImageRGBA8& underlay, double physicalWidthMm = 0);

// An outline walked the other way (same points and control points).
Outline reverseOutline(const Outline& o);

}  // namespace wt
