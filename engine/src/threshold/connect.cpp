// connect.cpp - one piece of the chosen colour, with bridges. See connect.h.
#include "wholetone/threshold/connect.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <unordered_map>
#include <utility>

#include "wholetone/core/sort.h"

namespace wt {

namespace {

// Step costs (connect.h): a base for length plus the tone difference.
constexpr int64_t kStepBase = 16;
constexpr double kStepTone = 64;
constexpr uint64_t kUnreached = std::numeric_limits<uint64_t>::max();

struct Labelled {
  std::vector<int32_t> comp;   // component id per pixel of the colour, -1 otherwise
  std::vector<int64_t> sizes;  // pixels per component
};

// 4-connected components of the pixels whose bit is `bit`, ids in raster
// order of each component's first pixel.
Labelled label(const Bitmap& bm, uint8_t bit) {
  const int W = bm.width, H = bm.height;
  Labelled out;
  out.comp.assign(bm.size(), -1);
  std::vector<uint32_t> stack;
  for (size_t start = 0; start < bm.size(); ++start) {
    if (bm.bits[start] != bit || out.comp[start] >= 0) continue;
    const int32_t id = int32_t(out.sizes.size());
    int64_t size = 0;
    out.comp[start] = id;
    stack.push_back(uint32_t(start));
    while (!stack.empty()) {
      const uint32_t p = stack.back();
      stack.pop_back();
      ++size;
      const int x = int(p % uint32_t(W)), y = int(p / uint32_t(W));
      auto visit = [&](size_t q) {
        if (bm.bits[q] == bit && out.comp[q] < 0) {
          out.comp[q] = id;
          stack.push_back(uint32_t(q));
        }
      };
      if (x > 0) visit(p - 1);
      if (x + 1 < W) visit(p + 1);
      if (y > 0) visit(p - size_t(W));
      if (y + 1 < H) visit(p + size_t(W));
    }
    out.sizes.push_back(size);
  }
  return out;
}

bool inFrame(int x, int y, int W, int H, int frame) {
  return x < frame || y < frame || x >= W - frame || y >= H - frame;
}

}  // namespace

const char* connectColourName(ConnectColour c) {
  switch (c) {
    case ConnectColour::Black: return "black";
    case ConnectColour::White: return "white";
    default: return "none";
  }
}

Status checkFrameHasConnect(const ParamSet& params) {
  if (params.getInt("frame") > 0 && params.getChoice("connect") == "none")
    return invalidArgument(
        "frame: a frame is part of the piece that holds together; it needs --connect black or "
        "white");
  return Status::ok();
}

Result<ConnectOptions> connectOptionsFromParams(const ParamSet& params, int width, int height) {
  ConnectOptions o;
  const std::string c = params.getChoice("connect");
  o.colour = c == "black"   ? ConnectColour::Black
             : c == "white" ? ConnectColour::White
                            : ConnectColour::None;
  if (o.colour == ConnectColour::None) return o;  // no frame either
  o.frame = params.getInt("frame");
  double w = params.get("bridge-width");
  const double mm = params.get("bridge-mm"), physical = params.get("physical-width");
  const bool inMm = mm > 0 && physical > 0;
  if (inMm) w = mm * width / physical;
  o.bridgeWidth = std::max(2, int(std::lround(w)));
  const int shorter = std::min(width, height);
  if (o.bridgeWidth >= shorter) {
    char msg[200];
    if (inMm)
      std::snprintf(msg, sizeof msg,
                    "bridge-mm: %g mm is %d pixels at %g mm wide, not narrower than the %dx%d "
                    "picture",
                    mm, o.bridgeWidth, physical, width, height);
    else
      std::snprintf(msg, sizeof msg,
                    "bridge-width: %d pixels is not narrower than the %dx%d picture", o.bridgeWidth,
                    width, height);
    return invalidArgument(msg);
  }
  if (2 * o.frame >= shorter) {
    char msg[160];
    std::snprintf(msg, sizeof msg, "frame: %d pixels a side leaves nothing of the %dx%d picture",
                  o.frame, width, height);
    return invalidArgument(msg);
  }
  return o;
}

int countComponents(const Bitmap& bm, bool black, int frame) {
  Bitmap b = bm;
  const uint8_t bit = black ? 1 : 0;
  if (frame > 0)
    for (int y = 0; y < b.height; ++y)
      for (int x = 0; x < b.width; ++x)
        if (inFrame(x, y, b.width, b.height, frame)) b.bits[size_t(y) * size_t(b.width) + x] = bit;
  return int(label(b, bit).sizes.size());
}

Result<ConnectResult> connectBitmap(Bitmap& bm, const std::vector<float>& tone,
                                    const ConnectOptions& opt, const LabelImage* regions) {
  ConnectResult r;
  r.colour = opt.colour;
  r.frame = opt.frame;
  r.bridgeWidth = opt.bridgeWidth;
  if (opt.colour == ConnectColour::None) return r;
  const int W = bm.width, H = bm.height;
  const size_t n = bm.size();
  if (W <= 0 || H <= 0 || bm.bits.size() != n)
    return invalidArgument("connect: no bitmap to connect");
  if (tone.size() != n) return invalidArgument("connect: the tone map does not match the bitmap");
  if (regions && (regions->width != W || regions->height != H || regions->labels.size() != n))
    return invalidArgument("connect: the label image does not match the bitmap");
  if (opt.bridgeWidth < 1 || opt.bridgeWidth >= std::min(W, H) || opt.frame < 0 ||
      2 * opt.frame >= std::min(W, H))
    return invalidArgument("connect: bridge or frame width out of range for the picture");
  const uint8_t bit = opt.colour == ConnectColour::Black ? 1 : 0;
  const float target = opt.colour == ConnectColour::Black ? 0.f : 1.f;
  r.marks.assign(n, 0);

  // (1) Parts of the colour narrower than 2 pixels go (an opening with a
  // 2x2 square): they cannot be cut, and the tracer's smoothing would pinch
  // them off, so the SVG would fall apart where the bitmap does not.
  {
    std::vector<uint8_t> keep(n, 0);
    for (int y = 0; y + 1 < H; ++y)
      for (int x = 0; x + 1 < W; ++x) {
        const size_t i = size_t(y) * size_t(W) + size_t(x);
        if (bm.bits[i] == bit && bm.bits[i + 1] == bit && bm.bits[i + size_t(W)] == bit &&
            bm.bits[i + size_t(W) + 1] == bit)
          keep[i] = keep[i + 1] = keep[i + size_t(W)] = keep[i + size_t(W) + 1] = 1;
      }
    for (size_t i = 0; i < n; ++i)
      if (bm.bits[i] == bit && !keep[i]) {
        bm.bits[i] = uint8_t(1 - bit);
        ++r.thinPixels;
      }
  }

  // (2) The frame.
  if (opt.frame > 0)
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const size_t i = size_t(y) * size_t(W) + size_t(x);
        if (inFrame(x, y, W, H, opt.frame) && bm.bits[i] != bit) {
          bm.bits[i] = bit;
          r.marks[i] = 2;
          ++r.paintedPixels;
        }
      }

