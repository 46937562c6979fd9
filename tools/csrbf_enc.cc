// csrbf-enc: point set (.ply) -> .csrbf.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "csrbf/encoder.h"
#include "tools/common/args.h"
#include "tools/common/cli_io.h"
#include "tools/common/encode_report.h"
#include "tools/common/output_files.h"
#include "tools/common/ply_input.h"
#include "tools/common/version.h"

namespace csrbf::tools {
namespace {

constexpr char kHelp[] = R"(Usage: csrbf-enc INPUT -o OUTPUT.csrbf [options]

Encodes a point set with normals into a .csrbf file: MPU curvature on the
input, prioritized subsampling (Kitago & Gopi 2006, eq. 9), quantization, a
CSRBF fit on the quantized geometry the decoder will see, and entropy coding.

INPUT is a .ply file (ascii or binary; normals from nx ny nz, else from the
faces, else estimated), - for standard input, or a built-in shape
(builtin:torus, builtin:sphere, and meshes with known traits:
builtin:adaptive (density varying 100:1), builtin:thin (a 0.02 sheet),
builtin:cad (sharp edges), builtin:noisy, builtin:open, builtin:far (at
1e6)). Pipes, FIFOs and <(process substitution) are read as streams. Vertex
properties other than x y z nx ny nz (colours, intensity, ...) are not
stored; a note on stderr names them. OUTPUT may be - for standard output;
see "Output" for how files are written.

How many points to keep (give at most one of these; default: every point of
an input of up to 50,000 points, 50,000 of a larger one: the fit's time and
memory grow with the points kept; 50,000 keep igea (134k points) at 87.5 dB
in 227 KB, where all of them take 595 KB for 89.8 dB; README "Default point
count"):
  --points N          keep N points
  --ratio R           keep the fraction R (0 < R <= 1) of the input
  --min-density       subsample until every support holds only its own point
  --target-psnr DB    the smallest file whose PSNR reaches DB (searches the
                      point count, and the bit depths unless --pos-bits or
                      --normal-bits is given; says what it chose)
  --target-size BYTES the best PSNR whose file fits in BYTES (searched the
                      same way)

Subsampling and reconstruction:
  --alpha A           subsampling support factor (default: chosen from the
                      target so the paper's minimal density lands just below
                      it; 1.58 / 1.0 / 0.71 for 2k / 5k / 10k bunny points)
  --epsilon E         curvature weight epsilon of eq. 9 as a multiple of the
                      median curvature, taken as at least 2 / the bounding-box
                      diagonal (default 100: a weak curvature term, 2 to 3 dB
                      better than the paper's epsilon = 1 per metre on the
                      bunny below 5k points)
  --density-exponent E  kept density follows the input's sampling density
                      to the power E (0 = the paper's cost of eq. 9: kept
                      points spread evenly; 0.5 = denser where an adaptive
                      mesh is denser). Default: both 0 and 0.5 are encoded
                      and the file with the higher PSNR is kept
  --beta B            reconstruction support factor (default 1.5)
  --no-smooth         keep the kept points' input positions and normals
                      (default: while at most 30% of the input is kept, each
                      kept point moves onto the smooth MPU surface fitted to
                      all input points, which removes scanner noise: +0.5 to
                      1.5 dB between centers on the bunny at 2k-10k points)
  --kernel K          c0 | c2 | c4 | c6 (default c2)
  --fit F             auto (default: least-squares, but interpolate with
                      --coef predicted or when every point is kept) |
                      least-squares (f = 0 at every kept point and at every
                      input point in the least-squares sense: the surface
                      follows all of the input; with the default coding,
                      +0.05 to 4.6 dB of exact forward PSNR and 6.5-22%
                      fewer bytes than interpolate --normal-bits 8 --coef
                      lossy-adaptive:16, the former defaults, on the shared
                      models at 2k-10k points or 10-50%, for up to 1.7
                      times the encode time; BENCHMARKS.md
                      "Defaults: least squares, 14-bit coefficients, 4-bit
                      normals"; not with --coef predicted) | interpolate
                      (f = 0 exactly at every kept point, the paper's fit)
  --least-squares-weight W
                      weight of the kept points' interpolation rows against
                      the input points' rows in the least-squares fit
                      (default 4: on the shared models the reverse error
                      stays within 0.4 dB of the interpolating fit's; 1
                      fits the input more closely but invents surface on
                      igea at 2,000 points; larger W moves toward the
                      interpolating fit)

Input checks (what was found and done is printed, and in --json):
  --keep-outliers     encode gross outliers (points far outside the rest of
                      the data and not connected to it) instead of leaving
                      them out; they then set the bounding box and the grid
  --keep-normals      encode normals that point inward as given instead of
                      flipping them (an inside-out surface)

Coding:
  --pos-bits V        bits per axis for positions, 1..24 (default 12)
  --normal-bits N     bits per octahedral coordinate, 2..16 (default 4: the
                      normals only orient the off-surface points; 4 bits
                      instead of 8 save about 12% of the file for at most
                      0.22 dB)
  --scheme S          default | paper: 'paper' codes positions and normals
                      per coordinate in input order, as the paper does
  --coef MODE         lossy-adaptive:B (default: lossy-adaptive:14 with the
                      least-squares fit, at most 0.07 dB against B = 16 on
                      the shared models (0.23 on spot) for 5.6-8.4% fewer
                      bytes; lossy-adaptive:16 with the interpolating fit,
                      whose coefficients lose 0.9 to 9.4 dB at 14 with every
                      point kept; figures in BENCHMARKS.md) | predicted
                      (no coefficients stored: the decoder computes them by
                      the short solve of spec §10.13, about 1 bit per point
                      instead of 24; decoding takes ~10 ms per 1,000 points;
                      a --beta above about 2 has too many neighbours for it
                      and mode lossy-adaptive:16 is written instead, with a
                      note) | lossless (PPM, the paper's choice; each value
                      predicted by the same solve: ~21.5 bits) |
                      lossless-zstd (fast) | lossy:B (the paper's uniform
                      B-bit scheme)
  --prediction-iterations K
                      iterations of that solve for predicted and lossless
                      coefficients, 1..32 (default 16); more cost decode
                      time
  --ppm-order K       PPM order for lossless coefficients, 0..8 (default 0)

Output:
  -f, --force         replace OUTPUT if it is an existing file
  -q, --quiet         print nothing but errors (and no notes)
  -v, --verbose       print each stage as it starts (one line, also when
                      stderr is not a terminal) and the timings
  --json              print the run's figures as one JSON object on stdout
                      (with -o -, the JSON goes to stderr), including the
                      exact error of the file against the input (see
                      csrbf-info --help; -v prints it too; a few seconds)
  -h, --help          this help
  --version           print the version

OUTPUT is written atomically: to an unnamed temporary file beside it, named
only once complete, never replacing a file that appeared meanwhile (nothing is
left on an error, Ctrl-C, SIGTERM or SIGHUP). A symbolic link is followed and
its target written; devices, FIFOs and /dev/stdout are written directly; a
directory, a block device or a file with several hard links is refused.

Exit status: 0 on success, 1 on an error (nothing is written; also when
standard output cannot be written, e.g. a closed pipe), 2 on a usage error
(a repeated option, two ways of choosing the point count).

Examples:
  csrbf-enc bunny.ply -o bunny.csrbf --points 5000
  csrbf-enc scan.ply -o - --ratio 0.1 --coef lossy:14 > scan.csrbf
  csrbf-enc builtin:torus -o torus.csrbf --target-psnr 70 --json
)";

Kernel ParseKernel(Args& args, const std::string& v) {
  if (v == "c0") return Kernel::kC0;
  if (v == "c2") return Kernel::kC2;
  if (v == "c4") return Kernel::kC4;
  if (v == "c6") return Kernel::kC6;
  args.Usage("--kernel must be c0, c2, c4 or c6, not '" + v + "'");
}

// The PPM order measured best at every size once values are predicted by the
// decoder-side solve (README "Coefficients"; BENCHMARKS.md, "Measurements behind the format").
constexpr int kDefaultPpmOrder = 0;

CoefficientCoding ParseCoef(Args& args, const std::string& v, int ppm_order) {
  auto bits_after = [&](size_t colon) {
    std::string b = v.substr(colon + 1);
    char* end = nullptr;
    long n = std::strtol(b.c_str(), &end, 10);
    if (b.empty() || *end || n < 2 || n > 24) args.Usage("--coef " + v + ": bits must be 2..24");
    return int(n);
  };
  if (v == "lossless" || v == "lossless-ppm")
    return {CoefficientMode::kLosslessPpm, 0, ppm_order >= 0 ? ppm_order : kDefaultPpmOrder};
  if (v == "lossless-zstd") return {CoefficientMode::kLosslessZstd, 0, 0};
  if (v == "predicted") return {CoefficientMode::kPredicted, 0, 0};
  if (v.rfind("lossy:", 0) == 0) return {CoefficientMode::kLossyUniform, bits_after(5), 0};
  if (v.rfind("lossy-adaptive:", 0) == 0) return {CoefficientMode::kLossyAdaptive, bits_after(14), 0};
  args.Usage("--coef must be predicted, lossless, lossless-zstd, lossy:B or lossy-adaptive:B, not '" +
             v + "'");
}

int Run(int argc, char** argv) {
  Args args(argc, argv, "csrbf-enc", {{"-o", "--output"}});
  std::string input, output;
  bool force = false, quiet = false, verbose = false, json = false;
  double target_psnr = 0;
  uint64_t target_size = 0;
  int ppm_order = -1;
  int iterations = -1;
  bool least_squares_weight_given = false;
  std::string coef_spec;
  // The options that choose the point count, as given: at most one may be.
  std::vector<std::string> count_options;
  EncodeOptions opt;
  while (!args.Done()) {
    std::string a = args.Next();
    if (PrintedHelpOrVersion(a, "csrbf-enc", kHelp)) {
      return 0;
    } else if (a == "-o" || a == "--output") {
      output = args.Value();
    } else if (a == "-f" || a == "--force") {
      force = true;
    } else if (a == "-q" || a == "--quiet") {
      quiet = true;
    } else if (a == "-v" || a == "--verbose") {
      verbose = true;
    } else if (a == "--json") {
      json = true;
    } else if (a == "--points") {
      opt.target_points = uint32_t(args.Integer(1, kSpecMaxPoints));
      count_options.push_back(a);
    } else if (a == "--ratio") {
      opt.target_ratio = args.Number(1e-9, 1);
      count_options.push_back(a);
    } else if (a == "--min-density") {
      args.NoValue();
      if (!opt.min_density) count_options.push_back(a);
      opt.min_density = true;
    } else if (a == "--target-psnr") {
      target_psnr = args.Number(1, 300);
      count_options.push_back(a);
    } else if (a == "--target-size") {
      target_size = uint64_t(args.Integer(64, 1L << 40));
      count_options.push_back(a);
    } else if (a == "--alpha") {
      opt.alpha = args.Number(0.05, 100);
    } else if (a == "--beta") {
      opt.beta = args.Number(0.05, 100);
    } else if (a == "--keep-outliers") {
      args.NoValue();
      opt.remove_outliers = false;
    } else if (a == "--keep-normals") {
      args.NoValue();
      opt.fix_inverted_normals = false;
    } else if (a == "--no-smooth") {
      args.NoValue();
      opt.smooth_centers = opt.smooth_normals = false;
    } else if (a == "--epsilon") {
      opt.epsilon_relative = args.Number(0, 1e12);
    } else if (a == "--density-exponent") {
      opt.density_exponent = args.Number(0, 4);
    } else if (a == "--kernel") {
      opt.kernel = ParseKernel(args, args.Value());
    } else if (a == "--fit") {
      std::string f = args.Value();
      if (f == "auto") {
        opt.fit = FitMethod::kAutomatic;
      } else if (f == "interpolate") {
        opt.fit = FitMethod::kInterpolate;
      } else if (f == "least-squares") {
        opt.fit = FitMethod::kLeastSquares;
      } else {
        args.Usage("--fit must be auto, interpolate or least-squares, not '" + f + "'");
      }
    } else if (a == "--least-squares-weight") {
      opt.least_squares.center_weight = args.Number(1e-3, 1e6);
      least_squares_weight_given = true;
    } else if (a == "--pos-bits") {
      opt.position_bits = int(args.Integer(kSpecMinPositionBits, kSpecMaxPositionBits));
      opt.search_bit_depths = false;  // the user's choice, not the search's
    } else if (a == "--normal-bits") {
      opt.normal_bits = int(args.Integer(kSpecMinNormalBits, kSpecMaxNormalBits));
      opt.search_bit_depths = false;
    } else if (a == "--scheme") {
      std::string s = args.Value();
      if (s == "paper") {
        opt.position_scheme = PositionScheme::kPaper;
        opt.normal_scheme = NormalScheme::kPaper;
      } else if (s == "default") {
        opt.position_scheme = PositionScheme::kSet;
        opt.normal_scheme = NormalScheme::kPredicted;
      } else {
        args.Usage("--scheme must be default or paper, not '" + s + "'");
      }
    } else if (a == "--coef") {
      coef_spec = args.Value();
    } else if (a == "--ppm-order") {
      ppm_order = int(args.Integer(0, kSpecMaxPpmOrder));
    } else if (a == "--prediction-iterations") {
      iterations = int(args.Integer(1, 32));
    } else {
      args.Operand(a, &input, "more than one input (did you forget -o?)");
    }
  }
  if (input.empty()) args.Usage("no input (a .ply file, -, or builtin:torus)");
  if (output.empty()) args.Usage("no output file (-o OUTPUT.csrbf, or -o - for stdout)");
  if (count_options.size() > 1)
    args.Usage(count_options[0] + " and " + count_options[1] +
               " both choose how many points to keep: give one");
  if (!coef_spec.empty()) {
    opt.coefficients = ParseCoef(args, coef_spec, ppm_order);
  } else if (ppm_order >= 0) {
    opt.coefficients = {CoefficientMode::kLosslessPpm, 0, ppm_order};
  }
  if (ppm_order >= 0 && opt.coefficients.mode != CoefficientMode::kLosslessPpm)
    args.Usage("--ppm-order applies to lossless PPM coefficients only");
  if (iterations > 0) {
    if (opt.coefficients.mode != CoefficientMode::kPredicted &&
        opt.coefficients.mode != CoefficientMode::kLosslessPpm)
      args.Usage("--prediction-iterations applies to predicted and lossless coefficients only");
    opt.coefficients.prediction_iterations = iterations;
  }
  if (least_squares_weight_given && opt.fit == FitMethod::kInterpolate)
    args.Usage("--least-squares-weight applies to --fit least-squares or auto");
  if (opt.fit == FitMethod::kLeastSquares && opt.coefficients.mode == CoefficientMode::kPredicted)
    args.Usage("--fit least-squares needs stored coefficients: the predicted mode's decoder "
               "computes the interpolating ones (use another --coef)");

  // Refuse before the long work, not after it.
  OutputSet outputs(force);
  if (Status s = outputs.Add(output); !s.ok()) return Fail("csrbf-enc", s);
  FILE* info = outputs.WritesStdout() ? stderr : stdout;
  Progress progress(Progress::ModeFor(quiet, verbose, StderrIsTerminal()), "csrbf-enc");
  opt.progress = progress.Callback();

  auto cloud = LoadPointCloud(input);
  if (!cloud.ok()) return Fail("csrbf-enc", cloud.status());
  if (verbose) std::fprintf(stderr, "csrbf-enc: input %s\n", cloud->description.c_str());
  if (!quiet && !cloud->ignored_properties.empty()) {
    std::string names;
    for (const std::string& n : cloud->ignored_properties) names += " " + n;
    std::fprintf(stderr, "csrbf-enc: note: ignoring vertex properties%s (not stored in .csrbf)\n",
                 names.c_str());
  }

  // The exact error beside the paper's figure (--json and -v only: it costs
  // seconds), against the input's faces when it has them.
  opt.measure_exact_error = json || verbose;
  opt.input_triangles = cloud->triangles;
  EncodeReport rep;
  Result<Bytes> file = Status(ErrorCode::kInvalidArgument, "unreachable");
  std::string search_note;
  if (target_psnr > 0 || target_size > 0) {
    file = EncodeToTarget(cloud->positions, cloud->normals, opt, target_psnr, target_size, &rep,
                          &search_note);
  } else {
    file = Encode(cloud->positions, cloud->normals, opt, &rep);
  }
  progress.Clear();
  if (!file.ok()) return Fail("csrbf-enc", file.status().WithContext(input));
  const ByteView contents[] = {*file};
  if (Status s = outputs.Commit(contents); !s.ok()) return Fail("csrbf-enc", s);
  if (!quiet)
    for (const std::string& w : ScreeningWarnings(rep))
      std::fprintf(stderr, "csrbf-enc: warning: %s\n", w.c_str());

  if (json) {
    std::fputs(EncodeReportJson(rep, opt).c_str(), info);
  } else if (!quiet) {
    PrintEncodeSummary(info, rep, output, verbose);
    if (!search_note.empty()) std::fprintf(info, "  %s\n", search_note.c_str());
  }
  return 0;
}

}  // namespace
}  // namespace csrbf::tools

int main(int argc, char** argv) {
  return csrbf::tools::RunTool("csrbf-enc", csrbf::tools::Run, argc, argv);
}
