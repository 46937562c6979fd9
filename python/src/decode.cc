// csrbf.decode and csrbf.Decoded: a decoded file with its implicit function
// f(x) = sum lambda_i phi(|x - c_i| / sigma) (spec §5), evaluated, meshed
// and rendered by the library's decoder-side code.
//
// A Decoded is immutable after decode: its arrays are read-only views of the
// decoded vectors (no copies) that keep it alive, and every method may run
// on any number of threads at once; the long ones release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <optional>
#include <string>

#include "csrbf/container.h"
#include "csrbf/decoder.h"
#include "csrbf/implicit.h"
#include "csrbf/mesh.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"
#include "python/src/status_error.h"
#include "tools/common/file_info.h"
#include "tools/common/json_writer.h"
#include "tools/common/render.h"

namespace csrbf::python {
namespace {

namespace py = pybind11;

class Decoded {
 public:
  Decoded(DecodedFile file, Implicit f, ContainerSummary listing)
      : file_(std::move(file)), f_(std::move(f)), listing_(std::move(listing)) {}

  const DecodedFile& file() const { return file_; }
  const Implicit& f() const { return f_; }

  std::string InfoJson() const {
    tools::JsonWriter j;
    tools::WriteFileInfoFields(j, file_, listing_);
    return j.Finish();
  }

