#pragma once
/// @file
/// The process-wide setting of glibc's allocator that the reverse-mode gradient wants, for a
/// program's main to choose: no library of the tree calls it (the allocator is the
/// program's, not a library's, to tune).

#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace auvform {
namespace adversary {

/// Serves allocations of up to 512 MB from the heap instead of fresh mmap'd pages, and keeps
/// up to 1 GB of freed heap instead of returning it. ADOL-C allocates a tape's buffers
/// afresh for every block of a reverse-mode gradient (reverse.cpp); served by mmap,
/// every allocation faults its pages in again. Measured with bench/adversary_bench:
/// BM_ReverseGradient/20 1.85 s with this setting, 2.82 s without (the 820-variable problem
/// 6.0 s and 9.2 s). No effect on any result. A no-op outside glibc.
inline void KeepLargeBuffersInHeap() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 512 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
#endif
}

}  // namespace adversary
}  // namespace auvform
