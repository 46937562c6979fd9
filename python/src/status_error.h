// A failed csrbf::Status crossing into Python: the binding throws
// StatusError, and the translator registered by RegisterStatusErrors raises
// the csrbf.Error subclass of its code (csrbf/_errors.py) with the code, the
// message and the byte offset. The library itself never throws; only this
// layer does, and only on the thread that holds the GIL.
#ifndef CSRBF_PYTHON_STATUS_ERROR_H_
#define CSRBF_PYTHON_STATUS_ERROR_H_

#include <pybind11/pybind11.h>

#include <exception>
#include <string>
#include <utility>

#include "csrbf/status.h"

namespace csrbf::python {

class StatusError : public std::exception {
 public:
  explicit StatusError(Status status) : status_(std::move(status)), what_(status_.ToString()) {}
  const Status& status() const { return status_; }
  const char* what() const noexcept override { return what_.c_str(); }

 private:
  Status status_;
  std::string what_;
};

inline void ThrowIfError(const Status& s) {
  if (!s.ok()) throw StatusError(s);
}

template <typename T>
T ValueOrThrow(Result<T>&& r) {
  if (!r.ok()) throw StatusError(r.status());
  return std::move(r).value();
}

void RegisterStatusErrors(pybind11::module_& m);

}  // namespace csrbf::python

#endif  // CSRBF_PYTHON_STATUS_ERROR_H_
