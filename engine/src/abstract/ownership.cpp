// ownership.cpp - GI 2020 section 3.3: ownership, flattening and modal
// colours. See abstract/ownership.h.
#include "wholetone/abstract/ownership.h"

#include <algorithm>
#include <limits>
#include <string>

namespace wt {

// ============================================================================
// 3.3 Ownership and flattening
// ============================================================================

Ownership::Ownership(int width, int height)
    : owner_(size_t(std::max(width, 0)) * size_t(std::max(height, 0)), -1),
      ownerSize_(owner_.size(), std::numeric_limits<int64_t>::max()),
      sizeCount_(owner_.size() + 2, 0),
      largest_(int64_t(owner_.size()) + 1) {
  sizeCount_[owner_.size() + 1] = int32_t(owner_.size());  // every pixel unowned
  if (owner_.empty()) largest_ = 0;
}

void Ownership::onRegion(int id, const int32_t* m, size_t n, bool capped) {
  const int64_t sz = int64_t(n) + (capped ? 1 : 0);
  const int64_t top = int64_t(owner_.size()) + 1;  // histogram bin of "unowned"
  const size_t bin = size_t(std::min(sz, top));
  // Once every pixel has an owner of size <= largest_, a region at least that
  // large takes none (strictly smaller wins): skip its members. This is every
  // region the growth stopped early as hidden (growRegions), most of them.
  if (largest_ < top && sz >= largest_) return;
  for (size_t i = 0; i < n; ++i) {
    const size_t p = size_t(m[i]);
    // Strictly smaller wins: on equal sizes the lower id (seen first) stays.
    if (sz < ownerSize_[p]) {
      sizeCount_[size_t(std::min(ownerSize_[p], top))]--;
      sizeCount_[bin]++;
      ownerSize_[p] = sz;
      owner_[p] = id;
    }
  }
  while (largest_ > 0 && sizeCount_[size_t(largest_)] == 0) --largest_;
}

std::vector<int32_t> assignOwnership(const RegionCollector& regions, int width, int height) {
  Ownership own(width, height);
  for (int r = 0; r < regions.numRegions(); ++r)
    own.onRegion(r, regions.begin(r), size_t(regions.size(r)), regions.capped[size_t(r)] != 0);
  return own.owner();
}

void Ownership::release(std::vector<int32_t>& owner, std::vector<int64_t>& ownerSize) {
  owner = std::move(owner_);
  ownerSize = std::move(ownerSize_);
  *this = Ownership(0, 0);
}

Status Ownership::merge(const std::vector<int32_t>& owner, const std::vector<int64_t>& ownerSize) {
  const size_t N = owner_.size();
  if (owner.size() != N || ownerSize.size() != N)
    return invalidArgument("lane ownership map has " + std::to_string(owner.size()) +
                           " pixels, expected " + std::to_string(N));
  for (size_t p = 0; p < N; ++p)
    if (owner[p] >= 0 && ownerSize[p] < 1)
      return invalidArgument("lane ownership map has a region size below 1");
  const int64_t top = int64_t(N) + 1;
  for (size_t p = 0; p < N; ++p) {
    const int32_t id = owner[p];
    if (id < 0) continue;
    const int64_t sz = ownerSize[p];
    if (sz < ownerSize_[p] || (sz == ownerSize_[p] && id < owner_[p])) {
      sizeCount_[size_t(std::min(ownerSize_[p], top))]--;
      sizeCount_[size_t(std::min(sz, top))]++;
      ownerSize_[p] = sz;
      owner_[p] = id;
    }
  }
  while (largest_ > 0 && sizeCount_[size_t(largest_)] == 0) --largest_;
  return Status::ok();
}

FlatRegions flattenRegions(const std::vector<int32_t>& owner, int width, int height) {
  FlatRegions out;
  const size_t N = size_t(width) * size_t(height);
  out.labels.width = width;
  out.labels.height = height;
  out.labels.labels.assign(N, -1);
  if (owner.size() != N || N == 0) return out;
  int32_t* lab = out.labels.labels.data();
  std::vector<int32_t> stack;
  int32_t next = 0;
  for (size_t s = 0; s < N; ++s) {
    if (lab[s] >= 0) continue;
    const int32_t id = next++;
    const int32_t o = owner[s];
    out.sourceRegion.push_back(o);
    lab[s] = id;
    stack.assign(1, int32_t(s));
    while (!stack.empty()) {
      int32_t q = stack.back();
      stack.pop_back();
      int qx = q % width, qy = q / width;
      if (qx > 0 && lab[q - 1] < 0 && owner[size_t(q - 1)] == o) {
        lab[q - 1] = id;
        stack.push_back(q - 1);
      }
      if (qx + 1 < width && lab[q + 1] < 0 && owner[size_t(q + 1)] == o) {
        lab[q + 1] = id;
        stack.push_back(q + 1);
      }
      if (qy > 0 && lab[q - width] < 0 && owner[size_t(q - width)] == o) {
        lab[q - width] = id;
        stack.push_back(q - width);
      }
      if (qy + 1 < height && lab[q + width] < 0 && owner[size_t(q + width)] == o) {
        lab[q + width] = id;
        stack.push_back(q + width);
      }
    }
  }
  out.labels.numRegions = next;
  return out;
}

// ============================================================================
// 3.3 Rendering: modal colours
// ============================================================================

namespace {
constexpr int kModeBins = 4096;  // 4 bits per channel
}  // namespace

ModalColour::ModalColour() : count_(kModeBins, 0), sum_(size_t(kModeBins) * 3, 0) {
  used_.reserve(kModeBins);
}

Rgb8 ModalColour::of(const ImageRGBA8& photo, const int32_t* begin, const int32_t* end) {
  const uint8_t* P = photo.pixels.data();
  int32_t bestCount = 0, bestBin = 0;
  for (const int32_t* q = begin; q != end; ++q) {
    Rgb8 c = overWhite(P + 4 * size_t(*q));
    int bin = ((c.r >> 4) << 8) | ((c.g >> 4) << 4) | (c.b >> 4);
    if (count_[size_t(bin)] == 0) used_.push_back(bin);
    int32_t cnt = ++count_[size_t(bin)];
    sum_[size_t(bin) * 3] += c.r;
    sum_[size_t(bin) * 3 + 1] += c.g;
    sum_[size_t(bin) * 3 + 2] += c.b;
    if (cnt > bestCount) {  // strict: the first bin to reach the top count wins
      bestCount = cnt;
      bestBin = bin;
    }
  }
  Rgb8 out;
  if (bestCount > 0) {
    auto avg = [&](int ch) {
      return uint8_t((sum_[size_t(bestBin) * 3 + ch] + bestCount / 2) / bestCount);
    };
    out = {avg(0), avg(1), avg(2)};
  }
  for (int32_t b : used_) {
    count_[size_t(b)] = 0;
    sum_[size_t(b) * 3] = sum_[size_t(b) * 3 + 1] = sum_[size_t(b) * 3 + 2] = 0;
  }
  used_.clear();
  return out;
}

std::vector<Rgb8> modalColours(const ImageRGBA8& photo, const std::vector<int32_t>& labels,
                               int numLabels) {
  std::vector<Rgb8> out(size_t(std::max(numLabels, 0)));
  const size_t N = photo.size();
  if (numLabels <= 0 || labels.size() != N) return out;
  // Group pixels by label (counting sort keeps raster order within a label).
  std::vector<int64_t> start(size_t(numLabels) + 1, 0);
  for (size_t i = 0; i < N; ++i)
    if (labels[i] >= 0 && labels[i] < numLabels) start[size_t(labels[i]) + 1]++;
  for (int l = 0; l < numLabels; ++l) start[size_t(l) + 1] += start[size_t(l)];
  std::vector<int32_t> order(static_cast<size_t>(start[size_t(numLabels)]));
  {
    std::vector<int64_t> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < N; ++i)
      if (labels[i] >= 0 && labels[i] < numLabels)
        order[size_t(fill[size_t(labels[i])]++)] = int32_t(i);
  }
  ModalColour modal;
  for (int l = 0; l < numLabels; ++l)
    out[size_t(l)] =
        modal.of(photo, order.data() + start[size_t(l)], order.data() + start[size_t(l) + 1]);
  return out;
}