 private:
  DecodedFile file_;
  Implicit f_;
  ContainerSummary listing_;  // the chunks as read, for info
};

std::unique_ptr<Decoded> Decode(py::buffer data, std::optional<uint32_t> max_points,
                                std::optional<uint32_t> max_chunk_payload) {
  py::buffer_info buf = data.request();
  if (buf.ndim != 1 || buf.itemsize != 1 || (buf.size > 1 && buf.strides[0] != 1))
    throw py::value_error("data must be contiguous bytes (bytes, bytearray, memoryview)");
  DecodeOptions options;
  if (max_points) options.limits.max_points = *max_points;
  if (max_chunk_payload) options.limits.max_chunk_payload = *max_chunk_payload;
  const ByteView bytes(static_cast<const uint8_t*>(buf.ptr), size_t(buf.size));
  Result<DecodedFile> file = Status(ErrorCode::kInvalidArgument, "decode: not run");
  Result<Implicit> f = Status(ErrorCode::kInvalidArgument, "decode: not run");
  ContainerSummary listing;
  {
    py::gil_scoped_release nogil;
    file = DecodeFile(bytes, options);
    if (file.ok()) {
      f = file->MakeImplicit();
      listing = ListChunks(bytes);
    }
  }
  DecodedFile decoded = ValueOrThrow(std::move(file));
  return std::make_unique<Decoded>(std::move(decoded), ValueOrThrow(std::move(f)), std::move(listing));
}

int CheckedThreads(int threads) {
  if (threads < 1 || threads > 64) throw py::value_error("threads must be in 1..64");
  return threads;
}

// What Evaluate returns besides the values.
struct EvaluateOutputs {
  bool gradients = false;
  bool coverage = false;
  bool values = true;  // false: the coverage alone
};

// f (and grad f, and the coverage) at queries shaped (..., 3); outputs shaped
// (...), (..., 3) and (...). The work limit (Implicit::EvaluateMany) is the
// caller's, or by default kDefaultCenterTestsPerQuery per query point, as
// csrbf-dec --eval.
py::object Evaluate(const Decoded& d, py::handle queries, int threads, EvaluateOutputs out,
                    std::optional<uint64_t> max_center_tests) {
  const Vec3Array q = Vec3Array::From(queries, "queries", /*batch=*/true);
  std::vector<py::ssize_t> shape = q.batch_shape();
  py::array_t<double> values(shape);
  py::array_t<uint32_t> coverage(out.coverage ? shape : std::vector<py::ssize_t>{0});
  shape.push_back(3);
  py::array_t<double> grads(out.gradients ? shape : std::vector<py::ssize_t>{0, 3});
  const std::span<double> v(values.mutable_data(), q.size());
  const std::span<Vec3> g(reinterpret_cast<Vec3*>(grads.mutable_data()),
                          out.gradients ? q.size() : 0);
  const std::span<uint32_t> c(coverage.mutable_data(), out.coverage ? q.size() : 0);
  std::ptrdiff_t bad = -1;
  Status s;
  {
    py::gil_scoped_release nogil;
    bad = FirstNonFinite(q.points());
    const uint64_t limit = max_center_tests.value_or(
        kDefaultCenterTestsPerQuery * std::max<uint64_t>(q.size(), 1));
    if (bad < 0) s = d.f().EvaluateMany(q.points(), v, g, c, threads, limit);
  }
  if (bad >= 0) ThrowNonFinite("queries", bad);
  ThrowIfError(s);
  if (!out.values) return coverage;
  if (!out.gradients) return values;
  if (!out.coverage) return py::make_tuple(values, grads);
  return py::make_tuple(values, grads, coverage);
}

MeshOptions MakeMeshOptions(int resolution, bool refine, std::optional<uint64_t> max_cells,
                            std::optional<uint64_t> max_triangles,
                            std::optional<uint64_t> max_center_tests, bool normals,
                            double min_support_weight = MeshOptions{}.min_support_weight) {
  MeshOptions mo;
  mo.resolution = resolution;
  mo.refine_vertices = refine;
  mo.min_support_weight = min_support_weight;
  // None (or 0): the library's default for the resolution (MeshLimitsFor).
  if (max_cells) mo.max_cells = *max_cells;
  if (max_triangles) mo.max_triangles = *max_triangles;
  if (max_center_tests) mo.max_center_tests = *max_center_tests;
  mo.compute_normals = normals;
  return mo;
}

TriangleMesh ExtractMeshNoGil(const Decoded& d, const MeshOptions& mo) {
  Result<TriangleMesh> mesh = Status(ErrorCode::kInvalidArgument, "mesh: not run");
  {
    py::gil_scoped_release nogil;
    mesh = ExtractMesh(d.f(), d.file().positions, mo);
  }
  return ValueOrThrow(std::move(mesh));
}

py::tuple Mesh(const Decoded& d, int resolution, bool refine, std::optional<uint64_t> max_cells,
               std::optional<uint64_t> max_triangles, std::optional<uint64_t> max_center_tests,
               bool normals, double min_support_weight) {
  TriangleMesh mesh = ExtractMeshNoGil(d, MakeMeshOptions(resolution, refine, max_cells,
                                                          max_triangles, max_center_tests,
                                                          normals, min_support_weight));
  py::array vertices = MoveToArray(std::move(mesh.vertices));
  py::array faces = MoveToArray(std::move(mesh.triangles));
  if (!normals) return py::make_tuple(vertices, faces);
  return py::make_tuple(vertices, faces, MoveToArray(std::move(mesh.normals)));
}

// The picture csrbf-dec --render draws (tools/common/render.h), as RGB rows.
py::array Render(const Decoded& d, int width, int height, int resolution) {
  // RenderMesh checks the size too, but only after the mesh was made.
  if (width < tools::kMinRenderSize || height < tools::kMinRenderSize ||
      width > tools::kMaxRenderSize || height > tools::kMaxRenderSize)
    throw py::value_error("render: width and height must be in " +
                          std::to_string(tools::kMinRenderSize) + ".." +
                          std::to_string(tools::kMaxRenderSize));
  const TriangleMesh mesh = ExtractMeshNoGil(d, MakeMeshOptions(resolution, true, {}, {}, {}, true));
  Result<tools::RgbImage> image = Status(ErrorCode::kInvalidArgument, "render: not run");
  {
    py::gil_scoped_release nogil;
    image = tools::RenderMesh(mesh, tools::RenderOptions{width, height});
  }
  tools::RgbImage rgb = ValueOrThrow(std::move(image));
  return MoveToArray<uint8_t>(std::move(rgb.rgb), {rgb.height, rgb.width, 3});
}

}  // namespace

void RegisterDecode(py::module_& m) {
  py::class_<Decoded>(m, "Decoded",
                      "A decoded .csrbf file and its implicit surface f (spec §5): f < 0 "
                      "inside, f > 0 outside, f = 0 on the surface, within reach of the "
                      "centers (coverage() >= 1); f = 0 also outside the union of their "
                      "supports, where it says nothing. Immutable; its arrays are "
                      "read-only views that keep it alive. Safe to use from many threads.")
      .def_property_readonly("points", [](py::object self) {
            return Vec3View(self.cast<const Decoded&>().file().positions, self);
          }, "(N, 3) float64: the decoded surface points, model units (spec §5.2)")
      .def_property_readonly("normals", [](py::object self) {
            return Vec3View(self.cast<const Decoded&>().file().normals, self);
          }, "(N, 3) float64: their decoded unit normals (spec §9)")
      .def_property_readonly("centers", [](py::object self) {
            return Vec3View(self.cast<const Decoded&>().file().centers, self);
          }, "(2N, 3) float64: the RBF centers, surface centers then their off-surface "
             "partners (spec §5.3)")
      .def_property_readonly("coefficients", [](py::object self) {
            return ScalarView<float>(self.cast<const Decoded&>().file().coefficients, self);
          }, "(2N,) float32: lambda, one per center (spec §10.1)")
      .def_property_readonly("halvings", [](py::object self) {
            return ScalarView<uint8_t>(self.cast<const Decoded&>().file().halvings, self);
          }, "(N,) uint8: off-surface halvings h_i (spec §7)")
      .def_property_readonly("sigma", [](const Decoded& d) { return d.file().header.sigma; },
                             "support radius of the kernel, model units")
      .def_property_readonly("delta", [](const Decoded& d) { return d.file().header.delta; },
                             "off-surface distance, model units")
      .def_property_readonly("kernel", [](const Decoded& d) {
            return std::string(KernelName(d.file().header.kernel));
          }, "the Wendland kernel: 'c0', 'c2', 'c4' or 'c6'")
      .def_property_readonly("meta", [](const Decoded& d) { return d.file().meta; },
                             "the text of the file's meta chunks")
      .def_property_readonly("info", [](const Decoded& d) {
            return py::module_::import("json").attr("loads")(d.InfoJson());
          }, "dict: the fields of csrbf-info --json for this file (README, \"--json\")")
      .def("evaluate",
           [](const Decoded& d, py::handle q, int threads, std::optional<uint64_t> max_tests,
              bool coverage) {
             return Evaluate(d, q, CheckedThreads(threads), {.gradients = true, .coverage = coverage},
                             max_tests);
           },
           py::arg("queries"), py::kw_only(), py::arg("threads") = 1,
           py::arg("max_center_tests") = py::none(), py::arg("coverage") = false,
           "f and grad f at queries shaped (..., 3) -> (values (...), gradients (..., 3)),\n"
           "float64. Bit-identical to the C++ evaluator (Implicit::EvaluateMany), for any\n"
           "number of threads (1..64). Releases the GIL. ValueError for a bad shape or a\n"
           "non-finite query. max_center_tests: the work limit (LimitExceededError past it;\n"
           "default 16,384 per query, as csrbf-dec --eval: a file whose sigma spans the\n"
           "model makes every query test all its centers).\n"
           "coverage=True also returns each query's coverage, (values, gradients,\n"
           "coverage (...) uint32), from the same pass: see coverage().")
      .def("values",
           [](const Decoded& d, py::handle q, int threads, std::optional<uint64_t> max_tests) {
             return Evaluate(d, q, CheckedThreads(threads), {}, max_tests);
           },
           py::arg("queries"), py::kw_only(), py::arg("threads") = 1,
           py::arg("max_center_tests") = py::none(),
           "f alone at queries shaped (..., 3) -> values (...): evaluate() without the\n"
           "gradients, and faster.")
      .def("coverage",
           [](const Decoded& d, py::handle q, int threads, std::optional<uint64_t> max_tests) {
             return Evaluate(d, q, CheckedThreads(threads), {.coverage = true, .values = false},
                             max_tests);
           },
           py::arg("queries"), py::kw_only(), py::arg("threads") = 1,
           py::arg("max_center_tests") = py::none(),
           "The coverage at queries shaped (..., 3) -> (...) uint32: the number of centers\n"
           "within sigma of each (|x - c| < sigma), as csrbf-dec --eval's coverage column.\n"
           "0 means the query is outside the union of the kernel supports: f = 0 and\n"
           "grad f = 0 there exactly, as on the surface, but say nothing (far outside,\n"
           "deep inside a part thicker than about 2 sigma, across a hole). The sign of f\n"
           "means inside / outside only where the coverage is >= 1. Same work, limit and\n"
           "errors as values().")
      .def("mesh", &Mesh, py::arg("resolution") = MeshOptions{}.resolution, py::kw_only(),
           py::arg("refine") = MeshOptions{}.refine_vertices, py::arg("max_cells") = py::none(),
           py::arg("max_triangles") = py::none(), py::arg("max_center_tests") = py::none(),
           py::arg("normals") = false,
           py::arg("min_support_weight") = MeshOptions{}.min_support_weight,
           "A triangle mesh of the zero set (csrbf-dec --mesh): (vertices (V, 3) float64,\n"
           "faces (F, 3) uint32), counter-clockwise seen from outside, closed where the\n"
           "surface is closed and well supported, open where the support weight (about 1\n"
           "per center close by) is below min_support_weight (csrbf-dec\n"
           "--min-support-weight; 0 meshes wherever a center reaches; InvalidArgumentError\n"
           "if negative or not finite). resolution: grid cells along the longest\n"
           "side (8..2048); refine: root-find each vertex rather than interpolate;\n"
           "max_cells / max_triangles / max_center_tests: work limits (LimitExceededError\n"
           "past them; None: the defaults for the resolution, as csrbf-dec --mesh);\n"
           "normals=True also returns unit normals from grad f: (vertices, faces, normals).\n"
           "Releases the GIL.")
      .def("render", &Render, py::arg("width") = tools::RenderOptions{}.width,
           py::arg("height") = tools::RenderOptions{}.height, py::kw_only(),
           py::arg("resolution") = MeshOptions{}.resolution,
           "The shaded picture of csrbf-dec --render (a mesh at `resolution`, fixed 3/4\n"
           "view) as an (height, width, 3) uint8 RGB array. Sizes 16..8192. Releases the GIL.")
      .def("__repr__", [](const Decoded& d) {
        const Header& h = d.file().header;
        return "<csrbf.Decoded: " + std::to_string(h.point_count) + " points, " +
               std::to_string(h.center_count) + " centers, kernel " +
               std::string(KernelName(h.kernel)) + ", sigma " + std::to_string(h.sigma) + ">";
      });

  m.def("decode", &Decode, py::arg("data"), py::kw_only(), py::arg("max_points") = py::none(),
        py::arg("max_chunk_payload") = py::none(),
        "Decode the bytes of a .csrbf file (bytes, bytearray, memoryview) -> Decoded.\n"
        "Every byte is treated as hostile; errors raise the csrbf.Error subclass of\n"
        "their code with the byte offset. max_points / max_chunk_payload tighten the\n"
        "decoder's limits (spec §11.1). Releases the GIL.");
}

}  // namespace csrbf::python
