#include "fit/solve/assemble.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "csrbf/kernel.h"

namespace csrbf {

namespace {

Status AssembleLower(std::span<const Vec3> centers, Kernel kernel, double sigma,
                     CsrbfMatrix* out, std::span<const uint32_t> names) {
  const bool lower_only = true;
  const size_t m = centers.size();
  Vec3 lo = m ? centers[0] : Vec3{}, hi = lo;
  for (const Vec3& c : centers) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c[a]);
      hi[a] = std::max(hi[a], c[a]);
    }
  }
  // Cell edge >= sigma so the 27 cells around a center hold all its
  // neighbours; grown when the box would need too many cells.
  const double budget = std::max<double>(4.0 * static_cast<double>(m), 4096.0);
  double cell = sigma;
  long dims[3];
  for (;;) {
    double total = 1;
    for (int a = 0; a < 3; ++a) {
      const double d = std::floor((hi[a] - lo[a]) / cell) + 1.0;
      dims[a] = static_cast<long>(std::min(d, 1e12));
      total *= d;
    }
    if (total <= budget) break;
    cell *= 1.25;
  }
  auto coord = [&](const Vec3& c, int a) {
    const double v = std::floor((c[a] - lo[a]) / cell);
    return static_cast<long>(std::clamp(v, 0.0, static_cast<double>(dims[a] - 1)));
  };
  const size_t cells = static_cast<size_t>(dims[0] * dims[1] * dims[2]);
  std::vector<uint32_t> start(cells + 1, 0), cell_of(m), order(m);
  for (size_t i = 0; i < m; ++i) {
    const Vec3& c = centers[i];
    cell_of[i] = static_cast<uint32_t>((coord(c, 2) * dims[1] + coord(c, 1)) * dims[0] + coord(c, 0));
    ++start[cell_of[i] + 1];
  }
  for (size_t k = 0; k < cells; ++k) start[k + 1] += start[k];
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < m; ++i) order[fill[cell_of[i]]++] = static_cast<uint32_t>(i);
  }
  // Positions in cell order: the inner loop reads contiguous memory.
  std::vector<Vec3> sorted(m);
  for (size_t k = 0; k < m; ++k) sorted[k] = centers[order[k]];

  const double s2 = sigma * sigma;
  const double diag = KernelValue(kernel, 0.0);
  std::vector<int> outer(m + 1, 0);
  std::vector<int> inner;
  std::vector<double> values;
  inner.reserve(m * (lower_only ? 24 : 48));
  values.reserve(inner.capacity());
  std::vector<std::pair<int, double>> col;
  for (size_t j = 0; j < m; ++j) {
    const Vec3& cj = centers[j];
    const long x = coord(cj, 0), y = coord(cj, 1), z = coord(cj, 2);
    col.clear();
    col.emplace_back(static_cast<int>(j), diag);
    for (long zz = std::max(z - 1, 0L); zz <= std::min(z + 1, dims[2] - 1); ++zz) {
      for (long yy = std::max(y - 1, 0L); yy <= std::min(y + 1, dims[1] - 1); ++yy) {
        const size_t row = static_cast<size_t>((zz * dims[1] + yy) * dims[0]);
        const uint32_t b = start[row + static_cast<size_t>(std::max(x - 1, 0L))];
        const uint32_t e = start[row + static_cast<size_t>(std::min(x + 1, dims[0] - 1)) + 1];
        for (uint32_t q = b; q < e; ++q) {
          const uint32_t i = order[q];
          if (i == j || (lower_only && i < j)) continue;
          const Vec3 d = sorted[q] - cj;
          const double d2 = Dot(d, d);
          if (!(d2 < s2)) continue;
          if (d2 == 0.0) {
            const size_t a = names.empty() ? i : names[i];
            const size_t b = names.empty() ? j : names[j];
            return Status(ErrorCode::kInvalidArgument,
                          "centers " + std::to_string(std::min(a, b)) + " and " +
                              std::to_string(std::max(a, b)) +
                              " coincide (deduplicate the points before fitting)");
          }
          col.emplace_back(static_cast<int>(i), KernelValue(kernel, std::sqrt(d2) / sigma));
        }
      }
    }
    std::sort(col.begin(), col.end());
    for (const auto& [i, v] : col) {
      inner.push_back(i);
      values.push_back(v);
    }
    outer[j + 1] = static_cast<int>(inner.size());
  }
  const Eigen::Map<const CsrbfMatrix> map(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m),
                                          static_cast<Eigen::Index>(inner.size()), outer.data(),
                                          inner.data(), values.data());
  *out = map;
  return Status::Ok();
}

}  // namespace

Status AssembleCsrbfMatrix(std::span<const Vec3> centers, Kernel kernel, double sigma,
                           bool lower_only, CsrbfMatrix* out, std::span<const uint32_t> names) {
  // Each pair is evaluated once; the full matrix is L + L^T - diag(L).
  CSRBF_RETURN_IF_ERROR(AssembleLower(centers, kernel, sigma, out, names));
  if (lower_only) return Status::Ok();
  CsrbfMatrix upper = out->transpose();
  CsrbfMatrix full = *out + upper;
  full.diagonal() *= 0.5;  // both halves contributed phi(0); x * 2 * 0.5 is exact
  *out = std::move(full);
  return Status::Ok();
}

}  // namespace csrbf
