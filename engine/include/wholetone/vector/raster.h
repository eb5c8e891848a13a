// raster.h - raster export of the binary result (Xu & Kaplan 2008 section 5:
// "render every pixel in S_i using colour b_i", and the vectorised result):
// either the bitmap itself scaled by nearest neighbour, or the traced
// outlines rasterised at any scale (a scanline filler of the Bezier paths,
// which also lets tests check the tracer against its input), optionally
// with edge lines drawn on top in their colour and width; and the exports
// at an output size (issue 15: the photo's full size from a working-size
// result), with or without anti-aliasing, through the scanline coverage
// primitives below that the abstraction styles use too (abstract/styles.h,
// vector/planar.h).
//
// Sampling of scaleBitmap / rasterizeTracing / drawStrokes: an output pixel
// is black when its centre is inside the fill (even-odd or non-zero
// winding); strokes cover the pixels whose centre is within half the line
// width of the line. Curves are flattened to within 0.05 output pixels.
//
// Sampling of the exports (renderTracingGrey, ScanlineAccumulator,
// StrokeCoverage). Source coordinates map to output pixels by x * sx,
// y * sy with sx = outW / W and sy = outH / H (not one uniform scale: a
// working copy is round(W*s) x round(H*s)); curves are flattened after the
// mapping (Beziers are affine invariant), to within 0.05 output pixels.
//  - Fills, anti-aliased: exact area coverage of the box pixel. For every
//    flattened edge and every pixel row it crosses, the signed area between
//    the edge and the row's right end is accumulated per cell (the
//    accumulation rasteriser of font-rs / stb_truetype 2: two cells per
//    row piece plus an even share for the cells it runs across), and a
//    running sum along the row gives each pixel's integral of the winding
//    number over its square. Coverage is then min(1, |w|) (non-zero) or
//    |w| folded into [0, 1] with period 2 (even-odd). This is exact for
//    shapes whose boundaries do not cross (the tracer's outlines: holes
//    oriented against their outer paths) and FreeType's approximation where
//    they do. No supersampling: per row, one accumulator of (width + 2)
//    doubles per channel.
//  - Fills, hard: the winding number at the pixel centre, exactly as
//    rasterizeTracing (crossings with the centre line y + 0.5; a pixel is
//    inside from ceil(x - 0.5)), so both paths agree at scale 1.
//  - Strokes (edge lines; round caps and joins), anti-aliased: each
//    segment of the flattened line whose nearest point is at distance d
//    from the pixel centre gives coverage A(d - r) - A(d + r), with r the
//    half width and A(t) the exact area of the pixel square beyond a
//    straight line at distance t from its centre, whose normal is the
//    segment's normal (or, past the segment's ends, the direction from the
//    end to the pixel centre); the pixel takes the largest over the
//    segments, so joins are not darkened twice. Exact for a straight stroke
//    at any angle; the usual distance approximation at caps and tight bends
//    (coarse only for lines thinner than a pixel). Hard strokes: the centre
//    within r of the line (drawStrokes' rule). Black strokes are composited
//    over the fill, then white strokes over both (the SVG's order).
//  - Layers (paintLayers): each layer's coverage as for fills (even-odd),
//    composited "over" front to back with the parts of a row already
//    covered skipped.
//  - The value written is round(255 * grey) (or of each channel). Sorts are
//    stable (ties keep their order), and only IEEE double operations are
//    used (+ - * /, sqrt, floor, ceil, fmod, all exactly rounded; the build
//    has no fused multiply-add), so native and wasm give the same bytes.
// Line widths scale by sqrt(sx * sy) (sx and sy of an export differ by
// less than one pixel in the whole image).
//
// Complexity: O(output pixels + flattened edges * scanlines they span) time
// (measured natively: a 4000 x 3000 grey export in about 0.2 s of
// rendering and 0.1-0.2 s of PNG encoding).
// Memory: the old functions O(output pixels + flattened edges + crossings);
// the exports O(output pixels) bytes for the result (one byte per pixel for
// renderTracingGrey), O(flattened edges) for the edge lists and
// O(output width) per row of scanline state: no supersampled buffer.
// Bad input: a scale <= 0, non-finite, or an output above 400 megapixels
// gives InvalidArgument / TooLarge; so do output sizes that are not whole
// numbers >= 1 (checkOutputSize).
#pragma once

#include <functional>
#include <vector>

#include "wholetone/core/color.h"
#include "wholetone/core/image.h"
#include "wholetone/core/status.h"
#include "wholetone/vector/svg.h"
#include "wholetone/vector/trace.h"

