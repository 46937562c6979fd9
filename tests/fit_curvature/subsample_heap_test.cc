// The subsampler's winner tree against a brute-force maximum.
#include "fit/subsample/winner_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "tests/fit_curvature/shapes.h"

namespace csrbf::subsample_internal {
namespace {

TEST(WinnerTreeTest, TopIsTheBruteForceMaximumWithTiesToTheSmallerRank) {
  const uint64_t seed = testing::TestSeed(21);
  std::mt19937_64 rng(seed);
  const uint32_t n = 3000;
  std::vector<double> key(n);
  std::vector<uint8_t> present(n);
  // Few distinct values, so that ties are common.
  for (uint32_t i = 0; i < n; ++i) {
    key[i] = 1.0 + static_cast<double>(rng() % 50);
    present[i] = rng() % 10 != 0;
  }
  std::vector<uint32_t> rank(n);
  for (uint32_t i = 0; i < n; ++i) rank[i] = i;
  std::shuffle(rank.begin(), rank.end(), rng);
  WinnerTree heap(key, present, rank.data());
  for (int step = 0;; ++step) {
    uint32_t best = WinnerTree::kNone;
    for (uint32_t i = 0; i < n; ++i) {
      if (!present[i]) continue;
      if (best == WinnerTree::kNone || key[i] > key[best] ||
          (key[i] == key[best] && rank[i] < rank[best])) {
        best = i;
      }
    }
    const uint32_t top = heap.Top();
    ASSERT_EQ(top, best) << "step " << step << ", seed " << seed;
    if (top == WinnerTree::kNone) break;
    ASSERT_EQ(heap.key(top), key[top]);
    heap.Erase(top);
    present[top] = 0;
    // Decrease a few keys (sometimes to a tie), erase one now and then.
    for (int d = 0; d < 5; ++d) {
      const uint32_t i = static_cast<uint32_t>(rng() % n);
      if (!present[i]) continue;
      ASSERT_TRUE(heap.contains(i));
      if (rng() % 20 == 0) {
        heap.Erase(i);
        present[i] = 0;
        ASSERT_FALSE(heap.contains(i));
      } else {
        key[i] = std::max(0.5, key[i] - static_cast<double>(rng() % 3));
        heap.Decrease(i, key[i]);
      }
    }
  }
}

}  // namespace
}  // namespace csrbf::subsample_internal
