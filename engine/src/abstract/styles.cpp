// styles.cpp - GI 2020 "Image Abstraction through Overlapping Region
// Growth", section 4 (region manipulation for stylization): region contours,
// contour simplification (Ramer-Douglas-Peucker), boundary smoothing (Fourier
// shape descriptors), polygon rasterisation and SVG, black and white, and
// reduced palettes (k-means). See abstract/styles.h for the contracts.
#include "wholetone/abstract/styles.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "wholetone/core/detmath.h"
#include "wholetone/core/image_io.h"
#include "wholetone/core/rng.h"
#include "wholetone/core/sort.h"
#include "wholetone/imgproc/resize.h"
#include "wholetone/vector/raster.h"
#include "wholetone/vector/svg.h"

namespace wt {

// ============================================================================
// 4 Contours of the original (unflattened) regions
// ============================================================================

namespace {

// Directions in image coordinates (y down): 0 = +x, 1 = +y, 2 = -x, 3 = -y.
// Boundary edges run with the region on their left, so outer boundaries have
// negative shoelace area and holes positive.
using CrackEdge = ShapeTracer::CrackEdge;

double shoelace(const std::vector<PointF>& p) {
  double a = 0;
  for (size_t i = 0, n = p.size(); i < n; ++i) {
    const PointF& u = p[i];
    const PointF& v = p[(i + 1) % n];
    a += u.x * v.y - v.x * u.y;
  }
  return 0.5 * a;
}

}  // namespace

ShapeTracer::ShapeTracer(const ImageRGBA8& photo)
    : photo_(photo),
      W_(photo.width),
      H_(photo.height),
      mark_(photo.size(), 0),
      vStamp_(size_t(photo.width + 1) * size_t(photo.height + 1), 0),
      vOut_(vStamp_.size() * 2, -1) {}

void ShapeTracer::onRegion(int id, const int32_t* members, size_t count, bool) {
  const int W = W_, H = H_, VW = W + 1;
  const int32_t stamp = id + 1;
  for (size_t i = 0; i < count; ++i) mark_[size_t(members[i])] = stamp;
  std::vector<CrackEdge>& edges = edges_;
  edges.clear();
  auto inside = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < W && y < H && mark_[size_t(y) * W + x] == stamp;
  };
  auto addEdge = [&](int fx, int fy, int tx, int ty, uint8_t dir) {
    int32_t from = fy * VW + fx, to = ty * VW + tx;
    int32_t e = int32_t(edges.size());
    edges.push_back({from, to, dir});
    if (vStamp_[size_t(from)] != stamp) {
      vStamp_[size_t(from)] = stamp;
      vOut_[size_t(from) * 2] = e;
      vOut_[size_t(from) * 2 + 1] = -1;
    } else {
      vOut_[size_t(from) * 2 + 1] = e;
    }
  };
  for (size_t i = 0; i < count; ++i) {
    int x = members[i] % W, y = members[i] / W;
    if (!inside(x, y - 1)) addEdge(x + 1, y, x, y, 2);
    if (!inside(x - 1, y)) addEdge(x, y, x, y + 1, 1);
    if (!inside(x, y + 1)) addEdge(x, y + 1, x + 1, y + 1, 0);
    if (!inside(x + 1, y)) addEdge(x + 1, y + 1, x + 1, y, 3);
  }
  RegionShape shape;
  shape.region = id;
  shape.area = int64_t(count);
  shape.colour = modal_.of(photo_, members, members + count);
  std::vector<uint8_t>& used = used_;
  used.assign(edges.size(), 0);
  std::vector<int32_t>& loop = loop_;
  for (size_t e0 = 0; e0 < edges.size(); ++e0) {
    if (used[e0]) continue;
    loop.clear();
    int32_t e = int32_t(e0);
    while (e >= 0 && !used[size_t(e)]) {
      used[size_t(e)] = 1;
      loop.push_back(e);
      const CrackEdge& ce = edges[size_t(e)];
      int32_t a = vOut_[size_t(ce.to) * 2], b = vOut_[size_t(ce.to) * 2 + 1];
      if (b >= 0 && !used[size_t(a)] && !used[size_t(b)]) {
        // Saddle (two diagonal pixels meet): turn right, which keeps
        // diagonally touching pixels in one contour (8-connectivity).
        uint8_t right = uint8_t((ce.dir + 1) & 3);
        e = edges[size_t(a)].dir == right ? a : b;
      } else {
        e = (a >= 0 && !used[size_t(a)]) ? a : ((b >= 0 && !used[size_t(b)]) ? b : -1);
      }
    }
    // Keep only the corners (where the direction changes).
    Contour c;
    const size_t n = loop.size();
    for (size_t i = 0; i < n; ++i) {
      const CrackEdge& cur = edges[size_t(loop[i])];
      const CrackEdge& prev = edges[size_t(loop[(i + n - 1) % n])];
      if (cur.dir != prev.dir) c.points.push_back({double(cur.from % VW), double(cur.from / VW)});
    }
    if (c.points.size() < 3) continue;
    c.hole = shoelace(c.points) > 0;
    shape.contours.push_back(std::move(c));
  }
  shapes.push_back(std::move(shape));
}

