// csrbf.encode: the options of csrbf-enc as keyword arguments over
// csrbf::EncodeOptions. An argument left at None keeps the library's default
// (codec/include/csrbf/encoder.h), which is also csrbf-enc's, so the same
// options give the same bytes as the CLI.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>

#include "csrbf/encoder.h"
#include "csrbf/normals.h"
#include "csrbf/ply.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"
#include "python/src/status_error.h"
#include "tools/common/encode_report.h"

namespace csrbf::python {
namespace {

namespace py = pybind11;

// What one encode did: the library's report, csrbf-enc's --json of it, and
// what the target search chose.
struct EncodeResult {
  EncodeReport report;
  std::string json;
  std::string choice;
};

Kernel KernelFromName(const std::string& name) {
  for (Kernel k : {Kernel::kC0, Kernel::kC2, Kernel::kC4, Kernel::kC6})
    if (KernelName(k) == name) return k;
  throw py::value_error("kernel must be 'c0', 'c2', 'c4' or 'c6', not '" + name + "'");
}

CoefficientMode CoefficientModeFromName(const std::string& name) {
  for (CoefficientMode m : {CoefficientMode::kLosslessPpm, CoefficientMode::kLosslessZstd,
                            CoefficientMode::kLossyUniform, CoefficientMode::kLossyAdaptive,
                            CoefficientMode::kPredicted})
    if (CoefficientModeName(m) == name) return m;
  throw py::value_error(
      "coefficients must be 'predicted', 'lossy-adaptive', 'lossy-uniform', 'lossless-ppm' or "
      "'lossless-zstd', not '" + name + "'");
}

void Require(bool ok, const std::string& message) {
  if (!ok) throw py::value_error(message);
}

struct Targets {
  double psnr_db = 0;
  uint64_t bytes = 0;
  bool any() const { return psnr_db > 0 || bytes > 0; }
};

py::object Encode(py::handle points, py::handle normals, std::optional<int64_t> points_kept,
                  std::optional<double> ratio, bool min_density, std::optional<double> target_psnr,
                  std::optional<int64_t> target_size, std::optional<double> alpha,
                  std::optional<double> epsilon, std::optional<double> density_exponent,
                  std::optional<double> beta, bool smooth, std::optional<std::string> kernel,
                  std::optional<std::string> fit, std::optional<double> least_squares_weight,
                  std::optional<int> position_bits,
                  std::optional<int> normal_bits, std::optional<std::string> scheme,
                  std::optional<std::string> coefficients, std::optional<int> coefficient_bits,
                  std::optional<int> ppm_order, std::optional<int> prediction_iterations,
                  std::optional<std::string> meta,
                  bool keep_outliers, bool keep_normals, bool measure_quality, bool report) {
  EncodeOptions opt;
  Targets target;
  if (points_kept) {
    Require(*points_kept >= 1 && *points_kept <= kSpecMaxPoints,
            "points_kept must be in 1.." + std::to_string(kSpecMaxPoints));
    opt.target_points = uint32_t(*points_kept);
  }
  if (ratio) {
    Require(*ratio > 0 && *ratio <= 1, "ratio must be in (0, 1]");
    opt.target_ratio = *ratio;
  }
  opt.min_density = min_density;
  if (target_psnr) {
    Require(std::isfinite(*target_psnr) && *target_psnr > 0, "target_psnr must be finite and > 0");
    target.psnr_db = *target_psnr;
  }
  if (target_size) {
    Require(*target_size > 0, "target_size must be > 0 bytes");
    target.bytes = uint64_t(*target_size);
  }
  Require(!(target_psnr && target_size), "target_psnr and target_size exclude each other");
  Require(!(target.any() && (points_kept || ratio || min_density)),
          "target_psnr / target_size choose the point count: drop points_kept, ratio and min_density");
  if (alpha) opt.alpha = *alpha;  // the library checks finite and >= 0 (0 = automatic)
  if (epsilon) {
    Require(std::isfinite(*epsilon) && *epsilon >= 0, "epsilon must be finite and >= 0");
    opt.epsilon_relative = *epsilon;
  }
  if (density_exponent) {
    Require(std::isfinite(*density_exponent) && *density_exponent >= 0 && *density_exponent <= 4,
            "density_exponent must be in [0, 4]");
    opt.density_exponent = *density_exponent;
  }
  if (beta) opt.beta = *beta;
  opt.smooth_centers = opt.smooth_normals = smooth;
  if (kernel) opt.kernel = KernelFromName(*kernel);
  if (fit) {
    Require(*fit == "auto" || *fit == "interpolate" || *fit == "least-squares",
            "fit must be 'auto', 'interpolate' or 'least-squares', not '" + *fit + "'");
    opt.fit = *fit == "least-squares" ? FitMethod::kLeastSquares
              : *fit == "interpolate" ? FitMethod::kInterpolate
                                      : FitMethod::kAutomatic;
  }
  if (least_squares_weight) {
    Require(opt.fit != FitMethod::kInterpolate,
            "least_squares_weight applies to fit='least-squares' or 'auto'");
    Require(std::isfinite(*least_squares_weight) && *least_squares_weight > 0,
            "least_squares_weight must be finite and > 0");
    opt.least_squares.center_weight = *least_squares_weight;
  }
  // Bit depths the caller chose are not searched (as csrbf-enc --pos-bits).
  if (position_bits) opt.position_bits = *position_bits, opt.search_bit_depths = false;
  if (normal_bits) opt.normal_bits = *normal_bits, opt.search_bit_depths = false;
  if (scheme) {
    if (*scheme == "paper") {
      opt.position_scheme = PositionScheme::kPaper;
      opt.normal_scheme = NormalScheme::kPaper;
    } else {
      Require(*scheme == "default", "scheme must be 'default' or 'paper', not '" + *scheme + "'");
    }
  }
  if (coefficients) {
    opt.coefficients = {CoefficientModeFromName(*coefficients), 0, 0};
    // lossy-adaptive keeps the default's bits, chosen by the fit
    // (kCoefficientBitsByFit); the paper's uniform mode needs them.
  } else if (ppm_order) {
    opt.coefficients = {CoefficientMode::kLosslessPpm, 0, 0};  // as csrbf-enc --ppm-order alone
  }
  if (coefficient_bits) opt.coefficients.bits = *coefficient_bits;  // the library checks the range
  if (ppm_order) {
    Require(opt.coefficients.mode == CoefficientMode::kLosslessPpm,
            "ppm_order applies to coefficients='lossless-ppm' only");
    opt.coefficients.ppm_order = *ppm_order;
  }
  if (prediction_iterations) {
    Require(opt.coefficients.mode == CoefficientMode::kPredicted ||
                opt.coefficients.mode == CoefficientMode::kLosslessPpm,
            "prediction_iterations applies to coefficients='predicted' or 'lossless-ppm' only");
    Require(*prediction_iterations >= 1 && *prediction_iterations <= 32,
            "prediction_iterations must be in 1..32");
    opt.coefficients.prediction_iterations = *prediction_iterations;
  }
  if (meta) opt.meta = *meta;
  opt.remove_outliers = !keep_outliers;
  opt.fix_inverted_normals = !keep_normals;
  opt.measure_quality = measure_quality;

  const Vec3Array p = Vec3Array::From(points, "points");
  std::optional<Vec3Array> n;
  if (!normals.is_none()) {
    n = Vec3Array::From(normals, "normals");
    Require(n->size() == p.size(), "points has " + std::to_string(p.size()) +
                                       " rows but normals has " + std::to_string(n->size()));
  }

  EncodeResult result;
  Result<Bytes> file = Status(ErrorCode::kInvalidArgument, "encode: not run");
  {
    py::gil_scoped_release nogil;
    // Without normals: the PCA normals csrbf-enc estimates for a PLY that has
    // neither normals nor faces.
    Result<std::vector<Vec3>> estimated = std::vector<Vec3>();
    if (!n) estimated = EstimateNormals(p.points(), PlyReadOptions{}.estimate_neighbors);
    if (!estimated.ok()) {
      file = estimated.status().WithContext("estimating normals");
    } else {
      std::span<const Vec3> nn = n ? n->points() : std::span<const Vec3>(*estimated);
      file = target.any() ? EncodeToTarget(p.points(), nn, opt, target.psnr_db, target.bytes,
                                           &result.report, &result.choice)
                          : Encode(p.points(), nn, opt, &result.report);
    }
  }
  const Bytes& bytes = ValueOrThrow(std::move(file));
  py::bytes out(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (!report) return out;
  result.json = tools::EncodeReportJson(result.report, opt);
  return py::make_tuple(out, std::move(result));
}

template <typename T>
auto Field(T EncodeReport::*member) {
  return [member](const EncodeResult& r) { return r.report.*member; };
}

}  // namespace

void RegisterEncode(py::module_& m) {
  py::class_<EncodeResult>(m, "EncodeReport",
                           "What one encode did: counts, sizes, quality and timings "
                           "(the figures of csrbf-enc --json).")
      .def_property_readonly("input_points", Field(&EncodeReport::input_points),
                             "points given to encode")
      .def_property_readonly("outliers", Field(&EncodeReport::outliers),
                             "gross outliers found in the input")
      .def_property_readonly("outliers_removed", Field(&EncodeReport::outliers_removed),
                             "True: the outliers were left out of the encode")
      .def_property_readonly("outlier_distance", Field(&EncodeReport::outlier_distance),
                             "the farthest outlier's distance beyond the data's fences, model units")
      .def_property_readonly("normal_orientation", Field(&EncodeReport::normal_orientation),
                             "outward score of the normals in [-1, 1]; <= -0.4 reads as inverted")
      .def_property_readonly("normals_inverted", Field(&EncodeReport::normals_inverted),
                             "the normals look inverted (pointing inside)")
      .def_property_readonly("normals_flipped", Field(&EncodeReport::normals_flipped),
                             "... and the encoder flipped them")
      .def_property_readonly("selection_points", Field(&EncodeReport::selection_points),
                             "input points the curvature and subsampling saw (0: none ran)")
      .def_property_readonly("density_exponent", Field(&EncodeReport::density_exponent),
                             "the subsampling's density exponent (the chosen one when "
                             "automatic); -1 when no subsampling ran")
      .def_property_readonly("kept_points", Field(&EncodeReport::kept_points),
                             "points kept by the subsampling")
      .def_property_readonly("merged_points", Field(&EncodeReport::merged_points),
                             "kept points merged because they quantized to one cell")
      .def_property_readonly("smoothed_points", Field(&EncodeReport::smoothed_points),
                             "kept points moved onto the MPU surface")
      .def_property_readonly("points", Field(&EncodeReport::points), "surface points written (N)")
      .def_property_readonly("stop_reason", Field(&EncodeReport::stop_reason),
                             "'target', 'default' (the default count reached), 'minimal-density' "
                             "or 'all-points'")
      .def_property_readonly("sigma_subsample", Field(&EncodeReport::sigma_subsample),
                             "subsampling support radius, model units")
      .def_property_readonly("sigma", Field(&EncodeReport::sigma),
                             "reconstruction support radius, model units")
      .def_property_readonly("delta", Field(&EncodeReport::delta), "off-surface distance")
      .def_property_readonly("halved_offsurface_points", Field(&EncodeReport::halved_offsurface),
                             "off-surface points pulled in by the Carr check (spec §7)")
      .def_property_readonly("file_bytes", Field(&EncodeReport::file_bytes), "size of the file")
      .def_property_readonly("position_bytes", Field(&EncodeReport::position_bytes),
                             "POSN payload bytes")
      .def_property_readonly("normal_bytes", Field(&EncodeReport::normal_bytes), "NORM payload bytes")
      .def_property_readonly("halving_bytes", Field(&EncodeReport::halving_bytes),
                             "OFFS payload bytes (0 without halvings)")
      .def_property_readonly("coefficient_bytes", Field(&EncodeReport::coefficient_bytes),
                             "COEF payload bytes")
      .def_property_readonly("psnr_db", Field(&EncodeReport::psnr_db),
                             "PSNR of the decoded function against the input (paper eq. 5); "
                             "0 with measure_quality=False")
      .def_property_readonly("psnr_between_centers_db", Field(&EncodeReport::psnr_between_centers_db),
                             "the same PSNR over the input points that are not centers")
      .def_property_readonly("holes", Field(&EncodeReport::holes),
                             "input points with no center within sigma")
      .def_property_readonly("fit_relative_residual", Field(&EncodeReport::fit_relative_residual),
                             "relative residual of the CSRBF solve")
      .def_property_readonly("solver", Field(&EncodeReport::solver),
                             "the sparse solver that fitted the coefficients")
      .def_property_readonly(
          "fit", [](const EncodeReport& r) { return std::string(FitMethodName(r.fit)); },
          "the fit used: 'interpolate' or 'least-squares'")
      .def_property_readonly("least_squares_iterations", Field(&EncodeReport::least_squares_iterations),
                             "iterations of the least-squares solve (0 without it)")
      .def_property_readonly("seconds", [](const EncodeResult& r) {
            const EncodeReport& e = r.report;
            py::dict d;
            d["screening"] = e.t_screening;
            d["curvature"] = e.t_curvature, d["subsample"] = e.t_subsample;
            d["geometry"] = e.t_geometry, d["fit"] = e.t_fit;
            d["coefficients"] = e.t_coefficients, d["quality"] = e.t_quality;
            d["total"] = e.t_total;
            if (e.t_candidates > 0) d["subsampling_candidates"] = e.t_candidates;
            return d;
          }, "seconds per stage: screening, curvature, subsample, geometry, fit, coefficients, quality, total")
      .def_property_readonly("choice", [](const EncodeResult& r) { return r.choice; },
                             "what target_psnr / target_size chose ('' otherwise)")
      .def("to_dict", [](const EncodeResult& r) {
            return py::module_::import("json").attr("loads")(r.json);
          }, "The report as csrbf-enc --json prints it (same keys).")
      .def("__repr__", [](const EncodeResult& r) {
        const EncodeReport& e = r.report;
        return "<csrbf.EncodeReport: " + std::to_string(e.points) + " of " +
               std::to_string(e.input_points) + " points, " + std::to_string(e.file_bytes) +
               " bytes, PSNR " + std::to_string(e.psnr_db) + " dB>";
      });

  m.def("encode", &Encode, py::arg("points"), py::arg("normals") = py::none(), py::kw_only(),
        py::arg("points_kept") = py::none(), py::arg("ratio") = py::none(),
        py::arg("min_density") = false, py::arg("target_psnr") = py::none(),
        py::arg("target_size") = py::none(), py::arg("alpha") = py::none(),
        py::arg("epsilon") = py::none(),
        py::arg("density_exponent") = py::none(), py::arg("beta") = py::none(), py::arg("smooth") = true,
        py::arg("kernel") = py::none(), py::arg("fit") = py::none(),
        py::arg("least_squares_weight") = py::none(), py::arg("position_bits") = py::none(),
        py::arg("normal_bits") = py::none(), py::arg("scheme") = py::none(),
        py::arg("coefficients") = py::none(), py::arg("coefficient_bits") = py::none(),
        py::arg("ppm_order") = py::none(), py::arg("prediction_iterations") = py::none(),
        py::arg("meta") = py::none(),
        py::arg("keep_outliers") = false, py::arg("keep_normals") = false,
        py::arg("measure_quality") = true, py::arg("report") = false,
        R"(Encode a point set with normals into the bytes of a .csrbf file.

The options are csrbf-enc's, with its defaults when left at None:

  points      (n, 3) positions, any real dtype.
  normals     (n, 3) normals (any length > 0), or None to estimate them by PCA
              over 12 neighbours, as csrbf-enc does for a PLY without them.
  points_kept keep this many points            (csrbf-enc --points)
  ratio       keep this fraction, 0 < r <= 1     (--ratio)
  min_density subsample to the minimal density   (--min-density)
  target_psnr the smallest file whose PSNR reaches this many dB (--target-psnr)
  target_size the best PSNR whose file fits in this many bytes (--target-size)
              With none of the five, min(n, 50,000) points are kept.
  alpha       subsampling support factor (default: chosen from the target)
  epsilon     curvature weight as a multiple of the median curvature, taken as at
              least 2 / the bounding-box diagonal (100)
  density_exponent  kept density follows the input's sampling density to
              this power: 0 = the paper's cost, 0.5 = denser where the input
              is (default: both encoded, the higher PSNR kept; --density-exponent)
  beta        reconstruction support factor (1.5)
  smooth      move kept points onto the MPU surface (True; --no-smooth)
  kernel      'c0' | 'c2' | 'c4' | 'c6' (c2)
  fit         'auto' (default: 'least-squares', but 'interpolate' with
              coefficients='predicted' or when every point is kept) |
              'interpolate' (f = 0 at the kept points, the paper's fit) |
              'least-squares' (then f = 0 at every input point in the
              least-squares sense; not with coefficients='predicted');
              csrbf-enc --fit
  least_squares_weight  the least-squares fit's center weight (4: the
              surface follows the input without inventing surface away from
              it; 1 fits closer but can grow sheets); only with fit
              'least-squares' or 'auto'; csrbf-enc --least-squares-weight
  position_bits, normal_bits
              bits per axis (12) and per octahedral coordinate (4); giving
              either turns off the bit-depth search of the targets
  scheme      'default' | 'paper'
  coefficients 'predicted' | 'lossy-adaptive' (14 bits with the least-squares
              fit, 16 with the interpolating one) | 'lossy-uniform' |
              'lossless-ppm' | 'lossless-zstd' (csrbf-enc --coef; the
              default is csrbf-enc's); coefficient_bits for the lossy modes,
              ppm_order (0..8) for lossless-ppm, prediction_iterations
              (1..32) for predicted and lossless-ppm
  meta        text stored in the file's meta chunk (key=value lines)
  keep_outliers  encode gross outliers as given instead of leaving them
              out (False; --keep-outliers; the report counts them either way)
  keep_normals   keep normals that point inward instead of flipping them
              (False; --keep-normals)
  measure_quality  measure the PSNR of the result (True)
  report      also return an EncodeReport: (bytes, report)

Runs without the GIL. Raises ValueError for bad arrays or option values and
csrbf.Error subclasses for what the library rejects (InvalidArgumentError
when a target cannot be met, naming the best reached).)");
}

}  // namespace csrbf::python
