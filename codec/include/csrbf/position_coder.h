// Position quantization (spec §5.2) and the POSN stream (spec §8).
//
// Positions are quantized to a uniform grid of 2^V cells per axis over the
// header's bounding box and decoded to cell centres. Two stream schemes:
// - PositionScheme::kPaper: cells in the caller's order, each coordinate coded
//   with an order-0 adaptive model (the paper's scheme, spec §8.2);
// - PositionScheme::kSet: the cells as a set (octree occupancy with neighbour
//   contexts and direct coding of isolated points, spec §8.3). The decoded
//   order is ascending Morton order (spec §8.1); the encoder returns the
//   permutation so that normals and coefficients can follow it.
//
// Thread-safety: all functions are pure; call them from any thread.
// Memory: DecodePositions allocates O(count) and rejects payloads shorter than
// ceil(count / 8) bytes (spec §3.4) before allocating, so its memory is
// bounded by its input.
#ifndef CSRBF_POSITION_CODER_H_
#define CSRBF_POSITION_CODER_H_

#include <cstdint>
#include <span>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/header.h"
#include "csrbf/status.h"
#include "csrbf/vec3.h"

namespace csrbf {

// A quantized position: each coordinate < 2^bits of its grid.
struct Cell {
  uint32_t x = 0, y = 0, z = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

struct QuantizationGrid {
  Vec3 bbox_min;
  Vec3 bbox_extent;  // >= 0 per axis
  int bits = 12;     // V, 1..24
};

// spec §5.2 (encoder rule, informative there): q_a = clamp(floor((x_a -
// bbox_min_a) / step_a), 0, 2^V - 1), q_a = 0 when step_a = 0; NaN maps to 0.
Cell QuantizePosition(const Vec3& p, const QuantizationGrid& g);
// spec §5.2 exactly: p_a = bbox_min_a + (double(q_a) + 0.5) * ldexp(extent_a, -V).
Vec3 DequantizePosition(const Cell& c, const QuantizationGrid& g);

// Morton order of spec §8.1: bits interleaved from the most significant down,
// x before y before z at each level. True when a precedes b.
bool MortonLess(const Cell& a, const Cell& b);

// Quantization with duplicate merging (the fit needs distinct centres).
struct MergedCells {
  std::vector<Cell> cells;  // distinct, in order of first occurrence
  // members[k]: indices of the input points that fell in cells[k], ascending.
  // A cell with more than one member is a merge: the encoder averages the
  // members' normals (or keeps one) and should report merges to the user.
  std::vector<std::vector<uint32_t>> members;
  uint32_t merged_points = 0;  // input points that were merged away (N_in - cells.size())
};
MergedCells QuantizeAndMerge(std::span<const Vec3> points, const QuantizationGrid& g);

// Codes `cells` (distinct, each coordinate < 2^bits, at most 2^24 of them;
// kInvalidArgument otherwise) with scheme `s` at V = `bits` (1..24).
// *order (may be null) receives the permutation: the k-th decoded cell is
// cells[(*order)[k]] (the identity for kPaper). The payload is at least
// ceil(cells.size() / 8) bytes (zero padding, spec §3.4).
Result<Bytes> EncodePositions(PositionScheme s, int bits, std::span<const Cell> cells,
                              std::vector<uint32_t>* order);

// Decodes `count` cells (1..2^24) from a POSN payload. `payload_offset` is the
// absolute offset of payload[0], used in error messages. Errors: kCorrupt,
// kTruncated (with offsets), kInvalidArgument for bad bits/count.
Result<std::vector<Cell>> DecodePositions(PositionScheme s, int bits, uint32_t count,
                                          ByteView payload, uint64_t payload_offset);

}  // namespace csrbf

#endif  // CSRBF_POSITION_CODER_H_
