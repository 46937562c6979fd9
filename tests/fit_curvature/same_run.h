// Two subsampling results are the same run: the same kept set, removal
// order, removal costs (bit for bit), level boundary, alpha and median count.
#ifndef CSRBF_TESTS_FIT_CURVATURE_SAME_RUN_H_
#define CSRBF_TESTS_FIT_CURVATURE_SAME_RUN_H_

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <string>

#include "csrbf/subsample.h"

namespace csrbf::testing {

inline void ExpectSameRun(const SubsampleResult& a, const SubsampleResult& b,
                          const std::string& what) {
  EXPECT_EQ(a.kept, b.kept) << what;
  EXPECT_EQ(a.removal_order, b.removal_order) << what;
  ASSERT_EQ(a.removal_cost.size(), b.removal_cost.size()) << what;
  for (size_t t = 0; t < a.removal_cost.size(); ++t) {
    ASSERT_EQ(std::bit_cast<uint64_t>(a.removal_cost[t]), std::bit_cast<uint64_t>(b.removal_cost[t]))
        << what << ", removal " << t;
  }
  EXPECT_EQ(a.second_level_begin, b.second_level_begin) << what;
  EXPECT_EQ(a.alpha, b.alpha) << what;
  EXPECT_EQ(a.sigma, b.sigma) << what;
  EXPECT_EQ(a.median_initial_count, b.median_initial_count) << what;
  EXPECT_EQ(a.stop_reason, b.stop_reason) << what;
}

}  // namespace csrbf::testing

#endif  // CSRBF_TESTS_FIT_CURVATURE_SAME_RUN_H_