std::vector<RegionShape> traceRegionContours(const ImageRGBA8& photo,
                                             const RegionCollector& regions) {
  ShapeTracer t(photo);
  for (int r = 0; r < regions.numRegions(); ++r)
    t.onRegion(r, regions.begin(r), size_t(regions.size(r)), regions.capped[size_t(r)] != 0);
  return std::move(t.shapes);
}

// ============================================================================
// 4 Contour simplification: Ramer-Douglas-Peucker
// ============================================================================

namespace {

double segmentDistance2(const PointF& p, const PointF& a, const PointF& b) {
  const double vx = b.x - a.x, vy = b.y - a.y;
  const double wx = p.x - a.x, wy = p.y - a.y;
  const double len2 = vx * vx + vy * vy;
  double t = len2 > 0 ? (wx * vx + wy * vy) / len2 : 0.0;
  t = std::min(1.0, std::max(0.0, t));
  const double dx = wx - t * vx, dy = wy - t * vy;
  return dx * dx + dy * dy;
}

}  // namespace

std::vector<PointF> simplifyRdp(const std::vector<PointF>& pts, double epsilon) {
  const size_t n = pts.size();
  if (n < 3) return {};
  const double eps2 = std::max(0.0, epsilon) * std::max(0.0, epsilon);
  // Anchors: vertex 0 and the vertex farthest from it.
  size_t far = 0;
  double farD = -1;
  for (size_t i = 1; i < n; ++i) {
    double dx = pts[i].x - pts[0].x, dy = pts[i].y - pts[0].y;
    double d = dx * dx + dy * dy;
    if (d > farD) {
      farD = d;
      far = i;
    }
  }
  std::vector<uint8_t> keep(n, 0);
  keep[0] = keep[far] = 1;
  // Chains [a, b] over indices modulo n (b may be n meaning vertex 0).
  std::vector<std::pair<size_t, size_t>> stack = {{0, far}, {far, n}};
  while (!stack.empty()) {
    auto [a, b] = stack.back();
    stack.pop_back();
    if (b <= a + 1) continue;
    const PointF& pa = pts[a % n];
    const PointF& pb = pts[b % n];
    double best = -1;
    size_t bi = a;
    for (size_t i = a + 1; i < b; ++i) {
      double d = segmentDistance2(pts[i], pa, pb);
      if (d > best) {
        best = d;
        bi = i;
      }
    }
    // epsilon = 0 still drops exactly collinear vertices.
    if (best > eps2 && best > 1e-18) {
      keep[bi] = 1;
      stack.push_back({a, bi});
      stack.push_back({bi, b});
    }
  }
  std::vector<PointF> out;
  for (size_t i = 0; i < n; ++i)
    if (keep[i]) out.push_back(pts[i]);
  if (out.size() < 3 || std::fabs(shoelace(out)) < 1e-12) return {};
  return out;
}

void simplifyShapesRdp(std::vector<RegionShape>& shapes, double epsilon) {
  for (auto& s : shapes) {
    std::vector<Contour> kept;
    for (auto& c : s.contours) {
      Contour d;
      d.hole = c.hole;
      d.points = simplifyRdp(c.points, epsilon);
      if (!d.points.empty()) kept.push_back(std::move(d));
    }
    s.contours = std::move(kept);
  }
  shapes.erase(std::remove_if(shapes.begin(), shapes.end(),
                              [](const RegionShape& s) { return s.contours.empty(); }),
               shapes.end());
}

// ============================================================================
// 4 Boundary smoothing: Fourier shape descriptors
// ============================================================================

