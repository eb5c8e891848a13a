// params.cpp - the parameter registry table (see params.h). One row per
// parameter; groups keep each paper stage's controls together.
#include "wholetone/core/params.h"

#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "wholetone/core/json.h"

namespace wt {

namespace {

using T = ParamType;

// clang-format off
const std::vector<ParamSpec> kParams = {
  // ---- limits ---------------------------------------------------------------
  {"max-pixels", T::Int, 40e6, 1, 400e6, 1e6, "Maximum pixels",
   "Images with more pixels than this are refused before decoding.", "limits", "",
   ParamApply::Load, "", ""},
  {"orientation", T::Enum, 0, 0, 1, 1, "EXIF orientation",
   "apply: turn each photo (and label or feature map) the way its EXIF Orientation tag says, as a viewer shows it; ignore: use the pixels as stored.",
   "limits", "apply,ignore",
   ParamApply::Load, "", ""},
  {"working-pixels", T::Int, 0, 0, 400e6, 1e5, "Working size (pixels)",
   "Optimise a copy of at most this many pixels (area-averaged; 0: the photo itself); "
   "exports stay at the photo's full size.", "working", "",
   ParamApply::Segment, "", ""},
  {"max-regions", T::Int, 1e6, 1, 50e6, 1e5, "Maximum regions",
   "Segmentations (after feature splits) with more regions than this are refused; raise a "
   "region size or downscale.", "limits", "",
   ParamApply::Segment, "", ""},

  // ---- segmentation (Xu & Kaplan section 2; segmenters of issue 3) ----------
  {"method", T::Enum, 0, 0, 5, 1, "Region finder",
   "How the photo is cut into the small regions that become black or white (oversegmentation: mean shift, Felzenszwalb-Huttenlocher, SLIC, SLICO, QuickShift, or the GI 2020 region growth).", "segment",
   "meanshift,fh,slic,slico,quickshift,regiongrowth",
   ParamApply::Segment, "", ""},
  // Mean shift (Comaniciu & Meer 2002, EDISON defaults)
  {"hs", T::Int, 7, 1, 100, 1, "Spatial bandwidth",
   "Mean shift spatial radius hs in pixels.", "meanshift", "",
   ParamApply::Segment, "meanshift", ""},
  {"hr", T::Float, 6.5, 0.1, 100, 0.1, "Range bandwidth",
   "Mean shift colour radius hr in CIELUV units.", "meanshift", "",
   ParamApply::Segment, "meanshift", ""},
  {"min-region", T::Int, 20, 0, 100000, 1, "Minimum region",
   "Regions smaller than this many pixels are merged into their most similar neighbour.", "meanshift", "",
   ParamApply::Segment, "meanshift", ""},
  {"ms-speedup", T::Enum, 2, 0, 2, 1, "Mean shift speed-up",
   "none: every pixel climbs to its own mode (exact); medium: pixels on a converging path inherit its mode (EDISON's medium); high: also pixels close in colour inside each window (EDISON's high).",
   "meanshift", "none,medium,high",
   ParamApply::Segment, "meanshift", ""},
  {"ms-colour", T::Enum, 0, 0, 1, 1, "Mean shift colour space",
   "edison: EDISON's L*u*v* of the sRGB code values without linearisation (what hr 6.5 was tuned for); cieluv: true CIELUV of linear sRGB.",
   "meanshift", "edison,cieluv",
   ParamApply::Segment, "meanshift", ""},
  // Synergistic segmentation (Christoudias, Georgescu & Meer 2002; EDISON's
  // defaults: mixture 0.3, edge strength threshold 0.3, gradient window radius 2).
  {"ms-synergy", T::Bool, 0, 0, 1, 1, "Edge-guided mean shift",
   "Uses an edge map (how strong and how step-like the edge at each pixel is) so that pixels on edges pull less during smoothing and similar regions are joined only across weak edges (EDISON's synergistic segmentation).",
   "meanshift", "",
   ParamApply::Segment, "meanshift", ""},
  {"ms-edge-mixture", T::Float, 0.3, 0, 1, 0.05, "Edge strength against edge shape",
   "How the edge map mixes the two: this share from how strong the brightness change is, the rest from how much the neighbourhood looks like a clean step edge (EDISON's mixture parameter, 0.3); needs Edge-guided mean shift.",
   "meanshift", "",
   ParamApply::Segment, "meanshift", ""},
  {"ms-edge-threshold", T::Float, 0.3, 0, 1, 0.01, "Edge that keeps regions apart",
   "Similar neighbouring regions stay apart when the edge map along their border averages at least this; lower keeps more borders, 1 lets edges hold no border apart (EDISON's edge strength threshold, 0.3); needs Edge-guided mean shift.",
   "meanshift", "",
   ParamApply::Segment, "meanshift", ""},
  {"ms-edge-radius", T::Int, 2, 1, 10, 1, "Edge window radius",
   "Half the width in pixels of the window that measures edges for Edge-guided mean shift (EDISON's gradient window radius, 2).",
   "meanshift", "",
   ParamApply::Segment, "meanshift", ""},
  // Felzenszwalb-Huttenlocher 2004
  {"fh-sigma", T::Float, 0.5, 0, 10, 0.1, "Smoothing sigma",
   "Gaussian smoothing before graph segmentation.", "fh", "",
   ParamApply::Segment, "fh", ""},
  {"fh-k", T::Float, 300, 0, 100000, 10, "Scale k",
   "Larger k prefers larger regions.", "fh", "",
   ParamApply::Segment, "fh", ""},
  {"fh-min-size", T::Int, 20, 0, 100000, 1, "Minimum size",
   "Regions smaller than this are merged with a neighbour.", "fh", "",
   ParamApply::Segment, "fh", ""},
  // Default 4-connected: it is ~1.7x faster than 8-connected and, after the
  // 4-connected relabelling every segmenter needs, has the better boundary
  // recall on the BSDS photos (see the issue note's metric table).
  {"fh-graph", T::Enum, 1, 0, 1, 1, "Pixel graph",
   "Grid graph: 8-connected as in the paper, or 4-connected as in OpenCV's ximgproc.", "fh",
   "8-connected,4-connected",
   ParamApply::Segment, "fh", ""},
  // SLIC / SLICO (Achanta et al. 2012)
  {"slic-region-size", T::Int, 10, 2, 1000, 1, "Region size",
   "Approximate superpixel side length in pixels.", "slic", "",
   ParamApply::Segment, "slic,slico", ""},
  {"slic-compactness", T::Float, 10, 0.01, 100, 0.5, "Compactness",
   "Weight of spatial distance against colour distance (SLIC's ruler m; SLICO: first iteration only).",
   "slic", "",
   ParamApply::Segment, "slic,slico", ""},
  {"slic-iterations", T::Int, 10, 1, 100, 1, "Iterations",
   "k-means iterations.", "slic", "",
   ParamApply::Segment, "slic,slico", ""},
  {"slic-merge", T::Enum, 0, 0, 1, 1, "Fragment merge",
   "Small disconnected fragments join the largest neighbour (the paper) or the most similar one.",
   "slic", "largest,similar",
   ParamApply::Segment, "slic,slico", ""},
  // QuickShift (Vedaldi & Soatto 2008)
  // Defaults as scikit-image's quickshift (kernel_size 5, max_dist 10, ratio 1 on CIELAB).
  {"qs-kernel-size", T::Float, 5, 0.5, 30, 0.5, "Kernel size",
   "Width sigma of the Gaussian density kernel in pixels.", "quickshift", "",
   ParamApply::Segment, "quickshift", ""},
  {"qs-max-dist", T::Float, 10, 1, 200, 1, "Maximum distance",
   "Links longer than this (in the joint space) are cut.", "quickshift", "",
   ParamApply::Segment, "quickshift", ""},
  {"qs-ratio", T::Float, 1, 0, 1, 0.05, "Colour ratio",
   "Weight of CIELAB colour against pixel distance (0: space only, 1: colour weighs fully).", "quickshift", "",
   ParamApply::Segment, "quickshift", ""},

  // ---- overlapping region growth (GI 2020 "Image Abstraction through Overlapping Region Growth")
  {"detail-sigma", T::Float, 2, 0, 50, 0.1, "Detail scale",
   "How coarse the details that seed regions are: the Gaussian sigma of the smoothed copy whose difference from L* is the detail layer (GI 2020, section 3.1).", "regiongrowth", "",
   ParamApply::Segment, "regiongrowth", "modal,rdp,fourier,bw,palette"},
  {"detail-threshold", T::Float, 3, 0, 100, 0.1, "Detail strength",
   "How strong a detail must be to seed regions: detail values beyond +-this (L* units) form seed components (section 3.1).", "regiongrowth", "",
   ParamApply::Segment, "regiongrowth", "modal,rdp,fourier,bw,palette"},
  {"seed-min-size", T::Int, 10, 1, 1000000, 1, "Smallest seed (pixels)",
   "Detail components with fewer pixels than this seed no region (paper: 10).", "regiongrowth", "",
   ParamApply::Segment, "regiongrowth", "modal,rdp,fourier,bw,palette"},
  {"hops", T::Int, 10, 1, 255, 1, "Growth memory",
   "How many steps back a growing region compares its costs when deciding to stop: path length h of the halting rule (baseline T at h hops, window of the last h edges; paper: 10).", "regiongrowth", "",
   ParamApply::Segment, "regiongrowth", "modal,rdp,fourier,bw,palette"},
  {"growth-k", T::Float, 100, 0.001, 1000000, 1, "Growth tolerance",
   "How much costlier the last steps may get before a region stops growing: growth along a path stops when its last h edges cost k times the baseline T or more (factor k; paper: 100).", "regiongrowth", "",
   ParamApply::Segment, "regiongrowth", "modal,rdp,fourier,bw,palette"},
  {"growth-budget", T::Int, 0, 0, 200000, 500, "Growth limit (speed-up)",
   "Pixels each region may claim before it stops (not in the paper): 0 grows every region fully as the paper does (exact, slowest); 2,000-20,000 is much faster and rougher. Regions of a 1-megapixel photo reach about 100,000 pixels, so larger limits give the exact result at the exact speed.", "regiongrowth", "",
   ParamApply::Segment, "regiongrowth", "modal,rdp,fourier,bw,palette"},
  {"growth-mode", T::Enum, 0, 0, 2, 1, "Growth mode",
   "All three give the paper's result. fast: regions that provably own no pixel stop early (their sizes become lower bounds; the rdp and fourier styles, which draw every region, always grow them fully); full: every region grown to completion; reference: the straightforward implementation, for checking.",
   "regiongrowth", "fast,full,reference",
   ParamApply::Segment, "regiongrowth", "modal,rdp,fourier,bw,palette"},
  {"preview-stages", T::Int, 0, 0, 3, 1, "Preview stages",
   "Progressive abstraction (issue 16): this many quick pictures before the exact one, each "
   "with a growth budget (the first about 0.3 M pixel visits in all, then W*H/32 and W*H/8 "
   "pixels per region); the exact picture is the same for every value.", "regiongrowth", "",
   ParamApply::Abstraction, "", "modal,rdp,fourier,bw,palette"},
  {"rdp-epsilon", T::Float, 4, 0, 100, 0.1, "Shape simplification (pixels)",
   "How far the rdp look's straight-edged shapes may stray from the regions' outlines: the Ramer-Douglas-Peucker tolerance epsilon (paper: 4).", "regiongrowth", "",
   ParamApply::Abstraction, "", "rdp"},
  {"fourier-coefficients", T::Int, 7, 2, 1000, 1, "Shape detail",
   "How many of the lowest-frequency Fourier shape descriptors the fourier look keeps; fewer is smoother (paper: 7).", "regiongrowth", "",
   ParamApply::Abstraction, "", "fourier"},
  {"palette-k", T::Int, 6, 1, 256, 1, "Palette colours",
   "How many colours the palette look takes from the reference image (k of its k-means).", "regiongrowth", "",
   ParamApply::Abstraction, "", "palette"},
  {"background-sigma", T::Float, 3, 0, 50, 0.1, "Background blur",
   "How blurred the photo under the rdp and fourier shapes is (Gaussian sigma in pixels).", "regiongrowth", "",
   ParamApply::Abstraction, "", "rdp,fourier"},
  {"bw-level", T::Float, 50, 0, 100, 1, "Black below brightness",
   "In the bw look, regions whose most common colour is darker than this (L*, 0-100) become black.", "regiongrowth", "",
   ParamApply::Abstraction, "", "bw"},
  {"style", T::Enum, 0, 0, 4, 1, "Look",
   "modal: each region in its most common colour; rdp: straight-edged shapes; fourier: smooth shapes; bw: black and white regions; palette: colours taken from a reference image (GI 2020, section 4).",
   "regiongrowth", "modal,rdp,fourier,bw,palette",
   ParamApply::Abstraction, "", "modal,rdp,fourier,bw,palette"},

  // ---- threads (native CLI only; not shown in the web page, whose wasm is
  // single-threaded) -------------------------------------------------------------
  {"growth-threads", T::Int, 1, 1, 64, 1, "Growth threads",
   "Overlapping region growth splits its regions into this many independent lanes, grown on as "
   "many threads (the native CLI; wasm runs them one after another). The picture is the same for "
   "every value; only the work counters of the report change.", "threads", "",
   ParamApply::Segment, "regiongrowth", "modal,rdp,fourier,bw,palette"},

  // ---- artistic thresholding energy (Xu & Kaplan section 3) ------------------
  {"w-col", T::Float, 1, 0, 10, 0.05, "Colour fidelity",
   "How much each region's black or white follows its brightness (weight of C_col in the paper).", "energy", "",
   ParamApply::Live, "", ""},
  {"w-area", T::Float, 0, 0, 10, 0.05, "Amount-of-black strength",
   "How strongly the picture keeps to the target black area; 0 ignores the target (weight of C_area in the paper).", "energy", "",
   ParamApply::Live, "", ""},
  {"target-area", T::Float, 0.5, 0, 1, 0.01, "Target black area",
   "Share of the picture that should be black (the target of C_area in the paper); it needs an amount-of-black strength above 0.", "energy", "",
   ParamApply::Live, "", ""},
  {"w-alike", T::Float, 1, 0, 10, 0.05, "Keep edges",
   "Gives neighbours with a strong edge between them opposite colours (weight of C_alike in the paper).", "energy", "",
   ParamApply::Live, "", ""},
  {"w-opp", T::Float, 1, 0, 10, 0.05, "Merge similar neighbours",
   "Gives neighbours of similar colour the same colour (weight of C_opp in the paper).", "energy", "",
   ParamApply::Live, "", ""},
  {"w-group", T::Float, 0, 0, 10, 0.05, "One colour per feature",
   "Pushes each painted feature towards a single colour (weight of C_group in the paper); needs features.", "energy", "",
   ParamApply::Live, "", ""},
  {"exponent", T::Float, 0.2, 0.01, 1, 0.01, "Edge sensitivity",
   "Exponent on colour differences in C_alike and C_opp: smaller counts faint edges more (paper: 1/5).", "energy", "",
   ParamApply::Live, "", ""},
  {"p", T::Float, 2, 1, 100, 0.1, "Feature border contrast",
   "How much more the boundary between two different features counts (p_ij in the paper, >= 1); needs features.", "energy", "",
   ParamApply::Live, "", ""},

  // ---- optimiser (Xu & Kaplan sections 4 and 6) ------------------------------
  {"subgraph", T::Int, 4, 1, 8, 1, "Regions per move",
   "Regions the optimiser recolours together in each move (subgraph size k: 2^k colourings in Gray-code order).", "anneal", "",
   ParamApply::Live, "", ""},
  {"seed", T::Int, 1, 0, 2147483647, 1, "Random seed",
   "Same seed, same picture; another seed tries another of the equally good answers.", "anneal", "",
   ParamApply::Restart, "", ""},
  {"algorithm", T::Enum, 0, 0, 1, 1, "Optimiser",
   "default: the paper's annealer in calibrated units plus a zero-temperature polish with area swaps; paper: the plain paper algorithm.",
   "anneal", "default,paper",
   ParamApply::Restart, "", ""},
  {"initial-temperature", T::Float, 100, 0.001, 1e6, 1, "Starting temperature",
   "How freely the optimiser flips regions at first (simulated annealing's initial temperature; paper: 100).", "anneal", "",
   ParamApply::Restart, "", ""},
  {"cooling", T::Float, 0.99, 0.5, 0.99999, 0.001, "Cooling rate",
   "Temperature factor after each sweep over all regions: closer to 1 is slower and more thorough (paper: 0.99).", "anneal", "",
   ParamApply::Live, "", ""},
  {"patience", T::Int, 200, 1, 100000, 1, "Patience",
   "Stops when the best assignment has survived this many temperature changes (paper: 200).", "anneal", "",
   ParamApply::Live, "", ""},
  {"random-proposal", T::Float, 0.05, 0, 1, 0.01, "Random moves",
   "Probability of proposing a random colouring of the subgraph instead of its best one.", "anneal", "",
   ParamApply::Live, "", ""},
  {"reheat", T::Float, 5, 0, 1000, 0.5, "Reheat",
   "Temperature added when weights, target, subgraph size or fixes change during a run.", "anneal", "",
   ParamApply::Live, "", ""},
  {"temperature-unit", T::Enum, 0, 0, 2, 1, "Temperature unit",
   "typical: T=100 is one typical single-region energy change; regions: energy x regions; energy: raw.",
   "anneal", "typical,regions,energy",
   ParamApply::Live, "", ""},
  {"restarts", T::Int, 3, 0, 1000, 1, "Restarts",
   "Default algorithm with w-area > 0: extra independent runs from derived seeds; the best is kept.", "anneal", "",
   ParamApply::Live, "", ""},
  {"max-visits", T::Int, 3000000, 0, 2000000000, 100000, "Work bound",
   "Default algorithm: at most this many region visits per run (0: no bound). When regions x the schedule's nominal sweeps (1,117 at cooling 0.99, patience 200) exceed three quarters of it, cooling and patience are compressed so the run still goes hot to cold within the bound; graphs up to ~2,000 regions (a 1 MP working copy) are unaffected. The default is measured: on 12 MP photos (6,900 and 17,000 regions) a bound of 10,000,000 lowers the energy by only 0.02% (less than the spread between seeds) for 3x the time.",
   "anneal", "",
   ParamApply::Live, "", ""},

  // ---- post-processing (Xu & Kaplan section 5) --------------------------------
  {"open", T::Int, 0, 0, 20, 1, "Remove black specks",
   "Rounds of graph morphology OPEN (paper section 5): small black pockets turn white.", "post", "",
   ParamApply::Picture, "", ""},
  {"close", T::Int, 0, 0, 20, 1, "Fill white holes",
   "Rounds of graph morphology CLOSE (paper section 5): small white holes turn black.", "post", "",
   ParamApply::Picture, "", ""},
  {"area-threshold", T::Float, 0, 0, 1000000, 1, "Speck size limit",
   "Regions smaller than this many pixels do not take part in OPEN/CLOSE; needs Remove black specks or Fill white holes above 0.", "post", "",
   ParamApply::Picture, "", ""},
  {"edge-threshold", T::Float, 1, 0, 1, 0.01, "Keep specks at edges",
   "Neighbours whose colour distance exceeds this do not take part in OPEN/CLOSE; needs Remove black specks or Fill white holes above 0.", "post", "",
   ParamApply::Picture, "", ""},
  {"edge-lines", T::Float, 1, 0, 1, 0.01, "Outline edges",
   "Draws a line between same-coloured neighbours whose colour difference is above this; lower draws more lines (1: none).", "post", "",
   ParamApply::Picture, "", ""},
  {"line-width", T::Float, 1.5, 0.25, 20, 0.25, "Line width",
   "Width of the edge lines in pixels; needs Outline edges below 1.", "post", "",
   ParamApply::Picture, "", ""},

  // ---- material that holds together (issue 19; threshold/connect.h) ----------
  {"connect", T::Enum, 0, 0, 2, 1, "Hold together",
   "none: the picture as optimised; black: all black (with the frame) is one connected piece, for papercuts; white: all white is, for stencils. Islands are joined by bridges.",
   "connect", "none,black,white",
   ParamApply::Picture, "", ""},
  {"frame", T::Int, 0, 0, 1000, 1, "Frame (pixels)",
   "A border this many pixels wide, in the Hold together colour, around the picture and part of its one piece (0: none); needs Hold together.",
   "connect", "",
   ParamApply::Picture, "", ""},
  {"bridge-width", T::Int, 3, 2, 200, 1, "Bridge width (pixels)",
   "Width of the strips that join islands, in pixels of the optimised picture (at least 2: anything narrower is removed, it could not be cut); needs Hold together.",
   "connect", "",
   ParamApply::Picture, "", ""},
  {"bridge-mm", T::Float, 0, 0, 100, 0.1, "Bridge width (mm)",
   "Width of the bridges in millimetres at the print size given by Width (mm); 0 uses Bridge width (pixels); needs Hold together and Width (mm).",
   "connect", "",
   ParamApply::Picture, "", ""},

  // ---- vectorisation (Selinger 2003) ------------------------------------------
  {"turdsize", T::Int, 2, 0, 100000, 1, "Speckle size",
   "Paths enclosing this many pixels or fewer are dropped (potrace's turdsize).", "trace", "",
   ParamApply::Export, "", ""},
  {"alphamax", T::Float, 1, 0, 1.3334, 0.05, "Corner threshold",
   "Smoothness: 0 gives a polygon, 1.3334 no corners (potrace's alphamax).", "trace", "",
   ParamApply::Export, "", ""},
  {"opttolerance", T::Float, 0.2, 0, 5, 0.05, "Curve tolerance",
   "Curve optimisation tolerance (potrace's opttolerance; 0 disables).", "trace", "",
   ParamApply::Export, "", ""},
  {"fill-rule", T::Enum, 0, 0, 1, 1, "Fill rule",
   "SVG fill rule of the traced paths.", "trace", "evenodd,nonzero",
   ParamApply::Export, "", ""},
  {"turn-policy", T::Enum, 0, 0, 3, 1, "Turn policy",
   "Which colour joins at a diagonal pixel pair (potrace's turnpolicy).", "trace",
   "minority,majority,black,white",
   ParamApply::Export, "", ""},
  {"compound-path", T::Bool, 0, 0, 1, 1, "One compound path",
   "Write all fills as one SVG path instead of one path per shape.", "trace", "",
   ParamApply::Export, "", ""},
  {"physical-width", T::Float, 0, 0, 10000, 1, "Width (mm)",
   "Physical SVG width in millimetres (0: size in pixels); height keeps the aspect.", "trace", "",
   ParamApply::Export, "", ""},
  {"antialias", T::Bool, 1, 0, 1, 1, "Anti-aliasing",
   "PNG exports drawn from the vectors: grey edges from each pixel's exact coverage, or (off) hard black and white.", "trace", "",
   ParamApply::Export, "", ""},
  {"svg-background", T::Enum, 0, 0, 1, 1, "SVG background",
   "white: the SVG has a white rectangle under the black shapes, so it looks like the PNG on any background; transparent: only the black shapes (for cutters and plotters).", "trace",
   "white,transparent",
   ParamApply::Export, "", ""},
};
// clang-format on

// See interactiveDefaults() in params.h. 1 MP: on this project's reference
// machine (2 cores, Chromium) a 1 MP working copy segments and gives its first
// black-and-white frame within the page's goals (README "Working size").
const std::vector<std::pair<const char*, double>> kInteractiveDefaults = {
    {"working-pixels", 1e6},
    // The page, the element and the API show pictures while a region
    // abstraction works (abstract/abstraction.h, progressive abstraction).
    {"preview-stages", 3},
};

// Presets named after the rows of the paper's Figure 9. Parameters of the
// "energy" and "post" groups that a preset does not name are reset to their
// defaults, so a preset always means the same picture. The values are ours:
// the figure lists only which terms are non-zero (and the target area), not
// their weights. Every named term gets 1 (the terms are each normalised to
// [0, 1] and the energy is divided by the weights' sum, so equal weights give
// each named term the same say); morphology is one OPEN and one CLOSE step,
// the smallest that shows (README "Presets").
const std::vector<Preset> kPresets = {
    {"Colour only",
     "Thresholded luminance per region (Figure 5).",
     {{"w-col", 1}, {"w-area", 0}, {"w-alike", 0}, {"w-opp", 0}, {"w-group", 0}}},
    {"Colour and boundary",
     "Luminance plus boundary contrast.",
     {{"w-col", 1}, {"w-area", 0}, {"w-alike", 1}, {"w-opp", 1}, {"w-group", 0}}},
    {"Colour, boundary, 86% black",
     "Boundary contrast with a mostly black image.",
     {{"w-col", 1}, {"w-area", 1}, {"target-area", 0.86}, {"w-alike", 1}, {"w-opp", 1}}},
    {"Colour, boundary contrast, and morphology",
     "Contrast, then OPEN and CLOSE.",
     {{"w-col", 1}, {"w-alike", 1}, {"w-opp", 1}, {"open", 1}, {"close", 1}}},
    {"Colour, boundary contrast, morphology, and 10% black",
     "A light image.",
     {{"w-col", 1},
      {"w-area", 1},
      {"target-area", 0.10},
      {"w-alike", 1},
      {"w-opp", 1},
      {"open", 1},
      {"close", 1}}},
    {"Colour, 80% black, boundary, fixed white foreground",
     "Mostly black with a white foreground: paint the foreground as a feature and set it to "
     "White (Features; CLI --fix-feature ID=white), or click its regions to fix them.",
     {{"w-col", 1}, {"w-area", 1}, {"target-area", 0.80}, {"w-alike", 1}, {"w-opp", 1}}},
};

std::string rangeText(const ParamSpec& s) {
  return "[" + formatNumber(s.min) + ", " + formatNumber(s.max) + "]";
}

}  // namespace

const std::vector<ParamSpec>& paramSpecs() { return kParams; }

const ParamSpec* findParam(const std::string& name) {
  for (const auto& s : kParams)
    if (name == s.name) return &s;
  return nullptr;
}

namespace {
std::vector<std::string> splitList(const char* list) {
  std::vector<std::string> out;
  std::string cur;
  for (const char* c = list; *c; ++c) {
    if (*c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += *c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}
}  // namespace

std::vector<std::string> enumChoices(const ParamSpec& spec) { return splitList(spec.choices); }
std::vector<std::string> paramMethods(const ParamSpec& spec) { return splitList(spec.methods); }
std::vector<std::string> paramStyles(const ParamSpec& spec) { return splitList(spec.styles); }

const char* paramApplyName(ParamApply a) {
  switch (a) {
    case ParamApply::Load: return "load";
    case ParamApply::Segment: return "segment";
    case ParamApply::Restart: return "restart";
    case ParamApply::Live: return "live";
    case ParamApply::Picture: return "picture";
    case ParamApply::Export: return "export";
    case ParamApply::Abstraction: return "abstraction";
  }
  return "?";
}

const char* paramTypeName(ParamType t) {
  switch (t) {
    case ParamType::Int: return "int";
    case ParamType::Float: return "float";
    case ParamType::Bool: return "bool";
    case ParamType::Enum: return "enum";
  }
  return "?";
}

Status ParamSet::set(const std::string& name, double value) {
  const ParamSpec* s = findParam(name);
  if (!s) return invalidArgument("unknown parameter '" + name + "'");
  if (!std::isfinite(value))
    return invalidArgument("parameter '" + name + "' must be a finite number in " + rangeText(*s));
  if (value < s->min || value > s->max) {
    return invalidArgument("parameter '" + name + "' = " + formatNumber(value) +
                           " is outside its range " + rangeText(*s));
  }
  if (s->type != ParamType::Float && value != std::floor(value))
    return invalidArgument("parameter '" + name + "' must be a whole number in " + rangeText(*s));
  values_[name] = value;
  return Status::ok();
}

Status ParamSet::setFromString(const std::string& name, const std::string& text) {
  const ParamSpec* s = findParam(name);
  if (!s) return invalidArgument("unknown parameter '" + name + "'");
  if (s->type == ParamType::Enum) {
    auto choices = enumChoices(*s);
    for (size_t i = 0; i < choices.size(); ++i)
      if (choices[i] == text) return set(name, double(i));
    std::string all;
    for (auto& c : choices) all += (all.empty() ? "" : "|") + c;
    return invalidArgument("parameter '" + name + "' must be one of " + all + ", not '" + text +
                           "'");
  }
  if (s->type == ParamType::Bool) {
    if (text == "true" || text == "1") return set(name, 1);
    if (text == "false" || text == "0") return set(name, 0);
    return invalidArgument("parameter '" + name + "' must be true or false, not '" + text + "'");
  }
  const char* begin = text.c_str();
  char* end = nullptr;
  double v = std::strtod(begin, &end);
  if (text.empty() || end == begin || *end != '\0')
    return invalidArgument("parameter '" + name + "' needs a number in " + rangeText(*s) +
                           ", not '" + text + "'");
  return set(name, v);
}

double ParamSet::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it != values_.end()) return it->second;
  const ParamSpec* s = findParam(name);
  assert(s && "parameter missing from the registry");
  return s ? s->def : 0.0;
}

std::string ParamSet::getChoice(const std::string& name) const {
  const ParamSpec* s = findParam(name);
  if (!s) return "";
  auto choices = enumChoices(*s);
  size_t i = size_t(get(name));
  return i < choices.size() ? choices[i] : "";
}

const std::vector<Preset>& presets() { return kPresets; }

const std::vector<std::pair<const char*, double>>& interactiveDefaults() {
  return kInteractiveDefaults;
}

double interactiveDefault(const ParamSpec& spec) {
  for (const auto& kv : kInteractiveDefaults)
    if (std::strcmp(kv.first, spec.name) == 0) return kv.second;
  return spec.def;
}

const Preset* findPreset(const std::string& name) {
  for (const auto& p : kPresets)
    if (name == p.name) return &p;
  return nullptr;
}

std::vector<std::pair<std::string, double>> presetValues(const Preset& preset) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& s : kParams) {
    bool named = false;
    for (const auto& kv : preset.values)
      if (std::strcmp(kv.first, s.name) == 0) {
        out.emplace_back(s.name, kv.second);
        named = true;
      }
    if (!named && (std::strcmp(s.group, "energy") == 0 || std::strcmp(s.group, "post") == 0))
      out.emplace_back(s.name, s.def);
  }
  return out;
}

