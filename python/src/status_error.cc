#include "python/src/status_error.h"

namespace csrbf::python {

namespace py = pybind11;

void RegisterStatusErrors(py::module_&) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const StatusError& e) {
      const Status& s = e.status();
      try {
        py::object make = py::module_::import("csrbf._errors").attr("_from_status");
        py::object offset = s.has_offset() ? py::object(py::int_(s.offset())) : py::object(py::none());
        py::object exc = make(int(s.code()), std::string(ErrorCodeName(s.code())), s.message(), offset);
        PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(exc.ptr())), exc.ptr());
      } catch (py::error_already_set& import_failure) {
        // csrbf._errors itself failed (a broken install): raise that.
        import_failure.restore();
      }
    }
  });
}

}  // namespace csrbf::python
