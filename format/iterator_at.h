// Internal: the iterator at an unsigned index of a vector.
//
// Indices are size_t or uint32_t, iterator offsets are signed (ptrdiff_t,
// 32 bits on i386). A std::vector never holds more than PTRDIFF_MAX
// elements, so any index up to its size converts without a change of sign:
// this is the one place that says so.
#ifndef CSRBF_FORMAT_ITERATOR_AT_H_
#define CSRBF_FORMAT_ITERATOR_AT_H_

#include <concepts>
#include <vector>

namespace csrbf {

// v.begin() + i, for i <= v.size().
template <typename T, std::unsigned_integral I>
auto IteratorAt(std::vector<T>& v, I i) {
  return v.begin() + static_cast<typename std::vector<T>::difference_type>(i);
}

}  // namespace csrbf

#endif  // CSRBF_FORMAT_ITERATOR_AT_H_
