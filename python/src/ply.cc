// csrbf.read_ply / csrbf.write_ply: thin wrappers of the library's PLY
// reader and writer (fit/include/csrbf/ply.h), so that a first try needs no
// other package.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "csrbf/ply.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"
#include "python/src/status_error.h"

namespace csrbf::python {
namespace {

namespace py = pybind11;

struct PyPointCloud {
  PointCloud cloud;
};

std::unique_ptr<PyPointCloud> ReadPlyPath(const std::filesystem::path& path, bool compute_normals,
                                          bool faces) {
  PlyReadOptions options;
  options.compute_normals = compute_normals;
  options.keep_triangles = faces;
  Result<PointCloud> cloud = Status(ErrorCode::kInvalidArgument, "read_ply: not run");
  {
    py::gil_scoped_release nogil;
    cloud = ReadPlyFile(path.string(), options);
  }
  return std::make_unique<PyPointCloud>(PyPointCloud{ValueOrThrow(std::move(cloud))});
}

// The PLY type that holds a NumPy dtype exactly.
PlyScalarType PlyTypeOf(const py::dtype& dt, const std::string& what) {
  const char kind = dt.kind();
  const py::ssize_t size = dt.itemsize();
  if (kind == 'f' && size == 4) return PlyScalarType::kFloat32;
  if (kind == 'f' && size == 8) return PlyScalarType::kFloat64;
  if (kind == 'i' && size == 1) return PlyScalarType::kInt8;
  if (kind == 'u' && size == 1) return PlyScalarType::kUint8;
  if (kind == 'i' && size == 2) return PlyScalarType::kInt16;
  if (kind == 'u' && size == 2) return PlyScalarType::kUint16;
  if (kind == 'i' && size == 4) return PlyScalarType::kInt32;
  if (kind == 'u' && size == 4) return PlyScalarType::kUint32;
  throw py::value_error(what + " has dtype " + std::string(py::str(static_cast<const py::handle&>(dt))) +
                        ", which PLY cannot store exactly (use float32, float64 or an integer "
                        "type of at most 32 bits)");
}

// Positions and normals keep float32 when given as float32, else double.
PlyScalarType FloatTypeOf(py::handle array) {
  py::array a = py::module_::import("numpy").attr("asarray")(array);
  return a.dtype().kind() == 'f' && a.dtype().itemsize() == 4 ? PlyScalarType::kFloat32
                                                              : PlyScalarType::kFloat64;
}

void WritePlyPath(const std::filesystem::path& path, py::handle points, py::handle normals,
                  std::optional<py::dict> properties, std::optional<std::vector<std::string>> comments,
                  bool ascii) {
  PointCloud cloud;
  const Vec3Array p = Vec3Array::From(points, "points");
  cloud.positions.assign(p.points().begin(), p.points().end());
  cloud.position_type = FloatTypeOf(points);
  if (!normals.is_none()) {
    const Vec3Array n = Vec3Array::From(normals, "normals");
    if (n.size() != p.size())
      throw py::value_error("points has " + std::to_string(p.size()) + " rows but normals has " +
                            std::to_string(n.size()));
    cloud.normals.assign(n.points().begin(), n.points().end());
    cloud.normal_type = FloatTypeOf(normals);
    cloud.normal_source = NormalSource::kFromFile;
  }
  if (properties) {
    py::module_ np = py::module_::import("numpy");
    for (auto [key, value] : *properties) {
      const std::string name = py::str(key);
      const std::string what = "property '" + name + "'";
      py::array a = np.attr("asarray")(value);
      if (a.ndim() != 1 || size_t(a.shape(0)) != p.size())
        throw py::value_error(what + " must be 1-D with one value per point (" +
                              std::to_string(p.size()) + ")");
      PlyProperty prop{name, PlyTypeOf(a.dtype(), what), {}};
      py::array_t<double> values = np.attr("require")(a, np.attr("float64"), "C");
      prop.values.assign(values.data(), values.data() + values.size());
      cloud.extra.push_back(std::move(prop));
    }
  }
  PlyWriteOptions options;
  options.format = ascii ? PlyFormat::kAscii : PlyFormat::kBinaryLittleEndian;
  if (comments) options.comments = *comments;
  Status s;
  {
    py::gil_scoped_release nogil;
    s = WritePlyFile(path.string(), cloud, options);
  }
  ThrowIfError(s);
}

}  // namespace

void RegisterPly(py::module_& m) {
  py::class_<PyPointCloud>(m, "PointCloud", "A point set read from a PLY file (read_ply).")
      .def_property_readonly("points", [](py::object self) {
            return Vec3View(self.cast<const PyPointCloud&>().cloud.positions, self);
          }, "(n, 3) float64 positions")
      .def_property_readonly("normals", [](py::object self) -> py::object {
            const PointCloud& c = self.cast<const PyPointCloud&>().cloud;
            if (c.normals.empty()) return py::none();
            return Vec3View(c.normals, self);
          }, "(n, 3) float64 unit normals, or None (read with compute_normals=False from a "
             "file without them)")
      .def_property_readonly("normal_source", [](const PyPointCloud& p) {
            return std::string(NormalSourceName(p.cloud.normal_source));
          }, "where the normals came from: 'file', 'faces', 'estimated' or 'none'")
      .def_property_readonly("properties", [](py::object self) {
            py::dict d;
            for (const PlyProperty& prop : self.cast<const PyPointCloud&>().cloud.extra)
              d[py::str(prop.name)] = ScalarView<double>(prop.values, self);
            return d;
          }, "dict name -> (n,) float64: the other vertex properties (exact for every "
             "PLY type)")
      .def_property_readonly("comments", [](const PyPointCloud& p) { return p.cloud.comments; },
                             "the file's comment lines")
      .def_property_readonly("faces", [](py::object self) -> py::object {
            const PointCloud& c = self.cast<const PyPointCloud&>().cloud;
            if (c.triangles.empty()) return py::none();
            py::array_t<uint32_t> a({py::ssize_t(c.triangles.size()), py::ssize_t(3)},
                                    reinterpret_cast<const uint32_t*>(c.triangles.data()), self);
            a.attr("setflags")(py::arg("write") = false);
            return a;
          }, "(F, 3) uint32 triangles (read with faces=True), or None")
      .def("__len__", [](const PyPointCloud& p) { return p.cloud.positions.size(); })
      .def("__repr__", [](const PyPointCloud& p) {
        return "<csrbf.PointCloud: " + std::to_string(p.cloud.positions.size()) +
               " points, normals from " + std::string(NormalSourceName(p.cloud.normal_source)) + ">";
      });

  m.def("read_ply", &ReadPlyPath, py::arg("path"), py::kw_only(),
        py::arg("compute_normals") = PlyReadOptions{}.compute_normals,
        py::arg("faces") = PlyReadOptions{}.keep_triangles,
        "Read a PLY point set (ascii or binary, any property types) -> PointCloud.\n"
        "Normals come from nx ny nz, else from the faces, else are estimated (as\n"
        "csrbf-enc reads its input), unless compute_normals=False. faces=True keeps the\n"
        "triangles. IoError when the file cannot be read; CorruptError, TruncatedError,\n"
        "LimitExceededError or UnsupportedFeatureError (with the byte offset) when it is\n"
        "not a valid PLY.");
  m.def("write_ply", &WritePlyPath, py::arg("path"), py::arg("points"),
        py::arg("normals") = py::none(), py::kw_only(), py::arg("properties") = py::none(),
        py::arg("comments") = py::none(), py::arg("ascii") = false,
        "Write a PLY point set: x y z [nx ny nz] [properties...]. float32 arrays are\n"
        "written as float, other arrays as double (bit-exact); properties maps names to\n"
        "(n,) arrays of float32, float64 or integers of up to 32 bits. Binary\n"
        "little-endian unless ascii=True. IoError when the file cannot be written.");
}

}  // namespace csrbf::python
