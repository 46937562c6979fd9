// csrbf-dec: .csrbf -> points, centers, function values.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <string>
#include <vector>

#include "csrbf/decoder.h"
#include "csrbf/dump.h"
#include "csrbf/mesh.h"
#include "csrbf/ply.h"
#include "tools/common/args.h"
#include "tools/common/cli_io.h"
#include "tools/common/json_writer.h"
#include "tools/common/output_files.h"
#include "tools/common/output_precision.h"
#include "tools/common/render.h"
#include "tools/common/version.h"
#include "tools/common/work_limits.h"

namespace csrbf::tools {
namespace {

constexpr char kHelp[] = R"(Usage: csrbf-dec INPUT.csrbf [-o OUT.ply] [--centers CENTERS.ply]
                 [--eval QUERY.ply -o OUT.ply] [--mesh OUT.obj|OUT.ply]
                 [--render OUT.png] [options]

Decodes a .csrbf file. INPUT may be - for standard input; any input is read
as a stream and checked as it arrives (a file that is not a .csrbf stops at
its first byte).

Outputs (at least one):
  -o OUT.ply          the decoded surface points with their normals
                      (x y z nx ny nz, model units; x y z as float, or as
                      double where float cannot hold a quarter of the
                      position step, as far from the origin); with --eval,
                      the query points with f, fx, fy, fz (double) and
                      coverage (uint) instead
  --centers FILE.ply  all 2N RBF centers in model units (binary64) with their
                      coefficient as a float 'lambda' property (bit-exact as
                      decoded) and 'comment kernel c2' / 'comment sigma <v>'
                      lines, so any program can evaluate
                      f(x) = sum lambda_i phi(|x - c_i| / sigma) from it alone
  --eval QUERY.ply    evaluate f and its gradient at every vertex of QUERY
                      (written to -o), and its coverage: the number of
                      centers within sigma of it. Coverage 0 means the
                      point is outside the union of the kernel supports
                      (far outside, deep inside a part thicker than about
                      2 sigma, across a hole): there f = 0 and grad f = 0
                      exactly, as on the surface, but say nothing; the sign
                      of f (< 0 inside, > 0 outside) means something only
                      where coverage >= 1
  --dump FILE.txt     the canonical text dump of every decoded value as IEEE
                      bit patterns (spec section 12.2), for conformance checks
  --mesh OUT.obj|OUT.ply
                      a consistently oriented triangle mesh of the surface
                      f = 0 (marching tetrahedra over the cells near the
                      decoded points), with normals from grad f: closed
                      where the surface is closed and well supported, open
                      (boundary edges) at holes of the scan and where the
                      support fades (a grid point whose support weight is
                      below --min-support-weight is neither inside nor
                      outside, and no triangle is made next to it, so the
                      mesh stops there instead of wrapping the support or
                      following the sign of a few kernels' tails);
                      the format follows the extension
                      (.obj or .ply);
                      coordinates as float (OBJ: 9 digits), or double (OBJ:
                      17 digits) where float cannot hold a quarter of a
                      grid cell
  --resolution R      mesh grid cells along the longest side of the model
                      (default 128, 8..2048; memory and time grow as R^2)
  --min-support-weight W
                      for --mesh and --render: the least support weight
                      (the sum over the centers of phi(|x - c| / sigma) /
                      phi(0): about 1 per center close by) at which a grid
                      point is meshed (default 1; 0 meshes every point
                      that any center reaches)
  --coverage-radius C for --mesh and --render: keep only the triangles
                      within C local spacings of the nearest decoded point
                      (its spacing: the distance to its 4th nearest other
                      decoded point), so that surface f invents away from
                      the data (sheets, skirts past an open scan's edge) is
                      cut, leaving the mesh open there; f itself is not
                      changed (default 0: off; at 1.5 no cut on the test
                      models lies on the data's surface, at 1 it trims
                      more but opens holes where the data is sparse; see
                      BENCHMARKS.md, "Coverage gate")
  --render OUT.png    a shaded 800x800 PNG picture of the surface (of the
                      --mesh mesh, else of one extracted at --resolution);
                      a name with another extension (.jpg) is refused
  --work-limit F      multiply every work limit below by F (1..1048576,
                      default 1)

Options:
  --ascii             write ASCII PLY (default binary_little_endian)
  -f, --force         replace outputs that are existing files
  -q, --quiet         print nothing but errors
  -v, --verbose       print what was decoded
  --json              print a JSON summary (points, centers, sigma, bytes;
                      with --eval also eval_points and
                      eval_points_outside_support, those with coverage 0)
  -h, --help          this help
  --version           print the version

Cost and work limits: the file chooses sigma, and each evaluation of f
tests the centers near it: a few hundred on a real scan, all 2N when sigma
spans the model. So the work a file can cause is bounded by what was asked:
  --mesh, --render    at resolution R: at most 64 R^2 cells, 64 R^2
                      triangles and 262,144 R^2 center tests (4.3e9 at the
                      default R = 128, at most about 30 s of CPU); scans
                      encoded with the defaults use at most 15%, 35% and
                      10% of them (BENCHMARKS.md). Time and memory grow as
                      R^2 (about 100 bytes per cell and 60 per triangle).
  --render            also at most 64 pixel tests per supersampled pixel
                      plus 16 per triangle
  --eval              at most 16,384 center tests per query point
Past a limit csrbf-dec stops with exit 1 and says which; --work-limit F
allows F times as much.

Outputs are all or nothing: each file is written to an unnamed temporary
beside it and named only when every output is complete, never replacing a
file that appeared meanwhile; if one fails (or on Ctrl-C, SIGTERM, SIGHUP),
none is left. A symbolic link is followed and its target written; devices,
FIFOs and /dev/stdout are written directly; a directory, a block device or a
file with several hard links is refused.

Exit status: 0 on success, 1 if the input is damaged or an output cannot be
written (no output file is left; also a closed pipe, e.g. | head), 2 on a
usage error (a repeated option, a --mesh or --render name of the wrong kind).

Examples:
  csrbf-dec bunny.csrbf -o bunny-points.ply
  csrbf-dec bunny.csrbf --centers centers.ply
  csrbf-dec bunny.csrbf --mesh bunny.obj --resolution 256 --render bunny.png
  cat bunny.csrbf | csrbf-dec - --eval grid.ply -o values.ply
)";

// True when the file name's extension is `ext` (any case), or it has none
// (like "-" or /dev/stdout).
bool HasExtensionOrNone(const std::string& path, const std::string& ext) {
  const size_t slash = path.rfind('/');
  const size_t dot = path.rfind('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return true;
  std::string have = path.substr(dot);
  for (char& c : have) c = char(std::tolower(static_cast<unsigned char>(c)));
  return have == ext;
}

int Run(int argc, char** argv) {
  Args args(argc, argv, "csrbf-dec", {{"-o", "--output"}});
  std::string input, output, centers_out, eval_in, dump_out, mesh_out, render_out;
  int resolution = 128;
  double min_support_weight = MeshOptions{}.min_support_weight;
  double coverage_radius = MeshOptions{}.coverage_radius;
  uint64_t work_limit = 1;
  bool force = false, quiet = false, verbose = false, json = false, ascii = false;
  while (!args.Done()) {
    std::string a = args.Next();
    if (PrintedHelpOrVersion(a, "csrbf-dec", kHelp)) {
      return 0;
    } else if (a == "-o" || a == "--output") {
      output = args.Value();
    } else if (a == "--centers") {
      centers_out = args.Value();
    } else if (a == "--dump") {
      dump_out = args.Value();
    } else if (a == "--mesh") {
      mesh_out = args.Value();
    } else if (a == "--resolution") {
      resolution = int(args.Integer(kMinMeshResolution, kMaxMeshResolution));
    } else if (a == "--min-support-weight") {
      min_support_weight = args.Number(0, 1e6);
    } else if (a == "--coverage-radius") {
      coverage_radius = args.Number(0, 1e6);
    } else if (a == "--work-limit") {
      work_limit = uint64_t(args.Integer(1, kMaxWorkFactor));
    } else if (a == "--render") {
      render_out = args.Value();
    } else if (a == "--eval") {
      eval_in = args.Value();
    } else if (a == "--ascii") {
      ascii = true;
    } else if (a == "-f" || a == "--force") {
      force = true;
    } else if (a == "-q" || a == "--quiet") {
      quiet = true;
    } else if (a == "-v" || a == "--verbose") {
      verbose = true;
    } else if (a == "--json") {
      json = true;
    } else {
      args.Operand(a, &input, "more than one input file");
    }
  }
  if (input.empty()) args.Usage("no input file");
  if (output.empty() && centers_out.empty() && dump_out.empty() && mesh_out.empty() &&
      render_out.empty())
    args.Usage("nothing to write (give -o, --centers, --dump, --mesh or --render)");
  const bool mesh_obj = mesh_out.size() >= 4 && mesh_out.compare(mesh_out.size() - 4, 4, ".obj") == 0;
  if (!mesh_out.empty() && !mesh_obj &&
      !(mesh_out.size() >= 4 && mesh_out.compare(mesh_out.size() - 4, 4, ".ply") == 0))
    args.Usage("--mesh needs a file name ending in .obj or .ply");
  if (!render_out.empty() && !HasExtensionOrNone(render_out, ".png"))
    args.Usage("--render writes PNG: '" + render_out + "' needs the extension .png");
  if (!eval_in.empty() && output.empty()) args.Usage("--eval needs -o for the values");
  if ((output == "-") + (centers_out == "-") + (dump_out == "-") + (render_out == "-") > 1)
    args.Usage("only one output can go to stdout");
  // Checked before the long work; written together at the end.
  OutputSet outputs(force);
  const std::string* const targets[] = {&output, &centers_out, &dump_out, &mesh_out, &render_out};
  for (const std::string* p : targets)
    if (!p->empty())
      if (Status s = outputs.Add(*p); !s.ok()) return Fail("csrbf-dec", s);

  auto decoded = DecodeInput(input);
  if (!decoded.ok()) return Fail("csrbf-dec", decoded.status());
  const DecodedFile& f = *decoded;
  PlyWriteOptions wo;
  wo.format = ascii ? PlyFormat::kAscii : PlyFormat::kBinaryLittleEndian;

  // Everything is produced in memory first; files are written only when all
  // of it succeeded, each atomically.
  Bytes main_ply, centers_ply;
  size_t eval_points = 0, eval_outside = 0;
  if (!output.empty() && eval_in.empty()) {
    PointCloud pc;
    pc.positions = f.positions;
    pc.normals = f.normals;
    pc.normal_source = NormalSource::kFromFile;
    pc.position_type = NeedsFloat64(f.positions, PositionStep(f.header)) ? PlyScalarType::kFloat64
                                                                         : PlyScalarType::kFloat32;
    wo.comments = {"decoded by csrbf-dec " + std::string(kLibraryVersion)};
    auto b = WritePly(pc, wo);
    if (!b.ok()) return Fail("csrbf-dec", b.status());
    main_ply = std::move(b).value();
  }
  if (!eval_in.empty()) {
    auto query = ReadPlyFileAsGiven(eval_in, PlyReadOptions{.keep_extra_properties = false,
                                                      .keep_triangles = false,
                                                      .compute_normals = false});
    if (!query.ok()) return Fail("csrbf-dec", query.status().WithContext(eval_in));
    auto fx = f.MakeImplicit();
    if (!fx.ok()) return Fail("csrbf-dec", fx.status());
    const size_t q = query->positions.size();
    std::vector<double> values(q);
    std::vector<Vec3> grads(q);
    std::vector<uint32_t> coverage(q);
    const uint64_t max_tests = ScaledEvaluationLimit(q, work_limit);
    uint64_t tests = 0;
    if (Status s = fx->EvaluateMany(query->positions, values, grads, coverage, 2, max_tests, &tests);
        !s.ok())
      return Fail("csrbf-dec", WithWorkLimitHint(s.WithContext(input), work_limit));
    eval_points = q;
    eval_outside = size_t(std::count(coverage.begin(), coverage.end(), 0u));
    if (verbose && !quiet)
      std::fprintf(stderr,
                   "%s: %zu query points (%zu outside the supports), %llu center tests (%.3g of "
                   "the limit)\n",
                   input.c_str(), q, eval_outside, (unsigned long long)tests,
                   double(tests) / double(max_tests));
    PointCloud pc;
    pc.positions = query->positions;
    pc.position_type = PlyScalarType::kFloat64;
    PlyProperty pf{"f", PlyScalarType::kFloat64, values}, gx{"fx", PlyScalarType::kFloat64, {}},
        gy{"fy", PlyScalarType::kFloat64, {}}, gz{"fz", PlyScalarType::kFloat64, {}};
    for (const Vec3& g : grads) {
      gx.values.push_back(g.x);
      gy.values.push_back(g.y);
      gz.values.push_back(g.z);
    }
    PlyProperty cov{"coverage", PlyScalarType::kUint32,
                    std::vector<double>(coverage.begin(), coverage.end())};
    pc.extra = {pf, gx, gy, gz, cov};
    PlyWriteOptions eo = wo;
    eo.positions_as_double = true;
    eo.comments = {"f and its gradient (fx fy fz) of the CSRBF surface in " + input,
                   "coverage: centers within sigma; 0 = outside the union of the supports, "
                   "where f = 0 says nothing"};
    auto b = WritePly(pc, eo);
    if (!b.ok()) return Fail("csrbf-dec", b.status());
    main_ply = std::move(b).value();
  }
  if (!centers_out.empty()) {
    PointCloud pc;
    pc.positions = f.centers;
    PlyProperty lambda{"lambda", PlyScalarType::kFloat32, {}};
    for (float v : f.coefficients) lambda.values.push_back(v);
    pc.extra = {lambda};
    PlyWriteOptions co = wo;
    co.positions_as_double = true;
    char sigma[64];
    std::snprintf(sigma, sizeof sigma, "sigma %.17g", f.header.sigma);
    co.comments = {"kernel " + std::string(KernelName(f.header.kernel)), sigma,
                   "f(x) = sum_i lambda_i * phi(|x - c_i| / sigma), Wendland phi, csrbf spec 5.4"};
    auto b = WritePly(pc, co);
    if (!b.ok()) return Fail("csrbf-dec", b.status());
    centers_ply = std::move(b).value();
  }
  Bytes mesh_bytes, render_bytes;
  if (!mesh_out.empty() || !render_out.empty()) {
    auto fx = f.MakeImplicit();
    if (!fx.ok()) return Fail("csrbf-dec", fx.status());
    MeshOptions mo = ScaledMeshOptions(resolution, work_limit);
    mo.min_support_weight = min_support_weight;
    mo.coverage_radius = coverage_radius;
    MeshWork work;
    auto mesh = ExtractMesh(*fx, f.positions, mo, &work);
    if (!mesh.ok())
      return Fail("csrbf-dec", WithWorkLimitHint(mesh.status().WithContext(input), work_limit));
    if (!mesh_out.empty()) {
      const std::string comment = "zero set of the CSRBF surface in " + input + ", resolution " +
                                  std::to_string(resolution);
      // The grid cell (MeshOptions::resolution cells along the longest side).
      const Vec3& e = f.header.bbox_extent;
      const MeshCoordinates coordinates =
          NeedsFloat64(mesh->vertices, std::max({e.x, e.y, e.z}) / resolution)
              ? MeshCoordinates::kFloat64
              : MeshCoordinates::kFloat32;
      auto b = mesh_obj ? WriteMeshObj(*mesh, coordinates)
                        : WriteMeshPly(*mesh, ascii, {&comment, 1}, coordinates);
      if (!b.ok()) return Fail("csrbf-dec", b.status());
      mesh_bytes = std::move(b).value();
    }
    if (!render_out.empty()) {
      auto b = RenderMeshPng(*mesh, ScaledRenderOptions(mesh->triangles.size(), work_limit));
      if (!b.ok())
        return Fail("csrbf-dec", WithWorkLimitHint(b.status().WithContext(input), work_limit));
      render_bytes = std::move(b).value();
    }
    if (verbose && !quiet)
      std::fprintf(stderr,
                   "%s: mesh of %zu vertices, %zu triangles at resolution %d; work: %llu cells "
                   "(%.3g of the limit), %llu evaluations, %llu center tests (%.3g of the "
                   "limit)\n",
                   input.c_str(), mesh->vertices.size(), mesh->triangles.size(), resolution,
                   (unsigned long long)work.cells, double(work.cells) / double(mo.max_cells),
                   (unsigned long long)work.evaluations, (unsigned long long)work.center_tests,
                   double(work.center_tests) / double(mo.max_center_tests));
  }
  const std::string dump = dump_out.empty() ? std::string() : CanonicalDump(f);
  std::vector<ByteView> contents;  // in the order of `targets`
  for (const std::string* p : targets) {
    if (p->empty()) continue;
    contents.push_back(p == &dump_out      ? AsBytes(dump)
                       : p == &output      ? ByteView(main_ply)
                       : p == &centers_out ? ByteView(centers_ply)
                       : p == &mesh_out    ? ByteView(mesh_bytes)
                                           : ByteView(render_bytes));
  }
  if (Status s = outputs.Commit(contents); !s.ok()) return Fail("csrbf-dec", s);

  FILE* info = outputs.WritesStdout() ? stderr : stdout;
  if (json) {
    JsonWriter j;
    j.Field("format_version", std::to_string(kFormatMajor) + "." + std::to_string(f.format_minor));
    j.Field("kernel", KernelName(f.header.kernel));
    j.Field("points", f.header.point_count);
    j.Field("centers", f.header.center_count);
    j.Field("sigma", f.header.sigma);
    j.Field("delta", f.header.delta);
    j.Field("file_bytes", f.file_bytes);
    if (!eval_in.empty()) {
      j.Field("eval_points", eval_points);
      j.Field("eval_points_outside_support", eval_outside);
    }
    std::fputs(j.Finish().c_str(), info);
  } else if (verbose && !quiet) {
    std::fprintf(info, "%s: %u points, %u centers, kernel %s, sigma %.9g\n", input.c_str(),
                 f.header.point_count, f.header.center_count, KernelName(f.header.kernel).data(),
                 f.header.sigma);
  }
  return 0;
}

}  // namespace
}  // namespace csrbf::tools

int main(int argc, char** argv) {
  return csrbf::tools::RunTool("csrbf-dec", csrbf::tools::Run, argc, argv);
}