std::vector<Rgb8> meanColours(const ImageRGBA8& photo, const std::vector<int32_t>& labels,
                              int numLabels) {
  std::vector<Rgb8> out(size_t(std::max(numLabels, 0)));
  const size_t N = photo.size();
  if (numLabels <= 0 || labels.size() != N) return out;
  std::vector<int64_t> acc(size_t(numLabels) * 4, 0);
  for (size_t i = 0; i < N; ++i) {
    int32_t l = labels[i];
    if (l < 0 || l >= numLabels) continue;
    Rgb8 c = overWhite(&photo.pixels[4 * i]);
    acc[size_t(l) * 4] += c.r;
    acc[size_t(l) * 4 + 1] += c.g;
    acc[size_t(l) * 4 + 2] += c.b;
    acc[size_t(l) * 4 + 3] += 1;
  }
  for (int l = 0; l < numLabels; ++l) {
    int64_t n = acc[size_t(l) * 4 + 3];
    if (n == 0) continue;
    auto avg = [&](int ch) { return uint8_t((acc[size_t(l) * 4 + ch] + n / 2) / n); };
    out[size_t(l)] = {avg(0), avg(1), avg(2)};
  }
  return out;
}

ImageRGBA8 paintLabels(const LabelImage& labels, const std::vector<Rgb8>& colours) {
  ImageRGBA8 img;
  img.width = labels.width;
  img.height = labels.height;
  img.pixels.assign(labels.size() * 4, 255);
  for (size_t i = 0; i < labels.size(); ++i) {
    int32_t l = labels.labels[i];
    if (l < 0 || size_t(l) >= colours.size()) continue;
    img.pixels[4 * i] = colours[size_t(l)].r;
    img.pixels[4 * i + 1] = colours[size_t(l)].g;
    img.pixels[4 * i + 2] = colours[size_t(l)].b;
  }
  return img;
}

ImageRGBA8 renderModal(const ImageRGBA8& photo, const FlatRegions& flat) {
  return paintLabels(flat.labels, modalColours(photo, flat.labels.labels, flat.labels.numRegions));
}

}  // namespace wt
