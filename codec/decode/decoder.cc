#include "csrbf/decoder.h"

#include <cmath>
#include <utility>

#include "csrbf/coefficient_coder.h"
#include "csrbf/normal_coder.h"
#include "csrbf/offsurface.h"
#include "csrbf/offsurface_coder.h"
#include "csrbf/position_coder.h"
#include "format/api_guard.h"

namespace csrbf {

StreamDecoder::StreamDecoder(const DecodeOptions& options)
    : options_(options), reader_(options.limits) {}

Status StreamDecoder::Push(ByteView data) {
  if (!error_.ok()) return error_;
  // A failure (out of memory included) is sticky, like every decoder error.
  Status s = GuardApi("StreamDecoder::Push", [&] {
    file_.file_bytes += data.size();
    reader_.Push(data);
    return Drain();
  });
  if (!s.ok()) error_ = s;
  return s;
}

Status StreamDecoder::Finish() {
  if (!error_.ok()) return error_;
  Status s = GuardApi("StreamDecoder::Finish", [&] {
    reader_.Close();
    CSRBF_RETURN_IF_ERROR(Drain());
    if (!done_) {  // Drain after Close reports truncation; this is a safeguard.
      return Status(ErrorCode::kTruncated, "file ends before the DONE chunk", file_.file_bytes);
    }
    return Status::Ok();
  });
  error_ = s;
  return s;
}

Status StreamDecoder::Drain() {
  for (;;) {
    auto event = reader_.Next();
    if (!event.ok()) return error_ = event.status();
    switch (*event) {
      case ContainerEvent::kNeedMoreInput:
        return Status::Ok();
      case ContainerEvent::kHeader:
        file_.header = reader_.header();
        file_.format_minor = reader_.format_minor();
        file_.chunks.push_back({kTagHead, uint32_t(reader_.chunk().payload.size())});
        have_header_ = true;
        break;
      case ContainerEvent::kOptionalChunk: {
        const ChunkView& c = reader_.chunk();
        file_.chunks.push_back({c.tag, uint32_t(c.payload.size())});
        // Bounded by the input: the chunk is already buffered.
        if (c.tag == kTagMeta) file_.meta.append(c.payload.begin(), c.payload.end());
        break;
      }
      case ContainerEvent::kChunk: {
        const ChunkView& c = reader_.chunk();
        file_.chunks.push_back({c.tag, uint32_t(c.payload.size())});
        Status s = DecodeStream(c);
        if (!s.ok()) return error_ = s;
        break;
      }
      case ContainerEvent::kDone: {
        // The reader reports DONE again on every later call (Finish after
        // the last Push): the file is complete once.
        if (done_) return Status::Ok();
        file_.chunks.push_back({kTagDone, 0});
        done_ = true;
        return Status::Ok();
      }
    }
  }
}

// The container has checked order, length, CRC and the ceil(N/8) minimum
// (spec §3.3, §3.4), so N <= 8 * payload bytes here for POSN, the first stream.
Status StreamDecoder::DecodeStream(const ChunkView& c) {
  const Header& h = file_.header;
  if (c.tag == kTagPositions) {  // spec §8
    CSRBF_ASSIGN_OR_RETURN(
        std::vector<Cell> cells,
        DecodePositions(h.position_scheme, h.position_bits, h.point_count, c.payload,
                        c.payload_offset));
    if (cells.size() != h.point_count)
      return Status(ErrorCode::kCorrupt, "POSN: decoded point count differs from point_count",
                    c.payload_offset);
    QuantizationGrid grid{h.bbox_min, h.bbox_extent, h.position_bits};
    file_.positions.resize(cells.size());
    for (size_t i = 0; i < cells.size(); ++i) file_.positions[i] = DequantizePosition(cells[i], grid);
    return Status::Ok();
  }
  if (c.tag == kTagNormals) {  // spec §9
    CSRBF_ASSIGN_OR_RETURN(file_.normals,
                           DecodeNormals(h.normal_scheme, h.normal_bits, file_.positions,
                                         c.payload, c.payload_offset));
    if (file_.normals.size() != h.point_count)
      return Status(ErrorCode::kCorrupt, "NORM: decoded normal count differs from point_count",
                    c.payload_offset);
    file_.halvings.assign(h.point_count, 0);  // spec §5.3: uniform rule unless OFFS follows
    return Status::Ok();
  }
  if (c.tag == kTagHalvings) {  // spec §7
    CSRBF_ASSIGN_OR_RETURN(file_.halvings,
                           DecodeHalvings(h.point_count, c.payload, c.payload_offset));
    if (file_.halvings.size() != h.point_count)
      return Status(ErrorCode::kCorrupt, "OFFS: decoded count differs from point_count",
                    c.payload_offset);
    return Status::Ok();
  }
  if (c.tag == kTagCoefficients) {  // spec §10
    // spec §5.3: the centers and targets, built once from the decoded
    // geometry (every stream before COEF, spec §3.3): the prediction of
    // §10.12 and the evaluator (MakeImplicit) both use these.
    auto centers = BuildCenters(file_.positions, file_.normals, h.delta, file_.halvings);
    if (!centers.ok()) return centers.status().WithContext("rebuilding centers");
    file_.centers = std::move(centers).value();
    CSRBF_ASSIGN_OR_RETURN(std::vector<double> targets,
                           BuildTargets(file_.positions.size(), h.delta, file_.halvings));
    CoefficientCoding coding{h.coefficient_mode, h.coefficient_bits, h.ppm_order};
    CSRBF_ASSIGN_OR_RETURN(file_.coefficients,
                           DecodeCoefficients(coding, h.point_count,
                                              CoefficientGeometry(file_.centers, targets,
                                                                  h.kernel, h.sigma),
                                              c.payload, c.payload_offset));
    if (file_.coefficients.size() != h.center_count)
      return Status(ErrorCode::kCorrupt, "COEF: decoded count differs from center_count",
                    c.payload_offset);
    for (float v : file_.coefficients)
      if (!std::isfinite(v))
        return Status(ErrorCode::kCorrupt, "COEF: a decoded coefficient is not finite",
                      c.payload_offset);
    return Status::Ok();
  }
  return Status(ErrorCode::kUnsupportedFeature, "no decoder for chunk " + TagName(c.tag), c.offset);
}

Result<Implicit> DecodedFile::MakeImplicit() const {
  // The copies of the centers and coefficients may fail too.
  return GuardApi("MakeImplicit", [&] {
    return Implicit::Create(header.kernel, header.sigma, centers, coefficients);
  });
}

Result<DecodedFile> DecodeFile(ByteView file, const DecodeOptions& options) {
  return GuardApi("DecodeFile", [&]() -> Result<DecodedFile> {
    StreamDecoder d(options);
    CSRBF_RETURN_IF_ERROR(d.Push(file));
    CSRBF_RETURN_IF_ERROR(d.Finish());
    return d.TakeResult();
  });
}

}  // namespace csrbf