namespace wt {

// The thresholded picture itself: pixel black when its region is black
// (labels must be in range of `black`, else InvalidArgument).
Result<Bitmap> renderRegions(const LabelImage& labels, const std::vector<uint8_t>& black);

// Nearest-neighbour scaling of a bitmap (scale 1: a copy).
Result<Bitmap> scaleBitmap(const Bitmap& bm, double scale);

// The fills of a tracing at `scale` (output size round(W*scale) x round(H*scale)).
Result<Bitmap> rasterizeTracing(const Tracing& tr, double scale, FillRule rule);

// Draws strokes (in source pixel coordinates, width in source pixels) onto
// a bitmap that is `scale` times the source size.
void drawStrokes(Bitmap& out, const std::vector<StrokedOutline>& strokes, double lineWidth,
                 double scale);

// Grey PNG of a bitmap: black 0, white 255.
std::vector<uint8_t> encodeBitmapPng(const Bitmap& bm);

// ---- exports at an output size ------------------------------------------------

// An export's size: width and height whole numbers >= 1 (NaN, infinities,
// fractions, 0 and negatives give InvalidArgument naming the size) and at
// most 400 megapixels in all (TooLarge). Doubles, so that callers holding
// JavaScript numbers or parsed text get the same messages.
Status checkOutputSize(double width, double height);

// Appends the points of an outline mapped by (x * sx, y * sy) and flattened
// (curves to within 0.05 output pixels); the first point is the start.
void flattenOutline(const Outline& o, double sx, double sy, std::vector<Point2>& pts);

// Scan conversion of straight edges (output pixel coordinates) into a
// window of the output, columns [x0, x0 + width) and rows [y0, y0 + height),
// with C values per edge (1: a winding number; 3: an RGB jump). Crossing
// an edge in +x adds its value when the edge runs down (+y) and subtracts
// it when it runs up, so a closed outline carrying 1 gives its winding
// number and the boundaries of a partition carrying colour differences give
// the colour (vector/planar.h). sweep() calls row(y, v) for each row of the
// window from the top, v[x * C + c] for the window's columns: with
// antialiasing, the integral of that sum over the pixel's square; without,
// its value at the pixel centre.
template <int C>
class ScanlineAccumulator {
 public:
  ScanlineAccumulator(int x0, int y0, int width, int height, bool antialias);
  void addEdge(Point2 a, Point2 b, const double* value);
  // An outline's flattened points as a closed polygon (the last point joins the first).
  void addPolygon(const std::vector<Point2>& pts, const double* value);
  void sweep(const std::function<void(int y, const double* values)>& row);
  size_t edgeCount() const { return edges_.size(); }

 private:
  struct Edge {
    double x0, y0, x1, y1;  // as given (window coordinates)
    double ymin, ymax;
    double v[C];
  };
  int x0_, y0_, w_, h_;
  bool aa_;
  std::vector<Edge> edges_;
};
extern template class ScanlineAccumulator<1>;
extern template class ScanlineAccumulator<3>;

// Coverage of strokes of one colour (radius r = half the line width, in
// output pixels) along polylines in output coordinates, row by row: row(y,
// cov) sets cov[x] (x in [0, width)) for row y; rows must be asked in
// increasing order. See the header comment for the sampling.
class StrokeCoverage {
 public:
  StrokeCoverage(int width, double radius, bool antialias);
  // A polyline (open; repeat the first point to close it); one point is a dot.
  void addPolyline(const std::vector<Point2>& pts);
  void row(int y, double* cov);
  bool empty() const { return segs_.empty(); }

 private:
  struct Seg {
    Point2 a, b;
    double ymin, ymax;
  };
  int w_;
  double r_;
  bool aa_;
  std::vector<Seg> segs_;
  std::vector<size_t> active_;
  size_t next_ = 0;
  bool sorted_ = false;
};

// Coloured layers over an image (the region abstraction's overlapping
// shapes, abstract/styles.h renderShapesAt): each layer is closed polygons
// in output coordinates (even-odd; the last point joins the first) in one
// colour; layers[0] is at the bottom. Each pixel becomes the "over"
// composite of the layers' coverages (as in the header comment) over the
// image's own colour. Rows are composed front to back, and the part of a
// row some layer covers completely is not visited by the layers beneath
// it, so the time is about the output's pixels plus the layers' boundary
// cells however much they overlap (painting largest first would cost the
// sum of their areas). Memory: the edges, and per row 4 doubles per column
// plus the row's still-visible intervals. img must be RGBA with pixels.
struct ColourLayer {
  Rgb8 colour;
  std::vector<std::vector<Point2>> polygons;
};
void paintLayers(ImageRGBA8& img, const std::vector<ColourLayer>& layers, bool antialias);

struct RenderOptions {
  FillRule rule = FillRule::EvenOdd;
  bool antialias = true;
  double lineWidth = 1.5;  // stroke width in source pixels
};

// A tracing's black fills and the strokes (source pixel coordinates) at
// outW x outH: grey bytes (0 black, 255 white), row-major, outW * outH.
// Sizes as checkOutputSize; a tracing without a size, or a line width that
// is not a finite number > 0, gives InvalidArgument.
Result<std::vector<uint8_t>> renderTracingGrey(const Tracing& tr,
                                               const std::vector<StrokedOutline>& strokes, int outW,
                                               int outH, const RenderOptions& o);

}  // namespace wt
