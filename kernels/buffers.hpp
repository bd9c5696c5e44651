// vdem — buffers refilled at every list build.
// A Verlet list's size wanders by a few per cent from one build to the next. A buffer resized to
// exactly each new size is reallocated whenever the list grows, and a fresh allocation costs a
// page fault per 4 KiB page on first touch: on the VM measured (docs/performance.md) about 10 us
// per page, 1.2-1.5 ms for one 480 KB history array, which made a list rebuild cost 2.7 ms.
// resize_reusing keeps the memory: it grows the capacity with headroom, never shrinks it.
#pragma once

#include <cstddef>
#include <vector>

namespace vdem {

// v.resize(n), reserving n + n/4 first when the capacity is short (new elements are
// value-initialised, existing ones kept, as by resize).
template <class T, class A>
void resize_reusing(std::vector<T, A>& v, std::size_t n) {
  if (v.capacity() < n) v.reserve(n + n / 4 + 64);
  v.resize(n);
}

}  // namespace vdem
