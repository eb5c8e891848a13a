// trace_test_support.h - helpers for the tracer / SVG / morphology tests:
// procedural bitmaps, component counting, and rendering SVG with the
// independent renderer rsvg-convert (Debian librsvg2-bin).
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "test_support.h"
#include "wholetone/core/image_io.h"
#include "wholetone/threshold/region_graph.h"
#include "wholetone/vector/trace.h"

namespace wt::test {

inline Bitmap blankBitmap(int w, int h) {
  Bitmap b;
  b.width = w, b.height = h;
  b.bits.assign(b.size(), 0);
  return b;
}

template <typename F>
void paint(Bitmap& b, uint8_t v, F inside) {
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x)
      if (inside(x + 0.5, y + 0.5)) b.bits[size_t(y) * b.width + x] = v;
}

inline void disc(Bitmap& b, double cx, double cy, double r, uint8_t v = 1) {
  paint(b, v,
        [&](double x, double y) { return (x - cx) * (x - cx) + (y - cy) * (y - cy) < r * r; });
}
inline void rect(Bitmap& b, double x0, double y0, double x1, double y1, uint8_t v = 1) {
  paint(b, v, [&](double x, double y) { return x >= x0 && x < x1 && y >= y0 && y < y1; });
}
inline void thickSegment(Bitmap& b, double ax, double ay, double bx, double by, double r,
                         uint8_t v = 1) {
  paint(b, v, [&](double x, double y) {
    double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
    double t = std::fmin(1, std::fmax(0, ((x - ax) * dx + (y - ay) * dy) / l2));
    double ex = x - ax - t * dx, ey = y - ay - t * dy;
    return ex * ex + ey * ey < r * r;
  });
}

// Connected components of pixels equal to `value` (8- or 4-connected),
// outside the image counting as white (so all border white is one).
inline int countComponents(const Bitmap& b, uint8_t value, bool eight) {
  const int W = b.width + 2, H = b.height + 2;
  std::vector<uint8_t> px(size_t(W) * H, 0);
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x)
      px[size_t(y + 1) * W + x + 1] = b.bits[size_t(y) * b.width + x];
  std::vector<uint8_t> seen(px.size(), 0);
  std::vector<int> stack;
  int n = 0;
  for (int s = 0; s < W * H; ++s) {
    if (seen[size_t(s)] || px[size_t(s)] != value) continue;
    ++n;
    stack.assign(1, s);
    seen[size_t(s)] = 1;
    while (!stack.empty()) {
      int p = stack.back();
      stack.pop_back();
      int x = p % W, y = p / W;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if ((dx == 0 && dy == 0) || (!eight && dx != 0 && dy != 0)) continue;
          int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= W || yy >= H) continue;
          int q = yy * W + xx;
          if (!seen[size_t(q)] && px[size_t(q)] == value) seen[size_t(q)] = 1, stack.push_back(q);
        }
    }
  }
  return n;
}

inline std::string tempPath(const std::string& name) {
  return "/tmp/wt_test_" + std::to_string(::getpid()) + "_" + name;
}

inline bool haveRsvg() { return std::system("command -v rsvg-convert >/dev/null 2>&1") == 0; }

#define WT_REQUIRE_RSVG()                                                   \
  do {                                                                      \
    if (!::wt::test::haveRsvg())                                            \
      FAIL(                                                                 \
          "rsvg-convert not found: install Debian's librsvg2-bin "          \
          "(apt-get install -y librsvg2-bin); the fidelity tests need it"); \
  } while (0)

// Renders SVG text with rsvg-convert onto white at w x h; grey per pixel.
inline std::vector<uint8_t> renderSvg(const std::string& svg, int w, int h) {
  const std::string in = tempPath("in.svg"), out = tempPath("out.png");
  FILE* f = std::fopen(in.c_str(), "wb");
  REQUIRE(f != nullptr);
  std::fwrite(svg.data(), 1, svg.size(), f);
  std::fclose(f);
  std::string cmd = "rsvg-convert -b white -w " + std::to_string(w) + " -h " + std::to_string(h) +
                    " -o " + out + " " + in;
  REQUIRE(std::system(cmd.c_str()) == 0);
  auto img = loadImageFile(out);
  std::remove(in.c_str());
  std::remove(out.c_str());
  REQUIRE(img.isOk());
  REQUIRE(img.value().width == w);
  REQUIRE(img.value().height == h);
  std::vector<uint8_t> grey(size_t(w) * h);
  for (size_t i = 0; i < grey.size(); ++i) grey[i] = img.value().pixels[i * 4];
  return grey;
}

// Pixels where the rendering is clearly on the other side of the bitmap
// (below 64 where the bitmap is white, above 192 where it is black).
inline int64_t disagreement(const Bitmap& b, const std::vector<uint8_t>& grey) {
  int64_t bad = 0;
  for (size_t i = 0; i < b.size(); ++i)
    if ((b.bits[i] && grey[i] > 192) || (!b.bits[i] && grey[i] < 64)) ++bad;
  return bad;
}

inline Bitmap thresholdGrey(int w, int h, const std::vector<uint8_t>& grey) {
  Bitmap b = blankBitmap(w, h);
  for (size_t i = 0; i < grey.size(); ++i) b.bits[i] = grey[i] < 128;
  return b;
}

// A region graph built by hand: areas and (a, b, d) edges; CSR filled in.
struct HandEdge {
  int a, b;
  double d;
};
inline RegionGraph handGraph(const std::vector<int64_t>& area, std::vector<HandEdge> edges) {
  RegionGraph g;
  g.numRegions = int(area.size());
  g.area = area;
  g.lab.resize(area.size());
  g.rgb.resize(area.size());
  g.bbox.resize(area.size());
  g.feature.assign(area.size(), -1);
  for (auto& e : edges)
    if (e.a > e.b) std::swap(e.a, e.b);
  std::sort(edges.begin(), edges.end(), [](const HandEdge& p, const HandEdge& q) {
    return p.a != q.a ? p.a < q.a : p.b < q.b;
  });
  for (const auto& e : edges) {
    RegionEdge re;
    re.a = e.a, re.b = e.b, re.d = e.d, re.length = 1;
    g.edges.push_back(re);
  }
  std::vector<std::vector<std::pair<int, int>>> adj(area.size());
  for (size_t k = 0; k < g.edges.size(); ++k) {
    adj[size_t(g.edges[k].a)].push_back({g.edges[k].b, int(k)});
    adj[size_t(g.edges[k].b)].push_back({g.edges[k].a, int(k)});
  }
  g.adjOffset.push_back(0);
  for (auto& l : adj) {
    std::sort(l.begin(), l.end());
    for (auto& p : l) g.adjNeighbour.push_back(p.first), g.adjEdge.push_back(p.second);
    g.adjOffset.push_back(int(g.adjNeighbour.size()));
  }
  return g;
}

}  // namespace wt::test
