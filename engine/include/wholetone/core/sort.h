// sort.h - one small stable sort for the whole engine, instead of
// std::sort / std::stable_sort.
//
// Why: libc++'s std::sort and std::stable_sort are each about 3.5 KB of
// wasm per comparator (introsort with its sort3/4/5 networks and
// insertion-sort variants; merge sort with a buffer-less in-place fallback),
// and the engine had eighteen of them: 70 KB of the .wasm, the npm package's
// largest part (issue 18). This one is a bottom-up merge sort, about 0.6 KB
// per comparator.
//
// Results: a stable sort's result is fully determined by the comparator
// (equal elements keep their order), so replacing std::stable_sort changes
// no output. Where it replaces std::sort, the comparator is a total order on
// the elements (or equal elements are identical, or their order cannot
// reach an output): each call site says why.
//
// Complexity: O(n log n) comparisons and moves, O(n) extra memory (one
// buffer of n elements, none for n <= 16). T must be default-constructible
// and movable. Comparator: a strict weak ordering, as for std::stable_sort.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace wt {

namespace detail {

// Stable insertion sort of a[0, n).
template <typename T, typename Less>
void insertionSort(T* a, size_t n, Less& less) {
  for (size_t i = 1; i < n; ++i) {
    if (!less(a[i], a[i - 1])) continue;
    T x = std::move(a[i]);
    size_t j = i;
    do {
      a[j] = std::move(a[j - 1]);
      --j;
    } while (j > 0 && less(x, a[j - 1]));
    a[j] = std::move(x);
  }
}

template <typename T, typename Less>
void mergeSort(T* a, size_t n, Less& less) {
  constexpr size_t kRun = 16;
  for (size_t i = 0; i < n; i += kRun) insertionSort(a + i, n - i < kRun ? n - i : kRun, less);
  if (n <= kRun) return;
  std::vector<T> buffer(n);
  T* src = a;
  T* dst = buffer.data();
  for (size_t width = kRun; width < n; width *= 2) {
    for (size_t lo = 0; lo < n; lo += 2 * width) {
      const size_t mid = lo + width < n ? lo + width : n;
      const size_t hi = mid + width < n ? mid + width : n;
      size_t i = lo, j = mid, k = lo;
      // Ties take the left run first: stable.
      while (i < mid && j < hi) dst[k++] = std::move(less(src[j], src[i]) ? src[j++] : src[i++]);
      while (i < mid) dst[k++] = std::move(src[i++]);
      while (j < hi) dst[k++] = std::move(src[j++]);
    }
    std::swap(src, dst);
  }
  if (src != a)
    for (size_t i = 0; i < n; ++i) a[i] = std::move(src[i]);
}

}  // namespace detail

// Sorts [first, last) (contiguous: a vector's or array's iterators, or
// pointers) by less, stably.
template <typename It, typename Less>
void stableSort(It first, It last, Less less) {
  const size_t n = size_t(last - first);
  if (n < 2) return;
  detail::mergeSort(&*first, n, less);
}

// The same with operator< (one named comparator, so every file sorting the
// same type shares one copy).
struct SortLess {
  template <typename T>
  bool operator()(const T& a, const T& b) const {
    return a < b;
  }
};
template <typename It>
void stableSort(It first, It last) {
  stableSort(first, last, SortLess{});
}

}  // namespace wt