std::vector<PointF> smoothFourier(const std::vector<PointF>& pts, int coefficients, int samples) {
  const size_t n = pts.size();
  if (n < 3 || coefficients < 2) return {};
  // Resample at unit arc length.
  double perimeter = 0;
  for (size_t i = 0; i < n; ++i) {
    const PointF& a = pts[i];
    const PointF& b = pts[(i + 1) % n];
    perimeter += std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y));
  }
  const int M = std::max(3, int(std::lround(perimeter)));
  std::vector<double> zx(static_cast<size_t>(M)), zy(static_cast<size_t>(M));
  {
    const double step = perimeter / M;
    size_t seg = 0;
    double segStart = 0;  // arc length at pts[seg]
    for (int j = 0; j < M; ++j) {
      const double s = j * step;
      for (;;) {
        const PointF& a = pts[seg];
        const PointF& b = pts[(seg + 1) % n];
        double len = std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y));
        if (s <= segStart + len || seg + 1 == n) {
          double t = len > 0 ? (s - segStart) / len : 0.0;
          t = std::min(1.0, std::max(0.0, t));
          zx[size_t(j)] = a.x + t * (b.x - a.x);
          zy[size_t(j)] = a.y + t * (b.y - a.y);
          break;
        }
        segStart += len;
        ++seg;
      }
    }
  }
  // Twiddles e^{-2 pi i j / M}: exact det:: values every 32 steps, complex
  // multiplication in between (deterministic, error ~1e-15).
  std::vector<double> tc(static_cast<size_t>(M)), ts(static_cast<size_t>(M));
  {
    const double base = -2.0 * det::kPi / M;
    const double c1 = det::cos(base), s1 = det::sin(base);
    for (int j = 0; j < M; ++j) {
      if (j % 32 == 0) {
        tc[size_t(j)] = det::cos(base * j);
        ts[size_t(j)] = det::sin(base * j);
      } else {
        const double pc = tc[size_t(j) - 1], ps = ts[size_t(j) - 1];
        tc[size_t(j)] = pc * c1 - ps * s1;
        ts[size_t(j)] = pc * s1 + ps * c1;
      }
    }
  }
  // Frequencies 0, +1, -1, +2, -2, ... (the n lowest), limited to |f| < M/2.
  std::vector<int> freqs;
  for (int i = 0; int(freqs.size()) < coefficients; ++i) {
    int f = (i + 1) / 2 * (i % 2 == 1 ? 1 : -1);
    if (2 * std::abs(f) >= M) break;
    freqs.push_back(f);
  }
  std::vector<double> Zr(freqs.size()), Zi(freqs.size());
  for (size_t q = 0; q < freqs.size(); ++q) {
    const int f = freqs[q];
    double re = 0, im = 0;
    int64_t idx = 0;
    const int64_t stepIdx = ((int64_t(f) % M) + M) % M;
    for (int j = 0; j < M; ++j) {
      const double c = tc[size_t(idx)], s = ts[size_t(idx)];
      re += zx[size_t(j)] * c - zy[size_t(j)] * s;
      im += zx[size_t(j)] * s + zy[size_t(j)] * c;
      idx += stepIdx;
      if (idx >= M) idx -= M;
    }
    Zr[q] = re / M;
    Zi[q] = im / M;
  }
  // Reconstruction at S points.
  int S = samples > 0 ? samples : std::min(M, 128);
  S = std::max(S, 8);
  std::vector<PointF> out(static_cast<size_t>(S));
  for (int m = 0; m < S; ++m) {
    double x = 0, y = 0;
    for (size_t q = 0; q < freqs.size(); ++q) {
      // e^{+2 pi i f m / S}; reduce the angle's integer part first.
      const int64_t num = ((int64_t(freqs[q]) * m) % S + S) % S;
      const double ang = 2.0 * det::kPi * double(num) / S;
      const double c = det::cos(ang), s = det::sin(ang);
      x += Zr[q] * c - Zi[q] * s;
      y += Zr[q] * s + Zi[q] * c;
    }
    out[size_t(m)] = {x, y};
  }
  if (std::fabs(shoelace(out)) < 1e-9) return {};
  return out;
}

void smoothShapesFourier(std::vector<RegionShape>& shapes, int coefficients) {
  for (auto& s : shapes) {
    std::vector<Contour> kept;
    for (auto& c : s.contours) {
      if (c.hole) continue;
      Contour d;
      d.points = smoothFourier(c.points, coefficients);
      if (!d.points.empty()) kept.push_back(std::move(d));
    }
    s.contours = std::move(kept);
  }
  shapes.erase(std::remove_if(shapes.begin(), shapes.end(),
                              [](const RegionShape& s) { return s.contours.empty(); }),
               shapes.end());
}

