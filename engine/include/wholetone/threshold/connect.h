// connect.h - material that holds together (issue 19, item 1): papercut and
// stencil pictures whose chosen colour is one piece.
//
// Purpose: with "connect" black (white), every black (white) pixel of the
// finished bitmap - together with the frame, "frame" > 0 pixels of that
// colour around the picture - is one 4-connected piece, so a papercut does
// not fall apart and a stencil keeps the middle of its "O"s. Not in Xu &
// Kaplan 2008: the guarantee comes after their section 5, on the bitmap.
//
// Algorithm: (0) drop the parts of the chosen colour narrower than 2 pixels
// (an opening with a 2x2 square: every pixel not inside a 2x2 square of the
// colour turns to the other colour): they cannot be cut and the tracer's
// smoothing pinches them, so without this the SVG could come apart where
// the bitmap holds; (1) paint the frame; (2) label the 4-connected components of
// the chosen colour; the main piece is the frame's (else the largest, the
// first in raster order on a tie), every other one is an island; (3) one
// multi-source Dijkstra from every component at once over the pixels of the
// other colour (4-neighbours), stepping into pixel p costing 16 + 64 *
// |tone(p) - tone(colour)| (integers), tone(p) being the lightness L/100 of
// p's region mean and tone(black) 0, tone(white) 1: a bridge prefers short
// paths through parts of the photo that are already close to its colour,
// i.e. the least visible change; (4) every 4-adjacent pixel pair whose
// nearest components differ is a candidate link between those components,
// costing the sum of the two geodesic distances; with the label image,
// also every region of the other colour that touches two or more
// components is a candidate (a repair on the region graph: flipping that
// region whole joins them all), costing its pixels' step costs divided by
// the bridge width (a strip paints about that many pixels per centre-line
// pixel); Kruskal's minimum spanning tree over the candidates (cheapest
// first, ties by component ids) picks links until all K components are one
// (the Voronoi-dual MST, a 2-approximation of the cheapest Steiner tree of
// bridges); (5) flipped regions are painted whole, each strip's path is traced back
// to both components and painted with a square brush of "bridge-width"
// pixels ("bridge-mm" millimetres at the print size when "physical-width"
// is set). Painting only adds the chosen colour, so it never splits it, and
// the path is 4-connected, so the result is one piece (recounted and
// reported as `pieces`). Deterministic: integer costs, fixed tie-breaks.
//
// Complexity: O(W*H log(W*H)) time for the Dijkstra, O(W*H) for the
// labelling, painting and the region flips (plus sorting the pixels that
// touch a component), times bridge-width^2 on bridge pixels. Memory: about
// 20 bytes per pixel plus the Dijkstra's queue (16 bytes per queued pixel).
// Nothing runs and the bitmap is untouched when "connect" is none.
//
// Failure contract: a bridge or frame width at least the picture's shorter
// side, or a tone map of the wrong size give InvalidArgument with one line
// naming the parameter. "frame" > 0 with "connect" none draws no frame (the
// frame is part of the piece that holds together); the CLI refuses that
// combination with one line (checkFrameHasConnect), the studio says "no
// effect" under the control. Any picture
// can be connected (a bridge may cross any pixel), so there is no partial
// result; a picture without a single pixel of the chosen colour and without
// a frame has nothing to hold and stays as it is (`pieces` 0).
#pragma once

#include <cstdint>
#include <vector>

#include "wholetone/core/image.h"
#include "wholetone/core/params.h"
#include "wholetone/core/status.h"
#include "wholetone/vector/trace.h"

namespace wt {

enum class ConnectColour { None = 0, Black = 1, White = 2 };

struct ConnectOptions {
  ConnectColour colour = ConnectColour::None;
  int frame = 0;        // frame width in pixels of the bitmap, 0: none
  int bridgeWidth = 1;  // bridge width in pixels of the bitmap
};

// InvalidArgument (one line) for "frame" > 0 with "connect" none.
Status checkFrameHasConnect(const ParamSet& params);

// "connect", "frame", "bridge-width", "bridge-mm" and "physical-width" for
// a bitmap of width x height (the mm become pixels of that bitmap).
Result<ConnectOptions> connectOptionsFromParams(const ParamSet& params, int width, int height);

struct ConnectBridge {
  int from = 0, to = 0;  // component ids joined (raster order of first pixel)
  int length = 0;        // pixels of the other colour along the centre line
  int64_t cost = 0;      // the geodesic cost that chose it
  int region = -1;       // a region flip: the region turned to the colour
};

struct ConnectResult {
  ConnectColour colour = ConnectColour::None;
  int frame = 0, bridgeWidth = 0;
  int islands = 0;                         // components apart from the main piece, before bridging
  int64_t islandPixels = 0;                // their pixels
  std::vector<ConnectBridge> bridges;      // strips, in the order they were chosen (cheapest first)
  std::vector<ConnectBridge> regionFlips;  // regions turned to the colour whole (with labels)
  int64_t flippedPixels = 0;               // their pixels that changed
  int64_t bridgeLength = 0;                // sum of the bridges' lengths (pixels)
  int64_t paintedPixels = 0;  // pixels turned to the chosen colour by bridges and frame
  int64_t thinPixels = 0;     // pixels of the colour dropped as narrower than 2 pixels
  int pieces = 0;             // components after bridging: 1 (0 when nothing to hold)
  // Per pixel: 0 untouched, 1 island (before bridging), 2 bridge or frame.
  std::vector<uint8_t> marks;
};

// Connects `bm` in place. `tone` is W*H lightness values in [0, 1];
// `regions` (optional, the bitmap's label image) adds the region flips.
Result<ConnectResult> connectBitmap(Bitmap& bm, const std::vector<float>& tone,
                                    const ConnectOptions& options,
                                    const LabelImage* regions = nullptr);

// 4-connected components of the pixels whose bit equals `black` (1 black,
// 0 white), the pixels within `frame` of the border counted as that colour.
int countComponents(const Bitmap& bm, bool black, int frame = 0);

const char* connectColourName(ConnectColour c);

}  // namespace wt
