// slic.cpp - SLIC and SLICO superpixels: R. Achanta, A. Shaji,
// K. Smith, A. Lucchi, P. Fua, S. Susstrunk, "SLIC Superpixels Compared to
// State-of-the-Art Superpixel Methods", IEEE TPAMI 34(11), 2012.
//
// Section 3 (Algorithm 1): CIELAB + xy k-means with a local 2S x 2S search.
//   D^2 = d_c^2 + (d_s / S)^2 m^2          (SLIC, eq. 3; m = slic-compactness)
//   D^2 = d_c^2 / m_c^2 + d_s^2 / S^2       (SLICO, section 4.4: m_c is the
//        largest colour distance seen in the cluster in the previous
//        iteration, starting from m^2; no compactness to choose)
// Seeds on a regular grid of step S (= slic-region-size), each moved to the
// lowest-gradient position of its 3x3 neighbourhood (section 3.1); then
// slic-iterations assignment/update rounds; then connectivity enforcement
// (section 3.2): disjoint fragments smaller than S^2/4 pixels join the
// largest adjacent region (the paper's rule; slic-merge = similar: the
// adjacent region of closest mean colour, which follows edges better).
//
// Cost: O(iterations * W*H) (each pixel is compared with the centres whose
// window covers it, about 4); memory 4 floats + 3 ints per pixel.
// A region size at least as large as the image gives a single region.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <vector>

#include "methods.h"
#include "wholetone/core/color.h"