// ============================================================================
// 4 Drawing: largest first over the smoothed copy (raster and SVG)
// ============================================================================

namespace {

void sortLargestFirst(std::vector<RegionShape>& shapes) {
  stableSort(shapes.begin(), shapes.end(), [](const RegionShape& a, const RegionShape& b) {
    if (a.area != b.area) return a.area > b.area;
    return a.region < b.region;
  });
}

}  // namespace

ImageRGBA8 renderShapes(const ImageRGBA8& background, std::vector<RegionShape> shapes) {
  ImageRGBA8 img = background;
  const int W = img.width, H = img.height;
  sortLargestFirst(shapes);
  struct Crossing {
    int32_t row;
    double x;
  };
  std::vector<Crossing> xs;
  for (const auto& s : shapes) {
    xs.clear();
    for (const auto& c : s.contours) {
      const size_t n = c.points.size();
      for (size_t i = 0; i < n; ++i) {
        const PointF& a = c.points[i];
        const PointF& b = c.points[(i + 1) % n];
        if (a.y == b.y) continue;
        const double ylo = std::min(a.y, b.y), yhi = std::max(a.y, b.y);
        // Rows whose centre y+0.5 lies in [ylo, yhi).
        int r0 = int(std::ceil(ylo - 0.5)), r1 = int(std::ceil(yhi - 0.5)) - 1;
        r0 = std::max(r0, 0);
        r1 = std::min(r1, H - 1);
        for (int row = r0; row <= r1; ++row) {
          const double yc = row + 0.5;
          xs.push_back({row, a.x + (yc - a.y) * (b.x - a.x) / (b.y - a.y)});
        }
      }
    }
    // Equal crossings are identical (row and x are all a crossing has).
    stableSort(xs.begin(), xs.end(), [](const Crossing& p, const Crossing& q) {
      return p.row != q.row ? p.row < q.row : p.x < q.x;
    });
    for (size_t i = 0; i + 1 < xs.size();) {
      if (xs[i + 1].row != xs[i].row) {
        ++i;  // unpaired crossing (cannot happen for closed contours)
        continue;
      }
      int x0 = std::max(0, int(std::ceil(xs[i].x - 0.5)));
      int x1 = std::min(W, int(std::ceil(xs[i + 1].x - 0.5)));
      uint8_t* row = img.pixels.data() + size_t(xs[i].row) * W * 4;
      for (int x = x0; x < x1; ++x) {
        row[4 * x] = s.colour.r;
        row[4 * x + 1] = s.colour.g;
        row[4 * x + 2] = s.colour.b;
        row[4 * x + 3] = 255;
      }
      i += 2;
    }
  }
  return img;
}

std::string shapesToSvg(int width, int height, std::vector<RegionShape> shapes,
                        const ImageRGBA8& background, Rgb8 fallback, int backgroundScale) {
  sortLargestFirst(shapes);
  std::vector<SvgFill> fills(shapes.size());
  for (size_t i = 0; i < shapes.size(); ++i) {
    fills[i].colour = shapes[i].colour;
    for (auto& c : shapes[i].contours) fills[i].contours.push_back(std::move(c.points));
  }
  return writeFillsSvg(width, height, fills, background, backgroundScale, fallback);
}

// ============================================================================
// 4 Drawing at an output size (exports)
// ============================================================================

Result<ImageRGBA8> renderShapesAt(int width, int height, const ImageRGBA8& background,
                                  std::vector<RegionShape> shapes, int outW, int outH,
                                  bool antialias) {
  WT_RETURN_IF_ERROR(checkOutputSize(outW, outH));
  if (width <= 0 || height <= 0)
    return invalidArgument("shapes: the source size " + std::to_string(width) + "x" +
                           std::to_string(height) + " has no pixels");
  ImageRGBA8 img;
  if (background.width > 0 && background.height > 0) {
    img = resizeBilinear(background, outW, outH);
  } else {
    img.width = outW, img.height = outH;
    img.pixels.assign(size_t(outW) * size_t(outH) * 4, 255);
  }
  sortLargestFirst(shapes);
  const double sx = double(outW) / width, sy = double(outH) / height;
  std::vector<ColourLayer> layers(shapes.size());
  for (size_t i = 0; i < shapes.size(); ++i) {
    layers[i].colour = shapes[i].colour;
    for (const auto& c : shapes[i].contours) {
      std::vector<Point2> pts;
      pts.reserve(c.points.size());
      for (const PointF& p : c.points) pts.push_back({p.x * sx, p.y * sy});
      layers[i].polygons.push_back(std::move(pts));
    }
  }
  paintLayers(img, layers, antialias);
  return img;
}

