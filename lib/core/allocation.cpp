// The program's operator new: every block of 256 bytes or more starts on a 64-byte boundary (a
// cache line, and one AVX-512 register). glibc's malloc gives 16 bytes, so the networks' buffers
// (std::vector<float> throughout lib/nn) began 16 bytes into a line, and three of every four of
// their 16-float loads and stores touched two lines; the Winograd transforms and the activations
// are bound by those. Aligned, a CAE training epoch runs about 1.07 times as fast (bench/RESULTS.md).
// Alignment changes no value computed, so no bit of any result (tests: the runs' files are the
// same). Smaller blocks keep malloc's alignment and cost. operator delete is free() for both.
// Left out under AddressSanitizer, which replaces operator new itself.
#include <cstdlib>
#include <new>

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)

namespace {
constexpr std::size_t kAlign = 64, kFrom = 256;

void* allocate(std::size_t n) {
  void* p = n < kFrom ? std::malloc(n == 0 ? 1 : n) : std::aligned_alloc(kAlign, (n + kAlign - 1) / kAlign * kAlign);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

#endif
