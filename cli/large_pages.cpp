// The command's memory for large blocks in huge pages. Every allocation of 2 MiB or more
// (an image's pixels, a frame's colour and depth, ꟻLIP's error map) is aligned to 2 MiB and
// offered to Linux's transparent huge pages (madvise mode, the default on many systems), so
// that it is faulted in 2 MiB at a time rather than 4 KiB: decoding two 1560 x 596 frames
// for a comparison took 10,000 page faults, a third of the comparison's time on a virtual
// machine where each costs microseconds. Smaller blocks are malloc's as before; every block
// is given back with free, which takes either.
//
// This replaces the global operator new and delete (the replaceable forms, as the C++
// standard allows a program to) for the kaiten command only: the libraries below cli/ and
// the test programs keep the standard ones. The aligned forms are left to the standard
// library.
#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>

namespace {

constexpr std::size_t kHuge = std::size_t(2) << 20;

void* allocate(std::size_t n) noexcept {
  if (n < kHuge) return std::malloc(n == 0 ? 1 : n);
  if (n > SIZE_MAX - kHuge) return nullptr;
  const std::size_t bytes = (n + kHuge - 1) / kHuge * kHuge;
  void* p = std::aligned_alloc(kHuge, bytes);
#ifdef MADV_HUGEPAGE
  if (p) ::madvise(p, bytes, MADV_HUGEPAGE);
#endif
  return p;
}

// As the standard's operator new: the new-handler asked until it frees enough, or throws.
void* allocate_or_throw(std::size_t n) {
  for (;;) {
    if (void* p = allocate(n)) return p;
    std::new_handler handler = std::get_new_handler();
    if (!handler) throw std::bad_alloc();
    handler();
  }
}

}  // namespace

void* operator new(std::size_t n) { return allocate_or_throw(n); }
void* operator new[](std::size_t n) { return allocate_or_throw(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return allocate_or_throw(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& tag) noexcept { return operator new(n, tag); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