Result<std::string> shapesToSvgAt(int width, int height, std::vector<RegionShape> shapes,
                                  const ImageRGBA8& background, Rgb8 fallback, int backgroundScale,
                                  int outW, int outH, double physicalWidthMm) {
  WT_RETURN_IF_ERROR(checkOutputSize(outW, outH));
  if (width <= 0 || height <= 0)
    return invalidArgument("shapes: the source size " + std::to_string(width) + "x" +
                           std::to_string(height) + " has no pixels");
  if (!(physicalWidthMm >= 0) || !std::isfinite(physicalWidthMm))
    return invalidArgument("physical-width must be a finite number >= 0");
  const double sx = double(outW) / width, sy = double(outH) / height;
  // At the source size the factors are exactly 1 and nothing moves.
  if (sx != 1 || sy != 1)
    for (auto& s : shapes)
      for (auto& c : s.contours)
        for (PointF& p : c.points) p.x *= sx, p.y *= sy;
  sortLargestFirst(shapes);
  std::vector<SvgFill> fills(shapes.size());
  for (size_t i = 0; i < shapes.size(); ++i) {
    fills[i].colour = shapes[i].colour;
    for (auto& c : shapes[i].contours) fills[i].contours.push_back(std::move(c.points));
  }
  return writeFillsSvg(outW, outH, fills, background, backgroundScale, fallback, physicalWidthMm);
}

// ============================================================================
// 4 Reduced colour palettes: black and white, k-means palette
// ============================================================================

ImageRGBA8 renderBlackWhite(const ImageRGBA8& photo, const FlatRegions& flat, double level) {
  std::vector<Rgb8> modal = modalColours(photo, flat.labels.labels, flat.labels.numRegions);
  for (auto& c : modal) {
    uint8_t v = rgb8ToLab(c).L < level ? 0 : 255;
    c = {v, v, v};
  }
  return paintLabels(flat.labels, modal);
}