namespace wt::detail {

namespace {

struct Centre {
  float L, a, b, x, y;
};

// Section 3.2: "we enforce connectivity ... by relabeling disjoint segments
// with the labels of the largest neighboring cluster". The 4-connected
// pieces of the k-means labels are found first; every piece smaller than
// minSize (in raster order of its first pixel) then joins the largest piece
// it touches (ties: the earlier one), or with `similar` the touching piece
// of closest mean CIELAB colour. Passes repeat until no small piece has a
// neighbour left to join. Pieces are merged with union-find, so a merged
// region stays 4-connected. Output ids are piece roots.
void enforceConnectivity(const std::vector<int32_t>& in, int W, int H, int minSize, bool similar,
                         const float* L, const float* A, const float* B, std::vector<int32_t>& out,
                         std::vector<int32_t>& order) {
  const size_t n = in.size();
  out.assign(n, -1);           // piece id per pixel
  order.resize(n);             // pixels grouped by piece, in flood-fill order
  std::vector<int32_t> start;  // piece p owns order[start[p] .. start[p+1])
  int32_t pieces = 0;
  size_t tail = 0;
  for (size_t s = 0; s < n; ++s) {
    if (out[s] >= 0) continue;
    const int32_t orig = in[s];
    start.push_back(int32_t(tail));
    order[tail++] = int32_t(s);
    out[s] = pieces;
    for (size_t head = size_t(start.back()); head < tail; ++head) {
      const int32_t p = order[head];
      const int x = p % W, y = p / W;
      const int32_t nb[4] = {p - 1, p + 1, p - W, p + W};
      const bool ok[4] = {x > 0, x + 1 < W, y > 0, y + 1 < H};
      for (int k = 0; k < 4; ++k) {
        if (!ok[k]) continue;
        const size_t q = size_t(nb[k]);
        if (out[q] < 0 && in[q] == orig) {
          out[q] = pieces;
          order[tail++] = nb[k];
        }
      }
    }
    ++pieces;
  }
  start.push_back(int32_t(tail));
  std::vector<int32_t> parent(static_cast<size_t>(pieces)), size(static_cast<size_t>(pieces));
  for (int32_t p = 0; p < pieces; ++p) {
    parent[size_t(p)] = p;
    size[size_t(p)] = start[size_t(p) + 1] - start[size_t(p)];
  }
  auto find = [&](int32_t i) {
    while (parent[size_t(i)] != i) {
      parent[size_t(i)] = parent[size_t(parent[size_t(i)])];
      i = parent[size_t(i)];
    }
    return i;
  };
  // Mean colour sums per piece (for `similar`).
  std::vector<double> sum(static_cast<size_t>(pieces) * 3, 0.0);
  for (int32_t p = 0; p < pieces; ++p)
    for (int32_t i = start[size_t(p)]; i < start[size_t(p) + 1]; ++i) {
      const size_t z = size_t(order[size_t(i)]);
      sum[3 * size_t(p)] += L[z];
      sum[3 * size_t(p) + 1] += A[z];
      sum[3 * size_t(p) + 2] += B[z];
    }
  for (int pass = 0; pass < 8; ++pass) {
    bool changed = false;
    for (int32_t p = 0; p < pieces; ++p) {
      const int32_t rp = find(p);
      if (size[size_t(rp)] >= minSize) continue;
      int32_t best = -1;
      double bestScore = 0;
      const double cnt = size[size_t(rp)];
      const double mL = sum[3 * size_t(rp)] / cnt, ma = sum[3 * size_t(rp) + 1] / cnt,
                   mb = sum[3 * size_t(rp) + 2] / cnt;
      for (int32_t i = start[size_t(p)]; i < start[size_t(p) + 1]; ++i) {
        const int32_t q0 = order[size_t(i)];
        const int x = q0 % W, y = q0 / W;
        const int32_t nb[4] = {q0 - 1, q0 + 1, q0 - W, q0 + W};
        const bool ok[4] = {x > 0, x + 1 < W, y > 0, y + 1 < H};
        for (int k = 0; k < 4; ++k) {
          if (!ok[k]) continue;
          const int32_t r = find(out[size_t(nb[k])]);
          if (r == rp) continue;
          double score;
          if (!similar) {
            score = size[size_t(r)];
          } else {
            const double c2 = size[size_t(r)];
            const double dl = sum[3 * size_t(r)] / c2 - mL, da = sum[3 * size_t(r) + 1] / c2 - ma,
                         db = sum[3 * size_t(r) + 2] / c2 - mb;
            score = -(dl * dl + da * da + db * db);
          }
          if (best < 0 || score > bestScore || (score == bestScore && r < best)) {
            best = r;
            bestScore = score;
          }
        }
      }
      if (best < 0) continue;  // no other piece touches this one (yet)
      parent[size_t(rp)] = best;
      size[size_t(best)] += size[size_t(rp)];
      for (int c = 0; c < 3; ++c)
        sum[3 * size_t(best) + size_t(c)] += sum[3 * size_t(rp) + size_t(c)];
      changed = true;
    }
    if (!changed) break;
  }
  for (size_t i = 0; i < n; ++i) out[i] = find(out[i]);
}

}  // namespace

Result<LabelImage> segmentSlic(const ImageRGBA8& photo, const ParamSet& params, bool slico) {
  const int S = params.getInt("slic-region-size");
  const float m = float(params.get("slic-compactness"));
  const int iterations = params.getInt("slic-iterations");
  const bool similar = params.getChoice("slic-merge") == "similar";
  const int W = photo.width, H = photo.height;
  const size_t n = photo.size();
  if (n >= (size_t(1) << 31)) return tooLarge("slic: image too large");

  // CIELAB planes (alpha composited over white).
  std::vector<float> L, A, B;
  labPlanes(photo, L, A, B);

  // Section 3.1: K = nx * ny seeds on a grid of step about S, centred.
  const int nx = std::max(1, int(double(W) / S + 0.5));
  const int ny = std::max(1, int(double(H) / S + 0.5));
  const double stepX = double(W) / nx, stepY = double(H) / ny;
  const int K = nx * ny;
  std::vector<Centre> c(static_cast<size_t>(K));
  auto gradient = [&](int x, int y) {  // |I(x+1,y)-I(x-1,y)|^2 + |I(x,y+1)-I(x,y-1)|^2
    const size_t i = size_t(y) * size_t(W) + size_t(x);
    const size_t r = i + 1, l = i - 1, d = i + size_t(W), u = i - size_t(W);
    const float gx = (L[r] - L[l]) * (L[r] - L[l]) + (A[r] - A[l]) * (A[r] - A[l]) +
                     (B[r] - B[l]) * (B[r] - B[l]);
    const float gy = (L[d] - L[u]) * (L[d] - L[u]) + (A[d] - A[u]) * (A[d] - A[u]) +
                     (B[d] - B[u]) * (B[d] - B[u]);
    return gx + gy;
  };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      int x = std::min(W - 1, int((i + 0.5) * stepX));
      int y = std::min(H - 1, int((j + 0.5) * stepY));
      // Move to the lowest gradient position in the 3x3 neighbourhood (only
      // where the gradient is defined, i.e. not on the image border).
      if (W >= 3 && H >= 3) {
        int bx = std::min(std::max(x, 1), W - 2), by = std::min(std::max(y, 1), H - 2);
        float best = gradient(bx, by);
        const int cx = bx, cy = by;
        for (int yy = cy - 1; yy <= cy + 1; ++yy)
          for (int xx = cx - 1; xx <= cx + 1; ++xx) {
            if (xx < 1 || yy < 1 || xx > W - 2 || yy > H - 2) continue;
            const float g = gradient(xx, yy);
            if (g < best) {
              best = g;
              bx = xx;
              by = yy;
            }
          }
        x = bx;
        y = by;
      }
      const size_t p = size_t(y) * size_t(W) + size_t(x);
      c[size_t(j * nx + i)] = {L[p], A[p], B[p], float(x), float(y)};
    }
  }

  // Search window: S on each side (2S x 2S, section 3.1). Grid cells are at
  // most 1.5 S wide, so every pixel starts inside its cell centre's window;
  // a pixel that no window covers in a later round keeps its previous label.
  const int offset = S;
  const float invS2 = 1.0f / (float(S) * float(S));
  const float spatialWeight = m * m * invS2;  // (m/S)^2, SLIC eq. 3
  std::vector<float> dist(n);
  std::vector<int32_t> label(n, -1);
  std::vector<float> maxColour(size_t(K), m * m);  // SLICO's m_c^2 per cluster
  std::vector<double> sum(size_t(K) * 6);
  std::vector<float> xTerm(size_t(2 * offset + 1));  // spatial term of one window row

  for (int it = 0; it < iterations; ++it) {
    // Assignment step: each centre claims the pixels of its window that are
    // closer to it than to any centre seen so far.
    std::fill(dist.begin(), dist.end(), FLT_MAX);
    for (int k = 0; k < K; ++k) {
      const Centre ck = c[size_t(k)];
      const int x0 = std::max(0, int(ck.x) - offset), x1 = std::min(W, int(ck.x) + offset + 1);
      const int y0 = std::max(0, int(ck.y) - offset), y1 = std::min(H, int(ck.y) + offset + 1);
      const float colourW = slico ? 1.0f / maxColour[size_t(k)] : 1.0f;
      const float spaceW = slico ? invS2 : spatialWeight;
      for (int x = x0; x < x1; ++x) {
        const float ddx = float(x) - ck.x;
        xTerm[size_t(x - x0)] = ddx * ddx * spaceW;
      }
      for (int y = y0; y < y1; ++y) {
        const float ddy = float(y) - ck.y;
        const float rowTerm = ddy * ddy * spaceW;
        const size_t row = size_t(y) * size_t(W) + size_t(x0);
        const float* __restrict pl = L.data() + row;
        const float* __restrict pa = A.data() + row;
        const float* __restrict pb = B.data() + row;
        const float* __restrict px = xTerm.data();
        float* __restrict pd = dist.data() + row;
        int32_t* __restrict plab = label.data() + row;
        const int len = x1 - x0;
        // Branch-free so the compiler can vectorise it.
        for (int x = 0; x < len; ++x) {
          const float dl = pl[x] - ck.L, da = pa[x] - ck.a, db = pb[x] - ck.b;
          const float D = (dl * dl + da * da + db * db) * colourW + (px[x] + rowTerm);
          const float old = pd[x];
          const int32_t mask = -int32_t(D < old);
          pd[x] = D < old ? D : old;
          plab[x] = (k & mask) | (plab[x] & ~mask);
        }
      }
    }
    // SLICO: m_c^2 of each cluster is its largest colour distance this round.
    if (slico) {
      std::fill(maxColour.begin(), maxColour.end(), 1e-6f);
      for (size_t i = 0; i < n; ++i) {
        const int32_t k = label[i];
        if (k < 0) continue;
        const Centre& ck = c[size_t(k)];
        const float dl = L[i] - ck.L, da = A[i] - ck.a, db = B[i] - ck.b;
        const float dc = dl * dl + da * da + db * db;
        if (dc > maxColour[size_t(k)]) maxColour[size_t(k)] = dc;
      }
    }
    // Update step: centres move to the mean (Lab, x, y) of their pixels.
    std::fill(sum.begin(), sum.end(), 0.0);
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        const size_t i = size_t(y) * size_t(W) + size_t(x);
        const int32_t k = label[i];
        if (k < 0) continue;
        double* s = sum.data() + size_t(k) * 6;
        s[0] += L[i];
        s[1] += A[i];
        s[2] += B[i];
        s[3] += x;
        s[4] += y;
        s[5] += 1;
      }
    }
    for (int k = 0; k < K; ++k) {
      const double* s = sum.data() + size_t(k) * 6;
      if (s[5] <= 0) continue;  // empty cluster keeps its place
      const double inv = 1.0 / s[5];
      c[size_t(k)] = {float(s[0] * inv), float(s[1] * inv), float(s[2] * inv), float(s[3] * inv),
                      float(s[4] * inv)};
    }
  }

  // Section 3.2: enforce connectivity (uncovered pixels, label -1, are
  // treated as a label of their own and merged the same way).
  std::vector<int32_t> stack;
  LabelImage out;
  out.width = W;
  out.height = H;
  const int minSize = std::max(1, (S * S) / 4);
  enforceConnectivity(label, W, H, minSize, similar, L.data(), A.data(), B.data(), out.labels,
                      stack);
  return out;
}

}  // namespace wt::detail
