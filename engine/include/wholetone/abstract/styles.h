// styles.h - GI 2020 section 4, region manipulation ("Image Abstraction through Overlapping Region
// Growth", Graphics Interface 2020): traceRegionContours + simplifyRdp / smoothFourier of the
// ORIGINAL (unflattened) regions, drawn largest first over a Gaussian-smoothed copy (renderShapes,
// shapesToSvg); renderBlackWhite (each flattened region thresholded on its own); paletteFromImage
// (k-means) + renderPalette (nearest palette colour to each region's average colour). Complexity:
// contours O(perimeter) per region, the raster fill O(crossings), k-means O(distinct colours x k x
// iterations). Bad input: epsilon < 0, fewer than 1 Fourier coefficient, palette k <= 0 give
// InvalidArgument. A palette reference image with fewer distinct colours than k gives a palette of
// exactly its distinct colours (PaletteResult::requestedK keeps what was asked). Deterministic:
// det:: maths for the Fourier twiddles, fixed tie-breaks, Pcg32 with a fixed seed for k-means++.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wholetone/abstract/growth.h"
#include "wholetone/abstract/ownership.h"
#include "wholetone/core/color.h"
#include "wholetone/core/image.h"
#include "wholetone/core/status.h"
#include "wholetone/vector/trace.h"

namespace wt {

// A point in pixel coordinates: the tracer's type (vector/trace.h).
using PointF = Point2;
// A closed polygon in pixel-corner coordinates (pixel (x,y) is the unit square
// [x,x+1]x[y,y+1]); the last point is not repeated.
struct Contour {
  std::vector<PointF> points;
  bool hole = false;
};
struct RegionShape {
  int region = 0;  // original region id
  int64_t area = 0;
  Rgb8 colour;
  std::vector<Contour> contours;  // outer boundaries and holes (even-odd fill)
};

// Exact boundaries of each original region along pixel edges (crack
// following; diagonal pixels stay in one contour, matching 8-connected
// growth), collinear runs merged, traced as each region completes. Shared
// stamped pixel and vertex tables (not per-region images): O(|R|) per region.
// Each shape's colour is the modal colour of the region's own pixels (the
// pipeline replaces it by the mode of its visible pixels when it has any).
class ShapeTracer : public RegionSink {
 public:
  explicit ShapeTracer(const ImageRGBA8& photo);
  void onRegion(int id, const int32_t* members, size_t count, bool capped) override;
  std::vector<RegionShape> shapes;  // in region id order

  struct CrackEdge {
    int32_t from, to;
    uint8_t dir;  // 0 = +x, 1 = +y, 2 = -x, 3 = -y
  };