Result<PaletteResult> paletteFromImage(const ImageRGBA8& ref, int k, uint64_t seed) {
  if (k <= 0) return invalidArgument("palette-k must be at least 1, not " + std::to_string(k));
  if (ref.size() == 0) return invalidArgument("palette reference image has no pixels");
  PaletteResult out;
  out.requestedK = k;
  // Distinct colours with counts.
  std::vector<uint32_t> packed(ref.size());
  for (size_t i = 0; i < ref.size(); ++i) {
    const uint8_t* p = &ref.pixels[4 * i];
    Rgb8 c = overWhite(p);
    packed[i] = (uint32_t(c.r) << 16) | (uint32_t(c.g) << 8) | c.b;
  }
  stableSort(packed.begin(), packed.end());
  std::vector<uint32_t> colour;
  std::vector<double> weight;
  for (size_t i = 0; i < packed.size();) {
    size_t j = i;
    while (j < packed.size() && packed[j] == packed[i]) ++j;
    colour.push_back(packed[i]);
    weight.push_back(double(j - i));
    i = j;
  }
  const size_t D = colour.size();
  out.distinctColours = int(D);
  auto unpack = [](uint32_t v) { return Rgb8{uint8_t(v >> 16), uint8_t(v >> 8), uint8_t(v)}; };
  auto sortPalette = [](std::vector<Rgb8>& pal) {
    std::vector<std::pair<double, uint32_t>> keyed;
    for (auto& c : pal)
      keyed.push_back({rgb8ToLab(c).L, (uint32_t(c.r) << 16) | (uint32_t(c.g) << 8) | c.b});
    stableSort(keyed.begin(), keyed.end());
    pal.clear();
    for (auto& kv : keyed)
      pal.push_back({uint8_t(kv.second >> 16), uint8_t(kv.second >> 8), uint8_t(kv.second)});
  };
  if (size_t(k) >= D) {
    // Documented: never more palette entries than distinct colours.
    for (uint32_t c : colour) out.colours.push_back(unpack(c));
    sortPalette(out.colours);
    return out;
  }
  std::vector<Lab> pts(D);
  for (size_t i = 0; i < D; ++i) pts[i] = rgb8ToLab(unpack(colour[i]));
  auto d2 = [](const Lab& a, const Lab& b) {
    double dl = double(a.L) - b.L, da = double(a.a) - b.a, db = double(a.b) - b.b;
    return dl * dl + da * da + db * db;
  };
  // k-means++ seeding, weighted by pixel counts.
  Pcg32 rng(seed);
  std::vector<Lab> centre;
  std::vector<double> best(D, std::numeric_limits<double>::max());
  auto pick = [&](const std::vector<double>& w) {
    double total = 0;
    for (double v : w) total += v;
    double r = rng.uniform() * total, acc = 0;
    for (size_t i = 0; i < D; ++i) {
      acc += w[i];
      if (acc > r && w[i] > 0) return i;
    }
    for (size_t i = D; i-- > 0;)
      if (w[i] > 0) return i;
    return size_t(0);
  };
  centre.push_back(pts[pick(weight)]);
  std::vector<double> w2(D);
  while (int(centre.size()) < k) {
    for (size_t i = 0; i < D; ++i) {
      best[i] = std::min(best[i], d2(pts[i], centre.back()));
      w2[i] = weight[i] * best[i];
    }
    centre.push_back(pts[pick(w2)]);
  }
  // Lloyd iterations.
  std::vector<int> assign(D, -1);
  std::vector<double> acc(size_t(k) * 4);
  int it = 0;
  for (; it < 100; ++it) {
    bool changed = false;
    for (size_t i = 0; i < D; ++i) {
      int bi = 0;
      double bd = d2(pts[i], centre[0]);
      for (int c = 1; c < k; ++c) {
        double d = d2(pts[i], centre[size_t(c)]);
        if (d < bd) {
          bd = d;
          bi = c;
        }
      }
      if (assign[i] != bi) {
        assign[i] = bi;
        changed = true;
      }
      best[i] = bd;
    }
    if (!changed && it > 0) break;
    std::fill(acc.begin(), acc.end(), 0.0);
    for (size_t i = 0; i < D; ++i) {
      double* a = &acc[size_t(assign[i]) * 4];
      a[0] += weight[i] * pts[i].L;
      a[1] += weight[i] * pts[i].a;
      a[2] += weight[i] * pts[i].b;
      a[3] += weight[i];
    }
    for (int c = 0; c < k; ++c) {
      double* a = &acc[size_t(c) * 4];
      if (a[3] > 0) {
        centre[size_t(c)] = {float(a[0] / a[3]), float(a[1] / a[3]), float(a[2] / a[3])};
      } else {
        // Empty cluster: move it to the point worst served by its centre.
        size_t far = 0;
        for (size_t i = 1; i < D; ++i)
          if (weight[i] * best[i] > weight[far] * best[far]) far = i;
        centre[size_t(c)] = pts[far];
        best[far] = 0;
      }
    }
  }
  out.iterations = it;
  for (const auto& c : centre) out.colours.push_back(labToRgb8(c));
  sortPalette(out.colours);
  return out;
}

ImageRGBA8 renderPalette(const ImageRGBA8& photo, const FlatRegions& flat,
                         const std::vector<Rgb8>& palette) {
  const int R = flat.labels.numRegions;
  LabImage lab = toLab(photo);
  std::vector<double> acc(size_t(std::max(R, 0)) * 4, 0.0);
  for (size_t i = 0; i < lab.size(); ++i) {
    int32_t l = flat.labels.labels[i];
    if (l < 0 || l >= R) continue;
    double* a = &acc[size_t(l) * 4];
    a[0] += lab.pixels[i].L;
    a[1] += lab.pixels[i].a;
    a[2] += lab.pixels[i].b;
    a[3] += 1;
  }
  std::vector<Lab> pal;
  for (auto& c : palette) pal.push_back(rgb8ToLab(c));
  std::vector<Rgb8> colours(size_t(std::max(R, 0)));
  for (int l = 0; l < R && !pal.empty(); ++l) {
    const double* a = &acc[size_t(l) * 4];
    if (a[3] == 0) continue;
    const double L = a[0] / a[3], A = a[1] / a[3], B = a[2] / a[3];
    size_t bi = 0;
    double bd = std::numeric_limits<double>::max();
    for (size_t c = 0; c < pal.size(); ++c) {
      double dl = L - pal[c].L, da = A - pal[c].a, db = B - pal[c].b;
      double d = dl * dl + da * da + db * db;
      if (d < bd) {
        bd = d;
        bi = c;
      }
    }
    colours[size_t(l)] = palette[bi];
  }
  return paintLabels(flat.labels, colours);
}

}  // namespace wt
