#include "python/src/arrays.h"

#include <cmath>
#include <string>

namespace csrbf::python {

namespace {

std::string ShapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (i) s += ", ";
    s += std::to_string(a.shape(i));
  }
  return s + (a.ndim() == 1 ? ",)" : ")");
}

}  // namespace

Vec3Array Vec3Array::From(py::handle obj, const char* what, bool batch) {
  py::module_ np = py::module_::import("numpy");
  py::array a = np.attr("asarray")(obj);
  const char kind = a.dtype().kind();
  // Reals only: a bool, complex, string or object array is not a point set.
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::value_error(std::string(what) + " must hold real numbers, not dtype " +
                          std::string(py::str(a.dtype())));
  const bool shape_ok = batch ? (a.ndim() >= 1 && a.shape(a.ndim() - 1) == 3)
                              : (a.ndim() == 2 && a.shape(1) == 3);
  if (!shape_ok)
    throw py::value_error(std::string(what) + " must have shape " + (batch ? "(..., 3)" : "(n, 3)") +
                          ", not " + ShapeText(a));
  Vec3Array r;
  // "CA": C-contiguous and aligned; the same array when it already is, so a
  // float64 C array is used in place.
  r.array_ = np.attr("require")(a, np.attr("float64"), "CA");
  r.points_ = {reinterpret_cast<const Vec3*>(r.array_.data()), size_t(r.array_.size() / 3)};
  r.batch_shape_.assign(a.shape(), a.shape() + a.ndim() - 1);
  return r;
}

std::ptrdiff_t FirstNonFinite(std::span<const Vec3> points) {
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return std::ptrdiff_t(i);
  }
  return -1;
}

void ThrowNonFinite(const char* what, std::ptrdiff_t row) {
  throw py::value_error(std::string(what) + "[" + std::to_string(row) +
                        "] is not finite (NaN or infinity); every coordinate must be");
}

py::array Vec3View(std::span<const Vec3> points, py::handle owner) {
  const py::ssize_t n = py::ssize_t(points.size());
  py::array_t<double> a({n, py::ssize_t(3)}, {py::ssize_t(sizeof(Vec3)), py::ssize_t(sizeof(double))},
                        reinterpret_cast<const double*>(points.data()), owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

}  // namespace csrbf::python
