// Rendered reconstructions (the paper's bunny pictures): the decoded CSRBF
// of our subset next to the CSRBF fitted on the quadric-decimation vertices
// (or, without VTK, on a uniform random subset), at two or three sizes.
// Meshed with ExtractMesh (fit/implicit mesh.h) and drawn by the tools'
// software renderer (tools/common/render.h).
#include <memory>

#include "codec/encode/pipeline.h"
#include "csrbf/decoder.h"
#include "csrbf/mesh.h"
#include "csrbf/ply.h"
#include "tools/bench/mesh_decimate.h"
#include "tools/bench/sections.h"
#include "tools/common/render.h"

namespace csrbf::bench {
namespace {

// Meshes and renders a .csrbf file to DIR/<stem>.png; "" on success.
std::string RenderFile(const Bytes& file, const BenchConfig& c, Report* r, const std::string& stem) {
  auto d = DecodeFile(file);
  if (!d.ok()) return d.status().ToString();
  auto f = d->MakeImplicit();
  if (!f.ok()) return f.status().ToString();
  MeshOptions mo;
  mo.resolution = c.quick ? 48 : 160;
  auto mesh = ExtractMesh(*f, d->positions, mo);
  if (!mesh.ok()) return mesh.status().ToString();
  tools::RenderOptions ro;
  ro.width = ro.height = c.quick ? 160 : 360;
  auto png = tools::RenderMeshPng(*mesh, ro);
  if (!png.ok()) return png.status().ToString();
  std::string text(png->begin(), png->end());
  Status s = WriteTextFile(r->Path(stem + ".png"), text);
  return s.ok() ? "" : s.ToString();
}

}  // namespace

Status RunRenders(const Model& m, const std::string& mesh_path, const BenchConfig& c, Report* r) {
  r->BeginSection("renders_" + m.name, "Reconstructions (" + m.name + ")");
  std::vector<uint32_t> counts = CurveCounts(m, c);
  if (counts.size() > 3) counts = {counts[0], counts[2], counts[4]};
  if (counts.empty()) return Status::Ok();
  // Ours with the library default (alpha chosen from each target), as
  // csrbf-enc --points does.
  encode_internal::Selection sel{m.transform, m.normalized, m.max_abs_curvature};
  {
    // The MPU surface too, so that the kept points are smoothed as in Encode.
    auto mpu = MpuImplicit::Build(m.normalized, m.normals, MpuOptions());
    if (!mpu.ok()) return mpu.status();
    sel.surface = std::make_shared<const MpuImplicit>(std::move(*mpu));
  }
  std::vector<std::array<uint32_t, 3>> tris;
  if (DecimatorsAvailable() && !mesh_path.empty()) {
    PlyReadOptions ro;
    ro.keep_triangles = true;
    auto mesh = ReadPlyFile(mesh_path, ro);
    if (mesh.ok() && mesh->positions.size() == m.positions.size()) tris = mesh->triangles;
  }
  const bool vtk = !tris.empty();
  const std::string other = vtk ? "quadric decimation" : "uniform random";
  Table t{"renders_" + m.name, "", {"points", "ours (default, automatic alpha)", other}, {}};
  std::string errors;
  for (uint32_t k : counts) {
    EncodeOptions o;
    std::vector<std::string> row{std::to_string(k)};
    EncodeReport sel_rep;
    auto kept = encode_internal::SelectPoints(sel, o, k, &sel_rep);
    EncodeRow ours;
    if (kept.ok()) {
      ours = EncodeSubset(m, *kept, o, &sel);
    } else {
      ours.error = kept.status().ToString();
    }
    EncodeRow theirs;
    if (vtk) {
      auto dec = Decimate(Decimator::kQuadricDecimation, m.positions, tris, m.normals, k);
      if (dec.ok()) theirs = EncodeForeign(m, dec->positions, dec->normals, o);
      else theirs.error = dec.status().ToString();
    } else {
      theirs = EncodeSubset(m, RandomSubset(uint32_t(m.positions.size()), k, 1), o);
    }
    int which = 0;
    for (EncodeRow* e : {&ours, &theirs}) {
      const std::string stem = "render_" + m.name + "_" + std::to_string(k) + (which++ ? "_other" : "_ours");
      std::string err = e->ok ? RenderFile(e->file, c, r, stem) : e->error;
      if (!err.empty()) {
        errors += stem + ": " + err + ". ";
        row.push_back("failed");
      } else {
        row.push_back("![" + stem + "](" + stem + ".png)<br>" + FormatNumber(e->report.psnr_db, 2) +
                      " dB, " + std::to_string(e->report.file_bytes) + " B");
      }
    }
    t.AddRow(row);
  }
  r->Text("Zero set of the decoded function, meshed by ExtractMesh and drawn by the software "
          "renderer; both columns use the same fitter (C2, beta 1.5, V12 N8). " +
          std::string(vtk ? "" : "VTK was not available, so the comparison column is a uniform "
                                 "random subset instead of quadric decimation. ") + errors);
  return r->AddTable(t);
}

}  // namespace csrbf::bench
