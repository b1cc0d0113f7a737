// Room on the heap for a still's textures, in transparent huge pages (docs/benchmarks.md,
// "Where a still's start-up goes").
#pragma once

#include <cstddef>

namespace hedcut::still {

// A software renderer (Mesa's llvmpipe) keeps every texture in ordinary memory and fills
// each with zeros when it is made: a still's textures cost one page fault per page on
// their first touch, a noticeable share of a still's run on a virtual machine, where each
// fault leaves the guest (docs/benchmarks.md). Held while a still is
// drawn, a HeapRoom grows the heap once by `bytes` and asks the kernel for huge pages
// there (madvise MADV_HUGEPAGE, honoured in the kernel's default "madvise" mode), and has
// allocations up to glibc's largest mmap threshold (32 MB) come from it instead of from
// mmap of their own, so that the textures fault in 2 MB at a time. Going, it lets the
// heap be trimmed again and gives the free room back, so that freeing the pipeline
// lowers the peak memory as before. A hint only: where the C library is not glibc, under
// a sanitizer's allocator, or where the kernel has no huge pages, it does nothing and
// nothing changes but the speed.
class HeapRoom {
 public:
  explicit HeapRoom(std::size_t bytes);
  ~HeapRoom();
  HeapRoom(const HeapRoom&) = delete;
  HeapRoom& operator=(const HeapRoom&) = delete;
  // Gives the free room back now (the destructor's work): called once the pipeline
  // whose textures it held is freed, it returns their pages to the system.
  void release();

 private:
  bool active_ = false;
};

}  // namespace hedcut::still