  // (3) Components; the main piece.
  Labelled L = label(bm, bit);
  const int K = int(L.sizes.size());
  if (K == 0) return r;  // nothing of the colour: nothing to hold
  int main = 0;
  if (opt.frame == 0)
    for (int k = 1; k < K; ++k)
      if (L.sizes[size_t(k)] > L.sizes[size_t(main)]) main = k;
  r.islands = K - 1;
  for (size_t i = 0; i < n; ++i)
    if (L.comp[i] >= 0 && L.comp[i] != main) {
      r.marks[i] = 1;
      ++r.islandPixels;
    }
  if (K == 1) {
    r.pieces = 1;
    return r;
  }

  auto stepCost = [&](size_t q) {
    return uint64_t(kStepBase + std::lround(kStepTone * std::fabs(tone[q] - target)));
  };
  // (4) Multi-source Dijkstra over the other colour.
  std::vector<uint64_t> dist(n, kUnreached);
  std::vector<uint8_t> from(n, 0);  // 1 left, 2 right, 3 up, 4 down: where the path came from
  std::vector<int32_t>& comp = L.comp;
  using Item = std::pair<uint64_t, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (size_t i = 0; i < n; ++i) {
    if (bm.bits[i] != bit) continue;
    dist[i] = 0;
    const int x = int(i % size_t(W)), y = int(i / size_t(W));
    const bool border = (x > 0 && bm.bits[i - 1] != bit) || (x + 1 < W && bm.bits[i + 1] != bit) ||
                        (y > 0 && bm.bits[i - size_t(W)] != bit) ||
                        (y + 1 < H && bm.bits[i + size_t(W)] != bit);
    if (border) heap.push({0, uint32_t(i)});
  }
  while (!heap.empty()) {
    const uint64_t d = heap.top().first;
    const uint32_t p = heap.top().second;
    heap.pop();
    if (d > dist[p]) continue;
    const int x = int(p % uint32_t(W)), y = int(p / uint32_t(W));
    auto relax = [&](size_t q, uint8_t dir) {
      if (bm.bits[q] == bit) return;
      const uint64_t nd = d + stepCost(q);
      if (nd < dist[q]) {
        dist[q] = nd;
        comp[q] = comp[p];
        from[q] = dir;
        heap.push({nd, uint32_t(q)});
      }
    };
    if (x > 0) relax(p - 1, 2);              // q's predecessor is to its right
    if (x + 1 < W) relax(p + 1, 1);          // ... to its left
    if (y > 0) relax(p - size_t(W), 4);      // ... below it
    if (y + 1 < H) relax(p + size_t(W), 3);  // ... above it
  }

