// The names ply.h gives PLY scalar types and normal sources, shared by the
// reader (fit/io, encoder side) and the writer (fit/ply, decoder side).
#include <string_view>

#include "csrbf/ply.h"

namespace csrbf {

std::string_view PlyScalarTypeName(PlyScalarType t) {
  switch (t) {
    case PlyScalarType::kInt8: return "char";
    case PlyScalarType::kUint8: return "uchar";
    case PlyScalarType::kInt16: return "short";
    case PlyScalarType::kUint16: return "ushort";
    case PlyScalarType::kInt32: return "int";
    case PlyScalarType::kUint32: return "uint";
    case PlyScalarType::kFloat32: return "float";
    case PlyScalarType::kFloat64: return "double";
  }
  return "float";
}

std::string_view NormalSourceName(NormalSource s) {
  switch (s) {
    case NormalSource::kNone: return "none";
    case NormalSource::kFromFile: return "file";
    case NormalSource::kFromFaces: return "faces";
    case NormalSource::kEstimated: return "estimated";
  }
  return "none";
}

}  // namespace csrbf
