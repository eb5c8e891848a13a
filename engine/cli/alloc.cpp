// alloc.cpp - the CLI's global operator new: malloc, with big buffers
// advised transparent huge pages (hugepages.h), and freed memory kept for
// reuse (below). Every std::vector of the
// engine allocates through it, so a full-resolution run's planes, labels
// and graph scratch fault in 2 MB pages instead of 4 KB ones (issue 15:
// about a tenth of the CPU time of a 12 MP `threshold`). Only the native
// CLI replaces operator new; the library, its tests and the wasm builds keep
// the standard one. The other forms of new (arrays, nothrow) call this one
// in libstdc++; delete is replaced with its sized form (GCC asks for both);
// the aligned forms keep their own (aligned_alloc and free).
#include <climits>
#include <cstdlib>
#include <new>

#include "wholetone/core/hugepages.h"

#if defined(__GLIBC__)
#include <malloc.h>

namespace {
// Freed big buffers are kept for reuse rather than returned to the system:
// glibc serves blocks above 32 MB from fresh mmaps and unmaps them on free,
// so every stage's buffers (the decoder's, mean shift's planes, modes and
// adjacency, the graph's, the renderer's) came as new pages that the kernel
// zeroes first, on this VM the biggest single cost after the mean-shift
// filter. From the heap (no mmap, no trimming: the CLI runs one job and
// exits) a 12 MP run takes 162 huge-page faults instead of 317 and ~0.3 s
// less CPU; the peak RSS grows by about 2 % (352 vs 344 MB).
const bool kHeapReuse = [] {
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, INT_MAX);
  return true;
}();
}  // namespace
#endif

void* operator new(std::size_t bytes) {
  if (bytes == 0) bytes = 1;
  for (;;) {
    if (void* p = wt::mallocHuge(bytes)) return p;
    std::new_handler h = std::get_new_handler();
    if (!h) throw std::bad_alloc();
    h();
  }
}

void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