  // (5) Candidate links, the cheapest per pair of components; Kruskal.
  struct Cand {
    uint64_t cost;
    int32_t a, b;
    uint32_t p, q;
    int32_t region = -1;  // >= 0: a region flip joining a and b (and its other components)
  };
  std::unordered_map<uint64_t, size_t> best;
  std::vector<Cand> cands;
  auto consider = [&](size_t p, size_t q) {
    int32_t a = comp[p], b = comp[q];
    if (a == b || a < 0 || b < 0) return;
    uint32_t pp = uint32_t(p), qq = uint32_t(q);
    if (a > b) std::swap(a, b), std::swap(pp, qq);
    const uint64_t cost = dist[p] + dist[q];
    const uint64_t key = (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
    auto it = best.find(key);
    if (it == best.end()) {
      best.emplace(key, cands.size());
      cands.push_back({cost, a, b, pp, qq});
    } else if (cost < cands[it->second].cost) {
      cands[it->second] = {cost, a, b, pp, qq};
    }
  };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = size_t(y) * size_t(W) + size_t(x);
      if (x + 1 < W) consider(i, i + 1);
      if (y + 1 < H) consider(i, i + size_t(W));
    }
  // Region flips (a repair on the region graph): a region of the other
  // colour that touches two or more components joins them all when it
  // turns to the colour. It competes with the strips at the cost of
  // painting it, its pixels' step costs divided by the bridge width (a strip
  // paints about width pixels per pixel of its centre line).
  std::vector<std::pair<int32_t, int32_t>> touch;  // (region, component), then unique
  std::vector<size_t> touchStart;                  // per region candidate: its range in touch
  if (regions) {
    for (size_t i = 0; i < n; ++i) {
      if (bm.bits[i] == bit) continue;
      const int x = int(i % size_t(W)), y = int(i / size_t(W));
      const int32_t r0 = regions->labels[i];
      auto near = [&](size_t q) {
        if (bm.bits[q] == bit) touch.push_back({r0, comp[q]});
      };
      if (x > 0) near(i - 1);
      if (x + 1 < W) near(i + 1);
      if (y > 0) near(i - size_t(W));
      if (y + 1 < H) near(i + size_t(W));
    }
    // (core/sort.h: pairs in their total order; equal ones are identical.)
    stableSort(touch.begin(), touch.end());
    touch.erase(std::unique(touch.begin(), touch.end()), touch.end());
    std::vector<uint64_t> paint(size_t(regions->numRegions), 0);
    for (size_t i = 0; i < n; ++i)
      if (bm.bits[i] != bit) paint[size_t(regions->labels[i])] += stepCost(i);
    for (size_t k = 0; k < touch.size();) {
      size_t e = k;
      while (e < touch.size() && touch[e].first == touch[k].first) ++e;
      if (e - k >= 2) {
        const uint64_t cost = paint[size_t(touch[k].first)] / uint64_t(opt.bridgeWidth);
        cands.push_back({cost, touch[k].second, touch[k + 1].second, 0, 0, touch[k].first});
        touchStart.push_back(k);
      }
      k = e;
    }
  }
  // A total order (core/sort.h: the same result as std::sort): one pixel
  // bridge per pair of pieces (`best`) and one flip per region, so no two
  // candidates agree on (cost, a, b, region).
  stableSort(cands.begin(), cands.end(), [](const Cand& u, const Cand& v) {
    if (u.cost != v.cost) return u.cost < v.cost;
    if (u.a != v.a) return u.a < v.a;
    if (u.b != v.b) return u.b < v.b;
    return u.region < v.region;
  });
  std::vector<int32_t> parent(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) parent[size_t(k)] = k;
  auto root = [&](int32_t k) {
    while (parent[size_t(k)] != k) k = parent[size_t(k)] = parent[size_t(parent[size_t(k)])];
    return k;
  };
  // Paths traced on the bits before any painting, then painted.
  std::vector<uint32_t> path;
  auto trace = [&](uint32_t p) {
    int len = 0;
    size_t i = p;
    while (bm.bits[i] != bit) {
      path.push_back(uint32_t(i));
      ++len;
      switch (from[i]) {
        case 1: i -= 1; break;
        case 2: i += 1; break;
        case 3: i -= size_t(W); break;
        default: i += size_t(W); break;
      }
    }
    return len;
  };
  int joined = 0;  // unions made
  std::vector<int32_t> flips;
  auto unite = [&](int32_t a, int32_t b) {
    const int32_t ra = root(a), rb = root(b);
    if (ra == rb) return false;
    parent[size_t(std::max(ra, rb))] = std::min(ra, rb);
    ++joined;
    return true;
  };
  for (const Cand& c : cands) {
    if (root(c.a) == root(c.b)) continue;
    if (c.region >= 0) {  // every component the region touches
      auto it = std::lower_bound(touch.begin(), touch.end(), std::make_pair(c.region, int32_t(-1)));
      for (auto jt = it + 1; jt != touch.end() && jt->first == c.region; ++jt)
        unite(it->second, jt->second);
      flips.push_back(c.region);
      ConnectBridge br;
      br.from = c.a;
      br.to = c.b;
      br.cost = int64_t(c.cost);
      br.region = c.region;
      r.regionFlips.push_back(br);
      if (joined == K - 1) break;
      continue;
    }
    unite(c.a, c.b);
    ConnectBridge br;
    br.from = c.a;
    br.to = c.b;
    br.cost = int64_t(c.cost);
    br.length = trace(c.p) + trace(c.q);
    r.bridgeLength += br.length;
    r.bridges.push_back(br);
    if (joined == K - 1) break;
  }
  (void)touchStart;

