// vdem — four doubles as one vector value, for loops that move whole 32-byte records (the pair
// kernel's copy of packed kinematics). GCC and Clang vector extensions, on targets with AVX
// (one register per value; without it GCC warns that the ABI of such values changes). Elsewhere
// VDEM_HAVE_DOUBLE4 is 0 and those loops take their scalar paths, which give the same bits (each
// lane is the same IEEE operation as the scalar one).
#pragma once

#if defined(__GNUC__) && defined(__AVX__)  // GCC, and Clang, which defines __GNUC__ too
#define VDEM_HAVE_DOUBLE4 1

namespace vdem::simd4 {

typedef double Double4 __attribute__((vector_size(32)));
typedef long long Bits4 __attribute__((vector_size(32)));

// Unaligned-safe 32-byte load and store (one vector move when the address is aligned).
[[nodiscard]] inline Double4 load(const void* p) noexcept {
  Double4 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
inline void store(void* p, Double4 v) noexcept {
  __builtin_memcpy(p, &v, sizeof v);
}

// Lanes a, b, c, d of the eight lanes of (x, y): 0-3 are x's, 4-7 are y's.
template <int a, int b, int c, int d>
[[nodiscard]] inline Double4 shuffle(Double4 x, Double4 y) noexcept {
#if defined(__clang__)
  return __builtin_shufflevector(x, y, a, b, c, d);
#else
  return __builtin_shuffle(x, y, Bits4{a, b, c, d});
#endif
}

}  // namespace vdem::simd4

#else
#define VDEM_HAVE_DOUBLE4 0
#endif
