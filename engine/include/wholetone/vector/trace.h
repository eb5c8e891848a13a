// trace.h - bitmap to smooth vector outlines, after Selinger, "Potrace: a
// polygon-based tracing algorithm" (2003). Xu & Kaplan 2008 section 5
// vectorise every result this way.
//
// The pipeline has one function per stage of the paper:
//   decomposePaths   2.1   boundaries between black and white pixels as
//                          closed lattice paths (turn policy, turd size);
//   optimalPolygon   2.2   possible segments from straight subpaths (2.2.1),
//                          fewest-segment polygon, then least penalty
//                          (2.2.2-2.2.4);
//   adjustVertices   2.3.1 vertices moved inside their unit squares to the
//                          point nearest the two least-squares lines;
//   smoothPolygon    2.3.3 corners (alpha >= alphamax) or Bezier curves
//                          with alpha clamped to [0.55, 1];
//   optimizeCurve    2.4   consecutive curve segments joined into one when
//                          the result stays within opttolerance.
// traceBitmap runs them all; fitLatticePath runs stages 2.2-2.4 on one
// lattice path (closed, or open as used by edge lines).
//
// The stages follow potrace 1.16's reading of the paper in the details the
// paper leaves open (which points the straightness test looks from, the
// walking direction and start of each path, ties between equal penalties
// and equal boundary points, the turn policy's neighbourhood), so that a
// bitmap traced here and by potrace gives the same paths, polygons and
// (up to rare floating-point ties) the same curves.
//
// Coordinates: pixel (x, y) covers [x, x+1] x [y, y+1], y grows downwards
// (as in SVG). Outer boundaries run clockwise on screen (positive shoelace
// area), holes the opposite way, so both the even-odd and the non-zero fill
// rule render the same picture. Every path is closed.
//
// Complexity: path decomposition O(W*H), plus for minority/majority the
// inversion of each traced path's inside (steps times the path's width / 64,
// as in potrace); the later stages O(n * L) per path of n lattice points
// whose longest straight run is L (potrace's bound).
// Memory: an int32 and a byte per horizontal boundary crack (the "already
// traced" marks, the hole -> outer lookup, the turn decisions), W*H bits for
// the minority/majority policies (where the working copy is inverted), plus
// O(n) per path.
// Bad input: sizes that do not match the bit vector, negative sizes or
// parameters outside their ranges give InvalidArgument naming the value.
#pragma once

#include <cstdint>
#include <vector>

#include "wholetone/core/params.h"
#include "wholetone/core/status.h"

namespace wt {

// A binary image: bits[y * width + x] is 1 for black, 0 for white.
struct Bitmap {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> bits;
  size_t size() const { return size_t(width) * size_t(height); }
  bool black(int x, int y) const { return bits[size_t(y) * size_t(width) + size_t(x)] != 0; }
};

// How an ambiguous lattice vertex (a 2x2 checkerboard) is resolved (2.1):
// which colour is connected diagonally there. Black and White always join
// that colour; Minority (Majority) joins the colour that is the minority
// (majority) on the first unbalanced ring of radius 2..4 around the vertex,
// judged as potrace does: in a working copy of the bitmap in which the
// inside of every path traced so far is inverted, with a tie counting as a
// majority of the colour outside the path being traced. (Potrace's
// "left"/"right"/"random" policies are not offered.)
enum class TurnPolicy { Minority, Majority, Black, White };

struct TraceOptions {
  int turdSize = 2;  // paths enclosing <= this many pixels are dropped
  TurnPolicy turnPolicy = TurnPolicy::Minority;
  double alphaMax = 1.0;      // corner threshold (0: polygon; >= 4/3: no corners)
  double optTolerance = 0.2;  // curve optimisation tolerance; 0 disables it
};

// Reads turdsize, turn-policy, alphamax, opttolerance (group "trace").
TraceOptions traceOptionsFromParams(const ParamSet& params);
Status validateTraceOptions(const TraceOptions& o);

struct IPoint {
  int32_t x = 0, y = 0;
};
struct Point2 {
  double x = 0, y = 0;
};

// One segment of an outline, starting where the previous one ends:
//   Curve:  cubic Bezier with controls c[0], c[1] and end point c[2];
//   Corner: straight to c[1] (the corner vertex), then straight to c[2];
//   Line:   straight to c[2] (only at the two ends of open paths).
enum class SegmentKind : uint8_t { Curve, Corner, Line };
struct Segment {
  SegmentKind kind = SegmentKind::Curve;
  Point2 c[3];
};

struct Outline {
  Point2 start;  // for closed outlines: the last segment's end
  std::vector<Segment> segments;
  bool closed = true;
};

// 2.1 output: a closed lattice path, one point per unit step.
struct LatticePath {
  std::vector<IPoint> points;  // points[0] repeated implicitly at the end
  int64_t area = 0;            // enclosed pixels (holes: pixels of the hole)
  bool hole = false;           // white region inside black
  int parent = -1;             // holes: index of the enclosing outer path
};

struct TracedPath {
  Outline outline;
  bool hole = false;
  int parent = -1;  // holes: index into Tracing::paths of their outer path
};

struct TraceTimings {
  double decomposeMs = 0, polygonMs = 0, smoothMs = 0;
};

struct Tracing {
  int width = 0, height = 0;
  std::vector<TracedPath> paths;  // every hole comes after its outer path
  TraceTimings timings;
  // Segments counted as potrace counts them (a corner is one segment).
  int64_t segmentCount() const;
};

// ---- stages -----------------------------------------------------------------

// 2.1: all boundary paths with area > turdSize. Holes carry the index of
// the outer path of the black component around them (within the result).
Result<std::vector<LatticePath>> decomposePaths(const Bitmap& bm, int turdSize, TurnPolicy policy);

// 2.2: indices into `pts` of the optimal polygon. Closed: pts is a cycle
// (the edge from pts.back() to pts[0] is implied) and the result starts at 0.
// Open: the result starts at 0 and ends at pts.size()-1.
std::vector<int> optimalPolygon(const std::vector<IPoint>& pts, bool closed);

// 2.3.1: one adjusted vertex per polygon index (open paths keep their ends).
std::vector<Point2> adjustVertices(const std::vector<IPoint>& pts, bool closed,
                                   const std::vector<int>& polygon);

// 2.3.3: one curve or corner segment per vertex (closed), or per interior
// vertex between two end lines (open).
Outline smoothPolygon(const std::vector<Point2>& vertices, bool closed, double alphaMax);

// 2.4: joins runs of curve segments (a no-op when optTolerance <= 0).
// `vertices` are those smoothPolygon was given.
Outline optimizeCurve(const Outline& smooth, const std::vector<Point2>& vertices,
                      double optTolerance);

// Stages 2.2 to 2.4 on one lattice path.
Outline fitLatticePath(const std::vector<IPoint>& pts, bool closed, const TraceOptions& o);

// The whole pipeline.
Result<Tracing> traceBitmap(const Bitmap& bm, const TraceOptions& o);

// A bitmap from a grey/colour image: black where luminance < 50%
// (alpha composited over white). Used by `wholetone trace`.
Bitmap thresholdHalf(int width, int height, const std::vector<uint8_t>& rgba);

}  // namespace wt
