#include "still/heap_room.h"

#include <climits>
#include <cstdint>
#include <cstdlib>

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define HEDCUT_FOREIGN_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define HEDCUT_FOREIGN_ALLOCATOR 1
#endif
#endif

namespace hedcut::still {

#if defined(__GLIBC__) && !defined(HEDCUT_FOREIGN_ALLOCATOR)
namespace {
constexpr std::size_t kHuge = std::size_t(2) << 20;
// glibc's own defaults, which the release puts back (mallopt turns its dynamic
// thresholds off for good, so the trim threshold is set, not restored).
constexpr int kDefaultTrim = 128 * 1024;
constexpr int kDefaultTopPad = 128 * 1024;
// Up to a still of about 9 megapixels. Past it the textures freed while the still runs,
// which the room keeps, raise the peak memory by more than a few megabytes (at 16
// megapixels by about 15 MB), and the faults it saves are a smaller share of the passes.
constexpr std::size_t kMaxRoom = std::size_t(1) << 30;
}  // namespace

HeapRoom::HeapRoom(std::size_t bytes) {
  if (bytes < 4 * kHuge || bytes > kMaxRoom) return;
  // Allocations up to 32 MB from the heap; the room kept while the still runs.
  if (mallopt(M_MMAP_THRESHOLD, 32 << 20) != 1 || mallopt(M_TRIM_THRESHOLD, INT_MAX) != 1) return;
  active_ = true;
  // A block larger than a fresh heap's free top grows the heap by itself and the pad.
  mallopt(M_TOP_PAD, static_cast<int>(bytes));
  void* probe = std::malloc(4 * kHuge);
  mallopt(M_TOP_PAD, kDefaultTopPad);
  if (!probe) return;
  char* const top = static_cast<char*>(sbrk(0));
  const auto at = reinterpret_cast<std::uintptr_t>(probe);
  char* const lo = reinterpret_cast<char*>((at + kHuge - 1) & ~(kHuge - 1));
  // Only when the block came from the heap's top (not from mmap, nor from a heap another
  // allocator moved), so that the advice covers the heap and nothing else.
  if (lo < top && static_cast<std::size_t>(top - lo) <= bytes + 8 * kHuge) madvise(lo, top - lo, MADV_HUGEPAGE);
  std::free(probe);
}

void HeapRoom::release() {
  if (!active_) return;
  active_ = false;
  mallopt(M_TRIM_THRESHOLD, kDefaultTrim);
  malloc_trim(0);
}
#else
HeapRoom::HeapRoom(std::size_t) {}
void HeapRoom::release() {}
#endif

HeapRoom::~HeapRoom() { release(); }

}  // namespace hedcut::still
