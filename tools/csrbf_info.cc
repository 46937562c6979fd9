// csrbf-info: what a .csrbf file holds, and how good its surface is.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "csrbf/container.h"
#include "csrbf/decoder.h"
#include "csrbf/exact_error.h"
#include "csrbf/point_queries.h"
#include "csrbf/psnr.h"
#include "tools/common/args.h"
#include "tools/common/cli_io.h"
#include "tools/common/exact_report.h"
#include "tools/common/file_info.h"
#include "tools/common/json_writer.h"
#include "tools/common/ply_input.h"
#include "tools/common/report_fields.h"
#include "tools/common/version.h"
#include "tools/common/work_limits.h"

namespace csrbf::tools {
namespace {

constexpr char kHelp[] = R"(Usage: csrbf-info FILE.csrbf [options]

Prints what a .csrbf file holds: format version, kernel, counts, sigma, delta,
bounding box, quantization, every chunk with its size and checksum status, and
bits per point per stream. FILE may be - for standard input; any input is
read as a stream and checked as it arrives (a file that is not a .csrbf stops
at its first byte). Every chunk is listed, however many the file holds
(--json: their count, and optional chunks of unknown tags summed under
streams.other).

Options:
  --psnr ORIGINAL.ply  also measure the decoded surface against the original
                       points: the paper's Taubin-distance PSNR (eq. 5-6), the
                       same over points that are not centers (those not
                       within half a quantization cell of a decoded point:
                       when the encoder moved its centers onto the smooth
                       surface, the default up to 30% kept, few match and
                       this figure can sit below the encoder's, which knows
                       exactly which points it kept), and MPEG's D1
                       (point-to-point) and D2 (point-to-plane) PSNR between
                       the original points and the decoded surface points
                       (D2 along the normals of the nearer set's points in
                       both directions; the original's normals come from its
                       nx ny nz or, for a mesh, its faces: csrbf-info does
                       not estimate normals, which is encoder code, so for
                       an original without normals, or a mesh with vertices
                       no face touches, D2 measures the original points
                       along the decoded normals only, and --json says
                       "original_normals": "none"; give such an original
                       its normals to get both directions);
                       and the exact distances between the decoded surface
                       (its mesh at resolution 256 and f = 0 itself) and
                       the original: forward (the original points to the
                       surface, at most 100,000 of them, evenly spread) and
                       reverse (100,000 area-uniform surface samples to the
                       original's faces, or to its points and normals), each
                       as RMS, mean, p99 and max distance and as PSNR from
                       the mean (the paper's form) and from the RMS, plus the
                       symmetric figure (the worse RMS) and the Hausdorff
                       distance (a few seconds: about 4 s of CPU and 250 MB
                       for the bunny; the caps above bound it for larger
                       inputs)
  --min-support-weight W
                       the support-weight floor of the mesh that the exact
                       distances measure (default 1, as csrbf-dec --mesh;
                       0 meshes every point a center reaches, sheets where
                       the support fades included)
  --coverage-radius C  the coverage gate of that mesh, as csrbf-dec
                       --coverage-radius (default 0: off)
  --work-limit F       multiply the work limits of --psnr by F (1..1048576,
                       default 1): the file chooses sigma, and each
                       evaluation of f tests the centers near it, a few
                       hundred on a real scan but all 2N when sigma spans
                       the model, so --psnr stops (exit 1) past 16,384
                       center tests per original point for the Taubin
                       figures, and for the exact distances past the mesh
                       limit of csrbf-dec at resolution 256 plus 65,536
                       per forward point and reverse sample; real scans
                       use a small fraction of that (BENCHMARKS.md)
  --json               print one JSON object (a stable interface, see README)
  -h, --help           this help
  --version            print the version

Exit status: 0 on success, 1 if the file is damaged or unreadable or standard
output cannot be written (a full disk, a closed pipe), 2 on a usage error.

Examples:
  csrbf-info bunny.csrbf
  csrbf-info bunny.csrbf --psnr bunny.ply --json
)";

// Which original points became centers: those within half a quantization
// cell of a decoded surface point (the file does not say which input points
// were kept, but every unsmoothed kept point was quantized to a cell centre;
// smoothed centers, EncodeOptions::smooth_centers, moved further and are not
// found, so the figure then counts them as points between centers).
Result<std::vector<uint8_t>> KeptInputPoints(std::span<const Vec3> original, const DecodedFile& f,
                                             std::span<const Vec3> distinct_positions) {
  const Header& h = f.header;
  double half_cell2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double half = 0.5 * std::ldexp(h.bbox_extent[a], -int(h.position_bits));
    half_cell2 += half * half;
  }
  std::vector<uint8_t> kept(original.size(), 0);
  if (distinct_positions.empty()) return kept;
  CSRBF_ASSIGN_OR_RETURN(const std::vector<NearestPoint> nearest,
                         NearestPoints(original, distinct_positions));
  for (size_t i = 0; i < original.size(); ++i)
    kept[i] = nearest[i].squared_distance <= half_cell2 * (1 + 1e-9);
  return kept;
}

int Run(int argc, char** argv) {
  Args args(argc, argv, "csrbf-info");
  std::string input, original;
  bool json = false;
  uint64_t work_limit = 1;
  double min_support_weight = MeshOptions{}.min_support_weight;
  double coverage_radius = MeshOptions{}.coverage_radius;
  while (!args.Done()) {
    std::string a = args.Next();
    if (PrintedHelpOrVersion(a, "csrbf-info", kHelp)) {
      return 0;
    } else if (a == "--json") {
      json = true;
    } else if (a == "--psnr") {
      original = args.Value();
    } else if (a == "--work-limit") {
      work_limit = uint64_t(args.Integer(1, kMaxWorkFactor));
    } else if (a == "--min-support-weight") {
      min_support_weight = args.Number(0, 1e6);
    } else if (a == "--coverage-radius") {
      coverage_radius = args.Number(0, 1e6);
    } else {
      args.Operand(a, &input, "more than one input file");
    }
  }
  if (input.empty()) args.Usage("no input file");

  Bytes bytes;  // as far as it was read: up to the first error
  auto decoded = DecodeInput(input, &bytes);
  ContainerSummary listing = ListChunks(bytes);
  if (!decoded.ok()) {
    // Still show the chunk listing: it says where the damage is.
    if (!json) {
      for (const ChunkInfo& c : listing.chunks)
        std::fprintf(stderr, "  chunk %s at %llu: %u bytes, crc %s\n", TagName(c.tag).c_str(),
                     (unsigned long long)c.offset, c.payload_bytes, c.crc_ok ? "ok" : "BAD");
    }
    return Fail("csrbf-info", decoded.status());
  }
  const DecodedFile& f = *decoded;
  const Header& h = f.header;
  const double n = h.point_count;
  if (!listing.problem.ok()) {
    // A file that decodes lists completely; say so rather than print less.
    return Fail("csrbf-info", listing.problem.WithContext(input + ": listing the chunks"));
  }
  const DistinctPoints distinct = DistinctDecodedPoints(f);

  QualityReport q;
  PointToSurfaceReport pq;
  bool have_quality = false;
  std::string original_normals;  // InputCloud::normal_source, or "none"
  Result<ExactErrorReport> exact = Status(ErrorCode::kInvalidArgument, "not asked for");
  double exact_seconds = 0;
  if (!original.empty()) {
    auto cloud = LoadPointCloudAsGiven(original);
    if (!cloud.ok()) return Fail("csrbf-info", cloud.status());
    original_normals = cloud->normals.empty() ? "none" : cloud->normal_source;
    auto fx = f.MakeImplicit();
    if (!fx.ok()) return Fail("csrbf-info", fx.status());
    const double peak = BoundingBoxDiagonal(cloud->positions);
    auto kept = KeptInputPoints(cloud->positions, f, distinct.positions);
    if (!kept.ok()) return Fail("csrbf-info", kept.status());
    q = MeasureQuality(*fx, cloud->positions, peak, *kept, 1,
                       ScaledEvaluationLimit(cloud->positions.size(), work_limit));
    if (!q.status.ok())
      return Fail("csrbf-info", WithWorkLimitHint(q.status.WithContext(input), work_limit));
    auto point_metrics = MeasurePointToSurface(cloud->positions, distinct.positions,
                                               distinct.normals, peak, cloud->normals);
    if (!point_metrics.ok()) return Fail("csrbf-info", point_metrics.status());
    pq = *point_metrics;
    have_quality = true;
    const auto t0 = std::chrono::steady_clock::now();
    ExactErrorOptions eo = ScaledExactErrorOptions(cloud->positions.size(), work_limit);
    eo.min_support_weight = min_support_weight;
    eo.coverage_radius = coverage_radius;
    exact = MeasureExactError(*fx, f.positions,
                              {cloud->positions, cloud->normals, cloud->triangles}, eo);
    // Past its work limit the measurement stops the tool like the others;
    // any other failure leaves the remaining figures to be printed.
    if (!exact.ok() && exact.status().code() == ErrorCode::kLimitExceeded)
      return Fail("csrbf-info", WithWorkLimitHint(exact.status().WithContext(input), work_limit));
    exact_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!exact.ok() && !json)
      std::fprintf(stderr, "csrbf-info: exact error not measured: %s\n",
                   exact.status().ToString().c_str());
  }

