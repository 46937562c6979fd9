// The extension module csrbf._csrbf; the package csrbf (csrbf/__init__.py)
// re-exports it. Docstrings here are the reference; csrbf/_csrbf.pyi repeats
// the signatures with their types.
#include <pybind11/pybind11.h>

#include "csrbf/container.h"
#include "python/src/bindings.h"
#include "python/src/status_error.h"
#include "tools/common/version.h"

PYBIND11_MODULE(_csrbf, m) {
  namespace py = pybind11;
  m.doc() = "Encode point sets into .csrbf files and evaluate the decoded implicit surface.";
  m.attr("__version__") = csrbf::tools::kLibraryVersion;
  m.attr("FORMAT_VERSION") = py::make_tuple(csrbf::kFormatMajor, csrbf::kFormatMinor);
  csrbf::python::RegisterStatusErrors(m);
  csrbf::python::RegisterEncode(m);
  csrbf::python::RegisterDecode(m);
  csrbf::python::RegisterPly(m);
}
