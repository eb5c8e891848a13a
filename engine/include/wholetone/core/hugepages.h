// hugepages.h - malloc for big buffers, backed by transparent huge pages
// where the system offers them (Linux natively; elsewhere and in wasm the
// plain malloc). A 12 MP photo's pipeline touches about 700 MB of fresh
// buffers (decoded pixels, mean shift's range planes and modes, labels,
// graph scratch); with 4 KB pages that is ~195,000 page faults and as many
// TLB misses in the random-access stages, which cost about 0.9 s of CPU of
// a 6.6 s `wholetone threshold` run on a grainy 4000x3000 JPEG (~9,500
// faults with huge pages; measured on a 2-core VM, issue 15). Results never
// depend on it: only where the bytes live.
#pragma once

#include <cstddef>

namespace wt {

// Buffers of at least this many bytes are advised huge pages: every 2 MB
// aligned stretch inside them can be one page.
constexpr size_t kHugePageMinBytes = size_t(4) << 20;

// malloc(bytes) (nullptr when it fails), advised MADV_HUGEPAGE when
// bytes >= kHugePageMinBytes, before any of it is touched.
void* mallocHuge(size_t bytes);
// realloc(p, bytes), advised the same way.
void* reallocHuge(void* p, size_t bytes);

}  // namespace wt