  // (6) Paint the bridges with a square brush.
  const int lo = (opt.bridgeWidth - 1) / 2, hi = opt.bridgeWidth - 1 - lo;
  for (uint32_t p : path) {
    const int x = int(p % uint32_t(W)), y = int(p / uint32_t(W));
    for (int yy = std::max(0, y - lo); yy <= std::min(H - 1, y + hi); ++yy)
      for (int xx = std::max(0, x - lo); xx <= std::min(W - 1, x + hi); ++xx) {
        const size_t i = size_t(yy) * size_t(W) + size_t(xx);
        if (bm.bits[i] != bit) {
          bm.bits[i] = bit;
          r.marks[i] = 2;
          ++r.paintedPixels;
        }
      }
  }
  // The flipped regions, whole.
  if (regions && !flips.empty()) {
    std::vector<uint8_t> flip(size_t(regions->numRegions), 0);
    for (int32_t f : flips) flip[size_t(f)] = 1;
    for (size_t i = 0; i < n; ++i)
      if (flip[size_t(regions->labels[i])] && bm.bits[i] != bit) {
        bm.bits[i] = bit;
        r.marks[i] = 2;
        ++r.paintedPixels;
        ++r.flippedPixels;
      }
  }
  r.pieces = int(label(bm, bit).sizes.size());
  return r;
}

}  // namespace wt
