// The parts of the csrbf extension module, each registered by module.cc.
#ifndef CSRBF_PYTHON_BINDINGS_H_
#define CSRBF_PYTHON_BINDINGS_H_

#include <pybind11/pybind11.h>

namespace csrbf::python {

void RegisterEncode(pybind11::module_& m);   // encode, EncodeReport
void RegisterDecode(pybind11::module_& m);   // decode, Decoded
void RegisterPly(pybind11::module_& m);      // read_ply, write_ply, PointCloud

}  // namespace csrbf::python

#endif  // CSRBF_PYTHON_BINDINGS_H_