  if (json) {
    JsonWriter j;
    WriteFileInfoFields(j, f, listing);
    if (have_quality) {
      j.Field("psnr_db", q.psnr_db);
      j.Field("psnr_between_centers_db", q.psnr_between_centers_db);
      j.Field("holes", uint64_t(q.holes));
      j.Field("psnr_center_tests", q.center_tests);
      j.Field("psnr_center_test_limit", ScaledEvaluationLimit(q.points, work_limit));
      j.Field("d1_psnr_db", pq.d1_psnr_db);
      j.Field("d2_psnr_db", pq.d2_psnr_db);
      j.Field("original_normals", original_normals);
      if (exact.ok()) {
        WriteExactErrorJson(j, *exact);
        j.Field("exact_seconds", exact_seconds);
      } else {
        j.Field("exact_error_status", exact.status().ToString());
      }
    }
    std::string out = j.Finish();
    std::fputs(out.c_str(), stdout);
    return 0;
  }

  // sigma / the decoded points' recommended support is the encoder's beta.
  const double rec = DecodedRecommendedSupport(f, distinct);
  std::printf("%s: csrbf format %d.%d, %llu bytes\n", input.c_str(), kFormatMajor, f.format_minor,
              (unsigned long long)bytes.size());
  std::printf("  kernel          Wendland %s, sigma %.9g, delta %.9g (off-surface rule: %s)\n",
              KernelName(h.kernel).data(), h.sigma, h.delta,
              h.offsurface_rule == OffSurfaceRule::kUniform ? "uniform" : "halvings");
  std::printf("  points          %u surface points, %u centers\n", h.point_count, h.center_count);
  if (rec > 0)
    std::printf("  support         recommended support of the points %.9g, so beta = sigma / it = %.3f\n",
                rec, h.sigma / rec);
  if (distinct.coincident)
    std::printf("  coincident      %zu of the %u decoded points repeat another's position "
                "(no support or beta figure)\n",
                distinct.coincident, h.point_count);
  std::printf("  bounding box    min (%.9g, %.9g, %.9g) extent (%.9g, %.9g, %.9g)\n", h.bbox_min.x,
              h.bbox_min.y, h.bbox_min.z, h.bbox_extent.x, h.bbox_extent.y, h.bbox_extent.z);
  std::printf("  quantization    positions %d bits/axis (%s), normals %d bits (%s)\n",
              h.position_bits, PositionSchemeName(h.position_scheme), h.normal_bits,
              NormalSchemeName(h.normal_scheme));
  std::printf("  coefficients    %s", CoefficientModeName(h.coefficient_mode).data());
  if (h.coefficient_bits) std::printf(", %d bits", h.coefficient_bits);
  if (h.coefficient_mode == CoefficientMode::kLosslessPpm) std::printf(", order %d", h.ppm_order);
  std::printf("\n  total           %.2f bits per point\n", 8.0 * bytes.size() / n);
  std::printf("  chunks:         %zu\n", listing.chunks.size());
  for (const ChunkInfo& c : listing.chunks)
    std::printf("    %-4s at %8llu  %9u bytes  %7.2f bits/point  crc %s\n", TagName(c.tag).c_str(),
                (unsigned long long)c.offset, c.payload_bytes, 8.0 * c.payload_bytes / n,
                c.crc_ok ? "ok" : "BAD");
  if (have_quality) {
    std::printf("  quality against %s:\n", original.c_str());
    std::printf("    PSNR (paper, Taubin distance)    %.2f dB\n", q.psnr_db);
    std::printf("    PSNR between centers             %.2f dB\n", q.psnr_between_centers_db);
    std::printf("    holes (no center within sigma)   %llu of %llu points\n",
                (unsigned long long)q.holes, (unsigned long long)q.evaluated);
    std::printf("    D1 PSNR (point to point)         %.2f dB\n", pq.d1_psnr_db);
    std::printf("    D2 PSNR (point to plane)         %.2f dB%s\n", pq.d2_psnr_db,
                original_normals == "none" ? " (original to decoded only: it has no normals)"
                                           : "");
    if (exact.ok()) PrintExactError(stdout, *exact, "    ");
  }
  return 0;
}

}  // namespace
}  // namespace csrbf::tools

int main(int argc, char** argv) {
  return csrbf::tools::RunTool("csrbf-info", csrbf::tools::Run, argc, argv);
}