Status applyPreset(const std::string& name, ParamSet& params) {
  const Preset* p = findPreset(name);
  if (!p) return invalidArgument("unknown preset '" + name + "'");
  ParamSet next = params;
  for (const auto& kv : presetValues(*p)) WT_RETURN_IF_ERROR(next.set(kv.first, kv.second));
  params = next;
  return Status::ok();
}

std::string paramSpecsJson() {
  JsonWriter w;
  w.beginObject().key("params").beginArray();
  for (const auto& s : kParams) {
    w.beginObject();
    w.key("name").value(s.name).key("type").value(paramTypeName(s.type));
    w.key("default").value(s.def);
    if (interactiveDefault(s) != s.def) w.key("interactiveDefault").value(interactiveDefault(s));
    w.key("min").value(s.min).key("max").value(s.max);
    w.key("step").value(s.step).key("label").value(s.label).key("help").value(s.help);
    w.key("group").value(s.group);
    if (s.type == ParamType::Enum) {
      w.key("choices").beginArray();
      for (auto& c : enumChoices(s)) w.value(c);
      w.endArray();
    }
    w.key("apply").value(paramApplyName(s.apply));
    w.key("methods").beginArray();
    for (auto& m : paramMethods(s)) w.value(m);
    w.endArray().key("styles").beginArray();
    for (auto& st : paramStyles(s)) w.value(st);
    w.endArray();
    w.endObject();
  }
  w.endArray().key("presets").beginArray();
  for (const auto& p : kPresets) {
    w.beginObject().key("name").value(p.name).key("description").value(p.description);
    w.key("values").beginObject();  // everything the preset sets, resets included
    for (const auto& kv : presetValues(p)) w.key(kv.first).value(kv.second);
    w.endObject().endObject();
  }
  w.endArray().endObject();
  return w.str();
}

}  // namespace wt
