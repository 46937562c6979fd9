// The measurements of one corpus model, shared by the `corpus` and `rd`
// sections (a file both need is encoded and measured once):
//  - ours: the encoder's stages as Encode runs them for --points N
//    (ScreenInput and PrepareSelection once per model, SelectPoints,
//    EncodeKept with the selection, so kept points are smoothed as the
//    defaults smooth them: the same bytes as Encode);
//  - uniform random: a random subset of the same size through the same
//    EncodeKept with the same selection (so smoothed the same way): "fitted
//    the same way". The encoder has no option for a given subset, hence the
//    staged internal API (codec/encode/pipeline.h), as the other benches;
//  - quadric decimation: VTK's vtkQuadricDecimation of the input mesh to the
//    same vertex count (adjusted in up to 6 passes), its vertices fitted by
//    EncodeKept with normals from the decimated mesh;
//  - Draco mesh: one pass of quadric decimation (what a user runs) or the
//    full mesh, through draco_encoder -cl 10 at a qp, decoded.
// VTK and Draco get the model centered on its bounding box (see centered_).
// Every surface is measured by MeasureCsrbf / MeasureMesh against the
// model's points and faces with the same options.
#ifndef CSRBF_TOOLS_BENCH_CORPUS_MEASURE_H_
#define CSRBF_TOOLS_BENCH_CORPUS_MEASURE_H_

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "csrbf/encoder.h"
#include "tools/bench/corpus_models.h"
#include "tools/bench/surface_quality.h"

namespace csrbf::encode_internal {
struct ScreenedInput;
struct Selection;
}  // namespace csrbf::encode_internal

namespace csrbf::bench {

struct MeasuredSurface {
  std::string method;   // "ours", "uniform random", "quadric decimation", "Draco mesh"
  std::string setting;  // "defaults", "N6", "qp 12", ...
  std::string size;     // the label of the size asked for ("2k", "10%", "full")
  uint32_t asked = 0;   // points or vertices asked for
  uint32_t points = 0;  // centers written (.csrbf) or decoded vertices (mesh)
  uint64_t bytes = 0;
  bool ok = false;
  std::string error;
  SurfaceQuality quality;
  double sigma = 0;         // reconstruction support, model units (.csrbf)
  double encode_cpu_s = 0;  // the whole encode: selection (curvature included) + EncodeKept,
                            // or the decimation + EncodeKept; Draco: the processes' wall time
};

// The coding knobs a rate-distortion setting changes (everything else: the
// defaults); a default-constructed one is the encoder's defaults.
struct CodingSetting {
  std::string name = "defaults";
  int position_bits = EncodeOptions().position_bits;
  int normal_bits = EncodeOptions().normal_bits;
  int coefficient_bits = EncodeOptions().coefficients.bits;  // lossy-adaptive; 0: by the fit
  FitMethod fit = EncodeOptions().fit;
};

class ModelRun {
 public:
  ModelRun(const CorpusModel& model, const CorpusConfig& config, std::string work_dir);
  ~ModelRun();

  const MeasuredSurface& Ours(const CorpusSize& size, const CodingSetting& setting = {});
  // The subset RandomSubset(n, size.points, seed) fitted as ours are with
  // `coding`; its setting is "seed <seed>".
  const MeasuredSurface& Random(const CorpusSize& size, uint32_t seed = 1,
                                const CodingSetting& coding = {});
  const MeasuredSurface& Decimated(const CorpusSize& size);
  // The Draco-mesh points: every frontier target at qp 10/12/14 and the
  // full mesh at qp 8/10/12 (quick: fewer). `note` says what is missing.
  std::vector<MeasuredSurface> DracoMeshes(std::string* note);

  const CorpusModel& model() const { return model_; }
  const ExactErrorOptions& metric() const { return metric_; }

 private:
  Status EnsureSelection();
  MeasuredSurface MeasureFile(MeasuredSurface row, const Bytes& file);
  MeasuredSurface EncodeSubset(MeasuredSurface row, const std::vector<uint32_t>& kept,
                               const EncodeOptions& o, double selection_cpu_s);

  const CorpusModel& model_;
  CorpusConfig config_;
  std::string work_dir_;
  ExactErrorOptions metric_;
  // The input as the encoder screens it (outliers out, inverted normals
  // flipped): what ours and the random subsets are chosen from and fitted
  // on. Quality is measured against the model as given.
  std::unique_ptr<encode_internal::ScreenedInput> input_;
  std::unique_ptr<encode_internal::Selection> selection_;
  Status selection_status_ = Status::Ok();
  double selection_cpu_s_ = 0;
  std::map<std::string, MeasuredSurface> cache_;
  // The model moved to its bounding-box center, as the baselines get it:
  // VTK keeps float32 points and draco_encoder reads a float32 PLY, which
  // far from the origin (builtin:far, at 1e6: a float32 step of 0.06) would
  // measure float32 rather than the coder; their output is moved back.
  Vec3 origin_{0, 0, 0};
  std::vector<Vec3> centered_;
};

EncodeOptions OptionsFor(const CodingSetting& s);

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_CORPUS_MEASURE_H_
