// alloc.cpp - the CLI's global operator new: malloc, with big buffers
// advised transparent huge pages (hugepages.h). Every std::vector of the
// engine allocates through it, so a full-resolution run's planes, labels
// and graph scratch fault in 2 MB pages instead of 4 KB ones (issue 15:
// about a tenth of the CPU time of a 12 MP `threshold`). Only the native
// CLI replaces operator new; the library, its tests and the wasm builds keep
// the standard one. The other forms of new (arrays, nothrow) call this one
// in libstdc++; delete is replaced with its sized form (GCC asks for both);
// the aligned forms keep their own (aligned_alloc and free).
#include <cstdlib>
#include <new>

#include "wholetone/core/hugepages.h"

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