 private:
  const ImageRGBA8& photo_;
  int W_, H_;
  std::vector<int32_t> mark_, vStamp_, vOut_;
  std::vector<CrackEdge> edges_;  // scratch, reused by every region
  std::vector<uint8_t> used_;
  std::vector<int32_t> loop_;
  ModalColour modal_;
};
std::vector<RegionShape> traceRegionContours(const ImageRGBA8& photo,
                                             const RegionCollector& regions);

// Ramer-Douglas-Peucker on a closed polygon (Douglas & Peucker 1973): keeps
// the vertices needed so no removed vertex is farther than epsilon from the
// simplified boundary. Anchors: the first vertex and the vertex farthest from
// it. epsilon = 0 keeps every non-collinear vertex. Polygons that collapse
// below 3 vertices are returned empty.
std::vector<PointF> simplifyRdp(const std::vector<PointF>& closed, double epsilon);

// Fourier shape descriptor smoothing (Burger & Burge, ch. 6): the boundary,
// resampled at unit arc length, as complex samples z_j = x_j + i y_j; its DFT
// truncated to the n lowest frequencies in the order 0, +1, -1, +2, -2, ...
// (n = 7 keeps frequencies -3..3, the paper's "first 7 coefficients"); the
// result is reconstructed at `samples` points (0: min(perimeter, 128), at least
// 8). n >= 1; n = 1 collapses to the centroid (returned empty).
std::vector<PointF> smoothFourier(const std::vector<PointF>& closed, int coefficients,
                                  int samples = 0);

// Applies simplifyRdp / smoothFourier to every contour (Fourier: outer
// boundaries only; holes are dropped because a smoothed hole can cross its
// smoothed outline). Shapes whose contours all vanish are removed.
void simplifyShapesRdp(std::vector<RegionShape>& shapes, double epsilon);
void smoothShapesFourier(std::vector<RegionShape>& shapes, int coefficients);

// Fills shapes over `background`, largest area first (ties by region id), so
// smaller regions lie on top. Even-odd rule, pixel centres sampled; the exact
// (unsimplified) contours reproduce each region's pixels exactly.
ImageRGBA8 renderShapes(const ImageRGBA8& background, std::vector<RegionShape> shapes);

// The shapes as a standalone SVG (vector/svg.h writeFillsSvg), largest first:
// one path per shape (even-odd) over the smoothed copy embedded at
// 1/backgroundScale resolution (it is smooth, so a factor about its blur
// sigma loses little) and a rect of `fallback` colour. background may be
// empty. No scripts, no external references.
std::string shapesToSvg(int width, int height, std::vector<RegionShape> shapes,
                        const ImageRGBA8& background, Rgb8 fallback, int backgroundScale = 1);

// ---- Exports at an output size (issue 15) ---------------------------------------
// A result computed on a working copy is exported at the photo's size from
// vectors, never from its pixels. Source pixel (x, y) maps to (x * outW / W,
// y * outH / H), W x H the size the shapes were traced at.
//  - rdp, fourier: the shapes' own polygons are mapped; renderShapesAt fills
//    them largest first (as renderShapes) over the smoothed background
//    resampled bilinearly to the out size (it is a blur, so that loses
//    nothing visible), each shape composited over what is below with its
//    even-odd coverage (exact area coverage with antialias, else pixel
//    centres; vector/raster.h paintLayers, which composes each row front to
//    back and skips what smaller shapes already cover: the shapes overlap
//    heavily: painting 151 shapes one by one at 4000 x 3000 took 13 s,
//    this takes 0.4 s). shapesToSvgAt writes them in out-size pixels (or millimetres).
//  - modal, bw, palette: their picture is a partition into flat colours, so
//    the boundaries between colours are traced once from the working-size
//    picture as shared chains and smoothed with the tracer's stages, each
//    chain used by the colours on both of its sides (vector/planar.h): the
//    regions tile the out size with no gaps and no drawing order, and the
//    colours stay the regions' colours (mixed only by coverage along edges).
// Both read "antialias", and the planar map "alphamax" and "opttolerance"
// (abstract/session.h pngAt / svgAt).
Result<ImageRGBA8> renderShapesAt(int width, int height, const ImageRGBA8& background,
                                  std::vector<RegionShape> shapes, int outW, int outH,
                                  bool antialias);
Result<std::string> shapesToSvgAt(int width, int height, std::vector<RegionShape> shapes,
                                  const ImageRGBA8& background, Rgb8 fallback, int backgroundScale,
                                  int outW, int outH, double physicalWidthMm = 0);

// Black and white: each flattened region is black when the L* of its modal
// colour is below `level` (default 50, the L* midpoint), else white.
ImageRGBA8 renderBlackWhite(const ImageRGBA8& photo, const FlatRegions& flat, double level = 50.0);

struct PaletteResult {
  std::vector<Rgb8> colours;  // sorted by L* ascending (ties by r, g, b)
  int requestedK = 0;
  int distinctColours = 0;  // exact 24-bit colours in the reference
  int iterations = 0;
};
// k-means (Lloyd) in CIELAB over the reference image's distinct colours
// weighted by their pixel counts; k-means++ initialisation with Pcg32(seed).
// k > distinct colours: the palette is exactly the distinct colours (fewer
// than k entries; documented, not an error). k <= 0 or an empty image:
// InvalidArgument.
Result<PaletteResult> paletteFromImage(const ImageRGBA8& reference, int k, uint64_t seed = 1);
// Each flattened region takes the palette colour nearest (CIELAB) to its
// average colour.
ImageRGBA8 renderPalette(const ImageRGBA8& photo, const FlatRegions& flat,
                         const std::vector<Rgb8>& palette);

// ---- Style names ---------------------------------------------------------------------

enum class AbstractStyle { Modal, Rdp, Fourier, BlackWhite, Palette };
Result<AbstractStyle> parseAbstractStyle(const std::string& name);
const char* abstractStyleName(AbstractStyle s);

}  // namespace wt
