// Limits a conforming decoder enforces (spec §11.1), and the tighter ones a
// caller may choose. Every count read from a file is checked against these and
// against the bytes that remain before anything is allocated.
#ifndef CSRBF_LIMITS_H_
#define CSRBF_LIMITS_H_

#include <cstdint>

namespace csrbf {

// Spec maxima: a value above one of these makes a file non-conforming.
inline constexpr uint32_t kSpecMaxPoints = 1u << 24;        // N
inline constexpr uint32_t kSpecMaxChunkPayload = 1u << 30;  // bytes
inline constexpr int kSpecMinPositionBits = 1, kSpecMaxPositionBits = 24;
inline constexpr int kSpecMinNormalBits = 2, kSpecMaxNormalBits = 16;
inline constexpr int kSpecMinCoefficientBits = 2, kSpecMaxCoefficientBits = 24;
inline constexpr int kSpecMaxPpmOrder = 8;
// spec §4.3: the largest magnitude of sigma and of each coordinate of
// bbox_min and bbox_min + bbox_extent. Positions and centers then stay below
// 2^66 in magnitude and squared distances below 2^136, so no difference,
// square or sum a decoder derives from them overflows binary64.
inline constexpr double kSpecMaxMagnitude = 0x1p64;

struct Limits {
  // Reject files with more surface points than this (<= kSpecMaxPoints).
  uint32_t max_points = kSpecMaxPoints;
  // Reject chunks whose payload is longer than this (<= kSpecMaxChunkPayload).
  uint32_t max_chunk_payload = kSpecMaxChunkPayload;
};

}  // namespace csrbf

#endif  // CSRBF_LIMITS_H_
