#include "tools/bench/baselines.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <unistd.h>

#include "csrbf/mesh.h"
#include "csrbf/ply.h"
#include "tools/bench/bench_model.h"
#include "tools/bench/report.h"
#include "tools/bench/subprocess.h"

namespace csrbf::bench {

Status WritePointPly(const std::string& path, std::span<const Vec3> positions,
                     std::span<const Vec3> normals) {
  PointCloud pc;
  pc.positions.assign(positions.begin(), positions.end());
  pc.normals.assign(normals.begin(), normals.end());
  pc.position_type = PlyScalarType::kFloat32;
  pc.normal_type = PlyScalarType::kFloat32;
  return WritePlyFile(path, pc);
}

Result<DracoResult> DracoRoundTrip(const std::string& work_dir, const std::string& stem,
                                   std::span<const Vec3> positions, std::span<const Vec3> normals,
                                   int qp, int qn, int repeats) {
  if (FindProgram("draco_encoder").empty() || FindProgram("draco_decoder").empty())
    return Status(ErrorCode::kUnsupportedFeature, "draco_encoder/draco_decoder not installed");
  const std::string in = work_dir + "/" + stem + ".ply";
  const std::string drc = work_dir + "/" + stem + ".drc";
  const std::string out = work_dir + "/" + stem + ".draco.ply";
  CSRBF_RETURN_IF_ERROR(WritePointPly(in, positions, normals));
  DracoResult r;
  std::vector<double> te, td;
  for (int i = 0; i < std::max(1, repeats); ++i) {
    CSRBF_ASSIGN_OR_RETURN(ProcessResult e,
                           RunProcess({"draco_encoder", "-point_cloud", "-i", in, "-o", drc, "-qp",
                                       std::to_string(qp), "-qn", std::to_string(qn), "-cl", "10"},
                                      false));
    if (e.exit_code != 0) return Status(ErrorCode::kIoError, "draco_encoder failed on " + in);
    te.push_back(e.seconds);
    CSRBF_ASSIGN_OR_RETURN(ProcessResult d,
                           RunProcess({"draco_decoder", "-i", drc, "-o", out}, false));
    if (d.exit_code != 0) return Status(ErrorCode::kIoError, "draco_decoder failed on " + drc);
    td.push_back(d.seconds);
  }
  r.encode_seconds = Median(te);
  r.decode_seconds = Median(td);
  r.bytes = uint64_t(FileSize(drc));
  PlyReadOptions ro;
  ro.keep_extra_properties = false;
  CSRBF_ASSIGN_OR_RETURN(PointCloud pc, ReadPlyFile(out, ro));
  r.positions = std::move(pc.positions);
  r.normals = std::move(pc.normals);
  if (r.normals.size() != r.positions.size())
    return Status(ErrorCode::kCorrupt, "draco_decoder output has no normals");
  unlink(in.c_str());
  unlink(out.c_str());
  unlink(drc.c_str());
  return r;
}

Result<DracoMeshResult> DracoMeshRoundTrip(const std::string& work_dir, const std::string& stem,
                                           std::span<const Vec3> vertices,
                                           std::span<const std::array<uint32_t, 3>> triangles,
                                           int qp) {
  if (FindProgram("draco_encoder").empty() || FindProgram("draco_decoder").empty())
    return Status(ErrorCode::kUnsupportedFeature, "draco_encoder/draco_decoder not installed");
  const std::string in = work_dir + "/" + stem + ".mesh.ply";
  const std::string drc = work_dir + "/" + stem + ".mesh.drc";
  const std::string out = work_dir + "/" + stem + ".mesh.draco.ply";
  TriangleMesh mesh;
  mesh.vertices.assign(vertices.begin(), vertices.end());
  mesh.triangles.assign(triangles.begin(), triangles.end());
  CSRBF_ASSIGN_OR_RETURN(Bytes ply, WriteMeshPly(mesh, false));
  CSRBF_RETURN_IF_ERROR(WriteTextFile(in, std::string(ply.begin(), ply.end())));
  DracoMeshResult r;
  CSRBF_ASSIGN_OR_RETURN(ProcessResult e,
                         RunProcess({"draco_encoder", "-i", in, "-o", drc, "-cl", "10", "-qp",
                                     std::to_string(qp)},
                                    false));
  if (e.exit_code != 0) return Status(ErrorCode::kIoError, "draco_encoder failed on " + in);
  r.encode_seconds = e.seconds;
  CSRBF_ASSIGN_OR_RETURN(ProcessResult d, RunProcess({"draco_decoder", "-i", drc, "-o", out}, false));
  if (d.exit_code != 0) return Status(ErrorCode::kIoError, "draco_decoder failed on " + drc);
  r.decode_seconds = d.seconds;
  r.bytes = uint64_t(FileSize(drc));
  PlyReadOptions ro;
  ro.keep_extra_properties = false;
  ro.keep_triangles = true;
  ro.compute_normals = false;
  CSRBF_ASSIGN_OR_RETURN(PointCloud pc, ReadPlyFile(out, ro));
  r.vertices = std::move(pc.positions);
  r.triangles = std::move(pc.triangles);
  if (r.triangles.empty()) return Status(ErrorCode::kCorrupt, "draco_decoder output has no faces");
  unlink(in.c_str());
  unlink(out.c_str());
  unlink(drc.c_str());
  return r;
}

const char* CompressorName(Compressor c) {
  switch (c) {
    case Compressor::kZstd19: return "zstd -19";
    case Compressor::kXz9e: return "xz -9e";
    case Compressor::kPpmd7z: return "7z PPMd";
  }
  return "?";
}

Result<uint64_t> CompressedSize(Compressor c, const std::string& path) {
  std::vector<std::string> argv;
  std::string out;
  switch (c) {
    case Compressor::kZstd19:
      out = path + ".zst";
      argv = {"zstd", "-q", "-f", "-19", path, "-o", out};
      break;
    case Compressor::kXz9e:
      out = path + ".xz";
      argv = {"xz", "-k", "-f", "-9e", path};
      break;
    case Compressor::kPpmd7z:
      out = path + ".7z";
      unlink(out.c_str());
      argv = {"7z", "a", "-bd", "-t7z", "-m0=PPMd", "-mx=9", out, path};
      break;
  }
  if (FindProgram(argv[0]).empty())
    return Status(ErrorCode::kUnsupportedFeature, argv[0] + " not installed");
  CSRBF_ASSIGN_OR_RETURN(ProcessResult p, RunProcess(argv, false));
  if (p.exit_code != 0) return Status(ErrorCode::kIoError, argv[0] + " failed on " + path);
  const long long size = FileSize(out);
  unlink(out.c_str());
  if (size < 0) return Status(ErrorCode::kIoError, argv[0] + " wrote no " + out);
  return uint64_t(size);
}

Result<uint64_t> FpzipBestSize(const std::string& work_dir, std::span<const float> interleaved) {
  if (FindProgram("fpzip").empty())
    return Status(ErrorCode::kUnsupportedFeature, "fpzip not installed");
  const size_t n = interleaved.size() / 2;
  std::vector<float> split(2 * n);
  for (size_t i = 0; i < n; ++i) {
    split[i] = interleaved[2 * i];
    split[n + i] = interleaved[2 * i + 1];
  }
  const std::string in_split = work_dir + "/fpzip_split.f32";
  const std::string in_inter = work_dir + "/fpzip_interleaved.f32";
  const std::string out = work_dir + "/fpzip.fpz";
  CSRBF_RETURN_IF_ERROR(WriteFloats(in_split, split));
  CSRBF_RETURN_IF_ERROR(WriteFloats(in_inter, interleaved.first(2 * n)));
  const std::string ns = std::to_string(n), ms = std::to_string(2 * n);
  struct Layout {
    const std::string* input;
    std::vector<std::string> dims;
  };
  const Layout layouts[] = {{&in_split, {"-1", ms}},
                            {&in_inter, {"-2", "2", ns}},
                            {&in_split, {"-2", ns, "2"}}};
  uint64_t best = ~uint64_t{0};
  for (const Layout& l : layouts) {
    std::vector<std::string> argv = {"fpzip", "-q", "-t", "float"};
    argv.insert(argv.end(), l.dims.begin(), l.dims.end());
    argv.insert(argv.end(), {"-i", *l.input, "-o", out});
    CSRBF_ASSIGN_OR_RETURN(ProcessResult p, RunProcess(argv, false));
    const long long size = FileSize(out);
    unlink(out.c_str());
    if (p.exit_code != 0 || size < 0) return Status(ErrorCode::kIoError, "fpzip failed on " + *l.input);
    best = std::min(best, uint64_t(size));
  }
  unlink(in_split.c_str());
  unlink(in_inter.c_str());
  return best;
}

Status WriteFloats(const std::string& path, std::span<const float> values) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return Status(ErrorCode::kIoError, "cannot write " + path);
  // The machine is little-endian (x86/ARM); float32 as in memory.
  const bool ok = std::fwrite(values.data(), sizeof(float), values.size(), f) == values.size();
  if (std::fclose(f) != 0 || !ok) return Status(ErrorCode::kIoError, "cannot write " + path);
  return Status::Ok();
}

}  // namespace csrbf::bench
