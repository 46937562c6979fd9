// NumPy arrays in and out of the binding.
//
// In: any array-like of real numbers (float64, float32, integers; C-ordered or
// not) shaped (n, 3) is viewed as n csrbf::Vec3 without a copy when it is
// already aligned C-contiguous float64, and converted once otherwise. A wrong
// shape, a non-real dtype or (where the library needs finite values) a NaN or
// infinity raises ValueError naming the argument and the first bad row.
//
// Out: arrays over the library's own vectors, without a copy: either a
// read-only view kept alive by the Python object that owns the vector, or a
// vector moved into a capsule the array owns.
#ifndef CSRBF_PYTHON_ARRAYS_H_
#define CSRBF_PYTHON_ARRAYS_H_

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "csrbf/vec3.h"

namespace csrbf::python {

namespace py = pybind11;

// The (n, 3) float64 layout the library speaks is exactly a Vec3 array.
static_assert(sizeof(Vec3) == 3 * sizeof(double) && alignof(Vec3) == alignof(double));

class Vec3Array {
 public:
  // `what` names the argument in error messages. With `batch`, any shape
  // (..., 3) is accepted (flattened to n points; batch_shape() keeps the
  // leading dimensions); without, exactly (n, 3).
  static Vec3Array From(py::handle obj, const char* what, bool batch = false);

  std::span<const Vec3> points() const { return points_; }
  size_t size() const { return points_.size(); }
  const std::vector<py::ssize_t>& batch_shape() const { return batch_shape_; }

 private:
  py::array_t<double> array_;  // keeps the data alive
  std::span<const Vec3> points_;
  std::vector<py::ssize_t> batch_shape_;
};

// Index of the first point with a NaN or infinite coordinate, or -1. Needs
// no GIL.
std::ptrdiff_t FirstNonFinite(std::span<const Vec3> points);
// ValueError "<what>[i] is not finite ..." for the row FirstNonFinite found.
[[noreturn]] void ThrowNonFinite(const char* what, std::ptrdiff_t row);

// (n, 3) float64 view of `points`, read-only, keeping `owner` alive.
py::array Vec3View(std::span<const Vec3> points, py::handle owner);

// A 1-D read-only view of `values`, keeping `owner` alive.
template <typename T>
py::array ScalarView(std::span<const T> values, py::handle owner) {
  py::array_t<T> a({py::ssize_t(values.size())}, {py::ssize_t(sizeof(T))}, values.data(), owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

// Moves `v` into a capsule owned by the returned array, of element type
// `Scalar` and the given shape (its size must be v's size in Scalars).
template <typename Scalar, typename T>
py::array MoveToArray(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  static_assert(sizeof(T) % sizeof(Scalar) == 0);
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule capsule(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<Scalar>(shape, reinterpret_cast<const Scalar*>(owned->data()), capsule);
}

inline py::array MoveToArray(std::vector<Vec3>&& v) {
  const py::ssize_t n = py::ssize_t(v.size());
  return MoveToArray<double>(std::move(v), {n, 3});
}

inline py::array MoveToArray(std::vector<std::array<uint32_t, 3>>&& v) {
  const py::ssize_t n = py::ssize_t(v.size());
  return MoveToArray<uint32_t>(std::move(v), {n, 3});
}

}  // namespace csrbf::python

#endif  // CSRBF_PYTHON_ARRAYS_H_
