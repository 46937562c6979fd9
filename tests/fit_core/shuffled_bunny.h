// The bunny of ../shared/data in one fixed random order, for the tests that
// fit uniform random subsets of it (the reference figures).
#ifndef CSRBF_TESTS_FIT_CORE_SHUFFLED_BUNNY_H_
#define CSRBF_TESTS_FIT_CORE_SHUFFLED_BUNNY_H_

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "csrbf/ply.h"
#include "csrbf/psnr.h"

namespace csrbf::testing {

struct ShuffledBunny {
  PointCloud cloud;
  double peak = 0;             // bounding-box diagonal of all points (eq. 5)
  std::vector<uint32_t> perm;  // a permutation of the points, std::mt19937(2006)
};

// Empty when bunny.ply is absent (the caller skips); a file that exists but
// does not load is a failure, not a skip.
inline std::optional<ShuffledBunny> LoadShuffledBunny(std::string* error) {
  const std::string path = std::string(CSRBF_SHARED_DATA_DIR) + "/bunny.ply";
  if (!std::filesystem::exists(path)) return std::nullopt;
  auto cloud = ReadPlyFile(path);
  if (!cloud.ok()) {
    *error = cloud.status().ToString();
    return std::nullopt;
  }
  ShuffledBunny b;
  b.cloud = std::move(*cloud);
  b.peak = BoundingBoxDiagonal(b.cloud.positions);
  b.perm.resize(b.cloud.positions.size());
  std::iota(b.perm.begin(), b.perm.end(), 0u);
  std::mt19937 rng(2006);
  std::shuffle(b.perm.begin(), b.perm.end(), rng);
  return b;
}

}  // namespace csrbf::testing

#endif  // CSRBF_TESTS_FIT_CORE_SHUFFLED_BUNNY_H_
