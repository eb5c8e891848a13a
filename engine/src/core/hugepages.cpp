// hugepages.cpp - see hugepages.h.
#include "wholetone/core/hugepages.h"

#include <cstdint>
#include <cstdlib>

#if defined(__linux__) && !defined(__EMSCRIPTEN__)
#include <sys/mman.h>
#include <unistd.h>
#define WT_HAVE_MADVISE 1
#endif

namespace wt {

namespace {

// MADV_HUGEPAGE on the whole pages inside [p, p + bytes). glibc serves such
// sizes from fresh mmap'd chunks (or, past its dynamic mmap threshold, from
// the heap, where advising only changes how later faults are served), so
// the advice is in place before the first touch. With THP "madvise" (the
// Debian default) it is what turns huge pages on; with "always" it changes
// nothing and with "never" the call is ignored. Failure is harmless.
void advise(void* p, size_t bytes) {
#ifdef WT_HAVE_MADVISE
  if (!p || bytes < kHugePageMinBytes) return;
  static const uintptr_t page = uintptr_t(sysconf(_SC_PAGESIZE));
  const uintptr_t begin = (uintptr_t(p) + page - 1) & ~(page - 1);
  const uintptr_t end = (uintptr_t(p) + bytes) & ~(page - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

}  // namespace

void* mallocHuge(size_t bytes) {
  void* p = std::malloc(bytes);
  advise(p, bytes);
  return p;
}

void* reallocHuge(void* p, size_t bytes) {
  void* q = std::realloc(p, bytes);
  advise(q, bytes);
  return q;
}

}  // namespace wt
